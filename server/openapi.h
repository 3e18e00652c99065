/*
 * openapi.h -- the OpenAPI document of GET /v1/openapi.json: the template
 * server/openapi.json (embedded in the binary at build time) with the parts
 * the parameter table owns spliced in at start-up.
 */
#ifndef SRV_OPENAPI_H
#define SRV_OPENAPI_H

#include <stddef.h>

/* The template as embedded (NUL-terminated) and its length. */
const char *srv_openapi_template(size_t *len);

/* The finished document, a new NUL-terminated string the caller frees, or
 * NULL when out of memory. Every string value "$generated:NAME" of the
 * template is replaced: query-parameters, json-properties,
 * form-properties (from api/param_table.h), version (AP_VERSION). */
char *srv_openapi_build(size_t *len);

#endif

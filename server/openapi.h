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
 * NULL when out of memory or when the template has a marker this file does
 * not know. Every string value "$generated:NAME" of the template is
 * replaced by the JSON NAME stands for:
 *   query-parameters   the query parameter objects   (api/param_table.h)
 *   json-properties    Request.properties            (API_IN_JSON rows)
 *   form-properties    Form.properties               (API_IN_FORM rows)
 *   json-one-name-each Request.allOf: a name or its alias, not both
 *   request-content    requestBody.content           (api/body_type.c)
 *   result-content     the 200 answer's content      (api/output.c)
 *   problem-code       Problem.code, every code      (api/error.c)
 *   problem:NNN        a Problem with status NNN and its codes
 *   static-assets      the /static/ files            (server/static_files.h)
 *   static-content     their media types
 *   schemes            Scheme.enum                   (ap_scheme_names)
 *   field-sources      Field.source's enum           (ap_field_source_name)
 *   version            info.version                  (AP_VERSION) */
char *srv_openapi_build(size_t *len);

#endif

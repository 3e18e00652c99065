/*
 * openapi.h -- server/openapi.json, embedded in the binary at build time.
 */
#ifndef SRV_OPENAPI_H
#define SRV_OPENAPI_H

#include <stddef.h>

/* The document (NUL-terminated) and its length without the NUL. */
const char *srv_openapi_json(size_t *len);

#endif

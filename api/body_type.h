/*
 * body_type.h -- the one table of request Content-Types: which media types
 * POST /v1/parameterize accepts and what kind of body each means. The
 * daemon looks the header up here; the OpenAPI document's request body is
 * generated from the rows.
 */
#ifndef API_BODY_TYPE_H
#define API_BODY_TYPE_H

#include <stdbool.h>
#include <stddef.h>

#include "api/error.h"

/* What a request body is, from its Content-Type. */
enum api_body_kind {
    API_BODY_JSON = 0, /* application/json request document */
    API_BODY_OBJ,      /* model/obj */
    API_BODY_MESH,     /* text/plain, octet-stream, model/off: a mesh by content */
    API_BODY_SNIFF,    /* no Content-Type: JSON request or mesh, by content */
    API_BODY_MULTIPART /* parts: mesh, directions, params and fields */
};

struct api_body_type {
    const char *media_type; /* lower case, no parameters */
    enum api_body_kind kind;
};

extern const struct api_body_type api_body_types[];
extern const int api_body_type_count;

/* The media type of a header value into out (size n): lower-cased, blanks
 * and parameters (";...") dropped, up to the first ','. */
void api_media_type(const char *value, char *out, size_t n);

/* The kind of body a Content-Type value announces: NULL or an empty media
 * type is API_BODY_SNIFF; an unknown one fails with 415
 * unsupported_media_type naming the types accepted. */
bool api_body_kind_of(const char *content_type, enum api_body_kind *kind, struct api_error *err);

#endif

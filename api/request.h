/*
 * request.h -- a parameterization request, however it arrived (CLI flags,
 * JSON body, query string, multipart fields), validated once here.
 */
#ifndef API_REQUEST_H
#define API_REQUEST_H

#include "api/buf.h"
#include "api/error.h"
#include "api/mesh_io.h"
#include "core/ap.h"

struct api_limits {
    long max_vertices;                /* 0 = unlimited */
    int max_grid_rows, max_grid_cols; /* 0 = unlimited */
};

struct api_request {
    struct api_mesh mesh;  /* owned */
    double *directions;    /* owned, 3*nf, or NULL */
    char *directions_text; /* owned raw text to parse once nf is known, or NULL */
    size_t directions_len;
    struct ap_options opts; /* opts.directions points at directions */
    bool per_vertex;
    bool have_mesh;
};

void api_request_init(struct api_request *r);
void api_request_free(struct api_request *r);

/* Sets one named parameter from its text form, as the CLI, the query string
 * and multipart fields give it: scheme, beta, clamp_factor (also
 * clamp-factor), corners ("a,b,c,d"), grid ("RxC"), per_vertex
 * ("1"/"true"/"0"/"false"). Unknown names are API_CODE_BAD_PARAMETER. */
bool api_request_set_param(struct api_request *r, const char *name, const char *value,
                           struct api_error *err);

/* Parses a JSON request body: {"mesh": {...}} or {"obj": "..."}, plus the
 * optional directions, beta, scheme, clamp_factor, corners, grid [rows, cols],
 * per_vertex. Field errors name the field. */
bool api_request_from_json(struct api_request *r, const char *body, size_t len,
                           struct api_error *err);

/* Final checks after all parts are in: a mesh is present, directions parse
 * and match the face count, limits hold. Sets opts.directions. */
bool api_request_finish(struct api_request *r, const struct api_limits *lim, struct api_error *err);

/* The result document (see README): identical for the CLI and the daemon. */
void api_result_json(const struct ap_result *res, bool per_vertex, struct api_buf *out);

#endif

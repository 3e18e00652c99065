/*
 * pipeline.h -- one parameterization request from bytes to bytes:
 * api parse -> core solve -> api serialize. Runs on a worker thread; knows
 * nothing of sockets or libmicrohttpd, so the CLI's and the daemon's
 * documents come from the same api_result_json().
 */
#ifndef SRV_PIPELINE_H
#define SRV_PIPELINE_H

#include <stdbool.h>
#include <stddef.h>

#include "api/buf.h"
#include "api/error.h"
#include "api/request.h"

/* A named byte string: a query parameter or a multipart part. data is
 * malloc'd and NUL-terminated. */
struct srv_part {
    struct srv_part *next;
    char *name;
    char *data;
    size_t len, cap;
};

void srv_parts_free(struct srv_part *list); /* the whole list; NULL-safe */
/* Appends a copy of (name, value) at the end of *list; false on no memory. */
bool srv_parts_add(struct srv_part **list, const char *name, const char *value, size_t len);

enum srv_body_kind {
    SRV_BODY_JSON = 0, /* application/json request document */
    SRV_BODY_OBJ,      /* model/obj */
    SRV_BODY_MESH,     /* text/plain, octet-stream: OBJ or OFF by content */
    SRV_BODY_SNIFF,    /* no Content-Type: JSON request or mesh, by content */
    SRV_BODY_MULTIPART /* parts: mesh, directions, params, fields */
};

enum srv_output {
    SRV_OUT_JSON = 0, /* the result document */
    SRV_OUT_OBJ,      /* the input mesh with vt lines */
    SRV_OUT_GRID      /* the remeshed grid as an OBJ quad mesh */
};

struct srv_pipeline_in {
    enum srv_body_kind kind;
    char *body; /* owned; freed as soon as it is parsed */
    size_t body_len;
    struct srv_part *parts; /* owned multipart parts */
    struct srv_part *query; /* owned query parameters (output= excluded) */
    enum srv_output output;
    struct api_limits limits;
    const char *instance; /* request path, for problem documents */
};

struct srv_pipeline_out {
    int status;
    const char *content_type; /* static string */
    struct api_buf body;      /* owned */
    long vertices;            /* -1 before a mesh was read */
    double solve_seconds;     /* wall time of ap_parameterize, 0 if not run */
    bool solved;
};

void srv_pipeline_in_free(struct srv_pipeline_in *in);
/* Fills out with a problem document on any failure; out->body is always
 * set (a 500 problem if even that could not be allocated). */
void srv_pipeline_run(struct srv_pipeline_in *in, struct srv_pipeline_out *out);

/* A problem+json answer for an error found outside the pipeline. */
void srv_problem(struct srv_pipeline_out *out, const struct api_error *err, const char *instance);

extern const char srv_ctype_json[], srv_ctype_problem[], srv_ctype_obj[];

#endif

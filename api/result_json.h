/*
 * result_json.h -- the result document (README "The result document"),
 * identical for the CLI and the daemon.
 */
#ifndef API_RESULT_JSON_H
#define API_RESULT_JSON_H

#include <stdbool.h>

#include "api/buf.h"
#include "api/field_stage.h"
#include "core/approx.h"
#include "core/ap.h"

/* What the document is written from: the core's result and what the api
 * layer measured around it. Borrowed pointers. */
struct api_document {
    const struct ap_result *res;
    const struct ap_approx *approx;     /* the grid's figures; NULL without a grid */
    double approx_ms;                   /* time to measure them */
    bool per_vertex;                    /* add the per-vertex β arrays */
    const struct api_field_used *field; /* the direction field; NULL or !present: none */
    bool field_vectors;                 /* add the field's per-face vectors */
};

void api_result_json(const struct api_document *d, struct api_buf *out);

#endif

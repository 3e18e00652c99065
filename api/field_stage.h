/*
 * field_stage.h -- the direction field a request solves with (issue 9): the
 * given directions, or a field generated from the surface (`field`), then
 * optionally smoothed as a line field (`smooth`, `smooth_weight`) and scaled
 * (`field_scale`), with its report (energy, constraints, singularities) for
 * the document's `field` section. The math is core/field.h's.
 */
#ifndef API_FIELD_STAGE_H
#define API_FIELD_STAGE_H

#include <stdbool.h>

#include "api/error.h"
#include "api/request.h"
#include "core/field.h"

struct api_field_used {
    bool present;               /* the request has a field (given or generated) */
    const double *h;            /* 3*nf: the field the core uses (h_owned or r->directions) */
    double *h_owned;            /* generated, smoothed or scaled: owned */
    const char *generator;      /* the `field` text, borrowed from the request; NULL if given */
    bool smoothed, hard;        /* smoothing ran; with hard constraints */
    double weight;              /* soft weight, NaN when hard or not smoothed */
    double scale;               /* field_scale */
    struct ap_field_report rep; /* energies, constraints, singularities (owned) */
    double ms;                  /* time of the whole stage */
};

/* Builds the field of r (a finished request: api_request_finish() refuses
 * field and directions together) into *f and points r->opts at it. Errors:
 * smooth without a field (bad_parameter); the core's field statuses (422),
 * out of memory. On failure *f holds nothing to free. */
bool api_field_prepare(struct api_request *r, struct api_field_used *f, struct api_error *err);
void api_field_used_free(struct api_field_used *f); /* idempotent */

#endif

/*
 * sweep.h -- β sweeps and `beta: "auto"` (issue 10 §2-3): one plan
 * (core/plan.h: topology, polar maps, the Δ² and stretch terms, the solver's
 * pattern, computed once) run at each candidate β, each grid measured against
 * one approximation reference (core/approx.h), the best grid answered.
 *
 * Best: the lowest forward RMS of the grid (a grid with a flipped face never
 * wins; ties go to the lower β). `auto` searches β with core/auto_search.c
 * (β = 0, a log scan, golden-section refinement, then the field's quantile),
 * on the request's field if it has one, else on an error-driven field made
 * from the isotropic grid (core/field_error.h).
 */
#ifndef API_SWEEP_H
#define API_SWEEP_H

#include <stdbool.h>

#include "api/error.h"
#include "core/approx.h"
#include "core/auto_search.h"

struct api_request;
struct api_solution;

struct api_sweep_entry {
    double beta;
    double quantile, ramp; /* the error field's, NaN when the request's field is used */
    bool coarse;           /* a search step: forward RMS on the coarse samples only */
    struct ap_approx approx;
    int clamped, flipped;
    double along_field;
};

#define API_SWEEP_ENTRIES (AP_AUTO_MAX_EVALS > 32 ? AP_AUTO_MAX_EVALS : 32)

struct api_sweep {
    int n; /* entries; 0 for a single β */
    struct api_sweep_entry e[API_SWEEP_ENTRIES];
    int best;         /* the entry answered */
    bool automatic;   /* beta: "auto" */
    bool error_field; /* auto on the error-driven field (the request had none) */
    double iso_rms;   /* auto: the β = 0 grid's forward RMS */
    double ms;        /* the whole sweep or search */
};

/* Solves r (finished, its field prepared in s->field) at its β, its list
 * of β or "auto", and fills s: the answered result, its approximation
 * (with a grid), the sweep. A list or auto needs the grid (400 otherwise);
 * auto needs a scheme with β. On failure s->res holds nothing. */
bool api_sweep_solve(struct api_request *r, struct api_solution *s, struct api_error *err);

#endif

/*
 * auto_search.h -- `beta: "auto"`: a bounded search of β and of the error
 * field's parameters that minimises the grid's forward RMS error, written
 * against an evaluation callback so that it does not depend on how the
 * solves are done (one ap_parameterize() per point, or a plan that reuses
 * everything β-independent).
 */
#ifndef AP_AUTO_SEARCH_H
#define AP_AUTO_SEARCH_H

#include <stdbool.h>

#include "ap.h"

/* One candidate: β, and the error field's parameters
 * (struct ap_error_field_params). β = 0 is the isotropic map: the field
 * does not matter there. */
struct ap_auto_point {
    double beta;
    double quantile;
    double ramp;
};

/* The caller's evaluation. Contract:
 * - solve at p (field from the β = 0 error density with p's quantile and
 *   ramp, scheme fixed by the caller, e.g. clamped), remesh at the requested
 *   grid size and set *rms to the grid's forward RMS (ap_approx.rms);
 * - coarse: a looser solver tolerance and the coarse approximation samples
 *   (AP_APPROX_COARSE) are allowed; coarse values are only compared with
 *   each other. !coarse: the exact solve and AP_APPROX_FULL. The search asks
 *   for exactly two exact evaluations: β = 0 first, and the final point;
 * - an error status stops the search and is returned (err filled). */
struct ap_auto_ops {
    void *ctx;
    enum ap_status (*evaluate)(void *ctx, const struct ap_auto_point *p, bool coarse, double *rms,
                               struct ap_error *err);
};

/* The search, stage by stage (see auto_search.c for why):
 *   1. β = 0, exact;
 *   2. scan: `scan` values of β log-spaced over [beta_lo, beta_hi] at
 *      (quantile, ramp), coarse;
 *   3. golden-section refinement in log β around the best scanned value,
 *      `golden` evaluations, coarse;
 *   4. each of the `nalt` alternative quantiles at the best β, coarse;
 *   5. the best point, exact; the result is it or β = 0, whichever is lower.
 * Evaluations: 1 + scan + golden + nalt + 1. */
#define AP_AUTO_ALT_MAX 4
struct ap_auto_config {
    double beta_lo, beta_hi; /* 0 < beta_lo < beta_hi */
    int scan;                /* >= 2 */
    int golden;              /* >= 0 */
    double quantile, ramp;   /* the field parameters of stages 2-3 */
    int nalt;                /* 0 .. AP_AUTO_ALT_MAX */
    double alt_quantile[AP_AUTO_ALT_MAX];
};

/* The defaults the research of docs/auto.md chose (for unit-length fields). */
void ap_auto_config_init(struct ap_auto_config *c);

#define AP_AUTO_MAX_EVALS 48
struct ap_auto_eval {
    struct ap_auto_point p;
    bool coarse;
    double rms;
};

struct ap_auto_trace {
    int n; /* evaluations made, in order */
    struct ap_auto_eval e[AP_AUTO_MAX_EVALS];
};

/* Runs the search. On success *best is the chosen point (beta 0 if nothing
 * beat the isotropic map), *best_rms its exact RMS, and trace (if non-NULL)
 * every evaluation. AP_EINVAL for a bad config (too many evaluations
 * included), or the callback's status. */
enum ap_status ap_auto_search(const struct ap_auto_ops *ops, const struct ap_auto_config *c,
                              struct ap_auto_point *best, double *best_rms,
                              struct ap_auto_trace *trace, struct ap_error *err);

#endif

/*
 * plan.h -- the staged pipeline: everything that does not depend on β is
 * computed once per mesh (a plan), then each β is a cheap run. A β sweep or
 * an automatic β search makes one plan and runs it per candidate;
 * ap_parameterize() is create + run + free.
 *
 *   ap_plan_create    validate the options and the topology, place the
 *                     boundary, compute per ring the β-independent terms
 *                     (polar maps, A_iso, A_stretch or A_cons or Floater
 *                     1997's μ, β_max) and the solver's pattern
 *   ap_plan_set_field a new direction field: only the stretch terms and β_max
 *   ap_plan_run       weights at β, solve (started from the previous run's
 *                     solution when the solver is iterative; a direct solver
 *                     keeps its symbolic analysis), validity, distortion,
 *                     β statistics, grid
 *
 * A plan is not thread-safe (runs are sequential); two plans are independent.
 */
#ifndef AP_PLAN_H
#define AP_PLAN_H

#include "ap.h"

struct ap_plan;

/* Makes a plan for mesh m and options o. m, o->directions and o->exec are
 * borrowed and must outlive the plan (or, for directions, the next
 * ap_plan_set_field()); o->beta is checked but unused (each run takes its
 * own). Fails as ap_parameterize() does before its solve (parameters,
 * topology, corners, directions, a polar map); on failure *out is NULL and
 * nothing leaks. */
enum ap_status ap_plan_create(const struct ap_mesh *m, const struct ap_options *o,
                              struct ap_plan **out, struct ap_error *err);

/* Replaces the direction field (3*nf doubles, borrowed as above, or NULL for
 * none): recomputes the stretch terms and β_max (the whole ring terms for
 * the schemes without β, whose β_max still reports the field). On failure
 * (AP_EDIRECTIONS naming the face, AP_ENOMEM) the plan keeps its old field. */
enum ap_status ap_plan_set_field(struct ap_plan *p, const double *directions, struct ap_error *err);

/* The field now in the plan is kept when the next ap_plan_set_field()
 * replaces it (one field is kept; an earlier kept one is dropped): setting
 * it again, by the same pointer with the same contents, swaps it back
 * without recomputing, and keeps the one it replaces. A search that tries
 * other fields and returns to the first uses it. */
void ap_plan_keep_field(struct ap_plan *p);

/* Computes the parameterization at beta (finite, >= 0; AP_EINVAL otherwise)
 * and fills *res exactly as ap_parameterize() does, except that res->ms
 * counts this run's stages only (validate is 0; the plan's own cost is in
 * ap_plan_setup_ms()). On success res owns its arrays (ap_result_free()); on
 * failure res holds nothing to free, and the plan stays usable. */
enum ap_status ap_plan_run(struct ap_plan *p, double beta, struct ap_result *res,
                           struct ap_error *err);

/* Milliseconds ap_plan_create() spent validating (topology, boundary) and
 * computing the ring terms (plus the latest ap_plan_set_field()). */
void ap_plan_setup_ms(const struct ap_plan *p, double *validate, double *terms);

/* Coarse runs (a search's steps, compared only with each other): the
 * iterative solver stops at AP_PLAN_COARSE_RTOL, enough to rank grids, and
 * the distortion figures are NaN (not measured); exact runs (the default)
 * keep the UVs within about 1e-9 of a direct solve. */
#define AP_PLAN_COARSE_RTOL 1e-5
void ap_plan_set_coarse(struct ap_plan *p, bool coarse);

void ap_plan_free(struct ap_plan *p); /* NULL-safe */

#endif

/*
 * options.c -- the defaults of struct ap_options and the one range check of
 * them, ap_options_check(). The bounds are the AP_* constants of ap.h, which
 * the front ends' parameter table uses too.
 */
#include "core/ap.h"
#include "core/options.h"

#include <limits.h>
#include <math.h>
#include <string.h>

void ap_options_init(struct ap_options *o)
{
    memset(o, 0, sizeof *o);
    o->scheme = AP_SCHEME_CLAMPED;
    o->beta = 0.0;
    o->clamp_factor = AP_DEFAULT_CLAMP_FACTOR;
}

static enum ap_status check_grid(const struct ap_options *o, struct ap_error *err)
{
    if (o->grid_rows == 0 && o->grid_cols == 0)
        return AP_OK;
    if (o->grid_rows < AP_GRID_MIN || o->grid_cols < AP_GRID_MIN)
        return ap_error_set(err, AP_EINVAL, -1,
                            "grid: needs at least %d rows and %d columns, got %dx%d", AP_GRID_MIN,
                            AP_GRID_MIN, o->grid_rows, o->grid_cols);
    if ((long long)o->grid_rows * o->grid_cols > INT_MAX) /* remesh.c: int sample ids */
        return ap_error_set(err, AP_ELIMIT, -1, "grid: %dx%d is more than %d samples", o->grid_rows,
                            o->grid_cols, INT_MAX);
    return AP_OK;
}

enum ap_status ap_beta_check(double beta, struct ap_error *err)
{
    if (!isfinite(beta) || beta < AP_BETA_MIN)
        return ap_error_set(err, AP_EINVAL, -1, "beta: must be a finite number >= %g, got %g",
                            AP_BETA_MIN, beta);
    return AP_OK;
}

enum ap_status ap_directions_check(const struct ap_mesh *m, const double *h, struct ap_error *err)
{
    for (int f = 0; h && f < m->nf; f++) {
        const double *v = h + 3 * (size_t)f;
        if (!isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2]))
            return ap_error_set(err, AP_EDIRECTIONS, f,
                                "directions[%d] (face %d) is not a finite vector", f, f);
    }
    return AP_OK;
}

enum ap_status ap_options_check(const struct ap_mesh *m, const struct ap_options *o,
                                struct ap_error *err)
{
    if (!m || !o)
        return ap_error_set(err, AP_EINVAL, -1, "no %s", !m ? "mesh" : "options");
    if ((int)o->scheme < 0 || o->scheme >= AP_SCHEME_COUNT)
        return ap_error_set(err, AP_EINVAL, -1, "scheme: unknown scheme %d", (int)o->scheme);
    if (ap_beta_check(o->beta, err) != AP_OK)
        return AP_EINVAL;
    if ((int)o->solver < 0 || o->solver >= AP_SOLVER_CHOICE_COUNT)
        return ap_error_set(err, AP_EINVAL, -1, "solver: unknown solver %d", (int)o->solver);
    if (!(o->clamp_factor > AP_CLAMP_FACTOR_MIN && o->clamp_factor <= AP_CLAMP_FACTOR_MAX))
        return ap_error_set(err, AP_EINVAL, -1, "clamp_factor: must be in (%g, %g], got %g",
                            AP_CLAMP_FACTOR_MIN, AP_CLAMP_FACTOR_MAX, o->clamp_factor);
    enum ap_status st = check_grid(o, err);
    return st != AP_OK ? st : ap_directions_check(m, o->directions, err);
}

/*
 * parameterize.c -- the pipeline behind ap_parameterize(): validate, place
 * the boundary on the square, compute the weights, solve once, then measure
 * validity and distortion and remesh.
 *
 * [G]   I. Guskov, "An anisotropic mesh parameterization scheme".
 * [F97] M. S. Floater, CAGD 14 (1997).
 * [N]   shared/PAPER-NOTES.md.
 *
 * stage          file             [G]/[N]
 * validate       topology.c       [N] "Orientation", "Boundary loop"
 * boundary       boundary.c       [N] "Corners", [F97] §5
 * weights α      weights.c        [G §2.2-3.2], [N]
 * solve          solve.c          [G §2]: u_i = Σ_j α_ij u_j
 * validity       validity.c       [N] "Validity", "Ears"
 * distortion     distortion.c     Sander et al. 2001
 * β statistics   stats.c          [N] "The scale of β"
 * grid           remesh.c         [N] "Remeshed grid"
 */
#include "core/ap.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/boundary.h"
#include "core/distortion.h"
#include "core/remesh.h"
#include "core/solve.h"
#include "core/stats.h"
#include "core/topology.h"
#include "core/validity.h"
#include "core/weights.h"

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

/* β_max and β_eff statistics over interior vertices; clamped counts the
 * vertices where the clamp lowered β [G §3.2]. */
static enum ap_status summarize_betas(struct ap_result *res, struct ap_error *err)
{
    double *scratch = malloc((size_t)res->nv * sizeof *scratch + 1);

    if (!scratch)
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory for statistics");
    ap_stats_compute(res->beta_max, res->nv, scratch, &res->beta_max_stats);
    ap_stats_compute(res->beta_eff, res->nv, scratch, &res->beta_eff_stats);
    free(scratch);
    if (res->scheme == AP_SCHEME_CLAMPED) {
        int clamped = 0;
        for (int v = 0; v < res->nv; v++)
            if (res->beta_eff[v] < res->beta)
                clamped++;
        res->beta_max_stats.clamped = clamped;
        res->beta_eff_stats.clamped = clamped;
    }
    return AP_OK;
}

enum ap_status ap_parameterize(const struct ap_mesh *m, const struct ap_options *o,
                               struct ap_result *res, struct ap_error *err)
{
    struct ap_topology topo;
    unsigned char *side = NULL;
    double *alpha = NULL;
    double t0 = now_ms(), t1;
    enum ap_status st;

    if (!res)
        return ap_error_set(err, AP_EINVAL, -1, "no result to fill");
    memset(res, 0, sizeof *res);
    memset(&topo, 0, sizeof topo);
    if (err) {
        err->status = AP_OK;
        err->element = -1;
        err->detail[0] = '\0';
    }
    st = ap_options_check(m, o, err);
    if (st != AP_OK)
        return st;
    st = ap_topology_build(m, &topo, err);
    if (st != AP_OK)
        return st;

    res->scheme = o->scheme;
    res->beta = o->beta;
    res->clamp_factor = o->clamp_factor;
    res->nv = m->nv;
    res->nf = m->nf;
    res->n_interior = topo.n_interior;
    res->n_boundary = topo.n_boundary;
    res->uv = calloc(2 * (size_t)m->nv, sizeof *res->uv);
    res->beta_max = malloc((size_t)m->nv * sizeof *res->beta_max);
    res->beta_eff = malloc((size_t)m->nv * sizeof *res->beta_eff);
    side = calloc((size_t)m->nv, 1);
    alpha = malloc(((size_t)topo.ring_start[m->nv] + 1) * sizeof *alpha);
    if (!res->uv || !res->beta_max || !res->beta_eff || !side || !alpha) {
        st = ap_error_set(err, AP_ENOMEM, -1, "out of memory for %d vertices", m->nv);
        goto fail;
    }
    st = ap_boundary_to_square(m, &topo, o->has_corners ? o->corners : NULL, res->uv, side,
                               res->corners, err);
    if (st != AP_OK)
        goto fail;
    t1 = now_ms();
    res->ms.validate = t1 - t0;

    st = ap_mesh_weights(m, &topo, o->directions, o->scheme, o->beta, o->clamp_factor, alpha,
                         res->beta_max, res->beta_eff, &res->negative_weights, err);
    if (st != AP_OK)
        goto fail;
    res->ms.weights = now_ms() - t1;
    t1 = now_ms();

    st = ap_solve_interior(&topo, alpha, res->uv, &res->residual, err);
    if (st != AP_OK)
        goto fail;
    res->solver_name = ap_solver_name(topo.n_interior);
    res->ms.solve = now_ms() - t1;
    free(alpha);
    alpha = NULL;

    st = ap_validity_check(m, res->uv, side, &res->validity);
    if (st != AP_OK) {
        ap_error_set(err, st, -1, "out of memory while checking validity");
        goto fail;
    }
    ap_distortion_measure(m, res->uv, o->directions, &res->distortion);
    st = summarize_betas(res, err);
    if (st != AP_OK)
        goto fail;

    t1 = now_ms();
    if (o->grid_rows > 0) {
        st = ap_remesh_grid(m, res->uv, o->grid_rows, o->grid_cols, &res->grid, err);
        if (st != AP_OK)
            goto fail;
    }
    res->ms.remesh = now_ms() - t1;
    free(side);
    ap_topology_free(&topo);
    res->ms.total = now_ms() - t0;
    return AP_OK;

fail:
    free(alpha);
    free(side);
    ap_topology_free(&topo);
    ap_result_free(res);
    return st;
}

void ap_result_free(struct ap_result *res)
{
    if (!res)
        return;
    free(res->uv);
    free(res->beta_max);
    free(res->beta_eff);
    free(res->validity.ear_faces);
    free(res->grid.points);
    free(res->grid.face);
    free(res->grid.bary);
    memset(res, 0, sizeof *res);
}

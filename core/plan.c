/*
 * plan.c -- the staged pipeline of plan.h: validate, place the boundary on
 * the square and compute the β-independent ring terms once; per β combine
 * the weights, solve, then measure validity and distortion and remesh.
 *
 * [G]   I. Guskov, "An anisotropic mesh parameterization scheme".
 * [F97] M. S. Floater, CAGD 14 (1997).
 * [N]   shared/PAPER-NOTES.md.
 *
 * stage          file             [G]/[N]                      when
 * validate       topology.c       [N] "Orientation", "Boundary loop"  create
 * boundary       boundary.c       [N] "Corners", [F97] §5             create
 * ring terms     weights.c        [G §2.2-3.2], [N]                   create, set_field
 * weights α      weights.c        α = (A + β_eff B) / Σ               run
 * solve          solve.c          [G §2]: u_i = Σ_j α_ij u_j          run
 * validity       validity.c       [N] "Validity", "Ears"              run
 * distortion     distortion.c     Sander et al. 2001                  run
 * β statistics   stats.c          [N] "The scale of β"                run
 * grid           remesh.c         [N] "Remeshed grid"                 run
 *
 * Memory per interior half-edge: A, α, the solver's slot and matrix entry,
 * and B only for the schemes with a stretch term.
 */
#include "core/plan.h"
#include "core/options.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/boundary.h"
#include "core/distortion.h"
#include "core/exec.h"
#include "core/remesh.h"
#include "core/solve.h"
#include "core/stats.h"
#include "core/topology.h"
#include "core/validity.h"
#include "core/weights.h"

struct ap_plan {
    const struct ap_mesh *m;
    struct ap_options o; /* o.directions: the current field */
    struct ap_topology topo;
    unsigned char *side; /* nv: square sides of boundary vertices */
    double *uv_boundary; /* 2nv: boundary UVs, interior 0 */
    int corners[4];
    struct ap_mesh_terms terms;
    /* One earlier field kept by ap_plan_keep_field(): its terms (A only when
     * the scheme recomputes A per field) and its directions. */
    struct ap_mesh_terms kept;
    const double *kept_directions;
    bool keep_next;
    double *alpha; /* ring_start[nv] */
    struct ap_solver *solver;
    bool coarse; /* a search step: looser solve, no distortion figures */
    double validate_ms, terms_ms;
};

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

static void clear_error(struct ap_error *err)
{
    if (err) {
        err->status = AP_OK;
        err->element = -1;
        err->detail[0] = '\0';
    }
}

void ap_plan_set_coarse(struct ap_plan *p, bool coarse)
{
    p->coarse = coarse;
    ap_solver_set_tolerance(p->solver, coarse ? AP_PLAN_COARSE_RTOL : 0.0);
}

void ap_plan_free(struct ap_plan *p)
{
    if (!p)
        return;
    ap_solver_free(p->solver);
    free(p->alpha);
    free(p->terms.A);
    free(p->terms.B);
    free(p->terms.beta_max);
    free(p->kept.A);
    free(p->kept.B);
    free(p->kept.beta_max);
    free(p->uv_boundary);
    free(p->side);
    ap_topology_free(&p->topo);
    free(p);
}

static enum ap_status allocate_plan(struct ap_plan *p, struct ap_error *err)
{
    size_t nv = (size_t)p->m->nv, nh = (size_t)p->topo.ring_start[nv] + 1;
    p->side = calloc(nv, 1);
    p->uv_boundary = calloc(2 * nv, sizeof *p->uv_boundary);
    p->terms.A = malloc(nh * sizeof *p->terms.A);
    p->terms.beta_max = malloc(nv * sizeof *p->terms.beta_max);
    p->alpha = malloc(nh * sizeof *p->alpha);
    if (ap_scheme_uses_stretch(p->o.scheme))
        p->terms.B = malloc(nh * sizeof *p->terms.B);
    if (!p->side || !p->uv_boundary || !p->terms.A || !p->terms.beta_max || !p->alpha ||
        (ap_scheme_uses_stretch(p->o.scheme) && !p->terms.B))
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory for %d vertices", p->m->nv);
    return AP_OK;
}

enum ap_status ap_plan_create(const struct ap_mesh *m, const struct ap_options *o,
                              struct ap_plan **out, struct ap_error *err)
{
    struct ap_plan *p = NULL;
    double t0 = now_ms();
    enum ap_status st;

    clear_error(err);
    if (!out)
        return ap_error_set(err, AP_EINVAL, -1, "no plan to fill");
    *out = NULL;
    if (!m || !o)
        return ap_error_set(err, AP_EINVAL, -1, "no %s", !m ? "mesh" : "options");
    st = ap_options_check(m, o, err);
    if (st != AP_OK)
        return st;
    p = calloc(1, sizeof *p);
    if (!p)
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory for the plan");
    p->m = m;
    p->o = *o;
    st = ap_topology_build(m, &p->topo, err);
    if (st != AP_OK)
        goto fail;
    st = allocate_plan(p, err);
    if (st != AP_OK)
        goto fail;
    st = ap_boundary_to_square(m, &p->topo, o->has_corners ? o->corners : NULL, p->uv_boundary,
                               p->side, p->corners, err);
    if (st != AP_OK)
        goto fail;
    double t1 = now_ms();
    p->validate_ms = t1 - t0;
    st = ap_mesh_terms(m, &p->topo, o->directions, o->scheme, false, o->exec, &p->terms, err);
    if (st != AP_OK)
        goto fail;
    st = ap_solver_create(&p->topo, o->solver, &p->solver, err);
    if (st != AP_OK)
        goto fail;
    p->terms_ms = now_ms() - t1;
    *out = p;
    return AP_OK;
fail:
    ap_plan_free(p);
    return st;
}

void ap_plan_keep_field(struct ap_plan *p)
{
    p->keep_next = true;
}

static void swap_terms(double **a, double **b)
{
    double *t = *a;
    *a = *b;
    *b = t;
}

/* The kept field becomes the current one and the current one is kept. */
static void restore_kept(struct ap_plan *p)
{
    if (p->kept.A)
        swap_terms(&p->terms.A, &p->kept.A);
    swap_terms(&p->terms.B, &p->kept.B);
    swap_terms(&p->terms.beta_max, &p->kept.beta_max);
    const double *d = p->o.directions;
    p->o.directions = p->kept_directions;
    p->kept_directions = d;
}

/* old: the terms the new field replaced (A NULL when shared). Kept when
 * ap_plan_keep_field() asked for it, else freed. */
static void retire_terms(struct ap_plan *p, struct ap_mesh_terms *old, const double *directions)
{
    if (p->keep_next) {
        free(p->kept.A);
        free(p->kept.B);
        free(p->kept.beta_max);
        p->kept = *old;
        p->kept_directions = directions;
        p->keep_next = false;
    } else {
        free(old->A);
        free(old->B);
        free(old->beta_max);
    }
}

enum ap_status ap_plan_set_field(struct ap_plan *p, const double *directions, struct ap_error *err)
{
    size_t nv = (size_t)p->m->nv, nh = (size_t)p->topo.ring_start[nv] + 1;
    bool field_only = ap_scheme_uses_stretch(p->o.scheme);
    double t0 = now_ms();

    clear_error(err);
    if (directions && directions == p->kept_directions) {
        restore_kept(p);
        p->terms_ms = now_ms() - t0;
        return AP_OK;
    }
    enum ap_status st = ap_directions_check(p->m, directions, err);
    if (st != AP_OK)
        return st;
    /* Stretch schemes reread A (A_iso) and rewrite it unchanged: shared. */
    struct ap_mesh_terms fresh = {field_only ? p->terms.A : malloc(nh * sizeof *fresh.A),
                                  field_only ? malloc(nh * sizeof *fresh.B) : NULL,
                                  malloc(nv * sizeof *fresh.beta_max)};
    if (!fresh.A || (field_only && !fresh.B) || !fresh.beta_max)
        st = ap_error_set(err, AP_ENOMEM, -1, "out of memory for a new direction field");
    else
        st = ap_mesh_terms(p->m, &p->topo, directions, p->o.scheme, field_only, p->o.exec, &fresh,
                           err);
    if (st != AP_OK) {
        if (!field_only)
            free(fresh.A);
        free(fresh.B);
        free(fresh.beta_max);
        return st;
    }
    struct ap_mesh_terms old = {field_only ? NULL : p->terms.A, p->terms.B, p->terms.beta_max};
    p->terms = fresh;
    /* A buffer refilled in place is not the field it held: not restorable. */
    retire_terms(p, &old, p->o.directions == directions ? NULL : p->o.directions);
    p->o.directions = directions;
    p->terms_ms = now_ms() - t0;
    return AP_OK;
}

void ap_plan_setup_ms(const struct ap_plan *p, double *validate, double *terms)
{
    *validate = p->validate_ms;
    *terms = p->terms_ms;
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

/* The result's header and arrays before the solve. */
static enum ap_status start_result(const struct ap_plan *p, double beta, struct ap_result *res,
                                   struct ap_error *err)
{
    size_t nv = (size_t)p->m->nv;
    res->scheme = p->o.scheme;
    res->beta = beta;
    res->clamp_factor = p->o.clamp_factor;
    res->nv = p->m->nv;
    res->nf = p->m->nf;
    res->n_interior = p->topo.n_interior;
    res->n_boundary = p->topo.n_boundary;
    memcpy(res->corners, p->corners, sizeof res->corners);
    res->uv = malloc(2 * nv * sizeof *res->uv);
    res->beta_max = malloc(nv * sizeof *res->beta_max);
    res->beta_eff = malloc(nv * sizeof *res->beta_eff);
    if (!res->uv || !res->beta_max || !res->beta_eff)
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory for %d vertices", p->m->nv);
    memcpy(res->uv, p->uv_boundary, 2 * nv * sizeof *res->uv);
    memcpy(res->beta_max, p->terms.beta_max, nv * sizeof *res->beta_max);
    return AP_OK;
}

/* The four measurements of a solved result are independent (each reads the
 * UVs and writes its own part of the result): tasks on the executor. */
#define MEASURE_SPLIT_VERTICES 20000

struct measure_job {
    const struct ap_plan *p;
    struct ap_result *res;
    enum ap_status st[4];
    struct ap_error err[4];
};

static void measure_task(void *arg, int i)
{
    struct measure_job *job = arg;
    const struct ap_plan *p = job->p;
    struct ap_result *res = job->res;
    struct ap_error *err = &job->err[i];
    double t0 = now_ms();

    job->st[i] = AP_OK;
    switch (i) {
    case 0: /* the grid first: the longest task */
        if (p->o.grid_rows > 0)
            job->st[i] =
                ap_remesh_grid(p->m, res->uv, p->o.grid_rows, p->o.grid_cols, &res->grid, err);
        res->ms.remesh = now_ms() - t0;
        break;
    case 1:
        job->st[i] = ap_validity_check(p->m, res->uv, p->side, &res->validity);
        if (job->st[i] != AP_OK)
            ap_error_set(err, job->st[i], -1, "out of memory while checking validity");
        break;
    case 2: /* a search step ranks grids only */
        if (p->coarse)
            res->distortion = (struct ap_distortion){NAN, NAN, NAN, NAN, NAN, NAN};
        else
            ap_distortion_measure(p->m, res->uv, p->o.directions, &res->distortion);
        break;
    default:
        job->st[i] = summarize_betas(res, err);
        break;
    }
}

/* Validity, distortion, β statistics and the grid of a solved result; the
 * first failure (in task order) is reported. */
static enum ap_status measure_result(const struct ap_plan *p, struct ap_result *res,
                                     struct ap_error *err)
{
    struct measure_job job;
    memset(&job, 0, sizeof job);
    job.p = p;
    job.res = res;
    /* Below MEASURE_SPLIT_VERTICES a thread costs more than the work. */
    bool split = p->m->nv >= MEASURE_SPLIT_VERTICES;
    ap_exec_for(split ? p->o.exec : NULL, 4, measure_task, &job);
    for (int i = 0; i < 4; i++) {
        if (job.st[i] != AP_OK) {
            if (err)
                *err = job.err[i];
            return job.st[i];
        }
    }
    return AP_OK;
}

enum ap_status ap_plan_run(struct ap_plan *p, double beta, struct ap_result *res,
                           struct ap_error *err)
{
    struct ap_solve_report rep;
    double t0 = now_ms(), t1;
    enum ap_status st;

    clear_error(err);
    if (!res)
        return ap_error_set(err, AP_EINVAL, -1, "no result to fill");
    memset(res, 0, sizeof *res);
    if (!p)
        return ap_error_set(err, AP_EINVAL, -1, "no plan");
    st = ap_beta_check(beta, err);
    if (st != AP_OK)
        return st;
    st = start_result(p, beta, res, err);
    if (st != AP_OK)
        goto fail;
    st = ap_mesh_combine(&p->topo, p->o.scheme, beta, p->o.clamp_factor, &p->terms, p->o.exec,
                         p->alpha, res->beta_eff, &res->negative_weights, err);
    if (st != AP_OK)
        goto fail;
    t1 = now_ms();
    res->ms.weights = t1 - t0;
    st = ap_solver_run(p->solver, p->alpha, res->uv, true, p->o.exec, &rep, err);
    if (st != AP_OK)
        goto fail;
    res->solver_name = rep.name;
    res->residual = rep.residual;
    res->solver_iterations = rep.iterations;
    res->ms.solve = now_ms() - t1;
    st = measure_result(p, res, err);
    if (st != AP_OK)
        goto fail;
    res->ms.total = now_ms() - t0;
    return AP_OK;
fail:
    ap_result_free(res);
    return st;
}

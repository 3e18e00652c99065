/*
 * sweep.c -- see sweep.h. Every candidate runs on the one plan (warm-started
 * from the previous solution) and is measured against the one reference;
 * the answered result is kept, the others freed as soon as they are
 * measured. Only exact (full) measurements are compared for the answer;
 * the search's coarse steps only steer it.
 */
#include "api/sweep.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "api/pipeline.h"
#include "core/field_error.h"
#include "core/plan.h"

struct sweep_ctx {
    struct api_request *r;
    struct api_solution *s;
    struct ap_plan *plan;
    struct ap_approx_ref *ref;
    double best_rms;
    /* auto on the error field: */
    double *vdist, *density, *h;
    struct ap_error_field_base *base; /* built once the density is known */
    double q, ramp;                   /* the field now in the plan; NaN: none yet */
    /* The first error field, kept in the plan (ap_plan_keep_field()) while
     * the search tries other quantiles, for its way back; NULL: none. */
    double *h_kept, kept_q, kept_ramp;
    struct ap_error core;
};

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

/* The grid's score: its forward RMS, or +inf when a face flipped (not a
 * bijection, never the answer). */
static double score(const struct ap_result *res, const struct ap_approx *a)
{
    return res->validity.flipped > 0 || !isfinite(a->rms) ? INFINITY : a->rms;
}

/* Records the run as a sweep entry; keeps it as the answer when it is exact
 * and better than the answer so far (ties: the earlier, lower β). */
static void record(struct sweep_ctx *c, double beta, bool coarse, struct ap_result *res,
                   const struct ap_approx *a)
{
    struct api_sweep *sw = &c->s->sweep;
    if (sw->n < API_SWEEP_ENTRIES) {
        struct api_sweep_entry *e = &sw->e[sw->n++];
        e->beta = beta;
        e->quantile = c->density ? c->q : NAN;
        e->ramp = c->density ? c->ramp : NAN;
        e->coarse = coarse;
        e->approx = *a;
        e->clamped = res->beta_max_stats.clamped;
        e->flipped = res->validity.flipped;
        e->along_field = res->distortion.along_field;
    }
    double rms = score(res, a);
    if (!coarse && (rms < c->best_rms || !c->s->res.uv)) {
        ap_result_free(&c->s->res);
        c->s->res = *res;
        c->s->approx = *a;
        c->s->has_approx = true;
        c->best_rms = rms;
        sw->best = sw->n - 1;
    } else {
        ap_result_free(res);
    }
}

/* One candidate: run the plan at beta, measure its grid. */
static enum ap_status run_at(struct sweep_ctx *c, double beta, bool coarse, double *vdist,
                             double *rms)
{
    struct ap_result res;
    struct ap_approx a;
    ap_plan_set_coarse(c->plan, coarse);
    enum ap_status st = ap_plan_run(c->plan, beta, &res, &c->core);
    if (st != AP_OK)
        return st;
    double t0 = now_ms();
    st = ap_approx_measure(c->ref, &res.grid, res.uv, coarse ? AP_APPROX_COARSE : AP_APPROX_FULL,
                           &a, vdist, &c->core);
    c->s->approx_ms += now_ms() - t0;
    if (st != AP_OK) {
        ap_result_free(&res);
        return st;
    }
    *rms = score(&res, &a);
    record(c, beta, coarse, &res, &a);
    return AP_OK;
}

static enum ap_status run_list(struct sweep_ctx *c)
{
    const struct api_value *b = api_request_value(c->r, API_P_BETA);
    int n = b->list ? b->nlist : 1;
    double rms;
    for (int i = 0; i < n; i++) {
        enum ap_status st = run_at(c, b->list ? b->list[i] : b->num, false, NULL, &rms);
        if (st != AP_OK)
            return st;
    }
    return AP_OK;
}

/* ------------------------------------------------------------ auto */

static void swap_fields(struct sweep_ctx *c)
{
    double *h = c->h, q = c->q, ramp = c->ramp;
    c->h = c->h_kept;
    c->q = c->kept_q;
    c->ramp = c->kept_ramp;
    c->h_kept = h;
    c->kept_q = q;
    c->kept_ramp = ramp;
}

/* Before the first change of error field: the plan keeps the current one,
 * whose buffer becomes h_kept (a spare takes its place). Only a speed-up:
 * without memory for the spare nothing is kept. */
static void keep_first_field(struct sweep_ctx *c, size_t nf)
{
    if (c->h_kept || isnan(c->q) || !(c->h_kept = malloc((3 * nf + 1) * sizeof *c->h)))
        return;
    ap_plan_keep_field(c->plan);
    swap_fields(c);
}

/* The error field at (q, ramp) into the plan, unless it is there already. */
static enum ap_status use_error_field(struct sweep_ctx *c, double q, double ramp)
{
    if (q == c->q && ramp == c->ramp)
        return AP_OK;
    if (c->h_kept && q == c->kept_q && ramp == c->kept_ramp) {
        swap_fields(c); /* the plan swaps its terms back alike */
        return ap_plan_set_field(c->plan, c->h, &c->core);
    }
    keep_first_field(c, (size_t)c->s->mesh.nf);
    struct ap_error_field_params fp = {q, ramp};
    enum ap_status st = AP_OK;
    if (!c->base)
        st = ap_error_field_base_build(&c->s->mesh, c->density, &c->base, &c->core);
    if (st == AP_OK)
        st = ap_error_field_make(c->base, &fp, c->h, &c->core);
    if (st == AP_OK)
        st = ap_plan_set_field(c->plan, c->h, &c->core);
    if (st == AP_OK) {
        c->q = q;
        c->ramp = ramp;
    }
    return st;
}

static enum ap_status evaluate(void *ctx, const struct ap_auto_point *p, bool coarse, double *rms,
                               struct ap_error *err)
{
    struct sweep_ctx *c = ctx;
    enum ap_status st = AP_OK;
    if (p->beta == 0.0) { /* the isotropic grid: measured before the search */
        *rms = c->s->sweep.iso_rms;
        return AP_OK;
    }
    if (c->density)
        st = use_error_field(c, p->quantile, p->ramp);
    if (st == AP_OK)
        st = run_at(c, p->beta, coarse, NULL, rms);
    if (st != AP_OK && err)
        *err = c->core;
    return st;
}

/* β = 0 first (exact; with the error field, its vertex distances make the
 * density), then the search. */
static enum ap_status run_auto(struct sweep_ctx *c)
{
    struct api_solution *s = c->s;
    size_t nv = (size_t)s->mesh.nv, nf = (size_t)s->mesh.nf;
    struct ap_auto_config cfg;
    struct ap_auto_point best;
    double best_rms;
    s->sweep.automatic = true;
    s->sweep.error_field = !s->field.present;
    if (s->sweep.error_field) {
        c->vdist = malloc((nv + 1) * sizeof *c->vdist);
        c->density = malloc((nf + 1) * sizeof *c->density);
        c->h = malloc((3 * nf + 1) * sizeof *c->h);
        if (!c->vdist || !c->density || !c->h)
            return ap_error_set(&c->core, AP_ENOMEM, -1, "out of memory for the error field");
    }
    enum ap_status st = run_at(c, 0.0, false, c->vdist, &s->sweep.iso_rms);
    if (st != AP_OK)
        return st;
    ap_auto_config_init(&cfg);
    if (c->density) {
        ap_face_error_density(&s->mesh, c->vdist, c->density);
    } else { /* the request's field: β's scale is its β_max (docs/conventions.md) */
        double m = s->res.beta_max_stats.median;
        cfg.nalt = 0;
        if (isfinite(m) && m > 0)
            cfg.beta_lo = m / 3, cfg.beta_hi = 300 * m;
    }
    struct ap_auto_ops ops = {c, evaluate};
    return ap_auto_search(&ops, &cfg, &best, &best_rms, NULL, &c->core);
}

/* ------------------------------------------------------------ the whole */

static bool check_request(struct api_request *r, struct api_error *err)
{
    const struct api_value *b = api_request_value(r, API_P_BETA);
    bool grid = api_request_value(r, API_P_GRID)->set;
    if ((b->flag || b->list) && (!grid || !api_request_value(r, API_P_APPROXIMATION)->flag))
        return api_fail(err, API_CODE_BAD_PARAMETER,
                        "beta: a list or auto chooses by the grid's approximation: give grid=RxC "
                        "(and not approximation=false)");
    if (b->flag && !ap_scheme_is_anisotropic(r->opts.scheme))
        return api_fail(err, API_CODE_BAD_PARAMETER,
                        "beta=auto needs a scheme with beta (clamped, anisotropic, conservative)");
    return true;
}

/* The plan's own cost, counted in the answered result's timing. */
static void add_setup_time(struct sweep_ctx *c)
{
    double validate, terms;
    ap_plan_setup_ms(c->plan, &validate, &terms);
    c->s->res.ms.validate += validate;
    c->s->res.ms.weights += terms;
    c->s->res.ms.total += validate + terms;
}

static enum ap_status build_ref(struct sweep_ctx *c)
{
    double t0 = now_ms();
    enum ap_status st =
        ap_approx_ref_build(&c->s->mesh, AP_APPROX_SAMPLES, AP_APPROX_COARSE_SAMPLES,
                            AP_APPROX_SEED, &c->ref, &c->core);
    c->s->approx_ms += now_ms() - t0;
    return st;
}

/* One β: the plan (matrix, hierarchy) is freed before the reference is
 * built, so the two never take memory at once (docs/PERF.md: fresh memory
 * is the costliest thing a run does). */
static enum ap_status run_single(struct sweep_ctx *c, bool measure)
{
    struct api_solution *s = c->s;
    enum ap_status st = ap_plan_run(c->plan, c->r->opts.beta, &s->res, &c->core);
    if (st != AP_OK || !measure)
        return st;
    add_setup_time(c);
    ap_plan_free(c->plan);
    c->plan = NULL;
    if ((st = build_ref(c)) != AP_OK)
        return st;
    double t0 = now_ms();
    st = ap_approx_measure(c->ref, &s->res.grid, s->res.uv, AP_APPROX_FULL, &s->approx, NULL,
                           &c->core);
    s->approx_ms += now_ms() - t0;
    s->has_approx = st == AP_OK;
    return st;
}

bool api_sweep_solve(struct api_request *r, struct api_solution *s, struct api_error *err)
{
    struct sweep_ctx c = {.r = r, .s = s, .best_rms = INFINITY, .q = NAN, .ramp = NAN};
    double t0 = now_ms();
    if (!check_request(r, err))
        return false;
    const struct api_value *b = api_request_value(r, API_P_BETA);
    bool measure = r->opts.grid_rows > 0 && api_request_value(r, API_P_APPROXIMATION)->flag;
    bool single = !b->flag && !b->list;
    enum ap_status st = ap_plan_create(&s->mesh, &r->opts, &c.plan, &c.core);
    if (st == AP_OK && single)
        st = run_single(&c, measure);
    else if (st == AP_OK && (st = build_ref(&c)) == AP_OK)
        st = b->flag ? run_auto(&c) : run_list(&c);
    bool adopted = st != AP_OK || !c.density || s->res.beta == 0 ||
                   api_field_adopt(&s->field, &s->mesh, c.h, "error", err);
    if (st == AP_OK && c.plan)
        add_setup_time(&c);
    s->sweep.ms = now_ms() - t0;
    ap_approx_ref_free(c.ref);
    ap_plan_free(c.plan);
    free(c.vdist);
    free(c.density);
    free(c.h);
    free(c.h_kept);
    ap_error_field_base_free(c.base);
    if (st != AP_OK || !adopted) {
        ap_result_free(&s->res);
        return st != AP_OK ? api_fail_core(err, &c.core) : false;
    }
    if (s->sweep.n == 1 && !s->sweep.automatic)
        s->sweep.n = 0; /* one β is no sweep */
    return true;
}

/*
 * test_plan.c -- the staged pipeline (core/plan.h), the solver paths and the
 * injected executor.
 *
 * agreement     every solver path (KLU, UMFPACK, AMG + BiCGStab), forced,
 *               gives the same UVs to 1e-8 (max |Δuv|) on the shared meshes
 *               and on generated patches of a few thousand vertices, at β = 0,
 *               at 10x the median β_max and with every vertex clamped at
 *               κ β_max (the most anisotropic matrix)
 * plans         ap_parameterize() = create + run; a sweep through one plan
 *               (warm starts, kept symbolic analysis) equals separate
 *               requests; ap_plan_set_field() equals a plan made with that
 *               field; a failed run or set_field leaves the plan usable
 * executor      a result does not depend on how the tasks are run (serial,
 *               reversed, the pthread executor), bit for bit
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/exec_pthreads.h"
#include "core/ap.h"
#include "core/exec.h"
#include "core/plan.h"
#include "tests/support/mesh_gen.h"
#include "tests/support/mesh_load.h"
#include "tests/support/testlib.h"

#define AGREEMENT 1e-8

static double max_diff(const double *a, const double *b, int n)
{
    double d = 0.0;
    for (int i = 0; i < n; i++)
        d = fmax(d, fabs(a[i] - b[i]));
    return d;
}

static bool same_doubles(const double *a, const double *b, int n)
{
    for (int i = 0; i < n; i++)
        if (!(a[i] == b[i] || (isnan(a[i]) && isnan(b[i]))))
            return false;
    return true;
}

/* The meshes of the agreement test: the shared ones and two generated
 * patches of about 3000 and 6000 vertices (the AMG path gets levels). */
struct corpus {
    struct test_mesh_set shared;
    struct test_mesh gen[2];
    double *field[8];
    int count;
};

static const struct test_mesh *corpus_mesh(const struct corpus *c, int k, const char **name)
{
    if (k < c->shared.count) {
        *name = c->shared.names[k];
        return &c->shared.meshes[k];
    }
    *name = k == c->shared.count ? "bumpy 3k" : "bumpy 6k";
    return &c->gen[k - c->shared.count];
}

static void corpus_load(struct corpus *c)
{
    memset(c, 0, sizeof *c);
    if (test_mesh_set_load(test_meshes_dir(), &c->shared) < 0)
        c->shared.count = 0;
    if (c->shared.count > 6)
        c->shared.count = 6;
    CHECK(test_mesh_bumpy_patch(3000, 11, &c->gen[0]) == 0, "out of memory");
    CHECK(test_mesh_bumpy_patch(6000, 12, &c->gen[1]) == 0, "out of memory");
    c->count = c->shared.count + 2;
    for (int k = 0; k < c->count; k++) {
        const char *name;
        c->field[k] = test_field_radial(corpus_mesh(c, k, &name), NULL, 1.0);
    }
}

static void corpus_free(struct corpus *c)
{
    for (int k = 0; k < c->count; k++)
        free(c->field[k]);
    free(c->gen[0].xyz);
    free(c->gen[0].tri);
    free(c->gen[1].xyz);
    free(c->gen[1].tri);
    test_mesh_set_free(&c->shared);
}

static bool solve_with(const struct ap_mesh *m, struct ap_options o, enum ap_solver_choice s,
                       struct ap_result *res, const char *what)
{
    struct ap_error err;
    o.solver = s;
    enum ap_status st = ap_parameterize(m, &o, res, &err);
    CHECK(st == AP_OK, "%s, solver %d: %s", what, (int)s, err.detail);
    return st == AP_OK;
}

/* One mesh at one β: KLU and AMG against UMFPACK. */
static void check_agreement(const struct ap_mesh *m, const struct ap_options *o, const char *what)
{
    struct ap_result ref, other;
    if (!solve_with(m, *o, AP_SOLVER_UMFPACK, &ref, what))
        return;
    CHECK(strstr(ref.solver_name, "UMFPACK") != NULL, "%s: ran %s", what, ref.solver_name);
    const enum ap_solver_choice paths[] = {AP_SOLVER_KLU, AP_SOLVER_AMG};
    const char *names[] = {"KLU", "AMG"};
    for (int q = 0; q < 2; q++) {
        if (!solve_with(m, *o, paths[q], &other, what))
            continue;
        double d = max_diff(ref.uv, other.uv, 2 * m->nv);
        CHECK(d <= AGREEMENT, "%s: %s differs from UMFPACK by %.3g", what, names[q], d);
        CHECK(strstr(other.solver_name, names[q]) != NULL, "%s: asked %s, ran %s", what, names[q],
              other.solver_name);
        CHECK(other.residual <= 1e-10, "%s: %s residual %.3g", what, names[q], other.residual);
        ap_result_free(&other);
    }
    ap_result_free(&ref);
}

static void test_paths_agree(void)
{
    struct corpus c;
    corpus_load(&c);
    for (int k = 0; k < c.count; k++) {
        const char *name;
        const struct test_mesh *tm = corpus_mesh(&c, k, &name);
        struct ap_mesh m = test_mesh_view(tm);
        struct ap_options o;
        struct ap_result probe;
        char what[128];
        ap_options_init(&o);
        o.directions = c.field[k];
        if (!solve_with(&m, o, AP_SOLVER_AUTO, &probe, name))
            continue;
        /* 0, the bench's 10x median β_max, and far above every κ β_max */
        double betas[3] = {0.0, 10.0 * probe.beta_max_stats.median, 1e3 * probe.beta_max_stats.max};
        ap_result_free(&probe);
        for (int b = 0; b < 3; b++) {
            o.beta = isfinite(betas[b]) ? betas[b] : 1e6;
            snprintf(what, sizeof what, "%s, beta %.3g", name, o.beta);
            check_agreement(&m, &o, what);
        }
    }
    corpus_free(&c);
}

/* A plan's run equals ap_parameterize(), and repeated runs give the same. */
static void test_parameterize_is_one_plan(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_bumpy_patch(2500, 5, &tm) == 0, "out of memory");
    double *h = test_field_radial(&tm, NULL, 1.0);
    struct ap_mesh m = test_mesh_view(&tm);
    struct ap_options o;
    ap_options_init(&o);
    o.directions = h;
    o.beta = 20.0;
    o.grid_rows = o.grid_cols = 9;
    struct ap_result a, b;
    struct ap_error err;
    struct ap_plan *p = NULL;
    CHECK(ap_parameterize(&m, &o, &a, &err) == AP_OK, "%s", err.detail);
    CHECK(ap_plan_create(&m, &o, &p, &err) == AP_OK, "%s", err.detail);
    for (int r = 0; r < 2 && p; r++) {
        CHECK(ap_plan_run(p, o.beta, &b, &err) == AP_OK, "%s", err.detail);
        CHECK(same_doubles(a.uv, b.uv, 2 * m.nv), "run %d: uv differ", r);
        CHECK(same_doubles(a.beta_eff, b.beta_eff, m.nv), "run %d: beta_eff differ", r);
        CHECK(same_doubles(a.beta_max, b.beta_max, m.nv), "run %d: beta_max differ", r);
        CHECK(same_doubles(a.grid.points, b.grid.points, 3 * 81), "run %d: grid differ", r);
        CHECK(a.beta_eff_stats.clamped == b.beta_eff_stats.clamped, "clamped count");
        CHECK(a.negative_weights == b.negative_weights, "negative weights");
        CHECK(a.validity.flipped == b.validity.flipped, "flipped");
        CHECK(a.distortion.stretch_l2 == b.distortion.stretch_l2, "stretch");
        CHECK(b.ms.validate == 0.0 && a.ms.validate > 0.0, "validate ms %g %g", a.ms.validate,
              b.ms.validate);
        ap_result_free(&b);
    }
    ap_plan_free(p);
    ap_result_free(&a);
    free(h);
    free(tm.xyz);
    free(tm.tri);
}

/* Sweeps on each path: one plan's runs equal separate requests. */
static void test_sweep_equals_separate(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_bumpy_patch(5000, 9, &tm) == 0, "out of memory");
    double *h = test_field_radial(&tm, NULL, 1.0);
    struct ap_mesh m = test_mesh_view(&tm);
    const double betas[] = {0.0, 5.0, 50.0, 5.0, 1e4};
    const enum ap_solver_choice paths[] = {AP_SOLVER_KLU, AP_SOLVER_UMFPACK, AP_SOLVER_AMG};
    for (int q = 0; q < 3; q++) {
        struct ap_options o;
        struct ap_plan *p = NULL;
        struct ap_error err;
        ap_options_init(&o);
        o.directions = h;
        o.solver = paths[q];
        CHECK(ap_plan_create(&m, &o, &p, &err) == AP_OK, "%s", err.detail);
        for (int b = 0; b < 5 && p; b++) {
            struct ap_result one, sep;
            o.beta = betas[b];
            CHECK(ap_plan_run(p, betas[b], &one, &err) == AP_OK, "%s", err.detail);
            CHECK(ap_parameterize(&m, &o, &sep, &err) == AP_OK, "%s", err.detail);
            double d = max_diff(one.uv, sep.uv, 2 * m.nv);
            /* direct paths: the same factorization, bit for bit; AMG: warm
             * started, so within the agreement bound */
            CHECK(q == 2 ? d <= AGREEMENT : d == 0.0, "path %d beta %g: sweep vs separate %.3g", q,
                  betas[b], d);
            CHECK(same_doubles(one.beta_eff, sep.beta_eff, m.nv), "beta_eff differ");
            ap_result_free(&one);
            ap_result_free(&sep);
        }
        ap_plan_free(p);
    }
    free(h);
    free(tm.xyz);
    free(tm.tri);
}

/* set_field = a plan made with that field; NULL removes it; a bad field is
 * refused and the old one kept; a bad β is refused and the plan runs on. */
static void test_set_field(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_bumpy_patch(1500, 3, &tm) == 0, "out of memory");
    double c2[3] = {0.4, -0.3, 0.0};
    double *h1 = test_field_radial(&tm, NULL, 1.0), *h2 = test_field_radial(&tm, c2, 0.5);
    struct ap_mesh m = test_mesh_view(&tm);
    const enum ap_scheme schemes[] = {AP_SCHEME_CLAMPED, AP_SCHEME_CONSERVATIVE, AP_SCHEME_FLOATER};
    for (int s = 0; s < 3; s++) {
        struct ap_options o;
        struct ap_plan *p = NULL;
        struct ap_result a, b;
        struct ap_error err;
        ap_options_init(&o);
        o.scheme = schemes[s];
        o.directions = h1;
        CHECK(ap_plan_create(&m, &o, &p, &err) == AP_OK, "%s", err.detail);
        if (!p)
            continue;
        CHECK(ap_plan_set_field(p, h2, &err) == AP_OK, "%s", err.detail);
        h1[3 * 7 + 1] = NAN;
        CHECK(ap_plan_set_field(p, h1, &err) == AP_EDIRECTIONS && err.element == 7, "NaN field: %s",
              err.detail);
        h1[3 * 7 + 1] = 0.0;
        CHECK(ap_plan_run(p, -1.0, &a, &err) == AP_EINVAL, "negative beta accepted");
        CHECK(ap_plan_run(p, 3.0, &a, &err) == AP_OK, "%s", err.detail);
        o.directions = h2;
        o.beta = 3.0;
        CHECK(ap_parameterize(&m, &o, &b, &err) == AP_OK, "%s", err.detail);
        CHECK(same_doubles(a.uv, b.uv, 2 * m.nv), "scheme %d: set_field uv differ", s);
        CHECK(same_doubles(a.beta_max, b.beta_max, m.nv), "scheme %d: beta_max differ", s);
        ap_result_free(&a);
        ap_result_free(&b);
        CHECK(ap_plan_set_field(p, NULL, &err) == AP_OK, "%s", err.detail);
        CHECK(ap_plan_run(p, 3.0, &a, &err) == AP_OK, "%s", err.detail);
        o.directions = NULL;
        CHECK(ap_parameterize(&m, &o, &b, &err) == AP_OK, "%s", err.detail);
        CHECK(same_doubles(a.uv, b.uv, 2 * m.nv), "scheme %d: no-field uv differ", s);
        ap_result_free(&a);
        ap_result_free(&b);
        ap_plan_free(p);
    }
    free(h1);
    free(h2);
    free(tm.xyz);
    free(tm.tri);
}

/* Runs p at beta 3 and compares with ap_parameterize() on field h. */
static void check_run_equals_field(struct ap_plan *p, const struct ap_mesh *m, struct ap_options o,
                                   const double *h, const char *what)
{
    struct ap_result a, b;
    struct ap_error err;
    o.directions = h;
    o.beta = 3.0;
    CHECK(ap_plan_run(p, 3.0, &a, &err) == AP_OK, "%s: %s", what, err.detail);
    CHECK(ap_parameterize(m, &o, &b, &err) == AP_OK, "%s: %s", what, err.detail);
    CHECK(same_doubles(a.uv, b.uv, 2 * m->nv) && same_doubles(a.beta_max, b.beta_max, m->nv),
          "%s: the kept field's result differs", what);
    ap_result_free(&a);
    ap_result_free(&b);
}

/* keep_field: back to the kept field without recomputing it, and the
 * field it replaces is kept in turn. */
static void test_kept_field(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_bumpy_patch(1500, 3, &tm) == 0, "out of memory");
    double c2[3] = {0.4, -0.3, 0.0}, c3[3] = {-0.5, 0.2, 0.0};
    double *h1 = test_field_radial(&tm, NULL, 1.0), *h2 = test_field_radial(&tm, c2, 0.5),
           *h3 = test_field_radial(&tm, c3, 2.0);
    struct ap_mesh m = test_mesh_view(&tm);
    const enum ap_scheme schemes[] = {AP_SCHEME_CLAMPED, AP_SCHEME_FLOATER};
    for (int s = 0; s < 2; s++) {
        struct ap_options o;
        struct ap_plan *p = NULL;
        struct ap_error err;
        ap_options_init(&o);
        o.scheme = schemes[s];
        o.directions = h1;
        CHECK(ap_plan_create(&m, &o, &p, &err) == AP_OK, "%s", err.detail);
        if (!p)
            continue;
        ap_plan_keep_field(p);
        CHECK(ap_plan_set_field(p, h2, &err) == AP_OK, "%s", err.detail);
        CHECK(ap_plan_set_field(p, h3, &err) == AP_OK, "%s", err.detail);
        check_run_equals_field(p, &m, o, h3, "h3");
        CHECK(ap_plan_set_field(p, h1, &err) == AP_OK, "%s", err.detail);
        check_run_equals_field(p, &m, o, h1, "h1, restored");
        CHECK(ap_plan_set_field(p, h3, &err) == AP_OK, "%s", err.detail);
        check_run_equals_field(p, &m, o, h3, "h3, restored in turn");
        ap_plan_free(p);
    }
    free(h1);
    free(h2);
    free(h3);
    free(tm.xyz);
    free(tm.tri);
}

/* An executor that runs the tasks last to first, in the calling thread. */
static void reversed_for(void *ctx, int ntasks, void (*task)(void *arg, int i), void *arg)
{
    (void)ctx;
    for (int i = ntasks - 1; i >= 0; i--)
        task(arg, i);
}

static void test_executor_invariance(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_bumpy_patch(30000, 21, &tm) == 0, "out of memory");
    double *h = test_field_radial(&tm, NULL, 1.0);
    struct ap_mesh m = test_mesh_view(&tm);
    struct ap_exec reversed = {NULL, 3, reversed_for};
    struct api_exec_pthreads threads;
    api_exec_pthreads_init(&threads, 2);
    const struct ap_exec *execs[] = {&reversed, &threads.exec};
    struct ap_options o;
    struct ap_result ref, r;
    struct ap_error err;
    ap_options_init(&o);
    o.directions = h;
    o.beta = 30.0;
    o.solver = AP_SOLVER_AMG;
    CHECK(ap_parameterize(&m, &o, &ref, &err) == AP_OK, "%s", err.detail);
    CHECK(ref.solver_iterations > 0, "AMG ran no iteration");
    for (int e = 0; e < 2; e++) {
        o.exec = execs[e];
        CHECK(ap_parameterize(&m, &o, &r, &err) == AP_OK, "%s", err.detail);
        CHECK(same_doubles(ref.uv, r.uv, 2 * m.nv), "executor %d: uv differ", e);
        CHECK(same_doubles(ref.beta_eff, r.beta_eff, m.nv), "executor %d: beta_eff differ", e);
        CHECK(ref.negative_weights == r.negative_weights, "executor %d: negative count", e);
        ap_result_free(&r);
    }
    ap_result_free(&ref);
    free(h);
    free(tm.xyz);
    free(tm.tri);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"KLU, UMFPACK and AMG agree to 1e-8 on every mesh, at beta 0, 10x median and all clamped",
         test_paths_agree},
        {"ap_parameterize is one plan run; repeated runs give the same",
         test_parameterize_is_one_plan},
        {"a sweep through one plan equals separate requests, on every path",
         test_sweep_equals_separate},
        {"set_field equals a plan made with that field; bad input leaves the plan usable",
         test_set_field},
        {"a kept field comes back as it was, and keeps the one it replaces", test_kept_field},
        {"results do not depend on how the executor runs the tasks", test_executor_invariance},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

/*
 * test_api_sweep.c -- β sweeps and beta=auto through the request pipeline
 * (issue 10 §4): a sweep's entries are the separate solves' figures and its
 * answer is the best of them; auto is never worse than β = 0 on any of the
 * repository's real meshes; what a sweep or auto needs is refused without it.
 */
#include "api/pipeline.h"
#include "tests/support/mesh_load.h"
#include "tests/support/testlib.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A request for mesh text with the given query-style parameters. */
static bool solve(const char *mesh, size_t len, const char *const *params, struct api_request *r,
                  struct api_solution *s, struct api_error *e)
{
    api_request_init(r);
    if (!api_request_read_mesh(r, mesh, len, false, e))
        return false;
    for (int i = 0; params[i]; i += 2)
        if (!api_request_set_param(r, params[i], params[i + 1], API_IN_QUERY, e))
            return false;
    return api_solve(r, NULL, NULL, s, e);
}

static char *example(size_t *len)
{
    return test_read_file("examples/patch.obj", len);
}

static void test_sweep_equals_separate_solves(void)
{
    size_t len;
    char *mesh = example(&len), *dirs = test_read_file("examples/directions.txt", NULL);
    CHECK(mesh && dirs, "examples");
    if (!mesh || !dirs)
        return;
    static const char *const betas[] = {"0", "3", "30", "300"};
    const char *sweep[] = {"beta", "0,3,30,300", "grid", "16x16", "directions", dirs, NULL};
    struct api_request r;
    struct api_solution s;
    struct api_error e;
    CHECK(solve(mesh, len, sweep, &r, &s, &e), "sweep: %s", e.detail);
    CHECK(s.sweep.n == 4 && !s.sweep.automatic, "%d entries", s.sweep.n);
    double best = INFINITY;
    for (int i = 0; i < s.sweep.n && i < 4; i++) {
        const char *one[] = {"beta", betas[i], "grid", "16x16", "directions", dirs, NULL};
        struct api_request r1;
        struct api_solution s1;
        CHECK(solve(mesh, len, one, &r1, &s1, &e), "beta %s: %s", betas[i], e.detail);
        const struct api_sweep_entry *x = &s.sweep.e[i];
        CHECK(x->beta == atof(betas[i]), "entry %d is beta %g", i, x->beta);
        CHECK(fabs(x->approx.rms - s1.approx.rms) <= 1e-9 * s1.approx.rms &&
                  fabs(x->approx.max_back - s1.approx.max_back) <= 1e-9 * s1.approx.max_back,
              "beta %s: rms %.17g vs %.17g", betas[i], x->approx.rms, s1.approx.rms);
        CHECK(x->clamped == s1.res.beta_max_stats.clamped && x->flipped == s1.res.validity.flipped,
              "beta %s: clamped %d vs %d", betas[i], x->clamped, s1.res.beta_max_stats.clamped);
        if (i == s.sweep.best) {
            double worst = 0;
            for (int k = 0; k < 2 * s.res.nv; k++)
                worst = fmax(worst, fabs(s.res.uv[k] - s1.res.uv[k]));
            CHECK(worst <= 1e-8 && s.res.beta == x->beta, "the answer is beta %s's: %.3g", betas[i],
                  worst);
        }
        best = fmin(best, s1.res.validity.flipped ? INFINITY : s1.approx.rms);
        api_solution_free(&s1);
        api_request_free(&r1);
    }
    CHECK(s.approx.rms == best, "answered rms %.17g, best %.17g", s.approx.rms, best);
    api_solution_free(&s);
    api_request_free(&r);
    free(mesh);
    free(dirs);
}

/* auto keeps β = 0 as a candidate: never a worse grid than the isotropic. */
static void test_auto_never_worse(void)
{
    struct test_mesh_set set;
    int n = test_mesh_set_load(test_meshes_dir(), &set);
    CHECK(n > 0, "no meshes under %s", test_meshes_dir());
    for (int i = 0; i < n; i++) {
        char path[600];
        size_t len;
        snprintf(path, sizeof path, "%s/%s", test_meshes_dir(), set.names[i]);
        char *mesh = test_read_file(path, &len);
        const char *p[] = {"beta", "auto", "grid", "12x12", NULL};
        struct api_request r;
        struct api_solution s;
        struct api_error e;
        bool ok = mesh && solve(mesh, len, p, &r, &s, &e);
        CHECK(ok, "%s: %s", set.names[i], ok ? "" : e.detail);
        if (ok) {
            CHECK(s.sweep.automatic && s.approx.rms <= s.sweep.iso_rms,
                  "%s: auto %.6g > isotropic %.6g", set.names[i], s.approx.rms, s.sweep.iso_rms);
            CHECK(s.res.validity.flipped == 0, "%s: the answer flips", set.names[i]);
            printf("# %s: auto / isotropic = %.3f at beta %.3g\n", set.names[i],
                   s.approx.rms / s.sweep.iso_rms, s.res.beta);
            api_solution_free(&s);
        }
        api_request_free(&r);
        free(mesh);
    }
    test_mesh_set_free(&set);
}

static void test_refused(void)
{
    size_t len;
    char *mesh = example(&len);
    static const char *const cases[][7] = {
        {"beta", "0,10", NULL},
        {"beta", "auto", NULL},
        {"beta", "auto", "grid", "8x8", "scheme", "floater", NULL},
    };
    for (size_t i = 0; mesh && i < sizeof cases / sizeof cases[0]; i++) {
        struct api_request r;
        struct api_solution s;
        struct api_error e;
        memset(&e, 0, sizeof e);
        CHECK(!solve(mesh, len, cases[i], &r, &s, &e) && e.code == API_CODE_BAD_PARAMETER,
              "case %zu: %s", i, api_error_code(&e));
        api_request_free(&r);
    }
    /* the list's own syntax: too long, empty item, out of bounds */
    char many[512] = "0";
    for (int k = 1; k <= API_SWEEP_MAX; k++)
        snprintf(many + strlen(many), sizeof many - strlen(many), ",%d", k);
    static const char *const bad[] = {"0,,1", "0,1,", "0,-1", "1,nan"};
    struct api_request r;
    struct api_error e;
    api_request_init(&r);
    CHECK(!api_request_set_param(&r, "beta", many, API_IN_QUERY, &e), "33 values");
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        CHECK(!api_request_set_param(&r, "beta", bad[i], API_IN_QUERY, &e), "%s", bad[i]);
    api_request_free(&r);
    free(mesh);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"a sweep's entries are the separate solves'; its answer is the best",
         test_sweep_equals_separate_solves},
        {"beta=auto is never worse than beta = 0 on the repository's meshes",
         test_auto_never_worse},
        {"a list or auto without a grid, auto without a beta scheme, bad lists: refused",
         test_refused},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

/*
 * test_hermitian_solve.c -- the field systems' solvers (core/hermitian_solve.c,
 * core/hermitian_amg.c): multigrid CG and CHOLMOD give the same solution of
 * the same connection-Laplacian problems, and a singular system is refused.
 */
#include <math.h>
#include <stdlib.h>

#include "core/hermitian_solve.h"
#include "core/line_field.h"
#include "tests/support/mesh_gen.h"
#include "tests/support/testlib.h"

struct problem {
    struct test_mesh m;
    struct ap_topology t;
    struct ap_face_graph g;
    double complex *d;
    double *mu;
    unsigned char *fixed;
};

static bool problem_build(int approx_nv, struct problem *p)
{
    struct ap_error err;
    if (test_mesh_bumpy_patch(approx_nv, 31, &p->m) != 0)
        return false;
    struct ap_mesh v = test_mesh_view(&p->m);
    if (ap_topology_build(&v, &p->t, &err) != AP_OK ||
        ap_face_graph_build(&v, &p->t, &p->g, &err) != AP_OK)
        return false;
    int nf = p->m.nf;
    p->d = malloc(sizeof(double complex) * nf);
    p->mu = malloc(sizeof(double) * nf);
    p->fixed = calloc((size_t)nf, 1);
    struct test_rng r;
    test_rng_seed(&r, 3);
    for (int f = 0; f < nf; f++) {
        double a = test_rng_range(&r, 0.0, 6.283185307179586);
        p->d[f] = cos(a) + I * sin(a);
        p->mu[f] = 0.05 * p->g.mean_weight;
        p->fixed[f] = f % 13 == 0;
    }
    return true;
}

static void problem_free(struct problem *p)
{
    ap_face_graph_free(&p->g);
    ap_topology_free(&p->t);
    test_mesh_free(&p->m);
    free(p->d);
    free(p->mu);
    free(p->fixed);
}

/* Solves q with CHOLMOD and with multigrid CG; returns max |difference| / max |x|. */
static double compare(struct ap_section_problem q, int nf)
{
    double complex *a = malloc(sizeof(double complex) * nf),
                   *b = malloc(sizeof(double complex) * nf);
    struct ap_error err;
    q.direct_max = 1 << 30;
    CHECK(ap_section_minimize(&q, a, &err) == AP_OK, "direct: %s", err.detail);
    q.direct_max = 1;
    CHECK(ap_section_minimize(&q, b, &err) == AP_OK, "multigrid: %s", err.detail);
    double diff = 0.0, size = 0.0;
    for (int f = 0; f < nf; f++) {
        diff = fmax(diff, cabs(a[f] - b[f]));
        size = fmax(size, cabs(a[f]));
    }
    free(a);
    free(b);
    return diff / size;
}

static void test_multigrid_and_cholesky_agree(void)
{
    struct problem p;
    CHECK(problem_build(3000, &p), "build");
    int nf = p.m.nf;
    struct ap_section_problem soft = {.g = &p.g, .transport = true, .mu = p.mu, .d = p.d};
    struct ap_section_problem hard = {.g = &p.g, .transport = true, .fixed = p.fixed, .d = p.d};
    struct ap_section_problem scalar = {.g = &p.g, .transport = false, .fixed = p.fixed, .d = p.d};
    double e1 = compare(soft, nf), e2 = compare(hard, nf), e3 = compare(scalar, nf);
    CHECK(e1 < 1e-6 && e2 < 1e-6 && e3 < 1e-6, "relative differences %g %g %g", e1, e2, e3);
    problem_free(&p);
}

static void test_an_indefinite_system_is_refused(void)
{
    /* [[1, 2], [2, 1]]: eigenvalues 3 and -1 */
    const int ptr[] = {0, 2, 4}, col[] = {0, 1, 0, 1};
    const double complex val[] = {1.0, 2.0, 2.0, 1.0}, b[] = {1.0, 0.0};
    struct ap_hermitian H = {2, ptr, col, val};
    for (int dm = 0; dm < 2; dm++) {
        double complex x[2] = {0.0, 0.0};
        struct ap_error err;
        CHECK(ap_hermitian_solve(&H, dm == 0, b, x, dm ? 1 : 100, NULL, &err) == AP_ESOLVE &&
                  x[0] == 0.0,
              "%s: %s", dm ? "multigrid" : "direct", ap_status_code(err.status));
    }
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"multigrid CG and Cholesky give the same solution", test_multigrid_and_cholesky_agree},
        {"an indefinite system is refused (AP_ESOLVE)", test_an_indefinite_system_is_refused},
    };
    return test_main(argc, argv, cases, sizeof cases / sizeof cases[0]);
}

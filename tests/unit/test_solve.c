/*
 * test_solve.c -- the interior solve [G §2], [N]: one factorization (KLU for
 * small systems, UMFPACK above) reproduces what convex-combination weights
 * must reproduce, reports its residual, and refuses a singular system with
 * AP_ESOLVE.
 *
 * The topology is built here from a small flat grid (topology.c is tested on
 * its own); weights are mean-value coordinates (Floater 2003), which are
 * positive and reproduce linear functions on any planar triangulation, so
 * with the boundary at its own positions the interior must come back at its
 * own positions.
 */
#include "core/solve.h"
#include "tests/support/mesh_gen.h"
#include "tests/support/testlib.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Rings from faces by chaining (v, a, b) fans. */
static void grid_topology(int nv, int nf, const int *tri, struct ap_topology *t)
{
    memset(t, 0, sizeof *t);
    t->nv = nv;
    t->nf = nf;
    int *deg = calloc((size_t)nv + 1, sizeof(int));
    for (int f = 0; f < 3 * nf; f++)
        deg[tri[f]]++;
    int *fs = malloc(sizeof(int) * ((size_t)nv + 1));
    fs[0] = 0;
    for (int v = 0; v < nv; v++)
        fs[v + 1] = fs[v] + deg[v];
    int *fl = malloc(sizeof(int) * (size_t)fs[nv]);
    int *fill = calloc((size_t)nv, sizeof(int));
    for (int f = 0; f < nf; f++)
        for (int c = 0; c < 3; c++) {
            int v = tri[3 * f + c];
            fl[fs[v] + fill[v]++] = f;
        }
    t->is_boundary = calloc((size_t)nv, sizeof(bool));
    t->ring_start = malloc(sizeof(int) * ((size_t)nv + 1));
    t->ring_vert = malloc(sizeof(int) * (size_t)(fs[nv] + nv));
    t->ring_face = malloc(sizeof(int) * (size_t)(fs[nv] + nv));
    int pos = 0;
    for (int v = 0; v < nv; v++) {
        int n = deg[v];
        int *A = malloc(sizeof(int) * (size_t)n), *B = malloc(sizeof(int) * (size_t)n),
            *F = malloc(sizeof(int) * (size_t)n), *used = calloc((size_t)n, sizeof(int));
        for (int k = 0; k < n; k++) {
            int f = fl[fs[v] + k];
            const int *q = tri + 3 * f;
            int c = q[0] == v ? 0 : q[1] == v ? 1 : 2;
            A[k] = q[(c + 1) % 3];
            B[k] = q[(c + 2) % 3];
            F[k] = f;
        }
        /* start: a face whose A is no face's B (boundary), else face 0 */
        int s0 = 0;
        for (int k = 0; k < n; k++) {
            int found = 0;
            for (int m = 0; m < n; m++)
                if (B[m] == A[k])
                    found = 1;
            if (!found) {
                s0 = k;
                t->is_boundary[v] = true;
            }
        }
        t->ring_start[v] = pos;
        int cur = s0;
        for (int k = 0; k < n; k++) {
            used[cur] = 1;
            t->ring_vert[pos] = A[cur];
            t->ring_face[pos] = F[cur];
            pos++;
            int nxt = -1;
            for (int m = 0; m < n; m++)
                if (!used[m] && A[m] == B[cur])
                    nxt = m;
            if (nxt < 0) {
                if (t->is_boundary[v]) {
                    t->ring_vert[pos] = B[cur];
                    t->ring_face[pos] = -1;
                    pos++;
                }
                break;
            }
            cur = nxt;
        }
        free(A);
        free(B);
        free(F);
        free(used);
    }
    t->ring_start[nv] = pos;
    t->interior_index = malloc(sizeof(int) * (size_t)nv);
    t->interior_vertex = malloc(sizeof(int) * (size_t)nv);
    for (int v = 0; v < nv; v++) {
        if (t->is_boundary[v]) {
            t->interior_index[v] = -1;
            t->n_boundary++;
        } else {
            t->interior_vertex[t->n_interior] = v;
            t->interior_index[v] = t->n_interior++;
        }
    }
    free(deg);
    free(fs);
    free(fl);
    free(fill);
}

static void grid_topology_free(struct ap_topology *t)
{
    free(t->ring_start);
    free(t->ring_vert);
    free(t->ring_face);
    free(t->is_boundary);
    free(t->interior_index);
    free(t->interior_vertex);
    free(t->loop);
}

/* Mean-value weights (Floater 2003) from planar positions xyz[.,0..1] for
 * interior vertices; positive, sum to 1, reproduce linear functions. */
static double *grid_mvc(const struct ap_topology *t, const double *xyz)
{
    double *al = calloc((size_t)t->ring_start[t->nv], sizeof(double));
    for (int v = 0; v < t->nv; v++) {
        if (t->is_boundary[v])
            continue;
        int s = t->ring_start[v], n = t->ring_start[v + 1] - s;
        double sum = 0;
        for (int k = 0; k < n; k++) {
            int jp = t->ring_vert[s + (k + n - 1) % n], j = t->ring_vert[s + k],
                jn = t->ring_vert[s + (k + 1) % n];
            double ex = xyz[3 * j] - xyz[3 * v], ey = xyz[3 * j + 1] - xyz[3 * v + 1];
            double px = xyz[3 * jp] - xyz[3 * v], py = xyz[3 * jp + 1] - xyz[3 * v + 1];
            double nx_ = xyz[3 * jn] - xyz[3 * v], ny_ = xyz[3 * jn + 1] - xyz[3 * v + 1];
            double a0 = atan2(fabs(px * ey - py * ex), px * ex + py * ey);
            double a1 = atan2(fabs(ex * ny_ - ey * nx_), ex * nx_ + ey * ny_);
            double w = (tan(a0 / 2) + tan(a1 / 2)) / hypot(ex, ey);
            al[s + k] = w;
            sum += w;
        }
        for (int k = 0; k < n; k++)
            al[s + k] /= sum;
    }
    return al;
}

/* A flat nx x ny grid with random diagonals and jittered interior vertices. */
struct fixture {
    double *xyz;
    int *tri, nv, nf;
    struct ap_topology t;
    double *alpha, *uv;
};

static void fixture_make(struct fixture *fx, int nx, int ny, double jitter,
                         enum test_diagonals diag)
{
    struct test_mesh m;
    struct test_rng rng;
    CHECK(test_mesh_grid(nx, ny, diag, 88172645463325252ULL, &m) == 0, "out of memory");
    fx->xyz = m.xyz;
    fx->tri = m.tri;
    fx->nv = m.nv;
    fx->nf = m.nf;
    grid_topology(fx->nv, fx->nf, fx->tri, &fx->t);
    double hx = 1.0 / (nx - 1), hy = 1.0 / (ny - 1);
    test_rng_seed(&rng, 7);
    for (int v = 0; v < fx->nv; v++)
        if (!fx->t.is_boundary[v]) {
            fx->xyz[3 * v] += jitter * hx * (test_rng_uniform(&rng) - 0.5);
            fx->xyz[3 * v + 1] += jitter * hy * (test_rng_uniform(&rng) - 0.5);
        }
    fx->alpha = grid_mvc(&fx->t, fx->xyz);
    fx->uv = malloc(sizeof(double) * 2 * (size_t)fx->nv);
    for (int v = 0; v < fx->nv; v++) {
        bool b = fx->t.is_boundary[v];
        fx->uv[2 * v] = b ? fx->xyz[3 * v] : -7.0; /* interior: garbage to overwrite */
        fx->uv[2 * v + 1] = b ? fx->xyz[3 * v + 1] : -7.0;
    }
}

static void fixture_free(struct fixture *fx)
{
    free(fx->xyz);
    free(fx->tri);
    free(fx->alpha);
    free(fx->uv);
    grid_topology_free(&fx->t);
}

/* Mean-value weights reproduce linear functions, so with the boundary at its
 * own positions the solve must give back every interior vertex. */
static void check_linear_reproduction(int nx, int ny, double jitter)
{
    struct fixture fx;
    fixture_make(&fx, nx, ny, jitter, TEST_DIAG_RANDOM);
    CHECK(fx.t.n_interior == (nx - 2) * (ny - 2), "n_interior %d", fx.t.n_interior);
    double res = -1.0;
    struct ap_error err = {0};
    enum ap_status st = ap_solve_interior(&fx.t, fx.alpha, fx.uv, &res, &err);
    CHECK(st == AP_OK, "status %d: %s", st, err.detail);
    double worst = 0.0;
    for (int v = 0; v < fx.nv; v++) {
        worst = fmax(worst, fabs(fx.uv[2 * v] - fx.xyz[3 * v]));
        worst = fmax(worst, fabs(fx.uv[2 * v + 1] - fx.xyz[3 * v + 1]));
    }
    /* direct solvers: round-off; the AMG path: its stopping rule aims at
     * 1e-9 and promises 1e-8 (docs/PERF.md) */
    const char *name = ap_solver_name(fx.t.n_interior);
    double bound = strstr(name, "AMG") ? 1e-8 : 1e-10;
    CHECK(worst < bound, "interior not reproduced (%s): max error %g", name, worst);
    CHECK(res >= 0.0 && res < 1e-10, "residual %g", res); /* the AMG path stops near 1e-11 */
    fixture_free(&fx);
}

static void test_linear_reproduction(void)
{
    check_linear_reproduction(13, 9, 0.6);
}

/* Above the size where the solve switches from KLU to AMG. A smaller
 * jitter: among 17k vertices, +-0.3 h can push one across a diagonal, and
 * the fixture's mean-value weights assume unflipped triangles. */
static void test_linear_reproduction_large(void)
{
    check_linear_reproduction(140, 130, 0.3);
}

static void test_boundary_untouched(void)
{
    struct fixture fx;
    fixture_make(&fx, 7, 6, 0.3, TEST_DIAG_RANDOM);
    double *before = malloc(sizeof(double) * 2 * (size_t)fx.nv);
    memcpy(before, fx.uv, sizeof(double) * 2 * (size_t)fx.nv);
    double res;
    struct ap_error err = {0};
    CHECK(ap_solve_interior(&fx.t, fx.alpha, fx.uv, &res, &err) == AP_OK, "%s", err.detail);
    for (int v = 0; v < fx.nv; v++)
        if (fx.t.is_boundary[v])
            CHECK(fx.uv[2 * v] == before[2 * v] && fx.uv[2 * v + 1] == before[2 * v + 1],
                  "boundary vertex %d moved", v);
    free(before);
    fixture_free(&fx);
}

/* Uniform (umbrella) weights on a regular grid with all diagonals one way:
 * each interior vertex has 6 neighbours symmetric about it, so the average
 * also reproduces the linear function. */
static void test_uniform_weights(void)
{
    struct fixture fx;
    fixture_make(&fx, 10, 10, 0.0, TEST_DIAG_SW_NE);
    free(fx.alpha);
    fx.alpha = calloc((size_t)fx.t.ring_start[fx.nv], sizeof(double));
    bool regular = true;
    for (int v = 0; v < fx.nv; v++) {
        if (fx.t.is_boundary[v])
            continue;
        int s = fx.t.ring_start[v], n = fx.t.ring_start[v + 1] - s;
        double cx = 0, cy = 0;
        for (int k = 0; k < n; k++) {
            fx.alpha[s + k] = 1.0 / n;
            cx += fx.xyz[3 * fx.t.ring_vert[s + k]] / n;
            cy += fx.xyz[3 * fx.t.ring_vert[s + k] + 1] / n;
        }
        if (fabs(cx - fx.xyz[3 * v]) > 1e-14 || fabs(cy - fx.xyz[3 * v + 1]) > 1e-14)
            regular = false;
    }
    double res;
    struct ap_error err = {0};
    CHECK(ap_solve_interior(&fx.t, fx.alpha, fx.uv, &res, &err) == AP_OK, "%s", err.detail);
    CHECK(res < 1e-12, "residual %g", res);
    CHECK(regular, "the fixture is not a symmetric grid");
    {
        double worst = 0.0;
        for (int v = 0; v < fx.nv; v++)
            worst = fmax(worst, fabs(fx.uv[2 * v] - fx.xyz[3 * v]) +
                                    fabs(fx.uv[2 * v + 1] - fx.xyz[3 * v + 1]));
        CHECK(worst < 1e-10, "uniform weights on a symmetric grid: error %g", worst);
    }
    /* convex combination: the interior stays inside the square */
    for (int v = 0; v < fx.nv; v++)
        CHECK(fx.uv[2 * v] > -1e-12 && fx.uv[2 * v] < 1 + 1e-12, "u of %d = %g", v, fx.uv[2 * v]);
    fixture_free(&fx);
}

static void test_singular_is_esolve(void)
{
    struct fixture fx;
    fixture_make(&fx, 6, 5, 0.0, TEST_DIAG_RANDOM);
    /* two adjacent interior vertices that average only each other:
     * rows u_a - u_b = 0 and u_b - u_a = 0 make A singular */
    int a = -1, b = -1, ka = -1;
    for (int v = 0; v < fx.nv && a < 0; v++) {
        if (fx.t.is_boundary[v])
            continue;
        for (int k = fx.t.ring_start[v]; k < fx.t.ring_start[v + 1]; k++)
            if (!fx.t.is_boundary[fx.t.ring_vert[k]]) {
                a = v;
                b = fx.t.ring_vert[k];
                ka = k;
                break;
            }
    }
    CHECK(a >= 0, "no interior edge");
    for (int k = fx.t.ring_start[a]; k < fx.t.ring_start[a + 1]; k++)
        fx.alpha[k] = k == ka ? 1.0 : 0.0;
    for (int k = fx.t.ring_start[b]; k < fx.t.ring_start[b + 1]; k++)
        fx.alpha[k] = fx.t.ring_vert[k] == a ? 1.0 : 0.0;
    double *before = malloc(sizeof(double) * 2 * (size_t)fx.nv);
    memcpy(before, fx.uv, sizeof(double) * 2 * (size_t)fx.nv);
    double res;
    struct ap_error err = {0};
    enum ap_status st = ap_solve_interior(&fx.t, fx.alpha, fx.uv, &res, &err);
    CHECK(st == AP_ESOLVE, "status %d", st);
    CHECK(err.status == AP_ESOLVE && err.detail[0] != '\0', "no detail");
    CHECK(memcmp(before, fx.uv, sizeof(double) * 2 * (size_t)fx.nv) == 0, "uv changed on failure");
    free(before);
    fixture_free(&fx);
}

static void test_nonfinite_weight_is_esolve(void)
{
    struct fixture fx;
    fixture_make(&fx, 5, 5, 0.0, TEST_DIAG_RANDOM);
    int v = fx.t.interior_vertex[0];
    fx.alpha[fx.t.ring_start[v]] = NAN;
    double res;
    struct ap_error err = {0};
    CHECK(ap_solve_interior(&fx.t, fx.alpha, fx.uv, &res, &err) == AP_ESOLVE, "not refused");
    CHECK(err.element == v, "element %ld, expected %d", err.element, v);
    fixture_free(&fx);
}

static void test_no_interior(void)
{
    /* one triangle: every vertex on the boundary */
    int tri[3] = {0, 1, 2};
    double uv[6] = {0, 0, 1, 0, 0, 1};
    struct ap_topology t;
    grid_topology(3, 1, tri, &t);
    CHECK(t.n_interior == 0, "n_interior %d", t.n_interior);
    double res = -1.0;
    struct ap_error err = {0};
    double alpha[8] = {0};
    CHECK(ap_solve_interior(&t, alpha, uv, &res, &err) == AP_OK, "%s", err.detail);
    CHECK(res == 0.0, "residual %g", res);
    CHECK(uv[2] == 1.0 && uv[5] == 1.0, "uv changed");
    grid_topology_free(&t);
}

static void test_solver_name(void)
{
    const char *small = ap_solver_name(100), *large = ap_solver_name(100000);
    CHECK(small && strncmp(small, "KLU ", 4) == 0, "name %s", small ? small : "(null)");
    CHECK(large && strstr(large, "AMG") != NULL, "name %s", large ? large : "(null)");
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"mean-value weights reproduce a linear function (boundary at its positions)",
         test_linear_reproduction},
        {"the same above the KLU/AMG switch (17k unknowns)", test_linear_reproduction_large},
        {"boundary UVs are left as given", test_boundary_untouched},
        {"uniform weights: small residual, interior inside the square", test_uniform_weights},
        {"a singular system is AP_ESOLVE with detail, uv untouched", test_singular_is_esolve},
        {"a non-finite weight is AP_ESOLVE naming the vertex", test_nonfinite_weight_is_esolve},
        {"no interior vertex: nothing to solve", test_no_interior},
        {"small systems name KLU, large ones the AMG path", test_solver_name},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

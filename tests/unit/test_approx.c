/*
 * test_approx.c -- the approximation error of a grid (core/approx.c) and the
 * exact point-triangle distance under it: zero when the grid surface is the
 * surface, equal to brute force, invariant to rigid motions and to scale
 * (relative to the bounding-box diagonal), stable in the sampling seed.
 */
#include "core/approx.h"
#include "core/bvh.h"
#include "core/point_triangle.h"
#include "tests/support/mesh_gen.h"
#include "tests/support/testlib.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static struct ap_approx_ref *ref_of(const struct ap_mesh *m, int n, uint64_t seed)
{
    struct ap_approx_ref *r = NULL;
    struct ap_error err = {0};
    CHECK(ap_approx_ref_build(m, n, n / 4 + 1, seed, &r, &err) == AP_OK, "%s", err.detail);
    return r;
}

/* The isotropic grid of m, rows x cols. */
static int iso_grid(const struct ap_mesh *m, int rows, int cols, struct ap_result *res)
{
    struct ap_options o;
    struct ap_error err = {0};
    ap_options_init(&o);
    o.grid_rows = rows;
    o.grid_cols = cols;
    enum ap_status st = ap_parameterize(m, &o, res, &err);
    CHECK(st == AP_OK, "%s", err.detail);
    return st == AP_OK ? 0 : -1;
}

/* Brute force: exact distance from p to the nearest of nt triangles. */
static double brute_d2(const double *corners, int nt, const double *p)
{
    double best = INFINITY;
    for (int t = 0; t < nt; t++) {
        const double *c = corners + 9 * t;
        best = fmin(best, ap_point_triangle_d2(p, c, c + 3, c + 6, NULL));
    }
    return best;
}

/* The grid's triangles, split along (j,i)-(j+1,i+1), as 9 doubles each. */
static double *grid_corners(const struct ap_grid *g, int *nt)
{
    *nt = 2 * (g->rows - 1) * (g->cols - 1);
    double *c = malloc(9 * sizeof(double) * (size_t)*nt);
    int t = 0;
    for (int j = 0; j + 1 < g->rows; j++)
        for (int i = 0; i + 1 < g->cols; i++) {
            int s00 = j * g->cols + i, s01 = s00 + 1, s10 = s00 + g->cols, s11 = s10 + 1;
            int tri[2][3] = {{s00, s01, s11}, {s00, s11, s10}};
            for (int h = 0; h < 2; h++, t++)
                for (int k = 0; k < 3; k++)
                    memcpy(c + 9 * t + 3 * k, g->points + 3 * tri[h][k], 3 * sizeof(double));
        }
    return c;
}

static void test_planar_patch_is_exact(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_square(12, 0.15, 5, &tm) == 0, "out of memory");
    for (int v = 0; v < tm.nv; v++) /* tilt the plane: z = 0.3x - 0.2y + 1 */
        tm.xyz[3 * v + 2] = 0.3 * tm.xyz[3 * v] - 0.2 * tm.xyz[3 * v + 1] + 1.0;
    struct ap_mesh m = test_mesh_view(&tm);
    struct ap_result res;
    struct ap_approx a;
    struct ap_error err = {0};
    struct ap_approx_ref *r = ref_of(&m, 4000, 1);
    if (r && iso_grid(&m, 17, 13, &res) == 0) {
        CHECK(ap_approx_measure(r, &res.grid, AP_APPROX_FULL, &a, NULL, &err) == AP_OK, "%s",
              err.detail);
        CHECK(a.rms < 1e-12 && a.max < 1e-12, "forward %g %g", a.rms, a.max);
        CHECK(a.rms_back < 1e-12 && a.max_back < 1e-12, "back %g %g", a.rms_back, a.max_back);
        ap_result_free(&res);
    }
    ap_approx_ref_free(r);
    test_mesh_free(&tm);
}

/* A curved mesh that is itself a regular grid, split like the grid surface:
 * the grid whose samples are its vertices is the same surface. */
static void test_own_vertices_grid_is_exact(void)
{
    struct test_mesh tm;
    int nx = 11, ny = 8;
    CHECK(test_mesh_grid(nx, ny, TEST_DIAG_SW_NE, 0, &tm) == 0, "out of memory");
    for (int v = 0; v < tm.nv; v++)
        tm.xyz[3 * v + 2] = 0.3 * sin(4.0 * tm.xyz[3 * v]) * cos(3.0 * tm.xyz[3 * v + 1]);
    struct ap_mesh m = test_mesh_view(&tm);
    struct ap_grid g = {ny, nx, tm.xyz, NULL, NULL};
    struct ap_approx a;
    struct ap_error err = {0};
    double *vd = malloc(sizeof(double) * (size_t)tm.nv);
    struct ap_approx_ref *r = ref_of(&m, 5000, 2);
    if (r) {
        CHECK(ap_approx_measure(r, &g, AP_APPROX_FULL, &a, vd, &err) == AP_OK, "%s", err.detail);
        CHECK(a.rms < 1e-12 && a.max < 1e-12, "forward %g %g", a.rms, a.max);
        CHECK(a.rms_back < 1e-12 && a.max_back < 1e-12, "back %g %g", a.rms_back, a.max_back);
        double worst = 0;
        for (int v = 0; v < tm.nv; v++)
            worst = fmax(worst, vd[v]);
        CHECK(worst < 1e-12, "a vertex at %g", worst);
    }
    ap_approx_ref_free(r);
    free(vd);
    test_mesh_free(&tm);
}

/* Vertex distances equal a brute-force minimum over every grid triangle, and
 * the RMS matches an independent estimate (many uniform random points, brute
 * force) within its sampling error. */
static void test_matches_brute_force(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_bumpy_patch(150, 9, &tm) == 0, "out of memory");
    struct ap_mesh m = test_mesh_view(&tm);
    struct ap_result res;
    struct ap_approx a;
    struct ap_error err = {0};
    double *vd = malloc(sizeof(double) * (size_t)tm.nv);
    struct ap_approx_ref *r = ref_of(&m, 40000, 3);
    if (r && iso_grid(&m, 7, 9, &res) == 0) {
        CHECK(ap_approx_measure(r, &res.grid, AP_APPROX_FULL, &a, vd, &err) == AP_OK, "%s",
              err.detail);
        int nt;
        double *gc = grid_corners(&res.grid, &nt), scale = test_mesh_bbox_diagonal(&tm);
        int bad = -1;
        for (int v = 0; v < tm.nv && bad < 0; v++)
            if (!(fabs(vd[v] - sqrt(brute_d2(gc, nt, tm.xyz + 3 * v)) / scale) <= 1e-12))
                bad = v;
        CHECK(bad < 0, "vertex %d: differs from brute force", bad);
        /* independent estimate: area-weighted uniform random points on M */
        struct test_rng rng;
        test_rng_seed(&rng, 77);
        double sum = 0.0, wsum = 0.0;
        for (int f = 0; f < tm.nf; f++) {
            const double *x[3];
            for (int k = 0; k < 3; k++)
                x[k] = tm.xyz + 3 * tm.tri[3 * f + k];
            double u[3], w[3], n[3];
            for (int c = 0; c < 3; c++) {
                u[c] = x[1][c] - x[0][c];
                w[c] = x[2][c] - x[0][c];
            }
            n[0] = u[1] * w[2] - u[2] * w[1];
            n[1] = u[2] * w[0] - u[0] * w[2];
            n[2] = u[0] * w[1] - u[1] * w[0];
            double area = 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), fs = 0.0;
            int per = 300;
            for (int k = 0; k < per; k++) {
                double r1 = sqrt(test_rng_uniform(&rng)), r2 = test_rng_uniform(&rng), p[3];
                for (int c = 0; c < 3; c++)
                    p[c] = (1 - r1) * x[0][c] + r1 * (1 - r2) * x[1][c] + r1 * r2 * x[2][c];
                fs += brute_d2(gc, nt, p);
            }
            sum += area * fs / per;
            wsum += area;
        }
        double brute = sqrt(sum / wsum) / scale;
        CHECK(fabs(a.rms - brute) <= 0.02 * brute, "rms %.6g vs brute force %.6g", a.rms, brute);
        CHECK(a.max >= a.rms && a.max_back >= a.rms_back, "max %g rms %g", a.max, a.rms);
        free(gc);
        ap_result_free(&res);
    }
    ap_approx_ref_free(r);
    free(vd);
    test_mesh_free(&tm);
}

/* Closest point on triangles: slivers (a corner of 1e-9 rad), zero-area ones
 * (collinear, a repeated corner, a point) against dense brute-force sampling:
 * never above it (it is a minimum), never below the best sample by more than
 * the sampling step allows. */
static void test_point_triangle_degenerate(void)
{
    const double tris[][9] = {
        {0, 0, 0, 1, 0, 0, 0, 1, 0},                   /* plain */
        {0, 0, 0, 1, 0, 0, 2, 1e-9, 0},                /* sliver */
        {0, 0, 0, 1, 1, 1, 2, 2, 2},                   /* collinear */
        {0, 0, 0, 0, 0, 0, 1, 0.5, 0},                 /* repeated corner */
        {0.3, 0.2, 0.1, 0.3, 0.2, 0.1, 0.3, 0.2, 0.1}, /* a point */
    };
    struct test_rng rng;
    test_rng_seed(&rng, 11);
    for (int t = 0; t < 5; t++)
        for (int k = 0; k < 50; k++) {
            double p[3], q[3];
            for (int c = 0; c < 3; c++)
                p[c] = test_rng_range(&rng, -1.5, 2.5);
            const double *a = tris[t], *b = a + 3, *cc = a + 6;
            double d2 = ap_point_triangle_d2(p, a, b, cc, q), best = INFINITY;
            int steps = 400;
            for (int i = 0; i <= steps; i++)
                for (int j = 0; i + j <= steps; j++) {
                    double s = (double)i / steps, u = (double)j / steps, e = 0;
                    for (int c = 0; c < 3; c++) {
                        double x = a[c] + s * (b[c] - a[c]) + u * (cc[c] - a[c]) - p[c];
                        e += x * x;
                    }
                    best = fmin(best, e);
                }
            double qd = 0;
            for (int c = 0; c < 3; c++)
                qd += (q[c] - p[c]) * (q[c] - p[c]);
            CHECK(fabs(qd - d2) <= 1e-12 * (1 + d2), "triangle %d: q not at the distance", t);
            CHECK(d2 <= best + 1e-12, "triangle %d: %g above brute force %g", t, d2, best);
            CHECK(sqrt(best) - sqrt(d2) <= 0.02, "triangle %d: %g far below %g", t, d2, best);
        }
}

static void rotate(double *xyz, int n, const double R[3][3], double s, const double *t)
{
    for (int v = 0; v < n; v++) {
        double *p = xyz + 3 * v, q[3];
        for (int r = 0; r < 3; r++)
            q[r] = s * (R[r][0] * p[0] + R[r][1] * p[1] + R[r][2] * p[2]) + t[r];
        memcpy(p, q, sizeof q);
    }
}

/* Relative to the bounding-box diagonal: the same under a uniform scale and
 * translation (to round-off: the samples correspond), under a rotation to
 * sampling accuracy (the samples differ, the surfaces do not); the vertex
 * distances to round-off in both. */
static void test_rigid_and_scale_invariance(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_bumpy_patch(400, 21, &tm) == 0, "out of memory");
    struct ap_mesh m = test_mesh_view(&tm);
    struct ap_result res;
    struct ap_error err = {0};
    if (iso_grid(&m, 12, 12, &res) != 0)
        return;
    const double I[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    double c = cos(0.7), s = sin(0.7), c2 = cos(0.4), s2 = sin(0.4);
    const double R[3][3] = {{c, -s * c2, s * s2}, {s, c * c2, -c * s2}, {0, s2, c2}};
    const double shift[3] = {3.0, -2.0, 7.5}, none[3] = {0, 0, 0};
    double *vd0 = malloc(sizeof(double) * (size_t)tm.nv), *vd1 = malloc(sizeof(double) * tm.nv);
    struct ap_approx a0, a1;
    struct ap_approx_ref *r0 = ref_of(&m, AP_APPROX_SAMPLES, 4);
    CHECK(ap_approx_measure(r0, &res.grid, AP_APPROX_FULL, &a0, vd0, &err) == AP_OK, "%s",
          err.detail);
    for (int pass = 0; pass < 2; pass++) {
        const double(*M)[3] = pass == 0 ? I : R;
        double sc = pass == 0 ? 2.5 : 1.0;
        struct test_mesh t2 = {tm.nv, tm.nf, malloc(sizeof(double) * 3 * tm.nv), tm.tri};
        memcpy(t2.xyz, tm.xyz, sizeof(double) * 3 * tm.nv);
        rotate(t2.xyz, tm.nv, M, sc, pass == 0 ? shift : none);
        struct ap_grid g = res.grid;
        g.points = malloc(sizeof(double) * 3 * g.rows * g.cols);
        memcpy(g.points, res.grid.points, sizeof(double) * 3 * g.rows * g.cols);
        rotate(g.points, g.rows * g.cols, M, sc, pass == 0 ? shift : none);
        struct ap_mesh m2 = test_mesh_view(&t2);
        struct ap_approx_ref *r1 = ref_of(&m2, AP_APPROX_SAMPLES, 4);
        CHECK(ap_approx_measure(r1, &g, AP_APPROX_FULL, &a1, vd1, &err) == AP_OK, "%s", err.detail);
        /* a rotation changes the axis-aligned box: compare absolute lengths */
        double tol = pass == 0 ? 1e-9 : 0.01, k0 = pass == 0 ? 1.0 : ap_approx_ref_scale(r0),
               k1 = pass == 0 ? 1.0 : ap_approx_ref_scale(r1);
        CHECK(fabs(k1 * a1.rms - k0 * a0.rms) <= tol * k0 * a0.rms, "pass %d rms %.9g vs %.9g",
              pass, k1 * a1.rms, k0 * a0.rms);
        CHECK(fabs(k1 * a1.rms_back - k0 * a0.rms_back) <= tol * k0 * a0.rms_back,
              "pass %d back %.9g vs %.9g", pass, k1 * a1.rms_back, k0 * a0.rms_back);
        int bad = -1;
        for (int v = 0; v < tm.nv && bad < 0; v++)
            if (!(fabs(k1 * vd1[v] - k0 * vd0[v]) <= 1e-9 * k0 * vd0[v] + 1e-12 * k0))
                bad = v;
        CHECK(bad < 0, "pass %d: vertex %d distance changed", pass, bad);
        ap_approx_ref_free(r1);
        free(g.points);
        free(t2.xyz);
    }
    ap_approx_ref_free(r0);
    free(vd0);
    free(vd1);
    ap_result_free(&res);
    test_mesh_free(&tm);
}

/* Stable to 1%: the RMS over ten seeds spreads less than 1.5% (max - min
 * over the mean) on a bumpy patch; the coarse set agrees within 5%. */
static void test_seed_stability(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_bumpy_patch(1500, 8, &tm) == 0, "out of memory");
    struct ap_mesh m = test_mesh_view(&tm);
    struct ap_result res;
    struct ap_error err = {0};
    if (iso_grid(&m, 32, 32, &res) != 0)
        return;
    double lo = INFINITY, hi = 0, sum = 0, coarse = 0;
    for (int s = 0; s < 10; s++) {
        struct ap_approx_ref *r = NULL;
        struct ap_approx a, b;
        CHECK(ap_approx_ref_build(&m, AP_APPROX_SAMPLES, AP_APPROX_COARSE_SAMPLES, 100 + s, &r,
                                  &err) == AP_OK,
              "%s", err.detail);
        ap_approx_measure(r, &res.grid, AP_APPROX_FULL, &a, NULL, &err);
        ap_approx_measure(r, &res.grid, AP_APPROX_COARSE, &b, NULL, &err);
        CHECK(isnan(b.rms_back) && isnan(b.max_back), "coarse mode measured back");
        lo = fmin(lo, a.rms);
        hi = fmax(hi, a.rms);
        sum += a.rms;
        coarse += b.rms;
        ap_approx_ref_free(r);
    }
    CHECK((hi - lo) / (sum / 10) < 0.015, "spread %.3f%%", 100 * (hi - lo) / (sum / 10));
    CHECK(fabs(coarse - sum) < 0.05 * sum, "coarse %g vs full %g", coarse / 10, sum / 10);
    ap_result_free(&res);
    test_mesh_free(&tm);
}

static void test_bad_input(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_square(5, 0.0, 1, &tm) == 0, "out of memory");
    struct ap_mesh m = test_mesh_view(&tm);
    struct ap_approx_ref *r = NULL;
    struct ap_error err = {0};
    CHECK(ap_approx_ref_build(&m, 0, 10, 1, &r, &err) == AP_EINVAL, "zero samples");
    CHECK(r == NULL, "output touched on failure");
    tm.tri[4] = tm.nv;
    CHECK(ap_approx_ref_build(&m, 10, 10, 1, &r, &err) == AP_EINDEX, "index");
    CHECK(err.element == 1, "element %ld", err.element);
    tm.tri[4] = 0;
    tm.xyz[7] = NAN;
    CHECK(ap_approx_ref_build(&m, 10, 10, 1, &r, &err) == AP_ENONFINITE, "NaN");
    tm.xyz[7] = 0.5;
    CHECK(ap_approx_ref_build(&m, 100, 10, 1, &r, &err) == AP_OK, "%s", err.detail);
    double pts[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, NAN};
    struct ap_grid g = {2, 2, pts, NULL, NULL};
    struct ap_approx a = {1, 2, 3, 4};
    CHECK(ap_approx_measure(r, &g, AP_APPROX_FULL, &a, NULL, &err) == AP_EINVAL, "NaN sample");
    CHECK(err.element == 3, "element %ld", err.element);
    g.rows = 1;
    CHECK(ap_approx_measure(r, &g, AP_APPROX_FULL, &a, NULL, &err) == AP_EINVAL, "1 row");
    CHECK(a.rms == 1 && a.rms_back == 3, "output touched on failure");
    ap_approx_ref_free(r);
    ap_approx_ref_free(NULL);
    test_mesh_free(&tm);
}

/* The BVH answers exactly what a linear scan answers, with or without a
 * hint, for points near and far. */
static void test_bvh_nearest_is_exact(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_bumpy_patch(900, 4, &tm) == 0, "out of memory");
    double *c = malloc(sizeof(double) * 9 * tm.nf);
    for (int f = 0; f < tm.nf; f++)
        for (int k = 0; k < 3; k++)
            memcpy(c + 9 * f + 3 * k, tm.xyz + 3 * tm.tri[3 * f + k], 3 * sizeof(double));
    struct ap_bvh b;
    struct ap_error err = {0};
    CHECK(ap_bvh_build(c, tm.nf, &b, &err) == AP_OK, "%s", err.detail);
    struct test_rng rng;
    test_rng_seed(&rng, 3);
    for (int k = 0; k < 300; k++) {
        double p[3] = {test_rng_range(&rng, -1.5, 1.5), test_rng_range(&rng, -1.5, 1.5),
                       test_rng_range(&rng, -0.5, 0.5) * (k % 3 ? 0.2 : 4.0)};
        double d2, d2h, want = brute_d2(c, tm.nf, p);
        int s = ap_bvh_nearest(&b, p, -1, &d2, NULL);
        int sh = ap_bvh_nearest(&b, p, k % b.ntri, &d2h, NULL);
        CHECK(s >= 0 && sh >= 0, "no answer");
        CHECK(d2 == want && d2h == want, "%.17g / %.17g vs %.17g", d2, d2h, want);
        CHECK(b.id[s] >= 0 && b.id[s] < tm.nf, "slot id");
    }
    ap_bvh_free(&b);
    free(c);
    test_mesh_free(&tm);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"planar patch: the grid surface is the surface (zero error)", test_planar_patch_is_exact},
        {"grid of the mesh's own vertices: zero error", test_own_vertices_grid_is_exact},
        {"vertex distances and RMS match brute force", test_matches_brute_force},
        {"closest point on slivers and zero-area triangles", test_point_triangle_degenerate},
        {"invariant to scale, translation and rotation", test_rigid_and_scale_invariance},
        {"RMS stable over seeds; coarse agrees", test_seed_stability},
        {"bad input: status, element, outputs untouched", test_bad_input},
        {"BVH nearest equals a linear scan", test_bvh_nearest_is_exact},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

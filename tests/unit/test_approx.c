/*
 * test_approx.c -- the approximation error of a grid (core/approx.c): zero
 * when the grid surface is the surface, exact distances (brute force), the
 * same with and without UV, invariant to rigid motions and to scale
 * (relative to the bounding-box diagonal), and stable over seeds: the
 * relative standard deviation of the RMS over 16 seeds is at most 1% and
 * their mean is within 1% of a dense estimate (16x the points).
 */
#include "core/approx.h"
#include "core/approx_sample.h"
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

/* One full measurement, with or without the UV. */
static struct ap_approx measure(const struct ap_approx_ref *r, const struct ap_result *res, bool uv,
                                double *vd)
{
    struct ap_approx a = {NAN, NAN, NAN, NAN};
    struct ap_error err = {0};
    CHECK(ap_approx_measure(r, &res->grid, uv ? res->uv : NULL, AP_APPROX_FULL, &a, vd, &err) ==
              AP_OK,
          "%s", err.detail);
    return a;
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
    struct ap_approx_ref *r = ref_of(&m, 4000, 1);
    if (r && iso_grid(&m, 17, 13, &res) == 0) {
        for (int uv = 0; uv < 2; uv++) {
            struct ap_approx a = measure(r, &res, uv, NULL);
            CHECK(a.rms < 1e-12 && a.max < 1e-12, "uv %d forward %g %g", uv, a.rms, a.max);
            CHECK(a.rms_back < 1e-12 && a.max_back < 1e-12, "uv %d back %g %g", uv, a.rms_back,
                  a.max_back);
        }
        ap_result_free(&res);
    }
    ap_approx_ref_free(r);
    test_mesh_free(&tm);
}

/* A curved mesh that is itself a regular grid, split like the grid surface:
 * the grid whose samples are its vertices is the same surface, whether it
 * says nothing of faces or names, for each sample, a face and barycentrics
 * that reproduce it, with the UV that maps the mesh onto the grid. */
static void test_own_vertices_grid_is_exact(void)
{
    struct test_mesh tm;
    int nx = 11, ny = 8;
    CHECK(test_mesh_grid(nx, ny, TEST_DIAG_SW_NE, 0, &tm) == 0, "out of memory");
    double *uv = malloc(sizeof(double) * 2 * tm.nv), *bary = calloc(3 * (size_t)tm.nv, 8);
    int *face = malloc(sizeof(int) * tm.nv);
    for (int v = 0; v < tm.nv; v++) {
        uv[2 * v] = tm.xyz[3 * v];
        uv[2 * v + 1] = tm.xyz[3 * v + 1];
        tm.xyz[3 * v + 2] = 0.3 * sin(4.0 * tm.xyz[3 * v]) * cos(3.0 * tm.xyz[3 * v + 1]);
    }
    for (int f = 0; f < tm.nf; f++)
        for (int k = 0; k < 3; k++) {
            face[tm.tri[3 * f + k]] = f;
            memset(bary + 3 * tm.tri[3 * f + k], 0, 3 * sizeof(double));
            bary[3 * tm.tri[3 * f + k] + k] = 1.0;
        }
    struct ap_mesh m = test_mesh_view(&tm);
    double *vd = malloc(sizeof(double) * (size_t)tm.nv);
    struct ap_approx_ref *r = ref_of(&m, 5000, 2);
    for (int with = 0; r && with < 2; with++) {
        struct ap_grid g = {ny, nx, tm.xyz, with ? face : NULL, with ? bary : NULL};
        struct ap_approx a;
        struct ap_error err = {0};
        CHECK(ap_approx_measure(r, &g, with ? uv : NULL, AP_APPROX_FULL, &a, vd, &err) == AP_OK,
              "%s", err.detail);
        CHECK(a.rms < 1e-12 && a.max < 1e-12, "forward %g %g", a.rms, a.max);
        CHECK(a.rms_back < 1e-12 && a.max_back < 1e-12, "back %g %g", a.rms_back, a.max_back);
        double worst = 0;
        for (int v = 0; v < tm.nv; v++)
            worst = fmax(worst, vd[v]);
        CHECK(worst < 1e-12, "a vertex at %g", worst);
    }
    ap_approx_ref_free(r);
    free(vd);
    free(uv);
    free(bary);
    free(face);
    test_mesh_free(&tm);
}

/* Area-weighted uniform random points on M, each to the nearest grid
 * triangle by brute force: an independent estimate of the forward RMS. */
static double brute_rms(const struct test_mesh *tm, const double *gc, int nt, int per)
{
    struct test_rng rng;
    test_rng_seed(&rng, 77);
    double sum = 0.0, wsum = 0.0;
    for (int f = 0; f < tm->nf; f++) {
        const double *x[3];
        for (int k = 0; k < 3; k++)
            x[k] = tm->xyz + 3 * tm->tri[3 * f + k];
        double u[3], w[3];
        for (int c = 0; c < 3; c++) {
            u[c] = x[1][c] - x[0][c];
            w[c] = x[2][c] - x[0][c];
        }
        double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                       u[0] * w[1] - u[1] * w[0]};
        double area = 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), fs = 0.0;
        for (int k = 0; k < per; k++) {
            double r1 = sqrt(test_rng_uniform(&rng)), r2 = test_rng_uniform(&rng), p[3];
            for (int c = 0; c < 3; c++)
                p[c] = (1 - r1) * x[0][c] + r1 * (1 - r2) * x[1][c] + r1 * r2 * x[2][c];
            fs += brute_d2(gc, nt, p);
        }
        sum += area * fs / per;
        wsum += area;
    }
    return sqrt(sum / wsum) / test_mesh_bbox_diagonal(tm);
}

/* Vertex distances equal a brute-force minimum over every grid triangle
 * (both ways of measuring), and the RMS matches an independent estimate
 * (many uniform random points, brute force) within its sampling error. */
static void test_matches_brute_force(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_bumpy_patch(150, 9, &tm) == 0, "out of memory");
    struct ap_mesh m = test_mesh_view(&tm);
    struct ap_result res;
    double *vd = malloc(sizeof(double) * (size_t)tm.nv);
    struct ap_approx_ref *r = ref_of(&m, 40000, 3);
    if (r && iso_grid(&m, 7, 9, &res) == 0) {
        int nt;
        double *gc = grid_corners(&res.grid, &nt), scale = test_mesh_bbox_diagonal(&tm);
        double brute = brute_rms(&tm, gc, nt, 300);
        for (int uv = 0; uv < 2; uv++) {
            struct ap_approx a = measure(r, &res, uv, vd);
            int bad = -1;
            for (int v = 0; v < tm.nv && bad < 0; v++)
                if (!(fabs(vd[v] - sqrt(brute_d2(gc, nt, tm.xyz + 3 * v)) / scale) <= 1e-12))
                    bad = v;
            CHECK(bad < 0, "uv %d, vertex %d: differs from brute force", uv, bad);
            CHECK(fabs(a.rms - brute) <= 0.02 * brute, "uv %d: rms %.6g vs brute force %.6g", uv,
                  a.rms, brute);
            CHECK(a.max >= a.rms && a.max_back >= a.rms_back, "max %g rms %g", a.max, a.rms);
        }
        free(gc);
        ap_result_free(&res);
    }
    ap_approx_ref_free(r);
    free(vd);
    test_mesh_free(&tm);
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
    if (iso_grid(&m, 12, 12, &res) != 0)
        return;
    const double I[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    double c = cos(0.7), s = sin(0.7), c2 = cos(0.4), s2 = sin(0.4);
    const double R[3][3] = {{c, -s * c2, s * s2}, {s, c * c2, -c * s2}, {0, s2, c2}};
    const double shift[3] = {3.0, -2.0, 7.5}, none[3] = {0, 0, 0};
    double *vd0 = malloc(sizeof(double) * (size_t)tm.nv), *vd1 = malloc(sizeof(double) * tm.nv);
    struct ap_approx_ref *r0 = ref_of(&m, 4 * AP_APPROX_SAMPLES, 4);
    struct ap_approx a0 = measure(r0, &res, true, vd0);
    for (int pass = 0; pass < 2; pass++) {
        const double(*M)[3] = pass == 0 ? I : R;
        double sc = pass == 0 ? 2.5 : 1.0;
        struct test_mesh t2 = {tm.nv, tm.nf, malloc(sizeof(double) * 3 * tm.nv), tm.tri};
        memcpy(t2.xyz, tm.xyz, sizeof(double) * 3 * tm.nv);
        rotate(t2.xyz, tm.nv, M, sc, pass == 0 ? shift : none);
        struct ap_result moved = res;
        moved.grid.points = malloc(sizeof(double) * 3 * res.grid.rows * res.grid.cols);
        memcpy(moved.grid.points, res.grid.points,
               sizeof(double) * 3 * res.grid.rows * res.grid.cols);
        rotate(moved.grid.points, res.grid.rows * res.grid.cols, M, sc, pass == 0 ? shift : none);
        struct ap_mesh m2 = test_mesh_view(&t2);
        struct ap_approx_ref *r1 = ref_of(&m2, 4 * AP_APPROX_SAMPLES, 4);
        struct ap_approx a1 = measure(r1, &moved, true, vd1);
        /* a rotation changes the axis-aligned box: compare absolute lengths */
        double tol = pass == 0 ? 1e-9 : 0.02, k0 = pass == 0 ? 1.0 : ap_approx_ref_scale(r0),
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
        free(moved.grid.points);
        free(t2.xyz);
    }
    ap_approx_ref_free(r0);
    free(vd0);
    free(vd1);
    ap_result_free(&res);
    test_mesh_free(&tm);
}

/* The stability criterion of approx.h at the default count: over 16 seeds
 * the relative standard deviation of the forward and back RMS is <= 1%,
 * and their mean is within 1% of a dense estimate (16x the points); the
 * coarse (forward) figure agrees with the full one within 5%. */
static void test_stable_over_seeds(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_bumpy_patch(1500, 8, &tm) == 0, "out of memory");
    struct ap_mesh m = test_mesh_view(&tm);
    struct ap_result res;
    struct ap_error err = {0};
    if (iso_grid(&m, 24, 24, &res) != 0)
        return;
    struct ap_approx_ref *dr = NULL;
    CHECK(ap_approx_ref_build(&m, 16 * AP_APPROX_SAMPLES, 1, 99, &dr, &err) == AP_OK, "%s",
          err.detail);
    struct ap_approx dense = measure(dr, &res, true, NULL);
    ap_approx_ref_free(dr);
    enum { SEEDS = 16 };
    double f[SEEDS], b[SEEDS], mf = 0, mb = 0, coarse = 0, vf = 0, vb = 0;
    for (int s = 0; s < SEEDS; s++) {
        struct ap_approx_ref *r = NULL;
        struct ap_approx a, c;
        CHECK(ap_approx_ref_build(&m, AP_APPROX_SAMPLES, AP_APPROX_COARSE_SAMPLES, 100 + s, &r,
                                  &err) == AP_OK,
              "%s", err.detail);
        a = measure(r, &res, true, NULL);
        CHECK(ap_approx_measure(r, &res.grid, res.uv, AP_APPROX_COARSE, &c, NULL, &err) == AP_OK,
              "%s", err.detail);
        CHECK(isnan(c.rms_back) && isnan(c.max_back), "coarse mode measured back");
        f[s] = a.rms;
        b[s] = a.rms_back;
        mf += a.rms / SEEDS;
        mb += a.rms_back / SEEDS;
        coarse += c.rms / SEEDS;
        ap_approx_ref_free(r);
    }
    for (int s = 0; s < SEEDS; s++) {
        vf += (f[s] - mf) * (f[s] - mf) / (SEEDS - 1);
        vb += (b[s] - mb) * (b[s] - mb) / (SEEDS - 1);
    }
    CHECK(sqrt(vf) <= 0.01 * mf && sqrt(vb) <= 0.01 * mb, "rsd forward %.2f%%, back %.2f%%",
          100 * sqrt(vf) / mf, 100 * sqrt(vb) / mb);
    CHECK(fabs(mf - dense.rms) <= 0.01 * dense.rms, "mean %g vs dense %g", mf, dense.rms);
    CHECK(fabs(mb - dense.rms_back) <= 0.01 * dense.rms_back, "back mean %g vs dense %g", mb,
          dense.rms_back);
    CHECK(fabs(coarse - mf) < 0.05 * mf, "coarse %g vs full %g", coarse, mf);
    ap_result_free(&res);
    test_mesh_free(&tm);
}

/* The back distances through M's points (UV one to one) and through G's own
 * points (no UV, or a UV with a flipped face) estimate the same integral. */
static void test_back_paths_agree(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_bumpy_patch(600, 13, &tm) == 0, "out of memory");
    struct ap_mesh m = test_mesh_view(&tm);
    struct ap_result res;
    struct ap_approx_ref *r = ref_of(&m, 8 * AP_APPROX_SAMPLES, 6);
    if (r && iso_grid(&m, 20, 20, &res) == 0) {
        struct ap_approx paired = measure(r, &res, true, NULL),
                         plain = measure(r, &res, false, NULL);
        const int *t = tm.tri + 3 * (tm.nf / 2); /* flip one face in UV: no longer one to one */
        double keep[2] = {res.uv[2 * t[0]], res.uv[2 * t[0] + 1]};
        res.uv[2 * t[0]] = 2 * res.uv[2 * t[1]] - keep[0];
        res.uv[2 * t[0] + 1] = 2 * res.uv[2 * t[1] + 1] - keep[1];
        struct ap_approx flipped = measure(r, &res, true, NULL);
        res.uv[2 * t[0]] = keep[0];
        res.uv[2 * t[0] + 1] = keep[1];
        CHECK(fabs(paired.rms_back - plain.rms_back) <= 0.03 * plain.rms_back, "back %g vs %g",
              paired.rms_back, plain.rms_back);
        CHECK(fabs(paired.rms - plain.rms) <= 0.03 * plain.rms, "forward %g vs %g", paired.rms,
              plain.rms);
        CHECK(fabs(flipped.rms_back - plain.rms_back) <= 0.03 * plain.rms_back,
              "flipped back %g vs %g", flipped.rms_back, plain.rms_back);
        ap_result_free(&res);
    }
    ap_approx_ref_free(r);
    test_mesh_free(&tm);
}

/* The sampler is unbiased whatever the weights: with a weight that has
 * nothing to do with the integrand, Σ w f over 256 seeds averages to ∫ f
 * (here f = 1 + x² on a strip of triangles, known exactly). */
static void test_sampler_unbiased(void)
{
    enum { NT = 50, SEEDS = 256 };
    double cum[NT], lam[NT], x0[NT], exact = 0.0, a = 0.0, l = 0.0;
    for (int t = 0; t < NT; t++) { /* right triangles (t,0) (t+1,0) (t,h_t) */
        double h = 0.5 + 0.4 * sin(t), area = 0.5 * h;
        x0[t] = t;
        a += area;
        cum[t] = a;
        l += area * (1.0 + (t % 7)); /* an arbitrary positive weight */
        lam[t] = l;
        exact += area * (1.0 + t * t + t * 2.0 / 3.0 + 1.0 / 6.0); /* ∫ 1 + x² */
    }
    struct ap_importance imp = {1, NT, lam};
    double mean = 0.0;
    for (int s = 0; s < SEEDS; s++) {
        struct ap_sampler sp;
        ap_sampler_init(&sp, &imp, cum, NT, 400, 1000 + s);
        double est = 0.0;
        for (int k = 0; k < 400; k++) {
            double x, y, w;
            int t = ap_sampler_next(&sp, k, &x, &y, &w);
            double px = x0[t] + x; /* corner0 (t,0), corner1 (t+1,0), corner2 (t,h) */
            est += w * (1.0 + px * px);
            CHECK(x >= 0 && y >= 0 && x + y <= 1, "point outside its triangle");
        }
        mean += est / SEEDS;
    }
    CHECK(fabs(mean - exact) <= 0.01 * exact, "mean %g vs %g", mean, exact);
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
    double vd[25] = {-1};
    CHECK(ap_approx_measure(r, &g, NULL, AP_APPROX_FULL, &a, vd, &err) == AP_EINVAL, "NaN");
    CHECK(err.element == 3, "element %ld", err.element);
    g.rows = 1;
    CHECK(ap_approx_measure(r, &g, NULL, AP_APPROX_FULL, &a, vd, &err) == AP_EINVAL, "1 row");
    CHECK(a.rms == 1 && a.rms_back == 3 && vd[0] == -1, "output touched on failure");
    ap_approx_ref_free(r);
    ap_approx_ref_free(NULL);
    test_mesh_free(&tm);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"planar patch: the grid surface is the surface (zero error)", test_planar_patch_is_exact},
        {"grid of the mesh's own vertices: zero error", test_own_vertices_grid_is_exact},
        {"vertex distances and RMS match brute force", test_matches_brute_force},
        {"invariant to scale, translation and rotation", test_rigid_and_scale_invariance},
        {"stable over seeds: rsd <= 1%, mean within 1% of dense", test_stable_over_seeds},
        {"back through M's points = back through G's points", test_back_paths_agree},
        {"sampler: unbiased whatever the weights", test_sampler_unbiased},
        {"bad input: status, element, outputs untouched", test_bad_input},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

/*
 * test_remesh.c -- [N] "Remeshed grid": the grid of the identity map on a
 * flat square returns the sample positions themselves; samples outside every
 * UV triangle get the closest point; degenerate UV triangles are harmless.
 */
#include "core/remesh.h"
#include "tests/support/mesh_gen.h"
#include "tests/support/testlib.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>

static double *xy_of(const double *xyz, int nv)
{
    double *uv = malloc(sizeof(double) * 2 * (size_t)nv);
    for (int v = 0; v < nv; v++) {
        uv[2 * v] = xyz[3 * v];
        uv[2 * v + 1] = xyz[3 * v + 1];
    }
    return uv;
}

/* barycentric coordinates of (x, y) in face f, for checking containment */
static void bary_of(const double *uv, const int *t, double x, double y, double *l)
{
    const double *a = uv + 2 * t[0], *b = uv + 2 * t[1], *c = uv + 2 * t[2];
    double det = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    l[1] = ((x - a[0]) * (c[1] - a[1]) - (y - a[1]) * (c[0] - a[0])) / det;
    l[2] = ((b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0])) / det;
    l[0] = 1 - l[1] - l[2];
}

static void test_identity_map(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_grid(9, 7, TEST_DIAG_RANDOM, 907, &tm) == 0, "out of memory");
    double *xyz = tm.xyz;
    int *tri = tm.tri, nv = tm.nv, nf = tm.nf;
    /* lift the mesh off the plane: z = a linear function, so interpolation
     * is exact and the 3D position is (x, y, 2x - y + 1) */
    for (int v = 0; v < nv; v++)
        xyz[3 * v + 2] = 2 * xyz[3 * v] - xyz[3 * v + 1] + 1;
    double *uv = xy_of(xyz, nv);
    struct ap_mesh m = {nv, nf, xyz, tri};
    struct ap_grid g;
    struct ap_error err = {0};
    int rows = 23, cols = 17;
    CHECK(ap_remesh_grid(&m, uv, rows, cols, &g, &err) == AP_OK, "%s", err.detail);
    CHECK(g.rows == rows && g.cols == cols, "size %d x %d", g.rows, g.cols);
    double worst = 0, worst_sum = 0;
    for (int j = 0; j < rows; j++)
        for (int i = 0; i < cols; i++) {
            int s = j * cols + i;
            double x = (double)i / (cols - 1), y = (double)j / (rows - 1);
            const double *p = g.points + 3 * s, *b = g.bary + 3 * s;
            worst = fmax(worst, fabs(p[0] - x) + fabs(p[1] - y) + fabs(p[2] - (2 * x - y + 1)));
            worst_sum = fmax(worst_sum, fabs(b[0] + b[1] + b[2] - 1));
            int f = g.face[s];
            CHECK(f >= 0 && f < nf, "face %d", f);
            double l[3];
            bary_of(uv, tri + 3 * f, x, y, l);
            CHECK(l[0] >= -1e-12 && l[1] >= -1e-12 && l[2] >= -1e-12,
                  "sample %d,%d not in its face %d", j, i, f);
            /* lowest face id among those that contain the sample */
            for (int h = 0; h < f; h++) {
                bary_of(uv, tri + 3 * h, x, y, l);
                CHECK(!(l[0] >= -1e-12 && l[1] >= -1e-12 && l[2] >= -1e-12),
                      "sample %d,%d also in lower face %d < %d", j, i, h, f);
            }
        }
    CHECK(worst < 1e-12, "positions off by %g", worst);
    CHECK(worst_sum < 1e-12, "bary sums off by %g", worst_sum);
    free(g.points);
    free(g.face);
    free(g.bary);
    free(uv);
    test_mesh_free(&tm);
}

/* brute force: closest point over all faces */
static double brute_dist(const double *uv, const int *tri, int nf, double x, double y)
{
    double best = INFINITY;
    for (int f = 0; f < nf; f++)
        for (int k = 0; k < 3; k++) {
            const double *p = uv + 2 * tri[3 * f + k], *q = uv + 2 * tri[3 * f + (k + 1) % 3];
            double ex = q[0] - p[0], ey = q[1] - p[1], ee = ex * ex + ey * ey;
            double s = ee > 0 ? ((x - p[0]) * ex + (y - p[1]) * ey) / ee : 0;
            s = fmin(1, fmax(0, s));
            best = fmin(best, hypot(p[0] + s * ex - x, p[1] + s * ey - y));
        }
    return best;
}

static void test_outside_gets_closest_point(void)
{
    /* UVs shrunk into a disc-like blob inside the square, so that the corners
     * and edges of the grid fall outside every triangle */
    struct test_mesh tm;
    CHECK(test_mesh_grid(12, 12, TEST_DIAG_RANDOM, 1212, &tm) == 0, "out of memory");
    double *xyz = tm.xyz;
    int *tri = tm.tri, nv = tm.nv, nf = tm.nf;
    double *uv = xy_of(xyz, nv);
    for (int v = 0; v < nv; v++) {
        double x = uv[2 * v] - 0.5, y = uv[2 * v + 1] - 0.5;
        double r = fmax(fabs(x), fabs(y)), n = hypot(x, y);
        double k = n > 0 ? 0.3 * r / n : 0; /* square -> disc of radius 0.3 */
        uv[2 * v] = 0.5 + 0.4 * k * x / 0.3 + 0.05 * x;
        uv[2 * v + 1] = 0.45 + 0.4 * k * y / 0.3;
    }
    struct ap_mesh m = {nv, nf, xyz, tri};
    struct ap_grid g;
    struct ap_error err = {0};
    int rows = 15, cols = 15, outside = 0;
    CHECK(ap_remesh_grid(&m, uv, rows, cols, &g, &err) == AP_OK, "%s", err.detail);
    for (int s = 0; s < rows * cols; s++) {
        double x = (double)(s % cols) / (cols - 1), y = (double)(s / cols) / (rows - 1);
        const double *b = g.bary + 3 * s;
        const int *t = tri + 3 * g.face[s];
        CHECK(b[0] >= 0 && b[1] >= 0 && b[2] >= 0 && fabs(b[0] + b[1] + b[2] - 1) < 1e-12,
              "bary of sample %d not in the triangle", s);
        double px = 0, py = 0;
        for (int k = 0; k < 3; k++) {
            px += b[k] * uv[2 * t[k]];
            py += b[k] * uv[2 * t[k] + 1];
        }
        double d = hypot(px - x, py - y), best = brute_dist(uv, tri, nf, x, y);
        double l[3];
        bary_of(uv, t, x, y, l);
        bool inside = l[0] >= -1e-12 && l[1] >= -1e-12 && l[2] >= -1e-12;
        if (!inside) {
            outside++;
            CHECK(fabs(d - best) < 1e-12, "sample %d: distance %g, nearest is %g", s, d, best);
        }
        /* the 3D point is the one of those barycentrics */
        for (int c = 0; c < 3; c++) {
            double q = 0;
            for (int k = 0; k < 3; k++)
                q += b[k] * xyz[3 * t[k] + c];
            CHECK(fabs(q - g.points[3 * s + c]) < 1e-14, "point of sample %d", s);
        }
    }
    CHECK(outside > 20, "fixture should leave many samples outside, got %d", outside);
    free(g.points);
    free(g.face);
    free(g.bary);
    free(uv);
    test_mesh_free(&tm);
}

/* The lowest face id that contains (x, y) by bary_of (margin m on every
 * coordinate), or -1. */
static int brute_lowest(const double *uv, const int *tri, int nf, double x, double y, double m)
{
    for (int f = 0; f < nf; f++) {
        double l[3];
        bary_of(uv, tri + 3 * f, x, y, l);
        if (l[0] >= m && l[1] >= m && l[2] >= m)
            return f;
    }
    return -1;
}

/* The first pass (a bijective map) and the bucket index (random UVs: every
 * box overlaps many samples) agree with brute force: the lowest containing
 * face, judged away from the tolerance band. */
static void test_lowest_containing_face_on_both_paths(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_grid(14, 14, TEST_DIAG_RANDOM, 77, &tm) == 0, "out of memory");
    struct ap_mesh m = {tm.nv, tm.nf, tm.xyz, tm.tri};
    struct test_rng r;
    test_rng_seed(&r, 5);
    for (int path = 0; path < 2; path++) {
        double *uv = xy_of(tm.xyz, tm.nv);
        for (int v = 0; path == 1 && v < tm.nv; v++) {
            uv[2 * v] = test_rng_range(&r, -0.1, 1.1);
            uv[2 * v + 1] = test_rng_range(&r, -0.1, 1.1);
        }
        struct ap_grid g;
        struct ap_error err = {0};
        int rows = 17, cols = 19, checked = 0;
        CHECK(ap_remesh_grid(&m, uv, rows, cols, &g, &err) == AP_OK, "%s", err.detail);
        for (int s = 0; s < rows * cols && g.face; s++) {
            double x = (double)(s % cols) / (cols - 1), y = (double)(s / cols) / (rows - 1);
            int clear = brute_lowest(uv, tm.tri, tm.nf, x, y, 1e-9);
            int loose = brute_lowest(uv, tm.tri, tm.nf, x, y, -1e-9);
            if (clear < 0 || clear != loose)
                continue; /* outside, or on an edge: the tolerance decides */
            checked++;
            CHECK(g.face[s] == clear, "path %d sample %d: face %d, lowest containing %d", path, s,
                  g.face[s], clear);
        }
        CHECK(checked > rows * cols / 2, "path %d: only %d samples checked", path, checked);
        free(g.points);
        free(g.face);
        free(g.bary);
        free(uv);
    }
    test_mesh_free(&tm);
}

static void test_degenerate_uv_triangles(void)
{
    /* every vertex of a 5x5 grid collapsed onto the diagonal u = v: all UV
     * triangles have zero area; every sample gets the closest point */
    struct test_mesh tm;
    CHECK(test_mesh_grid(5, 5, TEST_DIAG_RANDOM, 505, &tm) == 0, "out of memory");
    double *xyz = tm.xyz;
    int *tri = tm.tri, nv = tm.nv, nf = tm.nf;
    double *uv = xy_of(xyz, nv);
    for (int v = 0; v < nv; v++)
        uv[2 * v + 1] = uv[2 * v];
    struct ap_mesh m = {nv, nf, xyz, tri};
    struct ap_grid g;
    struct ap_error err = {0};
    CHECK(ap_remesh_grid(&m, uv, 6, 6, &g, &err) == AP_OK, "%s", err.detail);
    for (int s = 0; s < 36; s++) {
        double x = (double)(s % 6) / 5, y = (double)(s / 6) / 5;
        const double *b = g.bary + 3 * s;
        const int *t = tri + 3 * g.face[s];
        CHECK(isfinite(g.points[3 * s]) && isfinite(g.points[3 * s + 1]), "sample %d", s);
        double px = 0, py = 0;
        for (int k = 0; k < 3; k++) {
            px += b[k] * uv[2 * t[k]];
            py += b[k] * uv[2 * t[k] + 1];
        }
        /* the closest point of the diagonal is ((x+y)/2, (x+y)/2) */
        double c = 0.5 * (x + y);
        CHECK(fabs(px - c) < 1e-12 && fabs(py - c) < 1e-12, "sample %d: (%g,%g)", s, px, py);
    }
    free(g.points);
    free(g.face);
    free(g.bary);
    free(uv);
    test_mesh_free(&tm);
}

static void test_bad_size(void)
{
    double xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0}, uv[6] = {0, 0, 1, 0, 0, 1};
    int tri[3] = {0, 1, 2};
    struct ap_mesh m = {3, 1, xyz, tri};
    struct ap_grid g;
    struct ap_error err = {0};
    CHECK(ap_remesh_grid(&m, uv, 1, 5, &g, &err) == AP_EINVAL, "1 row accepted");
    CHECK(g.points == NULL && g.rows == 0, "grid not empty on failure");
    /* 65536 x 65536 samples do not fit the int sample ids (and 3 * 8 bytes
     * per sample would overflow a 32-bit size): refused before allocating */
    CHECK(ap_remesh_grid(&m, uv, 65536, 65536, &g, &err) == AP_ELIMIT, "2^32 samples accepted");
    CHECK(g.points == NULL && g.rows == 0, "grid not empty on failure");
    CHECK(ap_remesh_grid(&m, uv, INT_MAX, INT_MAX, &g, &err) == AP_ELIMIT,
          "INT_MAX^2 samples accepted");
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"identity map of a flat square returns the sample positions", test_identity_map},
        {"samples outside every triangle get the exact closest point",
         test_outside_gets_closest_point},
        {"zero-area UV triangles: closest point, no division by zero",
         test_degenerate_uv_triangles},
        {"the lowest containing face, by the first pass and by the bucket index",
         test_lowest_containing_face_on_both_paths},
        {"a grid smaller than 2x2 is AP_EINVAL, over INT_MAX samples AP_ELIMIT", test_bad_size},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

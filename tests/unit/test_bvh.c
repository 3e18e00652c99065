/*
 * test_bvh.c -- the exact nearest-triangle search (core/bvh.c) and the
 * closest point on a triangle under it (core/point_triangle.c): equal to a
 * linear scan whatever the candidate, on Morton-built and caller-ordered
 * trees, with boxes that contain their triangles after the rounding to
 * single precision, on slivers, zero-area triangles and far coordinates.
 */
#include "core/bvh.h"
#include "core/point_triangle.h"
#include "tests/support/mesh_gen.h"
#include "tests/support/testlib.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Brute force: exact squared distance from p to the nearest of nt triangles. */
static double brute_d2(const double *xyz, const int *tri, int nt, const double *p)
{
    double best = INFINITY;
    for (int t = 0; t < nt; t++) {
        const int *c = tri + 3 * t;
        best = fmin(best,
                    ap_point_triangle_d2(p, xyz + 3 * c[0], xyz + 3 * c[1], xyz + 3 * c[2], NULL));
    }
    return best;
}

/* For random points near and far: the search equals the scan with no
 * candidate, a random one and the true answer; the slot's triangle is the
 * caller's triangle id[slot]. */
static void check_tree(const struct ap_bvh *b, const double *xyz, const int *tri, int nt,
                       double spread, uint64_t seed)
{
    struct test_rng rng;
    test_rng_seed(&rng, seed);
    int bad = -1;
    for (int k = 0; k < 400 && bad < 0; k++) {
        double p[3] = {test_rng_range(&rng, -1.5, 1.5), test_rng_range(&rng, -1.5, 1.5),
                       test_rng_range(&rng, -0.5, 0.5) * (k % 3 ? 0.2 : 4.0) * spread};
        double want = brute_d2(xyz, tri, nt, p);
        for (int mode = 0; mode < 3; mode++) {
            struct ap_bvh_hit h = {-1, INFINITY};
            if (mode == 1)
                h.slot = (int)(test_rng_next(&rng) % (uint64_t)nt);
            if (mode == 2) {
                h.slot = 0;
                for (int s = 0; s < nt; s++)
                    if (ap_bvh_slot_d2(b, s, p) == want)
                        h.slot = s;
            }
            if (h.slot >= 0)
                h.d2 = ap_bvh_slot_d2(b, h.slot, p);
            ap_bvh_nearest_from(b, p, &h);
            const int *c = tri + 3 * b->id[h.slot];
            double again =
                ap_point_triangle_d2(p, xyz + 3 * c[0], xyz + 3 * c[1], xyz + 3 * c[2], NULL);
            if (!(h.d2 == want && again == want))
                bad = k;
        }
    }
    CHECK(bad < 0, "point %d: the search differs from the linear scan", bad);
}

/* Every slot in the leaf that names it, every node's box around its
 * triangles' corners (as doubles), children next to each other. */
static void check_structure(const struct ap_bvh *b)
{
    int bad = -1, *seen = calloc((size_t)b->ntri, sizeof *seen);
    for (int n = 0; n < b->nnodes && bad < 0; n++) {
        if (n == 1)
            continue; /* the gap that aligns the pairs */
        const struct ap_bvh_node *nd = &b->node[n];
        if (nd->count == 0) {
            if (b->parent[nd->first] != n || b->parent[nd->first + 1] != n || nd->first % 2)
                bad = n;
            continue;
        }
        for (int s = nd->first; s < nd->first + nd->count; s++) {
            seen[s]++;
            if (b->leaf[s] != n)
                bad = n;
            for (int k = 0; k < 3; k++)
                for (int c = 0; c < 3; c++) {
                    double x = b->xyz[3 * b->tri[3 * s + k] + c];
                    for (int up = n; up >= 0; up = b->parent[up])
                        if (!(b->node[up].lo[c] <= x && x <= b->node[up].hi[c]))
                            bad = n;
                }
        }
    }
    for (int s = 0; s < b->ntri && bad < 0; s++)
        if (seen[s] != 1)
            bad = s;
    CHECK(bad < 0, "node or slot %d breaks the tree's invariants", bad);
    free(seen);
}

static void test_morton_tree_is_exact(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_bumpy_patch(900, 4, &tm) == 0, "out of memory");
    struct ap_bvh b;
    struct ap_error err = {0};
    CHECK(ap_bvh_build(tm.xyz, tm.tri, tm.nf, &b, &err) == AP_OK, "%s", err.detail);
    check_structure(&b);
    check_tree(&b, tm.xyz, tm.tri, tm.nf, 1.0, 3);
    ap_bvh_free(&b);
    ap_bvh_free(&b); /* idempotent */
    test_mesh_free(&tm);
}

/* Far from the origin (1e7) the float boxes round a lot: still exact. */
static void test_far_coordinates(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_bumpy_patch(400, 9, &tm) == 0, "out of memory");
    for (int i = 0; i < 3 * tm.nv; i++)
        tm.xyz[i] = 1e7 + 1e-3 * tm.xyz[i];
    struct ap_bvh b;
    struct ap_error err = {0};
    CHECK(ap_bvh_build(tm.xyz, tm.tri, tm.nf, &b, &err) == AP_OK, "%s", err.detail);
    check_structure(&b);
    struct test_rng rng;
    test_rng_seed(&rng, 5);
    int bad = -1;
    for (int k = 0; k < 200 && bad < 0; k++) {
        double p[3];
        for (int c = 0; c < 3; c++)
            p[c] = 1e7 + 1e-3 * test_rng_range(&rng, -1.2, 1.2);
        double d2;
        int s = ap_bvh_nearest(&b, p, k % 2 ? k % tm.nf : -1, &d2);
        if (s < 0 || d2 != brute_d2(tm.xyz, tm.tri, tm.nf, p))
            bad = k;
    }
    CHECK(bad < 0, "point %d differs from the scan", bad);
    ap_bvh_free(&b);
    test_mesh_free(&tm);
}

/* A caller's order and codes (a grid's cells in 2D Morton order, two
 * triangles each), degenerate triangles and repeated codes included. */
static void test_sorted_build(void)
{
    int n = 9, nt = 2 * (n - 1) * (n - 1), t = 0;
    double *xyz = malloc(sizeof(double) * 3 * n * n);
    int *tri = malloc(sizeof(int) * 3 * nt), *copy = malloc(sizeof(int) * 3 * nt);
    uint32_t *code = malloc(sizeof(uint32_t) * nt);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            double *p = xyz + 3 * (j * n + i);
            p[0] = i / (n - 1.0) * 2 - 1;
            p[1] = j / (n - 1.0) * 2 - 1;
            p[2] = 0.3 * sin(3 * p[0]) * cos(2 * p[1]);
        }
    memcpy(xyz + 3 * (2 * n + 2), xyz + 3 * (2 * n + 3), sizeof(double) * 3); /* a zero edge */
    for (uint32_t z = 0; z < 256 && t < nt; z++) {                            /* Morton order */
        uint32_t i = 0, j = 0;
        for (int bit = 0; bit < 4; bit++) {
            i |= ((z >> (2 * bit)) & 1u) << bit;
            j |= ((z >> (2 * bit + 1)) & 1u) << bit;
        }
        if (i >= (uint32_t)n - 1 || j >= (uint32_t)n - 1)
            continue;
        int s00 = (int)(j * n + i), c[6] = {s00, s00 + 1, s00 + n + 1, s00, s00 + n + 1, s00 + n};
        for (int h = 0; h < 2; h++, t++) {
            memcpy(tri + 3 * t, c + 3 * h, sizeof(int) * 3);
            code[t] = ap_morton_spread2(i) | ap_morton_spread2(j) << 1;
        }
    }
    memcpy(copy, tri, sizeof(int) * 3 * nt);
    struct ap_bvh b;
    struct ap_error err = {0};
    CHECK(ap_bvh_build_sorted(xyz, tri, code, nt, &b, &err) == AP_OK, "%s", err.detail);
    check_structure(&b);
    check_tree(&b, xyz, copy, nt, 1.0, 8);
    ap_bvh_free(&b);
    free(xyz);
    free(copy);
    free(code);
}

/* Every centroid the same (one triangle repeated), and a single triangle. */
static void test_repeated_and_single(void)
{
    double xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    int tri[3 * 40];
    for (int t = 0; t < 40; t++) {
        tri[3 * t] = 0;
        tri[3 * t + 1] = 1;
        tri[3 * t + 2] = 2;
    }
    struct ap_bvh b;
    struct ap_error err = {0};
    for (int nt = 1; nt <= 40; nt += 39) {
        CHECK(ap_bvh_build(xyz, tri, nt, &b, &err) == AP_OK, "%s", err.detail);
        check_structure(&b);
        check_tree(&b, xyz, tri, nt, 1.0, 11);
        ap_bvh_free(&b);
    }
    struct ap_bvh untouched = {.ntri = 77};
    CHECK(ap_bvh_build(xyz, tri, 0, &untouched, &err) == AP_EINVAL, "no triangles");
    CHECK(untouched.ntri == 77, "output touched on failure");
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
            double below = ap_point_triangle_d2_below(p, a, b, cc, d2 * 0.5, NULL);
            CHECK(below == d2 || below == INFINITY, "triangle %d: bounded query %g", t, below);
        }
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"Morton tree: nearest equals a linear scan, any candidate", test_morton_tree_is_exact},
        {"far coordinates: float boxes still exact", test_far_coordinates},
        {"caller-ordered tree (grid cells), degenerate triangles", test_sorted_build},
        {"repeated centroids, one triangle, none", test_repeated_and_single},
        {"closest point on slivers and zero-area triangles", test_point_triangle_degenerate},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

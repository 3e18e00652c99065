/*
 * test_schemes.c -- whole-mesh properties of the schemes, through
 * ap_parameterize, each test named for the claim of [G] or [N] it checks.
 *
 * [G]   I. Guskov, "An anisotropic mesh parameterization scheme".
 * [F97] M. S. Floater, CAGD 14 (1997).
 * [N]   docs/conventions.md.
 *
 * planar reproduction   floater and floater1997 reproduce a planar
 *                       triangulation whose boundary is fixed at its own
 *                       positions; the umbrella does not     [F97], [G §2.2]
 * β = 0                 the anisotropic schemes are the paper's Floater
 * no flips              convex-combination schemes never flip  [G §2], [N] "Validity"
 * Figure 5              a field on the left half of a flat grid squeezes that
 *                       half in the parameter plane as β grows  [G §3.3]
 * invariances           face order, where each face starts, rotation,
 *                       translation and scale change nothing   [N] "Orientation"
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/ap.h"
#include "tests/support/mesh_gen.h"
#include "tests/support/mesh_load.h"
#include "tests/support/testlib.h"

static enum ap_status run(const struct test_mesh *tm, const struct ap_options *o,
                          struct ap_result *res, const char *what)
{
    struct ap_mesh m = test_mesh_view(tm);
    struct ap_error err;
    memset(&err, 0, sizeof err);
    memset(res, 0, sizeof *res);
    enum ap_status st = ap_parameterize(&m, o, res, &err);
    CHECK(st == AP_OK, "%s: %s: %s", what, ap_status_code(st), err.detail);
    return st;
}

/* Largest |uv - xy| over interior (boundary) vertices of a square mesh. */
static void planar_errors(const struct test_mesh *tm, const double *uv, double *interior,
                          double *boundary)
{
    *interior = *boundary = 0;
    int n = (int)lround(sqrt((double)tm->nv));
    for (int v = 0; v < tm->nv; v++) {
        int i = v % n, j = v / n;
        double e = fmax(fabs(uv[2 * v] - tm->xyz[3 * v]), fabs(uv[2 * v + 1] - tm->xyz[3 * v + 1]));
        if (i == 0 || j == 0 || i == n - 1 || j == n - 1)
            *boundary = fmax(*boundary, e);
        else
            *interior = fmax(*interior, e);
    }
}

static void test_planar_reproduction(void)
{
    const int sizes[] = {6, 12, 25};
    for (int q = 0; q < 3; q++) {
        for (uint64_t seed = 1; seed <= 3; seed++) {
            struct test_mesh tm;
            int n = sizes[q];
            CHECK(test_mesh_square(n, 0.15, seed, &tm) == 0, "out of memory");
            struct ap_options o;
            ap_options_init(&o);
            o.has_corners = true;
            test_square_corners(n, o.corners);
            const enum ap_scheme schemes[] = {AP_SCHEME_FLOATER, AP_SCHEME_FLOATER1997,
                                              AP_SCHEME_UNIFORM};
            for (int s = 0; s < 3; s++) {
                struct ap_result res;
                o.scheme = schemes[s];
                if (run(&tm, &o, &res, ap_scheme_name(o.scheme)) != AP_OK)
                    continue;
                double ei, eb;
                planar_errors(&tm, res.uv, &ei, &eb);
                CHECK(eb <= 1e-12, "n=%d seed %d: boundary is not at its own positions (%.3g)", n,
                      (int)seed, eb);
                if (schemes[s] == AP_SCHEME_UNIFORM)
                    CHECK(ei > 1e-3, "n=%d seed %d: uniform reproduced the plane (max error %.3g)",
                          n, (int)seed, ei);
                else
                    CHECK(ei <= 1e-9, "n=%d seed %d: %s max interior error %.3g", n, (int)seed,
                          ap_scheme_name(schemes[s]), ei);
                if (seed == 1)
                    printf("# n=%-3d %-12s max interior |uv - xy| = %.3g\n", n,
                           ap_scheme_name(schemes[s]), ei);
                ap_result_free(&res);
            }
            test_mesh_free(&tm);
        }
    }
}

/* [N] "Direction field": a zero vector means no stretch on that face, so the
 * anisotropic schemes with a zero field reproduce the plane at any β. */
static void test_zero_field_reproduces_plane(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_square(14, 0.15, 7, &tm) == 0, "out of memory");
    double *zero = calloc(3 * (size_t)tm.nf, sizeof *zero);
    const enum ap_scheme schemes[] = {AP_SCHEME_CLAMPED, AP_SCHEME_ANISOTROPIC,
                                      AP_SCHEME_CONSERVATIVE};
    for (int s = 0; zero && s < 3; s++) {
        for (int withf = 0; withf < 2; withf++) {
            struct ap_options o;
            ap_options_init(&o);
            o.has_corners = true;
            test_square_corners(14, o.corners);
            o.scheme = schemes[s];
            o.beta = 1e4;
            o.directions = withf ? zero : NULL;
            struct ap_result res;
            if (run(&tm, &o, &res, ap_scheme_name(o.scheme)) != AP_OK)
                continue;
            double ei, eb;
            planar_errors(&tm, res.uv, &ei, &eb);
            CHECK(ei <= 1e-9, "%s β=1e4 %s field: max interior error %.3g",
                  ap_scheme_name(o.scheme), withf ? "zero" : "no", ei);
            ap_result_free(&res);
        }
    }
    free(zero);
    test_mesh_free(&tm);
}

static void test_beta_zero_is_floater(void)
{
    struct test_mesh_set set;
    int n = test_mesh_set_load(test_meshes_dir(), &set);
    CHECK(n > 0, "no shared meshes under %s", test_meshes_dir());
    for (int i = 0; i < n; i++) {
        const struct test_mesh *tm = &set.meshes[i];
        double *h = test_field_radial(tm, NULL, 1.0 / test_mesh_bbox_diagonal(tm));
        struct ap_options o;
        ap_options_init(&o);
        o.directions = h;
        o.scheme = AP_SCHEME_FLOATER;
        struct ap_result ref;
        if (run(tm, &o, &ref, set.names[i]) != AP_OK) {
            free(h);
            continue;
        }
        const enum ap_scheme schemes[] = {AP_SCHEME_ANISOTROPIC, AP_SCHEME_CLAMPED,
                                          AP_SCHEME_CONSERVATIVE};
        for (int s = 0; s < 3; s++) {
            struct ap_result res;
            o.scheme = schemes[s];
            o.beta = 0;
            if (run(tm, &o, &res, set.names[i]) != AP_OK)
                continue;
            double worst = 0;
            int at = -1;
            for (int v = 0; v < tm->nv; v++) {
                double e = fmax(fabs(res.uv[2 * v] - ref.uv[2 * v]),
                                fabs(res.uv[2 * v + 1] - ref.uv[2 * v + 1]));
                if (e > worst)
                    worst = e, at = v;
            }
            CHECK(worst <= 1e-14, "%s %s β=0: differs from floater by %.3g at vertex %d",
                  set.names[i], ap_scheme_name(schemes[s]), worst, at);
            ap_result_free(&res);
        }
        ap_result_free(&ref);
        free(h);
    }
    test_mesh_set_free(&set);
}

static void test_no_flips(void)
{
    struct test_mesh_set set;
    int n = test_mesh_set_load(test_meshes_dir(), &set);
    CHECK(n > 0, "no shared meshes under %s", test_meshes_dir());
    const double betas[] = {1, 100, 1e4, 1e6};
    int anis_neg_and_flip = 0;
    for (int i = 0; i < n; i++) {
        const struct test_mesh *tm = &set.meshes[i];
        double *h = test_field_radial(tm, NULL, 1.0 / test_mesh_bbox_diagonal(tm));
        const enum ap_scheme schemes[] = {AP_SCHEME_CLAMPED, AP_SCHEME_CONSERVATIVE,
                                          AP_SCHEME_ANISOTROPIC};
        for (int s = 0; s < 3; s++) {
            for (int b = 0; b < 4; b++) {
                struct ap_options o;
                ap_options_init(&o);
                o.directions = h;
                o.scheme = schemes[s];
                o.beta = betas[b];
                struct ap_result res;
                struct ap_mesh m = test_mesh_view(tm);
                struct ap_error err;
                memset(&res, 0, sizeof res);
                memset(&err, 0, sizeof err);
                enum ap_status st = ap_parameterize(&m, &o, &res, &err);
                if (schemes[s] == AP_SCHEME_ANISOTROPIC) {
                    /* The unclamped system may even be singular: that is an
                     * error with detail, and an instance of what [G §3.1]
                     * warns about. */
                    if (st == AP_OK) {
                        printf("# %-20s anisotropic β=%-7g negative-weight vertices %4d, "
                               "flipped %4d, degenerate %d\n",
                               set.names[i], betas[b], res.negative_weights, res.validity.flipped,
                               res.validity.degenerate);
                        if (res.negative_weights > 0 && res.validity.flipped > 0)
                            anis_neg_and_flip++;
                    } else {
                        printf("# %-20s anisotropic β=%-7g %s: %s\n", set.names[i], betas[b],
                               ap_status_code(st), err.detail);
                        CHECK(st == AP_ESOLVE, "anisotropic: unexpected %s", ap_status_code(st));
                    }
                    ap_result_free(&res);
                    continue;
                }
                CHECK(st == AP_OK, "%s %s β=%g: %s: %s", set.names[i], ap_scheme_name(schemes[s]),
                      betas[b], ap_status_code(st), err.detail);
                if (st != AP_OK)
                    continue;
                CHECK(res.validity.flipped == 0, "%s %s β=%g: %d flipped faces (min area %.3g)",
                      set.names[i], ap_scheme_name(schemes[s]), betas[b], res.validity.flipped,
                      res.validity.min_signed_area);
                CHECK(res.negative_weights == 0, "%s %s β=%g: %d vertices with α <= 0",
                      set.names[i], ap_scheme_name(schemes[s]), betas[b], res.negative_weights);
                CHECK(res.validity.outside == 0, "%s %s β=%g: %d vertices outside the square",
                      set.names[i], ap_scheme_name(schemes[s]), betas[b], res.validity.outside);
                if (res.validity.degenerate)
                    printf("# %-20s %s β=%g: %d degenerate faces (not flipped)\n", set.names[i],
                           ap_scheme_name(schemes[s]), betas[b], res.validity.degenerate);
                ap_result_free(&res);
            }
        }
        free(h);
    }
    CHECK(anis_neg_and_flip > 0,
          "anisotropic never gave both negative weights and flipped faces on the shared meshes");
    test_mesh_set_free(&set);
}

/* The same on a generated bumpy patch of 4900 vertices, up to β = 1e12 (the
 * convex-combination schemes never flip in exact arithmetic; in floating
 * point, squeezed triangles may only become degenerate [N] "Validity"). */
static void test_no_flips_generated(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_bumpy_patch(4900, 2024, &tm) == 0, "out of memory");
    double *h = test_field_radial(&tm, NULL, 1.0 / test_mesh_bbox_diagonal(&tm));
    const double betas[] = {1, 100, 1e4, 1e6, 1e12};
    const enum ap_scheme schemes[] = {AP_SCHEME_CLAMPED, AP_SCHEME_CONSERVATIVE};
    for (int s = 0; h && s < 2; s++) {
        for (int b = 0; b < 5; b++) {
            struct ap_options o;
            ap_options_init(&o);
            o.directions = h;
            o.scheme = schemes[s];
            o.beta = betas[b];
            struct ap_result res;
            if (run(&tm, &o, &res, "bumpy patch") != AP_OK)
                continue;
            CHECK(res.validity.flipped == 0 && res.negative_weights == 0,
                  "bumpy patch %s β=%g: %d flipped, %d vertices with α <= 0",
                  ap_scheme_name(o.scheme), o.beta, res.validity.flipped, res.negative_weights);
            printf("# bumpy patch 4900 %-12s β=%-6g flipped %d degenerate %d min area %.3g\n",
                   ap_scheme_name(o.scheme), o.beta, res.validity.flipped, res.validity.degenerate,
                   res.validity.min_signed_area);
            ap_result_free(&res);
        }
    }
    free(h);
    test_mesh_free(&tm);
}

/* --------------------------------------------------------- invariances */

static double max_uv_diff(const struct ap_result *a, const struct ap_result *b, int nv)
{
    double w = 0;
    for (int i = 0; i < 2 * nv; i++)
        w = fmax(w, fabs(a->uv[i] - b->uv[i]));
    return w;
}

static double max_beta_rel_diff(const struct ap_result *a, const struct ap_result *b, int nv)
{
    double w = 0;
    for (int v = 0; v < nv; v++) {
        double x = a->beta_max[v], y = b->beta_max[v];
        if (isnan(x) || isnan(y) || isinf(x) || isinf(y)) {
            if (!((isnan(x) && isnan(y)) || x == y))
                w = INFINITY;
            continue;
        }
        w = fmax(w, fabs(x - y) / fmax(fabs(x), fabs(y)));
    }
    return w;
}

/* Solves mesh a with field ha and its transformed copy b with field hb under
 * scheme s at β = 100, and checks that UVs, β_max and the corners agree
 * (what names the transformation in the messages). */
static void check_same_map(const struct test_mesh *a, const double *ha, const struct test_mesh *b,
                           const double *hb, enum ap_scheme s, const char *name, const char *what,
                           double uv_tol, double beta_tol)
{
    struct ap_options o;
    struct ap_result ra, rb;
    ap_options_init(&o);
    o.scheme = s;
    o.beta = 100;
    o.directions = ha;
    if (run(a, &o, &ra, name) != AP_OK)
        return;
    o.directions = hb;
    if (run(b, &o, &rb, name) == AP_OK) {
        double du = max_uv_diff(&ra, &rb, a->nv), db = max_beta_rel_diff(&ra, &rb, a->nv);
        CHECK(du <= uv_tol, "%s %s: %s moves the UVs by %.3g", name, ap_scheme_name(s), what, du);
        CHECK(db <= beta_tol, "%s %s: %s changes β_max by %.3g (relative)", name, ap_scheme_name(s),
              what, db);
        CHECK(memcmp(ra.corners, rb.corners, sizeof ra.corners) == 0, "%s %s: %s changes corners",
              name, ap_scheme_name(s), what);
        ap_result_free(&rb);
    }
    ap_result_free(&ra);
}

/* [N] "Orientation": results must not depend on where a ring starts. Listing
 * the faces in another order, each starting at another vertex, is the same
 * mesh; every scheme must give the same UVs and β_max. */
static void test_face_order_independent(void)
{
    struct test_mesh_set set;
    int n = test_mesh_set_load(test_meshes_dir(), &set);
    CHECK(n > 0, "no shared meshes under %s", test_meshes_dir());
    struct test_rng rng;
    test_rng_seed(&rng, 99);
    for (int i = 0; i < n; i++) {
        const struct test_mesh *tm = &set.meshes[i];
        struct test_mesh pm = *tm;
        pm.tri = malloc(3 * sizeof(int) * (size_t)tm->nf);
        double *h = test_field_radial(tm, NULL, 1.0 / test_mesh_bbox_diagonal(tm));
        double *ph = malloc(3 * sizeof(double) * (size_t)tm->nf);
        int *perm = malloc(sizeof(int) * (size_t)tm->nf);
        if (!pm.tri || !h || !ph || !perm) {
            CHECK(false, "out of memory");
            free(pm.tri), free(h), free(ph), free(perm);
            continue;
        }
        for (int f = 0; f < tm->nf; f++)
            perm[f] = f;
        for (int f = tm->nf - 1; f > 0; f--) {
            int g = (int)(test_rng_next(&rng) % (uint64_t)(f + 1)), t = perm[f];
            perm[f] = perm[g], perm[g] = t;
        }
        for (int f = 0; f < tm->nf; f++) {
            int r = (int)(test_rng_next(&rng) % 3);
            for (int c = 0; c < 3; c++)
                pm.tri[3 * f + c] = tm->tri[3 * perm[f] + (c + r) % 3];
            memcpy(ph + 3 * f, h + 3 * perm[f], 3 * sizeof(double));
        }
        for (int s = 0; s < AP_SCHEME_COUNT; s++)
            check_same_map(tm, h, &pm, ph, (enum ap_scheme)s, set.names[i], "reordering faces",
                           1e-10, 1e-12);
        free(pm.tri), free(h), free(ph), free(perm);
    }
    test_mesh_set_free(&set);
}

/* The construction only uses lengths and angles (polar maps) and β_max does
 * not depend on the mesh's size ([N] "The scale of β"): rotating,
 * translating and scaling the mesh (and rotating the field with it, keeping
 * its length) leaves the map unchanged. */
static void test_similarity_invariant(void)
{
    struct test_mesh_set set;
    int n = test_mesh_set_load(test_meshes_dir(), &set);
    CHECK(n > 0, "no shared meshes under %s", test_meshes_dir());
    const double c = cos(0.7), sn = sin(0.7);
    /* rotation about the axis (1,1,1)/√3 by 0.7 rad, Rodrigues' formula */
    double k[3] = {1 / sqrt(3.0), 1 / sqrt(3.0), 1 / sqrt(3.0)}, R[3][3];
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
            R[a][b] = (a == b ? c : 0) + (1 - c) * k[a] * k[b];
    R[0][1] -= sn * k[2], R[0][2] += sn * k[1], R[1][0] += sn * k[2];
    R[1][2] -= sn * k[0], R[2][0] -= sn * k[1], R[2][1] += sn * k[0];
    for (int i = 0; i < n; i++) {
        const struct test_mesh *tm = &set.meshes[i];
        double *h = test_field_radial(tm, NULL, 1.0 / test_mesh_bbox_diagonal(tm));
        struct test_mesh mm = *tm;
        mm.xyz = malloc(3 * sizeof(double) * (size_t)tm->nv);
        double *mh = malloc(3 * sizeof(double) * (size_t)tm->nf);
        if (!h || !mm.xyz || !mh) {
            CHECK(false, "out of memory");
            free(h), free(mm.xyz), free(mh);
            continue;
        }
        for (int v = 0; v < tm->nv; v++)
            for (int a = 0; a < 3; a++)
                mm.xyz[3 * v + a] = 10 * (R[a][0] * tm->xyz[3 * v] + R[a][1] * tm->xyz[3 * v + 1] +
                                          R[a][2] * tm->xyz[3 * v + 2]) +
                                    (a + 1) * 3.5;
        for (int f = 0; f < tm->nf; f++)
            for (int a = 0; a < 3; a++)
                mh[3 * f + a] =
                    R[a][0] * h[3 * f] + R[a][1] * h[3 * f + 1] + R[a][2] * h[3 * f + 2];
        const enum ap_scheme schemes[] = {AP_SCHEME_FLOATER, AP_SCHEME_CLAMPED,
                                          AP_SCHEME_CONSERVATIVE};
        for (int s = 0; s < 3; s++)
            check_same_map(tm, h, &mm, mh, schemes[s], set.names[i], "a similarity", 1e-9, 1e-9);
        free(h), free(mm.xyz), free(mh);
    }
    test_mesh_set_free(&set);
}

/* ----------------------------------------------------------- Figure 5 */

#define FIG5_N    21
#define FIG5_GRID 41

struct fig5 {
    double mean_dudx;  /* mean |∂u/∂x| over the left-half faces */
    double share_left; /* share of grid samples whose 3D x < 0.5 */
    int flipped, negative;
};

static enum ap_status figure5(const struct test_mesh *tm, const double *h, enum ap_scheme s,
                              double beta, struct fig5 *out)
{
    struct ap_options o;
    ap_options_init(&o);
    o.scheme = s;
    o.beta = beta;
    o.directions = h;
    o.grid_rows = o.grid_cols = FIG5_GRID;
    struct ap_result res;
    char what[64];
    snprintf(what, sizeof what, "Figure 5 %s β=%g", ap_scheme_name(s), beta);
    enum ap_status st = run(tm, &o, &res, what);
    if (st != AP_OK)
        return st;
    double sum = 0;
    int cnt = 0;
    for (int f = 0; f < tm->nf; f++) {
        const int *t = tm->tri + 3 * f;
        const double *a = tm->xyz + 3 * t[0], *b = tm->xyz + 3 * t[1], *c = tm->xyz + 3 * t[2];
        if ((a[0] + b[0] + c[0]) / 3 >= 0.5)
            continue;
        /* u linear on the flat triangle: ∇u from the two edge equations. */
        double e1[2] = {b[0] - a[0], b[1] - a[1]}, e2[2] = {c[0] - a[0], c[1] - a[1]};
        double du1 = res.uv[2 * t[1]] - res.uv[2 * t[0]], du2 = res.uv[2 * t[2]] - res.uv[2 * t[0]];
        double det = e1[0] * e2[1] - e1[1] * e2[0];
        double gx = (du1 * e2[1] - du2 * e1[1]) / det;
        sum += fabs(gx);
        cnt++;
    }
    out->mean_dudx = sum / cnt;
    int left = 0, total = res.grid.rows * res.grid.cols;
    for (int k = 0; k < total; k++)
        if (res.grid.points[3 * k] < 0.5 - 1e-9)
            left++;
    out->share_left = (double)left / total;
    out->flipped = res.validity.flipped;
    out->negative = res.negative_weights;
    ap_result_free(&res);
    return AP_OK;
}

static void test_figure5(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_square(FIG5_N, 0, 2003, &tm) == 0, "out of memory");
    double *h = calloc(3 * (size_t)tm.nf, sizeof *h);
    CHECK(h != NULL, "out of memory");
    if (!h)
        return;
    for (int f = 0; f < tm.nf; f++) {
        const int *t = tm.tri + 3 * f;
        double cx = (tm.xyz[3 * t[0]] + tm.xyz[3 * t[1]] + tm.xyz[3 * t[2]]) / 3;
        if (cx < 0.5)
            h[3 * f] = 1.0;
    }
    const double betas[] = {0, 100, 1600, 25600};
    const enum ap_scheme schemes[] = {AP_SCHEME_CLAMPED, AP_SCHEME_CONSERVATIVE,
                                      AP_SCHEME_ANISOTROPIC};
    struct fig5 all[3][4];
    bool all_ok = true;
    for (int s = 0; s < 3; s++) {
        struct fig5 *r = all[s];
        bool ok = true;
        for (int b = 0; b < 4; b++)
            ok = ok && figure5(&tm, h, schemes[s], betas[b], &r[b]) == AP_OK;
        all_ok = all_ok && ok;
        if (!ok)
            continue;
        for (int b = 0; b < 4; b++)
            printf("# Figure 5 %-12s β=%-6g mean |du/dx| left %.6f, samples x<0.5 %.4f, "
                   "flipped %d, α<=0 at %d\n",
                   ap_scheme_name(schemes[s]), betas[b], r[b].mean_dudx, r[b].share_left,
                   r[b].flipped, r[b].negative);
        /* β = 0 is Floater's scheme, which reproduces the planar grid. */
        CHECK(fabs(r[0].mean_dudx - 1) <= 1e-9, "%s β=0: mean |du/dx| = %.17g, want 1",
              ap_scheme_name(schemes[s]), r[0].mean_dudx);
        for (int b = 1; b < 4; b++)
            CHECK(r[b].mean_dudx < r[b - 1].mean_dudx,
                  "%s: mean |du/dx| over the left half did not decrease from β=%g (%.6f) to "
                  "β=%g (%.6f)",
                  ap_scheme_name(schemes[s]), betas[b - 1], r[b - 1].mean_dudx, betas[b],
                  r[b].mean_dudx);
        CHECK(r[3].share_left < 0.8 * r[0].share_left,
              "%s: share of samples with x < 0.5 at β=25600 is %.4f, β=0 %.4f (want < 0.8×)",
              ap_scheme_name(schemes[s]), r[3].share_left, r[0].share_left);
    }
    /* On this grid every h = (1,0,0) is parallel to an edge of its face, so
     * each stretch contribution -d_s d_0 is 0 or 1 (d = h·∇φ is -1, 1, 0 on
     * the corners of every half-cell): no A_stretch is negative, β_max = +∞,
     * every corner with a non-zero term counts as split, and the three
     * schemes coincide. */
    for (int s = 1; all_ok && s < 3; s++)
        for (int b = 0; b < 4; b++)
            CHECK(fabs(all[s][b].mean_dudx - all[0][b].mean_dudx) <= 1e-12 &&
                      all[s][b].share_left == all[0][b].share_left,
                  "Figure 5 β=%g: %s differs from clamped (%.17g vs %.17g)", betas[b],
                  ap_scheme_name(schemes[s]), all[s][b].mean_dudx, all[0][b].mean_dudx);
    free(h);
    test_mesh_free(&tm);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"planar reproduction: floater, floater1997 exact; uniform not", test_planar_reproduction},
        {"a zero direction field reproduces the plane at any β", test_zero_field_reproduces_plane},
        {"β = 0 gives exactly the floater result (anisotropic, clamped, conservative)",
         test_beta_zero_is_floater},
        {"no flips: clamped and conservative at β up to 1e6; anisotropic flips", test_no_flips},
        {"no flips on a generated patch: clamped and conservative up to β = 1e12",
         test_no_flips_generated},
        {"Figure 5: the left half squeezes as β grows", test_figure5},
        {"UVs do not depend on face order or where each face starts", test_face_order_independent},
        {"the map is invariant under rotation, translation and scaling", test_similarity_invariant},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof *cases));
}

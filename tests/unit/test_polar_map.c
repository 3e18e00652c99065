/*
 * test_polar_map.c -- the polar map's direction transfer on sliver rings,
 * down to per-vertex β_max, against an evaluation in quadruple precision.
 *
 * [G] I. Guskov, "An anisotropic mesh parameterization scheme", §3.1-3.2.
 * [N] docs/conventions.md, "Direction field", "Stretch term", "β_max",
 *     "Numerics on slivers".
 *
 * scan ring   an interior vertex of a scan-like mesh (coordinates around
 *             (12.3, -3.2, 7.8), ring radius about 0.5, a gentle bump, a
 *             generic rotation) whose neighbours 2 and 3 are `corner` radians
 *             apart seen from the centre: a thin cap (equal distances) or a
 *             needle (distances 0.61 and 0.38)
 * a, b        h ≈ a (x_k - x̄) + b (x_{k+1} - x̄)      [N] "Direction field"
 * ring_quad_* the reference of tests/support/ring_quad.h (__float128)
 *
 * The sliver test goes through ap_parameterize() (the ring as a fan mesh),
 * so it holds whatever shape the weights kernel takes inside.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/ap.h"
#include "core/polar_map.h"
#include "core/stencil.h"
#include "tests/support/ring_quad.h"
#include "tests/support/testlib.h"

#define NR 7 /* valence of the scan ring */

enum shape { CAP, NEEDLE };

struct scan_ring {
    double xc[3], x[3 * NR], h[3 * NR];
};

static void rotation(double R[3][3])
{
    double a = 0.7, b = -0.4, c = 1.3; /* z-y-x Euler angles, nothing special */
    R[0][0] = cos(a) * cos(b);
    R[0][1] = cos(a) * sin(b) * sin(c) - sin(a) * cos(c);
    R[0][2] = cos(a) * sin(b) * cos(c) + sin(a) * sin(c);
    R[1][0] = sin(a) * cos(b);
    R[1][1] = sin(a) * sin(b) * sin(c) + cos(a) * cos(c);
    R[1][2] = sin(a) * sin(b) * cos(c) - cos(a) * sin(c);
    R[2][0] = -sin(b);
    R[2][1] = cos(b) * sin(c);
    R[2][2] = cos(b) * cos(c);
}

static void scan_ring(double corner, enum shape shape, struct scan_ring *g)
{
    static const double ang[NR] = {0.0, 0.93, 1.87, 0.0, 3.01, 3.98, 5.07};
    static const double rad[NR] = {0.52, 0.47, 0.61, 0.38, 0.55, 0.49, 0.58};
    double R[3][3];

    rotation(R);
    g->xc[0] = 12.3456, g->xc[1] = -3.21, g->xc[2] = 7.77;
    for (int k = 0; k < NR; k++) {
        double dir = k == 3 ? ang[2] : ang[k], phi = k == 3 ? ang[2] + corner : ang[k];
        double r = k == 3 && shape == CAP ? rad[2] * (1 + 3e-3) : rad[k];
        /* the height's slope follows the direction only, so the pair stays
         * a sliver in 3D too */
        double slope = 0.08 * cos(dir) + 0.05 * sin(2 * dir);
        double p[3] = {r * cos(phi), r * sin(phi), r * slope};
        double hl[3] = {0.04 + 0.01 * sin(k), -0.025 + 0.01 * cos(k), 0.015};
        for (int i = 0; i < 3; i++) {
            g->x[3 * k + i] = g->xc[i] + R[i][0] * p[0] + R[i][1] * p[1] + R[i][2] * p[2];
            g->h[3 * k + i] = R[i][0] * hl[0] + R[i][1] * hl[1] + R[i][2] * hl[2];
        }
    }
}

/* β_max of the centre through the public API: the ring as a fan of NR
 * faces (0, k, k+1) around vertex 0, the direction of t_k on face k. */
static enum ap_status fan_beta_max(const struct scan_ring *g, double *beta_max)
{
    double xyz[3 * (NR + 1)];
    int tri[3 * NR];
    struct ap_options o;
    struct ap_result res;
    struct ap_error err;

    memcpy(xyz, g->xc, sizeof g->xc);
    memcpy(xyz + 3, g->x, sizeof g->x);
    for (int k = 0; k < NR; k++) {
        tri[3 * k] = 0;
        tri[3 * k + 1] = 1 + k;
        tri[3 * k + 2] = 1 + (k + 1) % NR;
    }
    struct ap_mesh m = {NR + 1, NR, xyz, tri};
    ap_options_init(&o);
    o.scheme = AP_SCHEME_CLAMPED;
    o.beta = 1.0;
    o.directions = g->h;
    enum ap_status st = ap_parameterize(&m, &o, &res, &err);
    if (st == AP_OK)
        *beta_max = res.beta_max[0];
    else
        fprintf(stderr, "# ap_parameterize: %s (%s)\n", ap_status_code(st), err.detail);
    ap_result_free(&res);
    return st;
}

static double rel_err(double got, double want)
{
    return fabs(got - want) / fabs(want);
}

static const char *shape_name(enum shape s)
{
    return s == CAP ? "cap" : "needle";
}

/* ------------------------------------------------------------------ tests */

/* The fit h ≈ a e1 + b e2 on the sliver triangle keeps 12 digits however
 * thin its corner at x̄: the Gram determinant as |e1×e2|² and accurate cross
 * products, not g11 g22 - g12² (which loses log10(1/θ²) digits). */
static void test_edge_coordinates_on_slivers(void)
{
    static const double corners[] = {0.3, 1e-3, 1e-5, 5e-6, 1e-6, 1e-7, 1e-8, 1e-9};
    double worst = 0;
    for (int s = CAP; s <= NEEDLE; s++) {
        for (size_t i = 0; i < sizeof corners / sizeof *corners; i++) {
            struct scan_ring g;
            double ab[2], want[2];
            scan_ring(corners[i], (enum shape)s, &g);
            ap_direction_coefficients(g.xc, g.x + 6, g.x + 9, g.h + 6, ab);
            ring_quad_edge_coordinates(g.xc, g.x + 6, g.x + 9, g.h + 6, want);
            double big = fmax(fabs(want[0]), fabs(want[1]));
            double e = fmax(fabs(ab[0] - want[0]), fabs(ab[1] - want[1])) / big;
            CHECK(e <= 1e-12, "%s corner %g: (a, b) = (%.17g, %.17g), quad (%.17g, %.17g)",
                  shape_name((enum shape)s), corners[i], ab[0], ab[1], want[0], want[1]);
            worst = fmax(worst, e);
        }
    }
    printf("# edge coordinates, corners 0.3 .. 1e-9 rad: worst relative error %.2g\n", worst);
}

/* f_[1],h of a linear function is its change along h, so for h = a ξ_k +
 * b ξ_{k+1} the printed d0..d2 on (0, ξ_k, ξ_{k+1}) are (-(a+b), a, b)
 * ([N] "Stretch term"): checked on every triangle of an ordinary ring. */
static void test_stretch_coefficients_identity(void)
{
    struct scan_ring g;
    double xi[2 * NR], phi[NR];
    scan_ring(0.4, NEEDLE, &g);
    ap_polar_map(NR, g.xc, g.x, xi, phi);
    for (int k = 0; k < NR; k++) {
        int k1 = (k + 1) % NR;
        double ab[2], h[2], d[3];
        double p[3][2] = {{0, 0}, {xi[2 * k], xi[2 * k + 1]}, {xi[2 * k1], xi[2 * k1 + 1]}};
        ap_direction_coefficients(g.xc, g.x + 3 * k, g.x + 3 * k1, g.h + 3 * k, ab);
        ap_direction_to_polar(g.xc, g.x + 3 * k, g.x + 3 * k1, g.h + 3 * k, p[1], p[2], h);
        ap_directional_difference(p, h, d);
        double want[3] = {-(ab[0] + ab[1]), ab[0], ab[1]};
        double big = fmax(fabs(want[0]), fmax(fabs(want[1]), fabs(want[2])));
        for (int s = 0; s < 3; s++)
            CHECK(fabs(d[s] - want[s]) <= 1e-12 * big, "t_%d: d%d = %.17g, identity %.17g", k, s,
                  d[s], want[s]);
    }
}

/* Builds the scan ring, evaluates β_max of its centre through
 * ap_parameterize() and in quad precision, checks that they agree to rel and
 * returns the relative error (NaN when either evaluation failed). */
static double check_beta_max(double corner, enum shape shape, double rel)
{
    struct scan_ring g;
    struct ring_quad q;
    double b = NAN;
    scan_ring(corner, shape, &g);
    int rc = ring_quad_evaluate(NR, g.xc, g.x, g.h, &q);
    CHECK(rc == 0, "reference refused the ring");
    CHECK(rc != 0 || fabs(q.theta_min / corner - 1) < 0.01 || corner > 0.05,
          "thinnest corner %.3g rad, meant %g", q.theta_min, corner);
    CHECK(isfinite(q.beta_max) && q.beta_max > 0, "reference β_max %g", q.beta_max);
    CHECK(fan_beta_max(&g, &b) == AP_OK, "ap_parameterize failed");
    double e = rel_err(b, q.beta_max);
    CHECK(e <= rel, "%s corner %g rad: β_max %.17g, quad %.17g, relative error %.2g",
          shape_name(shape), corner, b, q.beta_max, e);
    return e;
}

/* On rings with no thin corner the double pipeline and the reference agree
 * to rounding: the reference evaluates the same formulas. */
static void test_reference_agrees_on_ordinary_rings(void)
{
    static const double corners[] = {0.6, 0.3, 0.1};
    for (int s = CAP; s <= NEEDLE; s++)
        for (size_t i = 0; i < sizeof corners / sizeof *corners; i++)
            check_beta_max(corners[i], (enum shape)s, 1e-13);
}

/* [N] "Direction field": per-vertex β_max of a vertex whose ring has a
 * corner of 5e-6 rad (as on a real scan) and of 1e-6 rad, to 1e-9 relative
 * of the quad evaluation. With the Gram determinant as g11 g22 - g12² the
 * errors were 2.5e-5 and 3.6e-4 (cap), 1.6e-5 and 3.2e-4 (needle). */
static void test_beta_max_on_sliver_rings(void)
{
    static const double corners[] = {5e-6, 1e-6};
    for (int s = CAP; s <= NEEDLE; s++) {
        for (size_t i = 0; i < sizeof corners / sizeof *corners; i++) {
            double e = check_beta_max(corners[i], (enum shape)s, 1e-9);
            printf("# %-6s corner %g rad: β_max relative error %.2g\n", shape_name((enum shape)s),
                   corners[i], e);
        }
    }
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"edge coordinates of a direction keep 12 digits on corners down to 1e-9 rad",
         test_edge_coordinates_on_slivers},
        {"d0..d2 of the transferred direction are (-(a+b), a, b)",
         test_stretch_coefficients_identity},
        {"quad reference and ap_parameterize agree on ordinary rings (1e-13)",
         test_reference_agrees_on_ordinary_rings},
        {"β_max on sliver rings (5e-6, 1e-6 rad) within 1e-9 of quad precision",
         test_beta_max_on_sliver_rings},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof *cases));
}

/*
 * test_stencil.c -- the coefficient identities of [G] and the one-ring
 * weights kernel, each test named for the property it checks.
 *
 * [G]   I. Guskov, "An anisotropic mesh parameterization scheme".
 * [F97] M. S. Floater, CAGD 14 (1997).
 * [N]   docs/conventions.md.
 *
 * c1..c4   Δ² on (v1, v2, v3, v4)                       [G §2.1]
 * d0..d2   f_[1],h on (v0, v1, v2)                      [G §3.1]
 * μ^k      barycentric coordinates of ξ(v̄) in (ξ_k, ξ_l, ξ_{l+1})
 * w        1 per stencil, 1/2 for each half of a ray through a vertex [N]
 * ref_*    an independent evaluation of the formulas of [G] as read in [N]
 *          (own polar map, barycentric coordinates from signed areas,
 *          A_iso = Σ w c1² μ, A_stretch = -Σ d_s d_0), to compare the core
 *          kernel against.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/ap.h"
#include "core/polar_map.h"
#include "core/stencil.h"
#include "core/weights.h"
#include "core/topology.h"
#include "tests/support/mesh_gen.h"
#include "tests/support/mesh_load.h"
#include "tests/support/testlib.h"

#define PI   3.14159265358979323846
#define MAXN 64

static double det2(const double a[2], const double b[2], const double c[2])
{
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

static void random_point(struct test_rng *r, double p[2])
{
    p[0] = test_rng_range(r, -1, 1);
    p[1] = test_rng_range(r, -1, 1);
}

/* ---------------------------------------------------------------- stencils */

static void test_signed_area(void)
{
    double o[2] = {0, 0}, e1[2] = {1, 0}, e2[2] = {0, 1};
    CHECK(ap_signed_area2(o, e1, e2) == 1.0, "S(ccw unit) = %g", ap_signed_area2(o, e1, e2));
    CHECK(ap_signed_area2(o, e2, e1) == -1.0, "S(cw unit) = %g", ap_signed_area2(o, e2, e1));
    struct test_rng r;
    test_rng_seed(&r, 11);
    for (int t = 0; t < 1000; t++) {
        double a[2], b[2], c[2];
        random_point(&r, a), random_point(&r, b), random_point(&r, c);
        double s = ap_signed_area2(a, b, c), e = det2(a, b, c);
        CHECK(fabs(s - e) <= 1e-15 * (1 + fabs(e)), "S = %.17g, det = %.17g", s, e);
        CHECK(fabs(s - ap_signed_area2(b, c, a)) <= 1e-15 * (1 + fabs(e)), "S not cyclic");
    }
}

/* A Δ² stencil as Floater's scheme forms it: v1 and v4 on opposite sides of
 * the edge v2 v3, both triangles well away from degenerate. */
static void random_stencil(struct test_rng *r, double p[4][2])
{
    for (;;) {
        for (int i = 0; i < 4; i++)
            random_point(r, p[i]);
        if (det2(p[0], p[1], p[2]) > 0.05 && det2(p[3], p[2], p[1]) > 0.05)
            return;
    }
}

static void test_c_sum_to_zero(void)
{
    struct test_rng r;
    test_rng_seed(&r, 1);
    for (int t = 0; t < 2000; t++) {
        double p[4][2], c[4];
        random_stencil(&r, p);
        ap_second_difference(p, c);
        double s = c[0] + c[1] + c[2] + c[3];
        double a = fabs(c[0]) + fabs(c[1]) + fabs(c[2]) + fabs(c[3]);
        CHECK(fabs(s) <= 1e-12 * a, "stencil %d: sum c = %.3g, sum |c| = %.3g", t, s, a);
    }
}

static void test_c_annihilate_linear(void)
{
    struct test_rng r;
    test_rng_seed(&r, 2);
    for (int t = 0; t < 2000; t++) {
        double p[4][2], c[4];
        random_stencil(&r, p);
        ap_second_difference(p, c);
        double a = test_rng_range(&r, -5, 5), b = test_rng_range(&r, -5, 5),
               cc = test_rng_range(&r, -5, 5), s = 0, mag = 0;
        for (int i = 0; i < 4; i++) {
            double f = a + b * p[i][0] + cc * p[i][1];
            s += c[i] * f;
            mag += fabs(c[i] * f);
        }
        CHECK(fabs(s) <= 1e-12 * mag, "stencil %d: Δ² of linear = %.3g (scale %.3g)", t, s, mag);
    }
}

/* c1..c4 exactly as printed in [G §2.1], and their relation to the definition
 * n23 · (D[1]{123} f - D[1]{234} f), of which they are the negative [N]. */
static void test_c_as_printed(void)
{
    struct test_rng r;
    test_rng_seed(&r, 3);
    for (int t = 0; t < 1000; t++) {
        double p[4][2], c[4];
        random_stencil(&r, p);
        ap_second_difference(p, c);
        double e = hypot(p[1][0] - p[2][0], p[1][1] - p[2][1]);
        double S123 = det2(p[0], p[1], p[2]), S432 = det2(p[3], p[2], p[1]);
        double S314 = det2(p[2], p[0], p[3]), S241 = det2(p[1], p[3], p[0]);
        double want[4] = {e / S123, -e * S314 / (S123 * S432), -e * S241 / (S123 * S432), e / S432};
        for (int i = 0; i < 4; i++)
            CHECK(fabs(c[i] - want[i]) <= 1e-12 * (fabs(want[i]) + 1), "c%d = %.17g, printed %.17g",
                  i + 1, c[i], want[i]);
        /* The definition, on a random f: gradients of the two interpolants. */
        double f[4];
        for (int i = 0; i < 4; i++)
            f[i] = test_rng_range(&r, -1, 1);
        double g[2][2];
        const int tri[2][3] = {{0, 1, 2}, {1, 2, 3}};
        for (int q = 0; q < 2; q++) {
            const double *a = p[tri[q][0]], *b = p[tri[q][1]], *d = p[tri[q][2]];
            double V[2][2] = {{b[0] - a[0], b[1] - a[1]}, {d[0] - a[0], d[1] - a[1]}};
            double df[2] = {f[tri[q][1]] - f[tri[q][0]], f[tri[q][2]] - f[tri[q][0]]};
            double dt = V[0][0] * V[1][1] - V[0][1] * V[1][0];
            g[q][0] = (V[1][1] * df[0] - V[0][1] * df[1]) / dt;
            g[q][1] = (-V[1][0] * df[0] + V[0][0] * df[1]) / dt;
        }
        double n23[2] = {(p[2][1] - p[1][1]) / e, (p[1][0] - p[2][0]) / e};
        double def = n23[0] * (g[0][0] - g[1][0]) + n23[1] * (g[0][1] - g[1][1]);
        double lin = c[0] * f[0] + c[1] * f[1] + c[2] * f[2] + c[3] * f[3];
        double mag = fabs(c[0]) + fabs(c[1]) + fabs(c[2]) + fabs(c[3]);
        CHECK(fabs(lin + def) <= 1e-11 * mag, "Σ c f = %.17g, definition %.17g", lin, def);
    }
}

static void test_d_identities(void)
{
    struct test_rng r;
    test_rng_seed(&r, 4);
    for (int t = 0; t < 2000; t++) {
        double p[3][2], h[2], d[3];
        do {
            random_point(&r, p[0]), random_point(&r, p[1]), random_point(&r, p[2]);
        } while (fabs(det2(p[0], p[1], p[2])) < 0.05);
        h[0] = test_rng_range(&r, -3, 3);
        h[1] = test_rng_range(&r, -3, 3);
        ap_directional_difference(p, h, d);
        double mag = fabs(d[0]) + fabs(d[1]) + fabs(d[2]);
        CHECK(fabs(d[0] + d[1] + d[2]) <= 1e-12 * mag, "d sum = %.3g", d[0] + d[1] + d[2]);
        double a = test_rng_range(&r, -5, 5), b = test_rng_range(&r, -5, 5),
               c = test_rng_range(&r, -5, 5), s = 0, smag = 0;
        for (int i = 0; i < 3; i++) {
            double f = a + b * p[i][0] + c * p[i][1];
            s += d[i] * f;
            smag += fabs(d[i] * f);
        }
        double want = h[0] * b + h[1] * c;
        CHECK(fabs(s - want) <= 1e-12 * (smag + fabs(want)), "f_[1],h = %.17g, h·∇f = %.17g", s,
              want);
        /* As printed, with S_012 the signed area. */
        double S = det2(p[0], p[1], p[2]);
        double w[3] = {((p[1][1] - p[2][1]) * h[0] + (p[2][0] - p[1][0]) * h[1]) / S,
                       ((p[2][1] - p[0][1]) * h[0] + (p[0][0] - p[2][0]) * h[1]) / S,
                       ((p[0][1] - p[1][1]) * h[0] + (p[1][0] - p[0][0]) * h[1]) / S};
        for (int i = 0; i < 3; i++)
            CHECK(fabs(d[i] - w[i]) <= 1e-12 * (mag + 1), "d%d = %.17g, printed %.17g", i, d[i],
                  w[i]);
    }
}

/* -------------------------------------------------------------- polar map */

struct ring {
    int n;
    double xc[3];
    double x[3 * MAXN];
    double h[3 * MAXN];
};

/* A random star-shaped ring: sector angles (in 3D) all below 0.8π after
 * scaling, radii in [0.4, 1.6], heights in [-zamp, zamp], one random 3D
 * direction per ring triangle. */
static void random_ring(struct test_rng *r, int n, double zamp, struct ring *g)
{
    double w[MAXN], sum;
    do {
        sum = 0;
        for (int k = 0; k < n; k++)
            sum += (w[k] = test_rng_range(r, 0.3, 1.0));
        double mx = 0;
        for (int k = 0; k < n; k++)
            mx = fmax(mx, w[k] / sum);
        if (mx * 2 * PI < 0.7 * PI)
            break;
    } while (1);
    g->n = n;
    for (int d = 0; d < 3; d++)
        g->xc[d] = test_rng_range(r, -2, 2);
    double phi = test_rng_range(r, 0, 2 * PI);
    for (int k = 0; k < n; k++) {
        double rad = test_rng_range(r, 0.4, 1.6);
        g->x[3 * k] = g->xc[0] + rad * cos(phi);
        g->x[3 * k + 1] = g->xc[1] + rad * sin(phi);
        g->x[3 * k + 2] = g->xc[2] + test_rng_range(r, -zamp, zamp);
        phi += 2 * PI * w[k] / sum;
        for (int d = 0; d < 3; d++)
            g->h[3 * k + d] = test_rng_range(r, -1, 1);
    }
}

static void test_polar_map(void)
{
    struct test_rng r;
    test_rng_seed(&r, 5);
    for (int t = 0; t < 300; t++) {
        struct ring g;
        random_ring(&r, 3 + (int)(test_rng_next(&r) % 10), 0.5, &g);
        double xi[2 * MAXN], phi[MAXN], th[MAXN], sum = 0;
        double mx = ap_polar_map(g.n, g.xc, g.x, xi, phi);
        for (int k = 0; k < g.n; k++) {
            double a[3], b[3], c[3];
            for (int d = 0; d < 3; d++) {
                a[d] = g.x[3 * k + d] - g.xc[d];
                b[d] = g.x[3 * ((k + 1) % g.n) + d] - g.xc[d];
            }
            c[0] = a[1] * b[2] - a[2] * b[1];
            c[1] = a[2] * b[0] - a[0] * b[2];
            c[2] = a[0] * b[1] - a[1] * b[0];
            th[k] = atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]),
                          a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
            sum += th[k];
            double len = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
            CHECK(fabs(hypot(xi[2 * k], xi[2 * k + 1]) - len) <= 1e-13 * len,
                  "ring %d: |ξ_%d| != |x_k - x̄|", t, k);
        }
        CHECK(phi[0] == 0.0 && fabs(xi[1]) <= 1e-15, "φ_0 = %g, ξ_0 = (%g, %g)", phi[0], xi[0],
              xi[1]);
        double cum = 0, smax = 0;
        for (int k = 0; k < g.n; k++) {
            double want = cum;
            CHECK(fabs(phi[k] - want) <= 1e-12, "ring %d: φ_%d = %.17g, want %.17g", t, k, phi[k],
                  want);
            CHECK(fabs(atan2(xi[2 * k + 1], xi[2 * k]) - (want > PI ? want - 2 * PI : want)) <=
                      1e-12,
                  "ring %d: ξ_%d not at angle φ_%d", t, k, k);
            cum += th[k] * 2 * PI / sum;
            smax = fmax(smax, th[k] * 2 * PI / sum);
        }
        CHECK(fabs(mx - smax) <= 1e-12, "largest sector %.17g, want %.17g", mx, smax);
    }
}

/* ------------------------------------------------------ reference weights */

struct ref_out {
    double alpha[MAXN];
    double A_iso[MAXN], A_st[MAXN], A_cons[MAXN];
    double beta_max, beta_eff;
};

static void ref_polar(const struct ring *g, double xi[][2])
{
    int n = g->n;
    double th[MAXN], sum = 0;
    for (int k = 0; k < n; k++) {
        double a[3], b[3], c[3];
        for (int d = 0; d < 3; d++) {
            a[d] = g->x[3 * k + d] - g->xc[d];
            b[d] = g->x[3 * ((k + 1) % n) + d] - g->xc[d];
        }
        c[0] = a[1] * b[2] - a[2] * b[1];
        c[1] = a[2] * b[0] - a[0] * b[2];
        c[2] = a[0] * b[1] - a[1] * b[0];
        th[k] = atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]),
                      a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
        sum += th[k];
    }
    double phi = 0;
    for (int k = 0; k < n; k++) {
        double len = 0;
        for (int d = 0; d < 3; d++)
            len += (g->x[3 * k + d] - g->xc[d]) * (g->x[3 * k + d] - g->xc[d]);
        len = sqrt(len);
        xi[k][0] = len * cos(phi);
        xi[k][1] = len * sin(phi);
        phi += th[k] * 2 * PI / sum;
    }
}

/* Adds the stencil of ξ_k with segment (ξ_l, ξ_{l+1}), weight w. */
static void ref_stencil(double xi[][2], int n, int k, int l, double w, double *A_iso, double *mu97)
{
    int l1 = (l + 1) % n;
    double o[2] = {0, 0};
    double S = det2(xi[k], xi[l], xi[l1]);
    double mu_k = det2(o, xi[l], xi[l1]) / S, mu_l = det2(xi[k], o, xi[l1]) / S,
           mu_l1 = det2(xi[k], xi[l], o) / S;
    double c1 = hypot(xi[l][0] - xi[l1][0], xi[l][1] - xi[l1][1]) / det2(o, xi[l], xi[l1]);
    A_iso[k] += w * c1 * c1 * mu_k;
    A_iso[l] += w * c1 * c1 * mu_l;
    A_iso[l1] += w * c1 * c1 * mu_l1;
    mu97[k] += w * mu_k / n;
    mu97[l] += w * mu_l / n;
    mu97[l1] += w * mu_l1 / n;
}

/* [G] §2.2-3.2 as read in [N], evaluated directly. */
static void ref_weights(const struct ring *g, enum ap_scheme s, double beta, double kappa,
                        struct ref_out *o)
{
    int n = g->n;
    double xi[MAXN][2], mu97[MAXN] = {0};
    memset(o, 0, sizeof *o);
    ref_polar(g, xi);
    double ang[MAXN];
    for (int k = 0; k < n; k++) {
        ang[k] = atan2(xi[k][1], xi[k][0]);
        if (ang[k] < 0)
            ang[k] += 2 * PI;
    }
    for (int k = 0; k < n; k++) {
        /* Walk the neighbours counter-clockwise from ξ_k until the swept angle
         * passes π. */
        double swept = 0;
        for (int i = 1; i < n; i++) {
            int a = (k + i - 1) % n, b = (k + i) % n;
            double sec = ang[b] - ang[a];
            if (sec < 0)
                sec += 2 * PI;
            double before = swept;
            swept += sec;
            if (fabs(swept - PI) <= 1e-10) { /* ray through v_b */
                ref_stencil(xi, n, k, a, 0.5, o->A_iso, mu97);
                ref_stencil(xi, n, k, b, 0.5, o->A_iso, mu97);
                break;
            }
            if (before < PI && swept > PI && fabs(before - PI) > 1e-10) {
                ref_stencil(xi, n, k, a, 1.0, o->A_iso, mu97);
                break;
            }
        }
    }
    double Ast_max = 0;
    for (int k = 0; k < n; k++) {
        int k1 = (k + 1) % n;
        const double *h3 = g->h + 3 * k;
        double e1[3], e2[3];
        for (int d = 0; d < 3; d++) {
            e1[d] = g->x[3 * k + d] - g->xc[d];
            e2[d] = g->x[3 * k1 + d] - g->xc[d];
        }
        double g11 = 0, g12 = 0, g22 = 0, r1 = 0, r2 = 0;
        for (int d = 0; d < 3; d++) {
            g11 += e1[d] * e1[d], g12 += e1[d] * e2[d], g22 += e2[d] * e2[d];
            r1 += e1[d] * h3[d], r2 += e2[d] * h3[d];
        }
        double dt = g11 * g22 - g12 * g12;
        double a = (g22 * r1 - g12 * r2) / dt, b = (-g12 * r1 + g11 * r2) / dt;
        double h[2] = {a * xi[k][0] + b * xi[k1][0], a * xi[k][1] + b * xi[k1][1]};
        double p0[2] = {0, 0};
        const double *p1 = xi[k], *p2 = xi[k1];
        double S = det2(p0, p1, p2);
        double d0 = ((p1[1] - p2[1]) * h[0] + (p2[0] - p1[0]) * h[1]) / S;
        double d1 = ((p2[1] - p0[1]) * h[0] + (p0[0] - p2[0]) * h[1]) / S;
        double d2 = ((p0[1] - p1[1]) * h[0] + (p1[0] - p0[0]) * h[1]) / S;
        o->A_st[k] += -d1 * d0;
        o->A_st[k1] += -d2 * d0;
        double hp[2] = {h[1], -h[0]};
        double s1 = hp[0] * p1[0] + hp[1] * p1[1], s2 = hp[0] * p2[0] + hp[1] * p2[1];
        double hn = hypot(h[0], h[1]);
        if (s1 * s2 < 0 || fabs(s1) <= 1e-12 * hn * hypot(p1[0], p1[1]) ||
            fabs(s2) <= 1e-12 * hn * hypot(p2[0], p2[1])) {
            o->A_cons[k] += -d1 * d0;
            o->A_cons[k1] += -d2 * d0;
        }
    }
    for (int k = 0; k < n; k++)
        Ast_max = fmax(Ast_max, fabs(o->A_st[k]));
    o->beta_max = INFINITY;
    for (int k = 0; k < n; k++)
        if (o->A_st[k] < -1e-12 * Ast_max)
            o->beta_max = fmin(o->beta_max, o->A_iso[k] / -o->A_st[k]);
    double A[MAXN], sum = 0;
    for (int k = 0; k < n; k++) {
        switch (s) {
        case AP_SCHEME_UNIFORM:
            A[k] = 1;
            break;
        case AP_SCHEME_FLOATER1997:
            A[k] = mu97[k];
            break;
        case AP_SCHEME_FLOATER:
            A[k] = o->A_iso[k];
            break;
        case AP_SCHEME_ANISOTROPIC:
            A[k] = o->A_iso[k] + beta * o->A_st[k];
            break;
        case AP_SCHEME_CLAMPED:
            o->beta_eff = fmin(beta, kappa * o->beta_max);
            A[k] = o->A_iso[k] + o->beta_eff * o->A_st[k];
            break;
        case AP_SCHEME_CONSERVATIVE:
            A[k] = o->A_iso[k] + beta * o->A_cons[k];
            break;
        default:
            A[k] = NAN;
        }
        sum += A[k];
    }
    for (int k = 0; k < n; k++)
        o->alpha[k] = A[k] / sum;
}

/* --------------------------------------------------------- kernel helpers */

static enum ap_status kernel(const struct ring *g, bool with_field, enum ap_scheme s, double beta,
                             double kappa, double *alpha, double *beta_max, double *beta_eff)
{
    double buf[AP_RING_WORK_DOUBLES(MAXN)];
    struct ap_ring_work w = {MAXN, buf};
    struct ap_ring ring = {g->n, g->xc, g->x, with_field ? g->h : NULL};
    struct ap_ring_weights out = {alpha, NAN, NAN};
    enum ap_status st = ap_ring_weights(&ring, s, beta, kappa, &w, &out);
    if (beta_max)
        *beta_max = out.beta_max;
    if (beta_eff)
        *beta_eff = out.beta_eff;
    return st;
}

static void rotate_ring(const struct ring *g, int rot, struct ring *out)
{
    *out = *g;
    for (int k = 0; k < g->n; k++)
        for (int d = 0; d < 3; d++) {
            out->x[3 * k + d] = g->x[3 * ((k + rot) % g->n) + d];
            out->h[3 * k + d] = g->h[3 * ((k + rot) % g->n) + d];
        }
}

static bool same_beta(double a, double b, double rel)
{
    if (isinf(a) || isinf(b))
        return a == b;
    if (isnan(a) || isnan(b))
        return isnan(a) && isnan(b);
    return fabs(a - b) <= rel * fmax(fabs(a), fabs(b));
}

static void planar_ring(struct ring *g, int n, const double (*p)[2])
{
    memset(g, 0, sizeof *g);
    g->n = n;
    for (int k = 0; k < n; k++) {
        g->x[3 * k] = p[k][0];
        g->x[3 * k + 1] = p[k][1];
        /* radial field: centroid of ring triangle t_k, in the plane */
        g->h[3 * k] = (p[k][0] + p[(k + 1) % n][0]) / 3;
        g->h[3 * k + 1] = (p[k][1] + p[(k + 1) % n][1]) / 3 + 0.1;
    }
}

/* Regular-grid rings: every ray passes through a neighbour ([N] "Degenerate
 * ray"). */
static const double HEX[6][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 0}, {-1, -1}, {0, -1}};
static const double PLUS[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
static const double JACK[8][2] = {{1, 0},  {1, 1},   {0, 1},  {-1, 1},
                                  {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};

static const double BETAS[] = {0, 0.3, 4, 1e3};

static void check_rotations(const struct ring *g, const char *what)
{
    for (int s = 0; s < AP_SCHEME_COUNT; s++) {
        for (size_t b = 0; b < sizeof BETAS / sizeof *BETAS; b++) {
            double a0[MAXN], a1[MAXN], bm0, bm1, be0, be1;
            enum ap_status st = kernel(g, true, (enum ap_scheme)s, BETAS[b], 0.9, a0, &bm0, &be0);
            CHECK(st == AP_OK, "%s %s: status %d", what, ap_scheme_name((enum ap_scheme)s), st);
            if (st != AP_OK)
                continue;
            double mag = 1;
            for (int k = 0; k < g->n; k++)
                mag = fmax(mag, fabs(a0[k]));
            for (int rot = 1; rot < g->n; rot++) {
                struct ring gr;
                rotate_ring(g, rot, &gr);
                st = kernel(&gr, true, (enum ap_scheme)s, BETAS[b], 0.9, a1, &bm1, &be1);
                CHECK(st == AP_OK, "rotated status %d", st);
                int bad = 0;
                for (int k = 0; k < g->n; k++)
                    if (!(fabs(a1[k] - a0[(k + rot) % g->n]) <= 1e-12 * mag))
                        bad = k + 1;
                CHECK(!bad, "%s %s β=%g rotated by %d: α'_%d = %.17g, α_%d = %.17g", what,
                      ap_scheme_name((enum ap_scheme)s), BETAS[b], rot, bad - 1,
                      bad ? a1[bad - 1] : 0, (bad - 1 + rot) % g->n,
                      bad ? a0[(bad - 1 + rot) % g->n] : 0);
                CHECK(same_beta(bm0, bm1, 1e-12), "%s %s: β_max %.17g vs rotated %.17g", what,
                      ap_scheme_name((enum ap_scheme)s), bm0, bm1);
            }
        }
    }
}

static void test_ring_start_independent(void)
{
    struct test_rng r;
    test_rng_seed(&r, 6);
    for (int t = 0; t < 60; t++) {
        struct ring g;
        random_ring(&r, 3 + t % 10, 0.4, &g);
        char what[32];
        snprintf(what, sizeof what, "random ring %d", t);
        check_rotations(&g, what);
    }
    struct ring g;
    planar_ring(&g, 6, HEX);
    check_rotations(&g, "grid ring (valence 6)");
    planar_ring(&g, 4, PLUS);
    check_rotations(&g, "grid ring (valence 4)");
    planar_ring(&g, 8, JACK);
    check_rotations(&g, "grid ring (valence 8)");
}

/* A random rotation and translation in 3D (and a random scale): the polar map
 * sees the same ring, up to rounding, so every ray test sits within rounding
 * of π rather than exactly on it. */
static void move_rigidly(struct test_rng *r, struct ring *g)
{
    double q[4], nq = 0;
    for (int i = 0; i < 4; i++) {
        q[i] = test_rng_range(r, -1, 1);
        nq += q[i] * q[i];
    }
    nq = sqrt(nq);
    for (int i = 0; i < 4; i++)
        q[i] /= nq;
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                      {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                      {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    double scale = exp(test_rng_range(r, -3, 3)), t[3];
    for (int d = 0; d < 3; d++)
        t[d] = test_rng_range(r, -100, 100);
    double *pts[2] = {g->x, g->h};
    for (int which = 0; which < 2; which++) {
        for (int k = 0; k < g->n; k++) {
            double *p = pts[which] + 3 * k, o[3];
            for (int d = 0; d < 3; d++)
                o[d] = R[d][0] * p[0] + R[d][1] * p[1] + R[d][2] * p[2];
            for (int d = 0; d < 3; d++)
                p[d] = which == 0 ? scale * o[d] + t[d] : o[d];
        }
    }
    double c[3] = {g->xc[0], g->xc[1], g->xc[2]};
    for (int d = 0; d < 3; d++)
        g->xc[d] = scale * (R[d][0] * c[0] + R[d][1] * c[1] + R[d][2] * c[2]) + t[d];
}

/* Derived by hand for the paper's scheme (α_s = Σ_k w c1(k)² μ^k_s / Σ w c1²,
 * both stencils of a ray through a vertex at w = 1/2): valence 6 gives 3/16 to
 * the axis neighbours and 1/8 to the diagonal ones; valence 4 gives 1/4 and
 * valence 8 gives 1/8 to every neighbour by symmetry. Floater 1997 gives 1/6
 * on the valence-6 ring (every μ^k is (1/2, 1/2) on v_k and its opposite). */
static void test_degenerate_ray_grid_rings(void)
{
    struct {
        int n;
        const double (*p)[2];
        double floater[8], f97[8];
    } cases[] = {
        {6,
         HEX,
         {3. / 16, 1. / 8, 3. / 16, 3. / 16, 1. / 8, 3. / 16},
         {1. / 6, 1. / 6, 1. / 6, 1. / 6, 1. / 6, 1. / 6}},
        {4, PLUS, {.25, .25, .25, .25}, {.25, .25, .25, .25}},
        {8,
         JACK,
         {.125, .125, .125, .125, .125, .125, .125, .125},
         {.125, .125, .125, .125, .125, .125, .125, .125}},
    };
    struct test_rng rng;
    test_rng_seed(&rng, 12);
    for (size_t c = 0; c < 4 * sizeof cases / sizeof *cases; c++) {
        struct ring g;
        planar_ring(&g, cases[c % 3].n, cases[c % 3].p);
        if (c >= 3)
            move_rigidly(&rng, &g);
        for (int s = 0; s < AP_SCHEME_COUNT; s++) {
            double a[MAXN], sum = 0, mn = INFINITY;
            /* β = 0: every anisotropic scheme is the paper's Floater. */
            enum ap_status st = kernel(&g, true, (enum ap_scheme)s, 0.0, 0.9, a, NULL, NULL);
            CHECK(st == AP_OK, "status %d", st);
            for (int k = 0; k < g.n; k++)
                sum += a[k], mn = fmin(mn, a[k]);
            CHECK(fabs(sum - 1) <= 1e-12 && mn > 0, "valence %d %s: Σα = %.17g, min α = %g", g.n,
                  ap_scheme_name((enum ap_scheme)s), sum, mn);
            const double *want =
                s == AP_SCHEME_FLOATER1997 ? cases[c % 3].f97 : cases[c % 3].floater;
            if (s == AP_SCHEME_UNIFORM)
                continue;
            for (int k = 0; k < g.n; k++)
                CHECK(fabs(a[k] - want[k]) <= 1e-12, "valence %d%s %s: α_%d = %.17g, derived %.17g",
                      g.n, c >= 3 ? " (moved)" : "", ap_scheme_name((enum ap_scheme)s), k, a[k],
                      want[k]);
        }
    }
}

/* The kernel agrees with a direct evaluation of [G] §2.2-3.2 as read in [N]. */
static void test_kernel_matches_reference(void)
{
    struct test_rng r;
    test_rng_seed(&r, 7);
    int compared = 0;
    for (int t = 0; t < 200; t++) {
        struct ring g;
        if (t < 3) {
            planar_ring(&g, t == 0 ? 6 : t == 1 ? 4 : 8, t == 0 ? HEX : t == 1 ? PLUS : JACK);
        } else {
            random_ring(&r, 3 + t % 12, t % 2 ? 0.5 : 0.0, &g);
        }
        for (int s = 0; s < AP_SCHEME_COUNT; s++) {
            for (size_t b = 0; b < 3; b++) {
                double beta = BETAS[b], a[MAXN], bm, be;
                struct ref_out ref;
                ref_weights(&g, (enum ap_scheme)s, beta, 0.9, &ref);
                enum ap_status st = kernel(&g, true, (enum ap_scheme)s, beta, 0.9, a, &bm, &be);
                CHECK(st == AP_OK, "status %d", st);
                double mag = 1;
                for (int k = 0; k < g.n; k++)
                    mag = fmax(mag, fabs(ref.alpha[k]));
                for (int k = 0; k < g.n; k++)
                    CHECK(fabs(a[k] - ref.alpha[k]) <= 1e-10 * mag,
                          "ring %d (n=%d) %s β=%g: α_%d = %.17g, reference %.17g", t, g.n,
                          ap_scheme_name((enum ap_scheme)s), beta, k, a[k], ref.alpha[k]);
                if (s == AP_SCHEME_CLAMPED || s == AP_SCHEME_ANISOTROPIC) {
                    CHECK(same_beta(bm, ref.beta_max, 1e-10),
                          "ring %d %s: β_max = %.17g, reference %.17g", t,
                          ap_scheme_name((enum ap_scheme)s), bm, ref.beta_max);
                }
                if (s == AP_SCHEME_CLAMPED)
                    CHECK(same_beta(be, ref.beta_eff, 1e-10), "ring %d: β_eff = %.17g, ref %.17g",
                          t, be, ref.beta_eff);
                compared++;
            }
        }
    }
    CHECK(compared > 0, "nothing compared");
}

/* --------------------------------------------------------------- β_max */

/* Rings with a finite β_max, from the random generator. */
static int finite_rings(struct ring *rings, int want, uint64_t seed)
{
    struct test_rng r;
    test_rng_seed(&r, seed);
    int got = 0;
    for (int t = 0; t < 50 * want && got < want; t++) {
        random_ring(&r, 4 + t % 8, 0.3, &rings[got]);
        double a[MAXN], bm;
        if (kernel(&rings[got], true, AP_SCHEME_CLAMPED, 1.0, 0.9, a, &bm, NULL) == AP_OK &&
            isfinite(bm) && bm > 0)
            got++;
    }
    return got;
}

static void test_beta_max_limits_positivity(void)
{
    struct ring rings[40];
    int n = finite_rings(rings, 40, 8);
    CHECK(n == 40, "only %d rings with a finite β_max", n);
    for (int i = 0; i < n; i++) {
        double a[MAXN], bm, be, mn = INFINITY;
        kernel(&rings[i], true, AP_SCHEME_CLAMPED, 1.0, 0.9, a, &bm, NULL);
        /* κ = 1 at β = β_max: the limiting weight is exactly zero. */
        kernel(&rings[i], true, AP_SCHEME_CLAMPED, bm, 1.0, a, NULL, &be);
        for (int k = 0; k < rings[i].n; k++)
            mn = fmin(mn, a[k]);
        CHECK(fabs(mn) < 1e-9, "ring %d: κ=1, β=β_max=%g: min α = %.3g", i, bm, mn);
        CHECK(same_beta(be, bm, 1e-15), "β_eff %.17g != β_max %.17g", be, bm);
        /* So does the anisotropic scheme at β_max itself. */
        mn = INFINITY;
        kernel(&rings[i], true, AP_SCHEME_ANISOTROPIC, bm, 1.0, a, NULL, NULL);
        for (int k = 0; k < rings[i].n; k++)
            mn = fmin(mn, a[k]);
        CHECK(fabs(mn) < 1e-9, "ring %d: anisotropic at β_max: min α = %.3g", i, mn);
        /* κ = 0.9, any β above: every weight strictly positive. */
        double betas[] = {bm, 10 * bm, 1e8 * bm};
        for (int b = 0; b < 3; b++) {
            mn = INFINITY;
            kernel(&rings[i], true, AP_SCHEME_CLAMPED, betas[b], 0.9, a, NULL, &be);
            for (int k = 0; k < rings[i].n; k++)
                mn = fmin(mn, a[k]);
            CHECK(mn > 0, "ring %d: κ=0.9, β=%g: min α = %.3g", i, betas[b], mn);
            CHECK(same_beta(be, 0.9 * bm, 1e-15), "β_eff %.17g, want 0.9 β_max %.17g", be,
                  0.9 * bm);
        }
        /* Past β_max the unclamped scheme loses positivity [G §3.1]. */
        mn = INFINITY;
        kernel(&rings[i], true, AP_SCHEME_ANISOTROPIC, 1.5 * bm, 1.0, a, NULL, NULL);
        for (int k = 0; k < rings[i].n; k++)
            mn = fmin(mn, a[k]);
        CHECK(!(mn > 0), "ring %d: anisotropic at 1.5 β_max still positive (min α %g)", i, mn);
    }
}

/* [N] "The scale of β": β_max scales as 1/|h|² and not with the mesh's size. */
static void test_beta_max_scaling(void)
{
    struct ring rings[30];
    int n = finite_rings(rings, 30, 9);
    CHECK(n == 30, "only %d rings with a finite β_max", n);
    for (int i = 0; i < n; i++) {
        double a[MAXN], bm, bs;
        kernel(&rings[i], true, AP_SCHEME_CLAMPED, 1.0, 0.9, a, &bm, NULL);
        const double scales[] = {3.0, 0.1, 1e-3};
        for (int q = 0; q < 3; q++) {
            struct ring g = rings[i];
            for (int k = 0; k < 3 * g.n; k++)
                g.h[k] *= scales[q];
            kernel(&g, true, AP_SCHEME_CLAMPED, 1.0, 0.9, a, &bs, NULL);
            double want = bm / (scales[q] * scales[q]);
            CHECK(same_beta(bs, want, 1e-9), "ring %d: h×%g: β_max %.17g, want %.17g", i, scales[q],
                  bs, want);
        }
        struct ring g = rings[i];
        for (int d = 0; d < 3; d++)
            g.xc[d] *= 10;
        for (int k = 0; k < 3 * g.n; k++)
            g.x[k] *= 10;
        kernel(&g, true, AP_SCHEME_CLAMPED, 1.0, 0.9, a, &bs, NULL);
        CHECK(same_beta(bs, bm, 1e-9), "ring %d: coordinates ×10: β_max %.17g, was %.17g", i, bs,
              bm);
    }
}

/* A mirror image of the ring, listed in reverse to stay counter-clockwise,
 * has the mirrored weights: the construction uses only lengths and unsigned
 * angles. Ring k of the mirror is ring n-1-k of the original; ring triangle k
 * of the mirror is (v̄, v'_k, v'_{k+1}) = triangle n-2-k of the original. */
static void test_mirror_invariant(void)
{
    struct test_rng r;
    test_rng_seed(&r, 13);
    for (int t = 0; t < 60; t++) {
        struct ring g, m;
        random_ring(&r, 3 + t % 10, 0.4, &g);
        m = g;
        int n = g.n;
        for (int k = 0; k < n; k++) {
            const double *p = g.x + 3 * (n - 1 - k);
            const double *hh = g.h + 3 * ((2 * n - 2 - k) % n);
            m.x[3 * k] = 2 * g.xc[0] - p[0];
            m.x[3 * k + 1] = p[1];
            m.x[3 * k + 2] = p[2];
            m.h[3 * k] = -hh[0];
            m.h[3 * k + 1] = hh[1];
            m.h[3 * k + 2] = hh[2];
        }
        for (int s = 0; s < AP_SCHEME_COUNT; s++) {
            for (int b = 0; b < 3; b++) {
                double a0[MAXN], a1[MAXN], bm0, bm1, mag = 1;
                kernel(&g, true, (enum ap_scheme)s, BETAS[b], 0.9, a0, &bm0, NULL);
                kernel(&m, true, (enum ap_scheme)s, BETAS[b], 0.9, a1, &bm1, NULL);
                for (int k = 0; k < n; k++)
                    mag = fmax(mag, fabs(a0[k]));
                for (int k = 0; k < n; k++)
                    CHECK(fabs(a1[k] - a0[n - 1 - k]) <= 1e-12 * mag,
                          "ring %d %s β=%g: mirrored α_%d = %.17g, original α_%d = %.17g", t,
                          ap_scheme_name((enum ap_scheme)s), BETAS[b], k, a1[k], n - 1 - k,
                          a0[n - 1 - k]);
                CHECK(same_beta(bm0, bm1, 1e-12), "ring %d: mirrored β_max %.17g vs %.17g", t, bm1,
                      bm0);
            }
        }
    }
}

/* The isotropic Floater weights reproduce linear functions of the polar map:
 * Σ α_s ξ_s = ξ(v̄) = 0 [F97] (what planar reproduction rests on). The
 * umbrella does not. */
static void test_floater_reproduces_polar_centre(void)
{
    struct test_rng r;
    test_rng_seed(&r, 14);
    int uniform_off = 0;
    for (int t = 0; t < 200; t++) {
        struct ring g;
        random_ring(&r, 3 + t % 12, 0.5, &g);
        double xi[2 * MAXN], phi[MAXN], scale = 0;
        ap_polar_map(g.n, g.xc, g.x, xi, phi);
        for (int k = 0; k < g.n; k++)
            scale = fmax(scale, hypot(xi[2 * k], xi[2 * k + 1]));
        const enum ap_scheme sch[] = {AP_SCHEME_FLOATER, AP_SCHEME_FLOATER1997, AP_SCHEME_UNIFORM};
        for (int s = 0; s < 3; s++) {
            double a[MAXN], c[2] = {0, 0};
            kernel(&g, false, sch[s], 0, 0.9, a, NULL, NULL);
            for (int k = 0; k < g.n; k++)
                c[0] += a[k] * xi[2 * k], c[1] += a[k] * xi[2 * k + 1];
            double e = hypot(c[0], c[1]) / scale;
            if (sch[s] == AP_SCHEME_UNIFORM)
                uniform_off += e > 1e-3;
            else
                CHECK(e <= 1e-13, "ring %d %s: |Σ α ξ| / |ξ| = %.3g", t, ap_scheme_name(sch[s]), e);
        }
    }
    CHECK(uniform_off > 100, "uniform reproduced the polar centre on %d of 200 rings",
          200 - uniform_off);
}

/* [N] "Direction field": a zero vector means no stretch. */
static void test_zero_field_is_isotropic(void)
{
    struct test_rng r;
    test_rng_seed(&r, 10);
    for (int t = 0; t < 50; t++) {
        struct ring g;
        random_ring(&r, 3 + t % 10, 0.4, &g);
        memset(g.h, 0, sizeof g.h);
        double f[MAXN], a[MAXN], bm;
        kernel(&g, false, AP_SCHEME_FLOATER, 0, 0.9, f, NULL, NULL);
        for (int s = 0; s < AP_SCHEME_COUNT; s++) {
            if (!ap_scheme_is_anisotropic((enum ap_scheme)s))
                continue;
            kernel(&g, true, (enum ap_scheme)s, 1e6, 0.9, a, &bm, NULL);
            for (int k = 0; k < g.n; k++)
                CHECK(a[k] == f[k], "ring %d %s: zero field α_%d = %.17g, floater %.17g", t,
                      ap_scheme_name((enum ap_scheme)s), k, a[k], f[k]);
            CHECK(isinf(bm) && bm > 0, "zero field: β_max = %g, want +inf", bm);
            kernel(&g, false, (enum ap_scheme)s, 1e6, 0.9, a, &bm, NULL);
            for (int k = 0; k < g.n; k++)
                CHECK(a[k] == f[k], "ring %d %s: no field α_%d = %.17g, floater %.17g", t,
                      ap_scheme_name((enum ap_scheme)s), k, a[k], f[k]);
            CHECK(isinf(bm) && bm > 0, "no field: β_max = %g, want +inf", bm);
        }
    }
}

/* Is (a, b, c) a rotation of face f? */
static bool is_rotation_of(const int *f, int a, int b, int c)
{
    for (int r = 0; r < 3; r++)
        if (f[r] == a && f[(r + 1) % 3] == b && f[(r + 2) % 3] == c)
            return true;
    return false;
}

/* On every shared mesh with a radial field: the rings the topology hands out
 * are ordered as [N] "Orientation" says, and the weights and β_max of
 * ap_mesh_weights equal the direct evaluation on each ring. Finally the
 * interior UVs of ap_parameterize satisfy the reference equations
 * u_i = Σ α_ij u_j (the independent check the issue asks for: UVs to 1e-7,
 * β_max to 1e-6). */
static void test_mesh_matches_reference(void)
{
    struct test_mesh_set set;
    int nm = test_mesh_set_load(test_meshes_dir(), &set);
    CHECK(nm > 0, "no shared meshes under %s", test_meshes_dir());
    const enum ap_scheme schemes[] = {AP_SCHEME_CLAMPED,      AP_SCHEME_ANISOTROPIC,
                                      AP_SCHEME_CONSERVATIVE, AP_SCHEME_FLOATER,
                                      AP_SCHEME_FLOATER1997,  AP_SCHEME_UNIFORM};
    const double betas[] = {0.5, 100};
    for (int i = 0; i < nm; i++) {
        const struct test_mesh *tm = &set.meshes[i];
        struct ap_mesh m = test_mesh_view(tm);
        struct ap_topology t;
        struct ap_error err;
        if (ap_topology_build(&m, &t, &err) != AP_OK) {
            CHECK(false, "%s: topology: %s", set.names[i], err.detail);
            continue;
        }
        double *h = test_field_radial(tm, NULL, 1.0 / test_mesh_bbox_diagonal(tm));
        size_t nring = (size_t)t.ring_start[t.nv];
        double *alpha = malloc(nring * sizeof *alpha), *refa = malloc(nring * sizeof *refa);
        double *bmax = malloc((size_t)t.nv * sizeof *bmax);
        double *beff = malloc((size_t)t.nv * sizeof *beff);
        int bad_order = 0, too_big = 0;
        for (int s = 0; s < 6; s++) {
            for (int b = 0; b < 2; b++) {
                int neg;
                enum ap_status st = ap_mesh_weights(&m, &t, h, schemes[s], betas[b], 0.9, alpha,
                                                    bmax, beff, &neg, &err);
                CHECK(st == AP_OK, "%s: %s", set.names[i], err.detail);
                if (st != AP_OK)
                    continue;
                double worst_a = 0, worst_b = 0;
                int at_a = -1, at_b = -1;
                for (int v = 0; v < t.nv; v++) {
                    if (t.is_boundary[v])
                        continue;
                    int j0 = t.ring_start[v], n = t.ring_start[v + 1] - j0;
                    if (n > MAXN) {
                        too_big++;
                        continue;
                    }
                    struct ring g;
                    g.n = n;
                    memcpy(g.xc, tm->xyz + 3 * v, sizeof g.xc);
                    for (int k = 0; k < n; k++) {
                        int vk = t.ring_vert[j0 + k], vk1 = t.ring_vert[j0 + (k + 1) % n];
                        int f = t.ring_face[j0 + k];
                        if (s == 0 && b == 0 && !is_rotation_of(tm->tri + 3 * f, v, vk, vk1))
                            bad_order++;
                        memcpy(g.x + 3 * k, tm->xyz + 3 * vk, 3 * sizeof(double));
                        memcpy(g.h + 3 * k, h + 3 * f, 3 * sizeof(double));
                    }
                    struct ref_out ref;
                    ref_weights(&g, schemes[s], betas[b], 0.9, &ref);
                    double mag = 1;
                    for (int k = 0; k < n; k++)
                        mag = fmax(mag, fabs(ref.alpha[k]));
                    for (int k = 0; k < n; k++) {
                        refa[j0 + k] = ref.alpha[k];
                        double e = fabs(alpha[j0 + k] - ref.alpha[k]) / mag;
                        if (!(e <= worst_a))
                            worst_a = e, at_a = v;
                    }
                    if (schemes[s] == AP_SCHEME_CLAMPED) {
                        double e = same_beta(bmax[v], ref.beta_max, 0) ? 0
                                   : isfinite(ref.beta_max)
                                       ? fabs(bmax[v] - ref.beta_max) / ref.beta_max
                                       : INFINITY;
                        if (!(e <= worst_b))
                            worst_b = e, at_b = v;
                    }
                }
                CHECK(worst_a <= 1e-10,
                      "%s %s β=%g: α differs from the reference by %.3g "
                      "(relative) at vertex %d",
                      set.names[i], ap_scheme_name(schemes[s]), betas[b], worst_a, at_a);
                CHECK(worst_b <= 1e-10,
                      "%s: β_max differs from the reference by %.3g "
                      "(relative) at vertex %d",
                      set.names[i], worst_b, at_b);
                if (schemes[s] == AP_SCHEME_CLAMPED || schemes[s] == AP_SCHEME_FLOATER) {
                    /* The solved UVs satisfy the reference equations. */
                    struct ap_options o;
                    ap_options_init(&o);
                    o.scheme = schemes[s];
                    o.beta = betas[b];
                    o.directions = h;
                    struct ap_result res;
                    st = ap_parameterize(&m, &o, &res, &err);
                    CHECK(st == AP_OK, "%s: %s", set.names[i], err.detail);
                    if (st != AP_OK)
                        continue;
                    double worst = 0;
                    for (int v = 0; v < t.nv; v++) {
                        if (t.is_boundary[v])
                            continue;
                        for (int c = 0; c < 2; c++) {
                            double r = res.uv[2 * v + c];
                            for (int j = t.ring_start[v]; j < t.ring_start[v + 1]; j++)
                                r -= refa[j] * res.uv[2 * t.ring_vert[j] + c];
                            worst = fmax(worst, fabs(r));
                        }
                    }
                    CHECK(worst <= 1e-10, "%s %s β=%g: |u_i - Σ α_ij u_j| up to %.3g", set.names[i],
                          ap_scheme_name(schemes[s]), betas[b], worst);
                    printf("# %-20s %-8s β=%-4g max |α - ref| %.2g, residual of the reference "
                           "equations %.2g\n",
                           set.names[i], ap_scheme_name(schemes[s]), betas[b], worst_a, worst);
                    if (schemes[s] == AP_SCHEME_CLAMPED)
                        printf("# %-20s β_max: max relative difference from the reference %.2g\n",
                               set.names[i], worst_b);
                    ap_result_free(&res);
                }
            }
        }
        CHECK(bad_order == 0, "%s: %d ring triangles are not rotations of their face", set.names[i],
              bad_order);
        CHECK(too_big == 0, "%s: %d rings above valence %d skipped", set.names[i], too_big, MAXN);
        free(h);
        free(alpha);
        free(refa);
        free(bmax);
        free(beff);
        ap_topology_free(&t);
    }
    test_mesh_set_free(&set);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"signed area S is twice the signed area, positive counter-clockwise", test_signed_area},
        {"Δ² coefficients c1..c4 sum to zero", test_c_sum_to_zero},
        {"Δ² vanishes on linear functions", test_c_annihilate_linear},
        {"c1..c4 as printed, the negative of n23·(D[1]-D[1])", test_c_as_printed},
        {"d0+d1+d2 = 0 and f_[1],h of a linear f is h·∇f", test_d_identities},
        {"polar map keeps lengths, scales angles to 2π", test_polar_map},
        {"ring weights do not depend on where the ring starts", test_ring_start_independent},
        {"degenerate ray (grid rings): both stencils at 1/2, derived weights",
         test_degenerate_ray_grid_rings},
        {"ring weights equal a direct evaluation of [G] §2.2-3.2", test_kernel_matches_reference},
        {"β_max is the limit of positivity (κ=1 → min α = 0, κ=0.9 → α > 0)",
         test_beta_max_limits_positivity},
        {"β_max scales as 1/|h|² and not with mesh size", test_beta_max_scaling},
        {"a zero direction means no stretch", test_zero_field_is_isotropic},
        {"weights of a mirrored ring are the mirrored weights", test_mirror_invariant},
        {"floater weights reproduce the centre of the polar map; uniform does not",
         test_floater_reproduces_polar_centre},
        {"shared meshes: weights, β_max and UVs match the direct evaluation",
         test_mesh_matches_reference},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof *cases));
}

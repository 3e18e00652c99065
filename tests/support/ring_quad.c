/*
 * ring_quad.c -- see ring_quad.h. Written from [G] and [N] directly, not
 * from the core's code: its own polar map, l(k) by a search for the
 * half-turn, A_iso as Σ w c1² μ (μ the barycentric coordinates of the centre
 * from signed areas, which equals -Σ w λ_s λ_v̄ of [G eq. 3]), the direction
 * transfer through an orthonormal frame of the face.
 *
 *   e_k     x_k - x̄ (exact in quad: a difference of two doubles)
 *   θ_k     atan2(|e_k × e_{k+1}|, e_k · e_{k+1}),  φ_k, ξ_k as in [N]
 *   μ^k     centre in (ξ_k, ξ_l, ξ_{l+1}),  c1 = |ξ_l - ξ_{l+1}| / S(0, ξ_l, ξ_{l+1})
 *   a, b    h = a e_k + b e_{k+1} in the least-squares sense, through an
 *           orthonormal frame of the face (Gram-Schmidt on e_k, e_{k+1})
 *   d0..d2  f_[1],h on (0, ξ_k, ξ_{k+1}) as printed in [G §3.1]
 */
#include "tests/support/ring_quad.h"

#include <math.h>
#include <quadmath.h>
#include <stdbool.h>

typedef __float128 quad;

#define RAY_THROUGH_VERTEX 1e-10 /* [N] "Degenerate ray" */
#define STRETCH_NOISE      1e-12 /* [N] "β_max" */

static quad dot(const quad a[3], const quad b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross(const quad a[3], const quad b[3], quad r[3])
{
    r[0] = a[1] * b[2] - a[2] * b[1];
    r[1] = a[2] * b[0] - a[0] * b[2];
    r[2] = a[0] * b[1] - a[1] * b[0];
}

/* S(p, q, r) = (q - p) x (r - p), twice the signed area [N] "Signed area". */
static quad area2(const quad p[2], const quad q[2], const quad r[2])
{
    return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
}

struct ring {
    int n;
    quad e[RING_QUAD_MAXN][3];
    quad xi[RING_QUAD_MAXN][2];
    quad phi[RING_QUAD_MAXN];
    quad A_iso[RING_QUAD_MAXN], A_st[RING_QUAD_MAXN];
};

/* Polar map [N]; false when a scaled sector reaches π. */
static bool polar_map(struct ring *g, double *theta_min)
{
    quad theta[RING_QUAD_MAXN], total = 0, widest = 0;
    int n = g->n;

    *theta_min = INFINITY;
    for (int k = 0; k < n; k++) {
        quad c[3];
        cross(g->e[k], g->e[(k + 1) % n], c);
        theta[k] = atan2q(sqrtq(dot(c, c)), dot(g->e[k], g->e[(k + 1) % n]));
        total += theta[k];
        *theta_min = fmin(*theta_min, (double)theta[k]);
    }
    g->phi[0] = 0;
    for (int k = 0; k < n; k++) {
        quad sector = theta[k] * (2 * M_PIq / total), r = sqrtq(dot(g->e[k], g->e[k]));
        if (k + 1 < n)
            g->phi[k + 1] = g->phi[k] + sector;
        g->xi[k][0] = r * cosq(g->phi[k]);
        g->xi[k][1] = r * sinq(g->phi[k]);
        widest = sector > widest ? sector : widest;
    }
    return widest < M_PIq;
}

/* Counter-clockwise angle from ξ_k to ξ_{k+i}. */
static quad swept(const struct ring *g, int k, int i)
{
    int j = (k + i) % g->n;
    quad d = g->phi[j] - g->phi[k];
    return d < 0 ? d + 2 * M_PIq : d;
}

static void add_stencil(struct ring *g, int k, int l, quad w)
{
    static const quad origin[2] = {0, 0};
    int l1 = (l + 1) % g->n;
    const quad *pk = g->xi[k], *pl = g->xi[l], *pl1 = g->xi[l1];
    quad S = area2(pk, pl, pl1), S_far = area2(origin, pl, pl1);
    quad dx = pl[0] - pl1[0], dy = pl[1] - pl1[1];
    quad c1 = sqrtq(dx * dx + dy * dy) / S_far;

    g->A_iso[k] += w * c1 * c1 * (S_far / S);
    g->A_iso[l] += w * c1 * c1 * (area2(pk, origin, pl1) / S);
    g->A_iso[l1] += w * c1 * c1 * (area2(pk, pl, origin) / S);
}

/* Floater's stencils: the segment the ray from ξ_k through the centre
 * crosses, or both neighbouring segments at 1/2 when it meets a vertex. */
static void isotropic(struct ring *g)
{
    for (int k = 0; k < g->n; k++) {
        int through = 0, last_below = 1;
        for (int i = 1; i < g->n; i++) {
            quad t = swept(g, k, i);
            if (fabsq(t - M_PIq) <= RAY_THROUGH_VERTEX)
                through = i;
            if (t < M_PIq)
                last_below = i;
        }
        if (through) {
            int m = (k + through) % g->n;
            add_stencil(g, k, (m + g->n - 1) % g->n, 0.5Q);
            add_stencil(g, k, m, 0.5Q);
        } else {
            add_stencil(g, k, (k + last_below) % g->n, 1);
        }
    }
}

/* h ≈ a e1 + b e2 in the least-squares sense, through an orthonormal frame
 * (u, w) of the plane: Gram-Schmidt, then back-substitution. */
static void edge_coordinates(const quad e1[3], const quad e2[3], const quad h[3], quad *a, quad *b)
{
    quad u[3], w[3], len1 = sqrtq(dot(e1, e1)), lw;
    for (int d = 0; d < 3; d++)
        u[d] = e1[d] / len1;
    quad e2u = dot(e2, u);
    for (int d = 0; d < 3; d++)
        w[d] = e2[d] - e2u * u[d];
    lw = sqrtq(dot(w, w));
    for (int d = 0; d < 3; d++)
        w[d] /= lw;
    *b = dot(h, w) / dot(e2, w);
    *a = (dot(h, u) - *b * e2u) / len1;
}

void ring_quad_edge_coordinates(const double xc[3], const double xk[3], const double xk1[3],
                                const double h[3], double ab[2])
{
    quad e1[3], e2[3], hq[3], a, b;
    for (int d = 0; d < 3; d++) {
        e1[d] = (quad)xk[d] - (quad)xc[d];
        e2[d] = (quad)xk1[d] - (quad)xc[d];
        hq[d] = h[d];
    }
    edge_coordinates(e1, e2, hq, &a, &b);
    ab[0] = (double)a;
    ab[1] = (double)b;
}

static void stretch(struct ring *g, const double *h)
{
    for (int k = 0; k < g->n; k++) {
        int k1 = (k + 1) % g->n;
        quad hk[3] = {h[3 * k], h[3 * k + 1], h[3 * k + 2]}, a, b;
        if (hk[0] == 0 && hk[1] == 0 && hk[2] == 0)
            continue; /* [N] "Direction field": no stretch on this face */
        edge_coordinates(g->e[k], g->e[k1], hk, &a, &b);
        const quad *p1 = g->xi[k], *p2 = g->xi[k1];
        quad hx = a * p1[0] + b * p2[0], hy = a * p1[1] + b * p2[1];
        quad S = p1[0] * p2[1] - p1[1] * p2[0]; /* S(0, ξ_k, ξ_{k+1}) */
        quad d0 = ((p1[1] - p2[1]) * hx + (p2[0] - p1[0]) * hy) / S;
        quad d1 = (p2[1] * hx - p2[0] * hy) / S;
        quad d2 = (-p1[1] * hx + p1[0] * hy) / S;
        g->A_st[k] -= d1 * d0;
        g->A_st[k1] -= d2 * d0;
    }
}

int ring_quad_evaluate(int n, const double *xc, const double *x, const double *h,
                       struct ring_quad *out)
{
    struct ring g = {.n = n};
    quad big = 0, bmax = INFINITY;

    if (n < 3 || n > RING_QUAD_MAXN)
        return -1;
    for (int k = 0; k < n; k++)
        for (int d = 0; d < 3; d++)
            g.e[k][d] = (quad)x[3 * k + d] - (quad)xc[d];
    if (!polar_map(&g, &out->theta_min))
        return -1;
    isotropic(&g);
    stretch(&g, h);
    for (int s = 0; s < n; s++)
        big = fabsq(g.A_st[s]) > big ? fabsq(g.A_st[s]) : big;
    for (int s = 0; s < n; s++) {
        if (g.A_st[s] < -STRETCH_NOISE * big) {
            quad b = g.A_iso[s] / -g.A_st[s];
            bmax = b < bmax ? b : bmax;
        }
        out->A_iso[s] = (double)g.A_iso[s];
        out->A_st[s] = (double)g.A_st[s];
    }
    out->beta_max = (double)bmax;
    return 0;
}

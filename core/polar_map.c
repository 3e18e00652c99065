/*
 * polar_map.c -- Floater's polar map of a one-ring and the transfer of a
 * face's direction vector into it.
 *
 * [F97] §6; [N] "Polar map", "Direction field".
 *   θ_k   3D angle at x̄ between x_k - x̄ and x_{k+1} - x̄
 *   φ_k   Σ_{j<k} θ_j · 2π/Σθ       (scaled cumulative angle)
 *   ξ_k   |x_k - x̄| (cos φ_k, sin φ_k),  ξ(v̄) = 0
 */
#include "core/polar_map.h"

#include <math.h>

static void sub3(const double a[3], const double b[3], double r[3])
{
    r[0] = a[0] - b[0];
    r[1] = a[1] - b[1];
    r[2] = a[2] - b[2];
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* atan2(|a×b|, a·b): accurate for angles near 0 and π, unlike acos. */
static double angle3(const double a[3], const double b[3])
{
    double cx = a[1] * b[2] - a[2] * b[1];
    double cy = a[2] * b[0] - a[0] * b[2];
    double cz = a[0] * b[1] - a[1] * b[0];
    return atan2(sqrt(cx * cx + cy * cy + cz * cz), dot3(a, b));
}

double ap_polar_map(int n, const double xc[3], const double *x_ring, double *xi, double *phi)
{
    const double two_pi = 2.0 * AP_PI;
    double total = 0.0, scale, cum = 0.0, widest = 0.0;

    for (int k = 0; k < n; k++) {
        double a[3], b[3];
        sub3(x_ring + 3 * k, xc, a);
        sub3(x_ring + 3 * ((k + 1) % n), xc, b);
        phi[k] = angle3(a, b); /* θ_k for now; φ_k below */
        total += phi[k];
    }
    scale = two_pi / total;
    for (int k = 0; k < n; k++) {
        double a[3], r, sector = phi[k] * scale;
        sub3(x_ring + 3 * k, xc, a);
        r = sqrt(dot3(a, a));
        phi[k] = cum;
        xi[2 * k] = r * cos(cum);
        xi[2 * k + 1] = r * sin(cum);
        cum += sector;
        if (sector > widest)
            widest = sector;
    }
    return widest;
}

void ap_direction_to_polar(const double xc[3], const double xk[3], const double xk1[3],
                           const double h3[3], const double xik[2], const double xik1[2],
                           double h[2])
{
    double e1[3], e2[3], g11, g12, g22, r1, r2, det, a, b;

    sub3(xk, xc, e1);
    sub3(xk1, xc, e2);
    g11 = dot3(e1, e1);
    g12 = dot3(e1, e2);
    g22 = dot3(e2, e2);
    r1 = dot3(e1, h3);
    r2 = dot3(e2, h3);
    /* Normal equations of min |a e1 + b e2 - h3|: the least-squares fit also
     * projects h3 onto the face plane. det > 0 for a face of non-zero area. */
    det = g11 * g22 - g12 * g12;
    a = (r1 * g22 - r2 * g12) / det;
    b = (g11 * r2 - g12 * r1) / det;
    h[0] = a * xik[0] + b * xik1[0];
    h[1] = a * xik[1] + b * xik1[1];
}

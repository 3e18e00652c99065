/*
 * polar_map.c -- Floater's polar map of a one-ring and the transfer of a
 * face's direction vector into it.
 *
 * [F97] §6; [N] "Polar map", "Direction field", "Numerics on slivers".
 *   θ_k   3D angle at x̄ between x_k - x̄ and x_{k+1} - x̄
 *   φ_k   Σ_{j<k} θ_j · 2π/Σθ       (scaled cumulative angle)
 *   ξ_k   |x_k - x̄| (cos φ_k, sin φ_k),  ξ(v̄) = 0
 *   e1,e2 x_k - x̄, x_{k+1} - x̄;  n = e1 × e2
 *   a, b  h3 ≈ a e1 + b e2 (least squares), h = a ξ_k + b ξ_{k+1}
 */
#include "core/polar_map.h"

#include <assert.h>
#include <math.h>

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
    assert(n >= 3 && total > 0.0); /* validated faces have non-zero area */
    scale = two_pi / total;
    for (int k = 0; k < n; k++) {
        double a[3], r, sector = phi[k] * scale;
        sub3(x_ring + 3 * k, xc, a);
        r = norm3(a);
        phi[k] = cum;
        xi[2 * k] = r * cos(cum);
        xi[2 * k + 1] = r * sin(cum);
        cum += sector;
        if (sector > widest)
            widest = sector;
    }
    return widest;
}

void ap_direction_coefficients(const double xc[3], const double xk[3], const double xk1[3],
                               const double h3[3], double ab[2])
{
    double e1[3], e2[3];

    sub3(xk, xc, e1);
    sub3(xk1, xc, e2);
    plane_coordinates(e1, e2, h3, ab);
}

void ap_direction_to_polar(const double xc[3], const double xk[3], const double xk1[3],
                           const double h3[3], const double xik[2], const double xik1[2],
                           double h[2])
{
    double ab[2];

    ap_direction_coefficients(xc, xk, xk1, h3, ab);
    h[0] = ab[0] * xik[0] + ab[1] * xik1[0];
    h[1] = ab[0] * xik[1] + ab[1] * xik1[1];
}

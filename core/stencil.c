/*
 * stencil.c -- the second difference Δ² and the directional first
 * difference f_[1],h of [G] on points of a polar map.
 *
 * [G §2.1] Δ²_(v1,v2,v3,v4) f = c1 f1 + c2 f2 + c3 f3 + c4 f4 with
 *     c1 =  |ξ2-ξ3| / S123              c4 =  |ξ2-ξ3| / S432
 *     c2 = -|ξ2-ξ3| S314 / (S123 S432)  c3 = -|ξ2-ξ3| S241 / (S123 S432)
 *   exactly as printed ([N]: the negative of the definition above them; only
 *   products of coefficients enter the weights).
 * [G §3.1] f_[1],h(v0,v1,v2) = d0 f0 + d1 f1 + d2 f2 with
 *     d0 = [(ξ²1 - ξ²2) h¹ + (ξ¹2 - ξ¹1) h²] / S012, and cyclically.
 * S_ijk = det[[1,ξi],[1,ξj],[1,ξk]]: twice the signed area, no factor 1/2.
 */
#include "core/stencil.h"

#include <math.h>

double ap_signed_area2(const double a[2], const double b[2], const double c[2])
{
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

void ap_second_difference(const double p[4][2], double c[4])
{
    double ex = p[1][0] - p[2][0], ey = p[1][1] - p[2][1];
    double e = sqrt(ex * ex + ey * ey); /* not hypot: the areas below square the same numbers */
    /* S314 and S241 as their cyclic rotations S143 and S124, based at v1 like
     * S123: in the weights v1 = ξ(v̄) = 0, whose differences are exact, and it
     * is the obtuse corner when S314 or S241 nearly vanishes (a ray close to
     * v3 or v2), the base that loses least. */
    double S123 = ap_signed_area2(p[0], p[1], p[2]);
    double S432 = ap_signed_area2(p[3], p[2], p[1]);
    double S314 = ap_signed_area2(p[0], p[3], p[2]);
    double S241 = ap_signed_area2(p[0], p[1], p[3]);

    c[0] = e / S123;
    c[1] = -e * S314 / (S123 * S432);
    c[2] = -e * S241 / (S123 * S432);
    c[3] = e / S432;
}

void ap_directional_difference(const double p[3][2], const double h[2], double d[3])
{
    double S012 = ap_signed_area2(p[0], p[1], p[2]);

    d[0] = ((p[1][1] - p[2][1]) * h[0] + (p[2][0] - p[1][0]) * h[1]) / S012;
    d[1] = ((p[2][1] - p[0][1]) * h[0] + (p[0][0] - p[2][0]) * h[1]) / S012;
    d[2] = ((p[0][1] - p[1][1]) * h[0] + (p[1][0] - p[0][0]) * h[1]) / S012;
}

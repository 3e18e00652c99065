/*
 * stencil.h -- the two linear functionals of [G] on points of a polar map.
 *
 * [G §2.1] second difference Δ² on (v1, v2, v3, v4): c1..c4 as printed.
 * [G §3.1] directional first difference f_[1],h on (v0, v1, v2): d0..d2.
 * S_ijk = det[[1,ξi],[1,ξj],[1,ξk]] = (ξj-ξi) x (ξk-ξi): twice the signed area.
 */
#ifndef AP_STENCIL_H
#define AP_STENCIL_H

/* S(a, b, c), twice the signed area of (a, b, c). */
double ap_signed_area2(const double a[2], const double b[2], const double c[2]);

/* c[0..3] = c1..c4 of Δ² on the stencil p[0..3] = (v1, v2, v3, v4) [G §2.1]. */
void ap_second_difference(const double p[4][2], double c[4]);

/* d[0..2] = d0..d2 of f_[1],h on the triangle p[0..2] with direction h
 * [G §3.1]. */
void ap_directional_difference(const double p[3][2], const double h[2], double d[3]);

#endif

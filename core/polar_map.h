/*
 * polar_map.h -- Floater's polar map of a one-ring [F97], [N] "Polar map".
 *
 * θ_k = 3D angle at x̄ between x_k - x̄ and x_{k+1} - x̄ (atan2 of |a×b|, a·b),
 * scaled by 2π/Σθ; ξ_k at distance |x_k - x̄| and cumulative scaled angle
 * φ_k (φ_0 = 0); ξ(v̄) = 0.
 */
#ifndef AP_POLAR_MAP_H
#define AP_POLAR_MAP_H

#include "vec3.h" /* AP_PI */

/* Maps the closed ring x_ring[3k..3k+2], k < n, around centre xc. Writes
 * xi[2k], xi[2k+1] and phi[k] (scaled cumulative angle, phi[0] = 0, in
 * [0, 2π)). Returns the largest scaled sector angle, so the caller can refuse
 * rings that are not star-shaped (an angle >= π). */
double ap_polar_map(int n, const double xc[3], const double *x_ring, double *xi, double *phi);

/* The coordinates of the 3D vector h3 on ring triangle (x̄, x_k, x_{k+1}) in
 * its edge basis [N] "Direction field": least squares h3 ≈ a (x_k - x̄) +
 * b (x_{k+1} - x̄), ab = (a, b), to a few ulps of the exact fit to the
 * rounded edges x_k - x̄ (exact themselves when the ring is small next to its
 * coordinates), however thin the corner.
 * The direction in the polar map is then a ξ_k + b ξ_{k+1}, and the stretch
 * coefficients of [G §3.1] on (v̄, v_k, v_{k+1}) are exactly d0 = -(a + b),
 * d1 = a, d2 = b (f_[1],h of a linear function is its change along h), with
 * no polar map and no division by S_012: on a sliver that keeps every digit
 * the round trip through ξ loses ([N] "Stretch term"). */
void ap_direction_coefficients(const double xc[3], const double xk[3], const double xk1[3],
                               const double h3[3], double ab[2]);

/* Expresses the 3D vector h3 of ring triangle (x̄, x_k, x_{k+1}) in the polar
 * map [N] "Direction field": least-squares h3 = a (x_k - x̄) + b (x_{k+1} - x̄),
 * h = a ξ_k + b ξ_{k+1}. Magnitude is kept; a zero vector stays zero. */
void ap_direction_to_polar(const double xc[3], const double xk[3], const double xk1[3],
                           const double h3[3], const double xik[2], const double xik1[2],
                           double h[2]);

#endif

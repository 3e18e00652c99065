/*
 * point_triangle.h -- the exact closest point of a 3D triangle to a point.
 *
 * [E05] C. Ericson, "Real-Time Collision Detection" (2005), §5.1.5: the
 *       closest point lies in the face's interior (orthogonal projection)
 *       or on one of its three edges.
 */
#ifndef AP_POINT_TRIANGLE_H
#define AP_POINT_TRIANGLE_H

/* Squared distance from p to the triangle (a, b, c); q (may be NULL) gets
 * the closest point. Exact up to round-off on every triangle, slivers and
 * zero-area ones (a segment or a point) included. */
double ap_point_triangle_d2(const double p[3], const double a[3], const double b[3],
                            const double c[3], double q[3]);

/* The same, but returns INFINITY (q untouched) as soon as the triangle is
 * known to be no nearer than sqrt(bound): its plane is that far. */
double ap_point_triangle_d2_below(const double p[3], const double a[3], const double b[3],
                                  const double c[3], double bound, double q[3]);

#endif

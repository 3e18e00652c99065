/*
 * vec3.h -- the 3-vector helpers and π every core file shares.
 *
 * Angles use atan2(|a×b|, a·b), accurate near 0 and π where acos is not
 * ([N] "Polar map", "Numerics on slivers").
 */
#ifndef AP_VEC3_H
#define AP_VEC3_H

#include <math.h>

#define AP_PI 3.14159265358979323846

/* r = a - b */
static inline void sub3(const double a[3], const double b[3], double r[3])
{
    r[0] = a[0] - b[0];
    r[1] = a[1] - b[1];
    r[2] = a[2] - b[2];
}

static inline double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* r = a × b (r may not alias a or b) */
static inline void cross3(const double a[3], const double b[3], double r[3])
{
    r[0] = a[1] * b[2] - a[2] * b[1];
    r[1] = a[2] * b[0] - a[0] * b[2];
    r[2] = a[0] * b[1] - a[1] * b[0];
}

/* |a| */
static inline double norm3(const double a[3])
{
    return sqrt(dot3(a, a));
}

/* a b - c d to about one ulp (Kahan's algorithm): fma gives the rounding
 * error of c d exactly, so the two products cannot cancel into noise. */
static inline double diff_of_products(double a, double b, double c, double d)
{
    double cd = c * d;
    return fma(a, b, -cd) + fma(-c, d, cd);
}

/* a × b, each component to about one ulp even when a and b are nearly
 * parallel, where cross3 keeps only log10(|a||b| / |a×b|) fewer digits. */
static inline void cross3_accurate(const double a[3], const double b[3], double r[3])
{
    r[0] = diff_of_products(a[1], b[2], a[2], b[1]);
    r[1] = diff_of_products(a[2], b[0], a[0], b[2]);
    r[2] = diff_of_products(a[0], b[1], a[1], b[0]);
}

/* The least-squares coordinates of h in the basis e1, e2 of a plane:
 * h ≈ ab[0] e1 + ab[1] e2, which also projects h onto that plane. Cramer's
 * rule on the normal equations, each 2x2 determinant in its Lagrange form
 * (n = e1 × e2):  g11 g22 - g12² = |n|²,  g22 (e1·h) - g12 (e2·h) = n·(h×e2),
 * g11 (e2·h) - g12 (e1·h) = n·(e1×h). The difference forms lose
 * log10(1/θ²) digits when e1 and e2 are θ apart (11 at θ = 5e-6 rad). Only n
 * needs the accurate cross product: e1 and e2 are the nearly parallel pair
 * (a needle, where no choice of edges avoids it); h is not. ab is NaN when
 * e1 ∥ e2. */
static inline void plane_coordinates(const double e1[3], const double e2[3], const double h[3],
                                     double ab[2])
{
    double n[3], c[3], nn;
    cross3_accurate(e1, e2, n);
    nn = dot3(n, n);
    cross3(h, e2, c);
    ab[0] = dot3(n, c) / nn;
    cross3(e1, h, c);
    ab[1] = dot3(n, c) / nn;
}

/* The angle between a and b, in [0, π]. */
static inline double angle3(const double a[3], const double b[3])
{
    double c[3];
    cross3(a, b, c);
    return atan2(norm3(c), dot3(a, b));
}

#endif

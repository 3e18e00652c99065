/*
 * ring_quad.h -- an independent evaluation of one interior vertex's β_max in
 * quadruple precision (__float128, gcc's libquadmath), to measure how many
 * digits the core's double kernel keeps on sliver rings.
 *
 * [G] I. Guskov, "An anisotropic mesh parameterization scheme", §2.2-3.2.
 * [N] docs/conventions.md: "Polar map", "l(k)", "Degenerate ray",
 *     "Equation (3)", "Direction field", "Stretch term", "β_max".
 *
 * The inputs are the core's own doubles, taken as exact; every step after
 * that (differences, angles, the polar map, the stencils, the direction
 * transfer) runs with a 113-bit significand. Where a step has a cancelling
 * form the reference avoids it too, so on a ring whose thinnest corner is θ
 * it keeps about 34 - log10(1/θ) digits: 23 at θ = 5e-6, far more than the
 * 1e-9 the tests ask of the double kernel.
 */
#ifndef TEST_RING_QUAD_H
#define TEST_RING_QUAD_H

#define RING_QUAD_MAXN 32

/* The reference's view of a ring, with its figures rounded to double. */
struct ring_quad {
    double beta_max;              /* +inf when no A_stretch_s is negative */
    double A_iso[RING_QUAD_MAXN]; /* [G eq. 3], unnormalized */
    double A_st[RING_QUAD_MAXN];  /* A_stretch [G §3.2] */
    double theta_min;             /* the ring's smallest 3D corner angle at the centre */
};

/* Evaluates the ring (centre xc[3], neighbours x[3n] counter-clockwise,
 * direction h[3n] on ring triangle t_k = (x̄, x_k, x_{k+1}), 3 <= n <=
 * RING_QUAD_MAXN). Returns 0, or -1 when n is out of range or the polar map
 * has a sector of π or more (no Floater stencil). */
int ring_quad_evaluate(int n, const double *xc, const double *x, const double *h,
                       struct ring_quad *out);

/* The least-squares coordinates h ≈ ab[0] (xk - xc) + ab[1] (xk1 - xc), in
 * quad precision, rounded to double. */
void ring_quad_edge_coordinates(const double xc[3], const double xk[3], const double xk1[3],
                                const double h[3], double ab[2]);

#endif

/*
 * uv_area.h -- the signed area of a triangle whose 2D corners are exact
 * inputs (a UV map), and the tolerance τ below which it is zero.
 *
 * [N] "Signed area", "Validity", "Numerics on slivers".
 */
#ifndef AP_UV_AREA_H
#define AP_UV_AREA_H

/* τ = 1e-10 / F: with F faces the mean UV area in the unit square is 1/F,
 * and below τ a UV area cannot be told from zero in double precision. */
static inline double ap_area_tolerance(int nf)
{
    return 1e-10 / (nf > 0 ? nf : 1);
}

/* S(a, b, c) = (b - a) x (c - a), twice the signed area, based at the corner
 * opposite the longest edge (a cyclic rotation, equal in exact arithmetic).
 * The rounding error is about eps times the product of the two edges that
 * meet at the base; at that corner they are the two shortest, so a thin
 * triangle keeps its digits instead of losing log10(longest / shortest). */
static inline double ap_uv_area2(const double a[2], const double b[2], const double c[2])
{
    double ab0 = b[0] - a[0], ab1 = b[1] - a[1];
    double bc0 = c[0] - b[0], bc1 = c[1] - b[1];
    double ca0 = a[0] - c[0], ca1 = a[1] - c[1];
    double lab = ab0 * ab0 + ab1 * ab1, lbc = bc0 * bc0 + bc1 * bc1, lca = ca0 * ca0 + ca1 * ca1;

    if (lbc >= lab && lbc >= lca)
        return ab0 * -ca1 - ab1 * -ca0; /* at a: (b - a) x (c - a) */
    if (lca >= lab)
        return bc0 * -ab1 - bc1 * -ab0; /* at b: (c - b) x (a - b) */
    return ca0 * -bc1 - ca1 * -bc0;     /* at c: (a - c) x (b - c) */
}

#endif

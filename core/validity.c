/*
 * validity.c -- flipped, degenerate and ear faces of a UV map.
 *
 * [N] docs/conventions.md, "Validity" and "Ears".
 *
 * area     the true UV signed area of a face, (b-a) x (c-a) / 2 (the paper's
 *          S_ijk / 2), positive for counter-clockwise
 * tau      1e-10 / F: with F faces the square's mean UV area is 1/F, and below
 *          tau a UV area cannot be told from zero in double precision [N]
 * ear      a face whose three vertices share a side of the square (AND of the
 *          three side masks != 0): its UV area is zero under every scheme, so
 *          it is counted apart and excluded from flipped and degenerate [N]
 * flipped  area < -tau;  degenerate  |area| <= tau  (both ears excluded)
 * outside  vertices with u or v outside [0,1] by more than 1e-9 (a non-finite
 *          coordinate counts as outside)
 * min_signed_area is taken over non-ear faces; NaN when every face is an ear.
 */
#include "core/validity.h"

#include <math.h>
#include <stdlib.h>

#include "core/uv_area.h"

#define OUTSIDE_TOL 1e-9

static bool is_ear(const unsigned char *side_mask, const int *f)
{
    return side_mask && (side_mask[f[0]] & side_mask[f[1]] & side_mask[f[2]]) != 0;
}

/* Based at the corner opposite the longest edge (ap_uv_area2): a long thin UV
 * triangle then keeps the digits that decide flipped against degenerate. */
static double uv_area(const double *uv, const int *f)
{
    const double *a = uv + 2 * (size_t)f[0], *b = uv + 2 * (size_t)f[1], *c = uv + 2 * (size_t)f[2];
    return 0.5 * ap_uv_area2(a, b, c);
}

enum ap_status ap_validity_check(const struct ap_mesh *m, const double *uv,
                                 const unsigned char *side_mask, struct ap_validity *v)
{
    double tau = ap_area_tolerance(m->nf);
    int ears = 0;

    v->flipped = 0;
    v->degenerate = 0;
    v->ears = 0;
    v->ear_faces = NULL;
    v->min_signed_area = NAN;
    v->outside = 0;

    for (int f = 0; f < m->nf; f++) {
        const int *tri = m->tri + 3 * (size_t)f;
        if (is_ear(side_mask, tri)) {
            ears++;
            continue;
        }
        double area = uv_area(uv, tri);
        if (area < -tau)
            v->flipped++;
        else if (fabs(area) <= tau)
            v->degenerate++;
        if (isnan(v->min_signed_area) || area < v->min_signed_area)
            v->min_signed_area = area;
    }
    if (ears > 0) {
        v->ear_faces = malloc((size_t)ears * sizeof *v->ear_faces);
        if (!v->ear_faces)
            return AP_ENOMEM;
        for (int f = 0; f < m->nf; f++)
            if (is_ear(side_mask, m->tri + 3 * (size_t)f))
                v->ear_faces[v->ears++] = f;
    }
    for (int i = 0; i < m->nv; i++) {
        double u = uv[2 * (size_t)i], w = uv[2 * (size_t)i + 1];
        if (!(u >= -OUTSIDE_TOL && u <= 1.0 + OUTSIDE_TOL && w >= -OUTSIDE_TOL &&
              w <= 1.0 + OUTSIDE_TOL))
            v->outside++;
    }
    return AP_OK;
}

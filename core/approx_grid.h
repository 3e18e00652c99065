/*
 * approx_grid.h -- the grid surface G of core/approx.c: the grid's quads,
 * each split along the diagonal from sample (row j, col i) to (j+1, i+1),
 * as triangles in a space-filling order with their BVH, their areas, and
 * which of them can be off the original surface M.
 *
 * Internal to core/approx.c (and its tests).
 */
#ifndef AP_APPROX_GRID_H
#define AP_APPROX_GRID_H

#include <stdbool.h>

#include "ap.h"
#include "bvh.h"

struct ap_grid_surface {
    const struct ap_grid *g;
    struct ap_bvh bvh;  /* slot order: the Morton order of the cells */
    int *slot_of_tri;   /* 2 (rows-1)(cols-1): triangle 2 cell + half -> slot */
    double *tri_area;   /* per slot */
    double *cum_active; /* per slot: the area of the active slots up to it */
    double area;        /* of every triangle */
    double active;      /* of the active ones */
};

/* Triangle `half` (0: corners s00 s01 s11, 1: s00 s11 s10) of cell (i, j). */
static inline int ap_grid_tri(const struct ap_grid *g, int i, int j, int half)
{
    return 2 * (j * (g->cols - 1) + i) + half;
}

/* Builds G of grid g (rows, cols >= 2, finite points; borrowed). A triangle
 * is active unless its three samples lie on one face f of M (g->face and
 * g->bary given, consistent with g->points and m): then it is part of M and
 * every distance to or from it is zero. m may be NULL: every triangle is
 * active. On failure (AP_ENOMEM) *gs holds nothing. */
enum ap_status ap_grid_surface_build(const struct ap_grid *g, const struct ap_mesh *m,
                                     struct ap_grid_surface *gs, struct ap_error *err);

void ap_grid_surface_free(struct ap_grid_surface *gs); /* NULL-safe, idempotent */

/* The area of triangle (a, b, c). */
double ap_triangle_area(const double *a, const double *b, const double *c);

/* The triangle of G over UV point (u, v) (clamped to the unit square), and
 * if q is non-NULL the point of G there. */
int ap_grid_point_at(const struct ap_grid *g, double u, double v, double q[3]);

#endif

/*
 * boundary.h -- the boundary loop onto the unit square.
 *
 * [N] "Corners": corner 0 -> (0,0), 1 -> (1,0), 2 -> (1,1), 3 -> (0,1); the
 *     vertices in between by 3D arc length along each side. Default corners:
 *     the loop vertices nearest to arc-length fractions 0, 1/4, 1/2, 3/4 from
 *     the loop's start, each searched strictly after the previous one.
 */
#ifndef AP_BOUNDARY_H
#define AP_BOUNDARY_H

#include "topology.h"

/* Bits of side_mask: which sides of the square a boundary vertex lies on
 * (a corner lies on two). */
enum { AP_SIDE_BOTTOM = 1, AP_SIDE_RIGHT = 2, AP_SIDE_TOP = 4, AP_SIDE_LEFT = 8 };

/* Places every boundary vertex on the square. corners is NULL for the
 * default corners, else four boundary vertex ids that must appear in this
 * cyclic order along the loop. Writes uv[2*v], uv[2*v+1] for each boundary v,
 * side_mask[v] for every v (0 for interior vertices) and the corners used.
 * Fails with AP_ECORNERS naming the corner when a given corner is not a
 * boundary vertex, repeats, or is out of loop order, or when the loop has
 * fewer than 4 vertices. */
enum ap_status ap_boundary_to_square(const struct ap_mesh *m, const struct ap_topology *t,
                                     const int *corners, double *uv, unsigned char *side_mask,
                                     int corners_used[4], struct ap_error *err);

#endif

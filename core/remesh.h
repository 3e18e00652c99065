/*
 * remesh.h -- the regularly remeshed grid [N] "Remeshed grid".
 *
 * rows x cols samples at (i/(cols-1), j/(rows-1)), row-major (row j, column
 * i). Each takes the 3D position interpolated barycentrically in the UV
 * triangle containing it (barycentric >= -1e-12; if several, the lowest face
 * id); if none contains it, the closest point of the nearest UV triangle.
 * Triangles are found through a uniform bucket grid over the UV plane.
 */
#ifndef AP_REMESH_H
#define AP_REMESH_H

#include "ap.h"

/* rows, cols >= 2. On success g owns new arrays (freed by ap_result_free). */
enum ap_status ap_remesh_grid(const struct ap_mesh *m, const double *uv, int rows, int cols,
                              struct ap_grid *g, struct ap_error *err);

#endif

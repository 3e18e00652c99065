/*
 * curvature.h -- a per-face curvature tensor (the second fundamental form)
 * and its principal directions, for the curvature and feature generators.
 */
#ifndef AP_CURVATURE_H
#define AP_CURVATURE_H

#include "face_graph.h"

/* II of every face as (a, b, c), the symmetric [[a, b], [b, c]] in the face's
 * frame (face_graph.h), into 3*nf doubles. On failure (AP_ENOMEM) II is
 * untouched. */
enum ap_status ap_curvature_faces(const struct ap_mesh *m, const struct ap_face_graph *g,
                                  double *II, struct ap_error *err);

/* From one face's II: *magnitude = sqrt(κ1² + κ2²); *zmax = the unit 2-power
 * of the direction of the larger |normal curvature| (0 at an umbilic);
 * *anisotropy = | |κ1| - |κ2| |, how well that direction is defined. */
void ap_curvature_principal(const double II[3], double *magnitude, double complex *zmax,
                            double *anisotropy);

#endif

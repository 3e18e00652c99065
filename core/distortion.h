/*
 * distortion.h -- distortion figures of a UV map.
 *
 * [S01] P. Sander, J. Snyder, S. Gortler, H. Hoppe, "Texture mapping
 *       progressive meshes", SIGGRAPH 2001: L2 and L∞ stretch.
 */
#ifndef AP_DISTORTION_H
#define AP_DISTORTION_H

#include "ap.h"

/* directions may be NULL (along_field is then NaN). Faces with |UV area| at
 * or below tau = 1e-10/F are left out of the ratios. */
void ap_distortion_measure(const struct ap_mesh *m, const double *uv, const double *directions,
                           struct ap_distortion *d);

#endif

/*
 * field_error.h -- an error-driven direction field: from how badly the
 * isotropic (β = 0) grid approximates each part of the surface, a field that
 * points away from where it is worst and is null there, so that the
 * anisotropic schemes [G §3] rarefy the sampling of the well-approximated
 * parts and move samples onto the badly approximated ones ([G] §1 and
 * Figure 6: "vectors point away from the feature and are null on it").
 */
#ifndef AP_FIELD_ERROR_H
#define AP_FIELD_ERROR_H

#include "ap.h"

/* Per face, the error density of a grid: the mean of the squared distances
 * of the face's three vertices to the grid surface (vertex_dist, nv values,
 * e.g. from ap_approx_measure()), an estimate of the face's mean d². */
void ap_face_error_density(const struct ap_mesh *m, const double *vertex_dist, double *density);

struct ap_error_field_params {
    double quantile; /* Q in [0, 1): the faces at or above the area-weighted
                        Q-quantile of the density are "hot" (null field) */
    double ramp;     /* magnitude ramp: |h| = min(1, D / (ramp * L)), D the
                        distance to the hot faces, L the bounding-box diagonal;
                        0 = unit magnitude everywhere off the hot faces */
};

/* Fills directions (3*nf) with the field of the header: on each face the
 * gradient direction of D, the edge-graph (Dijkstra) distance from the hot
 * faces' vertices, times the ramp profile; zero on hot faces. m must be a
 * valid mesh (ap_parameterize() accepts it); density has nf values >= 0.
 * AP_ENOMEM or AP_EINVAL (a parameter out of range); directions is then
 * untouched. */
enum ap_status ap_field_from_error(const struct ap_mesh *m, const double *density,
                                   const struct ap_error_field_params *p, double *directions,
                                   struct ap_error *err);

/* The same in two steps, for several parameters on one density: the base
 * (faces sorted by density with their areas, the vertex graph with its edge
 * lengths) is built once; m and density are borrowed and must outlive it.
 * Each make costs a Dijkstra and a pass over the faces. */
struct ap_error_field_base;
enum ap_status ap_error_field_base_build(const struct ap_mesh *m, const double *density,
                                         struct ap_error_field_base **out, struct ap_error *err);
enum ap_status ap_error_field_make(const struct ap_error_field_base *b,
                                   const struct ap_error_field_params *p, double *directions,
                                   struct ap_error *err);
void ap_error_field_base_free(struct ap_error_field_base *b); /* NULL-safe */

#endif

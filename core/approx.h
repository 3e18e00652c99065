/*
 * approx.h -- how well a remeshed grid approximates the original surface.
 *
 * forward  distance from the original surface M to the grid surface G
 * back     distance from G to M
 * Both as the RMS over the area (of M, resp. G) and the maximum over the
 * samples, divided by M's bounding-box diagonal (relative_to
 * "bbox_diagonal"). G is the grid's quads, each split along the diagonal
 * from sample (row j, col i) to (j+1, i+1).
 *
 * Built for a β sweep: the reference (M's BVH and its samples) is built once
 * and every grid is measured against it.
 */
#ifndef AP_APPROX_H
#define AP_APPROX_H

#include <stddef.h>
#include <stdint.h>

#include "ap.h"

/* The figures of one grid; all relative to M's bounding-box diagonal. */
struct ap_approx {
    double rms, max;           /* forward: M -> G */
    double rms_back, max_back; /* back: G -> M; NaN in AP_APPROX_COARSE */
};

/* Points of the default reference (forward on M; the back pass draws as
 * many on each grid). Over 10 seeds the forward RMS spreads (max - min over
 * the mean) at most 0.5% at 32x32, 1.7% at 64x64 and 4.5% at 256x256 on the
 * shared meshes (standard deviation about a third of that), see
 * docs/approximation.md. The coarse set, a quarter, is for searches. */
#define AP_APPROX_SAMPLES        40000
#define AP_APPROX_COARSE_SAMPLES 10000
#define AP_APPROX_SEED           0x5eed

enum ap_approx_mode {
    AP_APPROX_FULL,  /* forward and back, the full sample sets */
    AP_APPROX_COARSE /* forward only, the coarse sample set: for searches */
};

struct ap_approx_ref;

/* Builds the reference of mesh m: a BVH of its faces and two stratified,
 * area-uniform sample sets on it (samples and coarse_samples points, both
 * >= 1, deterministic for a seed). The back pass draws `samples` points on
 * each grid. m is borrowed and must outlive the reference. On success *out
 * owns a new reference (ap_approx_ref_free); on failure (AP_ENOMEM,
 * AP_EINDEX, AP_ENONFINITE, AP_EZEROAREA for a mesh of no area, AP_EINVAL
 * for a bad count) *out is untouched and nothing leaks. */
enum ap_status ap_approx_ref_build(const struct ap_mesh *m, int samples, int coarse_samples,
                                   uint64_t seed, struct ap_approx_ref **out, struct ap_error *err);

void ap_approx_ref_free(struct ap_approx_ref *ref); /* NULL-safe */

/* The diagonal of the axis-aligned bounding box of n points (3n doubles). */
double ap_bbox_diagonal(const double *xyz, size_t n);

/* M's bounding-box diagonal, the unit of every figure. */
double ap_approx_ref_scale(const struct ap_approx_ref *ref);

/* Measures grid g (rows, cols >= 2, finite points; only g->points is read)
 * against ref. vertex_dist, if non-NULL, gets for each vertex of M its
 * distance to G, also relative to the diagonal (nv doubles). On failure
 * (AP_EINVAL, AP_ENOMEM) *out and vertex_dist are untouched. */
enum ap_status ap_approx_measure(const struct ap_approx_ref *ref, const struct ap_grid *g,
                                 enum ap_approx_mode mode, struct ap_approx *out,
                                 double *vertex_dist, struct ap_error *err);

#endif

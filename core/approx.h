/*
 * approx.h -- how well a remeshed grid approximates the original surface.
 *
 * forward  distance from the original surface M to the grid surface G
 * back     distance from G to M
 * Both as the RMS over the area (of M, resp. G) and the maximum over the
 * samples, divided by M's bounding-box diagonal (relative_to
 * "bbox_diagonal"). G is the grid's quads, each split along the diagonal
 * from sample (row j, col i) to (j+1, i+1). Every distance is the exact
 * distance to the nearest triangle of the other surface; the RMS is a
 * stratified, importance-weighted estimate over points drawn on M (and on G
 * without UV), deterministic for a seed.
 *
 * Built for a β sweep: the reference (M's BVH and areas) is built once and
 * every grid is measured against it.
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

/* Points a measurement draws on M for a grid of up to 32 samples a side;
 * a finer grid gets min(side/32, its triangles / M's faces) times as many,
 * at most 4 times (each point gives a forward and a back distance; more are
 * drawn where much of G lies on M, which costs next to nothing). Over 16
 * seeds the relative standard deviation of the RMS stays under 1% on the
 * shared and generated meshes at grids 16..256 (docs/approximation.md).
 * The coarse count, a quarter, is for searches: the same points of M for
 * every grid of a size, so their values compare on common points. */
#define AP_APPROX_SAMPLES        10240
#define AP_APPROX_COARSE_SAMPLES 2560
#define AP_APPROX_SEED           0x5eed

enum ap_approx_mode {
    AP_APPROX_FULL,  /* forward and back */
    AP_APPROX_COARSE /* forward only, coarse_samples points: for searches */
};

struct ap_approx_ref;

/* Builds the reference of mesh m: a BVH of its faces and their areas.
 * samples and coarse_samples (>= 1) are the points of a full and a coarse
 * measurement (as AP_APPROX_SAMPLES says); seed fixes them. m is borrowed and must outlive the
 * reference. On success *out owns a new reference (ap_approx_ref_free); on
 * failure (AP_ENOMEM, AP_EINDEX, AP_ENONFINITE, AP_EZEROAREA for a mesh of
 * no area, AP_EINVAL for a bad count) *out is untouched and nothing leaks. */
enum ap_status ap_approx_ref_build(const struct ap_mesh *m, int samples, int coarse_samples,
                                   uint64_t seed, struct ap_approx_ref **out, struct ap_error *err);

void ap_approx_ref_free(struct ap_approx_ref *ref); /* NULL-safe */

/* The diagonal of the axis-aligned bounding box of n points (3n doubles). */
double ap_bbox_diagonal(const double *xyz, size_t n);

/* M's bounding-box diagonal, the unit of every figure. */
double ap_approx_ref_scale(const struct ap_approx_ref *ref);

/* Measures grid g (rows, cols >= 2, finite points; g->points is read, and
 * g->face and g->bary when given) against ref. uv, if non-NULL, is M's UV
 * (2 nv doubles) under which g was sampled, as ap_parameterize() returns
 * them (ap_result.uv with ap_result.grid): then every point of M starts its
 * search from G's triangle over the same UV point and, if the map is one to
 * one, the back distances ride on the same points (much cheaper, same
 * figures). With NULL the figures are the same up to sampling, slower.
 * vertex_dist, if non-NULL, gets for each vertex of M its distance to G,
 * also relative to the diagonal (nv doubles). On failure (AP_EINVAL,
 * AP_ELIMIT, AP_ENOMEM) *out and vertex_dist are untouched. */
enum ap_status ap_approx_measure(const struct ap_approx_ref *ref, const struct ap_grid *g,
                                 const double *uv, enum ap_approx_mode mode, struct ap_approx *out,
                                 double *vertex_dist, struct ap_error *err);

#endif

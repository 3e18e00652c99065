/*
 * bvh.h -- a bounding-volume hierarchy of 3D triangles for exact
 * nearest-point queries.
 *
 * [E05] C. Ericson, "Real-Time Collision Detection" (2005), ch. 6: a binary
 *       tree of axis-aligned boxes, built top-down by median splits; the
 *       nearest triangle by a pruned, nearer-child-first descent.
 */
#ifndef AP_BVH_H
#define AP_BVH_H

#include "ap.h"

struct ap_bvh_node {
    double lo[3], hi[3];
    int first, count; /* leaf: slots first .. first+count-1; inner: count = 0 */
    int left, right;  /* children of an inner node */
};

struct ap_bvh {
    int ntri;
    double *corners; /* 9*ntri: the three corners of each slot */
    int *id;         /* ntri: the caller's triangle id in each slot */
    int nnodes;      /* node[0] is the root */
    struct ap_bvh_node *node;
};

/* Builds the hierarchy of the ntri >= 1 triangles whose corners are
 * corners[9t .. 9t+8] (copied; slot order is the tree's). On success *b owns
 * new arrays (ap_bvh_free); on AP_ENOMEM or AP_EINVAL (ntri < 1) *b is
 * untouched. */
enum ap_status ap_bvh_build(const double *corners, int ntri, struct ap_bvh *b,
                            struct ap_error *err);

/* The same without reordering: the triangles are already in a spatially
 * coherent order (slot s = triangle s), the list is halved at each level. */
enum ap_status ap_bvh_build_in_order(const double *corners, int ntri, struct ap_bvh *b,
                                     struct ap_error *err);

void ap_bvh_free(struct ap_bvh *b); /* NULL-safe, idempotent */

/* The slot of the triangle nearest to p, exactly; *d2 its squared distance
 * and q (may be NULL) the closest point. hint, a slot or -1, is tried first:
 * a good guess (the previous query's answer for coherent queries) prunes
 * most of the tree. Ties go to the slot met first. */
int ap_bvh_nearest(const struct ap_bvh *b, const double p[3], int hint, double *d2, double q[3]);

#endif

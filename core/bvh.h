/*
 * bvh.h -- a bounding-volume hierarchy of 3D triangles for exact
 * nearest-point queries.
 *
 * [E05] C. Ericson, "Real-Time Collision Detection" (2005), ch. 6: a binary
 *       tree of axis-aligned boxes; the nearest triangle by a pruned,
 *       nearer-child-first descent.
 * [K12] T. Karras, "Maximizing parallelism in the construction of BVHs,
 *       octrees, and k-d trees", HPG 2012: triangles sorted along a Morton
 *       (Z-order) curve, each node split where its codes' highest differing
 *       bit flips.
 */
#ifndef AP_BVH_H
#define AP_BVH_H

#include <stdint.h>

#include "ap.h"

/* 32 bytes: two nodes to a cache line, siblings side by side. The box is in
 * single precision rounded outward, so it contains the exact box and its
 * distance is a safe lower bound: the answers stay exact. */
struct ap_bvh_node {
    float lo[3], hi[3];
    int first; /* leaf: its first slot; inner: its left child, the right is first + 1 */
    int count; /* leaf: its slots (>= 1); inner: 0 */
};

/* The triangles are corner ids into a borrowed point array: nothing is
 * copied but the ids (in slot order). node[0] is the root. */
struct ap_bvh {
    int ntri, nnodes;
    const double *xyz;        /* borrowed: the points the corner ids refer to */
    int *tri;                 /* 3*ntri: the corners of each slot */
    int *id;                  /* ntri: the caller's triangle id in each slot */
    struct ap_bvh_node *node; /* 64-byte aligned, inside node_block */
    void *node_block;
    int *parent; /* per node; -1 at the root */
    int *leaf;   /* per slot: the leaf that holds it */
};

/* Builds the hierarchy of the ntri >= 1 triangles tri[3t .. 3t+2] (ids of
 * points xyz[3i ..], all valid and finite; xyz is borrowed and must outlive
 * the tree), sorted along the Morton curve of their centroids [K12]. On
 * success *b owns new arrays (ap_bvh_free); on AP_ENOMEM or AP_EINVAL (ntri
 * < 1) *b is untouched. */
enum ap_status ap_bvh_build(const double *xyz, const int *tri, int ntri, struct ap_bvh *b,
                            struct ap_error *err);

/* The same for triangles already in the order of their codes (code[s]
 * nondecreasing, e.g. a 2D Morton code of the grid cell each lies in):
 * slot s = triangle s; tri is adopted (on success *b owns it, on failure it
 * is freed); code is only read. */
enum ap_status ap_bvh_build_sorted(const double *xyz, int *tri, const uint32_t *code, int ntri,
                                   struct ap_bvh *b, struct ap_error *err);

void ap_bvh_free(struct ap_bvh *b); /* NULL-safe, idempotent */

/* Bits 0, 2, 4, ... of the result are the low 16 bits of x (Morton codes). */
uint32_t ap_morton_spread2(uint32_t x);

/* A candidate answer: a slot and its exact squared distance (slot -1 with
 * d2 = INFINITY for none). */
struct ap_bvh_hit {
    int slot;
    double d2;
};

/* The squared distance from p to the triangle in slot s, exactly. */
double ap_bvh_slot_d2(const struct ap_bvh *b, int s, const double p[3]);

/* Improves *hit to the slot nearest to p, exactly (ties: the candidate, then
 * the slot met first). A candidate near the answer (the triangle over the
 * same UV point) prunes almost the whole tree. */
void ap_bvh_nearest_from(const struct ap_bvh *b, const double p[3], struct ap_bvh_hit *hit);

/* The slot nearest to p, exactly, and *d2 its squared distance; hint, a slot
 * or -1, is tried first. */
int ap_bvh_nearest(const struct ap_bvh *b, const double p[3], int hint, double *d2);

#endif

/*
 * face_graph.h -- the dual graph a face-based field lives on: an orthonormal
 * frame per face, the interior edges with the two faces they join, a weight
 * per edge and the Levi-Civita transport of tangent vectors across it.
 *
 * [KCPS13] the discrete connection: a tangent vector crosses an edge keeping
 *          its angle to that edge (the two faces unfolded into one plane).
 */
#ifndef AP_FACE_GRAPH_H
#define AP_FACE_GRAPH_H

#include <complex.h>

#include "topology.h"

struct ap_face_graph {
    int nf, ne;          /* faces, interior edges */
    double *frame;       /* 6*nf: e1 (along the face's first edge), e2 = n × e1 */
    int *edge_face;      /* 2*ne: faces (a, b), a < b */
    int *face_edge;      /* 3*nf: interior edge id of face f's edge (tri[k], tri[k+1]), or -1 */
    double *weight;      /* ne: |e| / (|c_a - m_e| + |m_e - c_b|), centroids c, midpoint m */
    double complex *rot; /* ne: unit rotation taking a vector in b's frame to a's */
    double mean_weight;  /* over the interior edges (1 if there are none) */
    int *adj_start;      /* nf + 1: CSR of the interior edges around each face */
    int *adj_edge;
};

/* Builds g for a validated mesh m with topology t. On success *g owns its
 * arrays (ap_face_graph_free); on failure (only AP_ENOMEM) *g holds nothing. */
enum ap_status ap_face_graph_build(const struct ap_mesh *m, const struct ap_topology *t,
                                   struct ap_face_graph *g, struct ap_error *err);
/* The same, its per-face and per-edge work in chunks on ex (NULL: serial);
 * the graph does not depend on ex. */
struct ap_exec;
enum ap_status ap_face_graph_build_on(const struct ap_mesh *m, const struct ap_topology *t,
                                      const struct ap_exec *ex, struct ap_face_graph *g,
                                      struct ap_error *err);
void ap_face_graph_free(struct ap_face_graph *g); /* NULL-safe, idempotent */

/* The tangent part of v on face f as a complex number in f's frame. */
double complex ap_face_tangent(const struct ap_face_graph *g, int f, const double v[3]);
/* The 3D vector of the complex tangent coordinate c on face f. */
void ap_face_vector(const struct ap_face_graph *g, int f, double complex c, double out[3]);
/* The other face of edge e, seen from face f. */
static inline int ap_face_graph_other(const struct ap_face_graph *g, int e, int f)
{
    return g->edge_face[2 * e] == f ? g->edge_face[2 * e + 1] : g->edge_face[2 * e];
}
/* The unit rotation taking a vector in face `from`'s frame to face `to`'s,
 * across their shared edge e. */
static inline double complex ap_face_graph_rot(const struct ap_face_graph *g, int e, int to)
{
    return g->edge_face[2 * e] == to ? g->rot[e] : conj(g->rot[e]);
}

#endif

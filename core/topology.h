/*
 * topology.h -- mesh validation and the one-rings, boundary loop and interior
 * numbering every later stage reads.
 *
 * [N] "Orientation": the ring v_0..v_{n-1} of a vertex is ordered so that
 *     (v̄, v_k, v_{k+1}) is a rotation of a mesh face, the ring triangle t_k.
 * [N] "Boundary loop": boundary edges walked in face-orientation order
 *     (interior on the left), starting at the smallest-index boundary vertex.
 */
#ifndef AP_TOPOLOGY_H
#define AP_TOPOLOGY_H

#include "ap.h"

struct ap_topology {
    int nv, nf;
    /* CSR one-rings: the neighbours of vertex v are ring_vert[ring_start[v] ..
     * ring_start[v+1]-1]. Interior vertex: n neighbours, ring_face[j] is the
     * face (v̄, v_k, v_{k+1 mod n}) for j = ring_start[v] + k. Boundary vertex:
     * its fan from the boundary edge where the interior is on the left of
     * (v̄ -> v_0), n = faces + 1 neighbours, ring_face[j] the face (v̄, v_k,
     * v_{k+1}) for k < n-1 and -1 for the last entry. */
    int *ring_start;   /* nv + 1 */
    int *ring_vert;    /* ring_start[nv] */
    int *ring_face;    /* ring_start[nv] */
    bool *is_boundary; /* nv */
    int n_boundary;
    int *loop; /* n_boundary ids, counter-clockwise */
    int n_interior;
    int *interior_index;  /* nv: row of v in the linear system, or -1 */
    int *interior_vertex; /* n_interior: inverse of interior_index */
    double scale;         /* bounding-box diagonal of the mesh */
};

/* Checks, in this order: empty mesh, index range, non-finite coordinates,
 * repeated vertex in a face, zero-area face (twice-area <= 1e-14 * scale^2),
 * edge with more than two faces, inconsistent orientation, unreferenced
 * vertex, non-manifold vertex, connected components, closed surface, number
 * of boundary loops (with the Euler characteristic V - E + F in the detail).
 * On success *t owns new arrays (ap_topology_free); on failure err names the
 * first problem found and *t holds nothing. */
enum ap_status ap_topology_build(const struct ap_mesh *m, struct ap_topology *t,
                                 struct ap_error *err);

void ap_topology_free(struct ap_topology *t); /* NULL-safe, idempotent */

#endif

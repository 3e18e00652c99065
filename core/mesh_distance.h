/*
 * mesh_distance.h -- shortest distances along mesh edges from a set of
 * vertices (Dijkstra), an approximation of the geodesic distance.
 */
#ifndef AP_MESH_DISTANCE_H
#define AP_MESH_DISTANCE_H

#include "topology.h"

/* dist[v] = length of the shortest edge path from any vertex with
 * source[v] != 0 (0 on those), +inf where none is reachable. nv doubles. */
enum ap_status ap_mesh_distance(const struct ap_mesh *m, const struct ap_topology *t,
                                const unsigned char *source, double *dist, struct ap_error *err);

#endif

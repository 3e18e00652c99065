/*
 * field_index.h -- the singularities of a power field on the face graph
 * (internal; the public entry point is ap_field_singularities in field.h).
 */
#ifndef AP_FIELD_INDEX_H
#define AP_FIELD_INDEX_H

#include "face_graph.h"
#include "field.h"

/* z: unit 2-powers per face; has: faces with a direction (NULL: all). On
 * success *out owns its arrays. */
enum ap_status ap_field_index_compute(const struct ap_mesh *m, const struct ap_topology *t,
                                      const struct ap_face_graph *g, const double complex *z,
                                      const unsigned char *has, struct ap_field_singularities *out,
                                      struct ap_error *err);
/* The same on the executor ex (NULL: serial); the result does not depend on
 * ex. */
struct ap_exec;
enum ap_status ap_field_index_compute_on(const struct ap_mesh *m, const struct ap_topology *t,
                                         const struct ap_face_graph *g, const double complex *z,
                                         const unsigned char *has, const struct ap_exec *ex,
                                         struct ap_field_singularities *out, struct ap_error *err);

#endif

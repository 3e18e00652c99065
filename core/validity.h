/*
 * validity.h -- flipped, degenerate and ear faces of a UV map [N] "Validity".
 */
#ifndef AP_VALIDITY_H
#define AP_VALIDITY_H

#include "ap.h"

/* side_mask as written by ap_boundary_to_square(). Fills *v; v->ear_faces
 * is a new array the caller frees (NULL when there are no ears). */
enum ap_status ap_validity_check(const struct ap_mesh *m, const double *uv,
                                 const unsigned char *side_mask, struct ap_validity *v);

#endif

/*
 * boundary.c -- the boundary loop onto the unit square.
 *
 * [N] docs/conventions.md, "Corners" and "Boundary loop".
 * [F97] M. S. Floater (1997), §5: the boundary is mapped to a convex polygon
 *       by chord length.
 *
 * loop, nb      the boundary loop of topology.h (counter-clockwise), its size
 * q[i]          position of corner i in the loop, after rotating the loop so
 *               that corner 0 comes first: 0 = q[0] < q[1] < q[2] < q[3] < nb
 * s             3D arc length along the loop from corner 0 (chord lengths)
 * side i        corner i -> corner i+1: bottom, right, top, left; a vertex at
 *               arc length s on it sits at t = (s - s_i) / (s_{i+1} - s_i)
 *
 * Default corners: the loop vertices nearest to arc-length fractions 0, 1/4,
 * 1/2, 3/4 of the loop from loop[0], each searched strictly after the one
 * before and leaving room for the ones still to come (so four distinct
 * vertices in order); ties go to the earlier vertex.
 *
 * A bad explicit corner is named by its index 0..3 in err->element (a vertex
 * id may not exist); a loop of fewer than 4 vertices has element -1.
 */
#include "core/boundary.h"

#include <assert.h>
#include <math.h>
#include <string.h>

#include "core/vec3.h"

static double edge_length(const double *xyz, int a, int b)
{
    double d[3];
    sub3(xyz + 3 * b, xyz + 3 * a, d);
    return norm3(d);
}

/* Loop positions of the default corners. */
static void default_corners(const struct ap_mesh *m, const struct ap_topology *t, int q[4])
{
    int nb = t->n_boundary, i = 0;
    double total = 0.0, s = 0.0; /* s: arc length from loop[0] to loop[i] */

    for (int p = 0; p < nb; p++)
        total += edge_length(m->xyz, t->loop[p], t->loop[(p + 1) % nb]);
    q[0] = 0;
    for (int k = 1; k < 4; k++) {
        double target = total * k / 4.0, best;
        int hi = nb - (4 - k); /* leave one vertex for each corner still to come */
        for (; i < q[k - 1] + 1; i++)
            s += edge_length(m->xyz, t->loop[i], t->loop[i + 1]);
        q[k] = i;
        best = fabs(s - target);
        /* s grows along the loop, so |s - target| falls, then rises: stop at its minimum */
        while (i < hi) {
            double next = s + edge_length(m->xyz, t->loop[i], t->loop[i + 1]);
            if (!(fabs(next - target) < best))
                break;
            best = fabs(next - target);
            s = next;
            q[k] = ++i;
        }
    }
}

/* Loop positions of explicit corners, rotated so q[0] = 0, or an error. */
static enum ap_status explicit_corners(const struct ap_mesh *m, const struct ap_topology *t,
                                       const int *corners, int q[4], struct ap_error *err)
{
    int nb = t->n_boundary, pos[4] = {-1, -1, -1, -1};

    for (int i = 0; i < 4; i++) {
        int c = corners[i];
        if (c < 0 || c >= m->nv)
            return ap_error_set(err, AP_ECORNERS, i,
                                "corner %d is vertex %d but the mesh has %d vertices (ids are "
                                "0-based)",
                                i, c, m->nv);
        if (!t->is_boundary[c])
            return ap_error_set(err, AP_ECORNERS, i,
                                "corner %d (vertex %d) is not a boundary vertex", i, c);
        for (int j = 0; j < i; j++)
            if (corners[j] == c)
                return ap_error_set(err, AP_ECORNERS, i,
                                    "corner %d (vertex %d) repeats corner %d; the four corners "
                                    "must be distinct",
                                    i, c, j);
    }
    for (int p = 0; p < nb; p++)
        for (int i = 0; i < 4; i++)
            if (t->loop[p] == corners[i])
                pos[i] = p;
    for (int i = 0; i < 4; i++)
        q[i] = (pos[i] - pos[0] + nb) % nb;
    for (int i = 2; i < 4; i++)
        if (q[i] < q[i - 1])
            return ap_error_set(
                err, AP_ECORNERS, i,
                "corner %d (vertex %d) comes before corner %d (vertex %d) along the "
                "boundary loop from corner 0 (vertex %d); corners must follow the "
                "loop's counter-clockwise order",
                i, corners[i], i - 1, corners[i - 1], corners[0]);
    return AP_OK;
}

enum ap_status ap_boundary_to_square(const struct ap_mesh *m, const struct ap_topology *t,
                                     const int *corners, double *uv, unsigned char *side_mask,
                                     int corners_used[4], struct ap_error *err)
{
    /* corner i -> (cu[i], cv[i]); side i runs from corner i to corner i+1 */
    static const double cu[5] = {0, 1, 1, 0, 0}, cv[5] = {0, 0, 1, 1, 0};
    static const unsigned char side_bit[4] = {AP_SIDE_BOTTOM, AP_SIDE_RIGHT, AP_SIDE_TOP,
                                              AP_SIDE_LEFT};
    int nb, q[5], base;
    enum ap_status st;

    assert(m && t && t->loop && uv && side_mask);
    nb = t->n_boundary;
    if (nb < 4)
        return ap_error_set(err, AP_ECORNERS, -1,
                            "the boundary loop has %d vertices; the square needs 4 distinct "
                            "corners",
                            nb);
    if (corners) {
        st = explicit_corners(m, t, corners, q, err);
        if (st != AP_OK)
            return st;
        for (base = 0; t->loop[base] != corners[0]; base++)
            ;
    } else {
        default_corners(m, t, q);
        base = 0;
    }
    q[4] = nb;
    for (int i = 0; i < 4; i++)
        assert(q[i] < q[i + 1]); /* four distinct corners in loop order */

    memset(side_mask, 0, (size_t)t->nv);
    for (int i = 0; i < 4; i++) {
        double len = 0.0, s = 0.0;
        for (int p = q[i]; p < q[i + 1]; p++)
            len += edge_length(m->xyz, t->loop[(base + p) % nb], t->loop[(base + p + 1) % nb]);
        for (int p = q[i]; p < q[i + 1]; p++) {
            int v = t->loop[(base + p) % nb];
            if (p == q[i]) {
                uv[2 * v] = cu[i];
                uv[2 * v + 1] = cv[i];
                side_mask[v] |= side_bit[i] | side_bit[(i + 3) % 4];
            } else {
                /* s and len summed in the same order, so 0 < tt <= 1 and monotone */
                double tt = s / len;
                /* the fixed coordinate is copied from the corners: exactly 0 or 1 */
                uv[2 * v] = cu[i] == cu[i + 1] ? cu[i] : cu[i] + (cu[i + 1] - cu[i]) * tt;
                uv[2 * v + 1] = cv[i] == cv[i + 1] ? cv[i] : cv[i] + (cv[i + 1] - cv[i]) * tt;
                side_mask[v] |= side_bit[i];
            }
            s += edge_length(m->xyz, t->loop[(base + p) % nb], t->loop[(base + p + 1) % nb]);
        }
    }
    if (corners_used)
        for (int i = 0; i < 4; i++)
            corners_used[i] = t->loop[(base + q[i]) % nb];
    return AP_OK;
}

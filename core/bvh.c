/*
 * bvh.c -- a bounding-volume hierarchy of triangles and its exact
 * nearest-point query.
 *
 * Build: median splits of the centroids along the longest axis of their box
 * ([E05] §6.2.1, "object median"), so the tree is balanced, its depth is
 * log2(ntri / LEAF), and the build is deterministic. A caller whose
 * triangles are already in a space-filling order (the grid) skips it.
 * [E05] C. Ericson, "Real-Time Collision Detection" (2005), §6.3 and §5.1.3:
 *       nearest-primitive descent, nearer child first, pruned by the squared
 *       distance to each node's box.
 *
 * Written here rather than taken from a library: Debian's candidates are C++
 * (CGAL's AABB tree) or a ray tracer with its own threads (Embree), and the
 * core is single-threaded C11.
 */
#include "core/bvh.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "core/point_triangle.h"

#define LEAF      4
#define STACK_MAX 128 /* depth is log2(ntri): 2^31 triangles need 31 levels */

/* Node for slots [first, first+count), children built first; returns its id. */
static int build_node(struct ap_bvh *b, int first, int count)
{
    int me = b->nnodes++;
    struct ap_bvh_node *n = &b->node[me];
    if (count <= LEAF) {
        n->first = first;
        n->count = count;
        n->left = n->right = -1;
        for (int c = 0; c < 3; c++) {
            n->lo[c] = INFINITY;
            n->hi[c] = -INFINITY;
        }
        for (size_t i = 9 * (size_t)first; i < 9 * (size_t)(first + count); i++) {
            n->lo[i % 3] = fmin(n->lo[i % 3], b->corners[i]);
            n->hi[i % 3] = fmax(n->hi[i % 3], b->corners[i]);
        }
        return me;
    }
    int half = count / 2;
    int l = build_node(b, first, half);
    int r = build_node(b, first + half, count - half);
    n = &b->node[me]; /* (the array does not move: it was sized up front) */
    n->first = first;
    n->count = 0;
    n->left = l;
    n->right = r;
    for (int c = 0; c < 3; c++) {
        n->lo[c] = fmin(b->node[l].lo[c], b->node[r].lo[c]);
        n->hi[c] = fmax(b->node[l].hi[c], b->node[r].hi[c]);
    }
    return me;
}

struct item {
    double c[3]; /* centroid */
    int id;
};

static void swap_items(struct item *a, struct item *b)
{
    struct item t = *a;
    *a = *b;
    *b = t;
}

/* Reorders it[0..n) so that it[k] has the k-th smallest centroid along axis
 * and no item before it is larger, none after smaller (Hoare's select). */
static void select_kth(struct item *it, int n, int k, int axis)
{
    int lo = 0, hi = n - 1;
    while (lo < hi) {
        double pivot = it[(lo + hi) / 2].c[axis];
        int i = lo, j = hi;
        while (i <= j) {
            while (it[i].c[axis] < pivot)
                i++;
            while (it[j].c[axis] > pivot)
                j--;
            if (i <= j)
                swap_items(&it[i++], &it[j--]);
        }
        if (k <= j)
            hi = j;
        else if (k >= i)
            lo = i;
        else
            return;
    }
}

/* Median split along the longest axis of the centroids' box, recursively:
 * tighter boxes than a Morton split, so fewer nodes overlap a query ball. */
static void median_order(struct item *it, int n)
{
    if (n <= LEAF)
        return;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int i = 0; i < n; i++)
        for (int c = 0; c < 3; c++) {
            lo[c] = fmin(lo[c], it[i].c[c]);
            hi[c] = fmax(hi[c], it[i].c[c]);
        }
    int axis = 0;
    for (int c = 1; c < 3; c++)
        if (hi[c] - lo[c] > hi[axis] - lo[axis])
            axis = c;
    int half = n / 2; /* the same split build_node makes */
    select_kth(it, n, half, axis);
    median_order(it, half);
    median_order(it + half, n - half);
}

/* sort: order the triangles by median splits; otherwise take them as given. */
static enum ap_status build(const double *corners, int ntri, bool sort, struct ap_bvh *b,
                            struct ap_error *err)
{
    if (ntri < 1)
        return ap_error_set(err, AP_EINVAL, -1, "a BVH needs at least one triangle, got %d", ntri);
    struct ap_bvh t = {0};
    struct item *it = sort ? malloc((size_t)ntri * sizeof *it) : NULL;
    t.corners = malloc(9 * (size_t)ntri * sizeof *t.corners);
    t.id = malloc((size_t)ntri * sizeof *t.id);
    t.node = malloc(2 * (size_t)ntri * sizeof *t.node); /* leaves <= ntri */
    if ((sort && !it) || !t.corners || !t.id || !t.node) {
        free(it);
        ap_bvh_free(&t);
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory for a BVH of %d triangles", ntri);
    }
    for (int s = 0; s < ntri; s++)
        t.id[s] = s;
    if (sort) {
        for (int s = 0; s < ntri; s++) {
            const double *p = corners + 9 * (size_t)s;
            for (int c = 0; c < 3; c++)
                it[s].c[c] = (p[c] + p[3 + c] + p[6 + c]) / 3.0;
            it[s].id = s;
        }
        median_order(it, ntri);
        for (int s = 0; s < ntri; s++)
            t.id[s] = it[s].id;
        free(it);
    }
    for (int s = 0; s < ntri; s++)
        memcpy(t.corners + 9 * (size_t)s, corners + 9 * (size_t)t.id[s], 9 * sizeof(double));
    t.ntri = ntri;
    build_node(&t, 0, ntri);
    *b = t;
    return AP_OK;
}

enum ap_status ap_bvh_build(const double *corners, int ntri, struct ap_bvh *b, struct ap_error *err)
{
    return build(corners, ntri, true, b, err);
}

enum ap_status ap_bvh_build_in_order(const double *corners, int ntri, struct ap_bvh *b,
                                     struct ap_error *err)
{
    return build(corners, ntri, false, b, err);
}

void ap_bvh_free(struct ap_bvh *b)
{
    if (!b)
        return;
    free(b->corners);
    free(b->id);
    free(b->node);
    memset(b, 0, sizeof *b);
}

static double box_d2(const struct ap_bvh_node *n, const double *p)
{
    double d2 = 0.0;
    for (int c = 0; c < 3; c++) {
        double d = p[c] < n->lo[c] ? n->lo[c] - p[c] : p[c] > n->hi[c] ? p[c] - n->hi[c] : 0.0;
        d2 += d * d;
    }
    return d2;
}

static double slot_d2(const struct ap_bvh *b, int s, const double *p, double bound, double *q)
{
    const double *c = b->corners + 9 * (size_t)s;
    return ap_point_triangle_d2_below(p, c, c + 3, c + 6, bound, q);
}

int ap_bvh_nearest(const struct ap_bvh *b, const double p[3], int hint, double *d2, double q[3])
{
    double best = INFINITY, tq[3];
    int best_slot = -1;
    if (hint >= 0 && hint < b->ntri) {
        best = slot_d2(b, hint, p, INFINITY, q);
        best_slot = hint;
    }
    int stack[STACK_MAX], top = 0;
    double stack_d2[STACK_MAX];
    stack[top] = 0;
    stack_d2[top++] = box_d2(&b->node[0], p);
    while (top > 0) {
        top--;
        if (stack_d2[top] >= best)
            continue;
        const struct ap_bvh_node *n = &b->node[stack[top]];
        if (n->count > 0) {
            for (int s = n->first; s < n->first + n->count; s++) {
                if (s == hint)
                    continue;
                double e = slot_d2(b, s, p, best, tq);
                if (e < best) {
                    best = e;
                    best_slot = s;
                    if (q)
                        memcpy(q, tq, sizeof tq);
                }
            }
            continue;
        }
        int a = n->left, c = n->right;
        double da = box_d2(&b->node[a], p), dc = box_d2(&b->node[c], p);
        if (da < dc) { /* push the farther first: the nearer is popped next */
            int ti = a;
            double td = da;
            a = c;
            da = dc;
            c = ti;
            dc = td;
        }
        if (da < best) {
            stack[top] = a;
            stack_d2[top++] = da;
        }
        if (dc < best) {
            stack[top] = c;
            stack_d2[top++] = dc;
        }
    }
    *d2 = best;
    return best_slot;
}

/*
 * bvh.c -- a bounding-volume hierarchy of triangles and its exact
 * nearest-point query.
 *
 * [K12] T. Karras, "Maximizing parallelism in the construction of BVHs,
 *       octrees, and k-d trees", HPG 2012, §3: Morton codes of the
 *       centroids (10 bits per axis over their box), sorted; a node splits
 *       where the highest bit that differs among its codes flips.
 * [E05] C. Ericson, "Real-Time Collision Detection" (2005), §6.3 and §5.1.3:
 *       nearest-primitive descent, nearer child first, pruned by the squared
 *       distance to each node's box.
 *
 * Build: linear. Morton codes, an LSD radix sort (stable: ties keep the
 * input order, so the build is deterministic), then the splits of [K12],
 * which follow the octree (the grid's quadtree for 2D codes), so every node
 * is a compact piece of space. The median splits this replaced had about
 * as tight boxes but cost O(n log n) with a large constant. Nodes are laid
 * out depth first, each pair of siblings in one 64-byte line (float boxes):
 * a query that climbs from a leaf reads about one line per level.
 *
 * Query from a candidate (ap_bvh_nearest_from): start at the candidate's
 * leaf and climb to the root; at each level only the sibling's box is
 * tested, and it is searched only if it is nearer than the best so far.
 * That visits every triangle that could be nearer, so the answer is exact,
 * and with a good candidate most siblings are pruned at once.
 *
 * Written here rather than taken from a library: Debian's candidates are C++
 * (CGAL's AABB tree) or a ray tracer with its own threads (Embree), and the
 * core is single-threaded C11.
 */
#include "core/bvh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/point_triangle.h"

#define LEAF        4
#define STACK_MAX   128 /* deeper than any tree: codes have 32 bits, leaves <= LEAF */
#define MORTON_BITS 10  /* per axis, 3D */
#define RADIX_BITS  10  /* per pass: three passes of 1024 buckets */

static const double *corner(const struct ap_bvh *b, int s, int k)
{
    return b->xyz + 3 * (size_t)b->tri[3 * (size_t)s + k];
}

/* x in single precision, rounded down (up): a step of |f| 2^-23 + the
 * smallest normal is at least one unit in the last place, and cheaper than
 * nextafterf(), a libm call. */
static float round_down(double x)
{
    float f = (float)x;
    return (double)f > x ? f - (f < 0 ? -f : f) * 0x1p-23f - 0x1p-126f : f;
}

static float round_up(double x)
{
    float f = (float)x;
    return (double)f < x ? f + (f < 0 ? -f : f) * 0x1p-23f + 0x1p-126f : f;
}

/* Node `me` as the leaf of slots [first, first+count). */
static void make_leaf(struct ap_bvh *b, int me, int first, int count)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int s = first; s < first + count; s++) {
        b->leaf[s] = me;
        for (int k = 0; k < 3; k++) {
            const double *p = corner(b, s, k);
            for (int c = 0; c < 3; c++) {
                lo[c] = p[c] < lo[c] ? p[c] : lo[c];
                hi[c] = p[c] > hi[c] ? p[c] : hi[c];
            }
        }
    }
    struct ap_bvh_node *n = &b->node[me];
    for (int c = 0; c < 3; c++) {
        n->lo[c] = round_down(lo[c]);
        n->hi[c] = round_up(hi[c]);
    }
    n->first = first;
    n->count = count;
}

/* Where [first, first+count) of the sorted codes splits: after the last
 * code that has the range's highest differing bit clear [K12 §3]; the
 * middle when every code is the same. */
static int split_at(const uint32_t *code, int first, int count)
{
    uint32_t a = code[first], bit = a ^ code[first + count - 1];
    if (bit == 0)
        return first + count / 2;
    while (bit & (bit - 1)) /* keep the highest set bit */
        bit &= bit - 1;
    int lo = first, hi = first + count - 1; /* code[lo] has the bit clear, code[hi] set */
    while (hi - lo > 1) {
        int mid = lo + (hi - lo) / 2;
        if (code[mid] & bit)
            hi = mid;
        else
            lo = mid;
    }
    return hi;
}

/* Node `me` for slots [first, first+count): its children are the next
 * free pair, then each child's subtree. */
static void build_node(struct ap_bvh *b, const uint32_t *code, int me, int first, int count)
{
    if (count <= LEAF) {
        make_leaf(b, me, first, count);
        return;
    }
    int k = split_at(code, first, count), c = b->nnodes; /* even: the pair fills a cache line */
    b->nnodes += 2;
    b->parent[c] = b->parent[c + 1] = me;
    build_node(b, code, c, first, k - first);
    build_node(b, code, c + 1, k, first + count - k);
    struct ap_bvh_node *n = &b->node[me];
    const struct ap_bvh_node *l = &b->node[c], *r = &b->node[c + 1];
    for (int d = 0; d < 3; d++) {
        n->lo[d] = l->lo[d] < r->lo[d] ? l->lo[d] : r->lo[d];
        n->hi[d] = l->hi[d] > r->hi[d] ? l->hi[d] : r->hi[d];
    }
    n->first = c;
    n->count = 0;
}

uint32_t ap_morton_spread2(uint32_t x)
{
    x &= 0xffff;
    x = (x | (x << 8)) & 0x00ff00ff;
    x = (x | (x << 4)) & 0x0f0f0f0f;
    x = (x | (x << 2)) & 0x33333333;
    x = (x | (x << 1)) & 0x55555555;
    return x;
}

/* The low 10 bits of x spread to every third bit. */
static uint32_t spread3(uint32_t x)
{
    x &= 0x3ff;
    x = (x | (x << 16)) & 0x030000ff;
    x = (x | (x << 8)) & 0x0300f00f;
    x = (x | (x << 4)) & 0x030c30c3;
    x = (x | (x << 2)) & 0x09249249;
    return x;
}

/* Morton code of every centroid, quantized over the centroids' box. */
static void morton_codes(const double *xyz, const int *tri, int ntri, uint32_t *code)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int pass = 0; pass < 2; pass++) {
        double scale[3];
        for (int c = 0; c < 3; c++)
            scale[c] = hi[c] > lo[c] ? ((1 << MORTON_BITS) - 1) / (hi[c] - lo[c]) : 0.0;
        for (int t = 0; t < ntri; t++) {
            const double *a = xyz + 3 * (size_t)tri[3 * (size_t)t],
                         *p = xyz + 3 * (size_t)tri[3 * (size_t)t + 1],
                         *q = xyz + 3 * (size_t)tri[3 * (size_t)t + 2];
            uint32_t m = 0;
            for (int c = 0; c < 3; c++) {
                double x = (a[c] + p[c] + q[c]) * (1.0 / 3.0);
                if (pass == 0) {
                    lo[c] = x < lo[c] ? x : lo[c];
                    hi[c] = x > hi[c] ? x : hi[c];
                } else {
                    m |= spread3((uint32_t)((x - lo[c]) * scale[c] + 0.5)) << c;
                }
            }
            if (pass == 1)
                code[t] = m;
        }
    }
}

/* ids 0..n-1 in the (stable) order of their codes, and the codes sorted:
 * LSD radix sort. */
static void radix_order(uint32_t *code, int n, int *id, uint32_t *code_tmp, int *id_tmp)
{
    enum { NB = 1 << RADIX_BITS };
    int count[NB];
    for (int i = 0; i < n; i++)
        id[i] = i;
    for (int shift = 0; shift < 3 * MORTON_BITS; shift += RADIX_BITS) {
        memset(count, 0, sizeof count);
        for (int i = 0; i < n; i++)
            count[(code[i] >> shift) & (NB - 1)]++;
        for (int k = 0, sum = 0; k < NB; k++) {
            int c = count[k];
            count[k] = sum;
            sum += c;
        }
        for (int i = 0; i < n; i++) {
            int k = count[(code[i] >> shift) & (NB - 1)]++;
            code_tmp[k] = code[i];
            id_tmp[k] = id[i];
        }
        memcpy(code, code_tmp, (size_t)n * sizeof *code);
        memcpy(id, id_tmp, (size_t)n * sizeof *id);
    }
}

/* The tree over t's slots (t->tri and t->id filled, codes sorted). */
static enum ap_status grow(struct ap_bvh *t, const uint32_t *code, struct ap_bvh *b,
                           struct ap_error *err)
{
    /* root, a gap, pairs: 2 leaves <= 2 ntri nodes; 64 bytes more to align them */
    t->node_block = malloc(2 * (size_t)t->ntri * sizeof *t->node + 64);
    t->parent = malloc(2 * (size_t)t->ntri * sizeof *t->parent);
    t->leaf = malloc((size_t)t->ntri * sizeof *t->leaf);
    if (!t->node_block || !t->parent || !t->leaf) {
        int n = t->ntri;
        ap_bvh_free(t);
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory for a BVH of %d triangles", n);
    }
    t->node = (struct ap_bvh_node *)((char *)t->node_block + 64 - (uintptr_t)t->node_block % 64);
    t->nnodes = 2; /* node 1 is unused: pairs sit at (even, odd) */
    t->parent[0] = t->parent[1] = -1;
    build_node(t, code, 0, 0, t->ntri);
    *b = *t;
    return AP_OK;
}

enum ap_status ap_bvh_build(const double *xyz, const int *tri, int ntri, struct ap_bvh *b,
                            struct ap_error *err)
{
    if (ntri < 1)
        return ap_error_set(err, AP_EINVAL, -1, "a BVH needs at least one triangle, got %d", ntri);
    struct ap_bvh t = {.ntri = ntri, .xyz = xyz};
    uint32_t *code = malloc(2 * (size_t)ntri * sizeof *code);
    int *tmp = malloc((size_t)ntri * sizeof *tmp);
    t.tri = malloc(3 * (size_t)ntri * sizeof *t.tri);
    t.id = malloc((size_t)ntri * sizeof *t.id);
    enum ap_status st = AP_ENOMEM;
    if (!code || !tmp || !t.tri || !t.id) {
        ap_bvh_free(&t);
        st = ap_error_set(err, AP_ENOMEM, -1, "out of memory for a BVH of %d triangles", ntri);
        goto free_code;
    }
    morton_codes(xyz, tri, ntri, code);
    radix_order(code, ntri, t.id, code + ntri, tmp);
    for (int s = 0; s < ntri; s++)
        memcpy(t.tri + 3 * (size_t)s, tri + 3 * (size_t)t.id[s], 3 * sizeof *tri);
    st = grow(&t, code, b, err);
free_code:
    free(code);
    free(tmp);
    return st;
}

enum ap_status ap_bvh_build_sorted(const double *xyz, int *tri, const uint32_t *code, int ntri,
                                   struct ap_bvh *b, struct ap_error *err)
{
    if (ntri < 1) {
        free(tri);
        return ap_error_set(err, AP_EINVAL, -1, "a BVH needs at least one triangle, got %d", ntri);
    }
    struct ap_bvh t = {.ntri = ntri, .xyz = xyz, .tri = tri};
    t.id = malloc((size_t)ntri * sizeof *t.id);
    if (!t.id) {
        ap_bvh_free(&t);
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory for a BVH of %d triangles", ntri);
    }
    for (int s = 0; s < ntri; s++)
        t.id[s] = s;
    return grow(&t, code, b, err);
}

void ap_bvh_free(struct ap_bvh *b)
{
    if (!b)
        return;
    free(b->tri);
    free(b->id);
    free(b->node_block);
    free(b->parent);
    free(b->leaf);
    memset(b, 0, sizeof *b);
}

/* p[c] clamped into [lo, hi], minus p[c]: written as two selects, which the
 * compiler emits as minsd/maxsd. Branches here mispredict half the time in
 * a descent, and fmax() is a libm call without -ffinite-math-only. */
static inline double gap(double p, double lo, double hi)
{
    double c = p < lo ? lo : p;
    c = c > hi ? hi : c;
    return c - p;
}

static inline double box_d2(const struct ap_bvh_node *n, const double *p)
{
    double x = gap(p[0], n->lo[0], n->hi[0]), y = gap(p[1], n->lo[1], n->hi[1]),
           z = gap(p[2], n->lo[2], n->hi[2]);
    return x * x + y * y + z * z;
}

/* One axis of tri_box_d2. */
static inline double axis_gap(double a, double b, double c, double p)
{
    double lo = a < b ? a : b, hi = a < b ? b : a;
    lo = c < lo ? c : lo;
    hi = c > hi ? c : hi;
    return gap(p, lo, hi);
}

/* The squared distance from p to the box of triangle (a, b, c): a cheap
 * lower bound that rejects most of a leaf's triangles. */
static inline double tri_box_d2(const double *a, const double *b, const double *c, const double *p)
{
    double x = axis_gap(a[0], b[0], c[0], p[0]), y = axis_gap(a[1], b[1], c[1], p[1]),
           z = axis_gap(a[2], b[2], c[2], p[2]);
    return x * x + y * y + z * z;
}

double ap_bvh_slot_d2(const struct ap_bvh *b, int s, const double p[3])
{
    return ap_point_triangle_d2(p, corner(b, s, 0), corner(b, s, 1), corner(b, s, 2), NULL);
}

/* The running answer of a query. */
struct query {
    const struct ap_bvh *b;
    const double *p;
    int skip; /* the candidate's slot, already measured */
    int slot;
    double best;
};

static void scan_leaf(struct query *q, const struct ap_bvh_node *n)
{
    for (int s = n->first; s < n->first + n->count; s++) {
        if (s == q->skip)
            continue;
        const double *t0 = corner(q->b, s, 0), *t1 = corner(q->b, s, 1), *t2 = corner(q->b, s, 2);
        if (tri_box_d2(t0, t1, t2, q->p) >= q->best)
            continue;
        double e = ap_point_triangle_d2_below(q->p, t0, t1, t2, q->best, NULL);
        if (e < q->best) {
            q->best = e;
            q->slot = s;
        }
    }
}

/* The subtree of node `start` (its box nearer than q->best): a pruned
 * descent, nearer child first [E05 §6.3]. */
static void descend(struct query *q, int start)
{
    const struct ap_bvh_node *node = q->b->node;
    int stack[STACK_MAX], top = 0;
    double stack_d2[STACK_MAX];
    stack[top] = start;
    stack_d2[top++] = 0.0;
    while (top > 0) {
        top--;
        if (stack_d2[top] >= q->best)
            continue;
        const struct ap_bvh_node *n = &node[stack[top]];
        if (n->count > 0) {
            scan_leaf(q, n);
            continue;
        }
        int a = n->first, c = a + 1;
        double da = box_d2(&node[a], q->p), dc = box_d2(&node[c], q->p);
        if (da < dc) { /* push the farther first: the nearer is popped next */
            int ti = a;
            double td = da;
            a = c;
            da = dc;
            c = ti;
            dc = td;
        }
        if (da < q->best) {
            stack[top] = a;
            stack_d2[top++] = da;
        }
        if (dc < q->best) {
            stack[top] = c;
            stack_d2[top++] = dc;
        }
    }
}

void ap_bvh_nearest_from(const struct ap_bvh *b, const double p[3], struct ap_bvh_hit *hit)
{
    struct query q = {b, p, hit->slot, hit->slot, hit->d2};
    if (hit->slot < 0) {
        if (box_d2(&b->node[0], p) < q.best)
            descend(&q, 0);
    } else {
        int node = b->leaf[hit->slot];
        scan_leaf(&q, &b->node[node]);
        while (node != 0 && q.best > 0.0) {
            if (box_d2(&b->node[node ^ 1], p) < q.best) /* the sibling */
                descend(&q, node ^ 1);
            node = b->parent[node];
        }
    }
    hit->slot = q.slot;
    hit->d2 = q.best;
}

int ap_bvh_nearest(const struct ap_bvh *b, const double p[3], int hint, double *d2)
{
    struct ap_bvh_hit h = {-1, INFINITY};
    if (hint >= 0 && hint < b->ntri)
        h = (struct ap_bvh_hit){hint, ap_bvh_slot_d2(b, hint, p)};
    ap_bvh_nearest_from(b, p, &h);
    *d2 = h.d2;
    return h.slot;
}

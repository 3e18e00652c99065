/*
 * topology.c -- validation of a triangle patch, then the one-rings, boundary
 * loop and interior numbering every later stage reads.
 *
 * [N] docs/conventions.md, "Orientation" and "Boundary loop".
 * [G] I. Guskov, "An anisotropic mesh parameterization scheme", §2.1: the
 *     one-ring v_0..v_{n-1} of a vertex v̄ and its ring triangles t_k.
 *
 * v̄            the vertex whose ring is built (v below)
 * v_k, t_k      ring_vert[ring_start[v] + k], ring_face[ring_start[v] + k]
 * corner c      c = 3f + j names vertex tri[c] of face f. Seen from v = tri[c]
 *               the face is the "link edge" a -> b with a = tri[next(c)],
 *               b = tri[prev(c)]: (v, a, b) is a rotation of the face, so in
 *               v's ring a = v_k, b = v_{k+1}, and t_{k+1} is the face whose
 *               link edge starts at b.
 * fan(v)        the corners at v, in increasing face order (a counting sort)
 *
 * Everything is built with counting sorts into CSR arrays and two scratch
 * arrays of nv ints indexed by neighbour id (slot_a[x] = k + 1 when entry k
 * of fan(v) has a = x, slot_b likewise for b; cleared after each vertex), so
 * the work is O(V + F) with no hashing. An edge v-x touches only faces of
 * fan(v), so two entries with the same a (or b) are the only way an edge can
 * carry more than two faces or be traversed twice the same way; only then are
 * fan(v)'s neighbours sorted and counted. The fan corners are stored in the
 * buffer that becomes ring_face, shifted up by nv; each vertex's ring, once
 * its fan is copied out, overwrites only its own corners. One pass over the
 * fans finds the edge, orientation and bow-tie faults and writes the rings.
 *
 * The checks run in the order topology.h lists. Elements: the lowest face
 * or vertex at fault; for an edge with too many faces, the lowest such edge
 * (smaller endpoint first) and its third face in id order (the first one too
 * many); for two faces traversing an edge the same way, the later face; for
 * components, the lowest vertex not connected to vertex 0; for extra
 * boundary loops, the lowest vertex on a loop other than the one through the
 * lowest boundary vertex; -1 for a closed surface or a one-loop patch with
 * handles (reported as AP_EGENUS: V-E+F = 1 - 2g != 1, not a disk).
 */
#include "core/topology.h"

#include <assert.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/vec3.h"

#define ZERO_AREA_REL 1e-14 /* twice-area <= 1e-14 * scale^2 is zero [topology.h] */
#define LIST_MAX      8     /* ids listed in one detail line */

/* "1", "1 and 2", "1, 2 and 3" for n ids, or "1, 2, ..." when total > n. */
static void list_ids(char *buf, size_t size, const int *ids, int n, int total)
{
    size_t len = 0;
    buf[0] = '\0';
    for (int i = 0; i < n && len < size; i++) {
        const char *sep = i == 0 ? "" : (i == n - 1 && total == n) ? " and " : ", ";
        int w = snprintf(buf + len, size - len, "%s%d", sep, ids[i]);
        if (w < 0)
            return;
        len += (size_t)w;
    }
    if (total > n && len < size)
        snprintf(buf + len, size - len, ", ...");
}

static long euler(int nv, int nf, int nb)
{
    long h = 3L * nf;
    return (long)nv - (h + nb) / 2 + nf; /* E = interior half-edges / 2 + boundary edges */
}

/* Checks that need no allocation: empty, index range, finite coordinates,
 * repeated vertex, zero area. Sets *scale. */
static enum ap_status check_faces(const struct ap_mesh *m, double *scale, struct ap_error *err)
{
    const double *x = m->xyz;
    const int *tri = m->tri;
    static const char axis[3] = {'x', 'y', 'z'};
    int repeated = -1;

    if (m->nv <= 0 || m->nf <= 0)
        return ap_error_set(err, AP_EEMPTY, -1,
                            "the mesh has %d vertices and %d faces; it needs both", m->nv, m->nf);
    if (!x || !tri)
        return ap_error_set(err, AP_EINVAL, -1, "the mesh has no %s array",
                            !x ? "coordinate" : "face");
    if (m->nf > (INT_MAX - m->nv) / 3)
        return ap_error_set(err, AP_ELIMIT, -1,
                            "the mesh has %d faces and %d vertices; 3F + V must fit in an int",
                            m->nf, m->nv);
    for (int f = 0; f < m->nf; f++) {
        int a = tri[3 * f], b = tri[3 * f + 1], c = tri[3 * f + 2];
        for (int j = 0; j < 3; j++) {
            int v = tri[3 * f + j];
            if (v < 0 || v >= m->nv)
                return ap_error_set(err, AP_EINDEX, f,
                                    "face %d refers to vertex %d but the mesh has %d vertices "
                                    "(ids are 0-based)",
                                    f, v, m->nv);
        }
        if (repeated < 0 && (a == b || b == c || a == c))
            repeated = f; /* reported after the coordinates are checked */
    }
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int v = 0; v < m->nv; v++) {
        for (int i = 0; i < 3; i++) {
            double c = x[3 * v + i];
            if (!isfinite(c))
                return ap_error_set(err, AP_ENONFINITE, v, "vertex %d has coordinate %c = %g", v,
                                    axis[i], c);
            lo[i] = c < lo[i] ? c : lo[i];
            hi[i] = c > hi[i] ? c : hi[i];
        }
    }
    if (repeated >= 0) {
        const int *r = tri + 3 * repeated;
        return ap_error_set(err, AP_EREPEATED, repeated,
                            "face %d (%d, %d, %d) uses vertex %d twice", repeated, r[0], r[1], r[2],
                            r[0] == r[1] || r[0] == r[2] ? r[0] : r[1]);
    }
    double diag[3];
    sub3(hi, lo, diag);
    double s = norm3(diag);
    double tol = ZERO_AREA_REL * s * s;
    for (int f = 0; f < m->nf; f++) {
        const double *p = x + 3 * tri[3 * f], *q = x + 3 * tri[3 * f + 1],
                     *r = x + 3 * tri[3 * f + 2];
        double u[3], w[3], n[3];
        /* Based at the first corner whatever the shape: the rounding error,
         * about 3 eps |u| |w| <= 7e-16 scale², stays 15 times below tol. */
        sub3(q, p, u);
        sub3(r, p, w);
        cross3(u, w, n);
        double a2 = norm3(n);
        if (!(a2 > tol))
            return ap_error_set(err, AP_EZEROAREA, f,
                                "face %d (%d, %d, %d) has zero area: twice its area is %.3g, "
                                "at most %.3g (1e-14 x the squared bounding-box diagonal)",
                                f, tri[3 * f], tri[3 * f + 1], tri[3 * f + 2], a2, tol);
    }
    *scale = s;
    return AP_OK;
}

/* vstart (nv+1) and corners (3F) := the CSR of fan(v), in face order. Sets
 * *maxdeg and *unreferenced (the first vertex of no face, or -1). */
static void build_fans(const struct ap_mesh *m, int *vstart, int *corners, int *maxdeg,
                       int *unreferenced)
{
    int nv = m->nv, h = 3 * m->nf, most = 0, none = -1;
    memset(vstart, 0, (size_t)(nv + 1) * sizeof *vstart);
    for (int c = 0; c < h; c++)
        vstart[m->tri[c] + 1]++;
    for (int v = 0; v < nv; v++) {
        int d = vstart[v + 1];
        most = d > most ? d : most;
        if (d == 0 && none < 0)
            none = v;
        vstart[v + 1] += vstart[v];
    }
    /* vstart[v] is the fill cursor of v; afterwards it is v's end, shift back */
    for (int c = 0; c < h; c++)
        corners[vstart[m->tri[c]]++] = c;
    memmove(vstart + 1, vstart, (size_t)nv * sizeof *vstart);
    vstart[0] = 0;
    *maxdeg = most;
    *unreferenced = none;
}

/* fan(v) unpacked: entry k is face f[k] = (v, a[k], b[k]). sa, sb: room to
 * sort copies of a and b. Every array holds maxdeg ints. */
struct fan {
    int *a, *b, *f, *sa, *sb;
};

struct edge_fault {
    int from, to, f1, f2; /* f1 < f2 both traverse from -> to */
};

static int int_cmp(const void *p, const void *q)
{
    int x = *(const int *)p, y = *(const int *)q;
    return (x > y) - (x < y);
}

/* Slow path for a vertex v where two faces leave or enter along the same
 * neighbour: sorts the neighbours and counts the faces on each edge v-x,
 * x > v (smaller x are the business of x's own fan, already seen). Returns
 * AP_ENONMANIFOLD_EDGE for the first edge with more than two faces, else
 * records the first edge two faces traverse the same way in *flip. */
static enum ap_status classify_edges(int v, int d, const struct fan *F, struct edge_fault *flip,
                                     struct ap_error *err)
{
    memcpy(F->sa, F->a, (size_t)d * sizeof *F->sa);
    memcpy(F->sb, F->b, (size_t)d * sizeof *F->sb);
    qsort(F->sa, (size_t)d, sizeof *F->sa, int_cmp);
    qsort(F->sb, (size_t)d, sizeof *F->sb, int_cmp);
    for (int i = 0, j = 0; i < d || j < d;) {
        int x = j >= d || (i < d && F->sa[i] < F->sb[j]) ? F->sa[i] : F->sb[j];
        int out = 0, in = 0;
        while (i < d && F->sa[i] == x)
            i++, out++;
        while (j < d && F->sb[j] == x)
            j++, in++;
        if (x < v)
            continue;
        if (out + in > 2) {
            int ids[LIST_MAX], n = 0;
            char list[LIST_MAX * 12 + 8];
            for (int k = 0; k < d; k++) {
                if (F->a[k] == x || F->b[k] == x) {
                    if (n < LIST_MAX)
                        ids[n] = F->f[k];
                    n++;
                }
            }
            list_ids(list, sizeof list, ids, n < LIST_MAX ? n : LIST_MAX, n);
            return ap_error_set(err, AP_ENONMANIFOLD_EDGE, ids[2],
                                "edge %d-%d is shared by %d faces (%s); an edge may have at most "
                                "two",
                                v, x, n, list);
        }
        if (flip->from < 0 && (out == 2 || in == 2)) {
            flip->from = out == 2 ? v : x;
            flip->to = out == 2 ? x : v;
            flip->f1 = -1;
            for (int k = 0; k < d; k++) {
                if (out == 2 ? F->a[k] == x : F->b[k] == x) {
                    if (flip->f1 < 0) {
                        flip->f1 = F->f[k];
                    } else {
                        flip->f2 = F->f[k];
                        break;
                    }
                }
            }
        }
    }
    return AP_OK;
}

/* How many separate fans the faces at a vertex form. slot_a[x] = k + 1 for
 * the entry whose link edge starts at x, slot_b likewise for ends; this
 * clears slot_a as it walks. */
static int count_fans(int d, const struct fan *F, int *slot_a, const int *slot_b)
{
    int fans = 0;
    for (int pass = 0; pass < 2; pass++) {
        for (int k = 0; k < d; k++) {
            /* pass 0: open fans, from the entry nothing precedes; pass 1: cycles */
            if (slot_a[F->a[k]] == 0 || (pass == 0 && slot_b[F->a[k]] != 0))
                continue;
            fans++;
            for (int cur = k, steps = 0; steps < d; steps++) {
                int nxt;
                slot_a[F->a[cur]] = 0;
                nxt = slot_a[F->b[cur]];
                if (nxt == 0)
                    break;
                cur = nxt - 1;
            }
        }
    }
    return fans;
}

/* Writes the ring of v from ring_vert/ring_face[r] on and sets
 * is_boundary[v]; false when the faces at v form more than one fan. The
 * slots index fan(v) by link-edge start (a) and end (b), with no repeats. */
static bool walk_ring(struct ap_topology *t, int v, int d, const struct fan *F, const int *slot_a,
                      const int *slot_b, int r)
{
    int start = -1, starts = 0, walked = 0, cur;
    bool closed = false;

    for (int k = 0; k < d; k++) {
        if (slot_b[F->a[k]] == 0) { /* nothing enters at a: a boundary edge v̄ -> a */
            start = start < 0 ? k : start;
            starts++;
        }
    }
    t->is_boundary[v] = starts > 0;
    if (d == 0)
        return true; /* unreferenced, reported before any bow-tie */
    /* t_{k+1} is the face whose link edge starts where t_k's ends */
    for (cur = starts ? start : 0; walked < d;) {
        int nxt = slot_a[F->b[cur]];
        t->ring_vert[r] = F->a[cur];
        t->ring_face[r] = F->f[cur];
        r++;
        walked++;
        if (nxt == 0) {
            t->ring_vert[r] = F->b[cur]; /* the far boundary edge v_{n-1} -> v̄ */
            t->ring_face[r] = -1;
            break;
        }
        cur = nxt - 1;
        if (cur == (starts ? start : 0)) {
            closed = true;
            break;
        }
    }
    return walked == d && (starts ? starts == 1 : closed);
}

/* Edges with more than two faces, inconsistent orientation, unreferenced
 * vertices and bow-ties, reported in that order, in one pass over the fans;
 * on the way, the rings (while no fault has been seen) and is_boundary. On
 * entry ring_start holds the fan CSR and ring_face + nv the fan corners;
 * slot_a and slot_b are nv zeros. */
static enum ap_status build_rings(const struct ap_mesh *m, struct ap_topology *t,
                                  const struct fan *F, int *slot_a, int *slot_b, int unreferenced,
                                  struct ap_error *err)
{
    static const int next_j[3] = {1, 2, 0}, prev_j[3] = {2, 0, 1};
    const int *tri = m->tri, *corners = t->ring_face + m->nv;
    struct edge_fault flip = {-1, -1, -1, -1};
    int nv = m->nv, before = 0, bowtie = -1, bowtie_fans = 0;
    int vs = t->ring_start[0];

    for (int v = 0; v < nv; v++) {
        int ve = t->ring_start[v + 1], d = ve - vs; /* still the fan CSR */
        bool repeat = false;

        for (int k = 0; k < d; k++) {
            int c = corners[vs + k], f = c / 3, j = c - 3 * f;
            int a = tri[3 * f + next_j[j]], b = tri[3 * f + prev_j[j]];
            F->a[k] = a;
            F->b[k] = b;
            F->f[k] = f;
            repeat |= (slot_a[a] | slot_b[b]) != 0;
            slot_a[a] = k + 1;
            slot_b[b] = k + 1;
        }
        t->ring_start[v] = vs + before;
        if (repeat) {
            enum ap_status st = classify_edges(v, d, F, &flip, err);
            if (st != AP_OK)
                return st;
        } else if (flip.from < 0 && bowtie < 0) {
            /* the ring overwrites fan corners of v only: it ends at
             * ve + before + 1 <= nv + ve, where later fans start */
            if (!walk_ring(t, v, d, F, slot_a, slot_b, vs + before)) {
                bowtie = v;
                bowtie_fans = count_fans(d, F, slot_a, slot_b);
            }
            before += t->is_boundary[v];
        }
        for (int k = 0; k < d; k++) {
            slot_a[F->a[k]] = 0;
            slot_b[F->b[k]] = 0;
        }
        vs = ve;
    }
    if (flip.from >= 0)
        return ap_error_set(err, AP_EORIENTATION, flip.f2,
                            "faces %d and %d both traverse edge %d->%d: inconsistent orientation",
                            flip.f1, flip.f2, flip.from, flip.to);
    if (unreferenced >= 0)
        return ap_error_set(err, AP_EUNREFERENCED, unreferenced, "vertex %d belongs to no face",
                            unreferenced);
    if (bowtie >= 0)
        return ap_error_set(err, AP_ENONMANIFOLD_VERTEX, bowtie,
                            "vertex %d joins %d separate fans of faces (bow-tie)", bowtie,
                            bowtie_fans);
    t->n_boundary = before;
    t->n_interior = nv - before;
    t->ring_start[nv] = 3 * m->nf + before;
    return AP_OK;
}

static int find_root(int *parent, int v)
{
    while (parent[v] != v) {
        parent[v] = parent[parent[v]]; /* path halving */
        v = parent[v];
    }
    return v;
}

/* One connected component: union-find over the ring edges, each root the
 * smallest vertex of its set, so vertex 0's component is rooted at 0.
 * parent and count are nv ints; count is used only to report sizes. */
static enum ap_status check_connected(const struct ap_topology *t, int *parent, int *count,
                                      struct ap_error *err)
{
    int comps = 0, other = -1, sizes[LIST_MAX], n = 0;
    char list[LIST_MAX * 12 + 8];

    for (int v = 0; v < t->nv; v++) {
        parent[v] = v;
        for (int j = t->ring_start[v]; j < t->ring_start[v + 1]; j++) {
            int w = t->ring_vert[j], rv, rw;
            if (w > v)
                continue; /* each edge once, from its larger end */
            rv = find_root(parent, v);
            rw = find_root(parent, w);
            if (rv != rw)
                parent[rv > rw ? rv : rw] = rv > rw ? rw : rv;
        }
    }
    for (int v = 0; v < t->nv; v++) {
        if (parent[v] == v)
            comps++;
        if (other < 0 && find_root(parent, v) != 0)
            other = v;
    }
    if (comps == 1)
        return AP_OK;
    memset(count, 0, (size_t)t->nv * sizeof *count);
    for (int v = 0; v < t->nv; v++)
        count[find_root(parent, v)]++;
    for (int v = 0; v < t->nv && n < LIST_MAX; v++)
        if (parent[v] == v)
            sizes[n++] = count[v];
    list_ids(list, sizeof list, sizes, n, comps);
    return ap_error_set(err, AP_ECOMPONENTS, other,
                        "the mesh has %d connected components (%s vertices); vertex %d is not "
                        "connected to vertex 0",
                        comps, list, other);
}

/* The boundary loop from the smallest boundary vertex, following each
 * vertex's boundary edge v̄ -> v_0 (interior on the left). mark is nv ints. */
static enum ap_status walk_loop(const struct ap_mesh *m, struct ap_topology *t, int *mark,
                                struct ap_error *err)
{
    int nb = t->n_boundary, first = -1, n = 0;
    long chi = euler(m->nv, m->nf, nb);

    if (nb == 0)
        return ap_error_set(err, AP_ECLOSED, -1,
                            "no boundary: the mesh is a closed surface (Euler characteristic %ld)",
                            chi);
    for (int v = 0; v < m->nv && first < 0; v++)
        if (t->is_boundary[v])
            first = v;
    for (int v = first; n < nb;) {
        t->loop[n++] = v;
        v = t->ring_vert[t->ring_start[v]];
        if (v == first)
            break;
    }
    if (n < nb) {
        int loops = 0, other = -1, sizes[LIST_MAX];
        char list[LIST_MAX * 12 + 8];
        memset(mark, 0, (size_t)m->nv * sizeof *mark);
        for (int s = 0; s < m->nv; s++) {
            int size = 0;
            if (!t->is_boundary[s] || mark[s])
                continue;
            if (++loops == 2)
                other = s;
            for (int v = s; !mark[v]; v = t->ring_vert[t->ring_start[v]]) {
                mark[v] = 1;
                size++;
            }
            if (loops <= LIST_MAX)
                sizes[loops - 1] = size;
        }
        list_ids(list, sizeof list, sizes, loops < LIST_MAX ? loops : LIST_MAX, loops);
        return ap_error_set(err, AP_EBOUNDARIES, other,
                            "the mesh has %d boundary loops (sizes %s): Euler characteristic "
                            "V-E+F = %ld, a disk has 1; holes must be filled or the patch cut",
                            loops, list, chi);
    }
    /* One loop and connected, so chi = 1 - 2g: a patch with handles is not
     * a disk and its map would overlap itself. */
    if (chi != 1)
        return ap_error_set(err, AP_EGENUS, -1,
                            "the mesh has 1 boundary loop but Euler characteristic V-E+F = %ld, a "
                            "disk has 1: the patch has %ld handle(s) and must be cut to a disk",
                            chi, (1 - chi) / 2);
    return AP_OK;
}

/* Gives back the unused tail of an array allocated for the worst case. */
static int *shrink(int *p, size_t n)
{
    int *q = realloc(p, (n ? n : 1) * sizeof *p);
    return q ? q : p;
}

/* The arrays of T for nv vertices and h = 3F corners, or false. Rings hold
 * h + n_boundary <= h + nv entries; the fans wait in ring_face[nv ..] until
 * their own ring replaces them. The interior numbering arrays serve as the
 * neighbour-indexed scratch until the end: fresh pages are costly, reused
 * ones are not. */
static bool alloc_topology(struct ap_topology *T, int nv, int h)
{
    T->ring_start = malloc((size_t)(nv + 1) * sizeof *T->ring_start);
    T->ring_face = malloc((size_t)(h + nv) * sizeof *T->ring_face);
    T->ring_vert = malloc((size_t)(h + nv) * sizeof *T->ring_vert);
    T->is_boundary = calloc((size_t)nv, sizeof *T->is_boundary);
    T->interior_index = calloc((size_t)nv, sizeof *T->interior_index);
    T->interior_vertex = calloc((size_t)nv, sizeof *T->interior_vertex);
    return T->ring_start && T->ring_face && T->ring_vert && T->is_boundary && T->interior_index &&
           T->interior_vertex;
}

/* One block for the five maxdeg-int arrays of struct fan; NULL when out of
 * memory. The caller frees the block (F->a). */
static int *alloc_fan(struct fan *F, int maxdeg)
{
    int *buf = malloc((size_t)5 * (size_t)(maxdeg > 0 ? maxdeg : 1) * sizeof *buf);
    if (!buf)
        return NULL;
    F->a = buf;
    F->b = F->a + maxdeg;
    F->f = F->b + maxdeg;
    F->sa = F->f + maxdeg;
    F->sb = F->sa + maxdeg;
    return buf;
}

/* Rows of the linear system: interior vertices in id order. */
static void number_interior(struct ap_topology *T)
{
    int n = 0;
    for (int v = 0; v < T->nv; v++) {
        T->interior_index[v] = T->is_boundary[v] ? -1 : n;
        if (!T->is_boundary[v])
            T->interior_vertex[n++] = v;
    }
    assert(n == T->n_interior);
    T->interior_vertex = shrink(T->interior_vertex, (size_t)n);
}

enum ap_status ap_topology_build(const struct ap_mesh *m, struct ap_topology *t,
                                 struct ap_error *err)
{
    struct ap_topology T;
    struct fan F;
    int *fanbuf = NULL;
    enum ap_status st;
    double scale = 0.0;
    int nb, maxdeg, unreferenced;

    assert(m && t);
    memset(&T, 0, sizeof T);
    memset(t, 0, sizeof *t);
    st = check_faces(m, &scale, err);
    if (st != AP_OK)
        return st;

    T.nv = m->nv;
    T.nf = m->nf;
    T.scale = scale;
    if (!alloc_topology(&T, m->nv, 3 * m->nf))
        goto out_of_memory;
    build_fans(m, T.ring_start, T.ring_face + m->nv, &maxdeg, &unreferenced);
    fanbuf = alloc_fan(&F, maxdeg);
    if (!fanbuf)
        goto out_of_memory;

    st = build_rings(m, &T, &F, T.interior_index, T.interior_vertex, unreferenced, err);
    if (st != AP_OK)
        goto cleanup;
    nb = T.n_boundary;
    T.ring_face = shrink(T.ring_face, (size_t)(3 * m->nf + nb));
    T.ring_vert = shrink(T.ring_vert, (size_t)(3 * m->nf + nb));
    st = check_connected(&T, T.interior_vertex, T.interior_index, err);
    if (st != AP_OK)
        goto cleanup;

    T.loop = malloc((size_t)(nb > 0 ? nb : 1) * sizeof *T.loop);
    if (!T.loop)
        goto out_of_memory;
    st = walk_loop(m, &T, T.interior_index, err);
    if (st != AP_OK)
        goto cleanup;
    number_interior(&T);
    *t = T;
    goto cleanup;

out_of_memory:
    st = ap_error_set(err, AP_ENOMEM, -1, "out of memory building the topology of %d vertices",
                      m->nv);
cleanup:
    free(fanbuf);
    if (st != AP_OK)
        ap_topology_free(&T);
    return st;
}

void ap_topology_free(struct ap_topology *t)
{
    if (!t)
        return;
    free(t->ring_start);
    free(t->ring_vert);
    free(t->ring_face);
    free(t->is_boundary);
    free(t->loop);
    free(t->interior_index);
    free(t->interior_vertex);
    memset(t, 0, sizeof *t);
}

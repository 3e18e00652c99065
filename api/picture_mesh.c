/*
 * picture_mesh.c -- what the pictures need to know of the mesh: its edges,
 * once each, and which of them are on the boundary (used by exactly one
 * face), for the wireframe and the boundary line of the UV pictures; the
 * mean edge length that scales the field's segments; the faces' normals.
 *
 * All edges: each face side (a, b) is filed under min(a, b) with max(a, b)
 * (a counting sort, O(F)); within a vertex's short list, equal partners are
 * the same edge, and a partner seen once is a boundary edge.
 *
 * Boundary only (the common case on big meshes, where no wireframe is
 * drawn): X[v] = XOR of H(w) over the sides v -> w and w -> v, H a 64-bit
 * mixing hash. Around an interior vertex of a manifold the fan is closed, so
 * every neighbour is once a side's head and once a tail and X[v] = 0; at a
 * boundary vertex the first and last neighbours differ and X[v] != 0 (but
 * for a 2^-64 chance). Only sides between two such vertices are then sorted
 * and paired: O(F) sequential work plus O(boundary log boundary).
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "api/picture_internal.h"

static int cmp_int(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

static void sort_small(int *a, int n)
{
    if (n > 16) {
        qsort(a, (size_t)n, sizeof *a, cmp_int);
        return;
    }
    for (int i = 1; i < n; i++) {
        int x = a[i], j = i;
        for (; j > 0 && a[j - 1] > x; j--)
            a[j] = a[j - 1];
        a[j] = x;
    }
}

/* Walks the sorted lists: each run of equal partners is one edge, a run of
 * one a boundary edge. Without write it only counts. */
static void collect(int nv, const int *start, const int *other, struct pic_edges *e, bool write,
                    bool want_all)
{
    e->n_boundary = e->n_all = 0;
    for (int v = 0; v < nv; v++) {
        for (int k = start[v]; k < start[v + 1];) {
            int w = other[k], run = 1;
            while (k + run < start[v + 1] && other[k + run] == w)
                run++;
            if (write && want_all) {
                e->all[2 * e->n_all] = v;
                e->all[2 * e->n_all + 1] = w;
            }
            e->n_all++;
            if (run == 1) {
                if (write) {
                    e->boundary[2 * e->n_boundary] = v;
                    e->boundary[2 * e->n_boundary + 1] = w;
                }
                e->n_boundary++;
            }
            k += run;
        }
    }
    if (!want_all)
        e->n_all = 0;
}

/* start/other: the face sides filed by their smaller vertex, sorted. */
static bool file_sides(const struct ap_mesh *m, int *start, int *other)
{
    size_t sides = 3 * (size_t)m->nf;
    int *fill = malloc(((size_t)m->nv + 1) * sizeof *fill);
    if (!fill)
        return false;
    for (size_t s = 0; s < sides; s++) {
        int a = m->tri[s], b = m->tri[s - s % 3 + (s % 3 + 1) % 3];
        start[(a < b ? a : b) + 1]++;
    }
    for (int v = 0; v < m->nv; v++)
        start[v + 1] += start[v];
    memcpy(fill, start, ((size_t)m->nv + 1) * sizeof *fill);
    for (size_t s = 0; s < sides; s++) {
        int a = m->tri[s], b = m->tri[s - s % 3 + (s % 3 + 1) % 3];
        other[fill[a < b ? a : b]++] = a < b ? b : a;
    }
    free(fill);
    for (int v = 0; v < m->nv; v++)
        sort_small(other + start[v], start[v + 1] - start[v]);
    return true;
}

/* SplitMix64's finalizer: a bijective mix of the id. */
static uint64_t hash_id(int v)
{
    uint64_t z = (uint64_t)(unsigned)v + 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static int cmp_pair(const void *a, const void *b)
{
    const int *x = a, *y = b;
    if (x[0] != y[0])
        return (x[0] > y[0]) - (x[0] < y[0]);
    return (x[1] > y[1]) - (x[1] < y[1]);
}

static int boundary_only(const struct ap_mesh *m, struct pic_edges *e)
{
    size_t sides = 3 * (size_t)m->nf, n = 0;
    uint64_t *x = calloc((size_t)m->nv, sizeof *x);
    int *pairs = NULL, rc = -1;
    if (!x)
        goto cleanup;
    for (size_t s = 0; s < sides; s++) {
        int a = m->tri[s], b = m->tri[s - s % 3 + (s % 3 + 1) % 3];
        x[a] ^= hash_id(b);
        x[b] ^= hash_id(a);
    }
    for (size_t s = 0; s < sides; s++)
        n += x[m->tri[s]] != 0 && x[m->tri[s - s % 3 + (s % 3 + 1) % 3]] != 0;
    pairs = malloc((2 * n + 1) * sizeof *pairs);
    e->boundary = malloc((2 * n + 1) * sizeof *e->boundary);
    if (!pairs || !e->boundary)
        goto cleanup;
    n = 0;
    for (size_t s = 0; s < sides; s++) {
        int a = m->tri[s], b = m->tri[s - s % 3 + (s % 3 + 1) % 3];
        if (x[a] != 0 && x[b] != 0) {
            pairs[2 * n] = a < b ? a : b;
            pairs[2 * n + 1] = a < b ? b : a;
            n++;
        }
    }
    qsort(pairs, n, 2 * sizeof *pairs, cmp_pair);
    for (size_t k = 0; k < n;) {
        size_t run = 1;
        while (k + run < n && cmp_pair(pairs + 2 * k, pairs + 2 * (k + run)) == 0)
            run++;
        if (run == 1) {
            e->boundary[2 * e->n_boundary] = pairs[2 * k];
            e->boundary[2 * e->n_boundary + 1] = pairs[2 * k + 1];
            e->n_boundary++;
        }
        k += run;
    }
    rc = 0;
cleanup:
    free(x);
    free(pairs);
    return rc;
}

int pic_edges_find(const struct ap_mesh *m, bool want_all, struct pic_edges *e)
{
    e->n_boundary = e->n_all = 0;
    e->all = e->boundary = NULL;
    if (!want_all) {
        if (boundary_only(m, e) == 0)
            return 0;
        pic_edges_free(e);
        return -1;
    }
    int *start = calloc((size_t)m->nv + 1, sizeof *start);
    int *other = malloc(3 * (size_t)m->nf * sizeof *other);
    int rc = -1;
    if (!start || !other || !file_sides(m, start, other))
        goto cleanup;
    collect(m->nv, start, other, e, false, want_all);
    e->boundary = malloc((2 * (size_t)e->n_boundary + 1) * sizeof *e->boundary);
    e->all = want_all ? malloc((2 * (size_t)e->n_all + 1) * sizeof *e->all) : NULL;
    if (!e->boundary || (want_all && !e->all))
        goto cleanup;
    collect(m->nv, start, other, e, true, want_all);
    rc = 0;
cleanup:
    free(start);
    free(other);
    if (rc != 0)
        pic_edges_free(e);
    return rc;
}

void pic_edges_free(struct pic_edges *e)
{
    free(e->all);
    free(e->boundary);
    e->all = e->boundary = NULL;
    e->n_all = e->n_boundary = 0;
}

/* Over every face of a small mesh, over an even sample of 65536 or so faces
 * of a big one (a mean of that many lengths is good to a fraction of a
 * percent, and a 2M-face mesh would spend 6M square roots on it). */
double pic_mean_edge_length(const struct ap_mesh *m)
{
    size_t stride = m->nf > 65536 ? (size_t)m->nf / 65536 : 1, count = 0;
    double sum = 0;
    for (size_t f = 0; f < (size_t)m->nf; f += stride, count++)
        for (int k = 0; k < 3; k++) {
            const double *a = m->xyz + 3 * (size_t)m->tri[3 * f + k];
            const double *b = m->xyz + 3 * (size_t)m->tri[3 * f + (k + 1) % 3];
            sum += sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                        (a[2] - b[2]) * (a[2] - b[2]));
        }
    return count > 0 ? sum / (3.0 * count) : 0.0;
}

void pic_face_cross(const struct ap_mesh *m, int f, double n[3])
{
    const int *t = m->tri + 3 * (size_t)f;
    const double *p = m->xyz + 3 * (size_t)t[0], *q = m->xyz + 3 * (size_t)t[1],
                 *r = m->xyz + 3 * (size_t)t[2];
    double e1[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
    double e2[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
}

/*
 * mesh_distance.c -- Dijkstra over the edges of the one-rings.
 *
 * [D59] E. W. Dijkstra, "A note on two problems in connexion with graphs",
 *       Numerische Mathematik 1 (1959). A binary heap with lazy deletion:
 *       a vertex may be pushed once per improvement (at most once per
 *       directed edge), stale entries are skipped when popped.
 */
#include "core/mesh_distance.h"

#include <math.h>
#include <stdlib.h>

struct entry {
    double d;
    int v;
};

static void push(struct entry *h, size_t *n, struct entry e)
{
    size_t i = (*n)++;
    while (i > 0 && h[(i - 1) / 2].d > e.d) {
        h[i] = h[(i - 1) / 2];
        i = (i - 1) / 2;
    }
    h[i] = e;
}

static struct entry pop(struct entry *h, size_t *n)
{
    struct entry top = h[0], last = h[--(*n)];
    size_t i = 0;
    for (;;) {
        size_t c = 2 * i + 1;
        if (c >= *n)
            break;
        if (c + 1 < *n && h[c + 1].d < h[c].d)
            c++;
        if (h[c].d >= last.d)
            break;
        h[i] = h[c];
        i = c;
    }
    if (*n > 0)
        h[i] = last;
    return top;
}

static double edge_length(const struct ap_mesh *m, int a, int b)
{
    const double *p = m->xyz + 3 * a, *q = m->xyz + 3 * b;
    return sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                (p[2] - q[2]) * (p[2] - q[2]));
}

enum ap_status ap_mesh_distance(const struct ap_mesh *m, const struct ap_topology *t,
                                const unsigned char *source, double *dist, struct ap_error *err)
{
    size_t cap = (size_t)t->ring_start[t->nv] + (size_t)t->nv + 1, n = 0;
    struct entry *heap = malloc(sizeof *heap * cap);
    if (!heap)
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory computing distances");
    for (int v = 0; v < t->nv; v++) {
        dist[v] = source[v] ? 0.0 : INFINITY;
        if (source[v])
            push(heap, &n, (struct entry){0.0, v});
    }
    while (n > 0) {
        struct entry e = pop(heap, &n);
        if (e.d > dist[e.v])
            continue;
        for (int j = t->ring_start[e.v]; j < t->ring_start[e.v + 1]; j++) {
            int w = t->ring_vert[j];
            double d = e.d + edge_length(m, e.v, w);
            if (d < dist[w]) {
                dist[w] = d;
                push(heap, &n, (struct entry){d, w});
            }
        }
    }
    free(heap);
    return AP_OK;
}

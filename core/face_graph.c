/*
 * face_graph.c -- frames, interior edges, weights and transport of the dual
 * graph (faces joined across interior edges).
 *
 * [KCPS13] F. Knöppel et al., "Globally optimal direction fields" (2013): the
 *          discrete Levi-Civita connection; here between faces, as the
 *          rotation that keeps a vector's angle to the shared edge.
 * [E00]    R. Eymard, T. Gallouët, R. Herbin, "Finite volume methods" (2000):
 *          the two-point flux weight |e| / d_ab of the face Laplacian.
 *
 * e1, e2     the frame of face (p0, p1, p2): e1 = (p1 - p0)/|p1 - p0|, e2 = n × e1
 * c_a, c_b   the shared edge in a's and b's frame (complex coordinates)
 * rot        c_a conj(c_b) / |c_a||c_b|: e^{i(θ_a - θ_b)}, θ the edge's angle
 * weight     |e| / (|c_a - m| + |m - c_b|): edge length over the centroid-to-
 *            centroid distance through the edge midpoint m. Dimensionless and
 *            positive on every mesh (cotangent weights of the dual need not be).
 */
#include "core/face_graph.h"

#include "core/exec.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

static void sub3(const double *a, const double *b, double *out)
{
    for (int k = 0; k < 3; k++)
        out[k] = a[k] - b[k];
}

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static double norm3(const double *a)
{
    return sqrt(dot3(a, a));
}

static void cross3(const double *a, const double *b, double *out)
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

static void build_frames(const struct ap_mesh *m, double *frame, int f0, int f1)
{
    for (int f = f0; f < f1; f++) {
        const double *p0 = m->xyz + 3 * m->tri[3 * f], *p1 = m->xyz + 3 * m->tri[3 * f + 1],
                     *p2 = m->xyz + 3 * m->tri[3 * f + 2];
        double a[3], b[3], n[3], *e1 = frame + 6 * f, *e2 = e1 + 3;
        sub3(p1, p0, a);
        sub3(p2, p0, b);
        cross3(a, b, n);
        double la = norm3(a), ln = norm3(n); /* > 0: validated, no zero-area face */
        for (int k = 0; k < 3; k++) {
            e1[k] = a[k] / la;
            n[k] /= ln;
        }
        cross3(n, e1, e2);
    }
}

/* Local index k of edge (v, w) in face f, i.e. tri[k] == v, tri[k+1] == w, in
 * either direction. */
static int local_edge(const struct ap_mesh *m, int f, int v, int w)
{
    const int *t = m->tri + 3 * f;
    for (int k = 0; k < 3; k++) {
        int x = t[k], y = t[(k + 1) % 3];
        if ((x == v && y == w) || (x == w && y == v))
            return k;
    }
    return -1;
}

static void centroid(const struct ap_mesh *m, int f, double *c)
{
    for (int k = 0; k < 3; k++)
        c[k] = (m->xyz[3 * m->tri[3 * f] + k] + m->xyz[3 * m->tri[3 * f + 1] + k] +
                m->xyz[3 * m->tri[3 * f + 2] + k]) /
               3.0;
}

/* Weight and rotation of the interior edge (v, w) between faces a and b. */
static void edge_geometry(const struct ap_mesh *m, const double *frame, int v, int w, int a, int b,
                          double *weight, double complex *rot)
{
    const double *x = m->xyz + 3 * v, *y = m->xyz + 3 * w;
    double d[3], mid[3], ca[3], cb[3], t[3];
    sub3(y, x, d);
    for (int k = 0; k < 3; k++)
        mid[k] = 0.5 * (x[k] + y[k]);
    centroid(m, a, ca);
    centroid(m, b, cb);
    sub3(ca, mid, t);
    double dist = norm3(t);
    sub3(cb, mid, t);
    dist += norm3(t);
    *weight = norm3(d) / dist;
    const double *fa = frame + 6 * a, *fb = frame + 6 * b;
    double complex za = dot3(d, fa) + I * dot3(d, fa + 3);
    double complex zb = dot3(d, fb) + I * dot3(d, fb + 3);
    double complex r = za * conj(zb);
    *rot = r / sqrt(creal(r) * creal(r) + cimag(r) * cimag(r)); /* |d|^2: no overflow */
}

/* Counts (pass 0) or records (pass 1, numbered from ne) the interior edges
 * (v, w), v < w, of the vertices [v0, v1), from the one-rings: edge (v, v_k)
 * lies between ring faces k-1 and k. */
static int scan_edges(const struct ap_mesh *m, const struct ap_topology *t, struct ap_face_graph *g,
                      int pass, int v0, int v1, int ne)
{
    int first = ne;
    for (int v = v0; v < v1; v++) {
        int s = t->ring_start[v], n = t->ring_start[v + 1] - s;
        for (int k = 0; k < n; k++) {
            int w = t->ring_vert[s + k];
            int prev = t->is_boundary[v] ? (k >= 1 ? t->ring_face[s + k - 1] : -1)
                                         : t->ring_face[s + (k + n - 1) % n];
            int cur = t->ring_face[s + k];
            if (w < v || prev < 0 || cur < 0)
                continue;
            if (pass == 1) {
                int a = prev < cur ? prev : cur, b = prev < cur ? cur : prev;
                g->edge_face[2 * ne] = a;
                g->edge_face[2 * ne + 1] = b;
                g->face_edge[3 * a + local_edge(m, a, v, w)] = ne;
                g->face_edge[3 * b + local_edge(m, b, v, w)] = ne;
                edge_geometry(m, g->frame, v, w, a, b, &g->weight[ne], &g->rot[ne]);
            }
            ne++;
        }
    }
    return ne - first;
}

static void build_adjacency(struct ap_face_graph *g)
{
    memset(g->adj_start, 0, sizeof(int) * ((size_t)g->nf + 1));
    for (int e = 0; e < g->ne; e++) {
        g->adj_start[g->edge_face[2 * e] + 1]++;
        g->adj_start[g->edge_face[2 * e + 1] + 1]++;
    }
    for (int f = 0; f < g->nf; f++)
        g->adj_start[f + 1] += g->adj_start[f];
    int *fill = g->adj_start; /* walk with a cursor per face, then shift back */
    for (int e = 0; e < g->ne; e++)
        for (int s = 0; s < 2; s++)
            g->adj_edge[fill[g->edge_face[2 * e + s]]++] = e;
    for (int f = g->nf; f > 0; f--)
        g->adj_start[f] = g->adj_start[f - 1];
    g->adj_start[0] = 0;
}

/* The build in chunks of a fixed size on the executor: edges are numbered
 * in vertex order whatever runs the chunks, so the graph is the same bit
 * for bit on any executor. */
#define GRAPH_CHUNK 16384

struct graph_job {
    const struct ap_mesh *m;
    const struct ap_topology *t;
    struct ap_face_graph *g;
    int *first; /* chunks + 1: the first edge of each vertex chunk */
};

static void count_task(void *arg, int c)
{
    struct graph_job *j = arg;
    int v1 = (c + 1) * GRAPH_CHUNK < j->t->nv ? (c + 1) * GRAPH_CHUNK : j->t->nv;
    j->first[c + 1] = scan_edges(j->m, j->t, j->g, 0, c * GRAPH_CHUNK, v1, 0);
}

static void frame_task(void *arg, int c)
{
    struct graph_job *j = arg;
    int f1 = (c + 1) * GRAPH_CHUNK < j->m->nf ? (c + 1) * GRAPH_CHUNK : j->m->nf;
    build_frames(j->m, j->g->frame, c * GRAPH_CHUNK, f1);
}

static void fill_task(void *arg, int c)
{
    struct graph_job *j = arg;
    int v1 = (c + 1) * GRAPH_CHUNK < j->t->nv ? (c + 1) * GRAPH_CHUNK : j->t->nv;
    scan_edges(j->m, j->t, j->g, 1, c * GRAPH_CHUNK, v1, j->first[c]);
}

static bool graph_alloc(struct ap_face_graph *r)
{
    size_t nf = (size_t)r->nf, ne = (size_t)r->ne + 1;
    r->frame = malloc(sizeof(double) * 6 * nf);
    r->face_edge = malloc(sizeof(int) * 3 * nf);
    r->edge_face = malloc(sizeof(int) * 2 * ne);
    r->weight = malloc(sizeof(double) * ne);
    r->rot = malloc(sizeof(double complex) * ne);
    r->adj_start = malloc(sizeof(int) * (nf + 1));
    r->adj_edge = malloc(sizeof(int) * 2 * ne);
    return r->frame && r->face_edge && r->edge_face && r->weight && r->rot && r->adj_start &&
           r->adj_edge;
}

enum ap_status ap_face_graph_build_on(const struct ap_mesh *m, const struct ap_topology *t,
                                      const struct ap_exec *ex, struct ap_face_graph *g,
                                      struct ap_error *err)
{
    struct ap_face_graph r = {.nf = m->nf};
    int vchunks = (t->nv + GRAPH_CHUNK - 1) / GRAPH_CHUNK;
    struct graph_job job = {m, t, &r, calloc((size_t)vchunks + 1, sizeof(int))};
    if (!job.first)
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory building the face graph of %d faces",
                            m->nf);
    ap_exec_for(ex, vchunks, count_task, &job);
    for (int c = 0; c < vchunks; c++)
        job.first[c + 1] += job.first[c];
    r.ne = job.first[vchunks];
    if (!graph_alloc(&r)) {
        free(job.first);
        ap_face_graph_free(&r);
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory building the face graph of %d faces",
                            m->nf);
    }
    ap_exec_for(ex, (m->nf + GRAPH_CHUNK - 1) / GRAPH_CHUNK, frame_task, &job);
    for (size_t i = 0; i < 3 * (size_t)m->nf; i++)
        r.face_edge[i] = -1;
    ap_exec_for(ex, vchunks, fill_task, &job);
    free(job.first);
    build_adjacency(&r);
    double sum = 0.0;
    for (int e = 0; e < r.ne; e++)
        sum += r.weight[e];
    r.mean_weight = r.ne > 0 ? sum / r.ne : 1.0;
    *g = r;
    return AP_OK;
}

enum ap_status ap_face_graph_build(const struct ap_mesh *m, const struct ap_topology *t,
                                   struct ap_face_graph *g, struct ap_error *err)
{
    return ap_face_graph_build_on(m, t, NULL, g, err);
}

void ap_face_graph_free(struct ap_face_graph *g)
{
    if (!g)
        return;
    free(g->frame);
    free(g->face_edge);
    free(g->edge_face);
    free(g->weight);
    free(g->rot);
    free(g->adj_start);
    free(g->adj_edge);
    memset(g, 0, sizeof *g);
}

double complex ap_face_tangent(const struct ap_face_graph *g, int f, const double v[3])
{
    const double *e1 = g->frame + 6 * f;
    return dot3(v, e1) + I * dot3(v, e1 + 3);
}

void ap_face_vector(const struct ap_face_graph *g, int f, double complex c, double out[3])
{
    const double *e1 = g->frame + 6 * f;
    for (int k = 0; k < 3; k++)
        out[k] = creal(c) * e1[k] + cimag(c) * e1[3 + k];
}

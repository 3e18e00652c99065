/*
 * field_index.c -- indices of a face-based line field at interior vertices,
 * and the discrete Poincaré–Hopf sum on the disk.
 *
 * [KCPS13] F. Knöppel et al. (2013), the index of a vertex as the field's
 *          turning around it plus the holonomy of the connection (the angle
 *          defect); for 2-powers everything is doubled.
 *
 * f_0..f_{n-1}  the ring faces of interior vertex v (topology.h), f_{k-1}
 *               and f_k share edge (v, v_k)
 * delta_e       arg(z_b conj(T z_a)) in (-π, π]: the turning of the 2-power
 *               from face a to b of edge e beyond transport T, once per edge
 *               (so it is exactly antisymmetric)
 * K_v           2π - Σ corner angles at v (angle defect); transport around
 *               v's ring rotates vectors by K_v, 2-powers by 2 K_v
 * index_x2      (Σ_k ±delta + 2 K_v) / 2π: an integer (up to rounding) equal
 *               to twice the line field's index
 * boundary sum  Σ over interior vertices of the above is, since interior
 *               deltas cancel in pairs and Σ K_v = 2π - Σ_boundary (π - θ_v)
 *               (Gauss–Bonnet, exact for a disk: 2 V_int + V_bdry - F = 2),
 *               2 + (Σ_{edges touching the boundary} ±delta
 *                    - 2 Σ_boundary (π - θ_v)) / 2π
 *               computed apart as a check that every vertex's sum was integral.
 */
#include "core/field_index.h"

#include "core/exec.h"
#include "core/line_field.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double TWO_PI = 6.283185307179586476925286766559;

static double corner_angle(const struct ap_mesh *m, int f, int v)
{
    const int *t = m->tri + 3 * f;
    int k = t[0] == v ? 0 : t[1] == v ? 1 : 2;
    const double *p = m->xyz + 3 * v, *q = m->xyz + 3 * t[(k + 1) % 3],
                 *r = m->xyz + 3 * t[(k + 2) % 3];
    double a[3], b[3], c[3];
    for (int i = 0; i < 3; i++) {
        a[i] = q[i] - p[i];
        b[i] = r[i] - p[i];
    }
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
    return atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]),
                 a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
}

/* ±delta of the edge between ring faces prev -> cur around (v, w). */
static double ring_delta(const struct ap_mesh *m, const struct ap_face_graph *g,
                         const double *delta, int prev, int cur, int v, int w)
{
    const int *t = m->tri + 3 * cur;
    int k = 0;
    while (k < 3 && !((t[k] == v && t[(k + 1) % 3] == w) || (t[k] == w && t[(k + 1) % 3] == v)))
        k++;
    int e = g->face_edge[3 * cur + k];
    return g->edge_face[2 * e] == prev ? delta[e] : -delta[e];
}

struct sums {
    int count, sum_x2, skipped;
    double boundary; /* Σ ±delta over edges to the boundary */
};

/* Index of every interior vertex of [v0, v1) into index_x2 (INT_MIN when
 * skipped). */
static void vertex_indices(const struct ap_mesh *m, const struct ap_topology *t,
                           const struct ap_face_graph *g, const double *delta,
                           const unsigned char *has, int *index_x2, struct sums *s, int v0, int v1)
{
    for (int v = v0; v < v1; v++) {
        index_x2[v] = INT_MIN;
        if (t->is_boundary[v])
            continue;
        int r = t->ring_start[v], n = t->ring_start[v + 1] - r;
        bool ok = true;
        for (int k = 0; k < n && ok; k++)
            ok = !has || has[t->ring_face[r + k]];
        if (!ok) {
            s->skipped++;
            continue;
        }
        double turn = 0.0, angles = 0.0, bturn = 0.0;
        for (int k = 0; k < n; k++) {
            int cur = t->ring_face[r + k], prev = t->ring_face[r + (k + n - 1) % n];
            int w = t->ring_vert[r + k];
            double d = ring_delta(m, g, delta, prev, cur, v, w);
            turn += d;
            angles += corner_angle(m, cur, v);
            if (t->is_boundary[w])
                bturn += d;
        }
        index_x2[v] = (int)lround((turn + 2.0 * (TWO_PI - angles)) / TWO_PI);
        s->sum_x2 += index_x2[v];
        s->count += index_x2[v] != 0;
        s->boundary += bturn;
    }
}

/* 2 + (bturn - 2 Σ_boundary (π - θ_v)) / 2π, rounded. */
static int boundary_sum(const struct ap_mesh *m, const struct ap_topology *t, double bturn)
{
    double geodesic = 0.0;
    for (int i = 0; i < t->n_boundary; i++) {
        int v = t->loop[i], r = t->ring_start[v], n = t->ring_start[v + 1] - r;
        double theta = 0.0;
        for (int k = 0; k < n - 1; k++)
            theta += corner_angle(m, t->ring_face[r + k], v);
        geodesic += TWO_PI / 2.0 - theta;
    }
    return 2 + (int)lround((bturn - 2.0 * geodesic) / TWO_PI);
}

/* Chunks of a fixed size on the executor, their sums added in chunk order:
 * the result does not depend on what runs them. */
#define INDEX_CHUNK 16384

struct index_job {
    const struct ap_mesh *m;
    const struct ap_topology *t;
    const struct ap_face_graph *g;
    const double complex *z;
    const unsigned char *has;
    double *delta;
    int *index_x2;
    struct sums *part; /* one per vertex chunk */
};

static void delta_task(void *arg, int c)
{
    struct index_job *j = arg;
    const struct ap_face_graph *g = j->g;
    int e1 = (c + 1) * INDEX_CHUNK < g->ne ? (c + 1) * INDEX_CHUNK : g->ne;
    for (int e = c * INDEX_CHUNK; e < e1; e++) {
        int a = g->edge_face[2 * e], b = g->edge_face[2 * e + 1];
        j->delta[e] = carg(j->z[b] * ap_line_transport(g, e, a) * conj(j->z[a]));
    }
}

static void vertex_task(void *arg, int c)
{
    struct index_job *j = arg;
    int v1 = (c + 1) * INDEX_CHUNK < j->t->nv ? (c + 1) * INDEX_CHUNK : j->t->nv;
    memset(&j->part[c], 0, sizeof j->part[c]);
    vertex_indices(j->m, j->t, j->g, j->delta, j->has, j->index_x2, &j->part[c], c * INDEX_CHUNK,
                   v1);
}

static void index_all(struct index_job *j, const struct ap_exec *ex, struct sums *s)
{
    int vchunks = (j->t->nv + INDEX_CHUNK - 1) / INDEX_CHUNK;
    ap_exec_for(ex, (j->g->ne + INDEX_CHUNK - 1) / INDEX_CHUNK, delta_task, j);
    ap_exec_for(ex, vchunks, vertex_task, j);
    memset(s, 0, sizeof *s);
    for (int c = 0; c < vchunks; c++) {
        s->count += j->part[c].count;
        s->sum_x2 += j->part[c].sum_x2;
        s->skipped += j->part[c].skipped;
        s->boundary += j->part[c].boundary;
    }
}

enum ap_status ap_field_index_compute(const struct ap_mesh *m, const struct ap_topology *t,
                                      const struct ap_face_graph *g, const double complex *z,
                                      const unsigned char *has, struct ap_field_singularities *out,
                                      struct ap_error *err)
{
    return ap_field_index_compute_on(m, t, g, z, has, NULL, out, err);
}

enum ap_status ap_field_index_compute_on(const struct ap_mesh *m, const struct ap_topology *t,
                                         const struct ap_face_graph *g, const double complex *z,
                                         const unsigned char *has, const struct ap_exec *ex,
                                         struct ap_field_singularities *out, struct ap_error *err)
{
    double *delta = malloc(sizeof(double) * ((size_t)g->ne + 1));
    int *index_x2 = malloc(sizeof(int) * ((size_t)t->nv + 1));
    struct sums *part = malloc(sizeof *part * ((size_t)t->nv / INDEX_CHUNK + 1));
    struct ap_field_singularities r = {0};
    if (!delta || !index_x2 || !part)
        goto fail_alloc;
    struct index_job job = {m, t, g, z, has, delta, index_x2, part};
    struct sums s;
    index_all(&job, ex, &s);
    free(part);
    part = NULL;
    r.count = s.count;
    r.index_sum_x2 = s.sum_x2;
    r.skipped = s.skipped;
    r.boundary_sum_x2 = s.skipped ? INT_MIN : boundary_sum(m, t, s.boundary);
    r.vertex = malloc(sizeof(int) * ((size_t)s.count + 1));
    r.index_x2 = malloc(sizeof(int) * ((size_t)s.count + 1));
    if (!r.vertex || !r.index_x2)
        goto fail_alloc;
    for (int v = 0, i = 0; v < t->nv; v++) {
        if (index_x2[v] != INT_MIN && index_x2[v] != 0) {
            r.vertex[i] = v;
            r.index_x2[i++] = index_x2[v];
        }
    }
    free(delta);
    free(index_x2);
    *out = r;
    return AP_OK;
fail_alloc:
    ap_field_singularities_free(&r);
    free(part);
    free(delta);
    free(index_x2);
    return ap_error_set(err, AP_ENOMEM, -1, "out of memory finding the field's singularities");
}

void ap_field_singularities_free(struct ap_field_singularities *s)
{
    if (!s)
        return;
    free(s->vertex);
    free(s->index_x2);
    memset(s, 0, sizeof *s);
}

/*
 * field_error.c -- the error-driven direction field.
 *
 * [G]   I. Guskov, "An anisotropic mesh parameterization scheme", §1, §3.3
 *       (Figure 6: a field pointing away from a feature, null on it, focuses
 *       the sampling on the feature).
 * [D59] E. W. Dijkstra, "A note on two problems in connexion with graphs",
 *       Numerische Mathematik 1 (1959): the distance D from the hot set.
 *
 * density_f  mean squared distance of face f's vertices to the grid surface
 * Q, T       quantile parameter and the density threshold it picks (by area)
 * hot        faces with density >= T: where the isotropic grid is worst
 * D          edge-graph distance from the hot faces' vertices
 * h_f        the field: grad D / |grad D| on f, times min(1, D_f / (ramp L))
 *
 * Why this shape: the clamped stretch term β (h·∇U)² flattens U along h
 * where h is non-zero, so those faces take less of the square and the grid,
 * whose samples are uniform in the square, puts fewer samples there and more
 * on the null (hot) faces. Pointing along grad D, away from the hot set,
 * packs the cold part towards it ([G] Figure 6). A global scale of h is the
 * same as a scale of β (β (s h·∇U)² = β s² (h·∇U)², and β_max ∝ 1/|h|²), so
 * only the region (Q) and the magnitude profile (ramp) are parameters.
 */
#include "core/field_error.h"

#include "core/approx.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void face_vectors(const struct ap_mesh *m, int f, const double **x)
{
    for (int k = 0; k < 3; k++)
        x[k] = m->xyz + 3 * (size_t)m->tri[3 * (size_t)f + k];
}

static double face_area(const struct ap_mesh *m, int f)
{
    const double *x[3];
    face_vectors(m, f, x);
    double u[3], v[3];
    for (int c = 0; c < 3; c++) {
        u[c] = x[1][c] - x[0][c];
        v[c] = x[2][c] - x[0][c];
    }
    double a = u[1] * v[2] - u[2] * v[1], b = u[2] * v[0] - u[0] * v[2],
           c = u[0] * v[1] - u[1] * v[0];
    return 0.5 * sqrt(a * a + b * b + c * c);
}

void ap_face_error_density(const struct ap_mesh *m, const double *vertex_dist, double *density)
{
    for (int f = 0; f < m->nf; f++) {
        const int *t = m->tri + 3 * (size_t)f;
        double s = 0.0;
        for (int k = 0; k < 3; k++)
            s += vertex_dist[t[k]] * vertex_dist[t[k]];
        density[f] = s / 3.0;
    }
}

static double edge_length(const struct ap_mesh *m, int u, int v)
{
    const double *a = m->xyz + 3 * (size_t)u, *b = m->xyz + 3 * (size_t)v;
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
}

struct ranked {
    double key;
    int id;
};

static int cmp_ranked(const void *a, const void *b)
{
    const struct ranked *x = a, *y = b;
    if (x->key != y->key)
        return x->key < y->key ? -1 : 1;
    return x->id - y->id;
}

/* What every quantile shares: the faces by density with the running area
 * below each, and the vertex graph with its edge lengths (CSR, each edge
 * from both ends; an interior edge appears twice, harmless for Dijkstra). */
struct ap_error_field_base {
    const struct ap_mesh *m;
    const double *density;
    struct ranked *rank; /* nf, ascending density */
    double *below;       /* nf: area of rank[0..i] */
    int *start, *to;     /* nv + 1, 6 nf */
    double *len;         /* 6 nf, aligned with to */
    double diagonal;     /* of the bounding box */
};

static bool rank_faces(struct ap_error_field_base *b)
{
    const struct ap_mesh *m = b->m;
    b->rank = malloc(((size_t)m->nf + 1) * sizeof *b->rank);
    b->below = malloc(((size_t)m->nf + 1) * sizeof *b->below);
    if (!b->rank || !b->below)
        return false;
    for (int f = 0; f < m->nf; f++)
        b->rank[f] = (struct ranked){b->density[f], f};
    qsort(b->rank, (size_t)m->nf, sizeof *b->rank, cmp_ranked);
    double sum = 0.0;
    for (int i = 0; i < m->nf; i++)
        b->below[i] = sum += face_area(m, b->rank[i].id);
    return true;
}

static bool link_vertices(struct ap_error_field_base *b)
{
    const struct ap_mesh *m = b->m;
    size_t nh = 6 * (size_t)m->nf + 1;
    b->start = calloc((size_t)m->nv + 1, sizeof *b->start);
    b->to = malloc(nh * sizeof *b->to);
    b->len = malloc(nh * sizeof *b->len);
    int *fill = malloc(((size_t)m->nv + 1) * sizeof *fill);
    bool ok = b->start && b->to && b->len && fill;
    for (size_t i = 0; ok && i < 3 * (size_t)m->nf; i++)
        b->start[m->tri[i] + 1] += 2;
    for (int v = 0; ok && v < m->nv; v++)
        b->start[v + 1] += b->start[v];
    if (ok)
        memcpy(fill, b->start, (size_t)m->nv * sizeof *fill);
    for (size_t f = 0; ok && f < (size_t)m->nf; f++)
        for (int k = 0; k < 3; k++) {
            int u = m->tri[3 * f + k], v = m->tri[3 * f + (k + 1) % 3];
            double l = edge_length(m, u, v);
            b->len[fill[u]] = l;
            b->to[fill[u]++] = v;
            b->len[fill[v]] = l;
            b->to[fill[v]++] = u;
        }
    free(fill);
    return ok;
}

void ap_error_field_base_free(struct ap_error_field_base *b)
{
    if (!b)
        return;
    free(b->rank);
    free(b->below);
    free(b->start);
    free(b->to);
    free(b->len);
    free(b);
}

enum ap_status ap_error_field_base_build(const struct ap_mesh *m, const double *density,
                                         struct ap_error_field_base **out, struct ap_error *err)
{
    struct ap_error_field_base *b = calloc(1, sizeof *b);
    *out = NULL;
    if (b) {
        b->m = m;
        b->density = density;
        b->diagonal = ap_bbox_diagonal(m->xyz, (size_t)m->nv);
    }
    if (!b || !rank_faces(b) || !link_vertices(b)) {
        ap_error_field_base_free(b);
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory for the error field");
    }
    *out = b;
    return AP_OK;
}

/* The area-weighted Q-quantile of the densities: the smallest density T such
 * that the faces below T hold more than Q of the area (binary search). */
static double area_quantile(const struct ap_error_field_base *b, double q)
{
    int nf = b->m->nf, lo = 0, hi = nf - 1;
    double limit = q * b->below[nf - 1];
    while (lo < hi) {
        int mid = lo + (hi - lo) / 2;
        if (b->below[mid] > limit)
            hi = mid;
        else
            lo = mid + 1;
    }
    return b->rank[lo].key;
}

/* A binary min-heap of (distance, vertex) with lazy deletion. */
struct heap {
    struct ranked *e;
    size_t n, cap;
};

static int heap_push(struct heap *h, double key, int id)
{
    if (h->n == h->cap) {
        size_t cap = h->cap ? 2 * h->cap : 256;
        struct ranked *e = realloc(h->e, cap * sizeof *e);
        if (!e)
            return -1;
        h->e = e;
        h->cap = cap;
    }
    size_t i = h->n++;
    while (i > 0 && h->e[(i - 1) / 2].key > key) {
        h->e[i] = h->e[(i - 1) / 2];
        i = (i - 1) / 2;
    }
    h->e[i].key = key;
    h->e[i].id = id;
    return 0;
}

static struct ranked heap_pop(struct heap *h)
{
    struct ranked top = h->e[0], last = h->e[--h->n];
    size_t i = 0;
    for (;;) {
        size_t c = 2 * i + 1;
        if (c >= h->n)
            break;
        if (c + 1 < h->n && h->e[c + 1].key < h->e[c].key)
            c++;
        if (h->e[c].key >= last.key)
            break;
        h->e[i] = h->e[c];
        i = c;
    }
    if (h->n > 0)
        h->e[i] = last;
    return top;
}

/* D: multi-source Dijkstra from the vertices with D = 0 already set. */
static int dijkstra(const struct ap_error_field_base *b, double *D)
{
    struct heap h = {0};
    for (int v = 0; v < b->m->nv; v++)
        if (D[v] == 0.0 && heap_push(&h, 0.0, v))
            goto fail;
    while (h.n > 0) {
        struct ranked top = heap_pop(&h);
        if (top.key > D[top.id])
            continue;
        for (int j = b->start[top.id]; j < b->start[top.id + 1]; j++) {
            int w = b->to[j];
            double d = top.key + b->len[j];
            if (d < D[w]) {
                D[w] = d;
                if (heap_push(&h, d, w))
                    goto fail;
            }
        }
    }
    free(h.e);
    return 0;
fail:
    free(h.e);
    return -1;
}

/* The unit direction of the gradient of the linear interpolant of D on f
 * (Σ_i D_i n̂ × e_i / 2A, e_i the edge opposite vertex i), or zero. */
static void face_gradient_direction(const struct ap_mesh *m, int f, const double *D, double *g)
{
    const double *x[3];
    face_vectors(m, f, x);
    const int *t = m->tri + 3 * (size_t)f;
    double u[3], v[3], n[3];
    for (int c = 0; c < 3; c++) {
        u[c] = x[1][c] - x[0][c];
        v[c] = x[2][c] - x[0][c];
    }
    n[0] = u[1] * v[2] - u[2] * v[1];
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
    g[0] = g[1] = g[2] = 0.0;
    for (int i = 0; i < 3; i++) {
        const double *p = x[(i + 1) % 3], *q = x[(i + 2) % 3];
        double e[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
        g[0] += D[t[i]] * (n[1] * e[2] - n[2] * e[1]); /* N x e, N = 2A n̂ */
        g[1] += D[t[i]] * (n[2] * e[0] - n[0] * e[2]);
        g[2] += D[t[i]] * (n[0] * e[1] - n[1] * e[0]);
    }
    double len = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    for (int c = 0; c < 3; c++)
        g[c] = len > 0.0 ? g[c] / len : 0.0;
}

enum ap_status ap_error_field_make(const struct ap_error_field_base *b,
                                   const struct ap_error_field_params *p, double *directions,
                                   struct ap_error *err)
{
    const struct ap_mesh *m = b->m;
    const double *density = b->density;
    if (!(p->quantile >= 0.0 && p->quantile < 1.0))
        return ap_error_set(err, AP_EINVAL, -1, "field quantile: must be in [0, 1), got %g",
                            p->quantile);
    if (!(p->ramp >= 0.0 && isfinite(p->ramp)))
        return ap_error_set(err, AP_EINVAL, -1, "field ramp: must be finite and >= 0, got %g",
                            p->ramp);
    double *D = malloc(((size_t)m->nv + 1) * sizeof *D);
    if (!D)
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory for the error field");
    double T = area_quantile(b, p->quantile);
    for (int v = 0; v < m->nv; v++)
        D[v] = INFINITY;
    int hot = 0;
    for (int f = 0; f < m->nf; f++)
        if (density[f] >= T && density[f] > 0.0) {
            hot++;
            for (int k = 0; k < 3; k++)
                D[m->tri[3 * (size_t)f + k]] = 0.0;
        }
    if (hot > 0 && dijkstra(b, D)) {
        free(D);
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory for the error field");
    }
    double width = p->ramp * b->diagonal;
    for (int f = 0; f < m->nf; f++) {
        double *h = directions + 3 * (size_t)f;
        const int *t = m->tri + 3 * (size_t)f;
        double Df = (D[t[0]] + D[t[1]] + D[t[2]]) / 3.0;
        bool is_hot = hot == 0 || (density[f] >= T && density[f] > 0.0);
        face_gradient_direction(m, f, D, h);
        double mag = is_hot ? 0.0 : width > 0.0 ? fmin(1.0, Df / width) : 1.0;
        for (int c = 0; c < 3; c++)
            h[c] *= mag;
    }
    free(D);
    return AP_OK;
}

enum ap_status ap_field_from_error(const struct ap_mesh *m, const double *density,
                                   const struct ap_error_field_params *p, double *directions,
                                   struct ap_error *err)
{
    struct ap_error_field_base *b;
    enum ap_status st = ap_error_field_base_build(m, density, &b, err);
    if (st != AP_OK)
        return st;
    st = ap_error_field_make(b, p, directions, err);
    ap_error_field_base_free(b);
    return st;
}

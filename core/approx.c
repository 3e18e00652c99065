/*
 * approx.c -- the approximation error of a remeshed grid against the original
 * surface: one-sided RMS and maximum distances, both ways.
 *
 * [ASP02] N. Aspert, D. Santa-Cruz, T. Ebrahimi, "MESH: measuring errors
 *         between surfaces using the Hausdorff distance", ICME 2002: the
 *         one-sided distance d(p, S') = min over S' of |p - p'|, its RMS over
 *         S's area (sqrt(∫_S d² dA / |S|)) and its maximum, estimated from
 *         points sampled on S; symmetric figures are the two one-sided ones.
 * [E05]   C. Ericson, "Real-Time Collision Detection", §5.1.5 (closest point
 *         on a triangle: point_triangle.c) and §6.3 (the BVH: bvh.c).
 *
 * M, G          original mesh, grid surface
 * rms, max      forward, from M to G            [ASP02] d_rms(M, G), d_max
 * rms_back ...  back, from G to M
 * scale         M's bounding-box diagonal; every figure is divided by it
 *
 * Sampling (see sample_stratified): the triangles are taken in their BVH
 * order (median splits for M, the grid's recursive halving for G), so the
 * cumulative area runs through space coherently; each triangle gets a share
 * of the n points in proportion to its area (systematic rounding, no random
 * counts) and its exact area as their total weight; inside it, shifted R2
 * low-discrepancy points. Then adaptive refinement (see refine): the error
 * concentrates on small spots, so the strata holding the top of the
 * estimate get more points of the same sequence. Stratified and
 * low-discrepancy points give a far lower variance than independent points:
 * docs/approximation.md has the seed spreads behind AP_APPROX_SAMPLES.
 * Consecutive points are close in space: each query starts from the
 * previous answer (ap_bvh_nearest's hint; for the back pass, the face of M
 * under the grid cell) and prunes most of the tree.
 */
#include "core/approx.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/bvh.h"

/* A triangle's share of the samples: points first .. first+count-1, which
 * stand for `area` (the triangle's, plus that of point-less ones before it). */
struct stratum {
    int first, count, slot; /* slot: the triangle in the sampled surface's BVH */
    double area, sx, sy;    /* sx, sy: the seeded shift of its R2 points */
};

/* Points on a surface, grouped by stratum. */
struct samples {
    int n, ns;
    double *p;          /* 3n */
    struct stratum *st; /* ns <= n */
};

struct ap_approx_ref {
    const struct ap_mesh *m;
    struct ap_bvh bvh;           /* M's faces */
    int *slot_of_face;           /* inverse of bvh.id */
    struct samples full, coarse; /* on M */
    double scale;
    uint64_t seed;
};

/* SplitMix64 (Steele, Lea, Flood, OOPSLA 2014): a stateless hash of seed and
 * index, so every sample is reproducible on its own. */
static uint64_t mix64(uint64_t z)
{
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static double unit(uint64_t *s)
{
    *s = mix64(*s);
    return (double)(*s >> 11) * (1.0 / 9007199254740992.0);
}

static double tri_area(const double *c)
{
    double u[3], v[3];
    for (int k = 0; k < 3; k++) {
        u[k] = c[3 + k] - c[k];
        v[k] = c[6 + k] - c[k];
    }
    double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2],
           z = u[0] * v[1] - u[1] * v[0];
    return 0.5 * sqrt(x * x + y * y + z * z);
}

/* Total area of the BVH's triangles (slot order). */
static double bvh_area(const struct ap_bvh *b)
{
    double a = 0.0;
    for (int s = 0; s < b->ntri; s++)
        a += tri_area(b->corners + 9 * (size_t)s);
    return a;
}

/* Point (x, y) of the unit square mapped onto triangle c (9 doubles) by the
 * area-preserving fold: the half x + y > 1 is reflected onto the other. */
static void square_to_triangle(double x, double y, const double *c, double *p)
{
    if (x + y > 1.0) {
        x = 1.0 - x;
        y = 1.0 - y;
    }
    for (int d = 0; d < 3; d++)
        p[d] = c[d] + x * (c[3 + d] - c[d]) + y * (c[6 + d] - c[d]);
}

/* The i-th point of stratum t: R2 point i, shifted, folded into its triangle. */
static void stratum_point(const struct ap_bvh *src, const struct stratum *t, int i, double *p)
{
    const double g = 1.32471795724474602596, a1 = 1.0 / g, a2 = 1.0 / (g * g);
    double x = t->sx + i * a1, y = t->sy + i * a2;
    square_to_triangle(x - floor(x), y - floor(y), src->corners + 9 * (size_t)t->slot, p);
}

/* n stratified area-uniform points on the triangles of b (total area > 0),
 * as described at the top of the file. */
static void sample_stratified(const struct ap_bvh *b, double total, int n, uint64_t seed,
                              struct samples *sm)
{
    double cum = 0.0, pending = 0.0;
    int k = 0;
    sm->ns = 0;
    for (int s = 0; s < b->ntri; s++) {
        double area = tri_area(b->corners + 9 * (size_t)s);
        cum += area;
        pending += area;
        int upto = s + 1 == b->ntri ? n : (int)fmin(floor(n * (cum / total) + 0.5), (double)n);
        if (upto <= k)
            continue;
        struct stratum *t = &sm->st[sm->ns++];
        uint64_t r = seed ^ mix64((uint64_t)s);
        t->first = k;
        t->count = upto - k;
        t->slot = s;
        t->area = pending;
        t->sx = unit(&r);
        t->sy = unit(&r);
        for (int i = 0; i < t->count; i++, k++)
            stratum_point(b, t, i, sm->p + 3 * (size_t)k);
        pending = 0.0;
    }
    sm->st[sm->ns - 1].area += pending; /* triangles after the n-th point */
}

static enum ap_status check_mesh(const struct ap_mesh *m, struct ap_error *err)
{
    if (!m || m->nv < 3 || m->nf < 1 || !m->xyz || !m->tri)
        return ap_error_set(err, AP_EINVAL, -1, "approximation: no mesh, or an empty one");
    for (size_t i = 0; i < 3 * (size_t)m->nf; i++)
        if (m->tri[i] < 0 || m->tri[i] >= m->nv)
            return ap_error_set(err, AP_EINDEX, (long)(i / 3),
                                "approximation: face %ld refers to vertex %d of %d", (long)(i / 3),
                                m->tri[i], m->nv);
    for (size_t i = 0; i < 3 * (size_t)m->nv; i++)
        if (!isfinite(m->xyz[i]))
            return ap_error_set(err, AP_ENONFINITE, (long)(i / 3),
                                "approximation: vertex %ld is not finite", (long)(i / 3));
    return AP_OK;
}

double ap_bbox_diagonal(const double *xyz, size_t n)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < 3 * n; i++) {
        lo[i % 3] = fmin(lo[i % 3], xyz[i]);
        hi[i % 3] = fmax(hi[i % 3], xyz[i]);
    }
    return sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

static void samples_free(struct samples *s)
{
    free(s->p);
    free(s->st);
    s->p = NULL;
    s->st = NULL;
}

/* n samples on b's triangles of total area `area` (> 0). */
static enum ap_status samples_draw(const struct ap_bvh *b, double area, int n, uint64_t seed,
                                   struct samples *s, struct ap_error *err)
{
    s->n = n;
    s->p = malloc(3 * (size_t)n * sizeof *s->p);
    s->st = malloc((size_t)n * sizeof *s->st);
    if (!s->p || !s->st) {
        samples_free(s);
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory for %d surface samples", n);
    }
    sample_stratified(b, area, n, seed, s);
    return AP_OK;
}

enum ap_status ap_approx_ref_build(const struct ap_mesh *m, int samples, int coarse_samples,
                                   uint64_t seed, struct ap_approx_ref **out, struct ap_error *err)
{
    enum ap_status st = check_mesh(m, err);
    if (st != AP_OK)
        return st;
    if (samples < 1 || coarse_samples < 1)
        return ap_error_set(err, AP_EINVAL, -1, "approximation: %d samples, %d coarse: need >= 1",
                            samples, coarse_samples);
    struct ap_approx_ref *r = calloc(1, sizeof *r);
    double *corners = malloc(9 * (size_t)m->nf * sizeof *corners);
    if (!r || !corners) {
        st = ap_error_set(err, AP_ENOMEM, -1, "out of memory for the approximation reference");
        goto fail;
    }
    for (size_t f = 0; f < (size_t)m->nf; f++)
        for (int c = 0; c < 3; c++)
            memcpy(corners + 9 * f + 3 * c, m->xyz + 3 * (size_t)m->tri[3 * f + c],
                   3 * sizeof(double));
    st = ap_bvh_build(corners, m->nf, &r->bvh, err);
    if (st != AP_OK)
        goto fail;
    r->slot_of_face = malloc((size_t)m->nf * sizeof *r->slot_of_face);
    if (!r->slot_of_face) {
        st = ap_error_set(err, AP_ENOMEM, -1, "out of memory for the approximation reference");
        goto fail;
    }
    for (int sl = 0; sl < m->nf; sl++)
        r->slot_of_face[r->bvh.id[sl]] = sl;
    double area = bvh_area(&r->bvh);
    r->scale = ap_bbox_diagonal(m->xyz, (size_t)m->nv);
    if (!(area > 0.0) || !(r->scale > 0.0)) {
        st = ap_error_set(err, AP_EZEROAREA, -1, "approximation: the mesh has no area");
        goto fail;
    }
    r->m = m;
    r->seed = seed;
    st = samples_draw(&r->bvh, area, samples, mix64(seed), &r->full, err);
    if (st == AP_OK)
        st =
            samples_draw(&r->bvh, area, coarse_samples, mix64(seed ^ 0xc0a45eULL), &r->coarse, err);
    if (st != AP_OK)
        goto fail;
    free(corners);
    *out = r;
    return AP_OK;
fail:
    free(corners);
    ap_approx_ref_free(r);
    return st;
}

void ap_approx_ref_free(struct ap_approx_ref *ref)
{
    if (!ref)
        return;
    ap_bvh_free(&ref->bvh);
    free(ref->slot_of_face);
    samples_free(&ref->full);
    samples_free(&ref->coarse);
    free(ref);
}

double ap_approx_ref_scale(const struct ap_approx_ref *ref)
{
    return ref->scale;
}

struct grid_surface {
    struct ap_bvh bvh;
    int *hint; /* per slot: the BVH slot of M's face under the cell's corner, or NULL */
};

struct emit {
    const struct ap_grid *g;
    const int *slot_of_face; /* M's face -> slot in M's BVH */
    int nf;                  /* M's faces */
    double *corners;
    int *hint;
    size_t t;
};

/* Cell (i, j) as two triangles split along (j,i)-(j+1,i+1). */
static void emit_cell(struct emit *e, int i, int j)
{
    size_t c = (size_t)e->g->cols, s00 = j * c + i, s01 = s00 + 1, s10 = s00 + c, s11 = s10 + 1;
    size_t tri[2][3] = {{s00, s01, s11}, {s00, s11, s10}};
    for (int h = 0; h < 2; h++, e->t++) {
        for (int k = 0; k < 3; k++)
            memcpy(e->corners + 9 * e->t + 3 * k, e->g->points + 3 * tri[h][k], 3 * sizeof(double));
        if (e->hint) {
            int f = e->g->face[s00];
            e->hint[e->t] = f >= 0 && f < e->nf ? e->slot_of_face[f] : -1;
        }
    }
}

/* Cells [i0,i1) x [j0,j1), the longer side halved first: a space-filling
 * order of the grid, so the BVH (built in this order) follows it. */
static void emit_cells(struct emit *e, int i0, int i1, int j0, int j1)
{
    if (i1 - i0 == 1 && j1 - j0 == 1) {
        emit_cell(e, i0, j0);
    } else if (i1 - i0 >= j1 - j0) {
        emit_cells(e, i0, (i0 + i1) / 2, j0, j1);
        emit_cells(e, (i0 + i1) / 2, i1, j0, j1);
    } else {
        emit_cells(e, i0, i1, j0, (j0 + j1) / 2);
        emit_cells(e, i0, i1, (j0 + j1) / 2, j1);
    }
}

/* The grid surface G: two triangles per cell; with g->face, each slot gets
 * a hint for the back queries (the face of M its corner lies on). */
static enum ap_status grid_surface_build(const struct ap_approx_ref *ref, const struct ap_grid *g,
                                         struct grid_surface *gs, struct ap_error *err)
{
    size_t nt = 2 * (size_t)(g->rows - 1) * (size_t)(g->cols - 1);
    struct emit e = {g, ref->slot_of_face, ref->m->nf, malloc(9 * nt * sizeof(double)), NULL, 0};
    enum ap_status st;
    gs->hint = NULL;
    if (g->face)
        gs->hint = e.hint = malloc(nt * sizeof *e.hint);
    if (!e.corners || (g->face && !e.hint)) {
        st = ap_error_set(err, AP_ENOMEM, -1, "out of memory for a %dx%d grid's triangles", g->rows,
                          g->cols);
        goto fail;
    }
    emit_cells(&e, 0, g->cols - 1, 0, g->rows - 1);
    st = ap_bvh_build_in_order(e.corners, (int)nt, &gs->bvh, err);
    if (st != AP_OK)
        goto fail;
    free(e.corners);
    return AP_OK;
fail:
    free(e.corners);
    free(gs->hint);
    gs->hint = NULL;
    return st;
}

static void grid_surface_free(struct grid_surface *gs)
{
    ap_bvh_free(&gs->bvh);
    free(gs->hint);
    gs->hint = NULL;
}

static enum ap_status check_grid(const struct ap_grid *g, struct ap_error *err)
{
    if (!g || g->rows < 2 || g->cols < 2 || !g->points)
        return ap_error_set(err, AP_EINVAL, -1, "approximation: a grid needs >= 2x2 samples");
    if ((double)(g->rows - 1) * (g->cols - 1) * 2.0 > 2147483647.0)
        return ap_error_set(err, AP_ELIMIT, -1, "approximation: grid %dx%d has too many cells",
                            g->rows, g->cols);
    for (size_t i = 0; i < 3 * (size_t)g->rows * (size_t)g->cols; i++)
        if (!isfinite(g->points[i]))
            return ap_error_set(err, AP_EINVAL, (long)(i / 3),
                                "approximation: grid sample %ld is not finite", (long)(i / 3));
    return AP_OK;
}

struct contribution {
    double c; /* the stratum's estimated share of ∫ d² */
    int t;
};

static int cmp_contribution(const void *a, const void *b)
{
    const struct contribution *x = a, *y = b;
    if (x->c != y->c)
        return x->c > y->c ? -1 : 1;
    return x->t - y->t;
}

/* Adaptive refinement: the error concentrates on small spots (a sharp tip
 * the grid cuts off), where a few points per triangle give a noisy integral.
 * The strata that hold the top REFINE_SHARE of the estimate (at most
 * REFINE_MAX of the points) get REFINE_FACTOR times as many points of the
 * same R2 sequence, which continues the stratum's even spread. */
#define REFINE_SHARE  0.5
#define REFINE_MAX    0.03125
#define REFINE_FACTOR 8

/* Σ over the strata of area·mean d², refined; *max2 grows with new points. */
static double refine(const struct ap_bvh *target, const struct ap_bvh *src, const struct samples *s,
                     struct contribution *c, double total, double *max2)
{
    qsort(c, (size_t)s->ns, sizeof *c, cmp_contribution);
    double done = 0.0, sum = total, d2;
    long budget = (long)(REFINE_MAX * s->n), hint = -1;
    for (int r = 0; r < s->ns && done < REFINE_SHARE * total && budget > 0; r++) {
        const struct stratum *t = &s->st[c[r].t];
        double sum_t = c[r].c / t->area * t->count, p[3];
        int extra = (REFINE_FACTOR - 1) * t->count;
        for (int i = t->count; i < t->count + extra; i++) {
            stratum_point(src, t, i, p);
            hint = ap_bvh_nearest(target, p, (int)hint, &d2, NULL);
            sum_t += d2;
            *max2 = fmax(*max2, d2);
        }
        sum += t->area * sum_t / (t->count + extra) - c[r].c;
        done += c[r].c;
        budget -= t->count;
    }
    return sum;
}

/* Distances of the points of s (drawn on src) to the triangles of target:
 * the area-weighted RMS and the maximum. Each query is hinted by the
 * previous answer, or by hint[slot] (a target slot near src's slot, if
 * hint is non-NULL) at the start of a stratum. c: scratch of s->ns. */
static void distances(const struct ap_bvh *target, const struct ap_bvh *src, const int *hint_of,
                      const struct samples *s, struct contribution *c, double *rms, double *max)
{
    double total = 0.0, area = 0.0, mx = 0.0, d2;
    int hint = -1;
    for (int t = 0; t < s->ns; t++) {
        const struct stratum *st = &s->st[t];
        double sum = 0.0;
        if (hint_of && hint_of[st->slot] >= 0)
            hint = hint_of[st->slot];
        for (int k = st->first; k < st->first + st->count; k++) {
            hint = ap_bvh_nearest(target, s->p + 3 * (size_t)k, hint, &d2, NULL);
            sum += d2;
            mx = fmax(mx, d2);
        }
        c[t].c = st->area * sum / st->count;
        c[t].t = t;
        total += c[t].c;
        area += st->area;
    }
    if (total > 0.0)
        total = refine(target, src, s, c, total, &mx);
    *rms = sqrt(total / area);
    *max = sqrt(mx);
}

/* Back: samples on G measured against M; G's corners if G has no area. */
static enum ap_status measure_back(const struct ap_approx_ref *ref, const struct grid_surface *gs,
                                   const struct ap_grid *g, struct contribution *c, double *rms,
                                   double *max, struct ap_error *err)
{
    const struct ap_bvh *gb = &gs->bvh;
    double area = bvh_area(gb);
    if (area > 0.0) {
        struct samples s = {0};
        enum ap_status st =
            samples_draw(gb, area, ref->full.n, mix64(ref->seed ^ 0xbac4ULL), &s, err);
        if (st != AP_OK)
            return st;
        distances(&ref->bvh, gb, gs->hint, &s, c, rms, max);
        samples_free(&s);
    } else { /* every corner at one point or on one line: the corners count alike */
        double sum = 0.0, mx = 0.0, d2;
        int n = g->rows * g->cols, hint = -1;
        for (int k = 0; k < n; k++) {
            hint = ap_bvh_nearest(&ref->bvh, g->points + 3 * (size_t)k, hint, &d2, NULL);
            sum += d2;
            mx = fmax(mx, d2);
        }
        *rms = sqrt(sum / n);
        *max = sqrt(mx);
    }
    *rms /= ref->scale;
    *max /= ref->scale;
    return AP_OK;
}

/* Each vertex of M to G, relative to the diagonal. */
static void vertex_distances(const struct ap_approx_ref *ref, const struct ap_bvh *gb, double *d)
{
    int hint = -1;
    for (int v = 0; v < ref->m->nv; v++) {
        double d2;
        hint = ap_bvh_nearest(gb, ref->m->xyz + 3 * (size_t)v, hint, &d2, NULL);
        d[v] = sqrt(d2) / ref->scale;
    }
}

enum ap_status ap_approx_measure(const struct ap_approx_ref *ref, const struct ap_grid *g,
                                 enum ap_approx_mode mode, struct ap_approx *out,
                                 double *vertex_dist, struct ap_error *err)
{
    struct grid_surface gs;
    struct ap_approx a = {NAN, NAN, NAN, NAN};
    if (!ref || !out)
        return ap_error_set(err, AP_EINVAL, -1, "approximation: no reference or no output");
    enum ap_status st = check_grid(g, err);
    if (st != AP_OK)
        return st;
    struct contribution *c = malloc((size_t)ref->full.n * sizeof *c);
    if (!c)
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory for %d samples", ref->full.n);
    st = grid_surface_build(ref, g, &gs, err);
    if (st != AP_OK)
        goto free_c;
    const struct samples *s = mode == AP_APPROX_COARSE ? &ref->coarse : &ref->full;
    distances(&gs.bvh, &ref->bvh, NULL, s, c, &a.rms, &a.max);
    a.rms /= ref->scale;
    a.max /= ref->scale;
    if (mode == AP_APPROX_FULL)
        st = measure_back(ref, &gs, g, c, &a.rms_back, &a.max_back, err);
    if (st == AP_OK && vertex_dist)
        vertex_distances(ref, &gs.bvh, vertex_dist);
    grid_surface_free(&gs);
    if (st == AP_OK)
        *out = a;
free_c:
    free(c);
    return st;
}

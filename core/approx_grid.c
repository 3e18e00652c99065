/*
 * approx_grid.c -- the grid surface G of the approximation figures
 * (core/approx.c): its triangles, areas, active set and BVH.
 *
 * Order: the cells in the Morton order of (i, j), two triangles per cell;
 * the BVH is built in this order without a sort, split on the codes
 * (core/bvh.c): its nodes are the quadtree's squares. Consecutive samples
 * drawn in slot order are close in space.
 *
 * Active triangles: a triangle whose three samples lie on one face f of M
 * (the sample's g->face, its g->bary reproducing g->points) is a piece of f,
 * so it lies on M and M covers it: its forward and back distances are zero
 * and the back pass draws no sample on it. Everything else is active. When
 * the grid is finer than M this skips most of G; the error then lives on the
 * active strips along M's edges, which get all of the samples.
 */
#include "core/approx_grid.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/vec3.h"

#define BARY_TOL 1e-12 /* as core/remesh.c: a sample on a face's edge counts as on it */

struct emit {
    const struct ap_grid *g;
    const int *on_face; /* per sample: the face it lies on, or -1 */
    int *tri;           /* 3 per slot */
    uint32_t *code;     /* per slot: the 2D Morton code of its cell */
    int *slot_of_tri;
    double *area;
    bool *active;
    int s;
};

double ap_triangle_area(const double *a, const double *b, const double *c)
{
    double u[3], v[3], n[3];
    sub3(b, a, u);
    sub3(c, a, v);
    cross3(u, v, n);
    return 0.5 * sqrt(dot3(n, n));
}

/* Cell (i, j) as two triangles split along (j,i)-(j+1,i+1). */
static void emit_cell(struct emit *e, int i, int j)
{
    int c = e->g->cols, s00 = j * c + i, s01 = s00 + 1, s10 = s00 + c, s11 = s10 + 1;
    int corners[2][3] = {{s00, s01, s11}, {s00, s11, s10}};
    uint32_t code = ap_morton_spread2((uint32_t)i) | ap_morton_spread2((uint32_t)j) << 1;
    for (int h = 0; h < 2; h++, e->s++) {
        int *t = e->tri + 3 * (size_t)e->s;
        memcpy(t, corners[h], sizeof corners[h]);
        e->code[e->s] = code;
        e->slot_of_tri[ap_grid_tri(e->g, i, j, h)] = e->s;
        const double *p = e->g->points;
        e->area[e->s] =
            ap_triangle_area(p + 3 * (size_t)t[0], p + 3 * (size_t)t[1], p + 3 * (size_t)t[2]);
        int f = e->on_face ? e->on_face[t[0]] : -1;
        e->active[e->s] = f < 0 || e->on_face[t[1]] != f || e->on_face[t[2]] != f;
    }
}

/* The cells of quadrant [i0, i0+size) x [j0, j0+size) that are in the
 * grid, in Morton order (i in the even bits): the BVH's quadtree. */
static void emit_quadrant(struct emit *e, int i0, int j0, int size)
{
    if (i0 >= e->g->cols - 1 || j0 >= e->g->rows - 1)
        return;
    if (size == 1) {
        emit_cell(e, i0, j0);
        return;
    }
    int h = size / 2;
    emit_quadrant(e, i0, j0, h);
    emit_quadrant(e, i0 + h, j0, h);
    emit_quadrant(e, i0, j0 + h, h);
    emit_quadrant(e, i0 + h, j0 + h, h);
}

/* The face sample s lies on: g->face[s] if g->bary[s] are barycentrics of
 * a point of that face (>= -BARY_TOL, summing to 1) that reproduce
 * g->points[s] to round-off; else -1. */
static int sample_face(const struct ap_grid *g, const struct ap_mesh *m, int s)
{
    int f = g->face[s];
    if (f < 0 || f >= m->nf)
        return -1;
    const double *b = g->bary + 3 * (size_t)s, *p = g->points + 3 * (size_t)s;
    if (!(b[0] >= -BARY_TOL && b[1] >= -BARY_TOL && b[2] >= -BARY_TOL) ||
        !(fabs(b[0] + b[1] + b[2] - 1.0) <= 1e-9))
        return -1;
    double e2 = 0.0, r2 = 0.0;
    for (int c = 0; c < 3; c++) {
        double x = 0.0;
        for (int k = 0; k < 3; k++) {
            double v = m->xyz[3 * (size_t)m->tri[3 * (size_t)f + k] + c];
            x += b[k] * v;
            r2 += v * v;
        }
        e2 += (x - p[c]) * (x - p[c]);
    }
    return e2 <= 1e-24 * r2 ? f : -1;
}

enum ap_status ap_grid_surface_build(const struct ap_grid *g, const struct ap_mesh *m,
                                     struct ap_grid_surface *gs, struct ap_error *err)
{
    size_t ns = (size_t)g->rows * (size_t)g->cols, nt = 2 * (size_t)(g->rows - 1) * (g->cols - 1);
    bool faces = m && g->face && g->bary;
    struct emit e = {g,
                     NULL,
                     malloc(3 * nt * sizeof(int)),
                     malloc(nt * sizeof(uint32_t)),
                     malloc(nt * sizeof(int)),
                     malloc(nt * sizeof(double)),
                     malloc(nt * sizeof(bool)),
                     0};
    int *on_face = faces ? malloc(ns * sizeof *on_face) : NULL;
    double *cum = malloc(nt * sizeof *cum);
    enum ap_status st = AP_ENOMEM;
    memset(gs, 0, sizeof *gs);
    if (!e.tri || !e.code || !e.slot_of_tri || !e.area || !e.active || !cum || (faces && !on_face))
        goto fail;
    for (size_t s = 0; faces && s < ns; s++)
        on_face[s] = sample_face(g, m, (int)s);
    e.on_face = on_face;
    int size = 1;
    while (size < g->cols - 1 || size < g->rows - 1)
        size *= 2;
    emit_quadrant(&e, 0, 0, size);
    double area = 0.0, sum = 0.0;
    for (size_t s = 0; s < nt; s++) {
        area += e.area[s];
        sum += e.active[s] ? e.area[s] : 0.0;
        cum[s] = sum;
    }
    st = ap_bvh_build_sorted(g->points, e.tri, e.code, (int)nt, &gs->bvh, err);
    e.tri = NULL; /* adopted, or freed */
    if (st != AP_OK)
        goto fail;
    free(on_face);
    free(e.code);
    free(e.active);
    *gs = (struct ap_grid_surface){g, gs->bvh, e.slot_of_tri, e.area, cum, area, sum};
    return AP_OK;
fail:
    free(e.tri);
    free(e.code);
    free(e.slot_of_tri);
    free(e.area);
    free(e.active);
    free(cum);
    free(on_face);
    if (st == AP_ENOMEM)
        ap_error_set(err, AP_ENOMEM, -1, "out of memory for a %dx%d grid's triangles", g->rows,
                     g->cols);
    return st;
}

void ap_grid_surface_free(struct ap_grid_surface *gs)
{
    if (!gs)
        return;
    ap_bvh_free(&gs->bvh);
    free(gs->slot_of_tri);
    free(gs->tri_area);
    free(gs->cum_active);
    memset(gs, 0, sizeof *gs);
}

/* x clamped to [0, 1]; NaN goes to 0. */
static double clamp01(double x)
{
    return x > 0.0 ? (x < 1.0 ? x : 1.0) : 0.0;
}

int ap_grid_point_at(const struct ap_grid *g, double u, double v, double q[3])
{
    double x = clamp01(u) * (g->cols - 1), y = clamp01(v) * (g->rows - 1);
    int i = (int)x, j = (int)y;
    i = i > g->cols - 2 ? g->cols - 2 : i;
    j = j > g->rows - 2 ? g->rows - 2 : j;
    double fu = x - i, fv = y - j;
    int half = fv > fu;
    if (q) { /* half 0: s00 + (fu-fv)(s01-s00) + fv(s11-s00); half 1: mirrored */
        const double *p00 = g->points + 3 * ((size_t)j * g->cols + i), *p11 = p00 + 3 * g->cols + 3,
                     *pk = half ? p00 + 3 * g->cols : p00 + 3;
        double a = half ? fv - fu : fu - fv, b = half ? fu : fv;
        for (int c = 0; c < 3; c++)
            q[c] = p00[c] + a * (pk[c] - p00[c]) + b * (p11[c] - p00[c]);
    }
    return ap_grid_tri(g, i, j, half);
}

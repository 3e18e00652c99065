/*
 * picture_coverage.c -- the raster layer for faces smaller than a couple of
 * pixels: exact area coverage, so a million sub-pixel triangles give the
 * same image as drawing them all, antialiased, at O(F) cost.
 *
 * [SH] I. Sutherland, G. Hodgman, "Reentrant polygon clipping", CACM 17
 *      (1974): the triangle is clipped to each pixel square it overlaps
 *      (first to the column strip, then to each row of it); the clipped
 *      polygon's area (shoelace formula) is the face's coverage of that pixel.
 *
 * acc[4p..4p+3]  sum over faces of area * (r, g, b) / 255, and sum of area,
 *                for pixel p; the resolved colour is the area-weighted mean,
 *                its alpha min(1, sum of area) (partly covered pixels on the
 *                silhouette blend with what is under them)
 * zmax, band     with depth (3D views): pass 1 keeps over each pixel the
 *                nearest depth of the faces whose bounding box overlaps it;
 *                pass 2 adds a face to a pixel only if its depth is within
 *                band of that, so a far layer does not bleed through a near one
 */
#include <math.h>
#include <stdlib.h>

#include "api/picture_internal.h"

#define MAXV 8 /* a triangle clipped by 4 half-planes has at most 7 vertices */

int pic_coverage_init(struct pic_coverage *c, int w, int h, bool depth, double band)
{
    size_t n = (size_t)w * (size_t)h;
    c->w = w;
    c->h = h;
    c->band = (float)band;
    c->acc = calloc(4 * n, sizeof *c->acc);
    c->zmax = NULL;
    if (c->acc && depth) {
        c->zmax = malloc(n * sizeof *c->zmax);
        if (c->zmax)
            for (size_t i = 0; i < n; i++)
                c->zmax[i] = -INFINITY;
    }
    if (!c->acc || (depth && !c->zmax)) {
        pic_coverage_free(c);
        return -1;
    }
    return 0;
}

void pic_coverage_free(struct pic_coverage *c)
{
    free(c->acc);
    free(c->zmax);
    c->acc = NULL;
    c->zmax = NULL;
}

/* Keeps the part of polygon in (n vertices) where sign * (p[axis] - at) >= 0. */
static int clip(const double (*in)[2], int n, double (*out)[2], int axis, double at, double sign)
{
    int m = 0;
    for (int i = 0; i < n; i++) {
        const double *a = in[i], *b = in[(i + 1) % n];
        double da = sign * (a[axis] - at), db = sign * (b[axis] - at);
        if (da >= 0) {
            out[m][0] = a[0];
            out[m][1] = a[1];
            m++;
        }
        if ((da >= 0) != (db >= 0)) {
            double t = da / (da - db);
            out[m][0] = a[0] + t * (b[0] - a[0]);
            out[m][1] = a[1] + t * (b[1] - a[1]);
            m++;
        }
    }
    return m;
}

static double poly_area(const double (*p)[2], int n)
{
    double s = 0;
    for (int i = 0; i < n; i++) {
        const double *a = p[i], *b = p[(i + 1) % n];
        s += a[0] * b[1] - a[1] * b[0];
    }
    return 0.5 * fabs(s);
}

struct box {
    int i0, i1, j0, j1; /* pixel columns i0..i1, rows j0..j1, inside the image */
    bool whole;         /* the face's bounding box lies inside the image */
    double x0, x1, y0, y1;
};

static bool pixel_box(const struct pic_coverage *c, const float x[3], const float y[3],
                      struct box *b)
{
    double x0 = pic_min3(x), x1 = pic_max3(x), y0 = pic_min3(y), y1 = pic_max3(y);
    if (!(x1 >= 0 && y1 >= 0 && x0 < c->w && y0 < c->h))
        return false;
    b->i0 = x0 < 0 ? 0 : (int)x0;
    b->j0 = y0 < 0 ? 0 : (int)y0;
    b->i1 = x1 >= c->w ? c->w - 1 : (int)x1;
    b->j1 = y1 >= c->h ? c->h - 1 : (int)y1;
    b->whole = x0 >= 0 && y0 >= 0 && x1 < c->w && y1 < c->h;
    b->x0 = x0, b->x1 = x1, b->y0 = y0, b->y1 = y1;
    return true;
}

void pic_coverage_depth(struct pic_coverage *c, const float x[3], const float y[3], float z)
{
    struct box b;
    if (!c->zmax || !pixel_box(c, x, y, &b))
        return;
    for (int j = b.j0; j <= b.j1; j++)
        for (int i = b.i0; i <= b.i1; i++) {
            float *zm = &c->zmax[(size_t)j * c->w + i];
            if (z > *zm)
                *zm = z;
        }
}

static void deposit(struct pic_coverage *c, int i, int j, float z, double area, struct pic_rgb col)
{
    size_t p = (size_t)j * c->w + i;
    if (c->zmax && z < c->zmax[p] - c->band)
        return;
    float *a = c->acc + 4 * p;
    a[0] += (float)(area * col.r / 255.0);
    a[1] += (float)(area * col.g / 255.0);
    a[2] += (float)(area * col.b / 255.0);
    a[3] += (float)area;
}

void pic_coverage_add(struct pic_coverage *c, const float x[3], const float y[3], float z,
                      struct pic_rgb col)
{
    struct box b;
    if (!pixel_box(c, x, y, &b))
        return;
    double tri[3][2] = {{x[0], y[0]}, {x[1], y[1]}, {x[2], y[2]}};
    if (b.whole && b.i0 == b.i1 && b.j0 == b.j1) {
        /* inside one pixel (the common case for tiny faces) */
        deposit(c, b.i0, b.j0, z, poly_area((const double(*)[2])tri, 3), col);
        return;
    }
    /* clip only against the pixel lines that cross the bounding box */
    double s1[MAXV][2], col_poly[MAXV][2], r1[MAXV][2], cell[MAXV][2];
    for (int i = b.i0; i <= b.i1; i++) {
        int n = 3;
        const double(*poly)[2] = (const double(*)[2])tri;
        if (i > b.x0) {
            n = clip(poly, n, s1, 0, i, 1.0);
            poly = (const double(*)[2])s1;
        }
        if (i + 1 < b.x1) {
            n = clip(poly, n, col_poly, 0, i + 1, -1.0);
            poly = (const double(*)[2])col_poly;
        }
        if (n < 3)
            continue;
        for (int j = b.j0; j <= b.j1; j++) {
            int m = n;
            const double(*q)[2] = poly;
            if (j > b.y0) {
                m = clip(q, m, r1, 1, j, 1.0);
                q = (const double(*)[2])r1;
            }
            if (j + 1 < b.y1) {
                m = clip(q, m, cell, 1, j + 1, -1.0);
                q = (const double(*)[2])cell;
            }
            if (m >= 3)
                deposit(c, i, j, z, poly_area(q, m), col);
        }
    }
}

uint32_t *pic_coverage_resolve(const struct pic_coverage *c)
{
    size_t n = (size_t)c->w * (size_t)c->h;
    uint32_t *px = malloc(n * sizeof *px);
    if (!px)
        return NULL;
    for (size_t p = 0; p < n; p++) {
        const float *a = c->acc + 4 * p;
        if (!(a[3] > 0)) {
            px[p] = 0;
            continue;
        }
        double alpha = a[3] > 1 ? 1.0 : a[3];
        /* premultiplied: (sum / area) * alpha */
        double k = alpha / a[3] * 255.0;
        uint32_t A = (uint32_t)lround(alpha * 255.0);
        uint32_t R = (uint32_t)lround(fmin(a[0] * k, A)), G = (uint32_t)lround(fmin(a[1] * k, A)),
                 B = (uint32_t)lround(fmin(a[2] * k, A));
        px[p] = A << 24 | R << 16 | G << 8 | B;
    }
    return px;
}

/*
 * picture_zbuffer.c -- which face is nearest the eye at each pixel, sampled
 * at pixel centres: the field picture draws a face's segment only where its
 * face is the visible one.
 *
 * A pixel centre c is inside the screen triangle when the three edge
 * functions (signed areas of (c, x_k, x_k+1)) have the triangle's sign; its
 * depth is the barycentric interpolation of the corners' depths. A face that
 * covers no pixel centre (sub-pixel) is written at its centroid's pixel, so a
 * fine mesh leaves no holes.
 */
#include <math.h>
#include <stdlib.h>

#include "api/picture_internal.h"

int pic_zbuffer_init(struct pic_zbuffer *z, int w, int h)
{
    size_t n = (size_t)w * (size_t)h;
    z->w = w;
    z->h = h;
    z->depth = malloc(n * sizeof *z->depth);
    z->face = malloc(n * sizeof *z->face);
    if (!z->depth || !z->face) {
        pic_zbuffer_free(z);
        return -1;
    }
    for (size_t i = 0; i < n; i++) {
        z->depth[i] = -INFINITY;
        z->face[i] = -1;
    }
    return 0;
}

void pic_zbuffer_free(struct pic_zbuffer *z)
{
    free(z->depth);
    free(z->face);
    z->depth = NULL;
    z->face = NULL;
}

static void put(struct pic_zbuffer *z, int i, int j, float d, int face)
{
    if (i < 0 || j < 0 || i >= z->w || j >= z->h)
        return;
    size_t p = (size_t)j * z->w + i;
    if (d > z->depth[p]) {
        z->depth[p] = d;
        z->face[p] = face;
    }
}

/* The first pixel index whose centre (i + 0.5) is >= t, and the last <= t. */
static int first_centre(double t)
{
    return (int)ceil(t - 0.5);
}

static int last_centre(double t)
{
    return (int)floor(t - 0.5);
}

void pic_zbuffer_face(struct pic_zbuffer *z, const float x[3], const float y[3], const float d[3],
                      int face)
{
    double area = (x[1] - x[0]) * (double)(y[2] - y[0]) - (x[2] - x[0]) * (double)(y[1] - y[0]);
    int i0 = first_centre(pic_min3(x)), i1 = last_centre(pic_max3(x));
    int j0 = first_centre(pic_min3(y)), j1 = last_centre(pic_max3(y));
    i0 = i0 < 0 ? 0 : i0;
    j0 = j0 < 0 ? 0 : j0;
    i1 = i1 >= z->w ? z->w - 1 : i1;
    j1 = j1 >= z->h ? z->h - 1 : j1;
    bool hit = false;
    for (int j = j0; area != 0 && j <= j1; j++) /* empty when no centre is in the box */
        for (int i = i0; i <= i1; i++) {
            double cx = i + 0.5, cy = j + 0.5, b[3];
            for (int k = 0; k < 3; k++) {
                int a = (k + 1) % 3, c = (k + 2) % 3;
                b[k] = ((x[c] - x[a]) * (cy - y[a]) - (cx - x[a]) * (y[c] - y[a])) / area;
            }
            if (b[0] < 0 || b[1] < 0 || b[2] < 0)
                continue;
            put(z, i, j, (float)(b[0] * d[0] + b[1] * d[1] + b[2] * d[2]), face);
            hit = true;
        }
    if (!hit)
        put(z, (int)floor((x[0] + x[1] + x[2]) / 3), (int)floor((y[0] + y[1] + y[2]) / 3),
            (d[0] + d[1] + d[2]) / 3, face);
}

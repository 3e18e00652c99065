/*
 * picture_scene.c -- the display list a picture kind fills and an emitter
 * (PNG or SVG) replays. Growable arrays; an allocation failure sets
 * s->failed and turns every later call into a no-op, so the kinds check once
 * at the end.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "api/picture_internal.h"

void pic_scene_init(struct pic_scene *s, int width, int height)
{
    memset(s, 0, sizeof *s);
    s->width = width;
    s->height = height;
    s->texels_per_square = 16.0;
}

void pic_scene_free(struct pic_scene *s)
{
    free(s->prim);
    free(s->pts);
    free(s->str);
    free(s->raster);
    memset(s, 0, sizeof *s);
}

/* Grows *p (of *cap elements of size sz) to hold need; false on failure. */
static bool grow(void **p, size_t *cap, size_t need, size_t sz)
{
    if (need <= *cap)
        return true;
    size_t c = *cap ? *cap : 256;
    while (c < need) {
        if (c > ((size_t)-1) / 2 / sz)
            return false;
        c *= 2;
    }
    void *q = realloc(*p, c * sz);
    if (!q)
        return false;
    *p = q;
    *cap = c;
    return true;
}

static struct pic_prim *add(struct pic_scene *s, enum pic_op op)
{
    if (s->failed || !grow((void **)&s->prim, &s->cap, s->n + 1, sizeof *s->prim)) {
        s->failed = true;
        return NULL;
    }
    struct pic_prim *p = &s->prim[s->n++];
    memset(p, 0, sizeof *p);
    p->op = (unsigned char)op;
    p->alpha = 1.0f;
    return p;
}

/* Copies text into the string pool; its offset, or (size_t)-1. */
static size_t add_string(struct pic_scene *s, const char *text)
{
    size_t len = strlen(text) + 1;
    if (s->failed || !grow((void **)&s->str, &s->cap_str, s->nstr + len, 1)) {
        s->failed = true;
        return (size_t)-1;
    }
    memcpy(s->str + s->nstr, text, len);
    s->nstr += len;
    return s->nstr - len;
}

const char *pic_scene_string(const struct pic_scene *s, const struct pic_prim *p)
{
    return s->str + p->first;
}

void pic_scene_group(struct pic_scene *s, const char *id)
{
    size_t at = add_string(s, id);
    struct pic_prim *p = add(s, PIC_OP_GROUP);
    if (p)
        p->first = at;
}

void pic_scene_end(struct pic_scene *s)
{
    add(s, PIC_OP_END);
}

void pic_scene_face(struct pic_scene *s, const float x[3], const float y[3], struct pic_rgb c)
{
    struct pic_prim *p = add(s, PIC_OP_FACE);
    if (!p)
        return;
    memcpy(p->x, x, sizeof p->x);
    memcpy(p->y, y, sizeof p->y);
    p->fill = c;
}

void pic_scene_texface(struct pic_scene *s, const float x[3], const float y[3], const double u[3],
                       const double v[3], int level)
{
    struct pic_prim *p = add(s, PIC_OP_TEXFACE);
    if (!p)
        return;
    memcpy(p->x, x, sizeof p->x);
    memcpy(p->y, y, sizeof p->y);
    memcpy(p->u, u, sizeof p->u);
    memcpy(p->v, v, sizeof p->v);
    p->level = (unsigned char)(level < 0                   ? 0
                               : level >= PIC_SHADE_LEVELS ? PIC_SHADE_LEVELS - 1
                                                           : level);
}

bool pic_texface_matrix(const struct pic_prim *p, double m[6])
{
    /* M = P Q^-1 with P, Q the screen and UV edge matrices from corner 0 */
    double q11 = p->u[1] - p->u[0], q12 = p->u[2] - p->u[0];
    double q21 = p->v[1] - p->v[0], q22 = p->v[2] - p->v[0];
    double p11 = p->x[1] - p->x[0], p12 = p->x[2] - p->x[0];
    double p21 = p->y[1] - p->y[0], p22 = p->y[2] - p->y[0];
    double dq = q11 * q22 - q12 * q21, dp = p11 * p22 - p12 * p21;
    if (!(fabs(dp) > 1e-6) || !(fabs(dq) > 1e-300) || !isfinite(dq))
        return false;
    double i11 = q22 / dq, i12 = -q12 / dq, i21 = -q21 / dq, i22 = q11 / dq;
    m[0] = p11 * i11 + p12 * i21;
    m[2] = p11 * i12 + p12 * i22;
    m[1] = p21 * i11 + p22 * i21;
    m[3] = p21 * i12 + p22 * i22;
    m[4] = p->x[0] - m[0] * p->u[0] - m[2] * p->v[0];
    m[5] = p->y[0] - m[1] * p->u[0] - m[3] * p->v[0];
    return isfinite(m[0] + m[1] + m[2] + m[3] + m[4] + m[5]);
}

struct pic_rgb pic_texface_plain(const struct pic_prim *p)
{
    double u = (p->u[0] + p->u[1] + p->u[2]) / 3, v = (p->v[0] + p->v[1] + p->v[2]) / 3;
    long i = (long)floor(u * API_PICTURE_CHECKER), j = (long)floor(v * API_PICTURE_CHECKER);
    return pic_checker_rgb(((i + j) & 1) != 0, (double)p->level / (PIC_SHADE_LEVELS - 1));
}

void pic_scene_segments_begin(struct pic_scene *s)
{
    s->seg_mark = s->npts;
}

void pic_scene_segment(struct pic_scene *s, double x0, double y0, double x1, double y1)
{
    if (s->failed || !grow((void **)&s->pts, &s->cap_pts, s->npts + 4, sizeof *s->pts)) {
        s->failed = true;
        return;
    }
    float *q = s->pts + s->npts;
    q[0] = (float)x0;
    q[1] = (float)y0;
    q[2] = (float)x1;
    q[3] = (float)y1;
    s->npts += 4;
}

size_t pic_scene_segments_end(struct pic_scene *s, struct pic_rgb c, double alpha, double width)
{
    size_t count = (s->npts - s->seg_mark) / 4;
    if (count == 0)
        return 0;
    struct pic_prim *p = add(s, PIC_OP_SEGMENTS);
    if (!p)
        return 0;
    p->first = s->seg_mark;
    p->count = count;
    p->line = c;
    p->alpha = (float)alpha;
    p->width = (float)width;
    return count;
}

void pic_scene_dot(struct pic_scene *s, double x, double y, double r, bool filled,
                   struct pic_rgb fill, struct pic_rgb line, double line_width)
{
    struct pic_prim *p = add(s, PIC_OP_DOT);
    if (!p)
        return;
    p->x[0] = (float)x;
    p->y[0] = (float)y;
    p->x[1] = (float)line_width;
    p->width = (float)r;
    p->flag = filled;
    p->fill = fill;
    p->line = line;
}

static struct pic_prim *add_rect(struct pic_scene *s, enum pic_op op, double x, double y, double w,
                                 double h)
{
    struct pic_prim *p = add(s, op);
    if (p) {
        p->x[0] = (float)x;
        p->y[0] = (float)y;
        p->x[1] = (float)w;
        p->y[1] = (float)h;
    }
    return p;
}

void pic_scene_rect(struct pic_scene *s, double x, double y, double w, double h, struct pic_rgb c)
{
    struct pic_prim *p = add_rect(s, PIC_OP_RECT, x, y, w, h);
    if (p)
        p->fill = c;
}

void pic_scene_ramp(struct pic_scene *s, double x, double y, double w, double h)
{
    add_rect(s, PIC_OP_RAMP, x, y, w, h);
}

void pic_scene_text(struct pic_scene *s, double x, double y, double size, enum pic_anchor a,
                    struct pic_rgb c, bool halo, const char *text)
{
    size_t at = add_string(s, text);
    struct pic_prim *p = add(s, PIC_OP_TEXT);
    if (!p)
        return;
    p->first = at;
    p->x[0] = (float)x;
    p->y[0] = (float)y;
    p->width = (float)size;
    p->anchor = (unsigned char)a;
    p->fill = c;
    p->flag = halo;
}

void pic_scene_image(struct pic_scene *s)
{
    add(s, PIC_OP_IMAGE);
}

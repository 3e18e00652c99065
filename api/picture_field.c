/*
 * picture_field.c -- the direction field on the surface: a short segment
 * along each face's direction, over the shaded surface, in the texture
 * picture's view.
 *
 * h_f      the face's direction projected onto its plane (the part the
 *          schemes use [N] "Direction field"), h - (h . n) n, n unit normal
 * length   proportional to |h_f|: 0.8 * ell * |h_f| / max_f |h|, ell the
 *          mean edge length (the maximum over the given vectors, which is at
 *          least that of their projections: a segment is at most 0.8 ell);
 *          centred on the face's centroid and projected like the surface
 * visible  the face is nearest the eye at its centroid's pixel (within
 *          half an edge length of the z-buffer's depth), so segments on
 *          hidden faces are not drawn
 * decimated when edges are shorter than CELL px on screen a segment per face
 *          would be an unreadable fur: then one segment per CELL x CELL block,
 *          for the face visible at the block's centre, with ell replaced by
 *          CELL px (so segments still do not touch)
 */
#include <math.h>

#include "api/picture_internal.h"

#define CELL 10 /* px */

/* |h_f| and the unit ĥ (zero when h_f is). */
static double face_field(const struct api_picture_input *in, int f, double hat[3], double c[3])
{
    const struct ap_mesh *m = in->mesh;
    const int *t = m->tri + 3 * (size_t)f;
    const double *p = m->xyz + 3 * (size_t)t[0], *q = m->xyz + 3 * (size_t)t[1],
                 *r = m->xyz + 3 * (size_t)t[2], *h = in->directions + 3 * (size_t)f;
    double n[3];
    pic_face_cross(m, f, n);
    double nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    double k = nn > 0 ? (h[0] * n[0] + h[1] * n[1] + h[2] * n[2]) / nn : 0;
    for (int i = 0; i < 3; i++) {
        hat[i] = h[i] - k * n[i];
        c[i] = (p[i] + q[i] + r[i]) / 3;
    }
    double len = sqrt(hat[0] * hat[0] + hat[1] * hat[1] + hat[2] * hat[2]);
    for (int i = 0; i < 3; i++)
        hat[i] = len > 0 ? hat[i] / len : 0;
    return len;
}

static void segment(struct pic_scene *s, const struct pic_view *v, const double c[3],
                    const double hat[3], double half)
{
    double a[3], b[3];
    for (int i = 0; i < 3; i++) {
        a[i] = c[i] - half * hat[i];
        b[i] = c[i] + half * hat[i];
    }
    float x0, y0, x1, y1;
    pic_view_project(v, a, &x0, &y0);
    pic_view_project(v, b, &x1, &y1);
    pic_scene_segment(s, x0, y0, x1, y1);
}

static bool visible(const struct pic_zbuffer *zb, const struct pic_view *v, const double c[3],
                    int f, double band)
{
    float x, y;
    pic_view_project(v, c, &x, &y);
    int i = (int)floor(x), j = (int)floor(y);
    if (i < 0 || j < 0 || i >= zb->w || j >= zb->h)
        return false;
    size_t p = (size_t)j * zb->w + i;
    double d = v->eye[0] * c[0] + v->eye[1] * c[1] + v->eye[2] * c[2];
    return zb->face[p] == f || d >= zb->depth[p] - band;
}

static void per_face(struct pic_scene *s, const struct pic_job *job, const struct pic_view *v,
                     const struct pic_zbuffer *zb, double ell, double hmax)
{
    for (int f = 0; f < job->in->mesh->nf; f++) {
        double hat[3], c[3], len = face_field(job->in, f, hat, c);
        if (len > 0 && visible(zb, v, c, f, 0.5 * ell))
            segment(s, v, c, hat, 0.4 * ell * len / hmax);
    }
}

static void per_cell(struct pic_scene *s, const struct pic_view *v, const struct pic_job *job,
                     const struct pic_zbuffer *zb, double hmax)
{
    double ell = CELL / v->scale;
    for (int j = CELL / 2; j < zb->h; j += CELL)
        for (int i = CELL / 2; i < zb->w; i += CELL) {
            int f = zb->face[(size_t)j * zb->w + i];
            double hat[3], c[3], len = f >= 0 ? face_field(job->in, f, hat, c) : 0;
            if (len > 0)
                segment(s, v, c, hat, 0.4 * ell * len / hmax);
        }
}

bool pic_draw_field(struct pic_job *job, struct api_error *err)
{
    struct pic_view view;
    struct pic_zbuffer zb = {0};
    struct pic_scene *s = job->scene;
    if (!pic_draw_surface(job, false, &view, &zb, err)) {
        pic_zbuffer_free(&zb);
        return false;
    }
    double hmax = 0, ell = pic_mean_edge_length(job->in->mesh);
    for (size_t k = 0; k < 3 * (size_t)job->in->mesh->nf; k += 3) {
        const double *h = job->in->directions + k;
        double len = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
        hmax = len > hmax ? len : hmax;
    }
    pic_scene_group(s, "field");
    pic_scene_segments_begin(s);
    if (hmax > 0 && ell * view.scale >= CELL)
        per_face(s, job, &view, &zb, ell, hmax);
    else if (hmax > 0)
        per_cell(s, &view, job, &zb, hmax);
    job->rep->segments =
        (int)pic_scene_segments_end(s, PIC_INK, 0.9, fmax(1.2, job->opt->size / 400.0));
    pic_scene_end(s);
    pic_zbuffer_free(&zb);
    return s->failed ? pic_fail_nomem(err, "the field picture") : true;
}

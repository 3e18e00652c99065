/*
 * picture_surface.c -- the surface in orthographic projection, flat-shaded,
 * textured with the checkerboard through its UVs (texture) or plain (field).
 *
 * [L] J. H. Lambert, Photometria (1760): diffuse brightness |n . l|.
 *
 * eye      unit direction from the surface towards the viewer (picture.h)
 * l        the light: eye tilted towards the upper left, so faces facing the
 *          viewer are bright and the relief still shows
 * shade    0.3 + 0.7 |n . l| with n the face's unit normal (two-sided: the
 *          back of a patch is lit too), quantized to PIC_SHADE_LEVELS
 * depth    eye . p: larger is nearer
 *
 * Faces whose screen bounding box is at least API_PICTURE_SUBPIXEL px are
 * polygons, sorted by centroid depth and painted back to front (the
 * painter's algorithm); smaller ones go to the coverage raster, which keeps
 * per pixel only the faces within band = max(2 mean edge, 3 px) of the
 * nearest one, and is painted first. When there is a raster, the polygons
 * are rasterized into it as well (at their checker square's colour): they
 * then hide the small faces behind them there, and no white hairline shows
 * where a polygon meets raster faces. (Where small faces lie in front of a
 * polygon, the polygon still wins: meshes mix the two sizes little.)
 * A checker square is 1/API_PICTURE_CHECKER of UV; a polygon whose UV
 * triangle lies in one square is drawn plain in that square's colour (most
 * faces of a fine mesh: the same picture, and a third of the cost of a
 * textured fill), the others carry the texture.
 */
#include <math.h>
#include <stdlib.h>

#include "api/picture_internal.h"

static const struct pic_rgb SURFACE = {226, 224, 218};

struct face_key {
    float depth;
    int face;
};

struct surface {
    const struct api_picture_input *in;
    const struct pic_view *view;
    bool textured;
    float *px;    /* 2 per vertex: pixel x, y */
    float *depth; /* per vertex */
    double light[3];
};

static double dot(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static bool eye_direction(const struct pic_job *job, double eye[3], struct api_error *err)
{
    if (job->opt->has_view) {
        double n = sqrt(dot(job->opt->view, job->opt->view));
        for (int k = 0; k < 3; k++)
            eye[k] = job->opt->view[k] / n;
        return true;
    }
    int rc = pic_default_view(job->in->mesh, eye);
    if (rc == -1)
        return pic_fail_nomem(err, "the default view");
    if (rc != 0)
        return api_fail(err, API_CODE_BAD_PARAMETER,
                        "the mesh has no area: there is no view to draw it from");
    return true;
}

static void face_corners(const struct surface *S, int f, float x[3], float y[3], float d[3])
{
    const int *t = S->in->mesh->tri + 3 * (size_t)f;
    for (int k = 0; k < 3; k++) {
        x[k] = S->px[2 * (size_t)t[k]];
        y[k] = S->px[2 * (size_t)t[k] + 1];
        d[k] = S->depth[t[k]];
    }
}

static double face_shade(const struct surface *S, int f)
{
    double n[3];
    pic_face_cross(S->in->mesh, f, n);
    double len = sqrt(dot(n, n));
    double c = len > 0 ? fabs(dot(n, S->light)) / len : 0;
    double shade = 0.3 + 0.7 * c;
    return round(shade * (PIC_SHADE_LEVELS - 1)) / (PIC_SHADE_LEVELS - 1);
}

static struct pic_rgb raster_rgb(const struct surface *S, int f, double shade)
{
    if (!S->textured)
        return pic_shaded(SURFACE, shade);
    const int *t = S->in->mesh->tri + 3 * (size_t)f;
    const double *uv = S->in->uv;
    double u = (uv[2 * (size_t)t[0]] + uv[2 * (size_t)t[1]] + uv[2 * (size_t)t[2]]) / 3;
    double v = (uv[2 * (size_t)t[0] + 1] + uv[2 * (size_t)t[1] + 1] + uv[2 * (size_t)t[2] + 1]) / 3;
    long i = (long)floor(u * API_PICTURE_CHECKER), j = (long)floor(v * API_PICTURE_CHECKER);
    return pic_checker_rgb(((i + j) & 1) != 0, shade);
}

static bool project(struct surface *S)
{
    const struct ap_mesh *m = S->in->mesh;
    S->px = malloc(2 * (size_t)m->nv * sizeof *S->px);
    S->depth = malloc((size_t)m->nv * sizeof *S->depth);
    if (!S->px || !S->depth)
        return false;
    for (int i = 0; i < m->nv; i++) {
        const double *p = m->xyz + 3 * (size_t)i;
        pic_view_project(S->view, p, &S->px[2 * (size_t)i], &S->px[2 * (size_t)i + 1]);
        S->depth[i] = (float)dot(S->view->eye, p);
    }
    double l[3];
    for (int k = 0; k < 3; k++)
        l[k] = S->view->eye[k] + 0.45 * S->view->up[k] - 0.3 * S->view->right[k];
    double n = sqrt(dot(l, l));
    for (int k = 0; k < 3; k++)
        S->light[k] = l[k] / n;
    return true;
}

static int by_depth(const void *a, const void *b)
{
    const struct face_key *x = a, *y = b;
    if (x->depth != y->depth)
        return x->depth < y->depth ? -1 : 1;
    return (x->face > y->face) - (x->face < y->face);
}

/* Splits faces: polygons into keys (sorted back to front); when any face
 * is small, every face into the coverage raster. False when out of memory. */
static bool split(const struct surface *S, struct pic_scene *s, struct face_key *keys, int *nkeys,
                  struct api_picture_report *rep)
{
    const struct ap_mesh *m = S->in->mesh;
    int n = 0;
    for (int f = 0; f < m->nf; f++) {
        float x[3], y[3], d[3];
        face_corners(S, f, x, y, d);
        double w = fmax(x[0], fmax(x[1], x[2])) - fmin(x[0], fmin(x[1], x[2]));
        double h = fmax(y[0], fmax(y[1], y[2])) - fmin(y[0], fmin(y[1], y[2]));
        if (fmax(w, h) >= API_PICTURE_SUBPIXEL)
            keys[n++] = (struct face_key){(d[0] + d[1] + d[2]) / 3, f};
    }
    qsort(keys, (size_t)n, sizeof *keys, by_depth);
    *nkeys = n;
    rep->faces_vector = n;
    rep->faces_raster = m->nf - n;
    if (n == m->nf)
        return true;
    struct pic_coverage cov;
    double band = fmax(2 * pic_mean_edge_length(m), 3 / S->view->scale);
    if (pic_coverage_init(&cov, s->width, s->height, true, band) != 0)
        return false;
    for (int pass = 0; pass < 2; pass++)
        for (int f = 0; f < m->nf; f++) {
            float x[3], y[3], d[3];
            face_corners(S, f, x, y, d);
            float z = (d[0] + d[1] + d[2]) / 3;
            if (pass == 0)
                pic_coverage_depth(&cov, x, y, z);
            else
                pic_coverage_add(&cov, x, y, z, raster_rgb(S, f, face_shade(S, f)));
        }
    s->raster = pic_coverage_resolve(&cov);
    pic_coverage_free(&cov);
    return s->raster != NULL;
}

/* The parity (0 light, 1 dark) of the checker square holding the whole UV
 * triangle, or -1 when it crosses a square's side. */
static long one_square(const double u[3], const double v[3])
{
    long i = (long)floor(u[0] * API_PICTURE_CHECKER), j = (long)floor(v[0] * API_PICTURE_CHECKER);
    for (int k = 1; k < 3; k++)
        if ((long)floor(u[k] * API_PICTURE_CHECKER) != i ||
            (long)floor(v[k] * API_PICTURE_CHECKER) != j)
            return -1;
    return (i + j) & 1;
}

static void polygons(const struct surface *S, struct pic_scene *s, const struct face_key *keys,
                     int n)
{
    const struct ap_mesh *m = S->in->mesh;
    double screen = 0, uv_area = 0;
    pic_scene_group(s, "faces");
    for (int k = 0; k < n; k++) {
        int f = keys[k].face;
        float x[3], y[3], d[3];
        face_corners(S, f, x, y, d);
        double shade = face_shade(S, f);
        if (!S->textured) {
            pic_scene_face(s, x, y, pic_shaded(SURFACE, shade));
            continue;
        }
        const int *t = m->tri + 3 * (size_t)f;
        double u[3], v[3];
        for (int c = 0; c < 3; c++) {
            u[c] = S->in->uv[2 * (size_t)t[c]];
            v[c] = S->in->uv[2 * (size_t)t[c] + 1];
        }
        long sq = one_square(u, v);
        if (sq >= 0) /* all in one square: a plain face draws the same, 3x faster */
            pic_scene_face(s, x, y, pic_checker_rgb(sq & 1, shade));
        else
            pic_scene_texface(s, x, y, u, v, (int)lround(shade * (PIC_SHADE_LEVELS - 1)));
        screen +=
            fabs((x[1] - x[0]) * (double)(y[2] - y[0]) - (x[2] - x[0]) * (double)(y[1] - y[0]));
        uv_area += fabs((u[1] - u[0]) * (v[2] - v[0]) - (u[2] - u[0]) * (v[1] - v[0]));
    }
    pic_scene_end(s);
    /* about one texel per pixel: crisp squares, antialiased by the bilinear filter */
    if (uv_area > 0)
        s->texels_per_square = sqrt(screen / uv_area) / API_PICTURE_CHECKER;
}

static void report_view(const struct pic_view *v, struct api_picture_report *rep)
{
    rep->width = v->width;
    rep->height = v->height;
    for (int k = 0; k < 3; k++) {
        rep->view[k] = v->eye[k];
        rep->right[k] = v->right[k];
        rep->up[k] = v->up[k];
    }
    rep->x0 = v->x0;
    rep->y0 = v->y0;
    rep->scale = v->scale;
}

bool pic_draw_surface(struct pic_job *job, bool textured, struct pic_view *view,
                      struct pic_zbuffer *zb, struct api_error *err)
{
    double eye[3];
    if (!eye_direction(job, eye, err) ||
        !pic_view_fit(job->in->mesh, eye, job->opt->size, view, err))
        return false;
    report_view(view, job->rep);
    struct pic_scene *s = job->scene;
    pic_scene_init(s, view->width, view->height);
    struct surface S = {job->in, view, textured, NULL, NULL, {0, 0, 0}};
    int nf = job->in->mesh->nf, n = 0;
    struct face_key *keys = malloc((size_t)nf * sizeof *keys);
    bool ok = keys && project(&S) && split(&S, s, keys, &n, job->rep);
    if (ok && s->raster) {
        pic_scene_group(s, "raster");
        pic_scene_image(s);
        pic_scene_end(s);
    }
    if (ok)
        polygons(&S, s, keys, n);
    if (ok && zb) {
        ok = pic_zbuffer_init(zb, view->width, view->height) == 0;
        for (int f = 0; ok && f < nf; f++) {
            float x[3], y[3], d[3];
            face_corners(&S, f, x, y, d);
            pic_zbuffer_face(zb, x, y, d, f);
        }
    }
    ok = ok && !s->failed;
    free(keys);
    free(S.px);
    free(S.depth);
    return ok ? true : pic_fail_nomem(err, "the surface picture");
}

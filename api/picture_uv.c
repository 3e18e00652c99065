/*
 * picture_uv.c -- the UV layout: the triangles in the unit square, coloured
 * by a per-face quantity, with flipped faces red, degenerate faces ringed,
 * the boundary, the four corners and the colour bar (the uv picture; the
 * grid picture draws its lattice on the same layout).
 *
 * Layout (N = size, the picture's width): font f = N/42 (9..28 px), margin
 * m = 1.6 f (the corners' labels sit in it), a panel 8.5 f wide at the
 * right when N >= 256 (under that, a thumbnail: no panel, no labels,
 * m = 0.6 f); the UV window is [0,1]^2 grown to the UVs' bounding box, but
 * not beyond [-0.5, 1.5]^2, scaled to fill N - 2m - panel pixels.
 *
 * Drawing order: the raster layer (faces under API_PICTURE_SUBPIXEL px; when
 * there is one, the polygon faces' colour too, under them, so no white
 * hairline shows where a polygon meets raster faces); the polygon faces
 * (unflipped first, then the flipped ones over them); the wireframe (edges
 * at least 6 px long; white at 45 % over the colour map, dark at 35 % over
 * the neutral fill); the grid lattice; the boundary; the corners; markers
 * for flipped faces under 20 px^2 (a sliver's red would not show) and for
 * degenerate faces, at most one per 6 px cell (a mesh of degenerate faces
 * cannot flood the picture); the panel.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/picture_internal.h"

#define WIRE_MIN_PX 6.0  /* shorter edges would only darken the fill */
#define MARKER_CELL 6    /* px: at most one marker per cell */
#define MARKER_AREA 20.0 /* px^2: flipped faces smaller than this get a marker */
#define FACE_SKIP   0
#define FACE_VECTOR 1
#define FACE_RASTER 2

struct layout {
    int size, width, height;
    double font, margin, x0, y0, scale;
    bool has_panel;
    struct pic_panel panel;
};

static void plan(const struct api_picture_input *in, int size, struct layout *L)
{
    double u0 = 0, u1 = 1, v0 = 0, v1 = 1;
    for (int i = 0; i < in->mesh->nv; i++) {
        u0 = fmin(u0, in->uv[2 * (size_t)i]), u1 = fmax(u1, in->uv[2 * (size_t)i]);
        v0 = fmin(v0, in->uv[2 * (size_t)i + 1]), v1 = fmax(v1, in->uv[2 * (size_t)i + 1]);
    }
    u0 = fmax(u0, -0.5), v0 = fmax(v0, -0.5), u1 = fmin(u1, 1.5), v1 = fmin(v1, 1.5);
    L->size = size;
    L->font = fmin(28, fmax(9, size / 42.0));
    L->has_panel = size >= 256; /* and the corners' labels: a thumbnail has neither */
    L->margin = L->has_panel ? round(1.6 * L->font) : round(0.6 * L->font);
    double panel_w = L->has_panel ? round(8.5 * L->font) : 0;
    double span = size - 2 * L->margin - panel_w;
    L->scale = span / fmax(u1 - u0, v1 - v0);
    L->width = size;
    L->height = (int)ceil((v1 - v0) * L->scale + 2 * L->margin);
    if (L->has_panel && L->height < 24 * L->font)
        L->height = (int)ceil(24 * L->font); /* room for the bar and the legend */
    L->x0 = L->margin - L->scale * u0;
    L->y0 = L->margin + L->scale * v1;
    L->panel = (struct pic_panel){size - panel_w, L->margin, panel_w - L->margin,
                                  L->height - 2 * L->margin, L->font};
}

static void to_px(const struct layout *L, const double *uv, int v, float *x, float *y)
{
    *x = (float)(L->x0 + L->scale * uv[2 * (size_t)v]);
    *y = (float)(L->y0 - L->scale * uv[2 * (size_t)v + 1]);
}

static void face_px(const struct layout *L, const struct api_picture_input *in, int f, float x[3],
                    float y[3])
{
    const int *t = in->mesh->tri + 3 * (size_t)f;
    for (int k = 0; k < 3; k++)
        to_px(L, in->uv, t[k], &x[k], &y[k]);
}

static double bbox_size(const float x[3], const float y[3])
{
    float w = pic_max3(x) - pic_min3(x), h = pic_max3(y) - pic_min3(y);
    return w > h ? w : h;
}

static bool outside(const struct layout *L, const float x[3], const float y[3])
{
    return pic_max3(x) < 0 || pic_min3(x) > L->width || pic_max3(y) < 0 || pic_min3(y) > L->height;
}

static struct pic_rgb face_rgb(unsigned char cls, double value, const struct pic_scale *scale)
{
    if (cls == PIC_FACE_FLIPPED)
        return PIC_FLIPPED;
    if (!scale)
        return PIC_NEUTRAL;
    double t = pic_scale_t(scale, value);
    return isnan(t) ? PIC_NODATA : pic_viridis(t);
}

/* Which faces are polygons, which go to the raster; counts in rep. Returns
 * the longest screen edge of a face drawn (is a wireframe worth drawing?). */
static double choose(const struct layout *L, const struct api_picture_input *in,
                     const unsigned char *cls, unsigned char *mode, struct api_picture_report *rep)
{
    double longest = 0;
    rep->faces_vector = rep->faces_raster = 0;
    for (int f = 0; f < in->mesh->nf; f++) {
        float x[3], y[3];
        face_px(L, in, f, x, y);
        mode[f] = FACE_SKIP;
        if (cls[f] == PIC_FACE_EAR || outside(L, x, y))
            continue;
        double size = bbox_size(x, y);
        if (size >= API_PICTURE_SUBPIXEL) {
            mode[f] = FACE_VECTOR;
            rep->faces_vector++;
            longest = size > longest ? size : longest;
        } else {
            mode[f] = FACE_RASTER;
            rep->faces_raster++;
        }
    }
    return longest;
}

static bool draw_faces(struct pic_scene *s, const struct layout *L,
                       const struct api_picture_input *in, const unsigned char *cls,
                       const unsigned char *mode, const double *val, const struct pic_scale *scale,
                       bool raster)
{
    struct pic_coverage cov = {0};
    if (raster) {
        if (pic_coverage_init(&cov, s->width, s->height, false, 0) != 0)
            return false;
        pic_scene_group(s, "raster");
        pic_scene_image(s);
        pic_scene_end(s);
    }
    pic_scene_group(s, "faces");
    for (int pass = 0; pass < 2; pass++) /* flipped faces last, over their neighbours */
        for (int f = 0; f < in->mesh->nf; f++) {
            if (mode[f] == FACE_SKIP || (cls[f] == PIC_FACE_FLIPPED) != (pass == 1))
                continue;
            float x[3], y[3];
            face_px(L, in, f, x, y);
            struct pic_rgb c = face_rgb(cls[f], val[f], scale);
            if (mode[f] == FACE_VECTOR)
                pic_scene_face(s, x, y, c);
            if (raster) /* polygons too: no gap where the two layers meet */
                pic_coverage_add(&cov, x, y, 0, c);
        }
    pic_scene_end(s);
    if (raster) {
        s->raster = pic_coverage_resolve(&cov);
        pic_coverage_free(&cov);
        if (!s->raster)
            return false;
    }
    return true;
}

static void draw_edges(struct pic_scene *s, const struct layout *L, const double *uv, const int *e,
                       int n, double min_px, const char *group, struct pic_rgb c, double alpha,
                       double width)
{
    pic_scene_group(s, group);
    pic_scene_segments_begin(s);
    for (int k = 0; k < n; k++) {
        float x0, y0, x1, y1;
        to_px(L, uv, e[2 * k], &x0, &y0);
        to_px(L, uv, e[2 * k + 1], &x1, &y1);
        if (hypot(x1 - x0, y1 - y0) >= min_px)
            pic_scene_segment(s, x0, y0, x1, y1);
    }
    pic_scene_segments_end(s, c, alpha, width);
    pic_scene_end(s);
}

static void draw_corners(struct pic_scene *s, const struct layout *L,
                         const struct api_picture_input *in)
{
    static const double square[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    pic_scene_group(s, "corners");
    for (int k = 0; k < 4; k++) {
        double u = square[k][0], v = square[k][1];
        int id = in->corners ? in->corners[k] : -1;
        if (id >= 0 && id < in->mesh->nv)
            u = in->uv[2 * (size_t)id], v = in->uv[2 * (size_t)id + 1];
        double x = L->x0 + L->scale * u, y = L->y0 - L->scale * v;
        pic_scene_dot(s, x, y, L->font / 3, true, PIC_WHITE, PIC_INK, 1.5);
        if (id < 0 || !L->has_panel)
            continue;
        char label[24];
        snprintf(label, sizeof label, "v%d", id);
        bool right = square[k][0] > 0.5, top = square[k][1] > 0.5;
        pic_scene_text(s, x + (right ? -0.5 : 0.5) * L->font, y + (top ? -0.5 : 1.2) * L->font,
                       0.85 * L->font, right ? PIC_ANCHOR_END : PIC_ANCHOR_START, PIC_INK, true,
                       label);
    }
    pic_scene_end(s);
}

/* Markers at face centroids, one per MARKER_CELL cell at most. */
static bool draw_markers(struct pic_scene *s, const struct layout *L,
                         const struct api_picture_input *in, const unsigned char *cls,
                         unsigned char which)
{
    int cw = s->width / MARKER_CELL + 1, ch = s->height / MARKER_CELL + 1;
    unsigned char *taken = calloc((size_t)cw * ch, 1);
    if (!taken)
        return false;
    pic_scene_group(s, which == PIC_FACE_FLIPPED ? "flipped" : "degenerate");
    for (int f = 0; f < in->mesh->nf; f++) {
        if (cls[f] != which)
            continue;
        float x[3], y[3];
        face_px(L, in, f, x, y);
        double area = 0.5 * fabs((x[1] - x[0]) * (double)(y[2] - y[0]) -
                                 (x[2] - x[0]) * (double)(y[1] - y[0]));
        if (outside(L, x, y) || (which == PIC_FACE_FLIPPED && area >= MARKER_AREA))
            continue;
        double cx = (x[0] + x[1] + x[2]) / 3, cy = (y[0] + y[1] + y[2]) / 3;
        int i = (int)fmin(cw - 1, fmax(0, cx / MARKER_CELL)),
            j = (int)fmin(ch - 1, fmax(0, cy / MARKER_CELL));
        if (taken[(size_t)j * cw + i])
            continue;
        taken[(size_t)j * cw + i] = 1;
        if (which == PIC_FACE_FLIPPED)
            pic_marker_flipped(s, cx, cy, fmax(2.5, L->font / 4));
        else
            pic_marker_degenerate(s, cx, cy, fmax(3, L->font / 3.5));
    }
    pic_scene_end(s);
    free(taken);
    return true;
}

static void draw_panel(struct pic_scene *s, const struct layout *L, const struct pic_job *job,
                       const struct pic_scale *scale, enum api_picture_color color)
{
    const struct api_picture_report *rep = job->rep;
    double y = pic_draw_colorbar(s, &L->panel, scale, color);
    char line[96];
    pic_scene_group(s, "legend");
    y = pic_draw_legend_line(s, &L->panel, y, PIC_SWATCH_NONE, PIC_INK,
                             ap_scheme_name(job->in->scheme));
    if (ap_scheme_is_anisotropic(job->in->scheme)) {
        snprintf(line, sizeof line, "\xce\xb2 = %.4g", job->in->beta);
        y = pic_draw_legend_line(s, &L->panel, y, PIC_SWATCH_NONE, PIC_INK, line);
    }
    snprintf(line, sizeof line, "flipped %d", rep->flipped);
    y = pic_draw_legend_line(s, &L->panel, y, PIC_SWATCH_FILL, PIC_FLIPPED, line);
    snprintf(line, sizeof line, "degenerate %d", rep->degenerate);
    y = pic_draw_legend_line(s, &L->panel, y, PIC_SWATCH_RING, PIC_INK, line);
    if (job->opt->kind == API_PICTURE_GRID && rep->grid_step > 0) {
        if (rep->grid_step == 1)
            snprintf(line, sizeof line, "grid %d\xc3\x97%d", job->in->grid->rows,
                     job->in->grid->cols);
        else
            snprintf(line, sizeof line, "grid %d\xc3\x97%d, 1/%d", job->in->grid->rows,
                     job->in->grid->cols, rep->grid_step);
        pic_draw_legend_line(s, &L->panel, y, PIC_SWATCH_LINE, PIC_LATTICE, line);
    }
    pic_scene_end(s);
}

static void report_layout(const struct layout *L, struct api_picture_report *rep)
{
    rep->width = L->width;
    rep->height = L->height;
    rep->uv_x0 = L->x0;
    rep->uv_y0 = L->y0;
    rep->uv_scale = L->scale;
}

bool pic_draw_layout(struct pic_job *job, enum api_picture_color color, const struct ap_grid *grid,
                     struct api_error *err)
{
    const struct api_picture_input *in = job->in;
    struct api_picture_report *rep = job->rep;
    struct pic_scene *s = job->scene;
    int nf = in->mesh->nf;
    struct layout L;
    plan(in, job->opt->size, &L);
    report_layout(&L, rep);
    pic_scene_init(s, L.width, L.height);
    unsigned char *cls = malloc((size_t)nf), *mode = malloc((size_t)nf);
    double *val = malloc((size_t)nf * sizeof *val);
    struct pic_edges edges = {0};
    bool ok = false;
    if (!cls || !mode || !val)
        goto cleanup;
    pic_classify_faces(in, cls, &rep->flipped, &rep->degenerate);
    pic_face_values(in, color, val);
    struct pic_scale scale;
    bool has_scale = color != API_PICTURE_COLOR_NONE &&
                     pic_scale_fit(val, NULL, (size_t)nf, pic_color_is_log(color), &scale);
    rep->color_lo = has_scale ? scale.lo : NAN;
    rep->color_hi = has_scale ? scale.hi : NAN;
    /* no edge is longer than its face's bounding box's diagonal */
    bool wire = choose(&L, in, cls, mode, rep) * sqrt(2.0) >= WIRE_MIN_PX;
    if (pic_edges_find(in->mesh, wire, &edges) != 0)
        goto cleanup;
    if (!draw_faces(s, &L, in, cls, mode, val, has_scale ? &scale : NULL, rep->faces_raster > 0))
        goto cleanup;
    /* light edges over the colour map (its dark end hides dark ones), dark
     * edges over the neutral fill */
    draw_edges(s, &L, in->uv, edges.all, edges.n_all, WIRE_MIN_PX, "edges",
               has_scale ? PIC_WHITE : PIC_INK, has_scale ? 0.45 : 0.35,
               fmax(0.5, L.size / 1000.0));
    if (grid)
        rep->grid_step = pic_draw_lattice(s, grid, rep, L.size);
    draw_edges(s, &L, in->uv, edges.boundary, edges.n_boundary, 0, "boundary", PIC_INK, 1,
               fmax(1.2, L.size / 400.0));
    draw_corners(s, &L, in);
    if (!draw_markers(s, &L, in, cls, PIC_FACE_FLIPPED) ||
        !draw_markers(s, &L, in, cls, PIC_FACE_DEGENERATE))
        goto cleanup;
    if (L.has_panel)
        draw_panel(s, &L, job, has_scale ? &scale : NULL, color);
    ok = !s->failed;
cleanup:
    free(cls);
    free(mode);
    free(val);
    pic_edges_free(&edges);
    return ok ? true : pic_fail_nomem(err, "the UV picture");
}

bool pic_draw_uv(struct pic_job *job, struct api_error *err)
{
    return pic_draw_layout(job, job->rep->color, NULL, err);
}

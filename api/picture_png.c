/*
 * picture_png.c -- replays a scene with cairo into an RGB image and writes
 * it as PNG.
 *
 * Seams: cairo antialiases each polygon on its own, so two faces that share
 * an edge each cover a boundary pixel partly and the white under them shows
 * through as a hairline ("conflation"). Every run of consecutive faces is
 * therefore drawn twice: first without antialiasing (a complete, aliased
 * backing in the right painter's order), then antialiased over it; where
 * the antialiased faces leave a gap, the backing shows the faces' own
 * colours. (A backing in one plain colour per textured face showed as
 * dotted light lines across dark squares.)
 *
 * Textured faces: the checkerboard is a repeating 2x2-square image per shade
 * level (texels_per_square chosen by the kind to about one texel per pixel,
 * bilinear), placed on each face by the inverse of the face's UV -> pixel
 * affine map (pic_texface_matrix).
 */
#include <cairo/cairo.h>
#include <math.h>
#include <string.h>

#include "api/picture_internal.h"

struct png_state {
    cairo_t *cr;
    const struct pic_scene *s;
    int texels;                                 /* per checker square */
    cairo_filter_t filter;                      /* for the checker now */
    cairo_pattern_t *checker[PIC_SHADE_LEVELS]; /* made on first use */
};

static void set_rgb(cairo_t *cr, struct pic_rgb c, double alpha)
{
    cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha);
}

static cairo_pattern_t *checker(struct png_state *st, int level)
{
    if (st->checker[level])
        return st->checker[level];
    int n = st->texels, side = 2 * n;
    cairo_surface_t *img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, side, side);
    cairo_t *cr = cairo_create(img);
    double shade = (double)level / (PIC_SHADE_LEVELS - 1);
    set_rgb(cr, pic_checker_rgb(false, shade), 1);
    cairo_paint(cr);
    set_rgb(cr, pic_checker_rgb(true, shade), 1);
    cairo_rectangle(cr, n, 0, n, n);
    cairo_rectangle(cr, 0, n, n, n);
    cairo_fill(cr);
    cairo_destroy(cr);
    cairo_pattern_t *p = cairo_pattern_create_for_surface(img);
    cairo_surface_destroy(img);
    cairo_pattern_set_extend(p, CAIRO_EXTEND_REPEAT);
    st->checker[level] = p;
    return p;
}

static void triangle(cairo_t *cr, const struct pic_prim *p)
{
    cairo_move_to(cr, p->x[0], p->y[0]);
    cairo_line_to(cr, p->x[1], p->y[1]);
    cairo_line_to(cr, p->x[2], p->y[2]);
    cairo_close_path(cr);
}

static void texface(struct png_state *st, const struct pic_prim *p)
{
    double m[6];
    triangle(st->cr, p);
    if (!pic_texface_matrix(p, m)) {
        set_rgb(st->cr, pic_texface_plain(p), 1);
        cairo_fill(st->cr);
        return;
    }
    cairo_matrix_t uv2px, k;
    cairo_matrix_init(&uv2px, m[0], m[1], m[2], m[3], m[4], m[5]);
    if (cairo_matrix_invert(&uv2px) != CAIRO_STATUS_SUCCESS) {
        cairo_new_path(st->cr);
        return;
    }
    double texels_per_uv = (double)st->texels * API_PICTURE_CHECKER;
    cairo_matrix_init_scale(&k, texels_per_uv, texels_per_uv);
    cairo_matrix_t px2tex;
    cairo_matrix_multiply(&px2tex, &uv2px, &k);
    cairo_pattern_t *pat = checker(st, p->level);
    cairo_pattern_set_matrix(pat, &px2tex);
    cairo_pattern_set_filter(pat, st->filter);
    cairo_set_source(st->cr, pat);
    cairo_fill(st->cr);
}

/* Faces p[0..n): the backing without antialiasing, then antialiased (the
 * backing's textures sampled nearest: it only shows in seam pixels). */
static void faces(struct png_state *st, const struct pic_prim *p, size_t n)
{
    for (int pass = 0; pass < 2; pass++) {
        cairo_set_antialias(st->cr, pass == 0 ? CAIRO_ANTIALIAS_NONE : CAIRO_ANTIALIAS_DEFAULT);
        st->filter = pass == 0 ? CAIRO_FILTER_NEAREST : CAIRO_FILTER_BILINEAR;
        for (size_t i = 0; i < n; i++) {
            if (p[i].op == PIC_OP_TEXFACE) {
                texface(st, &p[i]);
            } else {
                triangle(st->cr, &p[i]);
                set_rgb(st->cr, p[i].fill, 1);
                cairo_fill(st->cr);
            }
        }
    }
}

/* Stroked a few at a time: cairo's stroker tessellates a path as one
 * polygon, and a wireframe's thousand segments meeting at vertices made that
 * the slowest step of a small picture (30 ms for 900 edges). Translucent
 * segments then overlap a little darker at their shared ends. */
#define SEGMENTS_PER_STROKE 8

static void segments(struct png_state *st, const struct pic_prim *p)
{
    cairo_t *cr = st->cr;
    const float *q = st->s->pts + p->first;
    set_rgb(cr, p->line, p->alpha);
    cairo_set_line_width(cr, p->width);
    cairo_set_line_cap(cr, p->alpha < 1 ? CAIRO_LINE_CAP_BUTT : CAIRO_LINE_CAP_ROUND);
    for (size_t i = 0; i < p->count; i++, q += 4) {
        cairo_move_to(cr, q[0], q[1]);
        cairo_line_to(cr, q[2], q[3]);
        if (i % SEGMENTS_PER_STROKE == SEGMENTS_PER_STROKE - 1 || i + 1 == p->count)
            cairo_stroke(cr);
    }
}

static void dot(cairo_t *cr, const struct pic_prim *p)
{
    cairo_new_sub_path(cr);
    cairo_arc(cr, p->x[0], p->y[0], p->width, 0, 2 * 3.14159265358979323846);
    if (p->flag) {
        set_rgb(cr, p->fill, 1);
        cairo_fill_preserve(cr);
    }
    set_rgb(cr, p->line, 1);
    cairo_set_line_width(cr, p->x[1]);
    cairo_stroke(cr);
}

static void ramp(cairo_t *cr, const struct pic_prim *p)
{
    cairo_pattern_t *g = cairo_pattern_create_linear(0, p->y[0] + p->y[1], 0, p->y[0]);
    for (int i = 0; i < PIC_VIRIDIS_STOPS; i++) {
        struct pic_rgb c = pic_viridis_stops[i];
        cairo_pattern_add_color_stop_rgb(g, (double)i / (PIC_VIRIDIS_STOPS - 1), c.r / 255.0,
                                         c.g / 255.0, c.b / 255.0);
    }
    cairo_rectangle(cr, p->x[0], p->y[0], p->x[1], p->y[1]);
    cairo_set_source(cr, g);
    cairo_fill(cr);
    cairo_pattern_destroy(g);
}

static void text(struct png_state *st, const struct pic_prim *p)
{
    cairo_t *cr = st->cr;
    const char *t = pic_scene_string(st->s, p);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, p->width);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, t, &ext);
    double x = p->x[0];
    if (p->anchor == PIC_ANCHOR_MIDDLE)
        x -= ext.x_advance / 2;
    else if (p->anchor == PIC_ANCHOR_END)
        x -= ext.x_advance;
    cairo_move_to(cr, x, p->y[0]);
    if (p->flag) { /* a white halo keeps the text legible over the mesh */
        cairo_text_path(cr, t);
        set_rgb(cr, PIC_WHITE, 0.85);
        cairo_set_line_width(cr, p->width / 4);
        cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
        cairo_stroke(cr);
        cairo_move_to(cr, x, p->y[0]);
    }
    set_rgb(cr, p->fill, 1);
    cairo_show_text(cr, t);
}

static void image(struct png_state *st)
{
    const struct pic_scene *s = st->s;
    if (!s->raster)
        return;
    cairo_surface_t *img = cairo_image_surface_create_for_data(
        (unsigned char *)s->raster, CAIRO_FORMAT_ARGB32, s->width, s->height, 4 * s->width);
    cairo_set_source_surface(st->cr, img, 0, 0);
    cairo_pattern_set_filter(cairo_get_source(st->cr), CAIRO_FILTER_NEAREST);
    cairo_paint(st->cr);
    cairo_surface_destroy(img);
}

static void replay(struct png_state *st)
{
    const struct pic_scene *s = st->s;
    for (size_t i = 0; i < s->n;) {
        const struct pic_prim *p = &s->prim[i];
        if (p->op == PIC_OP_FACE || p->op == PIC_OP_TEXFACE) {
            size_t j = i;
            while (j < s->n && (s->prim[j].op == PIC_OP_FACE || s->prim[j].op == PIC_OP_TEXFACE))
                j++;
            faces(st, p, j - i);
            i = j;
            continue;
        }
        switch (p->op) {
        case PIC_OP_SEGMENTS:
            segments(st, p);
            break;
        case PIC_OP_DOT:
            dot(st->cr, p);
            break;
        case PIC_OP_RECT:
            cairo_rectangle(st->cr, p->x[0], p->y[0], p->x[1], p->y[1]);
            set_rgb(st->cr, p->fill, 1);
            cairo_fill(st->cr);
            break;
        case PIC_OP_RAMP:
            ramp(st->cr, p);
            break;
        case PIC_OP_TEXT:
            text(st, p);
            break;
        case PIC_OP_IMAGE:
            image(st);
            break;
        default: /* groups mean nothing to a raster */
            break;
        }
        i++;
    }
}

static cairo_status_t write_buf(void *closure, const unsigned char *data, unsigned int length)
{
    struct api_buf *out = closure;
    api_buf_append(out, (const char *)data, length);
    return out->failed ? CAIRO_STATUS_WRITE_ERROR : CAIRO_STATUS_SUCCESS;
}

static bool cairo_failed(cairo_status_t st, const struct api_buf *out, struct api_error *err)
{
    if (st == CAIRO_STATUS_SUCCESS)
        return false;
    if (st == CAIRO_STATUS_NO_MEMORY || (st == CAIRO_STATUS_WRITE_ERROR && out->failed))
        pic_fail_nomem(err, "the PNG picture");
    else
        api_fail(err, API_CODE_INTERNAL, "cairo: %s", cairo_status_to_string(st));
    return true;
}

bool pic_emit_png(const struct pic_scene *s, struct api_buf *out, struct api_error *err)
{
    cairo_surface_t *surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, s->width, s->height);
    cairo_t *cr = cairo_create(surf);
    struct png_state st;
    memset(&st, 0, sizeof st);
    st.cr = cr;
    st.s = s;
    st.texels = (int)lround(s->texels_per_square);
    st.texels = st.texels < 2 ? 2 : st.texels > 128 ? 128 : st.texels;
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    replay(&st);
    cairo_status_t status = cairo_status(cr);
    for (int i = 0; i < PIC_SHADE_LEVELS; i++)
        if (st.checker[i]) {
            if (status == CAIRO_STATUS_SUCCESS)
                status = cairo_pattern_status(st.checker[i]);
            cairo_pattern_destroy(st.checker[i]);
        }
    cairo_destroy(cr);
    if (status == CAIRO_STATUS_SUCCESS)
        status = cairo_surface_write_to_png_stream(surf, write_buf, out);
    cairo_surface_destroy(surf);
    return !cairo_failed(status, out, err);
}

bool pic_png_encode_argb(const uint32_t *px, int w, int h, struct api_buf *out,
                         struct api_error *err)
{
    cairo_surface_t *img =
        cairo_image_surface_create_for_data((unsigned char *)px, CAIRO_FORMAT_ARGB32, w, h, 4 * w);
    cairo_status_t status = cairo_surface_status(img);
    if (status == CAIRO_STATUS_SUCCESS)
        status = cairo_surface_write_to_png_stream(img, write_buf, out);
    cairo_surface_destroy(img);
    return !cairo_failed(status, out, err);
}

/*
 * picture_svg.c -- writes a scene as an SVG 1.1 document.
 *
 * Written as text rather than through cairo's SVG surface, for three
 * reasons: cairo turns text into glyph outlines (the colour bar's numbers
 * could not be read back, by a test or by a search), it cannot name
 * elements (no <g id="faces"> to count triangles in), and its output for a
 * textured face depends on how its recording surface merges operations. The
 * scene is the same one the PNG is drawn from, so both show the same thing.
 *
 * Contents, in scene order (see picture.h for what tests may count):
 *   <g id="faces" fill="currentColor" stroke="currentColor">: one <path> per
 *     face drawn as a polygon; solid faces carry their colour as color=, a
 *     textured face fill=url(#cN) (N its shade level) with
 *     transform=matrix(...) mapping its UV triangle (the d= coordinates) to
 *     pixels, so the checkerboard pattern, defined in UV units, follows the
 *     map exactly. A stroke of at most 0.5 px in the face's own paint hides
 *     the hairline seams viewers draw between abutting antialiased polygons
 *     (its width is given in the face's UV units: vector-effect is not
 *     supported everywhere, librsvg for one).
 *   <g id="raster">: one <image> (a PNG data: URI) with the sub-pixel faces.
 *   <text> elements carry their words and numbers as text.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/picture_internal.h"

static void color(struct api_buf *b, struct pic_rgb c)
{
    api_buf_printf(b, "#%02x%02x%02x", c.r, c.g, c.b);
}

static void escaped(struct api_buf *b, const char *s)
{
    for (; *s; s++) {
        switch (*s) {
        case '&':
            api_buf_puts(b, "&amp;");
            break;
        case '<':
            api_buf_puts(b, "&lt;");
            break;
        case '>':
            api_buf_puts(b, "&gt;");
            break;
        case '"':
            api_buf_puts(b, "&quot;");
            break;
        default:
            api_buf_append(b, s, 1);
        }
    }
}

static void base64(struct api_buf *b, const unsigned char *d, size_t n)
{
    static const char tab[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    char quad[4];
    for (size_t i = 0; i < n; i += 3) {
        unsigned v = (unsigned)d[i] << 16;
        if (i + 1 < n)
            v |= (unsigned)d[i + 1] << 8;
        if (i + 2 < n)
            v |= d[i + 2];
        quad[0] = tab[v >> 18 & 63];
        quad[1] = tab[v >> 12 & 63];
        quad[2] = i + 1 < n ? tab[v >> 6 & 63] : '=';
        quad[3] = i + 2 < n ? tab[v & 63] : '=';
        api_buf_append(b, quad, 4);
    }
}

/* The seam-hiding stroke (0.5 px was not enough under librsvg: the seams
 * still showed light on the dark squares). A face's is given in its UV units:
 * SEAM_STROKE_PX over the map's largest stretch (its largest singular value),
 * so it is at most that wide any way. */
#define SEAM_STROKE_PX 1.0

static double uv_stroke(const double m[6])
{
    double S = m[0] * m[0] + m[1] * m[1] + m[2] * m[2] + m[3] * m[3];
    double det = m[0] * m[3] - m[1] * m[2];
    double smax = sqrt(0.5 * (S + sqrt(fmax(0, S * S - 4 * det * det))));
    return smax > 0 ? SEAM_STROKE_PX / smax : 0;
}

/* UVs are written relative to a corner (u0, v0) of the pattern's period
 * near the face, the shift moved into the matrix: the same squares, small
 * coordinates (librsvg fails on a strong map far from the UV origin). */
static void local_origin(const struct pic_prim *p, double *u0, double *v0)
{
    double period = 2.0 / API_PICTURE_CHECKER;
    *u0 = floor(p->u[0] / period) * period;
    *v0 = floor(p->v[0] / period) * period;
}

/* A map magnifying a checker square past TILE_MAX_PX: viewers render a
 * pattern's tile at screen resolution (librsvg: out of memory, or an invalid
 * size), so such a face gets a tile of its own, its UV bounding box, holding
 * the few squares it overlaps. (The Frobenius norm bounds the largest
 * stretch.) */
#define TILE_MAX_PX      512.0
#define TILE_MAX_SQUARES 400

static bool own_tile(const double m[6])
{
    double big = TILE_MAX_PX * API_PICTURE_CHECKER;
    return m[0] * m[0] + m[1] * m[1] + m[2] * m[2] + m[3] * m[3] > big * big;
}

/* The face's tile: x0, y0, w, h in its relative UVs (a tenth wider each way,
 * for the stroke, and at least 4 px by the rows of m: librsvg sizes a tile
 * by them and draws nothing from one under a pixel), and the squares' index
 * range; false if too many. */
static bool tile_box(const struct pic_prim *p, const double m[6], double box[4], long sq[4])
{
    double u0, v0, a0 = INFINITY, a1 = -INFINITY, b0 = INFINITY, b1 = -INFINITY;
    local_origin(p, &u0, &v0);
    for (int k = 0; k < 3; k++) {
        a0 = fmin(a0, p->u[k] - u0), a1 = fmax(a1, p->u[k] - u0);
        b0 = fmin(b0, p->v[k] - v0), b1 = fmax(b1, p->v[k] - v0);
    }
    double mu = fmax(0.1 * (a1 - a0), 0.5 * (4 / hypot(m[0], m[2]) - (a1 - a0)));
    double mv = fmax(0.1 * (b1 - b0), 0.5 * (4 / hypot(m[1], m[3]) - (b1 - b0)));
    box[0] = a0 - mu, box[1] = b0 - mv, box[2] = a1 - a0 + 2 * mu, box[3] = b1 - b0 + 2 * mv;
    sq[0] = (long)floor((box[0] + u0) * API_PICTURE_CHECKER);
    sq[1] = (long)floor((box[0] + box[2] + u0) * API_PICTURE_CHECKER);
    sq[2] = (long)floor((box[1] + v0) * API_PICTURE_CHECKER);
    sq[3] = (long)floor((box[1] + box[3] + v0) * API_PICTURE_CHECKER);
    return (sq[1] - sq[0] + 1) * (sq[3] - sq[2] + 1) <= TILE_MAX_SQUARES;
}

static bool face_has_own_tile(const struct pic_prim *p, double m[6])
{
    double box[4];
    long sq[4];
    return p->op == PIC_OP_TEXFACE && pic_texface_matrix(p, m) && own_tile(m) &&
           tile_box(p, m, box, sq);
}

static void face_tile(struct api_buf *b, const struct pic_prim *p, const double m[6], size_t index)
{
    double box[4], u0, v0, side = 1.0 / API_PICTURE_CHECKER, shade;
    long sq[4];
    tile_box(p, m, box, sq);
    local_origin(p, &u0, &v0);
    shade = (double)p->level / (PIC_SHADE_LEVELS - 1);
    api_buf_printf(b,
                   "<pattern id=\"t%zu\" patternUnits=\"userSpaceOnUse\" x=\"%.9g\" "
                   "y=\"%.9g\" width=\"%.9g\" height=\"%.9g\">",
                   index, box[0], box[1], box[2], box[3]);
    for (long j = sq[2]; j <= sq[3]; j++)
        for (long i = sq[0]; i <= sq[1]; i++) { /* content origin: the tile's corner */
            api_buf_printf(b, "<rect x=\"%.9g\" y=\"%.9g\" width=\"%.9g\" height=\"%.9g\" fill=\"",
                           i * side - u0 - box[0], j * side - v0 - box[1], side, side);
            color(b, pic_checker_rgb(((i + j) & 1) != 0, shade));
            api_buf_puts(b, "\"/>");
        }
    api_buf_puts(b, "</pattern>\n");
}

static void defs(const struct pic_scene *s, struct api_buf *b)
{
    bool used[PIC_SHADE_LEVELS] = {false}, ramp = false;
    for (size_t i = 0; i < s->n; i++) {
        if (s->prim[i].op == PIC_OP_TEXFACE)
            used[s->prim[i].level] = true;
        ramp = ramp || s->prim[i].op == PIC_OP_RAMP;
    }
    api_buf_puts(b, "<defs>\n");
    double w = 2.0 / API_PICTURE_CHECKER, h = w / 2;
    for (int l = 0; l < PIC_SHADE_LEVELS; l++) {
        if (!used[l])
            continue;
        double shade = (double)l / (PIC_SHADE_LEVELS - 1);
        api_buf_printf(b,
                       "<pattern id=\"c%d\" patternUnits=\"userSpaceOnUse\" width=\"%g\" "
                       "height=\"%g\"><rect width=\"%g\" height=\"%g\" fill=\"",
                       l, w, w, w, w);
        color(b, pic_checker_rgb(false, shade));
        api_buf_printf(b, "\"/><path d=\"M%g 0h%gv%gh-%gzM0 %gh%gv%gh-%gz\" fill=\"", h, h, h, h, h,
                       h, h, h);
        color(b, pic_checker_rgb(true, shade));
        api_buf_puts(b, "\"/></pattern>\n");
    }
    if (ramp) {
        api_buf_puts(b, "<linearGradient id=\"viridis\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">");
        for (int i = 0; i < PIC_VIRIDIS_STOPS; i++) {
            api_buf_printf(b, "<stop offset=\"%g\" stop-color=\"",
                           (double)i / (PIC_VIRIDIS_STOPS - 1));
            color(b, pic_viridis_stops[i]);
            api_buf_puts(b, "\"/>");
        }
        api_buf_puts(b, "</linearGradient>\n");
    }
    for (size_t i = 0; i < s->n; i++) {
        double m[6];
        if (face_has_own_tile(&s->prim[i], m))
            face_tile(b, &s->prim[i], m, i);
    }
    api_buf_puts(b, "</defs>\n");
}

static void face(struct api_buf *b, const struct pic_prim *p, size_t index)
{
    double m[6];
    if (p->op == PIC_OP_TEXFACE && pic_texface_matrix(p, m)) {
        double u0, v0;
        local_origin(p, &u0, &v0);
        char paint[32];
        if (face_has_own_tile(p, m))
            snprintf(paint, sizeof paint, "url(#t%zu)", index);
        else
            snprintf(paint, sizeof paint, "url(#c%d)", p->level);
        api_buf_printf(b,
                       "<path fill=\"%s\" stroke=\"%s\" stroke-width=\"%.3g\" "
                       "transform=\"matrix(%.8g %.8g %.8g %.8g %.8g %.8g)\" "
                       "d=\"M%.9g %.9gL%.9g %.9gL%.9g %.9gZ\"/>\n",
                       paint, paint, uv_stroke(m), m[0], m[1], m[2], m[3],
                       m[4] + m[0] * u0 + m[2] * v0, m[5] + m[1] * u0 + m[3] * v0, p->u[0] - u0,
                       p->v[0] - v0, p->u[1] - u0, p->v[1] - v0, p->u[2] - u0, p->v[2] - v0);
        return;
    }
    struct pic_rgb c = p->op == PIC_OP_TEXFACE ? pic_texface_plain(p) : p->fill;
    api_buf_puts(b, "<path color=\"");
    color(b, c);
    api_buf_printf(b, "\" d=\"M%.2f %.2fL%.2f %.2fL%.2f %.2fZ\"/>\n", p->x[0], p->y[0], p->x[1],
                   p->y[1], p->x[2], p->y[2]);
}

static void segments(const struct pic_scene *s, struct api_buf *b, const struct pic_prim *p)
{
    api_buf_puts(b, "<path fill=\"none\" stroke=\"");
    color(b, p->line);
    api_buf_printf(b,
                   "\" stroke-opacity=\"%.3g\" stroke-width=\"%.3g\" stroke-linecap=\"round\" d=\"",
                   p->alpha, p->width);
    const float *q = s->pts + p->first;
    for (size_t i = 0; i < p->count; i++, q += 4)
        api_buf_printf(b, "M%.2f %.2fL%.2f %.2f", q[0], q[1], q[2], q[3]);
    api_buf_puts(b, "\"/>\n");
}

static void dot(struct api_buf *b, const struct pic_prim *p)
{
    api_buf_printf(b, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\" fill=\"", p->x[0], p->y[0],
                   p->width);
    if (p->flag)
        color(b, p->fill);
    else
        api_buf_puts(b, "none");
    api_buf_puts(b, "\" stroke=\"");
    color(b, p->line);
    api_buf_printf(b, "\" stroke-width=\"%.3g\"/>\n", p->x[1]);
}

static void text(const struct pic_scene *s, struct api_buf *b, const struct pic_prim *p)
{
    static const char *anchors[] = {"start", "middle", "end"};
    api_buf_printf(b,
                   "<text x=\"%.2f\" y=\"%.2f\" font-family=\"DejaVu Sans, sans-serif\" "
                   "font-size=\"%.3g\" text-anchor=\"%s\" fill=\"",
                   p->x[0], p->y[0], p->width, anchors[p->anchor % 3]);
    color(b, p->fill);
    if (p->flag)
        api_buf_printf(b,
                       "\" stroke=\"#ffffff\" stroke-opacity=\"0.85\" stroke-width=\"%.3g\" "
                       "stroke-linejoin=\"round\" paint-order=\"stroke",
                       p->width / 4);
    api_buf_puts(b, "\">");
    escaped(b, pic_scene_string(s, p));
    api_buf_puts(b, "</text>\n");
}

static bool image(const struct pic_scene *s, struct api_buf *b, struct api_error *err)
{
    if (!s->raster)
        return true;
    struct api_buf png;
    api_buf_init(&png);
    if (!pic_png_encode_argb(s->raster, s->width, s->height, &png, err)) {
        api_buf_free(&png);
        return false;
    }
    api_buf_printf(b,
                   "<image x=\"0\" y=\"0\" width=\"%d\" height=\"%d\" "
                   "xlink:href=\"data:image/png;base64,",
                   s->width, s->height);
    api_buf_reserve(b, png.len / 3 * 4 + 8);
    base64(b, (const unsigned char *)png.data, png.len);
    api_buf_puts(b, "\"/>\n");
    api_buf_free(&png);
    return true;
}

static bool element(const struct pic_scene *s, struct api_buf *b, const struct pic_prim *p,
                    struct api_error *err)
{
    switch (p->op) {
    case PIC_OP_GROUP:
        api_buf_puts(b, "<g id=\"");
        escaped(b, pic_scene_string(s, p));
        if (strcmp(pic_scene_string(s, p), "faces") == 0)
            api_buf_puts(b, "\" fill=\"currentColor\" stroke=\"currentColor\" stroke-width=\"1\" "
                            "stroke-linejoin=\"round");
        api_buf_puts(b, "\">\n");
        break;
    case PIC_OP_END:
        api_buf_puts(b, "</g>\n");
        break;
    case PIC_OP_FACE:
    case PIC_OP_TEXFACE:
        face(b, p, (size_t)(p - s->prim));
        break;
    case PIC_OP_SEGMENTS:
        segments(s, b, p);
        break;
    case PIC_OP_DOT:
        dot(b, p);
        break;
    case PIC_OP_RECT:
    case PIC_OP_RAMP:
        api_buf_printf(b, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"",
                       p->x[0], p->y[0], p->x[1], p->y[1]);
        if (p->op == PIC_OP_RAMP)
            api_buf_puts(b, "url(#viridis)");
        else
            color(b, p->fill);
        api_buf_puts(b, "\"/>\n");
        break;
    case PIC_OP_TEXT:
        text(s, b, p);
        break;
    case PIC_OP_IMAGE:
        return image(s, b, err);
    }
    return true;
}

bool pic_emit_svg(const struct pic_scene *s, struct api_buf *out, struct api_error *err)
{
    api_buf_printf(out,
                   "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                   "<svg xmlns=\"http://www.w3.org/2000/svg\" "
                   "xmlns:xlink=\"http://www.w3.org/1999/xlink\" version=\"1.1\" width=\"%d\" "
                   "height=\"%d\" viewBox=\"0 0 %d %d\">\n",
                   s->width, s->height, s->width, s->height);
    defs(s, out);
    api_buf_printf(out, "<rect width=\"%d\" height=\"%d\" fill=\"#ffffff\"/>\n", s->width,
                   s->height);
    for (size_t i = 0; i < s->n; i++)
        if (!element(s, out, &s->prim[i], err))
            return false;
    api_buf_puts(out, "</svg>\n");
    if (out->failed)
        return pic_fail_nomem(err, "the SVG picture");
    return true;
}

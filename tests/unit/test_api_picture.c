/*
 * test_api_picture.c -- the pictures (api/picture.h), read back the way a
 * reader would: the SVG with expat, the PNG with cairo.
 *
 * svg elements      the SVG is well-formed XML; <g id="faces"> has one <path>
 *                   per face whose screen bounding box is at least
 *                   API_PICTURE_SUBPIXEL px (on a small mesh: every face),
 *                   <g id="raster"> one <image> exactly when some face is
 *                   smaller; a big mesh in a small picture has few paths
 * png size          the PNG decodes, and its longer side is the asked size
 * flipped red       an anisotropic run with flipped faces [G §3.1]: red pixels
 *                   at every flipped face, and none away from them; the
 *                   picture's counts are core/validity.c's
 * colour bar        the bar's printed range is the data's (beta_eff / beta
 *                   averaged per face); an isometry has stretch and area
 *                   ratio 1 everywhere
 * checkerboard      a flat unit square with the identity map shows 8 equal
 *                   squares along a row and a column (7 colour changes, at
 *                   u = k/8)
 * default view      a plane is seen along its normal; the view maximises the
 *                   projected area sum_f A_f |n_f . d| (checked against a
 *                   sphere of sampled directions), also on a nearly closed
 *                   cylinder where the vector area cancels
 * bad input         empty, malformed or degenerate inputs and bad options are
 *                   errors with a code and a detail, never a crash
 */
#include <cairo/cairo.h>
#include <expat.h>
#include <fontconfig/fontconfig.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/picture.h"
#include "core/ap.h"
#include "tests/support/mesh_gen.h"
#include "tests/support/testlib.h"

#define PI 3.14159265358979323846

/* ------------------------------------------------------------ fixtures */

struct fixture {
    struct test_mesh tm;
    struct ap_mesh m;
    double *h;
    struct ap_result res;
    bool solved;
};

static void fixture_free(struct fixture *f)
{
    if (f->solved)
        ap_result_free(&f->res);
    free(f->h);
    test_mesh_free(&f->tm);
    memset(f, 0, sizeof *f);
}

/* A bumpy patch of about nv vertices, its radial field, solved. */
static bool bumpy(struct fixture *f, int nv, uint64_t seed, enum ap_scheme s, double beta, int grid)
{
    memset(f, 0, sizeof *f);
    CHECK(test_mesh_bumpy_patch(nv, seed, &f->tm) == 0, "out of memory");
    f->h = test_field_radial(&f->tm, NULL, 1.0 / test_mesh_bbox_diagonal(&f->tm));
    f->m = test_mesh_view(&f->tm);
    struct ap_options o;
    ap_options_init(&o);
    o.scheme = s;
    o.beta = beta;
    o.directions = f->h;
    o.grid_rows = o.grid_cols = grid;
    struct ap_error err;
    enum ap_status st = f->h ? ap_parameterize(&f->m, &o, &f->res, &err) : AP_ENOMEM;
    f->solved = st == AP_OK;
    CHECK(f->solved, "%s beta %g: %s: %s", ap_scheme_name(s), beta, ap_status_code(st),
          f->h ? err.detail : "");
    return f->solved;
}

static bool render(const struct api_picture_input *in, enum api_picture_kind k,
                   enum api_picture_format fmt, int size, enum api_picture_color c,
                   struct api_buf *out, struct api_picture_report *rep)
{
    struct api_picture_options o;
    api_picture_options_init(&o);
    o.kind = k;
    o.format = fmt;
    o.size = size;
    o.color = c;
    struct api_error err;
    memset(&err, 0, sizeof err);
    api_buf_init(out);
    bool ok = api_picture_render(in, &o, out, rep, &err);
    CHECK(ok, "%s picture: %s: %s", api_picture_kind_name(k), api_error_code(&err), err.detail);
    return ok;
}

/* A mesh mapped by its own x and y (the identity map, for a flat mesh):
 * make f->tm, then call flat_map(). f must not move (in points into it). */
struct flat {
    struct test_mesh tm;
    struct ap_mesh m;
    double *uv;
    struct api_picture_input in;
};

static bool flat_map(struct flat *f)
{
    f->uv = malloc(2 * (size_t)f->tm.nv * sizeof *f->uv);
    for (int i = 0; f->uv && i < f->tm.nv; i++) {
        f->uv[2 * i] = f->tm.xyz[3 * i];
        f->uv[2 * i + 1] = f->tm.xyz[3 * i + 1];
    }
    f->m = test_mesh_view(&f->tm);
    memset(&f->in, 0, sizeof f->in);
    f->in.mesh = &f->m;
    f->in.uv = f->uv;
    CHECK(f->uv != NULL, "out of memory");
    return f->uv != NULL;
}

static void flat_free(struct flat *f)
{
    free(f->uv);
    test_mesh_free(&f->tm);
}

/* ----------------------------------------------------------- SVG reader */

struct svg {
    int depth, faces_depth, raster_depth, colorbar_depth;
    int faces_paths, raster_images, elements;
    bool in_colorbar_text;
    char text[64];
    size_t text_len;
    double numbers[8];
    int n_numbers;
};

static const char *attr(const char **a, const char *name)
{
    for (; a[0]; a += 2)
        if (strcmp(a[0], name) == 0)
            return a[1];
    return NULL;
}

static void XMLCALL svg_start(void *data, const char *el, const char **a)
{
    struct svg *s = data;
    s->depth++;
    s->elements++;
    const char *id = attr(a, "id");
    if (strcmp(el, "g") == 0 && id) {
        if (strcmp(id, "faces") == 0)
            s->faces_depth = s->depth;
        if (strcmp(id, "raster") == 0)
            s->raster_depth = s->depth;
        if (strcmp(id, "colorbar") == 0)
            s->colorbar_depth = s->depth;
    }
    if (strcmp(el, "path") == 0 && s->depth == s->faces_depth + 1)
        s->faces_paths++;
    if (strcmp(el, "image") == 0 && s->depth == s->raster_depth + 1)
        s->raster_images++;
    if (strcmp(el, "text") == 0 && s->depth == s->colorbar_depth + 1) {
        s->in_colorbar_text = true;
        s->text_len = 0;
    }
}

static void XMLCALL svg_end(void *data, const char *el)
{
    struct svg *s = data;
    if (s->in_colorbar_text && strcmp(el, "text") == 0) {
        s->text[s->text_len] = '\0';
        if (s->n_numbers < 8)
            s->numbers[s->n_numbers++] = strtod(s->text, NULL);
        s->in_colorbar_text = false;
    }
    if (s->depth == s->faces_depth)
        s->faces_depth = -10;
    if (s->depth == s->raster_depth)
        s->raster_depth = -10;
    if (s->depth == s->colorbar_depth)
        s->colorbar_depth = -10;
    s->depth--;
}

static void XMLCALL svg_chars(void *data, const char *t, int len)
{
    struct svg *s = data;
    for (int i = 0; s->in_colorbar_text && i < len && s->text_len + 1 < sizeof s->text; i++)
        s->text[s->text_len++] = t[i];
}

/* Parses b; false (and a failed check) if it is not well-formed XML. */
static bool parse_svg(const struct api_buf *b, struct svg *s)
{
    memset(s, 0, sizeof *s);
    s->faces_depth = s->raster_depth = s->colorbar_depth = -10;
    XML_Parser p = XML_ParserCreate("UTF-8");
    XML_SetUserData(p, s);
    XML_SetElementHandler(p, svg_start, svg_end);
    XML_SetCharacterDataHandler(p, svg_chars);
    bool ok = XML_Parse(p, b->data, (int)b->len, 1) == XML_STATUS_OK;
    CHECK(ok, "the SVG is not well-formed XML: %s at line %lu",
          XML_ErrorString(XML_GetErrorCode(p)), (unsigned long)XML_GetCurrentLineNumber(p));
    XML_ParserFree(p);
    return ok;
}

/* ----------------------------------------------------------- PNG reader */

struct reader {
    const unsigned char *p;
    size_t left;
};

static cairo_status_t read_bytes(void *closure, unsigned char *data, unsigned int n)
{
    struct reader *r = closure;
    if (n > r->left)
        return CAIRO_STATUS_READ_ERROR;
    memcpy(data, r->p, n);
    r->p += n;
    r->left -= n;
    return CAIRO_STATUS_SUCCESS;
}

static cairo_surface_t *decode_png(const struct api_buf *b)
{
    struct reader r = {(const unsigned char *)b->data, b->len};
    cairo_surface_t *s = cairo_image_surface_create_from_png_stream(read_bytes, &r);
    bool ok = cairo_surface_status(s) == CAIRO_STATUS_SUCCESS;
    CHECK(ok, "the PNG does not decode: %s", cairo_status_to_string(cairo_surface_status(s)));
    if (!ok) {
        cairo_surface_destroy(s);
        return NULL;
    }
    cairo_surface_flush(s);
    return s;
}

static void pixel(cairo_surface_t *s, int x, int y, int rgb[3])
{
    const unsigned char *d = cairo_image_surface_get_data(s);
    uint32_t v = *(const uint32_t *)(d + (size_t)y * cairo_image_surface_get_stride(s) + 4 * x);
    rgb[0] = v >> 16 & 255;
    rgb[1] = v >> 8 & 255;
    rgb[2] = v & 255;
}

static bool is_red(const int c[3])
{
    return c[0] > 170 && c[1] < 90 && c[2] < 90;
}

/* ---------------------------------------------------------------- tests */

/* A small solved mesh: every face is a polygon of the SVG, for each kind. */
static void test_svg_one_path_per_face(void)
{
    struct fixture f;
    if (!bumpy(&f, 400, 3, AP_SCHEME_CLAMPED, 30, 8)) {
        fixture_free(&f);
        return;
    }
    struct api_picture_input in;
    api_picture_input_from_result(&in, &f.m, &f.res, f.h);
    for (int k = 0; k < API_PICTURE_KIND_COUNT; k++) {
        struct api_buf out;
        struct api_picture_report rep;
        struct svg s;
        if (!render(&in, (enum api_picture_kind)k, API_PICTURE_SVG, 512, API_PICTURE_COLOR_AUTO,
                    &out, &rep) ||
            !parse_svg(&out, &s)) {
            api_buf_free(&out);
            continue;
        }
        /* 3D pictures draw ears too: they have 3D area, only no UV area */
        bool uv_kind = k == API_PICTURE_UV || k == API_PICTURE_GRID;
        int expect = uv_kind ? f.tm.nf - f.res.validity.ears : f.tm.nf;
        CHECK(rep.faces_raster == 0 && rep.faces_vector == expect,
              "%s: %d polygons + %d raster faces, expected all %d as polygons",
              api_picture_kind_name(k), rep.faces_vector, rep.faces_raster, expect);
        CHECK(s.faces_paths == expect, "%s: <g id=\"faces\"> holds %d paths, expected %d",
              api_picture_kind_name(k), s.faces_paths, expect);
        CHECK(s.raster_images == 0, "%s: a raster image on a mesh with no small face",
              api_picture_kind_name(k));
        api_buf_free(&out);
    }
    fixture_free(&f);
}

/* The subpixel rule on a big mesh in a small picture, counted from the UVs. */
static void test_svg_decimates_small_faces(void)
{
    struct flat fl = {0};
    CHECK(test_mesh_square(150, 0.1, 11, &fl.tm) == 0, "out of memory");
    struct api_buf out;
    struct api_picture_report rep;
    struct svg s;
    api_buf_init(&out);
    if (flat_map(&fl) &&
        render(&fl.in, API_PICTURE_UV, API_PICTURE_SVG, 128, API_PICTURE_COLOR_NONE, &out, &rep) &&
        parse_svg(&out, &s)) {
        const struct test_mesh *tm = &fl.tm;
        int big = 0;
        for (int f = 0; f < tm->nf; f++) {
            double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
            for (int k = 0; k < 3; k++) {
                int v = tm->tri[3 * f + k];
                double x = rep.uv_x0 + rep.uv_scale * fl.uv[2 * v];
                double y = rep.uv_y0 - rep.uv_scale * fl.uv[2 * v + 1];
                x0 = fmin(x0, x), x1 = fmax(x1, x), y0 = fmin(y0, y), y1 = fmax(y1, y);
            }
            big += fmax(x1 - x0, y1 - y0) >= API_PICTURE_SUBPIXEL;
        }
        CHECK(rep.faces_vector == big && s.faces_paths == big,
              "%d faces have a bounding box >= %g px, the report says %d, the SVG has %d paths",
              big, API_PICTURE_SUBPIXEL, rep.faces_vector, s.faces_paths);
        CHECK(rep.faces_vector + rep.faces_raster == tm->nf, "%d + %d faces drawn of %d",
              rep.faces_vector, rep.faces_raster, tm->nf);
        CHECK(s.raster_images == 1, "%d raster images, expected 1", s.raster_images);
        CHECK(s.elements < 200, "%d SVG elements for %d faces in a 128 px picture", s.elements,
              tm->nf);
    }
    api_buf_free(&out);
    flat_free(&fl);
}

static void test_png_size(void)
{
    struct fixture f;
    if (!bumpy(&f, 900, 5, AP_SCHEME_CLAMPED, 30, 16)) {
        fixture_free(&f);
        return;
    }
    struct api_picture_input in;
    api_picture_input_from_result(&in, &f.m, &f.res, f.h);
    const int sizes[] = {API_PICTURE_SIZE_MIN, 300, 512};
    for (int k = 0; k < API_PICTURE_KIND_COUNT; k++)
        for (int i = 0; i < 3; i++) {
            struct api_buf out;
            struct api_picture_report rep;
            if (render(&in, (enum api_picture_kind)k, API_PICTURE_PNG, sizes[i],
                       API_PICTURE_COLOR_AUTO, &out, &rep)) {
                cairo_surface_t *img = decode_png(&out);
                int w = img ? cairo_image_surface_get_width(img) : 0;
                int h = img ? cairo_image_surface_get_height(img) : 0;
                CHECK((w > h ? w : h) == sizes[i] && w == rep.width && h == rep.height,
                      "%s at %d px: the PNG is %dx%d, the report says %dx%d",
                      api_picture_kind_name(k), sizes[i], w, h, rep.width, rep.height);
                if (img)
                    cairo_surface_destroy(img);
            }
            api_buf_free(&out);
        }
    fixture_free(&f);
}

/* Distance in pixels from (x, y) to the screen triangle of face f. */
static double distance_to_face(const struct api_picture_report *rep, const double *uv, const int *t,
                               double x, double y)
{
    double px[3], py[3], best = INFINITY;
    for (int k = 0; k < 3; k++) {
        px[k] = rep->uv_x0 + rep->uv_scale * uv[2 * t[k]];
        py[k] = rep->uv_y0 - rep->uv_scale * uv[2 * t[k] + 1];
    }
    for (int k = 0; k < 3; k++) { /* to each side; inside counts as near a side */
        double ax = px[k], ay = py[k], bx = px[(k + 1) % 3], by = py[(k + 1) % 3];
        double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
        double s = l2 > 0 ? ((x - ax) * dx + (y - ay) * dy) / l2 : 0;
        s = s < 0 ? 0 : s > 1 ? 1 : s;
        best = fmin(best, hypot(x - ax - s * dx, y - ay - s * dy));
    }
    return best;
}

static void check_red_where_flipped(const struct fixture *f, const struct api_picture_report *rep,
                                    cairo_surface_t *img, const char *what)
{
    const double *uv = f->res.uv;
    double tau = 1e-10 / f->tm.nf, near = 7.0; /* px: a marker's reach */
    int missing = 0, stray = 0;
    for (int k = 0; k < f->tm.nf; k++) {
        const int *t = f->tm.tri + 3 * k;
        double A = 0.5 * ((uv[2 * t[1]] - uv[2 * t[0]]) * (uv[2 * t[2] + 1] - uv[2 * t[0] + 1]) -
                          (uv[2 * t[1] + 1] - uv[2 * t[0] + 1]) * (uv[2 * t[2]] - uv[2 * t[0]]));
        if (!(A < -tau))
            continue;
        double cx = 0, cy = 0;
        for (int c = 0; c < 3; c++) {
            cx += (rep->uv_x0 + rep->uv_scale * uv[2 * t[c]]) / 3;
            cy += (rep->uv_y0 - rep->uv_scale * uv[2 * t[c] + 1]) / 3;
        }
        bool found = false;
        for (int dy = -6; dy <= 6 && !found; dy++)
            for (int dx = -6; dx <= 6 && !found; dx++) {
                int x = (int)cx + dx, y = (int)cy + dy, c[3];
                if (x >= 0 && y >= 0 && x < rep->width && y < rep->height) {
                    pixel(img, x, y, c);
                    found = is_red(c);
                }
            }
        missing += !found;
    }
    /* every red pixel of the square's part of the picture is near a flipped face */
    int x_end = (int)(rep->uv_x0 + rep->uv_scale) + 4, y_end = (int)rep->uv_y0 + 4;
    for (int y = 0; y < y_end && y < rep->height; y++)
        for (int x = 0; x < x_end && x < rep->width; x++) {
            int c[3];
            pixel(img, x, y, c);
            if (!is_red(c))
                continue;
            bool ok = false;
            for (int k = 0; k < f->tm.nf && !ok; k++)
                if (f->res.validity.flipped > 0) {
                    const int *t = f->tm.tri + 3 * k;
                    double A =
                        (uv[2 * t[1]] - uv[2 * t[0]]) * (uv[2 * t[2] + 1] - uv[2 * t[0] + 1]) -
                        (uv[2 * t[1] + 1] - uv[2 * t[0] + 1]) * (uv[2 * t[2]] - uv[2 * t[0]]);
                    ok = 0.5 * A < -tau && distance_to_face(rep, uv, t, x + 0.5, y + 0.5) <= near;
                }
            stray += !ok;
        }
    CHECK(missing == 0, "%s: %d flipped faces show no red pixel within 6 px of their centroid",
          what, missing);
    CHECK(stray == 0, "%s: %d red pixels farther than %g px from every flipped face", what, stray,
          near);
}

static void test_flipped_faces_red(void)
{
    struct fixture f;
    bool found = false;
    /* the smallest beta of a ladder at which the unclamped scheme flips a
     * few faces on this patch [G §3.1] */
    for (double beta = 64; beta <= 1e5 && !found; beta *= 2) {
        if (!bumpy(&f, 400, 1, AP_SCHEME_ANISOTROPIC, beta, 0)) {
            fixture_free(&f);
            return;
        }
        found = f.res.validity.flipped > 0;
        if (!found)
            fixture_free(&f);
    }
    CHECK(found, "no beta up to 1e5 flips a face of the 400-vertex patch");
    if (!found)
        return;
    printf("# anisotropic beta %g: %d flipped of %d faces\n", f.res.beta, f.res.validity.flipped,
           f.tm.nf);
    struct api_picture_input in;
    api_picture_input_from_result(&in, &f.m, &f.res, f.h);
    const enum api_picture_color colors[] = {API_PICTURE_COLOR_STRETCH, API_PICTURE_COLOR_NONE};
    for (int c = 0; c < 2; c++) {
        struct api_buf out;
        struct api_picture_report rep;
        if (render(&in, API_PICTURE_UV, API_PICTURE_PNG, 512, colors[c], &out, &rep)) {
            CHECK(rep.flipped == f.res.validity.flipped &&
                      rep.degenerate == f.res.validity.degenerate,
                  "the picture counts %d flipped, %d degenerate; the core %d, %d", rep.flipped,
                  rep.degenerate, f.res.validity.flipped, f.res.validity.degenerate);
            cairo_surface_t *img = decode_png(&out);
            if (img) {
                check_red_where_flipped(&f, &rep, img, api_picture_color_name(colors[c]));
                cairo_surface_destroy(img);
            }
        }
        api_buf_free(&out);
    }
    fixture_free(&f);
}

/* The colour bar's three labels, lowest and highest. */
static bool bar_range(const struct api_buf *svg, double *lo, double *hi)
{
    struct svg s;
    if (!parse_svg(svg, &s))
        return false;
    CHECK(s.n_numbers == 3, "the colour bar has %d labels, expected 3", s.n_numbers);
    *lo = INFINITY, *hi = -INFINITY;
    for (int i = 0; i < s.n_numbers; i++)
        *lo = fmin(*lo, s.numbers[i]), *hi = fmax(*hi, s.numbers[i]);
    return s.n_numbers > 0;
}

static bool close_to(double a, double b)
{
    return fabs(a - b) <= 1e-3 * fmax(fabs(a), fabs(b)) + 1e-12;
}

static void test_colorbar_range(void)
{
    struct fixture f;
    if (bumpy(&f, 900, 9, AP_SCHEME_CLAMPED, 40, 0)) {
        /* the data: per face, the mean of beta_eff / beta over interior vertices */
        double lo = INFINITY, hi = -INFINITY;
        for (int k = 0; k < f.tm.nf; k++) {
            double sum = 0;
            int n = 0;
            for (int c = 0; c < 3; c++) {
                double r = f.res.beta_eff[f.tm.tri[3 * k + c]] / f.res.beta;
                if (isfinite(r))
                    sum += r, n++;
            }
            if (n)
                lo = fmin(lo, sum / n), hi = fmax(hi, sum / n);
        }
        CHECK(lo < hi, "beta 40 clamps no vertex of the patch: the test needs a range");
        struct api_picture_input in;
        api_picture_input_from_result(&in, &f.m, &f.res, f.h);
        struct api_buf out;
        struct api_picture_report rep;
        double blo, bhi;
        if (render(&in, API_PICTURE_UV, API_PICTURE_SVG, 512, API_PICTURE_COLOR_BETA, &out, &rep) &&
            bar_range(&out, &blo, &bhi)) {
            CHECK(close_to(blo, lo) && close_to(bhi, hi),
                  "the bar reads [%.6g, %.6g], the data spans [%.6g, %.6g]", blo, bhi, lo, hi);
            CHECK(rep.color_lo == lo && rep.color_hi == hi, "the report's range [%.17g, %.17g]",
                  rep.color_lo, rep.color_hi);
        }
        api_buf_free(&out);
    }
    fixture_free(&f);

    /* an isometry (a flat grid mapped by its own coordinates): stretch and
     * area ratio are 1 on every face [S01] */
    struct flat fl = {0};
    CHECK(test_mesh_square(12, 0.1, 4, &fl.tm) == 0, "out of memory");
    const enum api_picture_color q[] = {API_PICTURE_COLOR_STRETCH, API_PICTURE_COLOR_AREA};
    bool mapped = flat_map(&fl);
    for (int i = 0; mapped && i < 2; i++) {
        struct api_buf out;
        struct api_picture_report rep;
        double blo, bhi;
        if (render(&fl.in, API_PICTURE_UV, API_PICTURE_SVG, 400, q[i], &out, &rep) &&
            bar_range(&out, &blo, &bhi))
            CHECK(fabs(rep.color_lo - 1) < 1e-9 && fabs(rep.color_hi - 1) < 1e-9 && blo == 1 &&
                      bhi == 1,
                  "%s of an isometry: range [%.17g, %.17g], bar [%g, %g], expected 1",
                  api_picture_color_name(q[i]), rep.color_lo, rep.color_hi, blo, bhi);
        api_buf_free(&out);
    }
    flat_free(&fl);
}

/* Light/dark changes along a line of pixels from (x0, y0) to (x1, y1);
 * positions[] gets where they happen (a fraction of the way). */
static int transitions(cairo_surface_t *img, double x0, double y0, double x1, double y1,
                       double *positions, int max)
{
    int n = 0, last = -1, steps = (int)fmax(fabs(x1 - x0), fabs(y1 - y0));
    for (int s = 0; s <= steps; s++) {
        int c[3];
        pixel(img, (int)(x0 + (x1 - x0) * s / steps), (int)(y0 + (y1 - y0) * s / steps), c);
        int dark = (c[0] + c[1] + c[2]) < 3 * 150;
        if (last >= 0 && dark != last && n < max)
            positions[n++] = (double)s / steps;
        last = dark;
    }
    return n;
}

static void test_flat_checkerboard(void)
{
    struct flat fl = {0}; /* 6 x 6 vertices: faces do not line up with the squares */
    CHECK(test_mesh_grid(6, 6, TEST_DIAG_SW_NE, 0, &fl.tm) == 0, "out of memory");
    struct api_buf out;
    struct api_picture_report rep;
    api_buf_init(&out);
    if (flat_map(&fl) && render(&fl.in, API_PICTURE_TEXTURE, API_PICTURE_PNG, 512,
                                API_PICTURE_COLOR_AUTO, &out, &rep)) {
        CHECK(fabs(rep.view[2] - 1) < 1e-12, "the view of a patch in z = 0 is (%g, %g, %g)",
              rep.view[0], rep.view[1], rep.view[2]);
        cairo_surface_t *img = decode_png(&out);
        /* pixel of (x, y): x0 + scale * (right . p), y0 - scale * (up . p) */
        double px0 = rep.x0 + rep.scale * 0, px1 = rep.x0 + rep.scale * 1;
        double py0 = rep.y0 - rep.scale * 0, py1 = rep.y0 - rep.scale * 1;
        for (int dir = 0; img && dir < 2; dir++) {
            double pos[16];
            double mid = (0.5 + 1.0 / 16); /* the middle of a row of squares */
            int n = dir == 0 ? transitions(img, px0 + 3, py0 + (py1 - py0) * mid, px1 - 3,
                                           py0 + (py1 - py0) * mid, pos, 16)
                             : transitions(img, px0 + (px1 - px0) * mid, py0 - 3,
                                           px0 + (px1 - px0) * mid, py1 + 3, pos, 16);
            CHECK(n == API_PICTURE_CHECKER - 1, "%s: %d colour changes, expected %d",
                  dir == 0 ? "a row" : "a column", n, API_PICTURE_CHECKER - 1);
            double span = fabs(px1 - px0) - 6, worst = 0;
            for (int k = 0; k < n && n == API_PICTURE_CHECKER - 1; k++) {
                double u = (3 + pos[k] * span) / fabs(px1 - px0);
                worst = fmax(worst, fabs(u - (k + 1.0) / API_PICTURE_CHECKER));
            }
            CHECK(worst * fabs(px1 - px0) <= 2.0, "%s: a square edge is %.2f px off k/8",
                  dir == 0 ? "a row" : "a column", worst * fabs(px1 - px0));
        }
        if (img)
            cairo_surface_destroy(img);
    }
    api_buf_free(&out);
    flat_free(&fl);
}

/* P(d) = sum_f A_f |n_f . d| */
static double projected(const struct test_mesh *tm, const double d[3])
{
    double p = 0;
    for (int f = 0; f < tm->nf; f++) {
        const double *a = tm->xyz + 3 * tm->tri[3 * f], *b = tm->xyz + 3 * tm->tri[3 * f + 1],
                     *c = tm->xyz + 3 * tm->tri[3 * f + 2];
        double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                       e1[0] * e2[1] - e1[1] * e2[0]};
        p += 0.5 * fabs(n[0] * d[0] + n[1] * d[1] + n[2] * d[2]);
    }
    return p;
}

/* P(view) >= P of every direction of a 40 x 80 sphere grid. */
static void check_view_maximal(const struct test_mesh *tm, const char *what)
{
    struct ap_mesh m = test_mesh_view(tm);
    double d[3];
    CHECK(api_picture_default_view(&m, d), "%s: no default view", what);
    double pv = projected(tm, d), best = 0;
    for (int i = 0; i <= 40; i++)
        for (int j = 0; j < 80; j++) {
            double th = PI * i / 40, ph = 2 * PI * j / 80;
            double s[3] = {sin(th) * cos(ph), sin(th) * sin(ph), cos(th)};
            best = fmax(best, projected(tm, s));
        }
    CHECK(pv >= best * (1 - 1e-9), "%s: P(view) = %.9g below a sampled %.9g", what, pv, best);
}

static void test_default_view(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_square(9, 0.1, 2, &tm) == 0, "out of memory");
    struct ap_mesh m = test_mesh_view(&tm);
    double d[3];
    CHECK(api_picture_default_view(&m, d) && fabs(d[2] - 1) < 1e-12,
          "a patch in z = 0, counter-clockwise from +z: view (%g, %g, %g), expected +z", d[0], d[1],
          d[2]);
    /* tilted: rotate the plane so its normal is n; the view follows */
    const double n[3] = {0.48, -0.6, 0.64}; /* unit */
    double u[3] = {0.8, 0, -0.6},           /* unit, orthogonal to n; w = n x u, so u x w = n */
        w[3] = {n[1] * u[2] - n[2] * u[1], n[2] * u[0] - n[0] * u[2], n[0] * u[1] - n[1] * u[0]};
    for (int i = 0; i < tm.nv; i++) {
        double x = tm.xyz[3 * i], y = tm.xyz[3 * i + 1];
        for (int k = 0; k < 3; k++)
            tm.xyz[3 * i + k] = x * u[k] + y * w[k] + 5 * n[k];
    }
    CHECK(api_picture_default_view(&m, d) &&
              fabs(d[0] * n[0] + d[1] * n[1] + d[2] * n[2] - 1) < 1e-6, /* float area vectors */
          "a tilted plane: view (%g, %g, %g), expected its normal", d[0], d[1], d[2]);
    test_mesh_free(&tm);

    CHECK(test_mesh_bumpy_patch(900, 8, &tm) == 0, "out of memory");
    check_view_maximal(&tm, "bumpy patch");
    test_mesh_free(&tm);

    /* a cylinder open by 20 degrees: its vector area nearly cancels */
    CHECK(test_mesh_grid(37, 5, TEST_DIAG_SW_NE, 0, &tm) == 0, "out of memory");
    for (int i = 0; i < tm.nv; i++) {
        double a = (-170 + 340 * tm.xyz[3 * i]) * PI / 180, y = tm.xyz[3 * i + 1];
        tm.xyz[3 * i] = cos(a), tm.xyz[3 * i + 1] = 2 * y, tm.xyz[3 * i + 2] = sin(a);
    }
    check_view_maximal(&tm, "open cylinder");
    test_mesh_free(&tm);
}

static void expect_error(const struct api_picture_input *in, const struct api_picture_options *o,
                         enum api_code code, enum ap_status core, const char *what)
{
    struct api_buf out;
    api_buf_init(&out);
    struct api_error err;
    memset(&err, 0, sizeof err);
    bool ok = api_picture_render(in, o, &out, NULL, &err);
    CHECK(!ok && err.code == code && (code != API_CODE_CORE || err.core == core) &&
              err.detail[0] != '\0',
          "%s: ok %d, code %s, detail \"%s\"", what, ok, api_error_code(&err), err.detail);
    api_buf_free(&out);
}

/* Malformed input and options, for one format. */
static void bad_input_for(struct flat *fl, enum api_picture_format fmt)
{
    struct api_picture_options o;
    api_picture_options_init(&o);
    o.format = fmt;
    struct ap_mesh empty = {0, 0, NULL, NULL};
    struct api_picture_input e = fl->in;
    e.mesh = &empty;
    expect_error(&e, &o, API_CODE_CORE, AP_EEMPTY, "an empty mesh");
    e = fl->in;
    e.uv = NULL;
    expect_error(&e, &o, API_CODE_CORE, AP_EEMPTY, "no UVs");
    expect_error(NULL, &o, API_CODE_CORE, AP_EEMPTY, "no input");
    int saved = fl->tm.tri[7];
    fl->tm.tri[7] = fl->tm.nv;
    expect_error(&fl->in, &o, API_CODE_CORE, AP_EINDEX, "a face id out of range");
    fl->tm.tri[7] = saved;
    double saved_uv = fl->uv[5];
    fl->uv[5] = NAN;
    expect_error(&fl->in, &o, API_CODE_CORE, AP_ENONFINITE, "a NaN UV");
    fl->uv[5] = saved_uv;
    o.kind = API_PICTURE_GRID;
    expect_error(&fl->in, &o, API_CODE_BAD_PARAMETER, AP_OK, "grid without a grid");
    o.kind = API_PICTURE_FIELD;
    expect_error(&fl->in, &o, API_CODE_BAD_PARAMETER, AP_OK, "field without directions");
    o.kind = API_PICTURE_UV;
    o.color = API_PICTURE_COLOR_BETA;
    expect_error(&fl->in, &o, API_CODE_BAD_PARAMETER, AP_OK, "color=beta without beta_eff");
    o.color = API_PICTURE_COLOR_AUTO;
    o.size = API_PICTURE_SIZE_MAX + 1;
    expect_error(&fl->in, &o, API_CODE_BAD_PARAMETER, AP_OK, "size over the maximum");
    o.size = 10;
    expect_error(&fl->in, &o, API_CODE_BAD_PARAMETER, AP_OK, "size under the minimum");
    o.size = API_PICTURE_SIZE_DEFAULT;
    o.kind = API_PICTURE_TEXTURE;
    o.has_view = true;
    expect_error(&fl->in, &o, API_CODE_BAD_PARAMETER, AP_OK, "view 0,0,0");
    o.has_view = false;
}

/* Every vertex at one point: no view can show it (but with the field's
 * directions given, so that is the error). */
static void collapsed_mesh(struct flat *fl)
{
    size_t n = 3 * (size_t)fl->tm.nv;
    double *saved = malloc(n * sizeof *saved), *h = calloc(3 * (size_t)fl->tm.nf, sizeof *h);
    if (saved && h) {
        memcpy(saved, fl->tm.xyz, n * sizeof *saved);
        for (size_t i = 0; i < n; i++)
            fl->tm.xyz[i] = 1.5;
        struct api_picture_input in = fl->in;
        in.directions = h;
        struct api_picture_options o;
        api_picture_options_init(&o);
        o.kind = API_PICTURE_TEXTURE;
        expect_error(&in, &o, API_CODE_BAD_PARAMETER, AP_OK, "texture of a collapsed mesh");
        o.kind = API_PICTURE_FIELD;
        expect_error(&in, &o, API_CODE_BAD_PARAMETER, AP_OK, "field of a collapsed mesh");
        memcpy(fl->tm.xyz, saved, n * sizeof *saved);
    }
    free(saved);
    free(h);
}

static void test_bad_input(void)
{
    struct flat fl = {0};
    CHECK(test_mesh_square(5, 0, 1, &fl.tm) == 0, "out of memory");
    if (!flat_map(&fl)) {
        flat_free(&fl);
        return;
    }
    for (int fmt = 0; fmt < API_PICTURE_FORMAT_COUNT; fmt++)
        bad_input_for(&fl, (enum api_picture_format)fmt);
    collapsed_mesh(&fl);
    /* a UV map collapsed to a point is a picture (every face degenerate, ringed) */
    for (int i = 0; i < 2 * fl.tm.nv; i++)
        fl.uv[i] = 0.5;
    struct api_buf out;
    struct api_picture_report rep;
    if (render(&fl.in, API_PICTURE_UV, API_PICTURE_SVG, 256, API_PICTURE_COLOR_STRETCH, &out, &rep))
        CHECK(rep.degenerate == fl.tm.nf && isnan(rep.color_lo), "%d degenerate of %d, range %g",
              rep.degenerate, fl.tm.nf, rep.color_lo);
    api_buf_free(&out);
    flat_free(&fl);
}

static void test_names(void)
{
    for (int k = 0; k < API_PICTURE_KIND_COUNT; k++) {
        enum api_picture_kind back;
        CHECK(api_picture_kind_from_name(api_picture_kind_name((enum api_picture_kind)k), &back) &&
                  back == (enum api_picture_kind)k,
              "kind %d does not round-trip", k);
    }
    for (int c = 0; c < API_PICTURE_COLOR_COUNT; c++) {
        enum api_picture_color back;
        CHECK(
            api_picture_color_from_name(api_picture_color_name((enum api_picture_color)c), &back) &&
                back == (enum api_picture_color)c,
            "color %d does not round-trip", c);
    }
    enum api_picture_kind k;
    CHECK(!api_picture_kind_from_name("UV", &k) && !api_picture_kind_from_name("", &k),
          "names are exact");
    double v[3];
    CHECK(api_picture_view_parse("1,-2.5,3e1", v) && v[0] == 1 && v[1] == -2.5 && v[2] == 30,
          "view 1,-2.5,3e1");
    const char *bad[] = {"", "1,2", "1,2,3,4", "0,0,0", "1,,2", "a,b,c", "1,2,inf", "1,2,3 "};
    for (int i = 0; i < 8; i++)
        CHECK(!api_picture_view_parse(bad[i], v), "view \"%s\" accepted", bad[i]);
    CHECK(strcmp(api_picture_format_mime(API_PICTURE_PNG), "image/png") == 0 &&
              strcmp(api_picture_format_mime(API_PICTURE_SVG), "image/svg+xml") == 0,
          "media types");
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"svg: well-formed, one path per face of a small mesh, every kind",
         test_svg_one_path_per_face},
        {"svg: faces under 2 px go to one raster image; paths = faces over 2 px",
         test_svg_decimates_small_faces},
        {"png: decodes, longer side = the asked size, every kind", test_png_size},
        {"uv: red at every flipped face of an anisotropic run, nowhere else",
         test_flipped_faces_red},
        {"uv: the colour bar's range is the data's; an isometry has stretch = area ratio = 1",
         test_colorbar_range},
        {"texture: a flat square with the identity map shows 8 equal squares a row",
         test_flat_checkerboard},
        {"default view: a plane along its normal; maximal projected area", test_default_view},
        {"bad input: errors with a code and a detail, never a crash", test_bad_input},
        {"names, views and media types", test_names},
    };
    int rc = test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
    /* cairo's and fontconfig's process-wide font caches, so that the
     * sanitizer's leak check sees only what the pictures allocate */
    cairo_debug_reset_static_data();
    FcFini();
    return rc;
}

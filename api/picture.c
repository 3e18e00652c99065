/*
 * picture.c -- the pictures' entry point: names, options, the checks on the
 * input, and the dispatch to a kind and then to an emitter (see picture.h).
 *
 * Every input the picture draws is checked here once (the kinds assume it):
 * a mesh with faces, ids in range, finite coordinates and UVs, and what the
 * kind needs (a grid of at least 2 x 2, a finite direction per face).
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/picture_internal.h"

const char *const api_picture_kind_names[API_PICTURE_KIND_COUNT + 1] = {"uv", "grid", "texture",
                                                                        "field", NULL};
const char *const api_picture_color_names[API_PICTURE_COLOR_COUNT + 1] = {"auto", "beta", "stretch",
                                                                          "area", "none", NULL};
#define kind_names  api_picture_kind_names
#define color_names api_picture_color_names
static const char *const mimes[API_PICTURE_FORMAT_COUNT] = {"image/svg+xml", "image/png"};

void api_picture_options_init(struct api_picture_options *o)
{
    memset(o, 0, sizeof *o);
    o->kind = API_PICTURE_UV;
    o->format = API_PICTURE_SVG;
    o->size = API_PICTURE_SIZE_DEFAULT;
    o->color = API_PICTURE_COLOR_AUTO;
}

void api_picture_input_from_result(struct api_picture_input *in, const struct ap_mesh *m,
                                   const struct ap_result *res, const double *directions)
{
    memset(in, 0, sizeof *in);
    in->mesh = m;
    in->uv = res->uv;
    in->beta_eff = res->beta_eff;
    in->grid = res->grid.rows > 0 ? &res->grid : NULL;
    in->directions = directions;
    in->ear_faces = res->validity.ear_faces;
    in->n_ears = res->validity.ears;
    in->corners = res->corners;
    in->scheme = res->scheme;
    in->beta = res->beta;
}

const char *api_picture_kind_name(enum api_picture_kind k)
{
    return (unsigned)k < API_PICTURE_KIND_COUNT ? kind_names[k] : "?";
}

bool api_picture_kind_from_name(const char *name, enum api_picture_kind *out)
{
    for (int k = 0; name && k < API_PICTURE_KIND_COUNT; k++)
        if (strcmp(name, kind_names[k]) == 0) {
            *out = (enum api_picture_kind)k;
            return true;
        }
    return false;
}

const char *api_picture_color_name(enum api_picture_color c)
{
    return (unsigned)c < API_PICTURE_COLOR_COUNT ? color_names[c] : "?";
}

bool api_picture_color_from_name(const char *name, enum api_picture_color *out)
{
    for (int c = 0; name && c < API_PICTURE_COLOR_COUNT; c++)
        if (strcmp(name, color_names[c]) == 0) {
            *out = (enum api_picture_color)c;
            return true;
        }
    return false;
}

const char *api_picture_format_mime(enum api_picture_format f)
{
    return (unsigned)f < API_PICTURE_FORMAT_COUNT ? mimes[f] : "application/octet-stream";
}

bool api_picture_view_parse(const char *text, double v[3])
{
    const char *s = text;
    double w[3];
    for (int k = 0; k < 3; k++) {
        char *end;
        w[k] = strtod(s, &end);
        if (end == s || !isfinite(w[k]))
            return false;
        s = end;
        if (k < 2 && *s++ != ',')
            return false;
    }
    if (*s != '\0' || (w[0] == 0 && w[1] == 0 && w[2] == 0))
        return false;
    memcpy(v, w, sizeof w);
    return true;
}

bool pic_fail_nomem(struct api_error *err, const char *what)
{
    struct ap_error e;
    ap_error_set(&e, AP_ENOMEM, -1, "out of memory drawing %s", what);
    return api_fail_core(err, &e);
}

static bool fail_core(struct api_error *err, enum ap_status st, long element, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static bool fail_core(struct api_error *err, enum ap_status st, long element, const char *fmt, ...)
{
    struct ap_error e;
    va_list ap;
    va_start(ap, fmt);
    e.status = st;
    e.element = element;
    vsnprintf(e.detail, sizeof e.detail, fmt, ap);
    va_end(ap);
    return api_fail_core(err, &e);
}

static bool check_mesh(const struct api_picture_input *in, struct api_error *err)
{
    const struct ap_mesh *m = in->mesh;
    if (!m || m->nv <= 0 || m->nf <= 0 || !m->xyz || !m->tri || !in->uv)
        return fail_core(err, AP_EEMPTY, -1,
                         "the picture has no mesh or no UVs to draw (%ld faces)",
                         m ? (long)m->nf : 0L);
    for (long s = 0; s < 3L * m->nf; s++)
        if (m->tri[s] < 0 || m->tri[s] >= m->nv)
            return fail_core(err, AP_EINDEX, s / 3, "face %ld refers to a vertex out of range",
                             s / 3);
    for (long v = 0; v < m->nv; v++)
        if (!isfinite(m->xyz[3 * v] + m->xyz[3 * v + 1] + m->xyz[3 * v + 2]) ||
            !isfinite(in->uv[2 * v] + in->uv[2 * v + 1]))
            return fail_core(err, AP_ENONFINITE, v,
                             "vertex %ld has a non-finite position or UV: nothing to draw it at",
                             v);
    if (in->n_ears < 0 || (in->n_ears > 0 && !in->ear_faces))
        return fail_core(err, AP_EEMPTY, -1, "the picture's ear list is missing (%ld ears)",
                         (long)in->n_ears);
    return true;
}

static bool check_needs(const struct api_picture_input *in, const struct api_picture_options *o,
                        struct api_error *err)
{
    if (o->kind == API_PICTURE_GRID &&
        (!in->grid || in->grid->rows < 2 || in->grid->cols < 2 || !in->grid->points))
        return api_fail(err, API_CODE_BAD_PARAMETER,
                        "picture=grid needs a remeshed grid of at least 2x2 (grid=RxC)");
    if (o->kind == API_PICTURE_FIELD) {
        if (!in->directions)
            return api_fail(err, API_CODE_BAD_PARAMETER,
                            "picture=field needs a direction field (directions)");
        for (long f = 0; f < in->mesh->nf; f++) {
            const double *h = in->directions + 3 * f;
            if (!isfinite(h[0] + h[1] + h[2]))
                return fail_core(err, AP_EDIRECTIONS, f, "face %ld's direction is not finite", f);
        }
    }
    if (o->color == API_PICTURE_COLOR_BETA &&
        (!in->beta_eff || !ap_scheme_is_anisotropic(in->scheme) || !(in->beta > 0)))
        return api_fail(err, API_CODE_BAD_PARAMETER,
                        "color=beta needs an anisotropic scheme (clamped, anisotropic, "
                        "conservative) with beta > 0; this result is %s with beta %g",
                        ap_scheme_name(in->scheme), in->beta);
    return true;
}

static bool check_options(const struct api_picture_options *o, struct api_error *err)
{
    if ((unsigned)o->kind >= API_PICTURE_KIND_COUNT)
        return api_fail(err, API_CODE_BAD_PARAMETER, "picture: unknown kind %d", (int)o->kind);
    if ((unsigned)o->format >= API_PICTURE_FORMAT_COUNT)
        return api_fail(err, API_CODE_BAD_PARAMETER, "picture: unknown format %d", (int)o->format);
    if ((unsigned)o->color >= API_PICTURE_COLOR_COUNT)
        return api_fail(err, API_CODE_BAD_PARAMETER, "picture: unknown color %d", (int)o->color);
    if (o->size < API_PICTURE_SIZE_MIN || o->size > API_PICTURE_SIZE_MAX)
        return api_fail(err, API_CODE_BAD_PARAMETER, "size=%d is out of range (expected %d to %d)",
                        o->size, API_PICTURE_SIZE_MIN, API_PICTURE_SIZE_MAX);
    if (o->has_view && (!isfinite(o->view[0] + o->view[1] + o->view[2]) ||
                        (o->view[0] == 0 && o->view[1] == 0 && o->view[2] == 0)))
        return api_fail(err, API_CODE_BAD_PARAMETER,
                        "view must be three finite numbers x,y,z, not all zero");
    return true;
}

static enum api_picture_color resolve_color(const struct api_picture_input *in,
                                            const struct api_picture_options *o)
{
    if (o->color != API_PICTURE_COLOR_AUTO)
        return o->color;
    if (o->kind != API_PICTURE_UV)
        return API_PICTURE_COLOR_NONE;
    /* only clamped has beta_eff < beta anywhere: elsewhere the ratio is 1 */
    if (in->beta_eff && in->scheme == AP_SCHEME_CLAMPED && in->beta > 0)
        return API_PICTURE_COLOR_BETA;
    return API_PICTURE_COLOR_STRETCH;
}

bool api_picture_render(const struct api_picture_input *in, const struct api_picture_options *opt,
                        struct api_buf *out, struct api_picture_report *rep, struct api_error *err)
{
    static bool (*const draw[API_PICTURE_KIND_COUNT])(struct pic_job *, struct api_error *) = {
        pic_draw_uv, pic_draw_grid, pic_draw_texture, pic_draw_field};
    struct api_picture_report local;
    if (!rep)
        rep = &local;
    memset(rep, 0, sizeof *rep);
    rep->color_lo = rep->color_hi = NAN;
    if (!in || !opt)
        return fail_core(err, AP_EEMPTY, -1, "no picture input or options");
    if (!check_options(opt, err) || !check_mesh(in, err) || !check_needs(in, opt, err))
        return false;
    rep->color = resolve_color(in, opt);
    struct pic_scene scene;
    pic_scene_init(&scene, 0, 0);
    struct pic_job job = {in, opt, rep, &scene};
    bool ok = draw[opt->kind](&job, err);
    if (ok)
        ok = opt->format == API_PICTURE_PNG ? pic_emit_png(&scene, out, err)
                                            : pic_emit_svg(&scene, out, err);
    pic_scene_free(&scene);
    return ok;
}

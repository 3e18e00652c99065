/*
 * output.c -- the output formats (see output.h) and content negotiation.
 *
 * Negotiation, for a daemon that answers one representation per request:
 * - ?output=W picks the rows whose `what` is W; the first whose media type
 *   the Accept header admits wins.
 * - Without ?output=, an Accept header that names a row's media type
 *   exactly (model/obj) asks for that row (the first row of that type);
 *   otherwise the document, if Accept admits application/json.
 * A media range admits a type when it is equal, "*\/\*", or "type/\*";
 * application/problem+json admits the document too (a client that asks for
 * errors only still gets an answer). Quality values are not weighed.
 */
#include "api/output.h"

#include <string.h>

#include "api/body_type.h"
#include "api/mesh_io.h"
#include "api/picture.h"
#include "api/result_json.h"

static bool render_document(const struct api_request *r, const struct api_solution *s,
                            struct api_buf *out, struct api_error *err)
{
    (void)err;
    struct api_document d = {
        .res = &s->res,
        .approx = s->has_approx ? &s->approx : NULL,
        .approx_ms = s->approx_ms,
        .per_vertex = api_request_value(r, API_P_PER_VERTEX)->flag,
        .field = &s->field,
        .field_vectors = api_request_value(r, API_P_OUTPUT_FIELD)->flag,
        .sweep = &s->sweep,
    };
    api_result_json(&d, out);
    return true;
}

static bool render_mesh_obj(const struct api_request *r, const struct api_solution *s,
                            struct api_buf *out, struct api_error *err)
{
    (void)r, (void)err;
    api_obj_write_uv(&s->mesh, s->res.uv, out);
    return true;
}

static bool render_mesh_ply(const struct api_request *r, const struct api_solution *s,
                            struct api_buf *out, struct api_error *err)
{
    (void)r, (void)err;
    api_ply_write_uv(&s->mesh, s->res.uv, API_PLY_BINARY_LE, out);
    return true;
}

static bool render_grid_obj(const struct api_request *r, const struct api_solution *s,
                            struct api_buf *out, struct api_error *err)
{
    (void)r, (void)err;
    api_obj_write_grid(&s->res.grid, out);
    return true;
}

static bool needs_grid(const struct api_request *r, struct api_error *err)
{
    if (!api_request_value(r, API_P_GRID)->set)
        return api_fail(err, API_CODE_BAD_PARAMETER,
                        "this answer needs the grid parameter (grid=RxC, --grid RxC)");
    return true;
}

static bool needs_field(const struct api_request *r, struct api_error *err)
{
    if (!api_request_value(r, API_P_DIRECTIONS)->set && !r->directions &&
        !api_request_value(r, API_P_FIELD)->set)
        return api_fail(err, API_CODE_BAD_PARAMETER,
                        "this answer needs a direction field (directions or field)");
    return true;
}

/* The field used, one "x y z" line per face (a directions file). */
static bool render_field_text(const struct api_request *r, const struct api_solution *s,
                              struct api_buf *out, struct api_error *err)
{
    (void)r, (void)err;
    for (int f = 0; f < s->mesh.nf && s->field.h; f++) {
        const double *v = s->field.h + 3 * (size_t)f;
        for (int k = 0; k < 3; k++) {
            api_buf_number(out, v[k]);
            api_buf_append(out, k < 2 ? " " : "\n", 1);
        }
    }
    return true;
}

/* picture=grid draws the grid, picture=field the field. */
static bool picture_check(const struct api_request *r, struct api_error *err)
{
    int kind = api_request_value(r, API_P_PICTURE)->index;
    if (kind == API_PICTURE_GRID && !api_request_value(r, API_P_GRID)->set)
        return api_fail(err, API_CODE_BAD_PARAMETER,
                        "picture=grid needs the grid parameter (grid=RxC, --grid RxC)");
    if (kind == API_PICTURE_FIELD && !api_request_value(r, API_P_DIRECTIONS)->set && !r->directions)
        return api_fail(err, API_CODE_BAD_PARAMETER,
                        "picture=field needs a direction field (directions)");
    return true;
}

static bool render_picture(const struct api_request *r, const struct api_solution *s,
                           enum api_picture_format format, struct api_buf *out,
                           struct api_error *err)
{
    struct api_picture_input in;
    struct api_picture_options po;
    const struct api_value *view = api_request_value(r, API_P_PICTURE_VIEW);
    api_picture_input_from_result(&in, &s->mesh, &s->res, s->field.h);
    api_picture_options_init(&po);
    po.kind = (enum api_picture_kind)api_request_value(r, API_P_PICTURE)->index;
    po.format = format;
    po.size = (int)api_request_value(r, API_P_PICTURE_SIZE)->num;
    po.color = (enum api_picture_color)api_request_value(r, API_P_PICTURE_COLOR)->index;
    po.has_view = view->set;
    memcpy(po.view, view->vec, sizeof po.view);
    return api_picture_render(&in, &po, out, NULL, err);
}

static bool render_svg(const struct api_request *r, const struct api_solution *s,
                       struct api_buf *out, struct api_error *err)
{
    return render_picture(r, s, API_PICTURE_SVG, out, err);
}

static bool render_png(const struct api_request *r, const struct api_solution *s,
                       struct api_buf *out, struct api_error *err)
{
    return render_picture(r, s, API_PICTURE_PNG, out, err);
}

const struct api_output_format api_output_formats[] = {
    {"json", "application/json", API_P_OUT_JSON, NULL, render_document},
    {"mesh", "model/obj", API_P_OUT_OBJ, NULL, render_mesh_obj},
    {"mesh", "model/x-ply", API_P_OUT_PLY, NULL, render_mesh_ply},
    {"grid", "model/obj", API_P_OUT_GRID_OBJ, needs_grid, render_grid_obj},
    {"field", "text/plain", API_P_OUT_FIELD, needs_field, render_field_text},
    {"picture", "image/svg+xml", API_P_OUT_SVG, picture_check, render_svg},
    {"picture", "image/png", API_P_OUT_PNG, picture_check, render_png},
};
const int api_output_format_count = (int)(sizeof api_output_formats / sizeof api_output_formats[0]);

const char *const api_output_names[] = {"json", "obj", "mesh", "grid", "field", "picture", NULL};
static const char *const output_what[] = {"json", "mesh", "mesh", "grid", "field", "picture"};

/* The media type of an Accept element (lower-cased, without parameters);
 * returns the next element, or NULL after the last. */
static const char *media_range(const char *p, char *out, size_t n)
{
    api_media_type(p, out, n);
    p = strchr(p, ',');
    return p ? p + 1 : NULL;
}

static bool range_admits(const char *range, const char *type)
{
    size_t slash = strcspn(type, "/");
    if (!strcmp(range, type) || !strcmp(range, "*/*"))
        return true;
    if (!strcmp(type, "application/json") && !strcmp(range, "application/problem+json"))
        return true;
    return strlen(range) == slash + 2 && !strncmp(range, type, slash + 1) &&
           range[slash + 1] == '*';
}

/* Whether accept admits type (exact: only an equal range counts). */
static bool accepts(const char *accept, const char *type, bool exact)
{
    if (!accept || !*accept)
        return !exact;
    for (const char *p = accept; p && *p;) {
        char range[96];
        p = media_range(p, range, sizeof range);
        if (exact ? !strcmp(range, type) : range_admits(range, type))
            return true;
    }
    return false;
}

const char *const api_format_names[] = {"json", "obj", "ply", "svg", "png", "text", NULL};
static const char *const format_media[] = {"application/json", "model/obj", "model/x-ply",
                                           "image/svg+xml",    "image/png", "text/plain"};

int api_output_negotiate(int output, int format, const char *accept, struct api_error *err)
{
    const char *what = output >= 0 ? output_what[output] : NULL;
    if (format >= 0) /* ?format= names the media type, in place of Accept */
        accept = format_media[format];
    for (int f = 1; !what && f < api_output_format_count; f++)
        if (accepts(accept, api_output_formats[f].media_type, true))
            return f;
    if (!what)
        what = api_output_formats[API_FORMAT_DOCUMENT].what;
    for (int f = 0; f < api_output_format_count; f++)
        if (!strcmp(api_output_formats[f].what, what) &&
            accepts(accept, api_output_formats[f].media_type, false))
            return f;
    api_fail(err, API_CODE_NOT_ACCEPTABLE, "%s '%s' admits no representation of output=%s",
             format >= 0 ? "format" : "Accept",
             format >= 0 ? api_format_names[format]
             : accept    ? accept
                         : "",
             what);
    return -1;
}

bool api_output_check(int format, const struct api_request *r, struct api_error *err)
{
    const struct api_output_format *f = &api_output_formats[format];
    return !f->check || f->check(r, err);
}

bool api_render(int format, const struct api_request *r, const struct api_solution *s,
                struct api_buf *out, struct api_error *err)
{
    if (!api_output_formats[format].render(r, s, out, err))
        return false;
    if (out->failed)
        return api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory writing the %s answer",
                        api_output_formats[format].what);
    return true;
}

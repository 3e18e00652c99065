/*
 * request.c -- one parameterization request, however it arrived; see
 * request.h. The values of the parameter rows are parsed by api/params.c;
 * this file adds the data parameters (the mesh, the directions), the JSON
 * document's members, the limits and the assembly of the core's options.
 */
#include "api/request.h"
#include "api/directions_sparse.h"
#include "api/json.h"
#include "api/json_cut.h"

#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>

void api_request_init(struct api_request *r)
{
    memset(r, 0, sizeof *r);
    api_values_init(r->value);
    ap_options_init(&r->opts);
}

void api_request_free(struct api_request *r)
{
    if (!r)
        return;
    api_mesh_free(&r->mesh);
    free(r->directions);
    free(r->given);
    api_values_free(r->value);
    api_request_init(r);
}

/* Forgets the directions: a later part or member replaces earlier ones. */
static void drop_directions(struct api_request *r)
{
    free(r->directions);
    r->directions = NULL;
    free(r->given);
    r->given = NULL;
    r->directions_count = 0;
    struct api_value *v = &r->value[API_P_DIRECTIONS];
    free(v->text);
    v->text = NULL;
    v->len = 0;
    v->set = false;
}

bool api_request_set_param(struct api_request *r, const char *name, const char *value,
                           unsigned where, struct api_error *err)
{
    if (!name)
        return api_fail(err, API_CODE_BAD_PARAMETER, "a parameter has no name");
    int id = api_param_find(name, strlen(name), where);
    if (id < 0)
        return api_param_unknown(name, where, err);
    if (id == API_P_DIRECTIONS)
        drop_directions(r);
    return api_param_parse_text(id, value, &r->value[id], err);
}

bool api_request_read_mesh(struct api_request *r, const char *text, size_t len, bool obj_only,
                           struct api_error *err)
{
    struct api_mesh m = {0, 0, NULL, NULL};
    bool ok;
    if (obj_only)
        ok = api_mesh_read_obj(text, len, &m, err);
    else if (api_mesh_sniff(text, len) == API_FORMAT_JSON)
        ok = api_mesh_read_json_max(text, len, r->max_vertices, &m, err);
    else
        ok = api_mesh_read_any(text, len, &m, err);
    if (!ok)
        return false;
    api_mesh_free(&r->mesh);
    r->mesh = m;
    r->have_mesh = true;
    return true;
}

/* ------------------------------------------------------------ JSON */

/* The data members: the mesh (an object, or OBJ text) and the directions
 * (parsed now when the mesh is known, else kept as text for finish). */
static bool json_mesh(struct api_request *r, const cJSON *jm, const cJSON *jo,
                      struct api_json_cut *cut, struct api_error *err)
{
    if (jm && jo)
        return api_fail(err, API_CODE_BAD_PARAMETER, "give either mesh or obj, not both");
    if (jo) {
        if (!cJSON_IsString(jo))
            return api_fail(err, API_CODE_BAD_PARAMETER, "obj: expected a string of OBJ text");
        return api_request_read_mesh(r, jo->valuestring, strlen(jo->valuestring), true, err);
    }
    struct api_mesh m = {0, 0, NULL, NULL};
    if (!api_mesh_from_cut(jm, "mesh", cut, API_CUT_MESH, &m, err))
        return false;
    api_mesh_free(&r->mesh);
    r->mesh = m;
    r->have_mesh = true;
    return true;
}

/* The dense array api_json_cut read (jd is its [] then). */
static bool cut_directions(struct api_request *r, struct api_json_cut *cut, struct api_error *err)
{
    long n = (long)cut->ndirs;
    if (r->have_mesh && n != r->mesh.nf)
        return api_fail(err, API_CODE_DIRECTIONS_COUNT,
                        "directions has %ld entries, the mesh has %d faces (one per face, null "
                        "for none)",
                        n, r->mesh.nf);
    r->directions = cut->dirs;
    r->given = cut->given;
    cut->dirs = NULL;
    cut->given = NULL;
    r->directions_count = r->have_mesh ? 0 : n;
    return true;
}

static bool json_directions(struct api_request *r, const cJSON *jd, struct api_json_cut *cut,
                            struct api_error *err)
{
    drop_directions(r);
    if (cJSON_IsNull(jd))
        return true;
    if (cut->cut[API_CUT_ROOT] & API_CUT_DIRECTIONS)
        return cut_directions(r, cut, err);
    if (r->have_mesh)
        return api_directions_sparse_from_cjson(jd, "directions", r->mesh.nf, &r->directions,
                                                &r->given, err);
    /* No mesh yet (a multipart "params" part): keep the text for finish. */
    if (!cJSON_IsArray(jd))
        return api_fail(err, API_CODE_MALFORMED_DIRECTIONS,
                        "directions: expected an array of [x, y, z] vectors");
    struct api_value *v = &r->value[API_P_DIRECTIONS];
    v->text = cJSON_PrintUnformatted(jd);
    if (!v->text)
        return api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory keeping the directions");
    v->len = strlen(v->text);
    v->set = true;
    return true;
}

/* Every member of the document: typed rows first, data members after, so
 * the directions meet the mesh whatever the members' order. */
static bool json_members(struct api_request *r, const cJSON *root, struct api_json_cut *cut,
                         struct api_error *err)
{
    const cJSON *jm = NULL, *jo = NULL, *jd = NULL;
    bool seen[API_P_COUNT] = {false};
    for (const cJSON *j = root->child; j; j = j->next) {
        int id = api_param_find(j->string, strlen(j->string), API_IN_JSON);
        if (id < 0)
            return api_param_unknown(j->string, API_IN_JSON, err);
        if (seen[id]) /* RFC 8259 leaves duplicates to the reader: refuse, do not guess */
            return api_fail(err, API_CODE_MALFORMED_JSON, "member \"%s\" appears twice",
                            api_params[id].name);
        seen[id] = true;
        if (id == API_P_MESH)
            jm = j;
        else if (id == API_P_OBJ)
            jo = j;
        else if (id == API_P_DIRECTIONS)
            jd = j;
        else if (!api_param_parse_json(id, j, &r->value[id], err))
            return false;
    }
    if ((jm || jo) && !json_mesh(r, jm, jo, cut, err))
        return false;
    return !jd || json_directions(r, jd, cut, err);
}

bool api_request_from_json(struct api_request *r, const char *body, size_t len,
                           struct api_error *err)
{
    struct api_json_cut cut;
    if (!api_json_cut(body, len, r->max_vertices, &cut, err))
        return false;
    cJSON *root = api_json_parse(cut.rest, cut.rest_len, &cut, API_CODE_MALFORMED_JSON,
                                 "the request body", err);
    bool ok = false;
    if (!root)
        ok = false;
    else if (!cJSON_IsObject(root))
        api_fail(err, API_CODE_MALFORMED_JSON, "the request body must be a JSON object");
    else
        ok = json_members(r, root, &cut, err);
    cJSON_Delete(root);
    api_json_cut_free(&cut);
    return ok;
}

/* ------------------------------------------------------------ finish */

static bool check_limits(const struct api_request *r, const struct api_limits *lim,
                         struct api_error *err)
{
    const struct api_value *g = &r->value[API_P_GRID];
    if (lim->max_vertices > 0 && r->mesh.nv > lim->max_vertices)
        return api_fail(err, API_CODE_TOO_MANY_VERTICES,
                        "the mesh has %d vertices, the limit is %ld", r->mesh.nv,
                        lim->max_vertices);
    if (lim->max_vertices > 0 && r->mesh.nf > 2 * lim->max_vertices)
        return api_fail(err, API_CODE_TOO_MANY_VERTICES,
                        "the mesh has %d triangles; a disk of at most %ld vertices (the limit) "
                        "has fewer than %ld",
                        r->mesh.nf, lim->max_vertices, 2 * lim->max_vertices);
    if (g->set && ((lim->max_grid_rows > 0 && g->ids[0] > lim->max_grid_rows) ||
                   (lim->max_grid_cols > 0 && g->ids[1] > lim->max_grid_cols)))
        return api_fail(err, API_CODE_GRID_TOO_LARGE, "grid %dx%d is over the limit %dx%d",
                        g->ids[0], g->ids[1], lim->max_grid_rows, lim->max_grid_cols);
    return true;
}

/* Faces without a direction are constraints left out: only smoothing
 * fills them. All given: the flags are dropped. */
static bool sparse_allowed(struct api_request *r, struct api_error *err)
{
    int missing = -1;
    for (int f = 0; f < r->mesh.nf && missing < 0; f++)
        if (!r->given[f])
            missing = f;
    if (missing < 0) {
        free(r->given);
        r->given = NULL;
        return true;
    }
    if (r->value[API_P_SMOOTH].flag || r->value[API_P_SMOOTH_WEIGHT].set)
        return true;
    return api_fail(err, API_CODE_MALFORMED_DIRECTIONS,
                    "directions: face %d has none ('-' or null); a sparse field needs smooth",
                    missing);
}

/* The core's options from the parameter values. */
static void build_options(struct api_request *r)
{
    const struct api_value *v = r->value;
    ap_options_init(&r->opts);
    r->opts.scheme = (enum ap_scheme)v[API_P_SCHEME].index;
    r->opts.beta = v[API_P_BETA].num;
    r->opts.clamp_factor = v[API_P_CLAMP_FACTOR].num;
    r->opts.directions = r->directions;
    r->opts.has_corners = v[API_P_CORNERS].set;
    memcpy(r->opts.corners, v[API_P_CORNERS].ids, sizeof r->opts.corners);
    if (v[API_P_GRID].set) {
        r->opts.grid_rows = v[API_P_GRID].ids[0];
        r->opts.grid_cols = v[API_P_GRID].ids[1];
    }
}

bool api_request_finish(struct api_request *r, const struct api_limits *lim, struct api_error *err)
{
    struct api_value *d = &r->value[API_P_DIRECTIONS];
    struct ap_error core;
    if (!r->have_mesh)
        return api_fail(err, API_CODE_MISSING_MESH,
                        "the request has no mesh (send mesh or obj, or a mesh part)");
    if (lim && !check_limits(r, lim, err))
        return false;
    if (r->value[API_P_FIELD].set && (d->set || r->directions))
        return api_fail(err, API_CODE_BAD_PARAMETER,
                        "give either directions or field (a generator), not both");
    if (r->directions_count && r->directions_count != r->mesh.nf)
        return api_fail(err, API_CODE_DIRECTIONS_COUNT,
                        "directions has %ld entries, the mesh has %d faces (one per face, null "
                        "for none)",
                        r->directions_count, r->mesh.nf);
    if (d->text) {
        double *h = NULL;
        unsigned char *given = NULL;
        if (!api_directions_read_sparse(d->text, d->len, r->mesh.nf, &h, &given, err))
            return false;
        drop_directions(r);
        r->directions = h;
        r->given = given;
    }
    if (r->given && !sparse_allowed(r, err))
        return false;
    build_options(r);
    struct ap_mesh view = api_mesh_view(&r->mesh);
    if (ap_options_check(&view, &r->opts, &core) != AP_OK)
        return api_fail_core(err, &core);
    return true;
}

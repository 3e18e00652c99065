/*
 * request.c -- one parameterization request, however it arrived (CLI flags,
 * a JSON body, the query string, multipart fields), validated once here so
 * the CLI and the daemon accept and refuse exactly the same things.
 *
 * Parameters (names as the CLI's; [G] = Guskov's paper):
 *   scheme        one of ap_scheme_name()
 *   beta          β >= 0, finite                 [G §3.1]
 *   clamp_factor  κ in (0, 1]                    [G §3.2], PAPER-NOTES
 *   corners       four non-negative vertex ids "a,b,c,d" (the core checks
 *                 that they are boundary vertices in loop order)
 *   grid          "RxC", R, C >= 2
 *   per_vertex    boolean
 */
#include "api/request.h"

#include <cjson/cJSON.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void api_request_init(struct api_request *r)
{
    memset(r, 0, sizeof *r);
    ap_options_init(&r->opts);
}

void api_request_free(struct api_request *r)
{
    if (!r)
        return;
    api_mesh_free(&r->mesh);
    free(r->directions);
    free(r->directions_text);
    api_request_init(r);
}

/* A whole-string double; false on trailing bytes (an overflow to inf is the
 * caller's range check). */
static bool parse_double(const char *s, double *out)
{
    char *end;
    if (!s || !*s)
        return false;
    double x = strtod(s, &end);
    if (end == s || *end != '\0')
        return false;
    *out = x;
    return true;
}

/* A non-negative decimal int, the whole of [s, s+n). */
static bool parse_uint(const char *s, size_t n, int *out)
{
    long v = 0;
    if (n == 0)
        return false;
    for (size_t i = 0; i < n; i++) {
        if (s[i] < '0' || s[i] > '9')
            return false;
        v = v * 10 + (s[i] - '0');
        if (v > INT_MAX)
            return false;
    }
    *out = (int)v;
    return true;
}

static bool set_beta(struct api_request *r, double b, struct api_error *err)
{
    if (!isfinite(b) || b < 0)
        return api_fail(err, API_CODE_BAD_PARAMETER, "beta must be a finite number >= 0");
    r->opts.beta = b;
    return true;
}

static bool set_clamp(struct api_request *r, double k, struct api_error *err)
{
    if (!(k > 0 && k <= 1))
        return api_fail(err, API_CODE_BAD_PARAMETER, "clamp_factor must be a number in (0, 1]");
    r->opts.clamp_factor = k;
    return true;
}

static bool set_scheme(struct api_request *r, const char *name, struct api_error *err)
{
    enum ap_scheme s;
    if (!ap_scheme_from_name(name, &s))
        return api_fail(err, API_CODE_BAD_PARAMETER,
                        "scheme must be one of clamped, anisotropic, conservative, floater, "
                        "floater1997, uniform");
    r->opts.scheme = s;
    return true;
}

static bool set_grid(struct api_request *r, long rows, long cols, struct api_error *err)
{
    if (rows < 2 || cols < 2 || rows > INT_MAX || cols > INT_MAX)
        return api_fail(err, API_CODE_BAD_PARAMETER,
                        "grid must be RxC with R >= 2 and C >= 2 (rows x columns)");
    r->opts.grid_rows = (int)rows;
    r->opts.grid_cols = (int)cols;
    return true;
}

bool api_request_set_param(struct api_request *r, const char *name, const char *value,
                           struct api_error *err)
{
    double x;
    if (!name)
        return api_fail(err, API_CODE_BAD_PARAMETER, "a parameter has no name");
    if (!value)
        value = "";
    if (strcmp(name, "scheme") == 0)
        return set_scheme(r, value, err);
    if (strcmp(name, "beta") == 0) {
        if (!parse_double(value, &x))
            return api_fail(err, API_CODE_BAD_PARAMETER, "beta must be a finite number >= 0");
        return set_beta(r, x, err);
    }
    if (strcmp(name, "clamp_factor") == 0 || strcmp(name, "clamp-factor") == 0) {
        if (!parse_double(value, &x))
            return api_fail(err, API_CODE_BAD_PARAMETER, "clamp_factor must be a number in (0, 1]");
        return set_clamp(r, x, err);
    }
    if (strcmp(name, "corners") == 0) {
        int c[4];
        const char *p = value;
        for (int k = 0; k < 4; k++) {
            const char *q = p;
            while (*q && *q != ',')
                q++;
            if (!parse_uint(p, (size_t)(q - p), &c[k]) || (k < 3 ? *q != ',' : *q != '\0'))
                return api_fail(err, API_CODE_BAD_PARAMETER,
                                "corners must be four non-negative vertex ids \"a,b,c,d\"");
            p = *q ? q + 1 : q;
        }
        memcpy(r->opts.corners, c, sizeof c);
        r->opts.has_corners = true;
        return true;
    }
    if (strcmp(name, "grid") == 0) {
        const char *xpos = strpbrk(value, "xX");
        int rows, cols;
        if (!xpos || !parse_uint(value, (size_t)(xpos - value), &rows) ||
            !parse_uint(xpos + 1, strlen(xpos + 1), &cols))
            return api_fail(err, API_CODE_BAD_PARAMETER,
                            "grid must be RxC with R >= 2 and C >= 2 (rows x columns)");
        return set_grid(r, rows, cols, err);
    }
    if (strcmp(name, "per_vertex") == 0 || strcmp(name, "per-vertex") == 0) {
        if (strcmp(value, "1") == 0 || strcmp(value, "true") == 0 || strcmp(value, "") == 0)
            r->per_vertex = true;
        else if (strcmp(value, "0") == 0 || strcmp(value, "false") == 0)
            r->per_vertex = false;
        else
            return api_fail(err, API_CODE_BAD_PARAMETER, "per_vertex must be 1, true, 0 or false");
        return true;
    }
    /* The name comes from the client: echo printable ASCII only, so the
     * detail stays one line of valid UTF-8 in every error document. */
    char shown[65];
    size_t n = 0;
    for (; name[n] && n < sizeof shown - 1; n++)
        shown[n] = name[n] >= 0x20 && name[n] < 0x7f ? name[n] : '?';
    shown[n] = '\0';
    return api_fail(err, API_CODE_BAD_PARAMETER,
                    "unknown parameter \"%s\" (expected scheme, beta, clamp_factor, corners, "
                    "grid or per_vertex)",
                    shown);
}

/* JSON fields: each wrong type names the field and what was expected. */
static bool json_number(const cJSON *j, const char *field, double *out, struct api_error *err)
{
    if (!cJSON_IsNumber(j))
        return api_fail(err, API_CODE_BAD_PARAMETER, "%s must be a number", field);
    *out = j->valuedouble;
    return true;
}

static bool json_count(const cJSON *j, long *out)
{
    if (!cJSON_IsNumber(j) || j->valuedouble != floor(j->valuedouble) || j->valuedouble < 0 ||
        j->valuedouble > INT_MAX)
        return false;
    *out = (long)j->valuedouble;
    return true;
}

static bool json_params(struct api_request *r, const cJSON *root, struct api_error *err)
{
    const cJSON *j;
    double x = 0;
    if ((j = cJSON_GetObjectItemCaseSensitive(root, "scheme"))) {
        if (!cJSON_IsString(j))
            return api_fail(err, API_CODE_BAD_PARAMETER, "scheme must be a string");
        if (!set_scheme(r, j->valuestring, err))
            return false;
    }
    if ((j = cJSON_GetObjectItemCaseSensitive(root, "beta")))
        if (!json_number(j, "beta", &x, err) || !set_beta(r, x, err))
            return false;
    if ((j = cJSON_GetObjectItemCaseSensitive(root, "clamp_factor")))
        if (!json_number(j, "clamp_factor", &x, err) || !set_clamp(r, x, err))
            return false;
    if ((j = cJSON_GetObjectItemCaseSensitive(root, "corners"))) {
        long c[4];
        if (cJSON_IsString(j)) {
            if (!api_request_set_param(r, "corners", j->valuestring, err))
                return false;
            goto corners_done;
        }
        const cJSON *e = cJSON_IsArray(j) && cJSON_GetArraySize(j) == 4 ? j->child : NULL;
        for (int k = 0; k < 4; k++, e = e ? e->next : NULL)
            if (!e || !json_count(e, &c[k]))
                return api_fail(err, API_CODE_BAD_PARAMETER,
                                "corners must be an array of four non-negative vertex ids");
        for (int k = 0; k < 4; k++)
            r->opts.corners[k] = (int)c[k];
        r->opts.has_corners = true;
    }
corners_done:
    if ((j = cJSON_GetObjectItemCaseSensitive(root, "grid")) && !cJSON_IsNull(j)) {
        long rc[2];
        if (cJSON_IsString(j)) {
            if (!api_request_set_param(r, "grid", j->valuestring, err))
                return false;
        } else if (!cJSON_IsArray(j) || cJSON_GetArraySize(j) != 2 ||
                   !json_count(j->child, &rc[0]) || !json_count(j->child->next, &rc[1]))
            return api_fail(err, API_CODE_BAD_PARAMETER,
                            "grid must be an array [rows, cols] of integers >= 2");
        else if (!set_grid(r, rc[0], rc[1], err))
            return false;
    }
    if ((j = cJSON_GetObjectItemCaseSensitive(root, "per_vertex"))) {
        if (!cJSON_IsBool(j))
            return api_fail(err, API_CODE_BAD_PARAMETER, "per_vertex must be true or false");
        r->per_vertex = cJSON_IsTrue(j);
    }
    return true;
}

bool api_request_from_json(struct api_request *r, const char *body, size_t len,
                           struct api_error *err)
{
    const char *at = NULL; /* not cJSON_GetErrorPtr(): that is a global */
    cJSON *root = cJSON_ParseWithLengthOpts(body, len, &at, 0);
    bool ok = false;
    if (!root)
        return api_fail(err, API_CODE_MALFORMED_JSON,
                        "the request body is not valid JSON (near byte %ld)",
                        at && at >= body ? (long)(at - body) : -1L);
    if (!cJSON_IsObject(root)) {
        api_fail(err, API_CODE_MALFORMED_JSON, "the request body must be a JSON object");
        goto cleanup_root;
    }
    if (!json_params(r, root, err))
        goto cleanup_root;
    const cJSON *jm = cJSON_GetObjectItemCaseSensitive(root, "mesh");
    const cJSON *jo = cJSON_GetObjectItemCaseSensitive(root, "obj");
    if (jm && jo) {
        api_fail(err, API_CODE_BAD_PARAMETER, "give either mesh or obj, not both");
        goto cleanup_root;
    }
    if (jm || jo) {
        struct api_mesh m = {0, 0, NULL, NULL};
        if (jo && !cJSON_IsString(jo)) {
            api_fail(err, API_CODE_BAD_PARAMETER, "obj must be a string holding OBJ text");
            goto cleanup_root;
        }
        if (jo ? !api_mesh_read_obj(jo->valuestring, strlen(jo->valuestring), &m, err)
               : !api_mesh_from_cjson(jm, "mesh", &m, err))
            goto cleanup_root;
        api_mesh_free(&r->mesh);
        r->mesh = m;
        r->have_mesh = true;
    }
    const cJSON *jd = cJSON_GetObjectItemCaseSensitive(root, "directions");
    if (jd && !cJSON_IsNull(jd)) {
        free(r->directions);
        r->directions = NULL;
        free(r->directions_text);
        r->directions_text = NULL;
        if (r->have_mesh) {
            if (!api_directions_from_cjson(jd, "directions", r->mesh.nf, &r->directions, err))
                goto cleanup_root;
        } else {
            /* No mesh yet (a multipart "params" part): keep the text for finish. */
            if (!cJSON_IsArray(jd)) {
                api_fail(err, API_CODE_MALFORMED_DIRECTIONS,
                         "directions is not an array of [x, y, z] vectors");
                goto cleanup_root;
            }
            r->directions_text = cJSON_PrintUnformatted(jd);
            if (!r->directions_text) {
                api_fail(err, API_CODE_INTERNAL, "out of memory keeping the directions");
                goto cleanup_root;
            }
            r->directions_len = strlen(r->directions_text);
        }
    }
    ok = true;
cleanup_root:
    cJSON_Delete(root);
    return ok;
}

bool api_request_finish(struct api_request *r, const struct api_limits *lim, struct api_error *err)
{
    if (!r->have_mesh)
        return api_fail(err, API_CODE_MISSING_MESH,
                        "the request has no mesh (send mesh or obj, or a mesh part)");
    if (lim && lim->max_vertices > 0 && r->mesh.nv > lim->max_vertices)
        return api_fail(err, API_CODE_TOO_MANY_VERTICES,
                        "the mesh has %d vertices, the limit is %ld", r->mesh.nv,
                        lim->max_vertices);
    if (lim && r->opts.grid_rows > 0 &&
        ((lim->max_grid_rows > 0 && r->opts.grid_rows > lim->max_grid_rows) ||
         (lim->max_grid_cols > 0 && r->opts.grid_cols > lim->max_grid_cols)))
        return api_fail(err, API_CODE_GRID_TOO_LARGE, "grid %dx%d is over the limit %dx%d",
                        r->opts.grid_rows, r->opts.grid_cols, lim->max_grid_rows,
                        lim->max_grid_cols);
    if (r->directions_text) {
        double *d = NULL;
        if (!api_directions_read(r->directions_text, r->directions_len, r->mesh.nf, &d, err))
            return false;
        free(r->directions);
        r->directions = d;
        free(r->directions_text);
        r->directions_text = NULL;
        r->directions_len = 0;
    }
    r->opts.directions = r->directions;
    return true;
}

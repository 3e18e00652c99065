/*
 * test_api_result.c -- the result document of issue 2 §4 for a small solved
 * mesh: it parses as JSON, has every required field in the order and
 * nesting, its numbers read back as the core's doubles exactly, per-vertex
 * arrays appear only when asked (null for boundary or +inf), and the grid is
 * null without a grid. Needs the core: a failing ap_parameterize fails the
 * test with the core's detail instead of crashing.
 */
#include "api/result_json.h"
#include "tests/support/testlib.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { N = 7 }; /* an N x N vertex grid on a bumpy height field */

struct fixture {
    double xyz[3 * N * N];
    int tri[3 * 2 * (N - 1) * (N - 1)];
    double dirs[3 * 2 * (N - 1) * (N - 1)];
    struct ap_mesh m;
};

static void make_fixture(struct fixture *f)
{
    for (int j = 0; j < N; j++)
        for (int i = 0; i < N; i++) {
            double x = (double)i / (N - 1), y = (double)j / (N - 1);
            double *p = f->xyz + 3 * (j * N + i);
            p[0] = x + 0.03 * sin(7.0 * y + i);
            p[1] = y + 0.03 * cos(5.0 * x + j);
            p[2] = 0.2 * sin(3 * x) * cos(2 * y);
        }
    int nf = 0;
    for (int j = 0; j + 1 < N; j++)
        for (int i = 0; i + 1 < N; i++) {
            int a = j * N + i, b = a + 1, c = a + N + 1, d = a + N;
            int t[6] = {a, b, c, a, c, d};
            memcpy(f->tri + 3 * nf, t, sizeof t);
            nf += 2;
        }
    for (int k = 0; k < nf; k++) {
        f->dirs[3 * k] = 0.1;
        f->dirs[3 * k + 1] = 0.05 * (k % 3);
        f->dirs[3 * k + 2] = 0;
    }
    f->m.nv = N * N;
    f->m.nf = nf;
    f->m.xyz = f->xyz;
    f->m.tri = f->tri;
}

static const cJSON *get(const cJSON *o, const char *k)
{
    return cJSON_GetObjectItemCaseSensitive(o, k);
}

/* The first keys of o are exactly names, in this order. */
static void check_order(const cJSON *o, const char *const *names, int n, const char *what)
{
    const cJSON *c = o ? o->child : NULL;
    for (int i = 0; i < n; i++, c = c ? c->next : NULL)
        CHECK(c && c->string && strcmp(c->string, names[i]) == 0, "%s: key %d is %s, expected %s",
              what, i, c && c->string ? c->string : "(none)", names[i]);
}

static void check_array_of(const cJSON *a, int n, int width, const char *what)
{
    CHECK(cJSON_IsArray(a) && cJSON_GetArraySize(a) == n, "%s: array of %d", what, n);
    if (width > 0 && cJSON_IsArray(a))
        for (const cJSON *e = a->child; e; e = e->next)
            if (!(cJSON_IsArray(e) && cJSON_GetArraySize(e) == width)) {
                CHECK(false, "%s: entry not an array of %d", what, width);
                break;
            }
}

/* x printed into the document reads back as x; NaN/inf are null. */
static bool same(const cJSON *j, double x)
{
    if (!isfinite(x))
        return cJSON_IsNull(j);
    return cJSON_IsNumber(j) && j->valuedouble == x;
}

static void test_document(void)
{
    struct fixture f;
    make_fixture(&f);
    struct ap_options o;
    ap_options_init(&o);
    o.beta = 4;
    o.directions = f.dirs;
    o.grid_rows = 5;
    o.grid_cols = 6;
    struct ap_result res;
    struct ap_error ce;
    memset(&res, 0, sizeof res);
    memset(&ce, 0, sizeof ce);
    enum ap_status st = ap_parameterize(&f.m, &o, &res, &ce);
    CHECK(st == AP_OK, "ap_parameterize failed: %s: %s", ap_status_code(st), ce.detail);
    if (st != AP_OK)
        return;
    struct api_buf b;
    api_buf_init(&b);
    struct ap_approx ax = {1e-3, 2e-3, 3e-3, 4e-3};
    struct api_document d = {&res, &ax, 1.5, true, NULL, false};
    api_result_json(&d, &b);
    cJSON *j = cJSON_Parse(b.data);
    CHECK(j != NULL, "document is not JSON");
    if (!j)
        goto cleanup;
    static const char *const top[] = {
        "scheme", "beta",     "clamp_factor", "mesh",          "corners",
        "uv",     "beta_max", "beta_eff",     "validity",      "distortion",
        "field",  "solver",   "grid",         "approximation", "timing_ms"};
    check_order(j, top, 15, "document");
    CHECK(cJSON_IsString(get(j, "scheme")) && strcmp(get(j, "scheme")->valuestring, "clamped") == 0,
          "scheme");
    CHECK(same(get(j, "beta"), 4) && same(get(j, "clamp_factor"), 0.9), "beta, clamp_factor");
    static const char *const mesh[] = {"vertices", "faces", "interior", "boundary"};
    check_order(get(j, "mesh"), mesh, 4, "mesh");
    CHECK(same(get(get(j, "mesh"), "vertices"), N * N) &&
              same(get(get(j, "mesh"), "faces"), f.m.nf) &&
              same(get(get(j, "mesh"), "interior"), res.n_interior) &&
              same(get(get(j, "mesh"), "boundary"), res.n_boundary),
          "mesh counts");
    check_array_of(get(j, "corners"), 4, 0, "corners");
    for (int k = 0; k < 4; k++)
        CHECK(same(cJSON_GetArrayItem(get(j, "corners"), k), res.corners[k]), "corner %d", k);
    const cJSON *uv = get(j, "uv");
    check_array_of(uv, N * N, 2, "uv");
    int i = 0;
    for (const cJSON *e = uv ? uv->child : NULL; e; e = e->next, i++)
        CHECK(same(e->child, res.uv[2 * i]) && same(e->child->next, res.uv[2 * i + 1]),
              "uv[%d] reads back exactly", i);

    const cJSON *bm = get(j, "beta_max");
    static const char *const bmk[] = {"min",       "median",  "mean",      "max",
                                      "unbounded", "clamped", "histogram", "per_vertex"};
    check_order(bm, bmk, 8, "beta_max");
    CHECK(same(get(bm, "min"), res.beta_max_stats.min) &&
              same(get(bm, "median"), res.beta_max_stats.median) &&
              same(get(bm, "max"), res.beta_max_stats.max),
          "beta_max stats");
    const cJSON *h = get(bm, "histogram");
    CHECK(cJSON_IsArray(h) && cJSON_GetArraySize(h) == res.beta_max_stats.nbins, "histogram bins");
    i = 0;
    for (const cJSON *e = h ? h->child : NULL; e; e = e->next, i++)
        CHECK(same(get(e, "upper"), res.beta_max_stats.bin_upper[i]) &&
                  same(get(e, "count"), res.beta_max_stats.bin_count[i]),
              "bin %d", i);
    const cJSON *pv = get(bm, "per_vertex");
    check_array_of(pv, N * N, 0, "beta_max.per_vertex");
    i = 0;
    for (const cJSON *e = pv ? pv->child : NULL; e; e = e->next, i++)
        CHECK(same(e, res.beta_max[i]), "beta_max[%d]: null exactly for boundary or +inf", i);
    const cJSON *be = get(j, "beta_eff");
    static const char *const bek[] = {"min", "median", "max", "per_vertex"};
    check_order(be, bek, 4, "beta_eff");
    pv = get(be, "per_vertex");
    check_array_of(pv, N * N, 0, "beta_eff.per_vertex");
    i = 0;
    for (const cJSON *e = pv ? pv->child : NULL; e; e = e->next, i++)
        CHECK(same(e, res.beta_eff[i]), "beta_eff[%d]", i);

    static const char *const vk[] = {"flipped",         "degenerate",      "ears",
                                     "ear_faces",       "min_signed_area", "outside",
                                     "negative_weights"};
    const cJSON *va = get(j, "validity");
    check_order(va, vk, 7, "validity");
    CHECK(same(get(va, "flipped"), res.validity.flipped) &&
              same(get(va, "ears"), res.validity.ears) &&
              same(get(va, "min_signed_area"), res.validity.min_signed_area),
          "validity values");
    check_array_of(get(va, "ear_faces"), res.validity.ears, 0, "ear_faces");
    static const char *const dk[] = {"stretch_l2", "stretch_linf", "angle_mean",
                                     "angle_max",  "area_max",     "along_field"};
    check_order(get(j, "distortion"), dk, 6, "distortion");
    CHECK(same(get(get(j, "distortion"), "along_field"), res.distortion.along_field),
          "along_field");
    static const char *const sk[] = {"name", "residual"};
    check_order(get(j, "solver"), sk, 2, "solver");
    CHECK(cJSON_IsString(get(get(j, "solver"), "name")), "solver name");

    const cJSON *g = get(j, "grid");
    static const char *const gk[] = {"rows", "cols", "points", "faces", "bary"};
    check_order(g, gk, 5, "grid");
    CHECK(same(get(g, "rows"), 5) && same(get(g, "cols"), 6), "grid size");
    check_array_of(get(g, "points"), 30, 3, "grid.points");
    check_array_of(get(g, "faces"), 30, 0, "grid.faces");
    check_array_of(get(g, "bary"), 30, 3, "grid.bary");
    i = 0;
    for (const cJSON *e = get(g, "faces") ? get(g, "faces")->child : NULL; e; e = e->next, i++)
        CHECK(same(e, res.grid.face[i]), "grid face %d", i);
    static const char *const tk[] = {"validate", "weights",       "solve", "remesh",
                                     "field",    "approximation", "total"};
    check_order(get(j, "timing_ms"), tk, 7, "timing_ms");
    static const char *const ak[] = {"rms", "max", "rms_back", "max_back", "relative_to"};
    check_order(get(j, "approximation"), ak, 5, "approximation");
    CHECK(get(get(j, "approximation"), "max_back")->valuedouble == 4e-3 &&
              !strcmp(get(get(j, "approximation"), "relative_to")->valuestring, "bbox_diagonal"),
          "approximation figures as given");
    cJSON_Delete(j);

    /* Without per_vertex, no per-vertex arrays. */
    b.len = 0;
    d.per_vertex = false;
    api_result_json(&d, &b);
    j = cJSON_Parse(b.data);
    CHECK(j && !get(get(j, "beta_max"), "per_vertex") && !get(get(j, "beta_eff"), "per_vertex"),
          "per_vertex arrays only on request");
    cJSON_Delete(j);
cleanup:
    api_buf_free(&b);
    ap_result_free(&res);
}

static void test_no_grid_no_field(void)
{
    struct fixture f;
    make_fixture(&f);
    struct ap_options o;
    ap_options_init(&o);
    o.scheme = AP_SCHEME_FLOATER;
    struct ap_result res;
    struct ap_error ce;
    memset(&res, 0, sizeof res);
    memset(&ce, 0, sizeof ce);
    enum ap_status st = ap_parameterize(&f.m, &o, &res, &ce);
    CHECK(st == AP_OK, "ap_parameterize failed: %s: %s", ap_status_code(st), ce.detail);
    if (st != AP_OK)
        return;
    struct api_buf b;
    api_buf_init(&b);
    struct api_document d = {&res, NULL, 0, false, NULL, false};
    api_result_json(&d, &b);
    cJSON *j = cJSON_Parse(b.data);
    CHECK(j != NULL, "not JSON");
    if (j) {
        CHECK(cJSON_IsNull(get(j, "grid")), "\"grid\": null without a grid");
        CHECK(cJSON_IsNull(get(j, "approximation")), "\"approximation\": null without a grid");
        CHECK(strcmp(get(j, "scheme")->valuestring, "floater") == 0, "scheme name");
        const cJSON *af = get(get(j, "distortion"), "along_field");
        CHECK(isnan(res.distortion.along_field) ? cJSON_IsNull(af) : cJSON_IsNumber(af),
              "along_field null when NaN (no field)");
        CHECK(cJSON_IsObject(get(j, "timing_ms")), "timing after a null grid");
    }
    cJSON_Delete(j);
    api_buf_free(&b);
    ap_result_free(&res);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"result document: every field, in order, numbers exact", test_document},
        {"result document: grid null and along_field null without them", test_no_grid_no_field},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

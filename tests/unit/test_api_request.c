/*
 * test_api_request.c -- request validation, shared by the CLI and the
 * daemon: accept/reject tables for every text parameter (the same through
 * every interface), the JSON body (members, types, mesh or obj, directions,
 * unknown and duplicate members), and the final checks (mesh present,
 * directions against the face count, limits, the core's options).
 */
#include "api/request.h"
#include "tests/support/testlib.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void test_param_tables(void)
{
    static const struct {
        const char *name, *value;
        bool ok;
    } t[] = {
        {"scheme", "clamped", true},
        {"scheme", "anisotropic", true},
        {"scheme", "conservative", true},
        {"scheme", "floater", true},
        {"scheme", "floater1997", true},
        {"scheme", "uniform", true},
        {"scheme", "Clamped", false},
        {"scheme", "", false},
        {"beta", "0", true},
        {"beta", "2.5", true},
        {"beta", "1e6", true},
        {"beta", "-1", false},
        {"beta", "nan", false},
        {"beta", "inf", false},
        {"beta", "2x", false},
        {"beta", "", false},
        {"beta", "1e999", false},
        {"clamp_factor", "0.9", true},
        {"clamp_factor", "1", true},
        {"clamp_factor", "0", false},
        {"clamp_factor", "1.01", false},
        {"clamp_factor", "-0.5", false},
        {"clamp_factor", "nan", false},
        {"corners", "0,7,201,153", true},
        {"corners", "0,1,2", false},
        {"corners", "0,1,2,3,4", false},
        {"corners", "0,-1,2,3", false},
        {"corners", "0,1,,3", false},
        {"corners", "a,b,c,d", false},
        {"corners", "0,1,2,3,", false},
        {"grid", "64x32", true},
        {"grid", "2x2", true},
        {"grid", "1x5", false},
        {"grid", "5x1", false},
        {"grid", "64", false},
        {"grid", "x64", false},
        {"grid", "64x", false},
        {"grid", "-4x4", false},
        {"grid", "4x4x4", false},
        {"per_vertex", "1", true},
        {"per_vertex", "true", true},
        {"per_vertex", "0", true},
        {"per_vertex", "false", true},
        {"per_vertex", "yes", false},
        {"bogus", "1", false},
    };
    static const unsigned ifaces[] = {API_IN_CLI, API_IN_QUERY, API_IN_FORM};
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        char first[sizeof((struct api_error *)0)->detail] = "";
        for (size_t k = 0; k < 3; k++) {
            struct api_request r;
            struct api_error e;
            api_request_init(&r);
            bool ok = api_request_set_param(&r, t[i].name, t[i].value, ifaces[k], &e);
            CHECK(ok == t[i].ok, "%s=%s (interface %u): %s", t[i].name, t[i].value, ifaces[k],
                  ok ? "accepted" : "refused");
            if (!ok) {
                CHECK(e.code == API_CODE_BAD_PARAMETER, "%s=%s: code %s", t[i].name, t[i].value,
                      api_error_code(&e));
                /* The detail names the parameter, and says the same on every interface. */
                char base[32];
                snprintf(base, sizeof base, "%.5s", t[i].name);
                CHECK(strstr(e.detail, base) != NULL, "%s: detail \"%s\"", t[i].name, e.detail);
                if (k == 0)
                    snprintf(first, sizeof first, "%s", e.detail);
                else if (strcmp(t[i].name, "bogus") != 0)
                    CHECK(strcmp(first, e.detail) == 0, "%s: \"%s\" vs \"%s\"", t[i].name, first,
                          e.detail);
            }
            api_request_free(&r);
        }
    }
}

/* The parameters as the core sees them, after finish. */
static bool finish_flat(struct api_request *r, struct api_error *e)
{
    static const char sq[] = "{\"mesh\": {\"vertices\": [[0,0,0],[1,0,0],[1,1,0],[0,1,0],"
                             "[0.5,0.5,0]], \"faces\": [[0,1,4],[1,2,4],[2,3,4],[3,0,4]]}}";
    return api_request_from_json(r, sq, strlen(sq), e) && api_request_finish(r, NULL, e);
}

static void test_param_values(void)
{
    struct api_request r;
    struct api_error e;
    api_request_init(&r);
    CHECK(finish_flat(&r, &e), "%s", e.detail);
    CHECK(r.opts.scheme == AP_SCHEME_CLAMPED && r.opts.clamp_factor == 0.9 && r.opts.beta == 0 &&
              !r.opts.has_corners && r.opts.grid_rows == 0,
          "defaults");
    CHECK(!api_request_value(&r, API_P_PER_VERTEX)->flag, "per_vertex defaults to false");
    CHECK(api_request_set_param(&r, "scheme", "floater1997", API_IN_QUERY, &e), "scheme");
    CHECK(api_request_set_param(&r, "beta", "2.5", API_IN_QUERY, &e), "beta");
    CHECK(api_request_set_param(&r, "clamp-factor", "0.5", API_IN_CLI, &e), "kappa (CLI dashes)");
    CHECK(api_request_set_param(&r, "corners", "3,1,4,1", API_IN_FORM, &e), "corners");
    CHECK(api_request_set_param(&r, "grid", "7x9", API_IN_QUERY, &e), "grid");
    CHECK(api_request_set_param(&r, "per_vertex", "1", API_IN_QUERY, &e), "per_vertex");
    /* A refused value leaves the earlier one. */
    CHECK(!api_request_set_param(&r, "beta", "-3", API_IN_QUERY, &e), "beta -3 refused");
    CHECK(api_request_finish(&r, NULL, &e) || e.code == API_CODE_CORE, "finish: %s", e.detail);
    CHECK(r.opts.scheme == AP_SCHEME_FLOATER1997 && r.opts.beta == 2.5 &&
              r.opts.clamp_factor == 0.5,
          "scheme, beta, kappa in the options");
    CHECK(r.opts.has_corners && r.opts.corners[0] == 3 && r.opts.corners[2] == 4, "corners");
    CHECK(r.opts.grid_rows == 7 && r.opts.grid_cols == 9, "grid rows x cols");
    CHECK(api_request_value(&r, API_P_PER_VERTEX)->flag, "per_vertex");
    /* An unknown name from the client is echoed as printable ASCII only. */
    CHECK(!api_request_set_param(&r, "b\xff\nx", "1", API_IN_QUERY, &e) &&
              e.code == API_CODE_BAD_PARAMETER && strstr(e.detail, "\"b??x\"") != NULL,
          "detail %s", e.detail);
    /* Interfaces: out_json is the CLI's, output the query string's, params a form part. */
    CHECK(!api_request_set_param(&r, "out_json", "x", API_IN_QUERY, &e), "out_json over HTTP");
    CHECK(api_request_set_param(&r, "out-json", "x", API_IN_CLI, &e), "out-json on the CLI");
    CHECK(!api_request_set_param(&r, "output", "grid", API_IN_CLI, &e), "output on the CLI");
    CHECK(api_request_set_param(&r, "per-vertex", "1", API_IN_FORM, &e),
          "dashes are accepted in form fields");
    static const char dashed[] = "{\"per-vertex\": true}";
    CHECK(!api_request_from_json(&r, dashed, strlen(dashed), &e), "but not in JSON members");
    api_request_free(&r);
}

static const char tri_mesh[] = "\"mesh\": {\"vertices\": [[0,0,0],[1,0,0],[0,1,0],[1,1,0]], "
                               "\"faces\": [[0,1,2],[1,3,2]]}";

static void test_json_body(void)
{
    char body[1024];
    snprintf(body, sizeof body,
             "{%s, \"directions\": [[1,0,0],[0,1,0]], \"beta\": 3, \"scheme\": \"conservative\","
             " \"clamp_factor\": 0.75, \"corners\": [0,1,3,2], \"grid\": [16, 8],"
             " \"per_vertex\": true}",
             tri_mesh);
    struct api_request r;
    struct api_error e;
    api_request_init(&r);
    bool ok = api_request_from_json(&r, body, strlen(body), &e);
    CHECK(ok, "%s", e.detail);
    CHECK(ok && api_request_finish(&r, NULL, &e), "finish: %s", e.detail);
    CHECK(r.have_mesh && r.mesh.nv == 4 && r.mesh.nf == 2, "mesh");
    CHECK(r.opts.beta == 3 && r.opts.scheme == AP_SCHEME_CONSERVATIVE &&
              r.opts.clamp_factor == 0.75,
          "numbers and scheme");
    CHECK(r.opts.has_corners && r.opts.corners[2] == 3, "corners");
    CHECK(r.opts.grid_rows == 16 && r.opts.grid_cols == 8, "grid");
    CHECK(api_request_value(&r, API_P_PER_VERTEX)->flag, "per_vertex");
    CHECK(r.opts.directions == r.directions && r.directions && r.directions[4] == 1,
          "directions set in opts");
    api_request_free(&r);

    const char *obj = "{\"obj\": \"v 0 0 0\\nv 1 0 0\\nv 0 1 0\\nf 1 2 3\\n\", \"grid\": \"4x5\"}";
    api_request_init(&r);
    ok = api_request_from_json(&r, obj, strlen(obj), &e) && api_request_finish(&r, NULL, &e);
    CHECK(ok && r.mesh.nf == 1 && r.opts.grid_rows == 4 && r.opts.directions == NULL,
          "obj text: %s", ok ? "" : e.detail);
    api_request_free(&r);
}

static void test_json_errors(void)
{
    static const struct {
        const char *body;
        enum api_code code;
        const char *names; /* the field the detail must name */
    } t[] = {
        {"{\"beta\": ", API_CODE_MALFORMED_JSON, ""},
        {"[1, 2]", API_CODE_MALFORMED_JSON, ""},
        {"{\"beta\": \"2\"}", API_CODE_BAD_PARAMETER, "beta"},
        {"{\"beta\": -2}", API_CODE_BAD_PARAMETER, "beta"},
        {"{\"scheme\": 3}", API_CODE_BAD_PARAMETER, "scheme"},
        {"{\"scheme\": \"nope\"}", API_CODE_BAD_PARAMETER, "scheme"},
        {"{\"clamp_factor\": 2}", API_CODE_BAD_PARAMETER, "clamp_factor"},
        {"{\"corners\": [0,1,2]}", API_CODE_BAD_PARAMETER, "corners"},
        {"{\"corners\": [0,1,2,1.5]}", API_CODE_BAD_PARAMETER, "corners"},
        {"{\"grid\": [1, 8]}", API_CODE_BAD_PARAMETER, "grid"},
        {"{\"grid\": [8]}", API_CODE_BAD_PARAMETER, "grid"},
        {"{\"per_vertex\": 1}", API_CODE_BAD_PARAMETER, "per_vertex"},
        {"{\"obj\": 5}", API_CODE_BAD_PARAMETER, "obj"},
        {"{\"obj\": \"v 0 0\\n\"}", API_CODE_MALFORMED_OBJ, "line 1"},
        {"{\"mesh\": {\"vertices\": [[0,0,0]], \"faces\": [[0,0,\"a\"]]}}",
         API_CODE_MALFORMED_JSON_MESH, "mesh.faces[0][2]"},
        {"{\"mesh\": [1]}", API_CODE_MALFORMED_JSON_MESH, "mesh"},
        {"{\"beta\": 1, \"unknown\": {\"x\": 1}}", API_CODE_BAD_PARAMETER, "unknown"},
        {"{\"beta\": 1, \"beta\": 2}", API_CODE_MALFORMED_JSON, "beta"},
        {"{\"out_json\": \"/tmp/x\"}", API_CODE_BAD_PARAMETER, "out_json"},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        struct api_request r;
        struct api_error e;
        api_request_init(&r);
        bool ok = api_request_from_json(&r, t[i].body, strlen(t[i].body), &e);
        CHECK(!ok, "case %zu accepted", i);
        if (!ok) {
            CHECK(e.code == t[i].code, "case %zu: %s", i, api_error_code(&e));
            CHECK(strstr(e.detail, t[i].names) != NULL, "case %zu: detail \"%s\"", i, e.detail);
        }
        api_request_free(&r);
    }
}

static void test_finish(void)
{
    struct api_request r;
    struct api_error e;
    char body[1024];

    api_request_init(&r);
    CHECK(!api_request_finish(&r, NULL, &e) && e.code == API_CODE_MISSING_MESH, "no mesh");
    api_request_free(&r);

    snprintf(body, sizeof body, "{%s, \"directions\": [[1,0,0]]}", tri_mesh);
    api_request_init(&r);
    CHECK(!api_request_from_json(&r, body, strlen(body), &e) && e.code == API_CODE_DIRECTIONS_COUNT,
          "1 direction for 2 faces");
    api_request_free(&r);

    /* Directions before the mesh (a params part first): parsed at finish. */
    const char *params = "{\"directions\": [[1,0,0],[0,1,0],[0,0,1]], \"beta\": 1}";
    snprintf(body, sizeof body, "{%s}", tri_mesh);
    api_request_init(&r);
    CHECK(api_request_from_json(&r, params, strlen(params), &e), "params: %s", e.detail);
    CHECK(api_request_from_json(&r, body, strlen(body), &e), "mesh: %s", e.detail);
    CHECK(!api_request_finish(&r, NULL, &e) && e.code == API_CODE_DIRECTIONS_COUNT,
          "3 directions for 2 faces at finish");
    api_request_free(&r);

    /* Raw directions text, as a multipart part leaves it. */
    api_request_init(&r);
    CHECK(api_request_from_json(&r, body, strlen(body), &e), "mesh");
    CHECK(api_request_set_param(&r, "directions", "1 0 0\n0 1 0\n", API_IN_FORM, &e), "part");
    CHECK(api_request_finish(&r, NULL, &e) && r.opts.directions && r.opts.directions[4] == 1,
          "text directions: %s", e.detail);
    api_request_free(&r);

    /* The core's own range check runs at finish: a non-finite direction. */
    api_request_init(&r);
    CHECK(api_request_from_json(&r, body, strlen(body), &e), "mesh");
    CHECK(api_request_set_param(&r, "directions", "1 0 0\nnan 1 0\n", API_IN_FORM, &e), "nan");
    CHECK(!api_request_finish(&r, NULL, &e) && e.code == API_CODE_CORE &&
              e.core == AP_EDIRECTIONS && e.element == 1,
          "nan direction: %s", api_error_code(&e));
    api_request_free(&r);

    struct api_limits lim = {3, 64, 64};
    api_request_init(&r);
    CHECK(api_request_from_json(&r, body, strlen(body), &e), "mesh");
    CHECK(!api_request_finish(&r, &lim, &e) && e.code == API_CODE_TOO_MANY_VERTICES &&
              api_error_http_status(&e) == 413,
          "4 vertices over a limit of 3");
    lim.max_vertices = 4;
    CHECK(api_request_set_param(&r, "grid", "65x8", API_IN_QUERY, &e), "grid");
    CHECK(!api_request_finish(&r, &lim, &e) && e.code == API_CODE_GRID_TOO_LARGE,
          "65 rows over 64");
    CHECK(api_request_set_param(&r, "grid", "64x64", API_IN_QUERY, &e) &&
              api_request_finish(&r, &lim, &e),
          "64x64 at the limit");
    api_request_free(&r);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"parameters: accept/reject table, errors name the parameter", test_param_tables},
        {"parameters: accepted values land in the options", test_param_values},
        {"JSON body: every member, obj text", test_json_body},
        {"JSON body: wrong types and values, unknown and duplicate members name the member",
         test_json_errors},
        {"finish: mesh required, directions against nf, limits", test_finish},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

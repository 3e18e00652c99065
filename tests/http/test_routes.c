/*
 * test_routes.c -- every route and every error status of anisoparamd, over
 * real sockets, against one daemon started on an ephemeral port.
 * Properties: each route answers its documented status and content type;
 * every refusal is an RFC 9457 problem document with the stable code the
 * error table gives; size limits are enforced before the body is read; the
 * OpenAPI document lists exactly the routes in server/routes.h.
 */
#include <cjson/cJSON.h>
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "api/params.h"
#include "core/ap.h"
#include "server/routes.h"
#include "server/static_files.h"
#include "tests/support/http_client.h"
#include "tests/support/testlib.h"

static struct http_daemon D;
static char *tiny; /* tests/data/http_tiny.obj */
static size_t tiny_len;

static const char *const daemon_args[] = {
    "--workers", "2", "--max-body", "64K", "--max-vertices", "100000", "--max-grid", "64x64", NULL};

/* POSTs body to path; fills r. */
static void post(const char *path, const char *ctype, const char *body, size_t len,
                 struct http_resp *r)
{
    struct http_req q = {.path = path, .content_type = ctype, .body = body, .len = len};
    http_do(&D, &q, r);
}

/* Checks r is a problem document with this status and code. */
static void check_problem(const struct http_resp *r, long status, const char *code)
{
    char got[64];
    CHECK(r->status == status, "status %ld, expected %ld (body %.200s)", r->status, status,
          r->body);
    CHECK(strstr(r->content_type, "application/problem+json") != NULL, "content type '%s'",
          r->content_type);
    CHECK(http_problem_code(r, got, sizeof got), "not a problem document: %.200s", r->body);
    CHECK(!strcmp(got, code), "code '%s', expected '%s'", got, code);
    cJSON *doc = cJSON_Parse(r->body);
    const cJSON *detail = cJSON_GetObjectItemCaseSensitive(doc, "detail");
    CHECK(cJSON_IsString(detail) && strlen(detail->valuestring) > 0, "no detail");
    cJSON_Delete(doc);
}

static void test_livez(void)
{
    struct http_resp r;
    CHECK(http_get(&D, "/livez", &r) == 200, "status %ld", r.status);
    CHECK(strstr(r.content_type, "application/json") != NULL, "content type %s", r.content_type);
    cJSON *doc = cJSON_Parse(r.body);
    CHECK(doc && cJSON_IsString(cJSON_GetObjectItem(doc, "status")), "body %s", r.body);
    cJSON_Delete(doc);
    http_resp_free(&r);
}

static void test_readyz_when_idle(void)
{
    struct http_resp r;
    CHECK(http_get(&D, "/readyz", &r) == 200, "status %ld", r.status);
    http_resp_free(&r);
}

static void test_head_on_get_route(void)
{
    struct http_resp r;
    struct http_req q = {.method = "HEAD", .path = "/livez"};
    http_do(&D, &q, &r);
    CHECK(r.status == 200, "status %ld", r.status);
    CHECK(r.len == 0, "HEAD returned %zu body bytes", r.len);
    http_resp_free(&r);
}

static void test_version(void)
{
    struct http_resp r;
    CHECK(http_get(&D, "/v1/version", &r) == 200, "status %ld", r.status);
    cJSON *doc = cJSON_Parse(r.body);
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(doc, "version");
    const cJSON *s = cJSON_GetObjectItemCaseSensitive(doc, "schemes");
    CHECK(cJSON_IsString(v) && *v->valuestring, "no version: %s", r.body);
    CHECK(cJSON_IsArray(s) && cJSON_GetArraySize(s) == 6, "schemes: %s", r.body);
    cJSON_Delete(doc);
    http_resp_free(&r);
}

static void test_metrics_after_requests(void)
{
    struct http_resp r;
    post("/v1/parameterize", "model/obj", tiny, tiny_len, &r);
    CHECK(r.status == 200, "solve status %ld", r.status);
    http_resp_free(&r);
    http_get(&D, "/nowhere", NULL);
    CHECK(http_get(&D, "/metrics", &r) == 200, "status %ld", r.status);
    CHECK(strstr(r.content_type, "text/plain") != NULL, "content type %s", r.content_type);
    const char *want[] = {
        "anisoparam_http_requests_total{route=\"/v1/parameterize\",status=\"200\"} ",
        "anisoparam_http_requests_total{route=\"other\",status=\"404\"} ",
        "# TYPE anisoparam_queue_depth gauge",
        "# TYPE anisoparam_workers_busy gauge",
        "anisoparam_workers 2",
        "# TYPE anisoparam_solve_seconds histogram",
        "anisoparam_solve_seconds_bucket{le=\"+Inf\"} ",
        "# TYPE anisoparam_mesh_vertices histogram",
    };
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++)
        CHECK(strstr(r.body, want[i]) != NULL, "metrics lack '%s'", want[i]);
    /* The histogram saw the 9-vertex solve: le=100 bucket is not empty. */
    const char *b = strstr(r.body, "anisoparam_mesh_vertices_bucket{le=\"100\"} ");
    CHECK(b && atol(b + strlen("anisoparam_mesh_vertices_bucket{le=\"100\"} ")) >= 1,
          "mesh histogram missed the solve");
    http_resp_free(&r);
}

static const struct {
    const char *method, *path;
    enum srv_route_match match;
} route_table[] = {
#define ROW(id, method, path, match) {method, path, match},
    SRV_ROUTES(ROW)
#undef ROW
};
static const int nroutes = (int)(sizeof route_table / sizeof route_table[0]);

/* The path OpenAPI documents route i under: a prefix row's tree as
 * "<prefix>{asset}" (routes.h). */
static void documented_path(int i, char *out, size_t n)
{
    snprintf(out, n, "%s%s", route_table[i].path,
             route_table[i].match == SRV_PREFIX ? "{asset}" : "");
}

/* A path that route i answers 200 on: a prefix row's first embedded file. */
static const char *answering_path(int i)
{
    static const char *const assets[] = {
#define ASSET(sym, path, file, ctype, cache) path,
        SRV_STATIC_ASSETS(ASSET)
#undef ASSET
    };
    const char *p = route_table[i].path;
    for (size_t k = 0; route_table[i].match == SRV_PREFIX && k < sizeof assets / sizeof *assets;
         k++)
        if (!strncmp(assets[k], p, strlen(p)))
            return assets[k];
    return p;
}

static void upper_method(const char *m, char *out, size_t n, bool lower)
{
    size_t k = 0;
    for (; m[k] && k + 1 < n; k++)
        out[k] = (char)(lower ? tolower((unsigned char)m[k]) : toupper((unsigned char)m[k]));
    out[k] = '\0';
}

static void test_openapi_lists_exactly_the_routes(void)
{
    struct http_resp r;
    CHECK(http_get(&D, "/v1/openapi.json", &r) == 200, "status %ld", r.status);
    cJSON *doc = cJSON_Parse(r.body);
    CHECK(doc != NULL, "openapi.json does not parse");
    const cJSON *ver = cJSON_GetObjectItemCaseSensitive(doc, "openapi");
    CHECK(cJSON_IsString(ver) && !strncmp(ver->valuestring, "3.1", 3), "not OpenAPI 3.1");
    const cJSON *paths = cJSON_GetObjectItemCaseSensitive(doc, "paths");
    int ndoc = 0, nget = 0;
    char method[16], where[256];
    for (int i = 0; i < nroutes; i++)
        nget += !strcmp(route_table[i].method, "GET");
    /* Every documented operation is in the server's table (HEAD on its GET
     * routes)... */
    const cJSON *p;
    cJSON_ArrayForEach(p, paths)
    {
        const cJSON *op;
        cJSON_ArrayForEach(op, p)
        {
            upper_method(op->string, method, sizeof method, false);
            bool found = false;
            for (int i = 0; i < nroutes; i++) {
                documented_path(i, where, sizeof where);
                found =
                    found || (!strcmp(where, p->string) &&
                              (!strcmp(route_table[i].method, method) ||
                               (!strcmp(route_table[i].method, "GET") && !strcmp(method, "HEAD"))));
            }
            CHECK(found, "documented %s %s is not a route of the server", method, p->string);
            ndoc++;
        }
    }
    /* ...and every route of the table is documented and really answers. */
    CHECK(ndoc == nroutes + nget, "%d documented operations, %d routes (%d GET, with HEAD)", ndoc,
          nroutes, nget);
    for (int i = 0; i < nroutes; i++) {
        documented_path(i, where, sizeof where);
        upper_method(route_table[i].method, method, sizeof method, true);
        const cJSON *item = cJSON_GetObjectItemCaseSensitive(paths, where);
        CHECK(item && cJSON_GetObjectItemCaseSensitive(item, method), "%s %s undocumented",
              route_table[i].method, where);
        CHECK(strcmp(route_table[i].method, "GET") != 0 ||
                  (item && cJSON_GetObjectItemCaseSensitive(item, "head")),
              "HEAD %s undocumented", where);
        bool post = !strcmp(route_table[i].method, "POST");
        struct http_resp a;
        struct http_req q = {.method = route_table[i].method,
                             .path = answering_path(i),
                             .content_type = post ? "model/obj" : NULL,
                             .body = post ? tiny : NULL,
                             .len = post ? tiny_len : 0};
        http_do(&D, &q, &a);
        CHECK(a.status == 200, "%s %s answers %ld", route_table[i].method, q.path, a.status);
        http_resp_free(&a);
    }
    cJSON_Delete(doc);
    http_resp_free(&r);
}

/* The parts the parameter table owns are generated from it: a query
 * parameter per query row, a JSON member per JSON row, and no marker left. */
static void test_openapi_has_the_table(void)
{
    struct http_resp r;
    CHECK(http_get(&D, "/v1/openapi.json", &r) == 200, "status %ld", r.status);
    cJSON *doc = cJSON_Parse(r.body);
    CHECK(doc && !strstr(r.body, "$generated:"), "a marker is left in the document");
    const cJSON *info = cJSON_GetObjectItemCaseSensitive(doc, "info");
    const cJSON *ver = cJSON_GetObjectItemCaseSensitive(info, "version");
    CHECK(cJSON_IsString(ver) && !strcmp(ver->valuestring, AP_VERSION), "info.version");
    const cJSON *post = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(doc, "paths"),
                                         "/v1/parameterize"),
        "post");
    const cJSON *params = cJSON_GetObjectItemCaseSensitive(post, "parameters");
    const cJSON *req = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(doc, "components"),
                                         "schemas"),
        "Request");
    const cJSON *props = cJSON_GetObjectItemCaseSensitive(req, "properties");
    for (int id = 0; id < API_P_COUNT; id++) {
        bool in_query = false;
        const cJSON *p;
        cJSON_ArrayForEach(p, params)
        {
            const cJSON *n = cJSON_GetObjectItemCaseSensitive(p, "name");
            in_query =
                in_query || (cJSON_IsString(n) && !strcmp(n->valuestring, api_params[id].name));
        }
        CHECK(in_query == ((api_params[id].where & API_IN_QUERY) != 0), "%s: query %d",
              api_params[id].name, in_query);
        bool in_json = cJSON_GetObjectItemCaseSensitive(props, api_params[id].name) != NULL;
        CHECK(in_json == ((api_params[id].where & API_IN_JSON) != 0), "%s: JSON member %d",
              api_params[id].name, in_json);
    }
    cJSON_Delete(doc);
    http_resp_free(&r);
}

static void test_404_problem(void)
{
    struct http_resp r;
    http_get(&D, "/v1/nothing-here", &r);
    check_problem(&r, 404, "not_found");
    http_resp_free(&r);
}

static void test_405_with_allow(void)
{
    struct http_resp r;
    http_get(&D, "/v1/parameterize", &r);
    check_problem(&r, 405, "method_not_allowed");
    CHECK(!strcmp(r.allow, "POST"), "Allow '%s'", r.allow);
    http_resp_free(&r);
    struct http_req q = {.method = "DELETE", .path = "/metrics"};
    http_do(&D, &q, &r);
    check_problem(&r, 405, "method_not_allowed");
    CHECK(strstr(r.allow, "GET") != NULL, "Allow '%s'", r.allow);
    http_resp_free(&r);
}

static void test_406_unacceptable(void)
{
    struct http_resp r;
    struct http_req q = {.path = "/v1/parameterize",
                         .content_type = "model/obj",
                         .body = tiny,
                         .len = tiny_len,
                         .accept = "text/html"};
    http_do(&D, &q, &r);
    check_problem(&r, 406, "not_acceptable");
    http_resp_free(&r);
}

static void test_411_length_required(void)
{
    char out[4096];
    const char req[] = "POST /v1/parameterize HTTP/1.1\r\nHost: x\r\n"
                       "Content-Type: model/obj\r\nConnection: close\r\n\r\n";
    long n = http_raw(D.port, req, sizeof req - 1, out, sizeof out, 5);
    CHECK(n > 0 && http_raw_status(out) == 411, "answer: %.200s", out);
    CHECK(strstr(out, "length_required") != NULL, "no code in %.300s", out);
}

static void test_413_refused_before_the_body(void)
{
    /* Announce 1 GB and send none of it: the answer must come anyway. */
    char out[4096];
    const char req[] = "POST /v1/parameterize HTTP/1.1\r\nHost: x\r\n"
                       "Content-Type: model/obj\r\nContent-Length: 1000000000\r\n\r\n";
    double t0 = http_now();
    long n = http_raw(D.port, req, sizeof req - 1, out, sizeof out, 5);
    CHECK(n > 0 && http_raw_status(out) == 413, "answer: %.200s", out);
    CHECK(strstr(out, "body_too_large") != NULL, "no code in %.300s", out);
    CHECK(http_now() - t0 < 2, "took %.1f s", http_now() - t0);
}

static void test_413_curl_upload_stops_early(void)
{
    /* 4 MB against a 64K limit: curl sends Expect: 100-continue and the
     * 413 comes back before the body is uploaded. */
    size_t n = 4u << 20;
    char *big = malloc(n);
    memset(big, ' ', n);
    memcpy(big, "v 0 0 0\n", 8);
    struct http_resp r;
    post("/v1/parameterize", "model/obj", big, n, &r);
    check_problem(&r, 413, "body_too_large");
    CHECK(r.uploaded < (long long)n, "curl uploaded all %lld bytes", r.uploaded);
    http_resp_free(&r);
    free(big);
}

static void test_413_chunked_over_limit(void)
{
    size_t n = 200000;
    char *big = malloc(n);
    memset(big, '\n', n);
    struct http_resp r;
    struct http_req q = {.path = "/v1/parameterize",
                         .content_type = "model/obj",
                         .body = big,
                         .len = n,
                         .chunked = true};
    http_do(&D, &q, &r);
    check_problem(&r, 413, "body_too_large");
    http_resp_free(&r);
    free(big);
}

static void test_chunked_within_limit_solves(void)
{
    struct http_resp r;
    struct http_req q = {.path = "/v1/parameterize",
                         .content_type = "model/obj",
                         .body = tiny,
                         .len = tiny_len,
                         .chunked = true};
    http_do(&D, &q, &r);
    CHECK(r.status == 200, "status %ld: %.200s", r.status, r.body);
    http_resp_free(&r);
}

static void test_413_too_many_vertices(void)
{
    /* A second daemon whose vertex limit is below the 9-vertex fixture. */
    struct http_daemon d2;
    const char *args[] = {"--max-vertices", "4", NULL};
    CHECK(http_daemon_start(&d2, args), "second daemon");
    struct http_resp r;
    struct http_req q = {
        .path = "/v1/parameterize", .content_type = "model/obj", .body = tiny, .len = tiny_len};
    http_do(&d2, &q, &r);
    check_problem(&r, 413, "too_many_vertices");
    http_resp_free(&r);
    CHECK(http_daemon_stop(&d2, 0, 10) == 0, "exit status");
}

static void test_415_unknown_type(void)
{
    struct http_resp r;
    post("/v1/parameterize", "image/png", tiny, tiny_len, &r);
    check_problem(&r, 415, "unsupported_media_type");
    http_resp_free(&r);
    post("/v1/parameterize", "application/x-www-form-urlencoded", tiny, tiny_len, &r);
    check_problem(&r, 415, "unsupported_media_type");
    http_resp_free(&r);
}

static void test_400_malformed_json(void)
{
    struct http_resp r;
    const char body[] = "{\"mesh\": {\"vertices\": [[0,0,0],";
    post("/v1/parameterize", "application/json", body, sizeof body - 1, &r);
    check_problem(&r, 400, "malformed_json");
    http_resp_free(&r);
}

static void test_400_malformed_obj(void)
{
    size_t n;
    char path[512];
    snprintf(path, sizeof path, "tests/data/http_malformed.obj");
    char *bad = http_read_file(path, &n);
    CHECK(bad != NULL, "fixture %s", path);
    struct http_resp r;
    post("/v1/parameterize", "model/obj", bad ? bad : "", bad ? n : 0, &r);
    check_problem(&r, 400, "malformed_obj");
    http_resp_free(&r);
    free(bad);
}

static void test_400_malformed_multipart(void)
{
    struct http_resp r;
    const char body[] = "--XYZ\r\nContent-Disposition: form-data; name=\"mesh\"\r\n\r\nv 0 0 0\r\n";
    post("/v1/parameterize", "multipart/form-data; boundary=XYZ", body, sizeof body - 1, &r);
    check_problem(&r, 400, "malformed_multipart");
    http_resp_free(&r);
    post("/v1/parameterize", "multipart/form-data", body, sizeof body - 1, &r);
    check_problem(&r, 400, "malformed_multipart");
    http_resp_free(&r);
}

static void test_400_multipart_too_many_parts(void)
{
    /* 1000 one-byte fields: a request has a handful of parts, so this is
     * refused as a whole instead of costing an allocation per part. */
    const char part[] = "--XYZ\r\nContent-Disposition: form-data; name=\"x\"\r\n\r\n1\r\n";
    size_t n = 1000, plen = sizeof part - 1, len = n * plen + 9;
    char *body = malloc(len + 1);
    for (size_t i = 0; i < n; i++)
        memcpy(body + i * plen, part, plen);
    memcpy(body + n * plen, "--XYZ--\r\n", 9);
    struct http_resp r;
    post("/v1/parameterize", "multipart/form-data; boundary=XYZ", body, len, &r);
    check_problem(&r, 400, "malformed_multipart");
    CHECK(strstr(r.body, "parts") != NULL, "detail does not name the part count: %s", r.body);
    http_resp_free(&r);
    free(body);
}

static void test_400_bad_parameter(void)
{
    struct http_resp r;
    post("/v1/parameterize?beta=-3", "model/obj", tiny, tiny_len, &r);
    check_problem(&r, 400, "bad_parameter");
    http_resp_free(&r);
    post("/v1/parameterize?scheme=spline", "model/obj", tiny, tiny_len, &r);
    check_problem(&r, 400, "bad_parameter");
    http_resp_free(&r);
    post("/v1/parameterize?colour=red", "model/obj", tiny, tiny_len, &r);
    check_problem(&r, 400, "bad_parameter");
    http_resp_free(&r);
    post("/v1/parameterize?output=png", "model/obj", tiny, tiny_len, &r);
    check_problem(&r, 400, "bad_parameter");
    http_resp_free(&r);
}

static void test_400_grid_over_limit(void)
{
    struct http_resp r;
    post("/v1/parameterize?grid=65x8", "model/obj", tiny, tiny_len, &r);
    check_problem(&r, 400, "grid_too_large");
    http_resp_free(&r);
}

static void test_400_directions_count(void)
{
    /* http_tiny has 8 faces; give 3 directions. */
    const char body[] = "{\"obj\": \"v 0 0 0\\nv 0.5 0 0\\nv 1 0 0\\nv 0 0.5 0\\nv 0.45 0.55 "
                        "0.1\\nv 1 0.5 0\\nv 0 1 0\\nv 0.5 1 0\\nv 1 1 0\\nf 1 2 5\\nf 1 5 4\\nf 2 "
                        "3 6\\nf 2 6 5\\nf 4 5 8\\nf 4 8 7\\nf 5 6 9\\nf 5 9 8\\n\", "
                        "\"directions\": [[1,0,0],[1,0,0],[1,0,0]], \"beta\": 2}";
    struct http_resp r;
    post("/v1/parameterize", "application/json", body, sizeof body - 1, &r);
    check_problem(&r, 400, "directions_count");
    http_resp_free(&r);
}

static void test_400_missing_mesh(void)
{
    struct http_resp r;
    const char body[] = "{\"beta\": 2}";
    post("/v1/parameterize", "application/json", body, sizeof body - 1, &r);
    check_problem(&r, 400, "missing_mesh");
    http_resp_free(&r);
}

static void check_fixture_422(const char *name, const char *code)
{
    char path[512];
    size_t n;
    snprintf(path, sizeof path, "tests/data/%s", name);
    char *mesh = http_read_file(path, &n);
    CHECK(mesh != NULL, "fixture %s", path);
    if (!mesh)
        return;
    struct http_resp r;
    post("/v1/parameterize", "model/obj", mesh, n, &r);
    check_problem(&r, 422, code);
    http_resp_free(&r);
    free(mesh);
}

static void test_422_index_out_of_range(void)
{
    check_fixture_422("http_bad_index.obj", "index_out_of_range");
}

static void test_422_zero_area_face(void)
{
    check_fixture_422("http_zero_area.obj", "zero_area_face");
}

static void test_422_closed_surface(void)
{
    check_fixture_422("http_closed.obj", "closed_surface");
}

/* The anisoparam_parameterize_in_flight gauge: POST requests not yet
 * completed. (Not the all-routes gauge: the previous /metrics request may
 * still be completing on its connection when the next one is counted.) */
static long in_flight(void)
{
    struct http_resp r;
    long v = -1;
    if (http_get(&D, "/metrics", &r) == 200) {
        const char *p = strstr(r.body, "\nanisoparam_parameterize_in_flight ");
        if (p)
            v = atol(p + strlen("\nanisoparam_parameterize_in_flight "));
    }
    http_resp_free(&r);
    return v;
}

static void test_truncated_body_then_close(void)
{
    /* Content-Length promises 5000 bytes, 100 arrive, then the client
     * closes; 50 times. The daemon must notice each close (no request left
     * open) and shrug it off. */
    char req[1024];
    int k = snprintf(req, sizeof req,
                     "POST /v1/parameterize HTTP/1.1\r\nHost: x\r\nContent-Type: model/obj\r\n"
                     "Content-Length: 5000\r\n\r\n");
    memcpy(req + k, tiny, 100);
    for (int i = 0; i < 50; i++)
        CHECK(http_raw_send_close(D.port, req, (size_t)k + 100), "send %d", i);
    double until = http_now() + 2;
    while (in_flight() != 0 && http_now() < until)
        http_sleep_ms(20);
    CHECK(in_flight() == 0, "%ld requests still open after their clients left", in_flight());
    CHECK(http_daemon_alive(&D), "daemon died");
    CHECK(http_get(&D, "/livez", NULL) == 200, "livez after truncated body");
    struct http_resp r;
    post("/v1/parameterize", "model/obj", tiny, tiny_len, &r);
    CHECK(r.status == 200, "solve after truncated body: %ld", r.status);
    http_resp_free(&r);
}

static void test_one_log_line_per_request(void)
{
    struct http_resp r;
    post("/v1/parameterize?grid=4x4", "model/obj", tiny, tiny_len, &r);
    CHECK(r.status == 200, "status %ld", r.status);
    http_resp_free(&r);
    http_sleep_ms(50);
    char *log = http_daemon_log(&D);
    /* The last parameterize line carries method, path, status, bytes, ms
     * and the vertex count. */
    const char *last = NULL, *p = log;
    while ((p = strstr(p, "POST /v1/parameterize 200 ")))
        last = p++;
    CHECK(last != NULL, "no log line for the request");
    if (last) {
        const char *eol = strchr(last, '\n');
        char line[256];
        size_t len = eol ? (size_t)(eol - last) : strlen(last);
        snprintf(line, sizeof line, "%.*s", (int)len, last);
        CHECK(strstr(line, "ms") && strstr(line, "vertices=9"), "log line '%s'", line);
    }
    free(log);
}

/* /v1/version's "workers" of a daemon started with this environment and
 * these flags. */
static long workers_of(const char *env, const char *const *args)
{
    struct http_daemon d;
    long w = -1;
    if (env)
        setenv("ANISOPARAM_WORKERS", env, 1);
    bool up = http_daemon_start(&d, args);
    unsetenv("ANISOPARAM_WORKERS");
    if (!up)
        return -1;
    struct http_resp r;
    if (http_get(&d, "/v1/version", &r) == 200) {
        cJSON *doc = cJSON_Parse(r.body);
        const cJSON *v = cJSON_GetObjectItemCaseSensitive(doc, "workers");
        if (cJSON_IsNumber(v))
            w = (long)v->valuedouble;
        cJSON_Delete(doc);
    }
    http_resp_free(&r);
    if (http_daemon_stop(&d, 0, 10) != 0)
        w = -2;
    return w;
}

static void test_env_sets_and_flag_wins(void)
{
    const char *const flag[] = {"--workers", "2", NULL};
    long env_only = workers_of("3", NULL), both = workers_of("3", flag);
    CHECK(env_only == 3, "ANISOPARAM_WORKERS=3 gave %ld workers", env_only);
    CHECK(both == 2, "--workers 2 with ANISOPARAM_WORKERS=3 gave %ld", both);
}

static void test_json_log_format(void)
{
    struct http_daemon d;
    setenv("ANISOPARAM_LOG_FORMAT", "json", 1);
    bool up = http_daemon_start(&d, NULL);
    unsetenv("ANISOPARAM_LOG_FORMAT");
    CHECK(up, "start");
    if (!up)
        return;
    http_get(&d, "/livez", NULL);
    /* A body cut short: libmicrohttpd's own message must be JSON too. */
    const char cut[] = "POST /v1/parameterize HTTP/1.1\r\nHost: x\r\nContent-Type: model/obj\r\n"
                       "Content-Length: 5000\r\n\r\nv 0 0 0\n";
    http_raw_send_close(d.port, cut, sizeof cut - 1);
    http_sleep_ms(200);
    char *log = http_daemon_log(&d);
    int not_json = 0;
    for (const char *l = log; *l;) {
        const char *eol = strchr(l, '\n');
        size_t n = eol ? (size_t)(eol - l) : strlen(l);
        char *one = strndup(l, n);
        cJSON *doc = cJSON_Parse(one);
        if (!cJSON_IsObject(doc) && strncmp(one, "listening on ", 13) != 0 && not_json++ == 0)
            CHECK(false, "a log line is not JSON: '%s'", one);
        cJSON_Delete(doc);
        free(one);
        l += n + (eol ? 1 : 0);
    }
    const char *line = strstr(log, "{\"time\"");
    bool found = false;
    for (; line; line = strstr(line + 1, "{\"time\"")) {
        const char *eol = strchr(line, '\n');
        char *one = strndup(line, eol ? (size_t)(eol - line) : strlen(line));
        cJSON *doc = cJSON_Parse(one);
        const cJSON *path = cJSON_GetObjectItemCaseSensitive(doc, "path");
        if (cJSON_IsString(path) && !strcmp(path->valuestring, "/livez")) {
            found = cJSON_IsNumber(cJSON_GetObjectItem(doc, "status")) &&
                    cJSON_IsNumber(cJSON_GetObjectItem(doc, "ms")) &&
                    cJSON_IsNumber(cJSON_GetObjectItem(doc, "bytes"));
        }
        cJSON_Delete(doc);
        free(one);
    }
    CHECK(found, "no JSON log line for GET /livez in:\n%s", log);
    free(log);
    CHECK(http_daemon_stop(&d, 0, 10) == 0, "exit status");
}

static void test_bad_flag_and_help(void)
{
    char cmd[700];
    snprintf(cmd, sizeof cmd, "%s/anisoparamd --help | grep -q -- --max-body", test_build_dir());
    CHECK(system(cmd) == 0, "--help does not list --max-body");
    snprintf(cmd, sizeof cmd, "%s/anisoparamd --max-body 12Q 2>/dev/null", test_build_dir());
    int st = system(cmd);
    CHECK(st != -1 && WIFEXITED(st) && WEXITSTATUS(st) == 2, "bad --max-body exit %d", st);
    snprintf(cmd, sizeof cmd, "ANISOPARAM_PORT=notaport %s/anisoparamd 2>/dev/null",
             test_build_dir());
    st = system(cmd);
    CHECK(st != -1 && WIFEXITED(st) && WEXITSTATUS(st) == 2, "bad ANISOPARAM_PORT exit %d", st);
}

static const struct test_case cases[] = {
    {"livez answers 200 JSON", test_livez},
    {"readyz answers 200 when idle", test_readyz_when_idle},
    {"HEAD on a GET route has no body", test_head_on_get_route},
    {"version names the version and the six schemes", test_version},
    {"metrics count requests by route and status, queue, workers, histograms",
     test_metrics_after_requests},
    {"openapi.json lists exactly the server's routes, each of which answers",
     test_openapi_lists_exactly_the_routes},
    {"openapi.json's parameters and request members are the parameter table's",
     test_openapi_has_the_table},
    {"unknown path is 404 problem+json", test_404_problem},
    {"wrong method is 405 with Allow", test_405_with_allow},
    {"unacceptable Accept is 406", test_406_unacceptable},
    {"POST without length or chunking is 411", test_411_length_required},
    {"Content-Length over --max-body is 413 before any body byte",
     test_413_refused_before_the_body},
    {"curl upload over the limit gets 413 before finishing", test_413_curl_upload_stops_early},
    {"chunked body over the limit is 413", test_413_chunked_over_limit},
    {"chunked body within the limit solves", test_chunked_within_limit_solves},
    {"mesh over --max-vertices is 413 too_many_vertices", test_413_too_many_vertices},
    {"unknown content type is 415", test_415_unknown_type},
    {"malformed JSON is 400 malformed_json", test_400_malformed_json},
    {"malformed OBJ is 400 malformed_obj", test_400_malformed_obj},
    {"malformed multipart is 400 malformed_multipart", test_400_malformed_multipart},
    {"a multipart body of 1000 parts is 400 malformed_multipart",
     test_400_multipart_too_many_parts},
    {"bad parameters are 400 bad_parameter", test_400_bad_parameter},
    {"grid over --max-grid is 400 grid_too_large", test_400_grid_over_limit},
    {"directions not one per face is 400 directions_count", test_400_directions_count},
    {"no mesh is 400 missing_mesh", test_400_missing_mesh},
    {"face index out of range is 422", test_422_index_out_of_range},
    {"zero-area face is 422", test_422_zero_area_face},
    {"closed surface is 422", test_422_closed_surface},
    {"truncated body then close leaves the daemon healthy", test_truncated_body_then_close},
    {"one log line per request with status, ms and vertices", test_one_log_line_per_request},
    {"ANISOPARAM_WORKERS sets the workers and --workers wins", test_env_sets_and_flag_wins},
    {"ANISOPARAM_LOG_FORMAT=json writes JSON request lines", test_json_log_format},
    {"--help lists the flags; bad flag or variable exits 2", test_bad_flag_and_help},
};

int main(int argc, char **argv)
{
    tiny = http_read_file("tests/data/http_tiny.obj", &tiny_len);
    if (!tiny || !http_daemon_start(&D, daemon_args)) {
        fprintf(stderr, "# cannot start: fixture or daemon missing\n");
        printf("0 passed, 1 failed\n");
        return 1;
    }
    int rc = test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
    int st = http_daemon_stop(&D, 0, 10);
    if (st != 0) {
        fprintf(stderr, "# daemon exit status %d\n", st);
        rc = 1;
    }
    free(tiny);
    return rc;
}

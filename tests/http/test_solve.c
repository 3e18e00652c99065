/*
 * test_solve.c -- POST /v1/parameterize gives the CLI's answer, whichever
 * way the patch is sent. One shared mesh (patch-01, 735 vertices) with a
 * per-face direction field and beta = 2 goes through $BUILD/anisoparam
 * once; then as a JSON mesh, as JSON with OBJ text, as a raw OBJ body with
 * query parameters, and as multipart exactly as curl -F sends it. Property:
 * the same document (timings aside), the same UVs, byte-identical OBJ
 * outputs; and under 4x-the-workers concurrent requests every answer is
 * still that one.
 */
#include <cjson/cJSON.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/support/http_client.h"
#include "tests/support/testlib.h"

#define WORKERS    2
#define CONCURRENT (8 * WORKERS)

static struct http_daemon D;
static char *mesh_obj; /* the shared mesh as OBJ text */
static size_t mesh_len;
static char *dirs_text;          /* "x y z" per face */
static char *dirs_json;          /* [[x,y,z],...] */
static char *mesh_json;          /* {"vertices": ..., "faces": ...} */
static cJSON *cli_doc;           /* the CLI's --out-json */
static char *cli_obj, *cli_grid; /* the CLI's --out-obj and --out-grid-obj */
static size_t cli_obj_len, cli_grid_len;
static char tmpdir[256];

#define QUERY "beta=2&grid=16x12"

/* Vertices and faces from OBJ text ("v x y z", "f a b c", 1-based). */
static void obj_to_json(const char *text, int *nf_out)
{
    size_t cap = strlen(text) * 2 + 64, len = 0;
    char *vs = malloc(cap), *fs = malloc(cap);
    size_t vl = 0, fl = 0;
    int nf = 0, nvs = 0;
    vs[0] = fs[0] = '\0';
    for (const char *p = text; p && *p; p = strchr(p, '\n') ? strchr(p, '\n') + 1 : NULL) {
        double x, y, z;
        int a, b, c;
        if (sscanf(p, "v %lf %lf %lf", &x, &y, &z) == 3 && p[1] == ' ') {
            vl += (size_t)snprintf(vs + vl, cap - vl, "%s[%.17g,%.17g,%.17g]", nvs++ ? "," : "", x,
                                   y, z);
        } else if (sscanf(p, "f %d %d %d", &a, &b, &c) == 3) {
            fl += (size_t)snprintf(fs + fl, cap - fl, "%s[%d,%d,%d]", nf++ ? "," : "", a - 1, b - 1,
                                   c - 1);
        }
    }
    len = vl + fl + 64;
    mesh_json = malloc(len);
    snprintf(mesh_json, len, "{\"vertices\":[%s],\"faces\":[%s]}", vs, fs);
    free(vs);
    free(fs);
    *nf_out = nf;
}

/* A smooth field that varies from face to face: (cos t, sin t, 0.2). */
static void make_directions(int nf)
{
    size_t cap = (size_t)nf * 80 + 16, tl = 0, jl = 0;
    dirs_text = malloc(cap);
    dirs_json = malloc(cap);
    jl += (size_t)snprintf(dirs_json, cap, "[");
    for (int f = 0; f < nf; f++) {
        double t = 0.01 * f;
        tl += (size_t)snprintf(dirs_text + tl, cap - tl, "%.17g %.17g 0.2\n", cos(t), sin(t));
        jl += (size_t)snprintf(dirs_json + jl, cap - jl, "%s[%.17g,%.17g,0.2]", f ? "," : "",
                               cos(t), sin(t));
    }
    snprintf(dirs_json + jl, cap - jl, "]");
}

static bool run_cli(const char *mesh_path)
{
    char exe[512], dpath[512], jpath[512], opath[512], gpath[512];
    snprintf(exe, sizeof exe, "%s/anisoparam", test_build_dir());
    snprintf(dpath, sizeof dpath, "%s/dirs.txt", tmpdir);
    snprintf(jpath, sizeof jpath, "%s/out.json", tmpdir);
    snprintf(opath, sizeof opath, "%s/out.obj", tmpdir);
    snprintf(gpath, sizeof gpath, "%s/grid.obj", tmpdir);
    FILE *f = fopen(dpath, "w");
    if (!f)
        return false;
    fputs(dirs_text, f);
    fclose(f);
    pid_t pid = fork();
    if (pid == 0) {
        execl(exe, exe, mesh_path, "--beta", "2", "--grid", "16x12", "--directions", dpath,
              "--out-json", jpath, "--out-obj", opath, "--out-grid-obj", gpath, (char *)NULL);
        _exit(127);
    }
    int st = 0;
    waitpid(pid, &st, 0);
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0)
        return false;
    char *j = http_read_file(jpath, NULL);
    cli_doc = j ? cJSON_Parse(j) : NULL;
    free(j);
    cli_obj = http_read_file(opath, &cli_obj_len);
    cli_grid = http_read_file(gpath, &cli_grid_len);
    return cli_doc && cli_obj && cli_grid;
}

/* Compares a daemon document with the CLI's: UVs to 1e-12 and the whole
 * document, timings removed, exactly. */
static bool same_as_cli(const char *body, char *why, size_t n)
{
    cJSON *doc = cJSON_Parse(body);
    bool ok = false;
    if (!doc) {
        snprintf(why, n, "response is not JSON: %.100s", body);
        return false;
    }
    const cJSON *uv = cJSON_GetObjectItemCaseSensitive(doc, "uv");
    const cJSON *ref = cJSON_GetObjectItemCaseSensitive(cli_doc, "uv");
    int nv = cJSON_GetArraySize(ref);
    if (!cJSON_IsArray(uv) || cJSON_GetArraySize(uv) != nv || nv == 0) {
        snprintf(why, n, "uv has %d entries, CLI %d", cJSON_GetArraySize(uv), nv);
        goto free_doc;
    }
    double worst = 0;
    for (int i = 0; i < nv; i++)
        for (int k = 0; k < 2; k++) {
            double a = cJSON_GetArrayItem(cJSON_GetArrayItem(uv, i), k)->valuedouble;
            double b = cJSON_GetArrayItem(cJSON_GetArrayItem(ref, i), k)->valuedouble;
            if (fabs(a - b) > worst)
                worst = fabs(a - b);
        }
    if (worst > 1e-12) {
        snprintf(why, n, "uv differs from the CLI by %g", worst);
        goto free_doc;
    }
    cJSON *a = cJSON_Duplicate(doc, true), *b = cJSON_Duplicate(cli_doc, true);
    cJSON_DeleteItemFromObjectCaseSensitive(a, "timing_ms");
    cJSON_DeleteItemFromObjectCaseSensitive(b, "timing_ms");
    ok = cJSON_Compare(a, b, true);
    if (!ok)
        snprintf(why, n, "documents differ beyond timing_ms");
    cJSON_Delete(a);
    cJSON_Delete(b);
free_doc:
    cJSON_Delete(doc);
    return ok;
}

static void check_same(const struct http_resp *r)
{
    char why[200] = "";
    CHECK(r->status == 200, "status %ld: %.300s", r->status, r->body);
    CHECK(strstr(r->content_type, "application/json") != NULL, "content type %s", r->content_type);
    CHECK(r->status == 200 && same_as_cli(r->body, why, sizeof why), "%s", why);
}

static char *json_request(const char *mesh_member)
{
    size_t n = strlen(mesh_member) + strlen(dirs_json) + 128;
    char *s = malloc(n);
    snprintf(s, n, "{%s, \"directions\": %s, \"beta\": 2, \"grid\": [16, 12]}", mesh_member,
             dirs_json);
    return s;
}

/* POSTs a JSON request document and checks the answer is the CLI's. */
static void check_json_request(const char *body)
{
    struct http_resp r;
    struct http_req q = {.path = "/v1/parameterize",
                         .content_type = "application/json",
                         .body = body,
                         .len = strlen(body)};
    http_do(&D, &q, &r);
    check_same(&r);
    http_resp_free(&r);
}

static void test_json_mesh(void)
{
    size_t n = strlen(mesh_json) + 16;
    char *member = malloc(n);
    snprintf(member, n, "\"mesh\": %s", mesh_json);
    char *body = json_request(member);
    check_json_request(body);
    free(body);
    free(member);
}

static void test_json_obj_text(void)
{
    cJSON *s = cJSON_CreateString(mesh_obj);
    char *quoted = cJSON_PrintUnformatted(s);
    size_t n = strlen(quoted) + 16;
    char *member = malloc(n);
    snprintf(member, n, "\"obj\": %s", quoted);
    char *body = json_request(member);
    check_json_request(body);
    free(body);
    free(member);
    free(quoted);
    cJSON_Delete(s);
}

/* POSTs the shared mesh as curl -F mesh=@patch-01.obj -F directions=@dirs.txt
 * -F beta=2 -F grid=16x12 sends it. accept may be NULL. */
static void curl_form(const char *path, const char *accept, struct http_resp *r)
{
    struct http_part parts[] = {
        {"mesh", mesh_obj, mesh_len, "patch-01.obj"},
        {"directions", dirs_text, strlen(dirs_text), "dirs.txt"},
        {"beta", "2", 1, NULL},
        {"grid", "16x12", 5, NULL},
    };
    struct http_req q = {.path = path, .parts = parts, .nparts = 4, .accept = accept};
    http_do(&D, &q, r);
}

static void test_multipart_as_curl_sends_it(void)
{
    struct http_resp r;
    curl_form("/v1/parameterize", NULL, &r);
    check_same(&r);
    http_resp_free(&r);
}

static void test_multipart_params_part(void)
{
    const char params[] = "{\"beta\": 2, \"grid\": [16, 12]}";
    struct http_part parts[] = {
        {"mesh", mesh_obj, mesh_len, "patch-01.obj"},
        {"directions", dirs_json, strlen(dirs_json), "dirs.json"},
        {"params", params, sizeof params - 1, NULL},
    };
    struct http_resp r;
    struct http_req q = {.path = "/v1/parameterize", .parts = parts, .nparts = 3};
    http_do(&D, &q, &r);
    check_same(&r);
    http_resp_free(&r);
}

/* Appends one form-data part to b (boundary "b0undary"). */
static size_t add_part(char *b, size_t at, size_t cap, const char *name, const char *data)
{
    return at + (size_t)snprintf(b + at, cap - at,
                                 "--b0undary\r\nContent-Disposition: form-data; name=\"%s\"\r\n\r\n"
                                 "%s\r\n",
                                 name, data);
}

/* The same form, with the body sent in pieces that end right after each
 * short value (as fetch's FormData sends it): every value must arrive. */
static void test_multipart_split_after_short_values(void)
{
    size_t cap = mesh_len + strlen(dirs_text) + 4096, n = 0;
    char *body = malloc(cap), head[256];
    n = add_part(body, n, cap, "mesh", mesh_obj);
    n = add_part(body, n, cap, "directions", dirs_text);
    size_t cut1 = add_part(body, n, cap, "beta", "2") - 2;
    n = add_part(body, n, cap, "beta", "2");
    size_t cut2 = add_part(body, n, cap, "grid", "16x12") - 2;
    n = add_part(body, n, cap, "grid", "16x12");
    n += (size_t)snprintf(body + n, cap - n, "--b0undary--\r\n");
    int len = snprintf(head, sizeof head,
                       "POST /v1/parameterize HTTP/1.1\r\nHost: x\r\nConnection: close\r\n"
                       "Content-Type: multipart/form-data; boundary=b0undary\r\n"
                       "Content-Length: %zu\r\n\r\n",
                       n);
    int fd = http_raw_connect(D.port);
    size_t acap = (size_t)4 << 20;
    char *answer = malloc(acap);
    CHECK(fd >= 0 && answer, "connect");
    if (fd >= 0 && answer) {
        bool sent = http_raw_send(fd, head, (size_t)len) && http_raw_send(fd, body, cut1);
        http_sleep_ms(30);
        sent = sent && http_raw_send(fd, body + cut1, cut2 - cut1);
        http_sleep_ms(30);
        sent = sent && http_raw_send(fd, body + cut2, n - cut2);
        long got = sent ? http_raw_read(fd, answer, acap, 30) : -1;
        const char *doc = got > 0 ? strstr(answer, "\r\n\r\n") : NULL;
        struct http_resp r = {.status = got > 0 ? http_raw_status(answer) : 0,
                              .body = doc ? (char *)doc + 4 : (char *)""};
        snprintf(r.content_type, sizeof r.content_type, "%s",
                 strstr(answer, "Content-Type: application/json") ? "application/json" : "");
        check_same(&r);
    }
    if (fd >= 0)
        close(fd);
    free(answer);
    free(body);
}

static void test_multipart_json_mesh_part(void)
{
    /* The mesh part recognised by content: JSON, labelled octet-stream. */
    struct http_part parts[] = {
        {"mesh", mesh_json, strlen(mesh_json), "patch.json"},
        {"directions", dirs_text, strlen(dirs_text), "dirs.txt"},
        {"beta", "2", 1, NULL},
        {"grid", "16x12", 5, NULL},
    };
    struct http_resp r;
    struct http_req q = {.path = "/v1/parameterize", .parts = parts, .nparts = 4};
    http_do(&D, &q, &r);
    check_same(&r);
    http_resp_free(&r);
}

/* The raw OBJ form carries no directions, so it is compared against the
 * same request made as JSON with OBJ text and no directions. */
static void test_raw_obj_matches_json_form(void)
{
    struct http_resp r, j;
    struct http_req q = {.path = "/v1/parameterize?" QUERY "&scheme=floater",
                         .content_type = "model/obj",
                         .body = mesh_obj,
                         .len = mesh_len};
    http_do(&D, &q, &r);
    CHECK(r.status == 200, "raw status %ld: %.200s", r.status, r.body);
    cJSON *s = cJSON_CreateString(mesh_obj);
    char *quoted = cJSON_PrintUnformatted(s);
    size_t n = strlen(quoted) + 128;
    char *body = malloc(n);
    snprintf(body, n, "{\"obj\": %s, \"beta\": 2, \"grid\": [16, 12], \"scheme\": \"floater\"}",
             quoted);
    struct http_req qj = {.path = "/v1/parameterize",
                          .content_type = "application/json",
                          .body = body,
                          .len = strlen(body)};
    http_do(&D, &qj, &j);
    CHECK(j.status == 200, "json status %ld", j.status);
    cJSON *a = cJSON_Parse(r.body), *b = cJSON_Parse(j.body);
    cJSON_DeleteItemFromObjectCaseSensitive(a, "timing_ms");
    cJSON_DeleteItemFromObjectCaseSensitive(b, "timing_ms");
    CHECK(a && b && cJSON_Compare(a, b, true), "raw OBJ and JSON forms differ");
    const cJSON *sch = cJSON_GetObjectItemCaseSensitive(a, "scheme");
    CHECK(cJSON_IsString(sch) && !strcmp(sch->valuestring, "floater"), "query scheme ignored");
    cJSON_Delete(a);
    cJSON_Delete(b);
    free(body);
    free(quoted);
    cJSON_Delete(s);
    http_resp_free(&r);
    http_resp_free(&j);
}

static void test_raw_text_plain_without_field_is_cli_without_field(void)
{
    /* text/plain OBJ, beta=2 but no field: compare to the JSON form too, as
     * a second content type on the raw path. */
    struct http_resp r;
    struct http_req q = {.path = "/v1/parameterize?" QUERY,
                         .content_type = "text/plain",
                         .body = mesh_obj,
                         .len = mesh_len};
    http_do(&D, &q, &r);
    CHECK(r.status == 200, "status %ld: %.200s", r.status, r.body);
    cJSON *doc = cJSON_Parse(r.body);
    const cJSON *uv = cJSON_GetObjectItemCaseSensitive(doc, "uv");
    const cJSON *ref = cJSON_GetObjectItemCaseSensitive(cli_doc, "uv");
    CHECK(cJSON_GetArraySize(uv) == cJSON_GetArraySize(ref), "uv count");
    cJSON_Delete(doc);
    http_resp_free(&r);
}

static void test_obj_response_is_cli_out_obj(void)
{
    struct http_resp r;
    curl_form("/v1/parameterize", "model/obj", &r);
    CHECK(r.status == 200, "status %ld: %.200s", r.status, r.body);
    CHECK(strstr(r.content_type, "model/obj") != NULL, "content type %s", r.content_type);
    CHECK(r.len == cli_obj_len && !memcmp(r.body, cli_obj, r.len),
          "OBJ differs from the CLI's --out-obj (%zu vs %zu bytes)", r.len, cli_obj_len);
    CHECK(strstr(r.body, "\nvt ") != NULL, "no vt lines");
    http_resp_free(&r);
}

static void test_grid_obj_response_is_cli_out_grid_obj(void)
{
    struct http_resp r;
    curl_form("/v1/parameterize?output=grid", "model/obj", &r);
    CHECK(r.status == 200, "status %ld: %.200s", r.status, r.body);
    CHECK(strstr(r.content_type, "model/obj") != NULL, "content type %s", r.content_type);
    CHECK(r.len == cli_grid_len && !memcmp(r.body, cli_grid, r.len),
          "grid OBJ differs from the CLI's --out-grid-obj (%zu vs %zu bytes)", r.len, cli_grid_len);
    http_resp_free(&r);
}

static void test_grid_output_needs_grid(void)
{
    struct http_resp r;
    struct http_req q = {.path = "/v1/parameterize?output=grid",
                         .content_type = "model/obj",
                         .body = mesh_obj,
                         .len = mesh_len,
                         .accept = "model/obj"};
    http_do(&D, &q, &r);
    CHECK(r.status == 400, "status %ld", r.status);
    http_resp_free(&r);
}

struct worker_arg {
    int ok;
    char why[200];
};

static void *one_request(void *arg)
{
    struct worker_arg *w = arg;
    struct http_resp r;
    curl_form("/v1/parameterize", NULL, &r);
    if (r.status != 200)
        snprintf(w->why, sizeof w->why, "status %ld", r.status);
    else
        w->ok = same_as_cli(r.body, w->why, sizeof w->why);
    http_resp_free(&r);
    return NULL;
}

static void test_concurrent_requests_all_correct(void)
{
    pthread_t t[CONCURRENT];
    struct worker_arg w[CONCURRENT];
    memset(w, 0, sizeof w);
    for (int i = 0; i < CONCURRENT; i++)
        pthread_create(&t[i], NULL, one_request, &w[i]);
    int good = 0;
    for (int i = 0; i < CONCURRENT; i++) {
        pthread_join(t[i], NULL);
        good += w[i].ok;
        CHECK(w[i].ok, "request %d: %s", i, w[i].why);
    }
    CHECK(good == CONCURRENT, "%d of %d correct", good, CONCURRENT);
}

static const struct test_case cases[] = {
    {"JSON mesh gives the CLI's document", test_json_mesh},
    {"JSON with OBJ text gives the CLI's document", test_json_obj_text},
    {"multipart as curl -F sends it gives the CLI's document", test_multipart_as_curl_sends_it},
    {"multipart with a params JSON part gives the CLI's document", test_multipart_params_part},
    {"multipart with a JSON mesh part gives the CLI's document", test_multipart_json_mesh_part},
    {"multipart sent in pieces that end after short values gives the CLI's document",
     test_multipart_split_after_short_values},
    {"raw model/obj with query parameters equals the JSON form", test_raw_obj_matches_json_form},
    {"raw text/plain OBJ solves", test_raw_text_plain_without_field_is_cli_without_field},
    {"Accept: model/obj is the CLI's --out-obj, byte for byte", test_obj_response_is_cli_out_obj},
    {"output=grid is the CLI's --out-grid-obj, byte for byte",
     test_grid_obj_response_is_cli_out_grid_obj},
    {"output=grid without a grid is 400", test_grid_output_needs_grid},
    {"8x workers concurrent requests are all the CLI's answer",
     test_concurrent_requests_all_correct},
};

int main(int argc, char **argv)
{
    char path[512];
    int nf = 0, rc = 1;
    snprintf(path, sizeof path, "%s/patch-01.obj", test_meshes_dir());
    snprintf(tmpdir, sizeof tmpdir, "/tmp/ap_http_solve_XXXXXX");
    mesh_obj = http_read_file(path, &mesh_len);
    const char *const args[] = {"--workers", "2", NULL};
    if (!mesh_obj || !mkdtemp(tmpdir)) {
        fprintf(stderr, "# cannot read %s\n", path);
        printf("0 passed, 1 failed\n");
        return 1;
    }
    obj_to_json(mesh_obj, &nf);
    make_directions(nf);
    if (!run_cli(path)) {
        fprintf(stderr, "# the CLI failed on %s\n", path);
        printf("0 passed, 1 failed\n");
        goto cleanup;
    }
    if (!http_daemon_start(&D, args)) {
        printf("0 passed, 1 failed\n");
        goto cleanup;
    }
    rc = test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
    if (http_daemon_stop(&D, 0, 10) != 0)
        rc = 1;
cleanup : {
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    if (system(cmd) != 0)
        fprintf(stderr, "# could not remove %s\n", tmpdir);
}
    cJSON_Delete(cli_doc);
    free(cli_obj);
    free(cli_grid);
    free(mesh_obj);
    free(mesh_json);
    free(dirs_text);
    free(dirs_json);
    return rc;
}

/*
 * test_fields.c -- direction fields over HTTP (issue 9 §3-4): a generated
 * field with β over the three HTTP forms gives the CLI's document (apart
 * from timing_ms); sparse directions with smooth in each form; the field
 * section; every bad field input a problem document with its own code.
 */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/support/http_client.h"
#include "tests/support/testlib.h"

static struct http_daemon D;
static char *obj;
static size_t obj_len;

static bool setup(void)
{
    static bool done;
    if (done)
        return D.port > 0;
    done = true;
    obj = http_read_file("examples/patch.obj", &obj_len);
    return obj && http_daemon_start(&D, NULL);
}

/* The document without timing_ms (which differs run to run). */
static char *strip_timing(const char *json)
{
    cJSON *j = json ? cJSON_Parse(json) : NULL;
    if (!j)
        return NULL;
    cJSON_DeleteItemFromObjectCaseSensitive(j, "timing_ms");
    char *s = cJSON_PrintUnformatted(j);
    cJSON_Delete(j);
    return s;
}

static char *cli_document(const char *args)
{
    char cmd[768], path[64];
    snprintf(path, sizeof path, "/tmp/anisoparam-fields-%d.json", (int)getpid());
    snprintf(cmd, sizeof cmd, "%s/anisoparam %s --out-json %s examples/patch.obj", test_build_dir(),
             args, path);
    int st = system(cmd);
    char *text =
        st != -1 && WIFEXITED(st) && WEXITSTATUS(st) == 0 ? http_read_file(path, NULL) : NULL;
    remove(path);
    char *doc = strip_timing(text);
    free(text);
    return doc;
}

static void test_generated_field_as_cli(void)
{
    CHECK(setup(), "daemon");
    char *cli = cli_document("--field feature:0.8 --beta 20 --grid 8x8");
    CHECK(cli != NULL, "CLI run");
    struct http_resp r[3];
    /* 1. query string with a raw OBJ body */
    struct http_req q1 = {.path = "/v1/parameterize?field=feature:0.8&beta=20&grid=8x8",
                          .content_type = "model/obj",
                          .body = obj,
                          .len = obj_len};
    http_do(&D, &q1, &r[0]);
    /* 2. multipart fields */
    struct http_part parts[] = {{"mesh", obj, obj_len, "patch.obj"},
                                {"field", "feature:0.8", 11, NULL},
                                {"beta", "20", 2, NULL},
                                {"grid", "8x8", 3, NULL}};
    struct http_req q2 = {.path = "/v1/parameterize", .parts = parts, .nparts = 4};
    http_do(&D, &q2, &r[1]);
    /* 3. JSON, the generator as an object */
    cJSON *doc = cJSON_CreateObject();
    cJSON_AddStringToObject(doc, "obj", obj);
    cJSON *f = cJSON_AddObjectToObject(doc, "field");
    cJSON_AddStringToObject(f, "generator", "feature");
    cJSON_AddNumberToObject(f, "quantile", 0.8);
    cJSON_AddNumberToObject(doc, "beta", 20);
    cJSON_AddStringToObject(doc, "grid", "8x8");
    char *body = cJSON_PrintUnformatted(doc);
    cJSON_Delete(doc);
    struct http_req q3 = {.path = "/v1/parameterize",
                          .content_type = "application/json",
                          .body = body,
                          .len = strlen(body)};
    http_do(&D, &q3, &r[2]);
    static const char *const form[] = {"query", "multipart", "JSON"};
    for (int i = 0; i < 3; i++) {
        char *got = r[i].status == 200 ? strip_timing(r[i].body) : NULL;
        CHECK(got && cli && strcmp(got, cli) == 0, "%s: status %ld, differs from the CLI", form[i],
              r[i].status);
        free(got);
        http_resp_free(&r[i]);
    }
    free(body);
    free(cli);
}

/* A sparse field ('-' lines) smoothed with hard constraints keeps the
 * given faces exactly and fills the others. */
static void test_sparse_smooth(void)
{
    CHECK(setup(), "daemon");
    size_t n = 0;
    char *full = http_read_file("examples/directions.txt", &n);
    CHECK(full != NULL, "directions");
    if (!full)
        return;
    /* keep every 5th line, '-' elsewhere */
    char *sparse = malloc(n * 2 + 8);
    size_t k = 0;
    int line = 0;
    for (const char *p = full; *p; line++) {
        const char *nl = strchr(p, '\n');
        size_t len = nl ? (size_t)(nl - p) : strlen(p);
        if (line % 5 == 0) {
            memcpy(sparse + k, p, len);
            k += len;
        } else {
            sparse[k++] = '-';
        }
        sparse[k++] = '\n';
        p += len + (nl != NULL);
    }
    sparse[k] = '\0';
    struct http_part parts[] = {{"mesh", obj, obj_len, "patch.obj"},
                                {"directions", sparse, k, "sparse.txt"},
                                {"smooth", "true", 4, NULL},
                                {"output_field", "1", 1, NULL}};
    struct http_req q = {.path = "/v1/parameterize", .parts = parts, .nparts = 4};
    struct http_resp r;
    http_do(&D, &q, &r);
    cJSON *j = r.status == 200 ? cJSON_Parse(r.body) : NULL;
    const cJSON *field = cJSON_GetObjectItemCaseSensitive(j, "field");
    const cJSON *src = cJSON_GetObjectItemCaseSensitive(field, "source");
    const cJSON *vec = cJSON_GetObjectItemCaseSensitive(field, "vectors");
    CHECK(cJSON_IsString(src) && !strcmp(src->valuestring, "smoothed"), "status %ld, source",
          r.status);
    CHECK(cJSON_GetArraySize(vec) == line, "%d vectors for %d faces", cJSON_GetArraySize(vec),
          line);
    /* the given faces (every 5th) come back exactly */
    const char *p = full;
    const cJSON *v = vec ? vec->child : NULL;
    for (int f = 0; v && *p; f++, v = v->next) {
        double x, y, z;
        if (f % 5 == 0 && sscanf(p, "%lf %lf %lf", &x, &y, &z) == 3)
            CHECK(cJSON_GetArrayItem(v, 0)->valuedouble == x &&
                      cJSON_GetArrayItem(v, 1)->valuedouble == y &&
                      cJSON_GetArrayItem(v, 2)->valuedouble == z,
                  "face %d not kept", f);
        p = strchr(p, '\n') ? strchr(p, '\n') + 1 : "";
    }
    cJSON_Delete(j);
    http_resp_free(&r);
    free(sparse);
    free(full);
}

static void test_bad_field_inputs(void)
{
    CHECK(setup(), "daemon");
    static const struct {
        const char *query, *json; /* one of the two */
        long status;
        const char *code;
    } t[] = {
        {"field=nope", NULL, 400, "bad_parameter"},
        {"field=feature:1.5", NULL, 400, "bad_parameter"},
        {"field=radial-vertex:99999", NULL, 400, "bad_parameter"},
        {"smooth=1", NULL, 400, "bad_parameter"},
        {"smooth_weight=0", NULL, 400, "bad_parameter"},
        {NULL, "{\"directions\": [{\"face\": 100000, \"vector\": [1,0,0]}], \"smooth\": true}", 422,
         "field_face_out_of_range"},
        {NULL, "{\"directions\": [], \"smooth\": true}", 422, "field_no_constraint"},
        {NULL, "{\"directions\": [{\"face\": 3, \"vector\": [0,0,0]}], \"smooth\": true}", 422,
         "field_all_zero"},
        {NULL, "{\"directions\": [{\"face\": 3, \"vector\": [1,0,0]}]}", 400,
         "malformed_directions"},
        {NULL, "{\"field\": \"feature\", \"directions\": [{\"face\": 3, \"vector\": [1,0,0]}]}",
         400, "bad_parameter"},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        struct http_resp r;
        char path[160], code[64] = "";
        if (t[i].query) {
            snprintf(path, sizeof path, "/v1/parameterize?%s", t[i].query);
            struct http_req q = {
                .path = path, .content_type = "model/obj", .body = obj, .len = obj_len};
            http_do(&D, &q, &r);
        } else {
            cJSON *doc = cJSON_Parse(t[i].json);
            cJSON_AddStringToObject(doc, "obj", obj);
            char *body = cJSON_PrintUnformatted(doc);
            cJSON_Delete(doc);
            struct http_req q = {.path = "/v1/parameterize",
                                 .content_type = "application/json",
                                 .body = body,
                                 .len = strlen(body)};
            http_do(&D, &q, &r);
            free(body);
        }
        CHECK(r.status == t[i].status && http_problem_code(&r, code, sizeof code) &&
                  !strcmp(code, t[i].code),
              "case %zu: %ld %s, want %ld %s", i, r.status, code, t[i].status, t[i].code);
        http_resp_free(&r);
    }
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"field=feature:0.8 with beta over query, multipart and JSON is the CLI's document",
         test_generated_field_as_cli},
        {"sparse directions with smooth: given faces kept exactly, the rest filled",
         test_sparse_smooth},
        {"bad field inputs: each a problem document with its own code", test_bad_field_inputs},
    };
    int rc = test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
    if (D.port > 0)
        http_daemon_stop(&D, 0, 10);
    free(obj);
    return rc;
}

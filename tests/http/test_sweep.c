/*
 * test_sweep.c -- β sweeps and beta=auto over HTTP (issue 10 §2-3): the
 * list in the query string, a multipart field and a JSON array, and "auto"
 * in each, give the CLI's document for the same request (apart from
 * timing_ms).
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

static char *strip_timing(const char *json)
{
    cJSON *j = json ? cJSON_Parse(json) : NULL;
    cJSON_DeleteItemFromObjectCaseSensitive(j, "timing_ms");
    char *s = j ? cJSON_PrintUnformatted(j) : NULL;
    cJSON_Delete(j);
    return s;
}

static char *cli_document(const char *beta)
{
    char cmd[512], path[64];
    snprintf(path, sizeof path, "/tmp/anisoparam-sweep-%d.json", (int)getpid());
    snprintf(cmd, sizeof cmd, "%s/anisoparam --beta %s --grid 10x10 --out-json %s %s",
             test_build_dir(), beta, path, "examples/patch.obj");
    int st = system(cmd);
    char *text = st == 0 ? http_read_file(path, NULL) : NULL;
    remove(path);
    char *doc = strip_timing(text);
    free(text);
    return doc;
}

/* beta as the three forms spell it: query and field text, and JSON. */
static void check_forms(const char *text, const char *json)
{
    char *cli = cli_document(text);
    CHECK(cli != NULL, "CLI --beta %s", text);
    char path[128], body[128];
    struct http_resp r[3];
    snprintf(path, sizeof path, "/v1/parameterize?beta=%s&grid=10x10", text);
    struct http_req q1 = {.path = path, .content_type = "model/obj", .body = obj, .len = obj_len};
    http_do(&D, &q1, &r[0]);
    struct http_part parts[] = {{"mesh", obj, obj_len, "patch.obj"},
                                {"beta", text, strlen(text), NULL},
                                {"grid", "10x10", 5, NULL}};
    struct http_req q2 = {.path = "/v1/parameterize", .parts = parts, .nparts = 3};
    http_do(&D, &q2, &r[1]);
    snprintf(body, sizeof body, "{\"beta\": %s, \"grid\": [10, 10]}", json);
    struct http_part pj[] = {{"mesh", obj, obj_len, "patch.obj"},
                             {"params", body, strlen(body), NULL}};
    struct http_req q3 = {.path = "/v1/parameterize", .parts = pj, .nparts = 2};
    http_do(&D, &q3, &r[2]);
    static const char *const form[] = {"query", "multipart field", "JSON params part"};
    for (int i = 0; i < 3; i++) {
        char *got = r[i].status == 200 ? strip_timing(r[i].body) : NULL;
        CHECK(got && cli && !strcmp(got, cli), "beta %s, %s: status %ld, differs from the CLI",
              text, form[i], r[i].status);
        free(got);
        http_resp_free(&r[i]);
    }
    free(cli);
}

static void test_sweep_forms(void)
{
    CHECK(setup(), "daemon");
    check_forms("0,10,100", "[0, 10, 100]");
}

static void test_auto_forms(void)
{
    CHECK(setup(), "daemon");
    check_forms("auto", "\"auto\"");
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"beta=0,10,100 over query, multipart and JSON is the CLI's document", test_sweep_forms},
        {"beta=auto over query, multipart and JSON is the CLI's document", test_auto_forms},
    };
    int rc = test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
    if (D.port > 0)
        http_daemon_stop(&D, 0, 10);
    free(obj);
    return rc;
}

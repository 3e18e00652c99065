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
#include "tests/support/http_docs.h"
#include "tests/support/testlib.h"

static struct http_daemon D;
static char *obj;
static size_t obj_len;

static bool setup(void)
{
    return http_example_setup(&D, &obj, &obj_len);
}

/* beta as the three forms spell it: query and field text, and JSON. */
static void check_forms(const char *text, const char *json)
{
    char args[64];
    snprintf(args, sizeof args, "--beta %s --grid 10x10", text);
    char *cli = http_cli_document(args, "examples/patch.obj");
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
        char *got = r[i].status == 200 ? http_doc_without_timing(r[i].body) : NULL;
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

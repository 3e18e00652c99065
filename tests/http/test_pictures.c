/*
 * test_pictures.c -- pictures over HTTP (issue 11 §1): Accept: image/png and
 * image/svg+xml on POST /v1/parameterize with ?picture=&size=&color=&view=,
 * the same bytes as the CLI's --out-png / --out-svg for the same request,
 * and a picture the request cannot give refused before the solve.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/support/http_client.h"
#include "tests/support/testlib.h"

static struct http_daemon D;
static char *obj, *dirs;
static size_t obj_len, dirs_len;

static bool setup(void)
{
    static bool done;
    if (done)
        return D.port > 0;
    done = true;
    obj = http_read_file("examples/patch.obj", &obj_len);
    dirs = http_read_file("examples/directions.txt", &dirs_len);
    return obj && dirs && http_daemon_start(&D, NULL);
}

/* POSTs patch.obj with its directions (multipart) and query, Accept accept. */
static void post(const char *query, const char *accept, struct http_resp *r)
{
    char path[256];
    snprintf(path, sizeof path, "/v1/parameterize?%s", query);
    struct http_part parts[] = {{"mesh", obj, obj_len, "patch.obj"},
                                {"directions", dirs, dirs_len, "directions.txt"},
                                {"beta", "30", 2, NULL}};
    struct http_req q = {.path = path, .accept = accept, .parts = parts, .nparts = 3};
    http_do(&D, &q, r);
}

/* Width and height from a PNG's IHDR chunk, or false. */
static bool png_size(const struct http_resp *r, int *w, int *h)
{
    const unsigned char *p = (const unsigned char *)r->body;
    if (r->len < 24 || memcmp(p, "\x89PNG\r\n\x1a\n", 8) != 0 || memcmp(p + 12, "IHDR", 4) != 0)
        return false;
    *w = (p[16] << 24) | (p[17] << 16) | (p[18] << 8) | p[19];
    *h = (p[20] << 24) | (p[21] << 16) | (p[22] << 8) | p[23];
    return true;
}

static void test_png_by_accept(void)
{
    CHECK(setup(), "daemon");
    static const char *const pictures[] = {"uv", "texture", "field"};
    for (int i = 0; i < 3; i++) {
        char query[96];
        struct http_resp r;
        int w = 0, h = 0;
        snprintf(query, sizeof query, "picture=%s&size=240&color=stretch", pictures[i]);
        post(query, "image/png", &r);
        CHECK(r.status == 200 && !strcmp(r.content_type, "image/png"), "%s: %ld %s", pictures[i],
              r.status, r.content_type);
        CHECK(png_size(&r, &w, &h) && (w > h ? w : h) == 240, "%s: PNG %dx%d", pictures[i], w, h);
        http_resp_free(&r);
    }
}

static void test_svg_by_accept(void)
{
    CHECK(setup(), "daemon");
    struct http_resp r;
    post("picture=grid&grid=16x16&size=300", "image/svg+xml", &r);
    CHECK(r.status == 200 && !strcmp(r.content_type, "image/svg+xml"), "%ld %s", r.status,
          r.content_type);
    CHECK(r.body && strstr(r.body, "<svg") && strstr(r.body, "id=\"grid\"") &&
              strstr(r.body, "</svg>"),
          "an SVG with the grid group");
    http_resp_free(&r);
    /* ?output=picture with an Accept of any image type: the first picture format. */
    post("output=picture&view=0,0,1", "image/*", &r);
    CHECK(r.status == 200 && !strncmp(r.content_type, "image/", 6), "%ld %s", r.status,
          r.content_type);
    http_resp_free(&r);
}

/* The CLI's --out-svg with the same parameters writes the same bytes. */
static void test_same_as_cli(void)
{
    CHECK(setup(), "daemon");
    struct http_resp r;
    post("picture=texture&size=200&view=1,0,1", "image/svg+xml", &r);
    char cmd[512];
    snprintf(cmd, sizeof cmd,
             "%s/anisoparam --directions examples/directions.txt --beta 30 --picture texture "
             "--picture-size 200 --picture-view 1,0,1 --out-svg /tmp/anisoparam-pic-%d.svg "
             "--out-json /dev/null examples/patch.obj",
             test_build_dir(), (int)getpid());
    int st = system(cmd);
    CHECK(st != -1 && WIFEXITED(st) && WEXITSTATUS(st) == 0, "CLI exit %d", st);
    char path[64];
    snprintf(path, sizeof path, "/tmp/anisoparam-pic-%d.svg", (int)getpid());
    size_t n = 0;
    char *cli = http_read_file(path, &n);
    CHECK(cli && r.status == 200 && n == r.len && memcmp(cli, r.body, n) == 0,
          "HTTP (%zu bytes) and CLI (%zu bytes) pictures differ", r.len, n);
    free(cli);
    remove(path);
    http_resp_free(&r);
}

static void test_refused_before_solve(void)
{
    CHECK(setup(), "daemon");
    static const struct {
        const char *query, *accept, *code;
        long status;
    } t[] = {
        {"picture=grid", "image/png", "bad_parameter", 400},
        {"picture=nope", "image/png", "bad_parameter", 400},
        {"picture=uv&size=10", "image/png", "bad_parameter", 400},
        {"picture=uv&view=0,0,0", "image/svg+xml", "bad_parameter", 400},
        {"output=picture", "application/json", "not_acceptable", 406},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        struct http_resp r;
        char code[64] = "";
        post(t[i].query, t[i].accept, &r);
        CHECK(r.status == t[i].status && http_problem_code(&r, code, sizeof code) &&
                  !strcmp(code, t[i].code),
              "%s: %ld %s", t[i].query, r.status, code);
        http_resp_free(&r);
    }
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"Accept: image/png answers a PNG of the asked size for each picture", test_png_by_accept},
        {"Accept: image/svg+xml answers an SVG; output=picture with image/*", test_svg_by_accept},
        {"the daemon's picture is the CLI's, byte for byte", test_same_as_cli},
        {"a picture the request cannot give is refused before the solve",
         test_refused_before_solve},
    };
    int rc = test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
    if (D.port > 0)
        http_daemon_stop(&D, 0, 10);
    free(obj);
    free(dirs);
    return rc;
}

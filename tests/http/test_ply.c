/*
 * test_ply.c -- binary PLY over HTTP and the CLI (issue 12 §3): a binary PLY
 * body (Content-Type model/x-ply) or multipart part, NUL bytes and all, gives
 * the same document as the OBJ of the same mesh; Accept: model/x-ply and
 * ?format=ply answer the mesh with u, v vertex properties, which read back
 * to the document's uv; the CLI's --out-ply writes the same bytes.
 */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "api/mesh_io.h"
#include "tests/support/http_client.h"
#include "tests/support/testlib.h"

static struct http_daemon D;
static char *obj;
static size_t obj_len;
static struct api_buf ply; /* the same mesh as binary PLY */

static bool setup(void)
{
    static bool done;
    if (done)
        return D.port > 0;
    done = true;
    struct api_mesh m = {0, 0, NULL, NULL};
    struct api_error e;
    obj = http_read_file("examples/patch.obj", &obj_len);
    if (!obj || !api_mesh_read_obj(obj, obj_len, &m, &e))
        return false;
    double *uv = calloc(2 * (size_t)m.nv, sizeof *uv);
    struct ap_mesh view = api_mesh_view(&m);
    api_buf_init(&ply);
    api_ply_write_uv(&view, uv, API_PLY_BINARY_LE, &ply);
    free(uv);
    api_mesh_free(&m);
    return !ply.failed && memchr(ply.data, 0, ply.len) && http_daemon_start(&D, NULL);
}

static char *without_timing(const char *json)
{
    cJSON *j = json ? cJSON_Parse(json) : NULL;
    cJSON_DeleteItemFromObjectCaseSensitive(j, "timing_ms");
    char *s = j ? cJSON_PrintUnformatted(j) : NULL;
    cJSON_Delete(j);
    return s;
}

static void test_ply_in(void)
{
    CHECK(setup(), "daemon and a binary PLY with NUL bytes");
    struct http_resp a, b, c;
    struct http_req qo = {.path = "/v1/parameterize?beta=3&grid=8x8",
                          .content_type = "model/obj",
                          .body = obj,
                          .len = obj_len};
    struct http_req qp = {.path = "/v1/parameterize?beta=3&grid=8x8",
                          .content_type = "model/x-ply",
                          .body = ply.data,
                          .len = ply.len};
    struct http_part parts[] = {
        {"mesh", ply.data, ply.len, "patch.ply"}, {"beta", "3", 1, NULL}, {"grid", "8x8", 3, NULL}};
    struct http_req qm = {.path = "/v1/parameterize", .parts = parts, .nparts = 3};
    http_do(&D, &qo, &a);
    http_do(&D, &qp, &b);
    http_do(&D, &qm, &c);
    char *da = without_timing(a.body), *db = without_timing(b.body), *dc = without_timing(c.body);
    CHECK(a.status == 200 && b.status == 200 && c.status == 200, "%ld %ld %ld", a.status, b.status,
          c.status);
    CHECK(da && db && !strcmp(da, db), "PLY body and OBJ body give different documents");
    CHECK(da && dc && !strcmp(da, dc), "PLY part and OBJ body give different documents");
    free(da);
    free(db);
    free(dc);
    http_resp_free(&a);
    http_resp_free(&b);
    http_resp_free(&c);
}

/* The PLY answer's u, v are the document's uv, bit for bit. */
static void check_ply_answer(const struct http_resp *r, const cJSON *uv)
{
    struct api_mesh back = {0, 0, NULL, NULL};
    struct api_error e;
    CHECK(r->status == 200 && !strcmp(r->content_type, "model/x-ply"), "%ld %s", r->status,
          r->content_type);
    CHECK(r->len > 3 && !memcmp(r->body, "ply", 3), "a PLY answer");
    bool ok = r->len > 3 && api_mesh_read_ply(r->body, r->len, &back, &e);
    CHECK(ok && back.nv == cJSON_GetArraySize(uv), "reads back: %s", ok ? "" : e.detail);
    api_mesh_free(&back);
    /* u, v follow x, y, z as doubles in the vertex records (api/ply_writer.c) */
    const char *end = r->body ? strstr(r->body, "end_header\n") : NULL;
    if (!end || !uv)
        return;
    const unsigned char *p = (const unsigned char *)end + strlen("end_header\n");
    int i = 0;
    for (const cJSON *t = uv->child; t; t = t->next, i++) {
        double u, v;
        memcpy(&u, p + 40 * (size_t)i + 24, 8);
        memcpy(&v, p + 40 * (size_t)i + 32, 8);
        if (u != cJSON_GetArrayItem(t, 0)->valuedouble ||
            v != cJSON_GetArrayItem(t, 1)->valuedouble) {
            CHECK(false, "vertex %d: (%g, %g) in the PLY", i, u, v);
            break;
        }
    }
}

static void test_ply_out(void)
{
    CHECK(setup(), "daemon");
    struct http_resp j, a, b;
    struct http_req qj = {.path = "/v1/parameterize?beta=3",
                          .content_type = "model/obj",
                          .body = obj,
                          .len = obj_len};
    struct http_req qa = qj, qb = qj;
    qa.accept = "model/x-ply";
    qb.path = "/v1/parameterize?beta=3&format=ply";
    http_do(&D, &qj, &j);
    http_do(&D, &qa, &a);
    http_do(&D, &qb, &b);
    cJSON *doc = j.status == 200 ? cJSON_Parse(j.body) : NULL;
    const cJSON *uv = cJSON_GetObjectItemCaseSensitive(doc, "uv");
    check_ply_answer(&a, uv);
    check_ply_answer(&b, uv);
    CHECK(a.len == b.len && a.len > 0 && !memcmp(a.body, b.body, a.len),
          "Accept and ?format=ply differ");
    /* the CLI's --out-ply */
    char cmd[512], path[64];
    snprintf(path, sizeof path, "/tmp/anisoparam-ply-%d.ply", (int)getpid());
    snprintf(cmd, sizeof cmd, "%s/anisoparam --beta 3 --out-ply %s --out-json /dev/null %s",
             test_build_dir(), path, "examples/patch.obj");
    int st = system(cmd);
    size_t n = 0;
    char *cli = st == 0 ? http_read_file(path, &n) : NULL;
    CHECK(cli && n == a.len && !memcmp(cli, a.body, n), "CLI --out-ply (%zu bytes) differs", n);
    free(cli);
    remove(path);
    cJSON_Delete(doc);
    http_resp_free(&j);
    http_resp_free(&a);
    http_resp_free(&b);
}

static void test_ply_refused(void)
{
    CHECK(setup(), "daemon");
    static const char bad[] = "ply\nformat binary_little_endian 1.0\nelement vertex 2147483647\n"
                              "property float x\nproperty float y\nproperty float z\n"
                              "end_header\n\x01\x02";
    struct http_req q = {.path = "/v1/parameterize",
                         .content_type = "model/x-ply",
                         .body = bad,
                         .len = sizeof bad - 1};
    struct http_resp r;
    char code[64] = "";
    http_do(&D, &q, &r);
    CHECK(r.status == 400 && http_problem_code(&r, code, sizeof code) &&
              !strcmp(code, "malformed_ply"),
          "a header promising 2^31 vertices: %ld %s", r.status, code);
    http_resp_free(&r);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"a binary PLY body or part is read like the OBJ of the same mesh", test_ply_in},
        {"Accept: model/x-ply and ?format=ply answer u, v = the document's uv; the CLI's too",
         test_ply_out},
        {"a PLY header promising more than its bytes is 400 malformed_ply", test_ply_refused},
    };
    int rc = test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
    if (D.port > 0)
        http_daemon_stop(&D, 0, 10);
    free(obj);
    api_buf_free(&ply);
    return rc;
}

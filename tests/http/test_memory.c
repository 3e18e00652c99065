/*
 * test_memory.c -- bounded memory over real sockets, the daemon's peak read
 * from /proc/<pid>/status (VmHWM): a JSON mesh costs a few times its body
 * and one past --max-vertices is refused as soon as its arrays pass it;
 * JSON with content after its value or a member twice is malformed_json;
 * --max-memory refuses a job that can never fit (413) and one that does not
 * fit now (503 + Retry-After, for a body and for a job); announced bodies
 * that are never sent cost nothing; --max-response refuses a huge grid
 * before solving. And the content codings: gzip bodies (plain, multipart),
 * gzip answers, a zip bomb (413), a truncated stream (400), an unknown
 * coding (415).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "api/gzip.h"
#include "tests/support/http_client.h"
#include "tests/support/testlib.h"

#define T  "/v1/parameterize"
#define MB (1024.0 * 1024.0)

/* Under AddressSanitizer (make sanitize) the daemon's resident memory is
 * its shadow and quarantine: the peaks are checked in plain builds only. */
#if defined(__SANITIZE_ADDRESS__)
#define RSS_CHECKED 0
#else
#define RSS_CHECKED 1
#endif

static char *tiny;
static size_t tiny_len;

/* VmHWM or VmRSS of the daemon, bytes (-1 if unreadable). */
static double proc_kb(const struct http_daemon *d, const char *key)
{
    char path[64], line[256];
    double v = -1;
    snprintf(path, sizeof path, "/proc/%d/status", (int)d->pid);
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    while (fgets(line, sizeof line, f))
        if (!strncmp(line, key, strlen(key)))
            v = atof(line + strlen(key) + 1) * 1024;
    fclose(f);
    return v;
}

static bool start(struct http_daemon *d, const char *const *args)
{
    bool ok = http_daemon_start(d, args);
    CHECK(ok, "the daemon did not start");
    return ok;
}

static long post(const struct http_daemon *d, const char *path, const char *ctype, const char *body,
                 size_t len, struct http_resp *r)
{
    struct http_req q = {.path = path, .content_type = ctype, .body = body, .len = len};
    http_do(d, &q, r);
    return r->status;
}

static bool has_code(const struct http_resp *r, const char *want)
{
    char code[64] = "";
    return http_problem_code(r, code, sizeof code) && !strcmp(code, want);
}

/* A JSON request of n vertices and n faces [0,1,2]: the arrays are read in
 * full (the mesh is refused later, or by a query parameter). */
static char *json_mesh(long n, size_t *len)
{
    size_t cap = (size_t)n * 60 + 64, k = 0;
    char *s = malloc(cap);
    k += (size_t)snprintf(s + k, cap - k, "{\"mesh\":{\"vertices\":[");
    for (long i = 0; i < n; i++)
        k += (size_t)snprintf(s + k, cap - k, "%s[0.%06ld1,0.%06ld2,0.%06ld3]", i ? "," : "", i, i,
                              i);
    k += (size_t)snprintf(s + k, cap - k, "],\"faces\":[");
    for (long i = 0; i < n; i++)
        k += (size_t)snprintf(s + k, cap - k, "%s[0,1,2]", i ? "," : "");
    k += (size_t)snprintf(s + k, cap - k, "]}}");
    *len = k;
    return s;
}

static void test_json_mesh_costs_few_times_its_body(void)
{
    struct http_daemon d;
    const char *args[] = {"--max-body", "64M", "--max-vertices", "0", NULL};
    if (!start(&d, args))
        return;
    size_t len;
    char *body = json_mesh(400000, &len); /* about 14 MB */
    double idle = proc_kb(&d, "VmHWM");
    struct http_resp r;
    /* beta=x is refused after the body has been read: the arrays in full. */
    long st = post(&d, T "?beta=x", "application/json", body, len, &r);
    double peak = proc_kb(&d, "VmHWM");
    CHECK(st == 400 && has_code(&r, "bad_parameter"), "status %ld: %.200s", st, r.body);
    CHECK(!RSS_CHECKED || peak - idle < 3.0 * (double)len,
          "a %.1f MB JSON body took %.1f MB (a cJSON tree: ~12x)", (double)len / MB,
          (peak - idle) / MB);
    http_resp_free(&r);
    free(body);
    http_daemon_stop(&d, 0, 10);
}

static void test_json_past_vertex_limit_is_refused_early(void)
{
    struct http_daemon d;
    const char *args[] = {"--max-body", "64M", "--max-vertices", "1000", NULL};
    if (!start(&d, args))
        return;
    size_t len;
    char *body = json_mesh(400000, &len);
    double idle = proc_kb(&d, "VmHWM");
    struct http_resp r;
    long st = post(&d, T, "application/json", body, len, &r);
    double peak = proc_kb(&d, "VmHWM");
    CHECK(st == 413 && has_code(&r, "too_many_vertices"), "status %ld: %.200s", st, r.body);
    /* The body is held; the mesh past 1000 vertices is never built. */
    CHECK(!RSS_CHECKED || peak - idle < 1.6 * (double)len,
          "a %.1f MB body over the limit took %.1f MB", (double)len / MB, (peak - idle) / MB);
    http_resp_free(&r);
    /* Faces count too: more triangles than a disk of 1000 vertices has. */
    size_t n = 0, cap = 3000 * 10 + 64;
    char *faces = malloc(cap);
    n += (size_t)snprintf(faces, cap, "{\"mesh\":{\"faces\":[");
    for (int i = 0; i < 2500; i++)
        n += (size_t)snprintf(faces + n, cap - n, "%s[0,1,2]", i ? "," : "");
    n += (size_t)snprintf(faces + n, cap - n, "],\"vertices\":[]}}");
    st = post(&d, T, "application/json", faces, n, &r);
    CHECK(st == 413 && has_code(&r, "too_many_vertices"), "faces: status %ld: %.200s", st, r.body);
    http_resp_free(&r);
    free(faces);
    free(body);
    http_daemon_stop(&d, 0, 10);
}

static void test_trailing_content_and_duplicates_are_malformed(void)
{
    static const char *const bad[] = {
        "{\"obj\":\"v 0 0 0\"} x",
        "{\"obj\":\"v 0 0 0\"}{}",
        "{\"mesh\":{\"vertices\":[[0,0,0]],\"faces\":[[0,0,0]]}} []",
        "{\"beta\":1,\"beta\":2,\"obj\":\"v 0 0 0\"}",
        "{\"mesh\":{\"vertices\":[[0,0,0]],\"vertices\":[[0,0,0]],\"faces\":[]}}",
        "{\"mesh\":{\"vertices\":[],\"faces\":[],\"faces\":[]}}",
        "{\"field\":{\"generator\":\"constant\",\"generator\":\"feature\"},\"obj\":\"v 0 0 0\"}",
    };
    struct http_daemon d;
    if (!start(&d, NULL))
        return;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        struct http_resp r;
        long st = post(&d, T, "application/json", bad[i], strlen(bad[i]), &r);
        CHECK(st == 400 && has_code(&r, "malformed_json"), "%s: status %ld: %.200s", bad[i], st,
              r.body);
        http_resp_free(&r);
    }
    http_daemon_stop(&d, 0, 10);
}

/* An n x n vertex grid as OBJ text. */
static char *grid_obj(int n, size_t *len)
{
    size_t cap = (size_t)n * n * 100, k = 0;
    char *s = malloc(cap);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            k += (size_t)snprintf(s + k, cap - k, "v %.6f %.6f %.6f\n", (double)i / (n - 1),
                                  (double)j / (n - 1), 0.05 * sin(i * 0.3) * cos(j * 0.2));
    for (int j = 0; j < n - 1; j++)
        for (int i = 0; i < n - 1; i++) {
            int a = j * n + i + 1, b = a + 1, c = a + n, e = c + 1;
            k += (size_t)snprintf(s + k, cap - k, "f %d %d %d\nf %d %d %d\n", a, b, e, a, e, c);
        }
    *len = k;
    return s;
}

static void test_job_that_never_fits_is_413(void)
{
    struct http_daemon d;
    const char *args[] = {"--max-memory", "20M", NULL};
    if (!start(&d, args))
        return;
    size_t len;
    char *obj = grid_obj(100, &len); /* 10k vertices: about 24 MB estimated */
    struct http_resp r;
    long st = post(&d, T, "model/obj", obj, len, &r);
    CHECK(st == 413 && has_code(&r, "job_too_large"), "status %ld: %.200s", st, r.body);
    http_resp_free(&r);
    /* A body larger than --max-memory: refused before it is sent. */
    char *big = calloc(1, 24u << 20);
    st = post(&d, T, "model/obj", big, 24u << 20, &r);
    CHECK(st == 413 && has_code(&r, "job_too_large"), "body: status %ld: %.200s", st, r.body);
    CHECK(r.uploaded < (8 << 20), "the client uploaded %lld bytes first", r.uploaded);
    http_resp_free(&r);
    /* A small job still fits. */
    st = post(&d, T, "model/obj", tiny, tiny_len, &r);
    CHECK(st == 200, "tiny: status %ld: %.200s", st, r.body);
    http_resp_free(&r);
    free(big);
    free(obj);
    http_daemon_stop(&d, 0, 10);
}

/* A raw connection that announces `announced` bytes and sends `sent`. */
static int hold_body(int port, size_t announced, size_t sent)
{
    char head[256];
    int fd = http_raw_connect(port);
    if (fd < 0)
        return -1;
    int n = snprintf(head, sizeof head,
                     "POST " T " HTTP/1.1\r\nHost: x\r\nContent-Type: model/obj\r\n"
                     "Content-Length: %zu\r\n\r\n",
                     announced);
    http_raw_send(fd, head, (size_t)n);
    char *zeros = calloc(1, sent ? sent : 1);
    if (sent)
        http_raw_send(fd, zeros, sent);
    free(zeros);
    return fd;
}

static void test_job_that_does_not_fit_now_is_503(void)
{
    struct http_daemon d;
    const char *args[] = {"--max-memory", "64M", "--memory-wait", "0.2", NULL};
    if (!start(&d, args))
        return;
    size_t len;
    char *obj = grid_obj(100, &len); /* about 24 MB estimated */
    struct http_resp r;
    long st = post(&d, T, "model/obj", obj, len, &r);
    CHECK(st == 200, "alone: status %ld: %.200s", st, r.body);
    http_resp_free(&r);
    /* A body being received holds 48 MB of the 64. */
    int fd = hold_body(d.port, 48u << 20, 44u << 20);
    CHECK(fd >= 0, "no connection");
    http_sleep_ms(300); /* the daemon reads what was sent */
    st = post(&d, T, "model/obj", obj, len, &r);
    CHECK(st == 503 && has_code(&r, "out_of_memory") && atoi(r.retry_after) >= 1,
          "job: status %ld, Retry-After '%s': %.200s", st, r.retry_after, r.body);
    http_resp_free(&r);
    char *body = calloc(1, 20u << 20); /* more than the 16 MB left: before it is sent */
    st = post(&d, T, "model/obj", body, 20u << 20, &r);
    CHECK(st == 503 && has_code(&r, "out_of_memory") && atoi(r.retry_after) >= 1,
          "body: status %ld, Retry-After '%s': %.200s", st, r.retry_after, r.body);
    http_resp_free(&r);
    close(fd); /* gives the 48 MB back */
    http_sleep_ms(300);
    st = post(&d, T, "model/obj", obj, len, &r);
    CHECK(st == 200, "after: status %ld: %.200s", st, r.body);
    http_resp_free(&r);
    free(body);
    free(obj);
    http_daemon_stop(&d, 0, 10);
}

static void test_announced_bodies_cost_nothing(void)
{
    struct http_daemon d;
    enum { CONNS = 24 };
    int fds[CONNS];
    const char *args[] = {"--max-memory", "64M", NULL};
    if (!start(&d, args))
        return;
    double idle = proc_kb(&d, "VmHWM");
    for (int i = 0; i < CONNS; i++)
        fds[i] = hold_body(d.port, 32u << 20, 100); /* 768 MB announced */
    http_sleep_ms(300);
    struct http_resp r;
    long st = post(&d, T, "model/obj", tiny, tiny_len, &r); /* the budget is not taken */
    CHECK(st == 200, "status %ld: %.200s", st, r.body);
    http_resp_free(&r);
    double peak = proc_kb(&d, "VmHWM");
    CHECK(!RSS_CHECKED || peak - idle < 32 * MB,
          "%d connections announcing 32 MB each took %.1f MB", CONNS, (peak - idle) / MB);
    for (int i = 0; i < CONNS; i++)
        if (fds[i] >= 0)
            close(fds[i]);
    http_daemon_stop(&d, 0, 10);
}

static void test_max_response_refuses_before_solving(void)
{
    static const char doc[] =
        "{\"mesh\":{\"vertices\":[[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0.5,0.5,0.1]],"
        "\"faces\":[[0,1,4],[1,2,4],[2,3,4],[3,0,4]]},\"grid\":[4096,4096]}";
    struct http_daemon d;
    if (!start(&d, NULL)) /* --max-response 1G: the document would be 2 GB */
        return;
    double idle = proc_kb(&d, "VmHWM");
    struct http_resp r;
    long st = post(&d, T, "application/json", doc, sizeof doc - 1, &r);
    CHECK(st == 413 && has_code(&r, "response_too_large"), "status %ld: %.200s", st, r.body);
    CHECK(!RSS_CHECKED || proc_kb(&d, "VmHWM") - idle < 16 * MB, "the refusal took %.1f MB",
          (proc_kb(&d, "VmHWM") - idle) / MB);
    http_resp_free(&r);
    http_daemon_stop(&d, 0, 10);
    const char *small[] = {"--max-response", "4K", NULL};
    if (!start(&d, small))
        return;
    st = post(&d, T "?grid=16x16", "model/obj", tiny, tiny_len, &r); /* 31 KB estimated */
    CHECK(st == 413 && has_code(&r, "response_too_large"), "small: status %ld: %.200s", st, r.body);
    http_resp_free(&r);
    http_daemon_stop(&d, 0, 10);
}

static bool gzip_of(const char *data, size_t len, struct api_buf *out)
{
    struct api_error e;
    api_buf_init(out);
    return api_gzip_compress(data, len, 6, out, &e);
}

static long post_gz(const struct http_daemon *d, const char *ctype, const char *coding,
                    const char *body, size_t len, struct http_resp *r)
{
    struct http_req q = {
        .path = T, .content_type = ctype, .body = body, .len = len, .content_encoding = coding};
    http_do(d, &q, r);
    return r->status;
}

static void test_gzip_request_bodies(void)
{
    struct http_daemon d;
    const char *args[] = {"--max-body", "1M", NULL};
    if (!start(&d, args))
        return;
    struct api_buf gz;
    struct http_resp plain, r;
    post(&d, T, "model/obj", tiny, tiny_len, &plain);
    CHECK(gzip_of(tiny, tiny_len, &gz), "compress");
    long st = post_gz(&d, "model/obj", "gzip", gz.data, gz.len, &r);
    CHECK(st == 200, "gzip: status %ld: %.200s", st, r.body);
    CHECK(strstr(r.body, "\"uv\":") && strstr(plain.body, "\"uv\":"), "no uv");
    /* The same UVs as the plain body (the timings differ). */
    CHECK(!strncmp(strstr(r.body, "\"uv\":"), strstr(plain.body, "\"uv\":"), 200),
          "gzip and plain bodies answer different UVs");
    http_resp_free(&r);
    /* Truncated: 400 malformed_encoding. */
    st = post_gz(&d, "model/obj", "gzip", gz.data, gz.len - 9, &r);
    CHECK(st == 400 && has_code(&r, "malformed_encoding"), "truncated: status %ld: %.200s", st,
          r.body);
    http_resp_free(&r);
    /* An unknown coding: 415. */
    st = post_gz(&d, "model/obj", "br", gz.data, gz.len, &r);
    CHECK(st == 415 && has_code(&r, "unsupported_media_type"), "br: status %ld: %.200s", st,
          r.body);
    http_resp_free(&r);
    api_buf_free(&gz);
    /* A zip bomb: 64 MB of zeros in about 64 KB; --max-body 1M holds the decoded size. */
    char *zeros = calloc(1, 64u << 20);
    CHECK(gzip_of(zeros, 64u << 20, &gz), "compress the bomb");
    free(zeros);
    double idle = proc_kb(&d, "VmHWM");
    st = post_gz(&d, "model/obj", "gzip", gz.data, gz.len, &r);
    CHECK(st == 413 && has_code(&r, "body_too_large"), "bomb: status %ld: %.200s", st, r.body);
    CHECK(!RSS_CHECKED || proc_kb(&d, "VmHWM") - idle < 16 * MB, "the bomb took %.1f MB",
          (proc_kb(&d, "VmHWM") - idle) / MB);
    http_resp_free(&r);
    api_buf_free(&gz);
    http_resp_free(&plain);
    http_daemon_stop(&d, 0, 10);
}

static void test_gzip_multipart_body(void)
{
    struct http_daemon d;
    if (!start(&d, NULL))
        return;
    struct api_buf mp, gz;
    api_buf_init(&mp);
    api_buf_puts(&mp,
                 "--XyZ\r\nContent-Disposition: form-data; name=\"mesh\"; filename=\"m.obj\"\r\n"
                 "Content-Type: application/octet-stream\r\n\r\n");
    api_buf_append(&mp, tiny, tiny_len);
    api_buf_puts(&mp, "\r\n--XyZ\r\nContent-Disposition: form-data; name=\"grid\"\r\n\r\n4x4\r\n"
                      "--XyZ--\r\n");
    CHECK(gzip_of(mp.data, mp.len, &gz), "compress");
    struct http_resp r;
    long st = post_gz(&d, "multipart/form-data; boundary=XyZ", "gzip", gz.data, gz.len, &r);
    CHECK(st == 200 && strstr(r.body, "\"rows\":4"), "status %ld: %.300s", st, r.body);
    http_resp_free(&r);
    api_buf_free(&mp);
    api_buf_free(&gz);
    http_daemon_stop(&d, 0, 10);
}

static void test_gzip_answers(void)
{
    struct http_daemon d;
    if (!start(&d, NULL))
        return;
    struct http_req q = {
        .path = T "?grid=32x32", .content_type = "model/obj", .body = tiny, .len = tiny_len};
    struct http_resp plain, gz;
    http_do(&d, &q, &plain);
    q.accept_gzip = true;
    http_do(&d, &q, &gz);
    CHECK(plain.status == 200 && gz.status == 200, "status %ld, %ld", plain.status, gz.status);
    CHECK(!strcmp(gz.content_encoding, "gzip"), "Content-Encoding '%s'", gz.content_encoding);
    CHECK(plain.content_encoding[0] == '\0', "uncompressed answer with '%s'",
          plain.content_encoding);
    CHECK(strstr(gz.vary, "Accept-Encoding") && strstr(plain.vary, "Accept-Encoding"),
          "Vary '%s' / '%s'", gz.vary, plain.vary);
    CHECK(gz.downloaded * 2 < (long long)gz.len, "%lld bytes on the wire for %zu", gz.downloaded,
          gz.len);
    /* curl decoded it: the same document but for the timings. */
    CHECK(gz.len > 1000 && !strncmp(strstr(gz.body, "\"uv\":"), strstr(plain.body, "\"uv\":"), 500),
          "the decoded answer differs");
    http_resp_free(&plain);
    http_resp_free(&gz);
    /* PNG stays as it is. */
    struct http_req png = {.path = T "?output=picture&format=png&picture_size=64",
                           .content_type = "model/obj",
                           .body = tiny,
                           .len = tiny_len,
                           .accept_gzip = true};
    http_do(&d, &png, &gz);
    CHECK(gz.status == 200 && gz.content_encoding[0] == '\0', "png: status %ld, '%s'", gz.status,
          gz.content_encoding);
    http_resp_free(&gz);
    http_daemon_stop(&d, 0, 10);
}

static const struct test_case cases[] = {
    {"a JSON mesh costs under 3x its body", test_json_mesh_costs_few_times_its_body},
    {"a JSON mesh past --max-vertices is refused while it is read",
     test_json_past_vertex_limit_is_refused_early},
    {"JSON with content after the value or a member twice is malformed_json",
     test_trailing_content_and_duplicates_are_malformed},
    {"a job that can never fit in --max-memory is 413 job_too_large",
     test_job_that_never_fits_is_413},
    {"a job or a body that does not fit now is 503 + Retry-After",
     test_job_that_does_not_fit_now_is_503},
    {"connections announcing big bodies without sending them cost nothing",
     test_announced_bodies_cost_nothing},
    {"a grid whose document would pass --max-response is 413 before solving",
     test_max_response_refuses_before_solving},
    {"gzip bodies decode; truncated 400, bomb 413, br 415", test_gzip_request_bodies},
    {"a gzip-compressed multipart body", test_gzip_multipart_body},
    {"Accept-Encoding: gzip compresses the answer (not PNG)", test_gzip_answers},
};

int main(int argc, char **argv)
{
    tiny = http_read_file("tests/data/http_tiny.obj", &tiny_len);
    if (!tiny) {
        printf("0 passed, 1 failed\n");
        return 1;
    }
    int rc = test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
    free(tiny);
    return rc;
}

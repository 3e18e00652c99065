/*
 * test_framing.c -- strict HTTP framing, over raw sockets (curl would
 * normalize these requests), against one daemon.
 * Properties: a request whose framing two implementations could read
 * differently (Transfer-Encoding with Content-Length, two Content-Length
 * values, an unknown transfer coding) is refused 400 and the connection
 * closed, so a request smuggled after it is never answered; HTTP/1.1
 * without Host is 400; an escape that decodes to NUL or does not decode
 * never routes; too long a URL, too many query arguments (thousands of
 * them: answered, not dropped) or headers are 414/431; a chunk size that
 * never ends is cut off; and every one of these answers, libmicrohttpd's
 * own included (505, malformed lines and chunks, requests past its memory),
 * is a problem document with its code.
 */
#include <cjson/cJSON.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "tests/support/http_client.h"
#include "tests/support/testlib.h"

static struct http_daemon D;
static const char *const daemon_args[] = {
    "--max-body", "64K", "--header-timeout", "2", "--body-min-rate", "1000", "--workers",
    "1",          NULL};

/* An answer read to the end of the connection (or timeout seconds). */
struct answer {
    char *text;
    size_t len;
    bool closed; /* the server closed the connection */
    double seconds;
};

static void read_to_end(int fd, struct answer *a, double timeout)
{
    double t0 = http_now(), until = t0 + timeout;
    size_t cap = 1 << 16;
    a->text = malloc(cap);
    a->len = 0;
    a->closed = false;
    for (;;) {
        int left = (int)((until - http_now()) * 1000);
        struct pollfd p = {fd, POLLIN, 0};
        if (left <= 0 || poll(&p, 1, left) <= 0)
            break;
        if (a->len + 1 >= cap)
            a->text = realloc(a->text, cap *= 2);
        ssize_t k = recv(fd, a->text + a->len, cap - 1 - a->len, 0);
        if (k <= 0) {
            a->closed = true;
            break;
        }
        a->len += (size_t)k;
    }
    a->text[a->len] = '\0';
    a->seconds = http_now() - t0;
}

/* Sends req (n bytes; a send cut short by the server's close is fine) and
 * reads to the end. */
static void exchange(const char *req, size_t n, struct answer *a)
{
    int fd = http_raw_connect(D.port);
    CHECK(fd >= 0, "connect");
    if (fd < 0) {
        memset(a, 0, sizeof *a);
        a->text = calloc(1, 1);
        return;
    }
    http_raw_send(fd, req, n);
    read_to_end(fd, a, 10);
    close(fd);
}

/* Status lines: "HTTP/1.1 " at the start of the text or of a line. */
static int answers_in(const struct answer *a)
{
    int n = 0;
    for (const char *p = a->text; (p = strstr(p, "HTTP/1.1 ")); p++)
        n += p == a->text || p[-1] == '\n';
    return n;
}

/* a is one problem document with this status and code, and closed. */
static void check_problem(const struct answer *a, int status, const char *code, const char *what)
{
    const char *body = strstr(a->text, "\r\n\r\n");
    CHECK(http_raw_status(a->text) == status, "%s: status %d, expected %d: %.120s", what,
          http_raw_status(a->text), status, a->text);
    CHECK(strstr(a->text, "Content-Type: application/problem+json") != NULL && body,
          "%s: not problem+json: %.300s", what, a->text);
    cJSON *doc = body ? cJSON_Parse(body + 4) : NULL;
    const cJSON *c = cJSON_GetObjectItemCaseSensitive(doc, "code");
    const cJSON *st = cJSON_GetObjectItemCaseSensitive(doc, "status");
    CHECK(cJSON_IsString(c) && !strcmp(c->valuestring, code), "%s: code %s, expected %s", what,
          cJSON_IsString(c) ? c->valuestring : "(none)", code);
    CHECK(cJSON_IsNumber(st) && st->valueint == status, "%s: the document's status", what);
    cJSON_Delete(doc);
    CHECK(answers_in(a) == 1, "%s: %d answers", what, answers_in(a));
    CHECK(a->closed, "%s: the connection stayed open", what);
}

static void expect(const char *req, int status, const char *code, const char *what)
{
    struct answer a;
    exchange(req, strlen(req), &a);
    check_problem(&a, status, code, what);
    free(a.text);
}

#define POST_HEAD "POST /v1/parameterize HTTP/1.1\r\nHost: x\r\nContent-Type: model/obj\r\n"
#define SMUGGLED  "GET /livez HTTP/1.1\r\nHost: x\r\n\r\n"

static void test_smuggling(void)
{
    expect(POST_HEAD "Content-Length: 5\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n" SMUGGLED,
           400, "malformed_request", "Transfer-Encoding with Content-Length");
    expect(POST_HEAD "Transfer-Encoding: chunked\r\nContent-Length: 5\r\n\r\n0\r\n\r\n" SMUGGLED,
           400, "malformed_request", "Content-Length after Transfer-Encoding");
    expect(POST_HEAD "Content-Length: 5\r\nContent-Length: 40\r\n\r\nv 0 0" SMUGGLED, 400,
           "malformed_request", "two Content-Length values");
    expect(POST_HEAD "Transfer-Encoding: gzip\r\n\r\n" SMUGGLED, 400, "malformed_request",
           "a transfer coding other than chunked");
    expect(POST_HEAD "Transfer-Encoding: chunked\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n",
           400, "malformed_request", "two Transfer-Encoding headers");
}

static void test_same_length_twice_is_read_once(void)
{
    /* Two equal values are one length (RFC 9110, 8.6): the body is read once
     * and the next request on the connection answered. (Sent after the
     * first answer: libmicrohttpd does not resume pipelined bytes after a
     * suspended request.) */
    const char req[] = POST_HEAD "Content-Length: 3\r\nContent-Length: 3\r\n\r\nabc";
    char out[8192];
    int fd = http_raw_connect(D.port);
    CHECK(fd >= 0 && http_raw_send(fd, req, sizeof req - 1), "send");
    http_raw_read(fd, out, sizeof out, 10);
    int first = http_raw_status(out);
    CHECK(first == 422 && strstr(out, "malformed_request") == NULL, "the POST: %.300s", out);
    CHECK(http_raw_send(fd, SMUGGLED, strlen(SMUGGLED)), "send the next request");
    http_raw_read(fd, out, sizeof out, 10);
    CHECK(http_raw_status(out) == 200, "the next request: %.300s", out);
    close(fd);
}

static void test_host(void)
{
    expect("GET /livez HTTP/1.1\r\n\r\n", 400, "malformed_request", "HTTP/1.1 without Host");
    expect("GET /livez HTTP/1.1\r\nHost: a\r\nHost: b\r\n\r\n", 400, "malformed_request",
           "two Host headers");
    char out[4096];
    const char v10[] = "GET /livez HTTP/1.0\r\n\r\n";
    http_raw(D.port, v10, sizeof v10 - 1, out, sizeof out, 5);
    CHECK(http_raw_status(out) == 200, "HTTP/1.0 without Host: %.80s", out);
}

static void test_escapes(void)
{
    expect("GET /livez%00.html HTTP/1.1\r\nHost: x\r\n\r\n", 400, "malformed_request",
           "/livez%00.html");
    expect("GET /livez?beta=1%00 HTTP/1.1\r\nHost: x\r\n\r\n", 400, "malformed_request",
           "%00 in the query");
    expect("GET /livez%zz HTTP/1.1\r\nHost: x\r\n\r\n", 400, "malformed_request", "%zz");
    expect("GET /livez%4 HTTP/1.1\r\nHost: x\r\n\r\n", 400, "malformed_request", "a cut escape");
    expect("GET /livez%0a HTTP/1.1\r\nHost: x\r\n\r\n", 400, "malformed_request",
           "an escaped line feed");
    char out[4096];
    const char ok[] = "GET /%6civez HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n";
    http_raw(D.port, ok, sizeof ok - 1, out, sizeof out, 5);
    CHECK(http_raw_status(out) == 200, "a valid escape (%%6c = l): %.80s", out);
}

/* "GET /livez?" + n arguments "a=1&..." + the rest of the head. */
static char *many_args(int n, size_t *len)
{
    char *r = malloc((size_t)n * 4 + 128);
    size_t k = (size_t)sprintf(r, "GET /livez?");
    for (int i = 0; i < n; i++)
        k += (size_t)sprintf(r + k, "%sa=1", i ? "&" : "");
    k += (size_t)sprintf(r + k, " HTTP/1.1\r\nHost: x\r\n\r\n");
    *len = k;
    return r;
}

static void test_sizes(void)
{
    const int counts[] = {257, 2000, 20000, 60000};
    for (size_t i = 0; i < sizeof counts / sizeof *counts; i++) {
        size_t n;
        char *req = many_args(counts[i], &n), what[64];
        struct answer a;
        snprintf(what, sizeof what, "%d query arguments", counts[i]);
        exchange(req, n, &a);
        check_problem(&a, 414, "uri_too_long", what);
        free(a.text);
        free(req);
    }
    size_t n;
    char *req = many_args(256, &n);
    struct answer a;
    exchange(req, n, &a);
    CHECK(http_raw_status(a.text) == 200, "256 arguments: %.200s", a.text);
    free(a.text);
    free(req);
}

/* A GET with `fields` header lines "X-n: " + `value` bytes each. */
static char *many_headers(int fields, size_t value, size_t *len)
{
    char *r = malloc((size_t)fields * (value + 16) + 64);
    size_t k = (size_t)sprintf(r, "GET /livez HTTP/1.1\r\nHost: x\r\n");
    for (int i = 0; i < fields; i++) {
        k += (size_t)sprintf(r + k, "X-%d: ", i);
        memset(r + k, 'v', value);
        k += value;
        k += (size_t)sprintf(r + k, "\r\n");
    }
    k += (size_t)sprintf(r + k, "\r\n");
    *len = k;
    return r;
}

static void test_headers(void)
{
    /* {fields, bytes each}: over the count; over the bytes; past
     * libmicrohttpd's own memory, by count and by size. */
    const int cases[][2] = {{150, 4}, {4, 12000}, {30000, 0}, {1, 2000000}};
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        size_t n;
        char *req = many_headers(cases[i][0], (size_t)cases[i][1], &n), what[64];
        struct answer a;
        snprintf(what, sizeof what, "%d header fields of %d bytes", cases[i][0], cases[i][1]);
        exchange(req, n, &a);
        check_problem(&a, 431, "headers_too_large", what);
        free(a.text);
        free(req);
    }
    size_t n;
    char *req = malloc(600000);
    n = (size_t)sprintf(req, "GET /livez?");
    memset(req + n, 'a', 580000);
    n += 580000;
    n += (size_t)sprintf(req + n, " HTTP/1.1\r\nHost: x\r\n\r\n");
    struct answer a;
    exchange(req, n, &a);
    check_problem(&a, 414, "uri_too_long", "a 580 KB URL (past libmicrohttpd's memory)");
    free(a.text);
    free(req);
}

static void test_libmicrohttpd_own(void)
{
    expect("GET /livez HTTP/2.0\r\nHost: x\r\n\r\n", 505, "http_version_not_supported", "HTTP/2.0");
    expect("GET /livez HTTP/0.9\r\nHost: x\r\n\r\n", 505, "http_version_not_supported", "HTTP/0.9");
    expect("GET /livez HTTP/1.1\r\nHost: x\r\nno colon here\r\n\r\n", 400, "malformed_request",
           "a header line without a colon");
    expect(POST_HEAD "Transfer-Encoding: chunked\r\n\r\nzz\r\nabc\r\n0\r\n\r\n", 400,
           "malformed_request", "a chunk size that is not hex");
    expect(POST_HEAD "Transfer-Encoding: chunked\r\n\r\n1ffffffffffffffff\r\nabc", 413,
           "body_too_large", "a chunk size past 64 bits");
    struct http_resp r;
    const char *want = "anisoparam_http_requests_total{route=\"other\",status=\"505\"} 2\n";
    CHECK(http_get(&D, "/metrics", &r) == 200 && strstr(r.body, want), "counted: no '%s'", want);
    http_resp_free(&r);
}

static void test_content_length_garbage_closes(void)
{
    /* libmicrohttpd 0.9.75 would garble this answer (its headers twice):
     * closed without one. */
    const char *reqs[] = {POST_HEAD "Content-Length: 5x\r\n\r\nv 0 0",
                          POST_HEAD "Content-Length: 99999999999999999999999\r\n\r\n"};
    for (int i = 0; i < 2; i++) {
        struct answer a;
        exchange(reqs[i], strlen(reqs[i]), &a);
        CHECK(a.closed && answers_in(&a) == 0, "request %d: %.200s", i, a.text);
        free(a.text);
    }
}

static void test_endless_chunk(void)
{
    /* A chunk of 2^64-1 bytes, then a trickle: closed by the body deadline
     * (grace 2 s at 1000 bytes/s). */
    const char slow[] = POST_HEAD "Transfer-Encoding: chunked\r\n\r\nffffffffffffffff\r\nabc";
    struct answer a;
    exchange(slow, sizeof slow - 1, &a);
    printf("# an endless chunk, stalled: closed after %.2f s\n", a.seconds);
    CHECK(a.closed && a.seconds < 9, "closed %d after %.2f s", a.closed, a.seconds);
    free(a.text);
    /* The same at full speed: cut off 16 MiB past --max-body, long before
     * the 64 MiB sent here. */
    size_t n = (size_t)64 << 20;
    char *fast = malloc(n);
    int k = sprintf(fast, POST_HEAD "Transfer-Encoding: chunked\r\n\r\nffffffffffffffff\r\n");
    memset(fast + k, '#', n - (size_t)k);
    int fd = http_raw_connect(D.port);
    bool all = http_raw_send(fd, fast, n);
    read_to_end(fd, &a, 5);
    CHECK(!all && a.closed, "64 MiB of one chunk: %s", all ? "all sent" : "open");
    free(a.text);
    close(fd);
    /* A GET's body is ignored, up to --max-body. */
    k = sprintf(fast, "GET /livez HTTP/1.1\r\nHost: x\r\nContent-Length: %zu\r\n\r\n", n);
    memset(fast + k, '#', n - (size_t)k);
    fd = http_raw_connect(D.port);
    all = http_raw_send(fd, fast, n);
    read_to_end(fd, &a, 5);
    CHECK(!all && a.closed, "a GET with a 64 MiB body: %s", all ? "all sent" : "open");
    free(a.text);
    close(fd);
    free(fast);
}

static const struct test_case cases[] = {
    {"ambiguous framing is 400 and closes: nothing smuggled is answered", test_smuggling},
    {"the same Content-Length twice is one length", test_same_length_twice_is_read_once},
    {"HTTP/1.1 without Host, or with two, is 400", test_host},
    {"%00, control bytes and broken escapes never route", test_escapes},
    {"too long a URL or too many query arguments is 414, never a drop", test_sizes},
    {"too many or too large headers are 431 as problem+json", test_headers},
    {"libmicrohttpd's own refusals are problem documents", test_libmicrohttpd_own},
    {"a Content-Length that is not a number closes", test_content_length_garbage_closes},
    {"a chunk that never ends is cut off", test_endless_chunk},
};

int main(int argc, char **argv)
{
    if (!http_daemon_start(&D, daemon_args)) {
        printf("not ok 1 - daemon did not start\n0 passed, 1 failed\n");
        return 1;
    }
    int rc = test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
    int st = http_daemon_stop(&D, 0, 10);
    if (st != 0) {
        printf("not ok - daemon exit status %d\n", st);
        rc = 1;
    }
    return rc;
}

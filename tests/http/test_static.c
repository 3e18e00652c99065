/*
 * test_static.c -- the web viewer's files (server/static_files.c) over real
 * sockets, against one daemon on an ephemeral port. Properties: every row
 * of SRV_STATIC_ASSETS is served byte for byte as its source file, with
 * its media type, cache policy and an ETag that revalidates to 304; every
 * file the page and its scripts name is served; the page admits nothing
 * from elsewhere (Content-Security-Policy); anything else under /static/
 * is a not_found problem.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "server/static_files.h"
#include "tests/support/http_client.h"
#include "tests/support/testlib.h"

static struct http_daemon D;

struct asset_row {
    const char *path, *file, *ctype, *cache;
};

static const struct asset_row rows[] = {
#define ROW(sym, path, file, ctype, cache) {path, file, ctype, cache},
    SRV_STATIC_ASSETS(ROW)
#undef ROW
};
static const int nrows = (int)(sizeof rows / sizeof rows[0]);

#define ANSWER_CAP (4u << 20) /* three.js is 1.2 MB */

struct answer {
    int status;
    char *raw;        /* headers and body, NUL-terminated */
    const char *body; /* after the blank line */
    size_t body_len;
};

static void answer_free(struct answer *a)
{
    free(a->raw);
    memset(a, 0, sizeof *a);
}

/* Sends "METHOD path" with the extra header lines (each ending in \r\n). */
static bool ask(const char *method, const char *path, const char *headers, struct answer *a)
{
    char req[1024];
    int n = snprintf(req, sizeof req,
                     "%s %s HTTP/1.1\r\nHost: 127.0.0.1\r\n%sConnection: close\r\n\r\n", method,
                     path, headers ? headers : "");
    memset(a, 0, sizeof *a);
    a->raw = malloc(ANSWER_CAP);
    if (!a->raw || n < 0 || (size_t)n >= sizeof req)
        return false;
    long got = http_raw(D.port, req, (size_t)n, a->raw, ANSWER_CAP, 10.0);
    if (got <= 0)
        return false;
    a->status = http_raw_status(a->raw);
    const char *eoh = strstr(a->raw, "\r\n\r\n");
    a->body = eoh ? eoh + 4 : a->raw + got;
    a->body_len = (size_t)(a->raw + got - a->body);
    return true;
}

/* The value of header name (case-insensitive) in out, "" if absent. */
static void header(const struct answer *a, const char *name, char *out, size_t n)
{
    size_t k = strlen(name);
    out[0] = '\0';
    for (const char *p = strstr(a->raw, "\r\n"); p && p < a->body; p = strstr(p + 2, "\r\n")) {
        if (strncasecmp(p + 2, name, k) == 0 && p[2 + k] == ':') {
            const char *v = p + 3 + k, *e = strstr(v, "\r\n");
            while (*v == ' ')
                v++;
            snprintf(out, n, "%.*s", (int)(e - v), v);
            return;
        }
    }
}

static void test_every_file_served_as_its_source(void)
{
    for (int i = 0; i < nrows; i++) {
        struct answer a;
        char ctype[128], cache[64], etag[64], len[32];
        CHECK(ask("GET", rows[i].path, NULL, &a) && a.status == 200, "%s: status %d", rows[i].path,
              a.status);
        header(&a, "Content-Type", ctype, sizeof ctype);
        header(&a, "Cache-Control", cache, sizeof cache);
        header(&a, "ETag", etag, sizeof etag);
        header(&a, "Content-Length", len, sizeof len);
        CHECK(!strcmp(ctype, rows[i].ctype), "%s: Content-Type '%s'", rows[i].path, ctype);
        CHECK(!strcmp(cache, rows[i].cache), "%s: Cache-Control '%s'", rows[i].path, cache);
        CHECK(strlen(etag) > 2 && etag[0] == '"' && etag[strlen(etag) - 1] == '"', "%s: ETag '%s'",
              rows[i].path, etag);
        header(&a, "X-Content-Type-Options", ctype, sizeof ctype);
        CHECK(!strcmp(ctype, "nosniff"), "%s: no nosniff", rows[i].path);
        size_t n = 0;
        char *src = test_read_file(rows[i].file, &n);
        CHECK(src && n > 0 && a.body_len == n && (size_t)atol(len) == n && !memcmp(a.body, src, n),
              "%s: %zu bytes served, source %s has %zu", rows[i].path, a.body_len, rows[i].file, n);
        free(src);
        answer_free(&a);
    }
}

static void test_head_has_no_body(void)
{
    struct answer a;
    char len[32];
    CHECK(ask("HEAD", "/", NULL, &a) && a.status == 200, "status %d", a.status);
    header(&a, "Content-Length", len, sizeof len);
    CHECK(a.body_len == 0 && atol(len) > 0, "HEAD: %zu body bytes, Content-Length '%s'", a.body_len,
          len);
    answer_free(&a);
}

static void test_etag_revalidates(void)
{
    struct answer a;
    char etag[64], h[256];
    CHECK(ask("GET", "/static/main.js", NULL, &a) && a.status == 200, "status %d", a.status);
    header(&a, "ETag", etag, sizeof etag);
    answer_free(&a);
    const char *before[] = {"", "W/", "\"0000\", ", NULL}; /* NULL: "*" */
    for (size_t i = 0; i < sizeof before / sizeof *before; i++) {
        char inm[128];
        snprintf(inm, sizeof inm, "%s%s", before[i] ? before[i] : "*", before[i] ? etag : "");
        snprintf(h, sizeof h, "If-None-Match: %s\r\n", inm);
        CHECK(ask("GET", "/static/main.js", h, &a) && a.status == 304 && a.body_len == 0,
              "If-None-Match: %s gave %d with %zu bytes", inm, a.status, a.body_len);
        answer_free(&a);
    }
    CHECK(ask("GET", "/static/main.js", "If-None-Match: \"0123\"\r\n", &a) && a.status == 200,
          "another ETag gave %d", a.status);
    answer_free(&a);
}

static void test_page_admits_only_itself(void)
{
    struct answer a;
    char csp[512];
    CHECK(ask("GET", "/", NULL, &a) && a.status == 200, "status %d", a.status);
    header(&a, "Content-Security-Policy", csp, sizeof csp);
    CHECK(strstr(csp, "default-src 'self'") != NULL, "CSP '%s'", csp);
    CHECK(!strstr(csp, "http") && !strstr(csp, "*") && !strstr(csp, "unsafe"), "CSP '%s'", csp);
    CHECK(!strstr(a.body, "http://") && !strstr(a.body, "https://"), "the page names a host");
    answer_free(&a);
}

/* base's directory joined with the relative rel ("./x", "../y/z"). */
static void resolve(const char *base, const char *rel, char *out, size_t n)
{
    snprintf(out, n, "%s", base);
    char *slash = strrchr(out, '/');
    if (slash)
        slash[1] = '\0';
    while (!strncmp(rel, "./", 2) || !strncmp(rel, "../", 3)) {
        if (rel[1] == '/') {
            rel += 2;
            continue;
        }
        rel += 3;
        size_t k = strlen(out);
        if (k > 1)
            out[k - 1] = '\0';
        slash = strrchr(out, '/');
        if (slash)
            slash[1] = '\0';
    }
    strncat(out, rel, n - strlen(out) - 1);
}

static bool in_table(const char *path)
{
    for (int i = 0; i < nrows; i++)
        if (!strcmp(rows[i].path, path))
            return true;
    return false;
}

/* Every '<quote>{./,../,/static/}...<quote>' in text: an asset it names. */
static int check_references(const char *from, const char *text)
{
    int named = 0;
    for (const char *p = text; (p = strpbrk(p, "'\"")) != NULL; p++) {
        char q = *p, ref[256], url[512];
        const char *s = p + 1, *e = strchr(s, q);
        if (!e || e - s >= (long)sizeof ref || e == s)
            continue;
        snprintf(ref, sizeof ref, "%.*s", (int)(e - s), s);
        bool rel = !strncmp(ref, "./", 2) || !strncmp(ref, "../", 3);
        bool js = strlen(ref) > 3 && !strcmp(ref + strlen(ref) - 3, ".js");
        if (!(rel && js) && strncmp(ref, "/static/", 8) != 0)
            continue;
        if (rel)
            resolve(from, ref, url, sizeof url);
        else
            snprintf(url, sizeof url, "%s", ref);
        CHECK(in_table(url), "%s names %s, which is not served", from, url);
        named++;
        p = e;
    }
    return named;
}

/* Each row is served (test_every_file_served_as_its_source), so a name in
 * the table is a file the browser gets. */
static void test_every_named_file_is_served(void)
{
    int named = 0;
    for (int i = 0; i < nrows; i++) {
        if (strncmp(rows[i].ctype, "text/html", 9) != 0 &&
            strncmp(rows[i].ctype, "text/javascript", 15) != 0)
            continue;
        char *text = test_read_file(rows[i].file, NULL);
        CHECK(text != NULL, "cannot read %s", rows[i].file);
        if (text)
            named += check_references(rows[i].path, text);
        free(text);
    }
    /* the page's style sheet, icon and script, the modules, three.js */
    CHECK(named >= nrows - 1, "only %d names found in the page and its scripts", named);
}

static void test_unknown_static_is_404(void)
{
    const char *paths[] = {"/static/", "/static/nope.js", "/static/%2e%2e/Makefile",
                           "/static/../server/openapi.json", "/static/main.js/"};
    for (size_t i = 0; i < sizeof paths / sizeof *paths; i++) {
        struct answer a;
        char ctype[128];
        CHECK(ask("GET", paths[i], NULL, &a), "no answer for %s", paths[i]);
        header(&a, "Content-Type", ctype, sizeof ctype);
        CHECK(a.status == 404 && strstr(ctype, "application/problem+json") &&
                  strstr(a.body, "\"not_found\""),
              "%s: %d %s", paths[i], a.status, ctype);
        answer_free(&a);
    }
}

static void test_post_on_the_page_is_405(void)
{
    struct answer a;
    char allow[64];
    CHECK(ask("POST", "/", "Content-Length: 0\r\n", &a) && a.status == 405, "status %d", a.status);
    header(&a, "Allow", allow, sizeof allow);
    CHECK(!strcmp(allow, "GET, HEAD"), "Allow '%s'", allow);
    answer_free(&a);
}

static const struct test_case cases[] = {
    {"every embedded file is served as its source, with its type, cache policy and ETag",
     test_every_file_served_as_its_source},
    {"HEAD / answers the headers and no body", test_head_has_no_body},
    {"If-None-Match naming the ETag (plain, weak, in a list, *) is 304 without a body",
     test_etag_revalidates},
    {"the page's Content-Security-Policy admits only the daemon itself",
     test_page_admits_only_itself},
    {"every file the page and its scripts name is served", test_every_named_file_is_served},
    {"other paths under /static/ are 404 not_found", test_unknown_static_is_404},
    {"POST / is 405 with Allow: GET, HEAD", test_post_on_the_page_is_405},
};

int main(int argc, char **argv)
{
    if (!http_daemon_start(&D, NULL)) {
        fprintf(stderr, "# cannot start the daemon\n");
        printf("0 passed, 1 failed\n");
        return 1;
    }
    int rc = test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
    if (http_daemon_stop(&D, 0, 10) != 0)
        rc = 1;
    return rc;
}

/*
 * fuzz_query.c -- libFuzzer entry point for what the daemon makes of a
 * POST's headers and query string (server/http_post.c) once libmicrohttpd
 * has split and percent-decoded them: the Content-Type (api_media_type,
 * api_body_kind_of), ?output= and ?format= with the Accept header
 * (api_output_negotiate), then every query argument over a small valid body
 * (api_request_from_body), the request's checks (api_request_finish,
 * api_output_check), the solve and the answer's rendering, as a worker does.
 *
 * Input, one item a line: the Accept value, the Content-Type value, then
 * query arguments NAME=VALUE (no '=': an empty value). Limits are small
 * (grid 64x64, pictures of 64 pixels unless the input asks for up to 256)
 * so that a run costs milliseconds.
 * Checked: every refusal has a detail and a 4xx/5xx status; a negotiated
 * format is a row of the output table. Built and run by `make fuzz`.
 */
#include "api/output.h"
#include "api/pipeline.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* A 3x3-vertex square in two forms: the body for any mesh kind, and JSON. */
static const char square_obj[] = "v 0 0 0\nv 0.5 0 0\nv 1 0 0\nv 0 0.5 0\nv 0.5 0.5 0.1\n"
                                 "v 1 0.5 0\nv 0 1 0\nv 0.5 1 0\nv 1 1 0\n"
                                 "f 1 2 5\nf 1 5 4\nf 2 3 6\nf 2 6 5\n"
                                 "f 4 5 8\nf 4 8 7\nf 5 6 9\nf 5 9 8\n";
static const char square_json[] =
    "{\"mesh\": {\"vertices\": [[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0.5,0.5,0.1]],"
    " \"faces\": [[0,1,4],[1,2,4],[2,3,4],[3,0,4]]}}";

static void refused(const struct api_error *err)
{
    int status = api_error_http_status(err);
    if (!err->detail[0] || status < 400 || status > 599)
        __builtin_trap(); /* a refusal says what and has an error status */
}

/* One line of the input as a C string (NULs in it end it early). */
static char *take_line(const char **p, const char *end)
{
    const char *nl = memchr(*p, '\n', (size_t)(end - *p));
    size_t n = nl ? (size_t)(nl - *p) : (size_t)(end - *p);
    char *s = malloc(n + 1);
    if (s) {
        memcpy(s, *p, n);
        s[n] = '\0';
    }
    *p = nl ? nl + 1 : end;
    return s;
}

/* The query arguments, in order, split at their first '='. They come after
 * a small picture size (a later argument wins, so the input can change it). */
static struct api_part *read_query(const char *p, const char *end)
{
    struct api_part *q = NULL;
    if (!api_parts_add(&q, "picture_size", "64", 2))
        return NULL;
    while (p < end) {
        char *line = take_line(&p, end);
        if (!line)
            break;
        char *eq = strchr(line, '=');
        if (eq)
            *eq = '\0';
        bool ok = api_parts_add(&q, line, eq ? eq + 1 : "", eq ? strlen(eq + 1) : 0);
        free(line);
        if (!ok)
            break;
    }
    return q;
}

static const char *query_value(const struct api_part *q, const char *name)
{
    for (; q; q = q->next) /* libmicrohttpd's lookup: the first one */
        if (!strcmp(q->name, name))
            return q->data;
    return NULL;
}

/* negotiate() of http_post.c: the output row, or -1 with err. */
static int negotiate(const struct api_part *q, const char *accept, struct api_error *err)
{
    const char *output = query_value(q, "output"), *format = query_value(q, "format");
    struct api_value o, f;
    memset(&o, 0, sizeof o);
    memset(&f, 0, sizeof f);
    if ((output && !api_param_parse_text(API_P_OUTPUT, output, &o, err)) ||
        (format && !api_param_parse_text(API_P_FORMAT, format, &f, err)))
        return -1;
    int row = api_output_negotiate(output ? o.index : -1, format ? f.index : -1, accept, err);
    if (row >= api_output_format_count)
        __builtin_trap();
    return row;
}

/* The worker's part: parse, check, solve, render. */
static void run(enum api_body_kind kind, int format, const struct api_part *q)
{
    struct api_request r;
    struct api_solution s;
    struct api_error err;
    struct api_limits lim = {1000, 64, 64};
    bool json = kind == API_BODY_JSON;
    size_t len = json ? sizeof square_json - 1 : sizeof square_obj - 1;
    char *body = malloc(len + 1);
    if (!body)
        return;
    memcpy(body, json ? square_json : square_obj, len + 1);
    memset(&err, 0, sizeof err);
    memset(&s, 0, sizeof s);
    api_request_init(&r);
    if (kind == API_BODY_MULTIPART)
        kind = API_BODY_OBJ; /* the parts have their own harness (fuzz_multipart) */
    if (!api_request_from_body(&r, kind, &body, len, NULL, q, &err) ||
        !api_output_check(format, &r, &err)) {
        refused(&err);
    } else if (api_request_value(&r, API_P_PICTURE_SIZE)->set &&
               api_request_value(&r, API_P_PICTURE_SIZE)->num > 256) {
        /* a large picture costs its pixels, not the parser's paths: skipped */
    } else if (!api_solve(&r, &lim, NULL, &s, &err)) {
        refused(&err);
    } else {
        struct api_buf out;
        api_buf_init(&out);
        if (!api_render(format, &r, &s, &out, &err))
            refused(&err);
        api_buf_free(&out);
        api_solution_free(&s);
    }
    free(body);
    api_request_free(&r);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *p = (const char *)data, *end = p + size;
    char *accept = take_line(&p, end), *ctype = take_line(&p, end);
    struct api_part *q = read_query(p, end);
    struct api_error err;
    enum api_body_kind kind;
    char mt[96];
    memset(&err, 0, sizeof err);
    if (accept && ctype) {
        api_media_type(ctype, mt, sizeof mt);
        if (strlen(mt) >= sizeof mt)
            __builtin_trap();
        int format = negotiate(q, accept[0] ? accept : NULL, &err);
        if (format < 0)
            refused(&err);
        else if (!api_body_kind_of(ctype[0] ? ctype : NULL, &kind, &err))
            refused(&err);
        else
            run(kind, format, q);
    }
    api_parts_free(q);
    free(accept);
    free(ctype);
    return 0;
}

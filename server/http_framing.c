/*
 * http_framing.c -- the checks on a request's line and headers before it is
 * routed: whatever two HTTP implementations could read differently (a
 * smuggled request) or that libmicrohttpd would refuse with an HTML page is
 * refused here with a problem document, and the connection is closed.
 *
 * - RFC 9112 §6.1: Transfer-Encoding with Content-Length; §6.3: two
 *   Content-Length values that differ, a transfer coding other than chunked;
 * - RFC 9112 §3.2: HTTP/1.1 without Host, or with two;
 * - a URL escape that decodes to NUL or a control byte (/livez%00.html
 *   would route as /livez), or a '%' without two hex digits;
 * - the URL, its query's argument count, the header fields' count and
 *   bytes over the limits below (414, 431). libmicrohttpd's own pool
 *   (SRV_CONNECTION_MEMORY) is well above them, so its HTML answers only
 *   come for requests far past them.
 */
#include "server/http_request.h"

#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "server/conn_guard.h"

#define MAX_URL_BYTES     8192
#define MAX_HEADER_FIELDS 100
#define MAX_HEADER_BYTES  32768

struct census {
    int fields, host, content_length, transfer_encoding;
    size_t bytes;
    const char *length; /* the first Content-Length */
    bool lengths_differ;
    const char *coding; /* the first Transfer-Encoding */
};

static enum MHD_Result count_header(void *cls, enum MHD_ValueKind kind, const char *key,
                                    const char *value)
{
    struct census *c = cls;
    (void)kind;
    if (!value)
        value = "";
    c->fields++;
    c->bytes += strlen(key) + strlen(value) + 4; /* ": " and CRLF */
    if (!strcasecmp(key, MHD_HTTP_HEADER_HOST))
        c->host++;
    if (!strcasecmp(key, MHD_HTTP_HEADER_TRANSFER_ENCODING) && !c->transfer_encoding++)
        c->coding = value;
    if (!strcasecmp(key, MHD_HTTP_HEADER_CONTENT_LENGTH)) {
        if (c->content_length++ == 0)
            c->length = value;
        else if (strcmp(c->length, value) != 0)
            c->lengths_differ = true;
    }
    return MHD_YES;
}

/* "chunked", in any case, with optional white space around it. */
static bool is_chunked(const char *v)
{
    v += strspn(v, " \t");
    size_t n = strcspn(v, " \t");
    return n == 7 && !strncasecmp(v, "chunked", 7) && v[n + strspn(v + n, " \t")] == '\0';
}

/* Fills err when the URL is refused. */
static bool url_ok(struct MHD_Connection *conn, struct api_error *err)
{
    const struct srv_uri_note *n = srv_guard_uri_note(conn);
    if (!n)
        return true;
    if (n->nul)
        return api_fail(err, API_CODE_MALFORMED_REQUEST,
                        "the URL has %%00, a control byte, or an escaped control byte in its path");
    if (n->bad_escape)
        return api_fail(err, API_CODE_MALFORMED_REQUEST,
                        "the URL has a '%%' that is not followed by two hex digits");
    if (n->length > MAX_URL_BYTES)
        return api_fail(err, API_CODE_URI_TOO_LONG, "the URL has %zu bytes; the limit is %d",
                        n->length, MAX_URL_BYTES);
    if (n->query_args > SRV_MAX_QUERY_ARGS)
        return api_fail(err, API_CODE_URI_TOO_LONG,
                        "the query has %d arguments or more; the limit is %d", n->query_args,
                        SRV_MAX_QUERY_ARGS);
    return true;
}

static bool headers_ok(const struct census *c, const char *version, struct api_error *err)
{
    if (c->fields > MAX_HEADER_FIELDS || c->bytes > MAX_HEADER_BYTES)
        return api_fail(err, API_CODE_HEADERS_TOO_LARGE,
                        "%d header fields of %zu bytes; the limits are %d fields and %d bytes",
                        c->fields, c->bytes, MAX_HEADER_FIELDS, MAX_HEADER_BYTES);
    if (c->host == 0 && version && !strcmp(version, MHD_HTTP_VERSION_1_1))
        return api_fail(err, API_CODE_MALFORMED_REQUEST, "an HTTP/1.1 request needs a Host header");
    if (c->host > 1)
        return api_fail(err, API_CODE_MALFORMED_REQUEST, "the request has %d Host headers",
                        c->host);
    if (c->transfer_encoding && c->content_length)
        return api_fail(err, API_CODE_MALFORMED_REQUEST,
                        "Transfer-Encoding and Content-Length together (RFC 9112, 6.1)");
    if (c->lengths_differ)
        return api_fail(err, API_CODE_MALFORMED_REQUEST,
                        "the Content-Length headers disagree ('%s', then another value)",
                        c->length);
    if (c->transfer_encoding > 1 || (c->coding && !is_chunked(c->coding)))
        return api_fail(err, API_CODE_MALFORMED_REQUEST,
                        "Transfer-Encoding '%.64s' is not supported: only one, chunked", c->coding);
    return true;
}

bool srv_framing_check(struct request *rq, struct MHD_Connection *conn, const char *version,
                       enum MHD_Result *ret)
{
    struct api_error err;
    struct census c;
    memset(&err, 0, sizeof err);
    memset(&c, 0, sizeof c);
    MHD_get_connection_values(conn, MHD_HEADER_KIND, count_header, &c);
    if (url_ok(conn, &err) && headers_ok(&c, version, &err))
        return true;
    struct api_buf body;
    api_buf_init(&body);
    api_error_problem_json(&err, rq->path, &body);
    /* Connection: close: what follows this request cannot be trusted. */
    *ret = srv_send_buffer(rq, conn, api_error_http_status(&err), api_ctype_problem, &body, NULL, 0,
                           true);
    return false;
}

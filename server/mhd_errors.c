/*
 * mhd_errors.c -- libmicrohttpd's own error answers as problem documents.
 *
 * libmicrohttpd refuses some requests before the access handler sees them:
 * a malformed request or header line (400), an HTTP version other than 1.x
 * (505), malformed chunked encoding (400) or a chunk size past 64 bits
 * (413), a request line or headers past the connection's memory (414,
 * 431). It answers with compiled-in HTML pages and has no option to replace
 * them. It makes each with MHD_create_response_from_buffer(...,
 * MHD_RESPMEM_PERSISTENT) and queues it with MHD_queue_response, both
 * through the dynamic symbol table, so the daemon defines the two: they
 * pass through to libmicrohttpd's (dlsym(RTLD_NEXT)), and a response made
 * from one of its pages (they all begin "<html><head><title>"; the daemon's
 * own HTML does not) is swapped, when it is queued, for a problem document
 * of the same status. The two calls happen one after the other in one
 * thread (transmit_error_response_len in connection.c), hence the
 * thread-local note.
 *
 * One exception: after a Content-Length it cannot parse, libmicrohttpd
 * 0.9.75 goes on and writes the response's headers twice (the answer is
 * garbled whatever its body), so that one is refused and the connection
 * closes without an answer.
 */
#define _GNU_SOURCE /* RTLD_NEXT */
#include <dlfcn.h>
#include <microhttpd.h>
#include <pthread.h>
#include <string.h>

#include "api/buf.h"
#include "api/error.h"
#include "api/output.h"
#include "server/mhd_errors.h"
#include "server/routes.h"

#define PAGE_PREFIX "<html><head><title>"

typedef struct MHD_Response *(*create_fn)(size_t, void *, enum MHD_ResponseMemoryMode);
typedef enum MHD_Result (*queue_fn)(struct MHD_Connection *, unsigned int, struct MHD_Response *);

static struct srv_metrics *counted_in;
static create_fn real_create;
static queue_fn real_queue;
static pthread_once_t resolved = PTHREAD_ONCE_INIT;

/* The page response made last in this thread, until it is queued. */
static _Thread_local struct MHD_Response *page_response;
static _Thread_local const char *page;
static _Thread_local size_t page_len;

void srv_mhd_errors_count_in(struct srv_metrics *m)
{
    counted_in = m;
}

static void resolve(void)
{
    /* POSIX: dlsym's result converts to a function pointer. */
    void *c = dlsym(RTLD_NEXT, "MHD_create_response_from_buffer");
    void *q = dlsym(RTLD_NEXT, "MHD_queue_response");
    memcpy(&real_create, &c, sizeof c);
    memcpy(&real_queue, &q, sizeof q);
}

struct MHD_Response *MHD_create_response_from_buffer(size_t size, void *buffer,
                                                     enum MHD_ResponseMemoryMode mode)
{
    pthread_once(&resolved, resolve);
    struct MHD_Response *r = real_create(size, buffer, mode);
    /* Any other response forgets the note: it can never name a response
     * that was freed and whose address came back. */
    page_response = NULL;
    if (r && mode == MHD_RESPMEM_PERSISTENT && buffer && size >= strlen(PAGE_PREFIX) &&
        !memcmp(buffer, PAGE_PREFIX, strlen(PAGE_PREFIX))) {
        page_response = r;
        page = buffer;
        page_len = size;
    }
    return r;
}

static enum api_code code_for(unsigned status)
{
    switch (status) {
    case 400:
        return API_CODE_MALFORMED_REQUEST;
    case 413:
        return API_CODE_BODY_TOO_LARGE;
    case 414:
        return API_CODE_URI_TOO_LONG;
    case 431:
        return API_CODE_HEADERS_TOO_LARGE;
    case 505:
        return API_CODE_HTTP_VERSION;
    default:
        return API_CODE_INTERNAL; /* 500: its only other page */
    }
}

/* The page's body text, tags left out, as the problem's detail. */
static void page_text(const char *p, size_t n, char *out, size_t cap)
{
    const char *body = memmem(p, n, "<body>", 6);
    const char *end = p + n;
    size_t k = 0;
    bool in_tag = false;
    for (const char *c = body ? body + 6 : p; c < end && k + 1 < cap; c++) {
        if (*c == '<')
            in_tag = true;
        else if (*c == '>')
            in_tag = false;
        else if (!in_tag)
            out[k++] = *c;
    }
    out[k] = '\0';
}

enum MHD_Result MHD_queue_response(struct MHD_Connection *conn, unsigned int status,
                                   struct MHD_Response *r)
{
    pthread_once(&resolved, resolve);
    if (!r || r != page_response)
        return real_queue(conn, status, r);
    page_response = NULL;
    if (counted_in)
        srv_metrics_request(counted_in, SRV_ROUTE_OTHER, (int)status);
    if (memmem(page, page_len, "Content-Length", 14))
        return MHD_NO; /* see the top of the file: close */
    struct api_error err;
    char detail[256];
    page_text(page, page_len, detail, sizeof detail);
    memset(&err, 0, sizeof err);
    api_fail(&err, code_for(status), "refused before routing: %s", detail);
    if ((unsigned)api_error_http_status(&err) != status)
        return real_queue(conn, status, r);
    struct api_buf b;
    api_buf_init(&b);
    api_error_problem_json(&err, NULL, &b);
    struct MHD_Response *p = b.failed ? NULL : real_create(b.len, b.data, MHD_RESPMEM_MUST_FREE);
    if (!p) {
        api_buf_free(&b);
        return real_queue(conn, status, r);
    }
    MHD_add_response_header(p, MHD_HTTP_HEADER_CONTENT_TYPE, api_ctype_problem);
    enum MHD_Result res = real_queue(conn, status, p);
    MHD_destroy_response(p);
    return res;
}

/*
 * http_reply.c -- every answer the daemon queues: headers, the request
 * counters, problem+json documents and Retry-After.
 */
#include "server/http_request.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* Adds the headers, counts and queues resp (NULL: out of memory, close),
 * then drops this reference to it. */
static enum MHD_Result queue_response(struct request *rq, struct MHD_Connection *conn, int status,
                                      struct MHD_Response *resp, const char *ctype,
                                      const char *allow, int retry_after, bool close)
{
    if (!resp)
        return MHD_NO;
    if (ctype)
        MHD_add_response_header(resp, MHD_HTTP_HEADER_CONTENT_TYPE, ctype);
    if (allow)
        MHD_add_response_header(resp, MHD_HTTP_HEADER_ALLOW, allow);
    if (retry_after > 0) {
        char v[16];
        snprintf(v, sizeof v, "%d", retry_after);
        MHD_add_response_header(resp, MHD_HTTP_HEADER_RETRY_AFTER, v);
    }
    if (close)
        MHD_add_response_header(resp, MHD_HTTP_HEADER_CONNECTION, "close");
    if (api_gzip_compressible(ctype) && status != MHD_HTTP_NOT_MODIFIED)
        MHD_add_response_header(resp, MHD_HTTP_HEADER_VARY, MHD_HTTP_HEADER_ACCEPT_ENCODING);
    if (rq->gzipped)
        MHD_add_response_header(resp, MHD_HTTP_HEADER_CONTENT_ENCODING, "gzip");
    /* Counted before it is queued, so a client that has its answer sees it
     * in /metrics. */
    srv_metrics_request(rq->srv->metrics, rq->route, status);
    enum MHD_Result r = MHD_queue_response(conn, (unsigned)status, resp);
    MHD_destroy_response(resp);
    rq->status = status;
    rq->phase = PH_DONE;
    return r;
}

enum MHD_Result srv_send_buffer(struct request *rq, struct MHD_Connection *conn, int status,
                                const char *ctype, struct api_buf *body, const char *allow,
                                int retry_after, bool close)
{
    struct MHD_Response *resp;
    rq->bytes = 0;
    if (body && body->data && !body->failed && !rq->gzipped &&
        api_gzip_worthwhile(ctype, body->len) &&
        api_accepts_gzip(MHD_lookup_connection_value(conn, MHD_HEADER_KIND, "Accept-Encoding")))
        rq->gzipped = api_gzip_body(body);
    if (body && body->data && !body->failed) {
        resp = MHD_create_response_from_buffer(body->len, body->data, MHD_RESPMEM_MUST_FREE);
        if (resp) {
            rq->bytes = body->len;
            api_buf_init(body); /* the response owns the bytes now */
        }
    } else {
        resp = MHD_create_response_from_buffer(0, (void *)"", MHD_RESPMEM_PERSISTENT);
    }
    if (body)
        api_buf_free(body); /* NULL-safe after the hand-over above */
    return queue_response(rq, conn, status, resp, ctype, allow, retry_after, close);
}

enum MHD_Result srv_send_static(struct request *rq, struct MHD_Connection *conn, int status,
                                const char *ctype, const char *data, size_t len)
{
    rq->bytes = len;
    return queue_response(
        rq, conn, status,
        MHD_create_response_from_buffer(len, (void *)data, MHD_RESPMEM_PERSISTENT), ctype, NULL, 0,
        false);
}

enum MHD_Result srv_send_response(struct request *rq, struct MHD_Connection *conn, int status,
                                  struct MHD_Response *resp, const char *ctype, size_t bytes)
{
    rq->bytes = bytes;
    return queue_response(rq, conn, status, resp, ctype, NULL, 0, false);
}

int srv_retry_after_seconds(struct srv_server *s)
{
    double mean = srv_metrics_mean_solve(s->metrics);
    int workers = srv_pool_workers(s->pool);
    double t = ceil(mean * (double)(srv_pool_depth(s->pool) + 1) / (workers > 0 ? workers : 1));
    return t < 1 ? 1 : t > 60 ? 60 : (int)t;
}

enum MHD_Result srv_send_error(struct request *rq, struct MHD_Connection *conn,
                               const struct api_error *err, const char *allow)
{
    struct api_buf body;
    api_buf_init(&body);
    api_error_problem_json(err, rq->path, &body);
    int status = api_error_http_status(err);
    int retry = status == 503 ? srv_retry_after_seconds(rq->srv) : 0;
    bool close = err->code == API_CODE_SHUTTING_DOWN;
    return srv_send_buffer(rq, conn, status, api_ctype_problem, &body, allow, retry, close);
}

enum MHD_Result srv_send_problem(struct request *rq, struct MHD_Connection *conn,
                                 enum api_code code, const char *allow, const char *fmt, ...)
{
    struct api_error err;
    char detail[sizeof err.detail];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(detail, sizeof detail, fmt, ap);
    va_end(ap);
    memset(&err, 0, sizeof err);
    api_fail(&err, code, "%s", detail);
    return srv_send_error(rq, conn, &err, allow);
}

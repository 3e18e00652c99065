/*
 * http.c -- see http.h.
 *
 * A request's state (struct request) lives behind libmicrohttpd's
 * per-request pointer and is freed in one place, request_completed(). The
 * access handler is called (1) once the headers are in: route, method,
 * negotiation and size checks, each refusing at once (a response queued
 * here makes libmicrohttpd skip the body and close, so 413 goes out before
 * the upload); (2) for each piece of the body: appended to one buffer sized
 * from Content-Length, or decoded by the multipart post processor; (3) at
 * the end of the body: the job is queued and the connection suspended;
 * (4) after a worker (or the watcher) resumed it: the response is queued.
 * HTTP threads never parse a mesh or solve.
 */
#include "server/http.h"

#include <arpa/inet.h>
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <netinet/in.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/socket.h>
#include <unistd.h>

#include <microhttpd.h>

#include "api/error.h"
#include "core/ap.h"
#include "server/log.h"
#include "server/multipart.h"
#include "server/routes.h"

#ifndef AP_VERSION
#define AP_VERSION "0.1.0"
#endif

struct route {
    const char *method, *path;
};

static const struct route routes[SRV_ROUTE_COUNT] = {
#define SRV_ROUTE_ROW_(id, method, path) [id] = {method, path},
    SRV_ROUTES(SRV_ROUTE_ROW_)
#undef SRV_ROUTE_ROW_
};

/* PH_GET: a GET route answers on the second call, when the (empty) request
 * is complete; answering in the first call makes libmicrohttpd close the
 * connection, which would cost keep-alive clients a reconnect per request. */
enum phase { PH_HEADERS = 0, PH_GET, PH_BODY, PH_SUSPENDED, PH_DONE };

struct request {
    struct srv_server *srv;
    int route; /* srv_route_id or SRV_ROUTE_OTHER */
    enum phase phase;
    double t0;
    char method[16];
    char path[256];
    /* the body */
    enum srv_body_kind kind;
    char *body;
    size_t len, cap, received;
    bool too_large;
    bool is_multipart;
    struct srv_multipart mp;
    struct srv_part *query;
    enum srv_output output;
    struct srv_job *job;
    bool counted_solve; /* counted in srv_server.solves_in_flight */
    /* for the log line and metrics */
    int status;
    size_t bytes;
    long vertices;
};

/* ------------------------------------------------------------------ */
/* responses */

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
    /* Counted before it is queued, so a client that has its answer sees it
     * in /metrics. */
    srv_metrics_request(rq->srv->metrics, rq->route, status);
    enum MHD_Result r = MHD_queue_response(conn, (unsigned)status, resp);
    MHD_destroy_response(resp);
    rq->status = status;
    rq->phase = PH_DONE;
    return r;
}

/* Answers with body's bytes, which the response takes over (body is left
 * empty either way); a failed or missing body sends none. */
static enum MHD_Result send_buffer(struct request *rq, struct MHD_Connection *conn, int status,
                                   const char *ctype, struct api_buf *body, const char *allow,
                                   int retry_after, bool close)
{
    struct MHD_Response *resp;
    rq->bytes = 0;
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

static int retry_after_seconds(struct srv_server *s)
{
    double mean = srv_metrics_mean_solve(s->metrics);
    int workers = srv_pool_workers(s->pool);
    double t = ceil(mean * (double)(srv_pool_depth(s->pool) + 1) / (workers > 0 ? workers : 1));
    return t < 1 ? 1 : t > 60 ? 60 : (int)t;
}

/* A problem+json answer. */
static enum MHD_Result send_problem(struct request *rq, struct MHD_Connection *conn,
                                    enum api_code code, const char *allow, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

static enum MHD_Result send_problem(struct request *rq, struct MHD_Connection *conn,
                                    enum api_code code, const char *allow, const char *fmt, ...)
{
    struct api_error err;
    struct api_buf body;
    char detail[sizeof err.detail];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(detail, sizeof detail, fmt, ap);
    va_end(ap);
    memset(&err, 0, sizeof err);
    api_fail(&err, code, "%s", detail);
    api_buf_init(&body);
    api_error_problem_json(&err, rq->path, &body);
    int status = api_error_http_status(&err);
    int retry = status == 503 ? retry_after_seconds(rq->srv) : 0;
    bool close = code == API_CODE_SHUTTING_DOWN;
    return send_buffer(rq, conn, status, srv_ctype_problem, &body, allow, retry, close);
}

static enum MHD_Result send_json_text(struct request *rq, struct MHD_Connection *conn, int status,
                                      const char *ctype, struct api_buf *b, int retry)
{
    return send_buffer(rq, conn, status, ctype, b, NULL, retry, false);
}

/* ------------------------------------------------------------------ */
/* GET routes */

static enum MHD_Result get_route(struct request *rq, struct MHD_Connection *conn)
{
    struct srv_server *s = rq->srv;
    struct api_buf b;
    api_buf_init(&b);
    switch (rq->route) {
    case SRV_ROUTE_LIVEZ:
        api_buf_puts(&b, "{\"status\":\"ok\"}\n");
        return send_json_text(rq, conn, 200, srv_ctype_json, &b, 0);
    case SRV_ROUTE_READYZ: {
        bool draining = atomic_load(&s->draining), full = srv_pool_is_full(s->pool);
        if (!draining && !full) {
            api_buf_puts(&b, "{\"status\":\"ready\"}\n");
            return send_json_text(rq, conn, 200, srv_ctype_json, &b, 0);
        }
        api_buf_printf(&b, "{\"status\":\"not ready\",\"reason\":\"%s\"}\n",
                       draining ? "shutting down" : "queue full");
        return send_json_text(rq, conn, 503, srv_ctype_json, &b, retry_after_seconds(s));
    }
    case SRV_ROUTE_METRICS: {
        struct srv_gauges g = {
            .queue_depth = srv_pool_depth(s->pool),
            .queue_capacity = srv_pool_capacity(s->pool),
            .workers_busy = srv_pool_busy(s->pool),
            .workers = srv_pool_workers(s->pool),
            .requests_in_flight = atomic_load(&s->in_flight),
            .parameterize_in_flight = atomic_load(&s->solves_in_flight),
            .draining = atomic_load(&s->draining) ? 1 : 0,
        };
        srv_metrics_render(s->metrics, &g, &b);
        return send_json_text(rq, conn, 200, "text/plain; version=0.0.4; charset=utf-8", &b, 0);
    }
    case SRV_ROUTE_VERSION:
        api_buf_puts(&b, "{\"name\":\"anisoparam\",\"version\":");
        api_buf_json_string(&b, AP_VERSION);
        api_buf_puts(&b, ",\"api\":\"v1\",\"libmicrohttpd\":");
        api_buf_json_string(&b, MHD_get_version());
        api_buf_puts(&b, ",\"schemes\":[");
        for (int i = 0; i < AP_SCHEME_COUNT; i++) {
            if (i)
                api_buf_puts(&b, ",");
            api_buf_json_string(&b, ap_scheme_name((enum ap_scheme)i));
        }
        api_buf_printf(&b,
                       "],\"workers\":%d,\"queue\":%d,\"max_body\":%zu,"
                       "\"max_vertices\":%ld,\"max_grid\":[%d,%d]}\n",
                       srv_pool_workers(s->pool), srv_pool_capacity(s->pool), s->cfg.max_body,
                       s->cfg.max_vertices, s->cfg.max_grid_rows, s->cfg.max_grid_cols);
        return send_json_text(rq, conn, 200, srv_ctype_json, &b, 0);
    case SRV_ROUTE_OPENAPI:
        rq->bytes = s->openapi_len;
        return queue_response(rq, conn, 200,
                              MHD_create_response_from_buffer(s->openapi_len, (void *)s->openapi,
                                                              MHD_RESPMEM_PERSISTENT),
                              srv_ctype_json, NULL, 0, false);
    default:
        return send_problem(rq, conn, API_CODE_INTERNAL, NULL, "route %d has no handler",
                            rq->route);
    }
}

/* ------------------------------------------------------------------ */
/* POST /v1/parameterize: negotiation and body */

/* The media type of a header value, lower-cased, without parameters. */
static void media_type(const char *v, char *out, size_t n)
{
    size_t k = 0;
    while (*v == ' ' || *v == '\t')
        v++;
    for (; *v && *v != ';' && *v != ',' && k + 1 < n; v++)
        if (*v != ' ' && *v != '\t')
            out[k++] = (char)tolower((unsigned char)*v);
    out[k] = '\0';
}

/* Whether an Accept header admits JSON / OBJ. No header admits both. */
static void accepts(const char *accept, bool *json, bool *obj, bool *obj_named)
{
    *obj_named = false;
    if (!accept || !*accept) {
        *json = *obj = true;
        return;
    }
    *json = *obj = false;
    for (const char *p = accept; p && *p; p = strchr(p, ',') ? strchr(p, ',') + 1 : NULL) {
        char mt[64];
        media_type(p, mt, sizeof mt);
        if (!strcmp(mt, "*/*")) {
            *json = *obj = true;
        } else if (!strcmp(mt, "application/json") || !strcmp(mt, "application/*") ||
                   !strcmp(mt, "application/problem+json")) {
            *json = true;
        } else if (!strcmp(mt, "model/obj") || !strcmp(mt, "model/*")) {
            *obj = true;
            *obj_named = *obj_named || !strcmp(mt, "model/obj");
        }
    }
}

static enum MHD_Result copy_query(void *cls, enum MHD_ValueKind kind, const char *key,
                                  const char *value)
{
    struct request *rq = cls;
    (void)kind;
    if (!strcmp(key, "output"))
        return MHD_YES;
    if (!value)
        value = "";
    if (!srv_parts_add(&rq->query, key, value, strlen(value)))
        return MHD_NO;
    return MHD_YES;
}

static bool parse_length(const char *v, unsigned long long *out)
{
    char *end;
    errno = 0;
    if (!v || !isdigit((unsigned char)*v))
        return false;
    *out = strtoull(v, &end, 10);
    return !errno && *end == '\0';
}

static enum MHD_Result begin_parameterize(struct request *rq, struct MHD_Connection *conn)
{
    struct srv_server *s = rq->srv;
    if (atomic_load(&s->draining))
        return send_problem(rq, conn, API_CODE_SHUTTING_DOWN, NULL,
                            "the service is shutting down; retry on another instance");

    /* What to answer with. */
    const char *accept = MHD_lookup_connection_value(conn, MHD_HEADER_KIND, "Accept");
    const char *output = MHD_lookup_connection_value(conn, MHD_GET_ARGUMENT_KIND, "output");
    bool ok_json, ok_obj, obj_named;
    accepts(accept, &ok_json, &ok_obj, &obj_named);
    if (!output || !*output || !strcmp(output, "json")) {
        if (obj_named)
            rq->output = SRV_OUT_OBJ;
        else if (ok_json)
            rq->output = SRV_OUT_JSON;
        else
            return send_problem(rq, conn, API_CODE_NOT_ACCEPTABLE, NULL,
                                "Accept '%s' admits neither application/json nor model/obj",
                                accept);
        if (output && !strcmp(output, "json") && !ok_json)
            return send_problem(rq, conn, API_CODE_NOT_ACCEPTABLE, NULL,
                                "output=json but Accept '%s' excludes application/json", accept);
        if (output && !strcmp(output, "json"))
            rq->output = SRV_OUT_JSON;
    } else if (!strcmp(output, "grid") || !strcmp(output, "obj") || !strcmp(output, "mesh")) {
        if (!ok_obj)
            return send_problem(rq, conn, API_CODE_NOT_ACCEPTABLE, NULL,
                                "output=%s is an OBJ document but Accept '%s' excludes model/obj",
                                output, accept);
        rq->output = !strcmp(output, "grid") ? SRV_OUT_GRID : SRV_OUT_OBJ;
    } else {
        return send_problem(rq, conn, API_CODE_BAD_PARAMETER, NULL,
                            "output: expected json, obj or grid, got '%s'", output);
    }

    /* What the body is. */
    const char *ctype = MHD_lookup_connection_value(conn, MHD_HEADER_KIND, "Content-Type");
    char mt[96] = "";
    if (ctype)
        media_type(ctype, mt, sizeof mt);
    if (!mt[0])
        rq->kind = SRV_BODY_SNIFF;
    else if (!strcmp(mt, "application/json"))
        rq->kind = SRV_BODY_JSON;
    else if (!strcmp(mt, "model/obj") || !strcmp(mt, "text/x-obj") ||
             !strcmp(mt, "application/x-tgif"))
        rq->kind = SRV_BODY_OBJ;
    else if (!strcmp(mt, "text/plain") || !strcmp(mt, "application/octet-stream") ||
             !strcmp(mt, "model/off") || !strcmp(mt, "text/x-off"))
        rq->kind = SRV_BODY_MESH;
    else if (!strcmp(mt, "multipart/form-data"))
        rq->kind = SRV_BODY_MULTIPART;
    else
        return send_problem(rq, conn, API_CODE_UNSUPPORTED_MEDIA, NULL,
                            "Content-Type '%s' is not one of application/json, model/obj, "
                            "text/plain, multipart/form-data (for curl --data-binary, add "
                            "-H 'Content-Type: model/obj')",
                            mt);

    /* How long it is: refuse before reading. */
    const char *cl = MHD_lookup_connection_value(conn, MHD_HEADER_KIND, "Content-Length");
    const char *te = MHD_lookup_connection_value(conn, MHD_HEADER_KIND, "Transfer-Encoding");
    char te_lower[64] = "";
    if (te)
        media_type(te, te_lower, sizeof te_lower);
    bool chunked = strstr(te_lower, "chunked") != NULL;
    unsigned long long length = 0;
    if (cl && !chunked) {
        if (!parse_length(cl, &length))
            return send_problem(rq, conn, API_CODE_BAD_PARAMETER, NULL,
                                "Content-Length '%s' is not a number", cl);
        if (length > s->cfg.max_body)
            return send_problem(rq, conn, API_CODE_BODY_TOO_LARGE, NULL,
                                "the body has %llu bytes; the limit (--max-body) is %zu", length,
                                s->cfg.max_body);
    } else if (!chunked) {
        return send_problem(rq, conn, API_CODE_LENGTH_REQUIRED, NULL,
                            "a POST body needs Content-Length or chunked Transfer-Encoding");
    }
    if (cl && !chunked && length == 0)
        return send_problem(rq, conn, API_CODE_MISSING_MESH, NULL, "the request body is empty");

    /* A full queue answers now, before the client uploads anything. */
    if (srv_pool_is_full(s->pool)) {
        srv_metrics_event(s->metrics, SRV_EV_QUEUE_REJECTED);
        return send_problem(rq, conn, API_CODE_QUEUE_FULL, NULL,
                            "all %d workers are busy and %d jobs are queued; retry later",
                            srv_pool_workers(s->pool), srv_pool_capacity(s->pool));
    }

    if (MHD_get_connection_values(conn, MHD_GET_ARGUMENT_KIND, copy_query, rq) < 0)
        return MHD_NO;
    if (rq->kind == SRV_BODY_MULTIPART) {
        rq->is_multipart = true;
        if (!srv_multipart_begin(&rq->mp, conn))
            return send_problem(rq, conn, API_CODE_MALFORMED_MULTIPART, NULL, "%s", rq->mp.error);
    } else if (length > 0) {
        /* One buffer of the announced size: no reallocation, no copy. */
        rq->body = malloc((size_t)length + 1);
        if (!rq->body)
            return send_problem(rq, conn, API_CODE_INTERNAL, NULL, "no memory for a %llu-byte body",
                                length);
        rq->cap = (size_t)length + 1;
        rq->body[0] = '\0';
    }
    rq->phase = PH_BODY;
    return MHD_YES;
}

static void body_piece(struct request *rq, const char *data, size_t size)
{
    size_t max = rq->srv->cfg.max_body;
    rq->received += size;
    if (rq->too_large)
        return;
    if (rq->received > max) {
        /* Chunked and over the limit: stop keeping the bytes; the 413 goes
         * out at the end of the body (libmicrohttpd cannot answer mid-upload). */
        rq->too_large = true;
        free(rq->body);
        rq->body = NULL;
        rq->len = rq->cap = 0;
        srv_multipart_free(&rq->mp);
        return;
    }
    if (rq->is_multipart) {
        srv_multipart_feed(&rq->mp, data, size);
        return;
    }
    if (rq->len + size + 1 > rq->cap) {
        size_t cap = rq->cap ? rq->cap : 65536;
        while (cap < rq->len + size + 1)
            cap *= 2;
        if (cap > max + 1)
            cap = max + 1;
        char *p = realloc(rq->body, cap);
        if (!p) {
            rq->too_large = true; /* reported as 413: we cannot hold it */
            return;
        }
        rq->body = p;
        rq->cap = cap;
    }
    memcpy(rq->body + rq->len, data, size);
    rq->len += size;
    rq->body[rq->len] = '\0';
}

static enum MHD_Result end_of_body(struct request *rq, struct MHD_Connection *conn)
{
    struct srv_server *s = rq->srv;
    if (rq->too_large)
        return send_problem(rq, conn, API_CODE_BODY_TOO_LARGE, NULL,
                            "the body has %zu bytes or more; the limit (--max-body) is %zu",
                            rq->received, s->cfg.max_body);
    if (rq->is_multipart && !srv_multipart_end(&rq->mp))
        return send_problem(rq, conn, API_CODE_MALFORMED_MULTIPART, NULL, "%s", rq->mp.error);
    if (!rq->is_multipart && rq->len == 0)
        return send_problem(rq, conn, API_CODE_MISSING_MESH, NULL, "the request body is empty");

    struct srv_job *j = srv_job_new(s->jobs);
    if (!j)
        return send_problem(rq, conn, API_CODE_INTERNAL, NULL, "no memory for a job");
    snprintf(j->instance, sizeof j->instance, "%s", rq->path);
    j->in.kind = rq->kind;
    j->in.body = rq->body; /* moved: the job owns the body now */
    j->in.body_len = rq->len;
    rq->body = NULL;
    j->in.parts = rq->is_multipart ? srv_multipart_take(&rq->mp) : NULL;
    j->in.query = rq->query;
    rq->query = NULL;
    j->in.output = rq->output;
    j->in.limits.max_vertices = s->cfg.max_vertices;
    j->in.limits.max_grid_rows = s->cfg.max_grid_rows;
    j->in.limits.max_grid_cols = s->cfg.max_grid_cols;
    j->in.instance = j->instance;

    const union MHD_ConnectionInfo *ci =
        MHD_get_connection_info(conn, MHD_CONNECTION_INFO_CONNECTION_FD);
    int fd = ci ? (int)ci->connect_fd : -1;
    if (!srv_job_start(j, conn, fd, rq->t0 + s->cfg.job_timeout)) {
        srv_job_release(j);
        if (atomic_load(&s->draining))
            return send_problem(rq, conn, API_CODE_SHUTTING_DOWN, NULL,
                                "the service is shutting down; retry on another instance");
        srv_metrics_event(s->metrics, SRV_EV_QUEUE_REJECTED);
        return send_problem(rq, conn, API_CODE_QUEUE_FULL, NULL,
                            "all %d workers are busy and %d jobs are queued; retry later",
                            srv_pool_workers(s->pool), srv_pool_capacity(s->pool));
    }
    rq->job = j;
    rq->phase = PH_SUSPENDED;
    return MHD_YES;
}

/* After the resume: the job has been answered. */
static enum MHD_Result answer_job(struct request *rq, struct MHD_Connection *conn)
{
    struct srv_job *j = rq->job;
    rq->vertices = j->out.vertices;
    if (j->client_gone)
        return MHD_NO; /* nobody to answer: close */
    return send_buffer(rq, conn, j->out.status, j->out.content_type, &j->out.body, NULL,
                       j->out.status == 503 ? 1 : 0, j->out.status == 503);
}

/* ------------------------------------------------------------------ */
/* libmicrohttpd callbacks */

static int find_route(const char *url)
{
    for (int i = 0; i < SRV_ROUTE_COUNT; i++)
        if (!strcmp(url, routes[i].path))
            return i;
    return -1;
}

static enum MHD_Result first_call(struct request *rq, struct MHD_Connection *conn,
                                  const char *method)
{
    int id = find_route(rq->path);
    if (id < 0)
        return send_problem(rq, conn, API_CODE_NOT_FOUND, NULL, "no route %s %s", method, rq->path);
    rq->route = id;
    bool is_get = !strcmp(routes[id].method, "GET");
    if (is_get) {
        if (strcmp(method, "GET") != 0 && strcmp(method, "HEAD") != 0)
            return send_problem(rq, conn, API_CODE_METHOD_NOT_ALLOWED, "GET, HEAD",
                                "%s supports GET and HEAD, not %s", rq->path, method);
        rq->phase = PH_GET;
        return MHD_YES;
    }
    if (strcmp(method, routes[id].method) != 0)
        return send_problem(rq, conn, API_CODE_METHOD_NOT_ALLOWED, routes[id].method,
                            "%s supports %s, not %s", rq->path, routes[id].method, method);
    rq->counted_solve = true;
    atomic_fetch_add(&rq->srv->solves_in_flight, 1);
    return begin_parameterize(rq, conn);
}

static enum MHD_Result access_handler(void *cls, struct MHD_Connection *conn, const char *url,
                                      const char *method, const char *version,
                                      const char *upload_data, size_t *upload_data_size,
                                      void **con_cls)
{
    struct srv_server *s = cls;
    struct request *rq = *con_cls;
    (void)version;
    if (!rq) {
        rq = calloc(1, sizeof *rq);
        if (!rq)
            return MHD_NO;
        rq->srv = s;
        rq->t0 = srv_now();
        rq->route = SRV_ROUTE_OTHER;
        rq->vertices = -1;
        snprintf(rq->method, sizeof rq->method, "%s", method);
        snprintf(rq->path, sizeof rq->path, "%s", url);
        atomic_fetch_add(&s->in_flight, 1);
        *con_cls = rq;
        return first_call(rq, conn, method);
    }
    switch (rq->phase) {
    case PH_GET:
        if (*upload_data_size) {
            *upload_data_size = 0; /* a body on a GET is ignored */
            return MHD_YES;
        }
        return get_route(rq, conn);
    case PH_BODY:
        if (*upload_data_size) {
            body_piece(rq, upload_data, *upload_data_size);
            *upload_data_size = 0;
            return MHD_YES;
        }
        return end_of_body(rq, conn);
    case PH_SUSPENDED:
        return answer_job(rq, conn);
    default:
        *upload_data_size = 0;
        return MHD_YES;
    }
}

static void request_completed(void *cls, struct MHD_Connection *conn, void **con_cls,
                              enum MHD_RequestTerminationCode toe)
{
    struct srv_server *s = cls;
    struct request *rq = *con_cls;
    (void)conn;
    if (!rq)
        return;
    *con_cls = NULL;
    /* 499 (the nginx convention): the client closed before an answer. */
    int status = rq->status ? rq->status : 499;
    if (toe != MHD_REQUEST_TERMINATED_COMPLETED_OK && rq->status == 0)
        status = 499;
    if (rq->job && rq->vertices < 0 && rq->job->answered)
        rq->vertices = rq->job->out.vertices;
    if (rq->status == 0)
        srv_metrics_request(s->metrics, rq->route, status); /* 499 */
    srv_log_request(rq->method, rq->path, status, rq->bytes, (srv_now() - rq->t0) * 1000,
                    rq->vertices);
    srv_job_release(rq->job);
    free(rq->body);
    srv_multipart_free(&rq->mp);
    srv_parts_free(rq->query);
    if (rq->counted_solve)
        atomic_fetch_sub(&s->solves_in_flight, 1);
    free(rq);
    atomic_fetch_sub(&s->in_flight, 1);
}

/* libmicrohttpd's own messages, as event lines in the --log-format. */
static void mhd_log(void *cls, const char *fmt, va_list ap)
{
    char msg[512];
    (void)cls;
    vsnprintf(msg, sizeof msg, fmt, ap);
    size_t n = strlen(msg);
    while (n > 0 && (msg[n - 1] == '\n' || msg[n - 1] == '\r'))
        msg[--n] = '\0';
    if (n > 0)
        srv_log_event(msg);
}

/* ------------------------------------------------------------------ */

bool srv_http_start(struct srv_server *s, char *url, size_t urllen, char *err, size_t errlen)
{
    struct sockaddr_in sin;
    struct sockaddr_in6 sin6;
    struct sockaddr *sa;
    /* A small pool of internal polling threads (--http-threads) with
     * poll(), not epoll: libmicrohttpd 0.9.75's edge-triggered epoll mode
     * misses a client's FIN that arrives with the last bytes of a truncated
     * body, leaving the request open until the idle timeout (measured
     * here with epoll: 782 of 800 truncated requests stuck; with poll:
     * none of 1000). With a few dozen connections per thread poll costs
     * the same. TURBO: read and write before asking whether the socket is
     * ready. */
    unsigned flags = MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_POLL | MHD_ALLOW_SUSPEND_RESUME |
                     MHD_USE_ITC | MHD_USE_TURBO | MHD_USE_ERROR_LOG;
    bool v6 = false;
    memset(&sin, 0, sizeof sin);
    memset(&sin6, 0, sizeof sin6);
    if (inet_pton(AF_INET, s->cfg.bind, &sin.sin_addr) == 1) {
        sin.sin_family = AF_INET;
        sin.sin_port = htons((uint16_t)s->cfg.port);
        sa = (struct sockaddr *)&sin;
    } else if (inet_pton(AF_INET6, s->cfg.bind, &sin6.sin6_addr) == 1) {
        sin6.sin6_family = AF_INET6;
        sin6.sin6_port = htons((uint16_t)s->cfg.port);
        sa = (struct sockaddr *)&sin6;
        flags |= MHD_USE_IPv6;
        v6 = true;
    } else {
        snprintf(err, errlen, "--bind: '%s' is not an IPv4 or IPv6 address", s->cfg.bind);
        return false;
    }
    s->quiesced = false;
    s->mhd = MHD_start_daemon(flags, (uint16_t)s->cfg.port, NULL, NULL, access_handler, s,
                              MHD_OPTION_EXTERNAL_LOGGER, mhd_log, NULL, MHD_OPTION_SOCK_ADDR, sa,
                              MHD_OPTION_THREAD_POOL_SIZE, (unsigned)s->cfg.http_threads,
                              MHD_OPTION_NOTIFY_COMPLETED, request_completed, s,
                              MHD_OPTION_CONNECTION_TIMEOUT, (unsigned)ceil(s->cfg.idle_timeout),
                              MHD_OPTION_CONNECTION_MEMORY_LIMIT, (size_t)256 * 1024,
                              MHD_OPTION_LISTEN_BACKLOG_SIZE, (unsigned)1024, MHD_OPTION_END);
    if (!s->mhd) {
        snprintf(err, errlen, "cannot listen on %s port %d: %s", s->cfg.bind, s->cfg.port,
                 strerror(errno));
        return false;
    }
    const union MHD_DaemonInfo *di = MHD_get_daemon_info(s->mhd, MHD_DAEMON_INFO_BIND_PORT);
    unsigned port = di ? di->port : (unsigned)s->cfg.port;
    snprintf(url, urllen, v6 ? "http://[%s]:%u" : "http://%s:%u", s->cfg.bind, port);
    return true;
}

void srv_http_quiesce(struct srv_server *s)
{
    atomic_store(&s->draining, true);
    if (s->mhd && !s->quiesced) {
        MHD_socket fd = MHD_quiesce_daemon(s->mhd);
        s->quiesced = true;
        /* Closed at once, so new connections are refused (a load balancer
         * retries them elsewhere) instead of waiting in the backlog until
         * the drain ends and then being reset. */
        if (fd != MHD_INVALID_SOCKET)
            close(fd);
    }
}

void srv_http_stop(struct srv_server *s)
{
    if (s->mhd)
        MHD_stop_daemon(s->mhd);
    s->mhd = NULL;
}

/*
 * http_post.c -- POST /v1/parameterize: negotiation and size checks before
 * the body, the body itself (one buffer, or multipart parts decoded as they
 * arrive), and the hand-over to a worker (server/job.h).
 */
#include "server/http_request.h"

#include <ctype.h>
#include <errno.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/output.h"
#include "api/params.h"

/* What to answer with: a row of api/output.h, from ?output= and Accept. */
static bool negotiate(struct request *rq, struct MHD_Connection *conn, struct api_error *err)
{
    const char *accept = MHD_lookup_connection_value(conn, MHD_HEADER_KIND, "Accept");
    const char *output = MHD_lookup_connection_value(conn, MHD_GET_ARGUMENT_KIND, "output");
    const char *format = MHD_lookup_connection_value(conn, MHD_GET_ARGUMENT_KIND, "format");
    struct api_value o, f;
    memset(&o, 0, sizeof o);
    memset(&f, 0, sizeof f);
    if ((output && !api_param_parse_text(API_P_OUTPUT, output, &o, err)) ||
        (format && !api_param_parse_text(API_P_FORMAT, format, &f, err)))
        return false;
    rq->format = api_output_negotiate(output ? o.index : -1, format ? f.index : -1, accept, err);
    return rq->format >= 0;
}

/* What the body is, from its Content-Type (none: by content). */
static bool body_kind(struct request *rq, struct MHD_Connection *conn, struct api_error *err)
{
    const char *ctype = MHD_lookup_connection_value(conn, MHD_HEADER_KIND, "Content-Type");
    return api_body_kind_of(ctype, &rq->kind, err);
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

/* How long the body is: refused before it is read when that is known. */
static bool body_length(struct request *rq, struct MHD_Connection *conn, unsigned long long *length,
                        struct api_error *err)
{
    size_t max = rq->srv->cfg.max_body;
    const char *cl = MHD_lookup_connection_value(conn, MHD_HEADER_KIND, "Content-Length");
    const char *te = MHD_lookup_connection_value(conn, MHD_HEADER_KIND, "Transfer-Encoding");
    char te_lower[64] = "";
    if (te)
        api_media_type(te, te_lower, sizeof te_lower);
    *length = 0;
    if (strstr(te_lower, "chunked"))
        return true;
    if (!cl)
        return api_fail(err, API_CODE_LENGTH_REQUIRED,
                        "a POST body needs Content-Length or chunked Transfer-Encoding");
    if (!parse_length(cl, length))
        return api_fail(err, API_CODE_BAD_PARAMETER, "Content-Length '%s' is not a number", cl);
    if (*length > max)
        return api_fail(err, API_CODE_BODY_TOO_LARGE,
                        "the body has %llu bytes; the limit (--max-body) is %zu", *length, max);
    if (*length == 0)
        return api_fail(err, API_CODE_MISSING_MESH, "the request body is empty");
    return true;
}

static enum MHD_Result copy_query(void *cls, enum MHD_ValueKind kind, const char *key,
                                  const char *value)
{
    struct request *rq = cls;
    (void)kind;
    if (!value)
        value = "";
    return api_parts_add(&rq->query, key, value, strlen(value)) ? MHD_YES : MHD_NO;
}

static enum MHD_Result queue_full(struct request *rq, struct MHD_Connection *conn)
{
    struct srv_server *s = rq->srv;
    srv_metrics_event(s->metrics, SRV_EV_QUEUE_REJECTED);
    return srv_send_problem(rq, conn, API_CODE_QUEUE_FULL, NULL,
                            "all %d workers are busy and %d jobs are queued; retry later",
                            srv_pool_workers(s->pool), srv_pool_capacity(s->pool));
}

static enum MHD_Result shutting_down(struct request *rq, struct MHD_Connection *conn)
{
    return srv_send_problem(rq, conn, API_CODE_SHUTTING_DOWN, NULL,
                            "the service is shutting down; retry on another instance");
}

enum MHD_Result srv_post_begin(struct request *rq, struct MHD_Connection *conn)
{
    struct srv_server *s = rq->srv;
    struct api_error err;
    unsigned long long length;
    memset(&err, 0, sizeof err);
    if (atomic_load(&s->draining))
        return shutting_down(rq, conn);
    if (!negotiate(rq, conn, &err) || !body_kind(rq, conn, &err) ||
        !body_length(rq, conn, &length, &err))
        return srv_send_error(rq, conn, &err, NULL);
    /* A full queue answers now, before the client uploads anything. */
    if (srv_pool_is_full(s->pool))
        return queue_full(rq, conn);
    if (MHD_get_connection_values(conn, MHD_GET_ARGUMENT_KIND, copy_query, rq) < 0)
        return MHD_NO;
    if (rq->kind == API_BODY_MULTIPART) {
        rq->is_multipart = true;
        if (!srv_multipart_begin(&rq->mp, conn))
            return srv_send_problem(rq, conn, API_CODE_MALFORMED_MULTIPART, NULL, "%s",
                                    rq->mp.error);
    } else if (length > 0) {
        /* One buffer of the announced size: no reallocation, no copy. */
        rq->body = malloc((size_t)length + 1);
        if (!rq->body)
            return srv_send_problem(rq, conn, API_CODE_OUT_OF_MEMORY, NULL,
                                    "no memory for a %llu-byte body", length);
        rq->cap = (size_t)length + 1;
        rq->body[0] = '\0';
    }
    rq->phase = PH_BODY;
    return MHD_YES;
}

/* Appends to the one body buffer, growing it geometrically up to the limit. */
static void append(struct request *rq, const char *data, size_t size)
{
    size_t max = rq->srv->cfg.max_body;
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

void srv_post_body_piece(struct request *rq, const char *data, size_t size)
{
    rq->received += size;
    if (rq->too_large)
        return;
    if (rq->received > rq->srv->cfg.max_body) {
        /* Chunked and over the limit: stop keeping the bytes; the 413 goes
         * out at the end of the body (libmicrohttpd cannot answer mid-upload). */
        rq->too_large = true;
        free(rq->body);
        rq->body = NULL;
        rq->len = rq->cap = 0;
        srv_multipart_free(&rq->mp);
    } else if (rq->is_multipart) {
        srv_multipart_feed(&rq->mp, data, size);
    } else {
        append(rq, data, size);
    }
}

/* The job for the body: it takes over the body, the parts and the query. */
static struct srv_job *make_job(struct request *rq)
{
    struct srv_server *s = rq->srv;
    struct srv_job *j = srv_job_new(s->jobs);
    if (!j)
        return NULL;
    snprintf(j->instance, sizeof j->instance, "%s", rq->path);
    j->in.kind = rq->kind;
    j->in.body = rq->body;
    j->in.body_len = rq->len;
    rq->body = NULL;
    j->in.parts = rq->is_multipart ? srv_multipart_take(&rq->mp) : NULL;
    j->in.query = rq->query;
    rq->query = NULL;
    j->in.format = rq->format;
    j->in.limits.max_vertices = s->cfg.max_vertices;
    j->in.limits.max_grid_rows = s->cfg.max_grid[0];
    j->in.limits.max_grid_cols = s->cfg.max_grid[1];
    j->in.exec = &s->exec.exec;
    j->in.instance = j->instance;
    return j;
}

enum MHD_Result srv_post_end(struct request *rq, struct MHD_Connection *conn)
{
    struct srv_server *s = rq->srv;
    if (rq->too_large)
        return srv_send_problem(rq, conn, API_CODE_BODY_TOO_LARGE, NULL,
                                "the body has %zu bytes or more; the limit (--max-body) is %zu",
                                rq->received, s->cfg.max_body);
    if (rq->is_multipart && !srv_multipart_end(&rq->mp))
        return srv_send_problem(rq, conn, API_CODE_MALFORMED_MULTIPART, NULL, "%s", rq->mp.error);
    if (!rq->is_multipart && rq->len == 0)
        return srv_send_problem(rq, conn, API_CODE_MISSING_MESH, NULL, "the request body is empty");
    struct srv_job *j = make_job(rq);
    if (!j)
        return srv_send_problem(rq, conn, API_CODE_OUT_OF_MEMORY, NULL, "no memory for a job");
    const union MHD_ConnectionInfo *ci =
        MHD_get_connection_info(conn, MHD_CONNECTION_INFO_CONNECTION_FD);
    int fd = ci ? (int)ci->connect_fd : -1;
    if (!srv_job_start(j, conn, fd, rq->t0 + s->cfg.job_timeout)) {
        srv_job_release(j);
        return atomic_load(&s->draining) ? shutting_down(rq, conn) : queue_full(rq, conn);
    }
    rq->job = j;
    rq->phase = PH_SUSPENDED;
    return MHD_YES;
}

/* After the resume: the job has been answered. */
enum MHD_Result srv_post_answer(struct request *rq, struct MHD_Connection *conn)
{
    struct srv_job *j = rq->job;
    rq->vertices = j->out.vertices;
    if (j->client_gone)
        return MHD_NO; /* nobody to answer: close */
    return srv_send_buffer(rq, conn, j->out.status, j->out.content_type, &j->out.body, NULL,
                           j->out.status == 503 ? 1 : 0, j->out.status == 503);
}

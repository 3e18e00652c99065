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

/* Content-Encoding: identity, or a decoder for gzip and deflate. */
static bool body_encoding(struct request *rq, struct MHD_Connection *conn, struct api_error *err)
{
    const char *ce = MHD_lookup_connection_value(conn, MHD_HEADER_KIND, "Content-Encoding");
    enum api_encoding enc;
    if (!api_encoding_parse(ce, &enc, err))
        return false;
    if (enc != API_ENCODING_IDENTITY && !(rq->gz = api_gunzip_new(enc, rq->srv->cfg.max_body, err)))
        return false;
    return true;
}

/* The body must fit in --max-memory (never: 413; not now: 503). */
static bool body_memory(struct request *rq, unsigned long long length, struct api_error *err)
{
    struct srv_memory *m = rq->srv->memory;
    size_t limit = srv_memory_limit(m), used = srv_memory_used(m);
    if (length > limit)
        return api_fail(err, API_CODE_JOB_TOO_LARGE,
                        "the body has %llu bytes; more than --max-memory (%zu) can hold", length,
                        limit);
    if (length > limit - (used < limit ? used : limit))
        return api_fail(err, API_CODE_OUT_OF_MEMORY,
                        "the body has %llu bytes and %zu of the %zu bytes of --max-memory are "
                        "in use; retry later",
                        length, used, limit);
    return true;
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
        !body_length(rq, conn, &length, &err) || !body_memory(rq, length, &err) ||
        !body_encoding(rq, conn, &err))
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
    }
    /* Nothing is allocated for the body yet: its buffer grows as it
     * arrives (an announced length costs nothing until it is sent). */
    rq->announced = (size_t)length;
    rq->accepts_gzip =
        api_accepts_gzip(MHD_lookup_connection_value(conn, MHD_HEADER_KIND, "Accept-Encoding"));
    rq->phase = PH_BODY;
    return MHD_YES;
}

/* Stops keeping the body; the answer goes out at its end (libmicrohttpd
 * cannot answer mid-upload). */
/* The body is answered err at its end; what it held is freed now. */
static void body_fail(struct request *rq, const struct api_error *err)
{
    rq->body_failed = true;
    rq->body_err = *err;
    srv_post_free(rq);
    rq->len = rq->cap = 0;
}

/* Takes budget so that the body holds `bytes` in all; false with the body
 * failed (503) when --max-memory is taken. */
static bool charge(struct request *rq, size_t bytes)
{
    struct srv_memory *m = rq->srv->memory;
    if (bytes <= rq->charged)
        return true;
    if (srv_memory_take(m, bytes - rq->charged)) {
        rq->charged = bytes;
        return true;
    }
    struct api_error err;
    api_fail(&err, API_CODE_OUT_OF_MEMORY,
             "the body needs %zu bytes and %zu of the %zu bytes of --max-memory are in use; "
             "retry later",
             bytes, srv_memory_used(m), srv_memory_limit(m));
    body_fail(rq, &err);
    return false;
}

/* Appends to the one body buffer, grown geometrically from 16 KiB up to
 * the announced length (or --max-body when chunked). */
static void append(struct request *rq, const char *data, size_t size)
{
    size_t max = (rq->announced ? rq->announced : rq->srv->cfg.max_body) + 1;
    if (rq->len + size + 1 > rq->cap) {
        size_t cap = rq->cap ? rq->cap : 16384;
        while (cap < rq->len + size + 1)
            cap *= 2;
        if (cap > max)
            cap = max;
        if (cap < rq->len + size + 1)
            cap = rq->len + size + 1; /* more than announced: libmicrohttpd stops it */
        if (!charge(rq, cap))
            return;
        char *p = realloc(rq->body, cap);
        if (!p) {
            struct api_error err;
            api_fail(&err, API_CODE_OUT_OF_MEMORY, "no memory for a %zu-byte body", cap);
            body_fail(rq, &err);
            return;
        }
        rq->body = p;
        rq->cap = cap;
    }
    memcpy(rq->body + rq->len, data, size);
    rq->len += size;
    rq->body[rq->len] = '\0';
}

/* A piece of a compressed body: decoded into rq->plain (multipart: and
 * handed on at once), the decoded size held to --max-body. */
static void decode(struct request *rq, const char *data, size_t size)
{
    struct api_error err;
    if (!api_gunzip_feed(rq->gz, data, size, &rq->plain, &err)) {
        body_fail(rq, &err);
        return;
    }
    if (rq->is_multipart) {
        if (!charge(rq, api_gunzip_decoded(rq->gz)))
            return;
        srv_multipart_feed(&rq->mp, rq->plain.data ? rq->plain.data : "", rq->plain.len);
        rq->plain.len = 0;
    } else {
        charge(rq, rq->plain.cap);
    }
}

void srv_post_body_piece(struct request *rq, const char *data, size_t size)
{
    struct api_error err;
    rq->received += size;
    if (rq->body_failed)
        return;
    if (rq->received > rq->srv->cfg.max_body) {
        /* Chunked and over the limit. */
        api_fail(&err, API_CODE_BODY_TOO_LARGE,
                 "the body has %zu bytes or more; the limit (--max-body) is %zu", rq->received,
                 rq->srv->cfg.max_body);
        body_fail(rq, &err);
    } else if (rq->gz) {
        decode(rq, data, size);
    } else if (rq->is_multipart) {
        if (charge(rq, rq->received))
            srv_multipart_feed(&rq->mp, data, size);
    } else {
        append(rq, data, size);
    }
}

void srv_post_free(struct request *rq)
{
    free(rq->body);
    rq->body = NULL;
    api_buf_free(&rq->plain);
    srv_multipart_free(&rq->mp);
    api_gunzip_free(rq->gz);
    rq->gz = NULL;
    if (rq->charged)
        srv_memory_give(rq->srv->memory, rq->charged);
    rq->charged = 0;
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
    j->in.max_response = s->cfg.max_response;
    j->in.admit = srv_job_admit;
    j->in.admit_ctx = j;
    j->memory = s->memory;
    j->memory_wait = s->cfg.memory_wait;
    j->gzip_answer = rq->accepts_gzip;
    j->charged = rq->charged; /* the body's bytes: the job's now */
    rq->charged = 0;
    j->in.exec = &s->exec.exec;
    j->in.instance = j->instance;
    return j;
}

enum MHD_Result srv_post_end(struct request *rq, struct MHD_Connection *conn)
{
    struct srv_server *s = rq->srv;
    struct api_error err;
    if (rq->gz && !rq->body_failed && !api_gunzip_finish(rq->gz, &err))
        body_fail(rq, &err);
    if (rq->body_failed)
        return srv_send_error(rq, conn, &rq->body_err, NULL);
    if (rq->gz && !rq->is_multipart) { /* the decoded body is the body */
        rq->body = rq->plain.data;
        rq->len = rq->plain.len;
        rq->cap = rq->plain.cap;
        api_buf_init(&rq->plain);
    }
    if (rq->is_multipart && !srv_multipart_end(&rq->mp))
        return srv_send_problem(
            rq, conn, rq->mp.nomem ? API_CODE_OUT_OF_MEMORY : API_CODE_MALFORMED_MULTIPART, NULL,
            "%s", rq->mp.error);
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
    rq->gzipped = j->gzipped;
    return srv_send_buffer(rq, conn, j->out.status, j->out.content_type, &j->out.body, NULL,
                           j->out.status == 503 ? 1 : 0, j->out.status == 503);
}

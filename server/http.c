/*
 * http.c -- see http.h: the libmicrohttpd daemon, the route table and the
 * per-request life cycle (http_request.h explains the phases). Answers are
 * in http_reply.c, the GET routes in http_get.c, POST /v1/parameterize in
 * http_post.c.
 */
#include "server/http.h"

#include <arpa/inet.h>
#include <errno.h>
#include <math.h>
#include <netinet/in.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "platform/fd_limit.h"
#include "server/http_request.h"
#include "server/log.h"
#include "server/mhd_errors.h"
#include "server/routes.h"

/* Bytes of a chunked body read past --max-body before the connection is
 * closed instead of answered. */
#define DISCARD_MAX ((size_t)16 << 20)

/* libmicrohttpd's memory per connection (request line, headers, read
 * buffer): well above the limits http_framing.c enforces, so that they, not
 * libmicrohttpd's HTML answers, refuse requests that pass them. Pages are
 * touched only as bytes arrive. */
#define SRV_CONNECTION_MEMORY ((size_t)512 * 1024)

struct route {
    const char *method, *path;
    enum srv_route_match match;
};

static const struct route routes[SRV_ROUTE_COUNT] = {
#define SRV_ROUTE_ROW_(id, method, path, match) [id] = {method, path, match},
    SRV_ROUTES(SRV_ROUTE_ROW_)
#undef SRV_ROUTE_ROW_
};

/* ------------------------------------------------------------------ */
/* libmicrohttpd callbacks */

static int find_route(const char *url)
{
    for (int i = 0; i < SRV_ROUTE_COUNT; i++) {
        const char *p = routes[i].path;
        if (routes[i].match == SRV_PREFIX ? !strncmp(url, p, strlen(p)) : !strcmp(url, p))
            return i;
    }
    return -1;
}

static enum MHD_Result first_call(struct request *rq, struct MHD_Connection *conn,
                                  const char *method)
{
    int id = find_route(rq->path);
    if (id < 0)
        return srv_send_problem(rq, conn, API_CODE_NOT_FOUND, NULL, "no route %s %s", method,
                                rq->path);
    rq->route = id;
    bool is_get = !strcmp(routes[id].method, "GET");
    if (is_get) {
        if (strcmp(method, "GET") != 0 && strcmp(method, "HEAD") != 0)
            return srv_send_problem(rq, conn, API_CODE_METHOD_NOT_ALLOWED, "GET, HEAD",
                                    "%s supports GET and HEAD, not %s", rq->path, method);
        rq->phase = PH_GET;
        return MHD_YES;
    }
    if (strcmp(method, routes[id].method) != 0)
        return srv_send_problem(rq, conn, API_CODE_METHOD_NOT_ALLOWED, routes[id].method,
                                "%s supports %s, not %s", rq->path, routes[id].method, method);
    rq->counted_solve = true;
    atomic_fetch_add(&rq->srv->solves_in_flight, 1);
    return srv_post_begin(rq, conn);
}

/* The first call: the request line and headers are in. */
static enum MHD_Result headers_in(struct request *rq, struct MHD_Connection *conn,
                                  const char *method, const char *version)
{
    enum MHD_Result r;
    srv_guard_headers_in(conn);
    if (srv_framing_check(rq, conn, version, &r))
        r = first_call(rq, conn, method);
    if (rq->phase == PH_DONE)
        srv_guard_body_done(conn); /* answered: the body will not be read */
    return r;
}

static enum MHD_Result access_handler(void *cls, struct MHD_Connection *conn, const char *url,
                                      const char *method, const char *version,
                                      const char *upload_data, size_t *upload_data_size,
                                      void **con_cls)
{
    struct srv_server *s = cls;
    struct request *rq = *con_cls;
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
        return headers_in(rq, conn, method, version);
    }
    if (*upload_data_size)
        srv_guard_body_bytes(conn, *upload_data_size);
    else
        srv_guard_body_done(conn);
    switch (rq->phase) {
    case PH_GET:
        if (*upload_data_size) {
            /* A body on a GET is ignored, up to --max-body: then closed. */
            rq->received += *upload_data_size;
            *upload_data_size = 0;
            return rq->received > s->cfg.max_body ? MHD_NO : MHD_YES;
        }
        return srv_get_route(rq, conn);
    case PH_BODY:
        if (*upload_data_size) {
            srv_post_body_piece(rq, upload_data, *upload_data_size);
            *upload_data_size = 0;
            /* A chunked body past --max-body is read on (to answer 413 at
             * its end) only so far: a chunk size of 2^64-1 never ends. */
            if (rq->received > s->cfg.max_body && rq->received - s->cfg.max_body > DISCARD_MAX)
                return MHD_NO;
            return MHD_YES;
        }
        return srv_post_end(rq, conn);
    case PH_SUSPENDED:
        return srv_post_answer(rq, conn);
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
    srv_guard_request_done(conn);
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
    srv_post_free(rq);
    api_parts_free(rq->query);
    if (rq->counted_solve)
        atomic_fetch_sub(&s->solves_in_flight, 1);
    free(rq);
    atomic_fetch_sub(&s->in_flight, 1);
}

/* libmicrohttpd's own messages, as event lines in the --log-format, at most
 * MHD_LOG_PER_SECOND a second: it writes one per refused request, and a
 * hostile client must not flood the log. */
#define MHD_LOG_PER_SECOND 5

static bool mhd_log_throttled(void)
{
    static atomic_long window = 0, lines = 0, dropped = 0;
    long now = (long)srv_now(), w = atomic_load(&window);
    if (w != now && atomic_compare_exchange_strong(&window, &w, now)) {
        atomic_store(&lines, 0);
        long n = atomic_exchange(&dropped, 0);
        char msg[96];
        snprintf(msg, sizeof msg, "%ld libmicrohttpd messages left out in the last second(s)", n);
        if (n > 0)
            srv_log_event(msg);
    }
    if (atomic_fetch_add(&lines, 1) < MHD_LOG_PER_SECOND)
        return false;
    atomic_fetch_add(&dropped, 1);
    return true;
}

static void mhd_log(void *cls, const char *fmt, va_list ap)
{
    char msg[512];
    (void)cls;
    if (mhd_log_throttled())
        return;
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
    /* poll(), not epoll: see docs/PERF.md, "HTTP polling". */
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
    long fds = platform_raise_fd_limit(); /* --max-connections' default reads the hard limit */
    char msg[200];
    snprintf(msg, sizeof msg,
             "at most %d connections, %d per address (%ld file descriptors); headers within %g s, "
             "bodies at %zu bytes/s or more",
             s->cfg.max_connections, s->cfg.max_connections_per_ip, fds, s->cfg.header_timeout,
             s->cfg.body_min_rate);
    srv_log_event(msg);
    srv_mhd_errors_count_in(s->metrics);
    s->guard = srv_guard_create(&s->cfg, s->metrics);
    if (!s->guard) {
        snprintf(err, errlen, "cannot start the connection guard");
        return false;
    }
    /* The guard enforces --max-connections (and logs, counts); libmicrohttpd's
     * own limit, split among its threads, is only a backstop above it. */
    unsigned backstop = (unsigned)s->cfg.max_connections + 4u * (unsigned)s->cfg.http_threads;
    s->mhd = MHD_start_daemon(
        flags, (uint16_t)s->cfg.port, srv_guard_accept, s->guard, access_handler, s,
        MHD_OPTION_EXTERNAL_LOGGER, mhd_log, NULL, MHD_OPTION_SOCK_ADDR, sa,
        MHD_OPTION_THREAD_POOL_SIZE, (unsigned)s->cfg.http_threads, MHD_OPTION_NOTIFY_COMPLETED,
        request_completed, s, MHD_OPTION_NOTIFY_CONNECTION, srv_guard_notify, s->guard,
        MHD_OPTION_URI_LOG_CALLBACK, srv_guard_uri, s->guard, MHD_OPTION_CONNECTION_LIMIT, backstop,
        MHD_OPTION_CONNECTION_TIMEOUT, (unsigned)ceil(s->cfg.idle_timeout),
        MHD_OPTION_CONNECTION_MEMORY_LIMIT, SRV_CONNECTION_MEMORY, MHD_OPTION_LISTEN_BACKLOG_SIZE,
        (unsigned)1024, MHD_OPTION_END);
    if (!s->mhd) {
        snprintf(err, errlen, "cannot listen on %s port %d: %s", s->cfg.bind, s->cfg.port,
                 strerror(errno));
        srv_guard_free(s->guard);
        s->guard = NULL;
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
    srv_guard_free(s->guard); /* after every connection closed */
    s->guard = NULL;
    srv_mhd_errors_count_in(NULL);
}

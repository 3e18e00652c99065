/*
 * http_get.c -- the GET routes: health, readiness, metrics, version, the
 * OpenAPI document and the web viewer's files (static_files.c).
 */
#include "server/http_request.h"

#include <stdatomic.h>

#include "core/ap.h"
#include "server/routes.h"
#include "server/static_files.h"

static enum MHD_Result json_text(struct request *rq, struct MHD_Connection *conn, int status,
                                 struct api_buf *b, int retry)
{
    return srv_send_buffer(rq, conn, status, api_ctype_json, b, NULL, retry, false);
}

static enum MHD_Result readyz(struct request *rq, struct MHD_Connection *conn, struct api_buf *b)
{
    struct srv_server *s = rq->srv;
    bool draining = atomic_load(&s->draining), full = srv_pool_is_full(s->pool);
    if (!draining && !full) {
        api_buf_puts(b, "{\"status\":\"ready\"}\n");
        return json_text(rq, conn, 200, b, 0);
    }
    api_buf_printf(b, "{\"status\":\"not ready\",\"reason\":\"%s\"}\n",
                   draining ? "shutting down" : "queue full");
    return json_text(rq, conn, 503, b, srv_retry_after_seconds(s));
}

static enum MHD_Result metrics(struct request *rq, struct MHD_Connection *conn, struct api_buf *b)
{
    struct srv_server *s = rq->srv;
    struct srv_gauges g = {
        .queue_depth = srv_pool_depth(s->pool),
        .queue_capacity = srv_pool_capacity(s->pool),
        .workers_busy = srv_pool_busy(s->pool),
        .workers = srv_pool_workers(s->pool),
        .requests_in_flight = atomic_load(&s->in_flight),
        .parameterize_in_flight = atomic_load(&s->solves_in_flight),
        .draining = atomic_load(&s->draining) ? 1 : 0,
        .connections = s->guard ? srv_guard_connections(s->guard) : 0,
    };
    srv_metrics_render(s->metrics, &g, b);
    return srv_send_buffer(rq, conn, 200, "text/plain; version=0.0.4; charset=utf-8", b, NULL, 0,
                           false);
}

static enum MHD_Result version(struct request *rq, struct MHD_Connection *conn, struct api_buf *b)
{
    struct srv_server *s = rq->srv;
    api_buf_puts(b, "{\"name\":\"anisoparam\",\"version\":");
    api_buf_json_string(b, AP_VERSION);
    api_buf_puts(b, ",\"api\":\"v1\",\"libmicrohttpd\":");
    api_buf_json_string(b, MHD_get_version());
    api_buf_puts(b, ",\"schemes\":[");
    for (int i = 0; ap_scheme_names[i]; i++) {
        api_buf_puts(b, i ? "," : "");
        api_buf_json_string(b, ap_scheme_names[i]);
    }
    api_buf_printf(b,
                   "],\"workers\":%d,\"queue\":%d,\"max_body\":%zu,"
                   "\"max_vertices\":%ld,\"max_grid\":[%d,%d]}\n",
                   srv_pool_workers(s->pool), srv_pool_capacity(s->pool), s->cfg.max_body,
                   s->cfg.max_vertices, s->cfg.max_grid[0], s->cfg.max_grid[1]);
    return json_text(rq, conn, 200, b, 0);
}

enum MHD_Result srv_get_route(struct request *rq, struct MHD_Connection *conn)
{
    struct api_buf b;
    api_buf_init(&b);
    switch (rq->route) {
    case SRV_ROUTE_LIVEZ:
        api_buf_puts(&b, "{\"status\":\"ok\"}\n");
        return json_text(rq, conn, 200, &b, 0);
    case SRV_ROUTE_READYZ:
        return readyz(rq, conn, &b);
    case SRV_ROUTE_METRICS:
        return metrics(rq, conn, &b);
    case SRV_ROUTE_VERSION:
        return version(rq, conn, &b);
    case SRV_ROUTE_OPENAPI:
        return srv_send_static(rq, conn, 200, api_ctype_json, rq->srv->openapi,
                               rq->srv->openapi_len);
    case SRV_ROUTE_VIEWER:
    case SRV_ROUTE_STATIC:
        return srv_static_answer(rq, conn);
    default:
        return srv_send_problem(rq, conn, API_CODE_INTERNAL, NULL, "route %d has no handler",
                                rq->route);
    }
}

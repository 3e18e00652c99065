/*
 * metrics.h -- the daemon's counters and histograms, rendered in the
 * Prometheus text exposition format by GET /metrics. Safe to update from
 * any thread.
 */
#ifndef SRV_METRICS_H
#define SRV_METRICS_H

#include "api/buf.h"
#include "server/routes.h"

enum srv_event {
    SRV_EV_QUEUE_REJECTED = 0, /* 503: queue full */
    SRV_EV_JOB_DROPPED,        /* client gone before its job started */
    SRV_EV_JOB_TIMED_OUT,      /* 504 */
    SRV_EV_JOB_DISCARDED,      /* finished after its answer was already sent */
    SRV_EV_HEADER_TIMEOUT,     /* closed: header not complete by --header-timeout */
    SRV_EV_BODY_TOO_SLOW,      /* closed: body slower than --body-min-rate */
    SRV_EV_MAX_CONNECTIONS,    /* refused: --max-connections open */
    SRV_EV_MAX_PER_IP,         /* refused: --max-connections-per-ip open from its address */
    SRV_EV_COUNT
};

struct srv_metrics;

struct srv_metrics *srv_metrics_create(void);
void srv_metrics_free(struct srv_metrics *m);

/* route: a srv_route_id or SRV_ROUTE_OTHER. */
void srv_metrics_request(struct srv_metrics *m, int route, int status);
/* One finished solve: wall seconds of ap_parameterize and the mesh size. */
void srv_metrics_solve(struct srv_metrics *m, double seconds, long vertices);
void srv_metrics_event(struct srv_metrics *m, enum srv_event ev);
/* Mean solve seconds so far (0 before the first), for Retry-After. */
double srv_metrics_mean_solve(struct srv_metrics *m);

struct srv_gauges {
    int queue_depth, queue_capacity, workers_busy, workers;
    int requests_in_flight;
    int parameterize_in_flight;
    int draining;
    int connections; /* open TCP connections */
};
void srv_metrics_render(struct srv_metrics *m, const struct srv_gauges *g, struct api_buf *out);

#endif

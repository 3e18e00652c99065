/*
 * metrics.c -- counters as C11 atomics (no lock on the request path);
 * the two histograms share one mutex, taken once per solve.
 */
#include "server/metrics.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>

#define STATUS_MIN 100
#define STATUS_MAX 599
#define NSTATUS    (STATUS_MAX - STATUS_MIN + 1)

static const double solve_buckets[] = {0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25,
                                       0.5,   1,      2.5,   5,    10,    30,   60,  300};
#define NSOLVE (sizeof solve_buckets / sizeof solve_buckets[0])
static const double mesh_buckets[] = {100, 1000, 10000, 100000, 1000000, 5000000};
#define NMESH (sizeof mesh_buckets / sizeof mesh_buckets[0])

struct histogram {
    unsigned long count[17]; /* per bucket (not cumulative), last = +Inf */
    unsigned long n;
    double sum;
};

struct srv_metrics {
    atomic_ulong requests[SRV_ROUTE_COUNT + 1][NSTATUS];
    atomic_ulong events[SRV_EV_COUNT];
    pthread_mutex_t mu;
    struct histogram solve, mesh;
};

static const char *route_label(int r)
{
    static const char *const paths[] = {
#define SRV_ROUTE_PATH_(id, method, path, match) path,
        SRV_ROUTES(SRV_ROUTE_PATH_)
#undef SRV_ROUTE_PATH_
    };
    return r >= 0 && r < SRV_ROUTE_COUNT ? paths[r] : "other";
}

static const char *const event_names[SRV_EV_COUNT] = {
    "anisoparam_queue_rejected_total",
    "anisoparam_jobs_dropped_total",
    "anisoparam_jobs_timed_out_total",
    "anisoparam_jobs_discarded_total",
    "anisoparam_connections_header_timeout_total",
    "anisoparam_connections_body_too_slow_total",
    "anisoparam_connections_refused_max_total",
    "anisoparam_connections_refused_per_ip_total",
};
static const char *const event_help[SRV_EV_COUNT] = {
    "Requests answered 503 because the job queue was full.",
    "Jobs dropped because their client disconnected before they started.",
    "Jobs answered 504 after --job-timeout.",
    "Solves that finished after their request had already been answered.",
    "Connections closed because a request header was not complete within --header-timeout.",
    "Connections closed because a request body arrived slower than --body-min-rate.",
    "Connections refused because --max-connections were open.",
    "Connections refused because --max-connections-per-ip were open from the address.",
};

struct srv_metrics *srv_metrics_create(void)
{
    struct srv_metrics *m = calloc(1, sizeof *m);
    if (!m)
        return NULL;
    for (int r = 0; r <= SRV_ROUTE_COUNT; r++)
        for (int s = 0; s < NSTATUS; s++)
            atomic_init(&m->requests[r][s], 0);
    for (int e = 0; e < SRV_EV_COUNT; e++)
        atomic_init(&m->events[e], 0);
    pthread_mutex_init(&m->mu, NULL);
    return m;
}

void srv_metrics_free(struct srv_metrics *m)
{
    if (!m)
        return;
    pthread_mutex_destroy(&m->mu);
    free(m);
}

void srv_metrics_request(struct srv_metrics *m, int route, int status)
{
    if (route < 0 || route > SRV_ROUTE_COUNT)
        route = SRV_ROUTE_OTHER;
    if (status < STATUS_MIN || status > STATUS_MAX)
        return;
    atomic_fetch_add_explicit(&m->requests[route][status - STATUS_MIN], 1, memory_order_relaxed);
}

void srv_metrics_event(struct srv_metrics *m, enum srv_event ev)
{
    atomic_fetch_add_explicit(&m->events[ev], 1, memory_order_relaxed);
}

static void observe(struct histogram *h, const double *bounds, size_t nb, double x)
{
    size_t i = 0;
    while (i < nb && x > bounds[i])
        i++;
    h->count[i]++;
    h->n++;
    h->sum += x;
}

void srv_metrics_solve(struct srv_metrics *m, double seconds, long vertices)
{
    pthread_mutex_lock(&m->mu);
    observe(&m->solve, solve_buckets, NSOLVE, seconds);
    observe(&m->mesh, mesh_buckets, NMESH, (double)vertices);
    pthread_mutex_unlock(&m->mu);
}

double srv_metrics_mean_solve(struct srv_metrics *m)
{
    pthread_mutex_lock(&m->mu);
    double mean = m->solve.n ? m->solve.sum / (double)m->solve.n : 0;
    pthread_mutex_unlock(&m->mu);
    return mean;
}

static void render_histogram(struct api_buf *out, const char *name, const char *help,
                             const struct histogram *h, const double *bounds, size_t nb)
{
    api_buf_printf(out, "# HELP %s %s\n# TYPE %s histogram\n", name, help, name);
    unsigned long cum = 0;
    for (size_t i = 0; i < nb; i++) {
        cum += h->count[i];
        api_buf_printf(out, "%s_bucket{le=\"%g\"} %lu\n", name, bounds[i], cum);
    }
    cum += h->count[nb];
    api_buf_printf(out, "%s_bucket{le=\"+Inf\"} %lu\n%s_sum ", name, cum, name);
    api_buf_number(out, h->sum);
    api_buf_printf(out, "\n%s_count %lu\n", name, h->n);
}

static void gauge(struct api_buf *out, const char *name, const char *help, long v)
{
    api_buf_printf(out, "# HELP %s %s\n# TYPE %s gauge\n%s %ld\n", name, help, name, name, v);
}

void srv_metrics_render(struct srv_metrics *m, const struct srv_gauges *g, struct api_buf *out)
{
    api_buf_puts(out, "# HELP anisoparam_http_requests_total HTTP requests answered, by route "
                      "and status.\n# TYPE anisoparam_http_requests_total counter\n");
    for (int r = 0; r <= SRV_ROUTE_COUNT; r++)
        for (int s = 0; s < NSTATUS; s++) {
            unsigned long n = atomic_load_explicit(&m->requests[r][s], memory_order_relaxed);
            if (n)
                api_buf_printf(out,
                               "anisoparam_http_requests_total{route=\"%s\",status=\"%d\"} %lu\n",
                               route_label(r), s + STATUS_MIN, n);
        }
    for (int e = 0; e < SRV_EV_COUNT; e++)
        api_buf_printf(out, "# HELP %s %s\n# TYPE %s counter\n%s %lu\n", event_names[e],
                       event_help[e], event_names[e], event_names[e],
                       atomic_load_explicit(&m->events[e], memory_order_relaxed));
    gauge(out, "anisoparam_queue_depth", "Jobs waiting for a worker.", g->queue_depth);
    gauge(out, "anisoparam_queue_capacity", "The pending-job limit (--queue).", g->queue_capacity);
    gauge(out, "anisoparam_workers_busy", "Workers running a solve.", g->workers_busy);
    gauge(out, "anisoparam_workers", "Solver threads (--workers).", g->workers);
    gauge(out, "anisoparam_requests_in_flight", "Requests received and not yet answered.",
          g->requests_in_flight);
    gauge(out, "anisoparam_parameterize_in_flight",
          "POST /v1/parameterize requests received and not yet completed.",
          g->parameterize_in_flight);
    gauge(out, "anisoparam_draining", "1 while shutting down.", g->draining);
    gauge(out, "anisoparam_connections_open", "Open client connections.", g->connections);
    pthread_mutex_lock(&m->mu);
    struct histogram solve = m->solve, mesh = m->mesh;
    pthread_mutex_unlock(&m->mu);
    render_histogram(out, "anisoparam_solve_seconds", "Wall time of one parameterization.", &solve,
                     solve_buckets, NSOLVE);
    render_histogram(out, "anisoparam_mesh_vertices", "Vertices of each solved mesh.", &mesh,
                     mesh_buckets, NMESH);
}

/*
 * main.c -- anisoparamd: configuration, startup, and the graceful stop.
 *
 * SIGTERM and SIGINT run a handler that writes one byte to a pipe, and main
 * waits on the pipe. (Blocking the signals and calling sigwait is not
 * enough: threads that libraries start before main, such as OpenBLAS's,
 * have them unblocked, and the default action there would kill the
 * process.) On a signal: stop accepting (MHD_quiesce_daemon), let the
 * requests in progress (running and queued jobs included) finish for up to
 * --grace seconds, answer whatever is left 503, close, exit 0. Later
 * signals during the drain are absorbed by the same handler.
 */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "platform/blas_threads.h"
#include "platform/process_tuning.h"
#include "server/config.h"
#include "server/http.h"
#include "server/job.h"
#include "server/log.h"
#include "server/metrics.h"
#include "server/openapi.h"
#include "server/worker_pool.h"

static int signal_pipe[2] = {-1, -1};
static volatile sig_atomic_t last_signal;

static void on_signal(int sig)
{
    int saved = errno;
    last_signal = sig;
    char b = 1;
    if (write(signal_pipe[1], &b, 1) < 0) {
        /* The pipe is full: a signal is already pending for main. */
    }
    errno = saved;
}

static bool install_signals(void)
{
    if (pipe(signal_pipe) != 0)
        return false;
    fcntl(signal_pipe[1], F_SETFL, O_NONBLOCK);
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    if (sigaction(SIGTERM, &sa, NULL) != 0 || sigaction(SIGINT, &sa, NULL) != 0)
        return false;
    signal(SIGPIPE, SIG_IGN);
    return true;
}

static void wait_for_signal(void)
{
    char b;
    while (read(signal_pipe[0], &b, 1) < 0 && errno == EINTR)
        ;
}

static void sleep_ms(int ms)
{
    struct timespec ts = {ms / 1000, (long)(ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

/* Waits until no request is in progress or the deadline passes. */
static bool wait_idle(struct srv_server *s, double deadline)
{
    while (atomic_load(&s->in_flight) > 0) {
        if (srv_now() >= deadline)
            return false;
        sleep_ms(10);
    }
    return true;
}

int main(int argc, char **argv)
{
    static struct srv_server s;
    char err[300], url[128];
    platform_tune_memory(argv); /* before OpenBLAS or any worker thread runs */
    setvbuf(stderr, NULL, _IOLBF, 0);
    srv_config_defaults(&s.cfg);
    switch (srv_config_load(&s.cfg, argc, argv, err, sizeof err)) {
    case SRV_CONFIG_HELP:
        srv_config_usage(stdout);
        return 0;
    case SRV_CONFIG_ERROR:
        fprintf(stderr, "anisoparamd: %s\n", err);
        return 2;
    default:
        break;
    }
    srv_log_init((enum srv_log_format)s.cfg.log_format);

    if (!install_signals()) {
        fprintf(stderr, "anisoparamd: cannot install signal handlers\n");
        return 1;
    }

    bool blas1 = platform_blas_single_thread();
    long cpus = sysconf(_SC_NPROCESSORS_ONLN);
    int per_solve = cpus > s.cfg.workers ? (int)(cpus / s.cfg.workers) : 1;
    api_exec_pthreads_init(&s.exec, per_solve);
    s.openapi = srv_openapi_build(&s.openapi_len);
    if (!s.openapi) {
        fprintf(stderr, "anisoparamd: cannot build the OpenAPI document\n");
        return 1;
    }
    atomic_init(&s.in_flight, 0);
    atomic_init(&s.solves_in_flight, 0);
    atomic_init(&s.draining, false);
    s.metrics = srv_metrics_create();
    s.memory = srv_memory_create(s.cfg.max_memory);
    s.pool = s.metrics && s.memory ? srv_pool_create(s.cfg.workers, s.cfg.queue) : NULL;
    s.jobs = s.pool ? srv_jobs_create(s.pool, s.metrics) : NULL;
    if (!s.jobs) {
        fprintf(stderr, "anisoparamd: cannot start %d workers\n", s.cfg.workers);
        return 1;
    }
    if (!srv_http_start(&s, url, sizeof url, err, sizeof err)) {
        fprintf(stderr, "anisoparamd: %s\n", err);
        return 1;
    }
    char msg[160];
    snprintf(msg, sizeof msg,
             "%d workers (%d threads each), queue %d, %d HTTP threads, max body %zu bytes; %s",
             s.cfg.workers, per_solve, s.cfg.queue, s.cfg.http_threads, s.cfg.max_body,
             blas1 ? "OpenBLAS set to one thread per solve" : "no OpenBLAS found");
    srv_log_event(msg);
    /* The one line scripts and tests wait for; plain in both log formats. */
    fprintf(stderr, "listening on %s\n", url);

    wait_for_signal();
    int sig = last_signal;
    snprintf(msg, sizeof msg, "%s: draining %d requests (grace %g s)",
             sig == SIGINT ? "SIGINT" : "SIGTERM", atomic_load(&s.in_flight), s.cfg.grace);
    srv_log_event(msg);
    srv_http_quiesce(&s);
    if (!wait_idle(&s, srv_now() + s.cfg.grace)) {
        srv_log_event("grace period over: answering the remaining jobs 503");
        srv_jobs_abandon_all(s.jobs);
        wait_idle(&s, srv_now() + 2);
    }
    srv_http_stop(&s);
    if (!srv_pool_destroy(s.pool, 1)) {
        /* A solve past the grace period is still running (its answer went
         * out as 503). _exit: exit() would run library destructors, such
         * as OpenBLAS's, under that worker's feet. */
        srv_log_event("stopped; a solve still running was abandoned");
        _exit(0);
    }
    srv_jobs_free(s.jobs);
    srv_memory_free(s.memory);
    srv_metrics_free(s.metrics);
    free(s.openapi);
    srv_log_event("stopped");
    return 0;
}

/*
 * job.c -- see job.h. One mutex (srv_jobs.mu) guards every job's refs,
 * answered flag and the watch list; the pipeline itself runs unlocked.
 * Lock order: srv_jobs.mu, then the pool's mutex. No libmicrohttpd call
 * is made under srv_jobs.mu (libmicrohttpd may call request_completed, which
 * takes it, while holding its own locks). MHD_resume_connection is called
 * from the worker or watcher thread: libmicrohttpd documents it as safe
 * ("safe to resume a suspended connection at any time"); it wakes the
 * connection's polling thread through its inter-thread channel
 * (MHD_ALLOW_SUSPEND_RESUME implies MHD_USE_ITC). A resume must follow the
 * suspend, so whoever answers a job before the HTTP thread has suspended
 * the connection only sets resume_pending, and the HTTP thread resumes
 * right after suspending.
 *
 * The watcher exists because a suspended connection is not polled by
 * libmicrohttpd ("MHD will not detect disconnects by the client"), so it
 * polls the suspended sockets itself for POLLRDHUP/POLLHUP every 50 ms and
 * checks the deadlines.
 */
#define _GNU_SOURCE /* POLLRDHUP */
#include "server/job.h"

#include <malloc.h>
#include <poll.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "api/gzip.h"
#include "server/memory_budget.h"

#define WATCH_PERIOD_MS 50
/* After a job estimated above this, free heap pages go back to the system
 * (glibc keeps them otherwise: docs/memory.md). */
#ifndef TRIM_ABOVE /* -DTRIM_ABOVE=SIZE_MAX: never (to measure what it gains) */
#define TRIM_ABOVE ((size_t)64 << 20)
#endif

struct srv_jobs {
    pthread_mutex_t mu;
    struct srv_job *watch_head;
    int nwatched;
    struct srv_pool *pool;
    struct srv_metrics *metrics;
    pthread_t watcher;
    atomic_bool stop;
    bool closed; /* srv_jobs_abandon_all ran: no new job may start */
};

enum reason { END_CLIENT_GONE, END_TIMEOUT, END_SHUTDOWN };

double srv_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void job_free(struct srv_job *j)
{
    if (j->memory && j->charged)
        srv_memory_give(j->memory, j->charged);
    api_job_free(&j->in);
    api_buf_free(&j->out.body);
    free(j);
}

/* Under js->mu. */
static void unwatch(struct srv_jobs *js, struct srv_job *j)
{
    if (!j->watched)
        return;
    if (j->wprev)
        j->wprev->wnext = j->wnext;
    else
        js->watch_head = j->wnext;
    if (j->wnext)
        j->wnext->wprev = j->wprev;
    j->wprev = j->wnext = NULL;
    j->watched = false;
    js->nwatched--;
}

static void unref(struct srv_job *j)
{
    struct srv_jobs *js = j->owner;
    pthread_mutex_lock(&js->mu);
    bool last = --j->refs == 0;
    pthread_mutex_unlock(&js->mu);
    if (last)
        job_free(j);
}

/* Resumes j's connection now, or leaves it to the HTTP thread if that has
 * not suspended it yet. Called once, by whoever claimed j. */
static void resume(struct srv_job *j)
{
    struct srv_jobs *js = j->owner;
    pthread_mutex_lock(&js->mu);
    bool now = j->suspended;
    if (!now)
        j->resume_pending = true;
    pthread_mutex_unlock(&js->mu);
    if (now)
        MHD_resume_connection(j->conn);
}

/* Claims the right to answer j; true for exactly one caller. */
static bool claim(struct srv_job *j)
{
    struct srv_jobs *js = j->owner;
    pthread_mutex_lock(&js->mu);
    bool mine = !j->answered;
    if (mine) {
        j->answered = true;
        unwatch(js, j);
    }
    pthread_mutex_unlock(&js->mu);
    return mine;
}

/* The worker side: runs on a pool thread. */
static void job_run(struct srv_task *t)
{
    struct srv_job *j = (struct srv_job *)t;
    struct srv_jobs *js = j->owner;
    struct api_answer out;
    memset(&out, 0, sizeof out);
    api_job_run(&j->in, &out);
    bool gzipped = j->gzip_answer && api_gzip_worthwhile(out.content_type, out.body.len) &&
                   !out.body.failed && api_gzip_body(&out.body);
    if (j->memory && j->charged > out.body.cap) { /* the answer stays until sent */
        size_t big = j->charged;
        srv_memory_give(j->memory, j->charged - out.body.cap);
        j->charged = out.body.cap;
        if (big > TRIM_ABOVE)
            malloc_trim(0);
    }
    if (out.solved)
        srv_metrics_solve(js->metrics, out.solve_seconds, out.vertices);
    if (claim(j)) {
        j->out = out;
        j->gzipped = gzipped;
        resume(j);
    } else {
        api_buf_free(&out.body);
        srv_metrics_event(js->metrics, SRV_EV_JOB_DISCARDED);
    }
    unref(j); /* the pool's reference */
}

bool srv_job_admit(void *ctx, const struct api_request *r, struct api_error *err)
{
    struct srv_job *j = ctx;
    const struct api_value *g = &r->value[API_P_GRID];
    long rows = g->set ? g->ids[0] : 0, cols = g->set ? g->ids[1] : 0;
    size_t need = srv_memory_job_estimate(r->mesh.nv, r->mesh.nf, rows * cols);
    size_t limit = srv_memory_limit(j->memory), mb = 1 << 20;
    if (need > limit)
        return api_fail(err, API_CODE_JOB_TOO_LARGE,
                        "the job (%d vertices, %d faces, grid %ldx%ld) needs about %zu MB; "
                        "--max-memory is %zu MB",
                        r->mesh.nv, r->mesh.nf, rows, cols, need / mb, limit / mb);
    if (need <= j->charged)
        return true;
    double deadline = srv_now() + j->memory_wait;
    if (deadline > j->deadline)
        deadline = j->deadline;
    if (!srv_memory_take_wait(j->memory, need - j->charged, deadline))
        return api_fail(err, API_CODE_OUT_OF_MEMORY,
                        "the job needs about %zu MB and %zu of the %zu MB of --max-memory are "
                        "in use; retry later",
                        need / mb, srv_memory_used(j->memory) / mb, limit / mb);
    j->charged = need;
    return true;
}

struct srv_job *srv_job_new(struct srv_jobs *js)
{
    struct srv_job *j = calloc(1, sizeof *j);
    if (!j)
        return NULL;
    j->owner = js;
    j->task.run = job_run;
    j->refs = 1;
    j->fd = -1;
    api_buf_init(&j->out.body);
    j->out.vertices = -1;
    return j;
}

bool srv_job_start(struct srv_job *j, struct MHD_Connection *conn, int fd, double deadline)
{
    struct srv_jobs *js = j->owner;
    j->conn = conn;
    j->fd = fd;
    j->deadline = deadline;
    pthread_mutex_lock(&js->mu);
    j->refs = 2;
    if (js->closed || !srv_pool_submit(js->pool, &j->task)) {
        j->refs = 1;
        pthread_mutex_unlock(&js->mu);
        return false;
    }
    j->wprev = NULL;
    j->wnext = js->watch_head;
    if (js->watch_head)
        js->watch_head->wprev = j;
    js->watch_head = j;
    j->watched = true;
    js->nwatched++;
    pthread_mutex_unlock(&js->mu);
    /* j may be answered from here on; the connection stays valid (and the
     * connection's reference keeps j) until it is resumed. */
    MHD_suspend_connection(conn);
    pthread_mutex_lock(&js->mu);
    j->suspended = true;
    bool pending = j->resume_pending;
    pthread_mutex_unlock(&js->mu);
    if (pending)
        MHD_resume_connection(conn);
    return true;
}

void srv_job_release(struct srv_job *j)
{
    if (j)
        unref(j);
}

/* The watcher's (or shutdown's) answer. */
static void abandon(struct srv_job *j, enum reason why)
{
    struct srv_jobs *js = j->owner;
    if (!claim(j))
        return;
    bool never_ran = srv_pool_cancel(js->pool, &j->task);
    if (never_ran)
        unref(j); /* the pool's reference: the job will not run */
    if (why == END_CLIENT_GONE && never_ran)
        srv_metrics_event(js->metrics, SRV_EV_JOB_DROPPED);
    if (why == END_TIMEOUT)
        srv_metrics_event(js->metrics, SRV_EV_JOB_TIMED_OUT);
    struct api_error err;
    memset(&err, 0, sizeof err);
    switch (why) {
    case END_CLIENT_GONE:
        j->client_gone = true;
        break;
    case END_TIMEOUT:
        api_fail(&err, API_CODE_TIMEOUT, "the job did not finish within the job timeout");
        api_answer_problem(&j->out, &err, j->instance);
        break;
    case END_SHUTDOWN:
        api_fail(&err, API_CODE_SHUTTING_DOWN,
                 "the service is shutting down and the grace period is over");
        api_answer_problem(&j->out, &err, j->instance);
        break;
    }
    resume(j);
}

static void *watch_main(void *arg)
{
    struct srv_jobs *js = arg;
    struct srv_job **jobs = NULL;
    struct pollfd *fds = NULL;
    int cap = 0;
    while (!atomic_load(&js->stop)) {
        pthread_mutex_lock(&js->mu);
        if (js->nwatched > cap) {
            int ncap = js->nwatched * 2;
            struct srv_job **nj = realloc(jobs, (size_t)ncap * sizeof *nj);
            if (nj)
                jobs = nj;
            struct pollfd *nf = realloc(fds, (size_t)ncap * sizeof *nf);
            if (nf)
                fds = nf;
            if (nj && nf)
                cap = ncap;
        }
        int n = 0;
        double now = srv_now(), wait_ms = WATCH_PERIOD_MS;
        for (struct srv_job *j = js->watch_head; j && n < cap; j = j->wnext, n++) {
            j->refs++;
            jobs[n] = j;
            fds[n].fd = j->fd;
            fds[n].events = POLLRDHUP;
            fds[n].revents = 0;
            double left = (j->deadline - now) * 1000;
            if (left < wait_ms)
                wait_ms = left < 0 ? 0 : left;
        }
        pthread_mutex_unlock(&js->mu);
        int rc = poll(fds, (nfds_t)n, (int)wait_ms + 1);
        now = srv_now();
        for (int i = 0; i < n; i++) {
            short ev = rc > 0 ? fds[i].revents : 0;
            if (ev & (POLLRDHUP | POLLHUP | POLLERR))
                abandon(jobs[i], END_CLIENT_GONE);
            else if (now >= jobs[i]->deadline)
                abandon(jobs[i], END_TIMEOUT);
            unref(jobs[i]);
        }
    }
    free(jobs);
    free(fds);
    return NULL;
}

struct srv_jobs *srv_jobs_create(struct srv_pool *pool, struct srv_metrics *metrics)
{
    struct srv_jobs *js = calloc(1, sizeof *js);
    if (!js)
        return NULL;
    pthread_mutex_init(&js->mu, NULL);
    js->pool = pool;
    js->metrics = metrics;
    atomic_init(&js->stop, false);
    if (pthread_create(&js->watcher, NULL, watch_main, js) != 0)
        goto free_registry;
    return js;
free_registry:
    pthread_mutex_destroy(&js->mu);
    free(js);
    return NULL;
}

void srv_jobs_abandon_all(struct srv_jobs *js)
{
    /* A body whose upload ends after this would otherwise start a job and
     * leave its connection suspended when the daemon stops. */
    pthread_mutex_lock(&js->mu);
    js->closed = true;
    pthread_mutex_unlock(&js->mu);
    for (;;) {
        pthread_mutex_lock(&js->mu);
        struct srv_job *j = js->watch_head;
        if (j)
            j->refs++;
        pthread_mutex_unlock(&js->mu);
        if (!j)
            return;
        abandon(j, END_SHUTDOWN); /* unwatches j */
        unref(j);
    }
}

void srv_jobs_free(struct srv_jobs *js)
{
    if (!js)
        return;
    atomic_store(&js->stop, true);
    pthread_join(js->watcher, NULL);
    pthread_mutex_destroy(&js->mu);
    free(js);
}

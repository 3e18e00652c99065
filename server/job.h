/*
 * job.h -- a parameterization request handed from an HTTP thread to the
 * worker pool, and the watcher that ends jobs whose client went away or
 * whose deadline passed.
 *
 * Ownership: a job has one reference for the connection (dropped in the
 * request-completed callback) and one for the pool (dropped when the worker
 * is done, or when a queued job is cancelled). Exactly one party answers a
 * job: the worker with its result, or the watcher with 504 (deadline), 503
 * (shutdown) or nothing (client gone). Whoever answers resumes the suspended
 * connection, once; the others discard what they have.
 */
#ifndef SRV_JOB_H
#define SRV_JOB_H

#include <stdbool.h>

#include <microhttpd.h>

#include "server/metrics.h"
#include "api/pipeline.h"
#include "server/worker_pool.h"

struct srv_jobs;
struct srv_memory;

struct srv_job {
    struct srv_task task;          /* pool link; first member */
    struct srv_job *wprev, *wnext; /* the watcher's list of unanswered jobs */
    struct srv_jobs *owner;
    int refs;
    bool watched, answered, client_gone;
    bool suspended, resume_pending; /* see resume() in job.c */
    struct MHD_Connection *conn;
    int fd;                    /* the connection's socket, polled for hang-up */
    double deadline;           /* CLOCK_MONOTONIC seconds */
    char instance[256];        /* the request path, for problem documents */
    struct srv_memory *memory; /* the budget (server/memory_budget.h), or NULL */
    size_t charged;            /* of it: the body's bytes, then the job's estimate */
    double memory_wait;        /* --memory-wait */
    struct api_job in;         /* read by the worker only */
    struct api_answer out;     /* written by whoever answers */
    bool gzip_answer;          /* the client accepts gzip: the worker compresses */
    bool gzipped;              /* out.body is gzip-compressed */
};

/* The registry: the pool jobs run on, metrics, and the watcher thread. */
struct srv_jobs *srv_jobs_create(struct srv_pool *pool, struct srv_metrics *metrics);
/* Stops the watcher. Call after the pool has no running job. */
void srv_jobs_free(struct srv_jobs *js);

/* A new job with in/out empty, or NULL. The caller fills j->in. */
struct srv_job *srv_job_new(struct srv_jobs *js);
/* Queues j and suspends conn; a fast worker never resumes a connection
 * not yet suspended. Call from the access handler. False when the queue is
 * full or srv_jobs_abandon_all has run: nothing was queued or suspended, j
 * is the caller's. */
bool srv_job_start(struct srv_job *j, struct MHD_Connection *conn, int fd, double deadline);
/* The connection's reference: call once the response is queued or the
 * request ended. Frees j with the last reference. */
void srv_job_release(struct srv_job *j);
/* Answers every unanswered job with 503 shutting_down (grace period over);
 * srv_job_start refuses from then on. */
void srv_jobs_abandon_all(struct srv_jobs *js);

double srv_now(void); /* CLOCK_MONOTONIC seconds */

/* The admission of j->in (api_job.admit, ctx = j): the job's estimated
 * peak (srv_memory_job_estimate) taken from j->memory, beyond what its body
 * holds already; 413 job_too_large when it can never fit, and when it does
 * not fit now a wait of up to j->memory_wait seconds (within the job's
 * deadline) for running jobs to finish, then 503 out_of_memory. */
bool srv_job_admit(void *ctx, const struct api_request *r, struct api_error *err);

#endif

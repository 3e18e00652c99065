/*
 * http.h -- the libmicrohttpd front end: routes, body accumulation, content
 * negotiation, and handing solves to the worker pool (suspend/resume).
 */
#ifndef SRV_HTTP_H
#define SRV_HTTP_H

#include <stdatomic.h>
#include <stdbool.h>
#include <stddef.h>

#include "api/exec_pthreads.h"
#include "server/config.h"
#include "server/conn_guard.h"
#include "server/job.h"
#include "server/memory_budget.h"
#include "server/metrics.h"
#include "server/worker_pool.h"

struct srv_server {
    struct srv_config cfg;
    struct srv_pool *pool;
    struct srv_metrics *metrics;
    struct srv_jobs *jobs;
    struct srv_memory *memory; /* --max-memory (server/memory_budget.h) */
    struct MHD_Daemon *mhd;
    struct srv_guard *guard;     /* connection caps and deadlines (conn_guard.h) */
    bool quiesced;               /* MHD_quiesce_daemon done, listen socket closed */
    atomic_int in_flight;        /* requests received and not yet completed */
    atomic_int solves_in_flight; /* of which POST /v1/parameterize */
    atomic_bool draining;
    char *openapi; /* the OpenAPI document (server/openapi.h), owned */
    /* Threads for one solve's parallel steps: the CPUs not already taken by
     * the other workers (max(1, CPUs / workers)). */
    struct api_exec_pthreads exec;
    size_t openapi_len;
};

/* Starts listening; url receives "http://ADDR:PORT". False with err set. */
bool srv_http_start(struct srv_server *s, char *url, size_t urllen, char *err, size_t errlen);
/* Stops accepting connections; requests in progress go on. */
void srv_http_quiesce(struct srv_server *s);
/* Closes every connection; no job may be unanswered (suspended). */
void srv_http_stop(struct srv_server *s);

#endif

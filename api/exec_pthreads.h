/*
 * exec_pthreads.h -- the core's executor (core/exec.h) on POSIX threads, for
 * the CLI and the daemon (core/ starts no threads itself).
 *
 *     struct api_exec_pthreads ex;
 *     api_exec_pthreads_init(&ex, 0);   // one worker per online CPU
 *     opts.exec = &ex.exec;             // struct ap_options
 *
 * Each parallel_for starts up to workers - 1 threads for its duration (the
 * calling thread is a worker too) and joins them before returning; the core
 * calls it a few times per request, on tasks of milliseconds, so starting
 * threads costs nothing measurable and no pool outlives a request. A daemon
 * whose own workers already fill the CPUs should pass 1 (serial) or size
 * workers x exec threads to the cores.
 */
#ifndef API_EXEC_PTHREADS_H
#define API_EXEC_PTHREADS_H

#include "core/exec.h"

struct api_exec_pthreads {
    struct ap_exec exec; /* hand &exec to the core */
};

/* workers: threads per parallel_for, including the caller; 0 = the number
 * of online CPUs (at least 1). Needs no cleanup. */
void api_exec_pthreads_init(struct api_exec_pthreads *e, int workers);

#endif

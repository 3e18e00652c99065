/*
 * exec.h -- concurrency the caller injects: core/ starts no threads.
 *
 * A caller that has threads (the CLI, the daemon: api/exec_pthreads.h) hands
 * the core an executor through struct ap_options; NULL means serial. The core
 * splits work into independent tasks that write disjoint memory and report
 * their own status, so an executor only has to run them.
 */
#ifndef AP_EXEC_H
#define AP_EXEC_H

struct ap_exec {
    void *ctx;
    /* How many tasks can run at once (>= 1): the core uses it to size chunks
     * and to skip splitting on one worker. */
    int workers;
    /* Runs task(arg, i) once for every i in [0, ntasks), in any order and
     * possibly at the same time, and returns when all have returned. Must
     * not fail: an executor that cannot start a thread runs the task in the
     * calling thread. */
    void (*parallel_for)(void *ctx, int ntasks, void (*task)(void *arg, int i), void *arg);
};

/* Runs the tasks on ex, or one after the other when ex (or its
 * parallel_for) is NULL. */
void ap_exec_for(const struct ap_exec *ex, int ntasks, void (*task)(void *arg, int i), void *arg);

/* ex's worker count, 1 for NULL. */
int ap_exec_workers(const struct ap_exec *ex);

#endif

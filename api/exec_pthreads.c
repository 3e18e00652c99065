/*
 * exec_pthreads.c -- see exec_pthreads.h. Tasks are handed out through one
 * atomic counter, so a slow task does not hold up the others' share; a
 * thread that cannot be started leaves its share to the rest.
 */
#include "api/exec_pthreads.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <unistd.h>

#define MAX_WORKERS 64

struct run {
    atomic_int next;
    int ntasks;
    void (*task)(void *arg, int i);
    void *arg;
};

static void *work(void *p)
{
    struct run *r = p;
    for (;;) {
        int i = atomic_fetch_add(&r->next, 1);
        if (i >= r->ntasks)
            return NULL;
        r->task(r->arg, i);
    }
}

static void parallel_for(void *ctx, int ntasks, void (*task)(void *arg, int i), void *arg)
{
    int workers = (int)(long)ctx;
    pthread_t th[MAX_WORKERS];
    int started = 0;
    struct run r;

    atomic_init(&r.next, 0);
    r.ntasks = ntasks;
    r.task = task;
    r.arg = arg;
    if (workers > ntasks)
        workers = ntasks;
    for (int k = 1; k < workers; k++) {
        if (pthread_create(&th[started], NULL, work, &r) != 0)
            break;
        started++;
    }
    work(&r);
    for (int k = 0; k < started; k++)
        pthread_join(th[k], NULL);
}

void api_exec_pthreads_init(struct api_exec_pthreads *e, int workers)
{
    if (workers <= 0) {
        long n = sysconf(_SC_NPROCESSORS_ONLN);
        workers = n > 0 ? (int)n : 1;
    }
    if (workers > MAX_WORKERS)
        workers = MAX_WORKERS;
    e->exec.ctx = (void *)(long)workers;
    e->exec.workers = workers;
    e->exec.parallel_for = parallel_for;
}

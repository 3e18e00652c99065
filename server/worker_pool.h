/*
 * worker_pool.h -- a fixed set of solver threads fed by a bounded FIFO.
 *
 * A task is embedded in its owner's struct (intrusive links), so queueing
 * allocates nothing and a queued task can be taken out again (its client
 * went away) without ever occupying a worker. The pool owns a task from a
 * successful submit until run() returns or srv_pool_cancel() removes it.
 */
#ifndef SRV_WORKER_POOL_H
#define SRV_WORKER_POOL_H

#include <stdbool.h>

struct srv_task {
    struct srv_task *prev, *next; /* queue links, owned by the pool */
    bool queued;
    void (*run)(struct srv_task *t); /* called on a worker thread */
};

struct srv_pool;

/* NULL on failure (threads or memory). */
struct srv_pool *srv_pool_create(int workers, int capacity);
/* False when the queue holds capacity tasks already or the pool stops. */
bool srv_pool_submit(struct srv_pool *p, struct srv_task *t);
/* True when t was still queued: it is removed and will never run. */
bool srv_pool_cancel(struct srv_pool *p, struct srv_task *t);

int srv_pool_depth(struct srv_pool *p);
int srv_pool_busy(struct srv_pool *p);
int srv_pool_capacity(const struct srv_pool *p);
int srv_pool_workers(const struct srv_pool *p);
bool srv_pool_is_full(struct srv_pool *p);

/* Stops the workers once the queue is empty and joins them; waits at most
 * timeout seconds, then leaves still-running workers detached (the process
 * is about to exit) and returns false. Frees p either way. */
bool srv_pool_destroy(struct srv_pool *p, double timeout);

#endif

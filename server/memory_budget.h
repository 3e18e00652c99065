/*
 * memory_budget.h -- one bound on what the daemon holds for its requests
 * (--max-memory): the bytes of buffered request bodies plus the estimated
 * peak of every running job. A body takes its bytes as its buffer grows, a
 * job its estimate before it is solved; both give them back when done.
 * Nothing here allocates: it is accounting, checked before the allocations
 * it stands for, so the daemon refuses (413, 503) instead of being killed.
 */
#ifndef SRV_MEMORY_BUDGET_H
#define SRV_MEMORY_BUDGET_H

#include <stdbool.h>
#include <stddef.h>

struct srv_memory;

struct srv_memory *srv_memory_create(size_t limit); /* NULL when out of memory */
void srv_memory_free(struct srv_memory *m);         /* NULL-safe */

/* Takes n bytes if they fit now; false (nothing taken) otherwise. */
bool srv_memory_take(struct srv_memory *m, size_t n);
/* The same, waiting for other requests to give memory back until the
 * monotonic time deadline (srv_now()); false at the deadline. */
bool srv_memory_take_wait(struct srv_memory *m, size_t n, double deadline);
void srv_memory_give(struct srv_memory *m, size_t n);

size_t srv_memory_limit(const struct srv_memory *m);
size_t srv_memory_used(struct srv_memory *m);

/* The estimated peak of one job above the idle daemon, in bytes: a linear
 * model of its vertices, faces and grid points fitted to peaks measured
 * with the CLI (the fit and its error: docs/memory.md). */
size_t srv_memory_job_estimate(long vertices, long faces, long grid_points);

/* --max-memory's default: the cgroup's memory limit when there is one
 * (cgroup v2 memory.max, else v1 memory.limit_in_bytes), else 75% of RAM. */
long srv_memory_default_limit(void);

#endif

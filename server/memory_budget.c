/*
 * memory_budget.c -- see memory_budget.h. One mutex and a condition
 * variable; waiters are woken on every give.
 */
#include "server/memory_budget.h"

#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

#include "server/job.h" /* srv_now */

/* The job model's coefficients, bytes: the least-squares fit of 21
 * measured peaks, times 1.12 so that none is under-estimated by more
 * than 1% (docs/memory.md, "Job estimate"). */
#define JOB_BASE             (14.0 * 1024 * 1024)
#define JOB_PER_ELEMENT      320.0 /* a vertex or a face */
#define JOB_PER_POINT        315.0 /* a grid point */
#define JOB_PER_GRID_ELEMENT 44.0  /* with a grid: the approximation's search tree */

struct srv_memory {
    pthread_mutex_t mu;
    pthread_cond_t freed; /* on CLOCK_MONOTONIC */
    size_t limit, used;
};

struct srv_memory *srv_memory_create(size_t limit)
{
    struct srv_memory *m = calloc(1, sizeof *m);
    pthread_condattr_t ca;
    if (!m)
        return NULL;
    m->limit = limit;
    pthread_mutex_init(&m->mu, NULL);
    pthread_condattr_init(&ca);
    pthread_condattr_setclock(&ca, CLOCK_MONOTONIC);
    pthread_cond_init(&m->freed, &ca);
    pthread_condattr_destroy(&ca);
    return m;
}

void srv_memory_free(struct srv_memory *m)
{
    if (!m)
        return;
    pthread_cond_destroy(&m->freed);
    pthread_mutex_destroy(&m->mu);
    free(m);
}

static bool fits(const struct srv_memory *m, size_t n)
{
    return n <= m->limit && m->used <= m->limit - n;
}

bool srv_memory_take(struct srv_memory *m, size_t n)
{
    pthread_mutex_lock(&m->mu);
    bool ok = fits(m, n);
    if (ok)
        m->used += n;
    pthread_mutex_unlock(&m->mu);
    return ok;
}

bool srv_memory_take_wait(struct srv_memory *m, size_t n, double deadline)
{
    struct timespec ts;
    double whole = floor(deadline);
    ts.tv_sec = (time_t)whole;
    ts.tv_nsec = (long)((deadline - whole) * 1e9);
    pthread_mutex_lock(&m->mu);
    while (!fits(m, n) && n <= m->limit && srv_now() < deadline)
        pthread_cond_timedwait(&m->freed, &m->mu, &ts);
    bool ok = fits(m, n);
    if (ok)
        m->used += n;
    pthread_mutex_unlock(&m->mu);
    return ok;
}

void srv_memory_give(struct srv_memory *m, size_t n)
{
    pthread_mutex_lock(&m->mu);
    m->used = n <= m->used ? m->used - n : 0;
    pthread_cond_broadcast(&m->freed);
    pthread_mutex_unlock(&m->mu);
}

size_t srv_memory_limit(const struct srv_memory *m)
{
    return m->limit;
}

size_t srv_memory_used(struct srv_memory *m)
{
    pthread_mutex_lock(&m->mu);
    size_t n = m->used;
    pthread_mutex_unlock(&m->mu);
    return n;
}

/* The number in a one-line file, or 0 (none, unreadable, "max"). */
static unsigned long long read_limit(const char *path)
{
    unsigned long long v = 0;
    FILE *f = fopen(path, "r");
    if (!f)
        return 0;
    if (fscanf(f, "%llu", &v) != 1)
        v = 0;
    fclose(f);
    return v;
}

long srv_memory_default_limit(void)
{
    long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    unsigned long long ram = pages > 0 && page > 0 ? (unsigned long long)pages * page : 1ull << 32;
    unsigned long long cg = read_limit("/sys/fs/cgroup/memory.max");
    if (!cg)
        cg = read_limit("/sys/fs/cgroup/memory/memory.limit_in_bytes");
    /* v1 says "no limit" with a huge number (LONG_MAX rounded to pages). */
    unsigned long long lim = cg && cg < ram ? cg : ram / 4 * 3;
    return lim > (unsigned long long)LONG_MAX ? LONG_MAX : (long)lim;
}

size_t srv_memory_job_estimate(long vertices, long faces, long grid_points)
{
    double v = vertices > 0 ? (double)vertices : 0, f = faces > 0 ? (double)faces : 0;
    double g = grid_points > 0 ? (double)grid_points : 0;
    double bytes = JOB_BASE + JOB_PER_ELEMENT * (v + f) + JOB_PER_POINT * g +
                   (g > 0 ? JOB_PER_GRID_ELEMENT * (v + f) : 0);
    return bytes < (double)SIZE_MAX / 2 ? (size_t)bytes : SIZE_MAX / 2;
}

/*
 * worker_pool.c -- see worker_pool.h. One mutex guards the queue and the
 * counters; workers sleep on one condition variable.
 */
#include "server/worker_pool.h"

#include <errno.h>
#include <pthread.h>
#include <stdlib.h>
#include <time.h>

struct srv_pool {
    pthread_mutex_t mu;
    pthread_cond_t work; /* a task was queued, or stop */
    pthread_cond_t idle; /* a worker exited */
    struct srv_task *head, *tail;
    int depth, capacity, busy, nworkers, alive;
    bool stop;
    pthread_t *threads;
};

static void *worker_main(void *arg)
{
    struct srv_pool *p = arg;
    pthread_mutex_lock(&p->mu);
    for (;;) {
        while (!p->head && !p->stop)
            pthread_cond_wait(&p->work, &p->mu);
        if (!p->head)
            break; /* stop, and nothing left to do */
        struct srv_task *t = p->head;
        p->head = t->next;
        if (p->head)
            p->head->prev = NULL;
        else
            p->tail = NULL;
        t->prev = t->next = NULL;
        t->queued = false;
        p->depth--;
        p->busy++;
        pthread_mutex_unlock(&p->mu);
        t->run(t); /* t may be freed by now */
        pthread_mutex_lock(&p->mu);
        p->busy--;
    }
    p->alive--;
    pthread_cond_broadcast(&p->idle);
    pthread_mutex_unlock(&p->mu);
    return NULL;
}

struct srv_pool *srv_pool_create(int workers, int capacity)
{
    struct srv_pool *p = calloc(1, sizeof *p);
    if (!p)
        return NULL;
    p->threads = calloc((size_t)workers, sizeof *p->threads);
    if (!p->threads)
        goto free_pool;
    pthread_mutex_init(&p->mu, NULL);
    pthread_cond_init(&p->work, NULL);
    pthread_cond_init(&p->idle, NULL);
    p->capacity = capacity;
    for (int i = 0; i < workers; i++) {
        pthread_mutex_lock(&p->mu);
        p->alive++;
        pthread_mutex_unlock(&p->mu);
        if (pthread_create(&p->threads[i], NULL, worker_main, p) != 0) {
            pthread_mutex_lock(&p->mu);
            p->alive--;
            pthread_mutex_unlock(&p->mu);
            p->nworkers = i;
            srv_pool_destroy(p, 5);
            return NULL;
        }
        p->nworkers = i + 1;
    }
    return p;
free_pool:
    free(p);
    return NULL;
}

bool srv_pool_submit(struct srv_pool *p, struct srv_task *t)
{
    bool ok = false;
    pthread_mutex_lock(&p->mu);
    if (!p->stop && p->depth < p->capacity) {
        t->next = NULL;
        t->prev = p->tail;
        if (p->tail)
            p->tail->next = t;
        else
            p->head = t;
        p->tail = t;
        t->queued = true;
        p->depth++;
        ok = true;
        pthread_cond_signal(&p->work);
    }
    pthread_mutex_unlock(&p->mu);
    return ok;
}

bool srv_pool_cancel(struct srv_pool *p, struct srv_task *t)
{
    bool removed = false;
    pthread_mutex_lock(&p->mu);
    if (t->queued) {
        if (t->prev)
            t->prev->next = t->next;
        else
            p->head = t->next;
        if (t->next)
            t->next->prev = t->prev;
        else
            p->tail = t->prev;
        t->prev = t->next = NULL;
        t->queued = false;
        p->depth--;
        removed = true;
    }
    pthread_mutex_unlock(&p->mu);
    return removed;
}

int srv_pool_depth(struct srv_pool *p)
{
    pthread_mutex_lock(&p->mu);
    int d = p->depth;
    pthread_mutex_unlock(&p->mu);
    return d;
}

int srv_pool_busy(struct srv_pool *p)
{
    pthread_mutex_lock(&p->mu);
    int b = p->busy;
    pthread_mutex_unlock(&p->mu);
    return b;
}

int srv_pool_capacity(const struct srv_pool *p)
{
    return p->capacity;
}

int srv_pool_workers(const struct srv_pool *p)
{
    return p->nworkers;
}

bool srv_pool_is_full(struct srv_pool *p)
{
    pthread_mutex_lock(&p->mu);
    bool full = p->depth >= p->capacity;
    pthread_mutex_unlock(&p->mu);
    return full;
}

bool srv_pool_destroy(struct srv_pool *p, double timeout)
{
    struct timespec until;
    clock_gettime(CLOCK_REALTIME, &until);
    until.tv_sec += (time_t)timeout;
    until.tv_nsec += (long)((timeout - (double)(time_t)timeout) * 1e9);
    if (until.tv_nsec >= 1000000000L) {
        until.tv_sec++;
        until.tv_nsec -= 1000000000L;
    }
    pthread_mutex_lock(&p->mu);
    p->stop = true;
    pthread_cond_broadcast(&p->work);
    int rc = 0;
    while (p->alive > 0 && rc != ETIMEDOUT)
        rc = pthread_cond_timedwait(&p->idle, &p->mu, &until);
    bool all = p->alive == 0;
    pthread_mutex_unlock(&p->mu);
    if (!all) {
        /* A worker is stuck in a long solve: leave it and the pool (it
         * still reads p) to the process exit. */
        for (int i = 0; i < p->nworkers; i++)
            pthread_detach(p->threads[i]);
        return false;
    }
    for (int i = 0; i < p->nworkers; i++)
        pthread_join(p->threads[i], NULL);
    pthread_cond_destroy(&p->work);
    pthread_cond_destroy(&p->idle);
    pthread_mutex_destroy(&p->mu);
    free(p->threads);
    free(p);
    return true;
}

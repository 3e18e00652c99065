/*
 * exec.c -- the serial fallback of an injected executor (exec.h).
 */
#include "core/exec.h"

#include <stddef.h>

void ap_exec_for(const struct ap_exec *ex, int ntasks, void (*task)(void *arg, int i), void *arg)
{
    if (ex && ex->parallel_for && ex->workers > 1 && ntasks > 1) {
        ex->parallel_for(ex->ctx, ntasks, task, arg);
        return;
    }
    for (int i = 0; i < ntasks; i++)
        task(arg, i);
}

int ap_exec_workers(const struct ap_exec *ex)
{
    return ex && ex->parallel_for && ex->workers > 1 ? ex->workers : 1;
}

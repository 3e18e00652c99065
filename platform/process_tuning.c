/*
 * process_tuning.c -- see process_tuning.h.
 *
 * Why: a solve touches hundreds of MB of fresh memory, and page faults on
 * 4 KB pages dominate on the VMs this runs on; huge pages, kept freed memory
 * and one malloc arena (so the daemon's workers reuse big blocks across
 * requests) roughly halve a large run. Measurements: docs/PERF.md,
 * "Process memory tuning".
 */
#define _GNU_SOURCE /* mallopt's M_ constants */
#include "platform/process_tuning.h"

#include <malloc.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define MMAP_THRESHOLD (256L << 20) /* big blocks from the heap, which gets huge pages */
#define TRIM_THRESHOLD (1L << 30)   /* keep up to 1 GB of freed memory for the next job */
#define TOP_PAD        (16L << 20)

void platform_tune_memory(char **argv)
{
    const char *old = getenv("GLIBC_TUNABLES");

    if ((!old || !strstr(old, "glibc.malloc.hugetlb")) && argv && argv[0]) {
        char value[1024];
        int n = snprintf(value, sizeof value,
                         "%s%sglibc.malloc.hugetlb=1:glibc.malloc.mmap_threshold=%ld:"
                         "glibc.malloc.trim_threshold=%ld:glibc.malloc.top_pad=%ld",
                         old ? old : "", old && *old ? ":" : "", MMAP_THRESHOLD, TRIM_THRESHOLD,
                         TOP_PAD);
        if (n > 0 && (size_t)n < sizeof value && setenv("GLIBC_TUNABLES", value, 1) == 0)
            execv("/proc/self/exe", argv); /* returns only on failure */
    }
    mallopt(M_ARENA_MAX, 1);
    mallopt(M_MMAP_THRESHOLD, (int)MMAP_THRESHOLD);
    mallopt(M_TRIM_THRESHOLD, (int)TRIM_THRESHOLD);
    mallopt(M_TOP_PAD, (int)TOP_PAD);
}

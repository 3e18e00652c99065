/*
 * process_tuning.c -- see process_tuning.h.
 *
 * Why: a solve touches hundreds of MB (about 2 GB at 1M vertices) of fresh
 * memory, and on the 2-core VMs this runs on a 4 KB page fault costs about
 * 3 ms per MB. Measured on the 100k-vertex benchmark patch (whole CLI run,
 * median of 3): 1.81 s with glibc's defaults, 1.39 s with the mallopt()
 * settings below, 0.77 s with huge pages as well. One arena: worker threads
 * otherwise get arenas whose big blocks are mmap'd and unmapped per request,
 * so every request faults its memory in again; in the main arena they are
 * reused (daemon, repeated 100k requests: 0.60-0.65 s -> 0.49 s each). The
 * price is one malloc lock for all workers, and a solve makes few, large
 * allocations.
 */
#define _GNU_SOURCE /* mallopt's M_ constants */
#include "api/process_tuning.h"

#include <malloc.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define MMAP_THRESHOLD (256L << 20) /* big blocks from the heap, which gets huge pages */
#define TRIM_THRESHOLD (1L << 30)   /* keep up to 1 GB of freed memory for the next job */
#define TOP_PAD        (16L << 20)

void api_tune_process_memory(char **argv)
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

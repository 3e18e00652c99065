/*
 * blas_threads.c -- one BLAS thread per solve.
 *
 * UMFPACK calls BLAS (dgemm, dtrsm) during factorization. With several
 * workers each running its own solve, an OpenBLAS that also spreads every
 * call over all cores oversubscribes the machine (workers x cores threads
 * on 2 cores) and its shared thread server serializes concurrent callers,
 * so parallelism across requests beats parallelism inside one. The
 * function is looked up at run time with dlsym on the process itself: no
 * link against OpenBLAS is needed, and with another BLAS (reference BLAS
 * via Debian alternatives) the symbol is absent and nothing happens.
 */
#include "platform/blas_threads.h"

#include <dlfcn.h>
#include <stddef.h>

bool platform_blas_single_thread(void)
{
    void *self = dlopen(NULL, RTLD_NOW);
    if (!self)
        return false;
    void (*set_threads)(int) = NULL;
    void *sym = dlsym(self, "openblas_set_num_threads");
    /* POSIX: a data pointer from dlsym converts to a function pointer. */
    *(void **)&set_threads = sym;
    if (set_threads)
        set_threads(1);
    dlclose(self);
    return set_threads != NULL;
}

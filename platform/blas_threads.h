/*
 * blas_threads.h -- keeps OpenBLAS single-threaded inside each solve.
 */
#ifndef PLATFORM_BLAS_THREADS_H
#define PLATFORM_BLAS_THREADS_H

#include <stdbool.h>

/* True when an OpenBLAS was found in the process and set to one thread. */
bool platform_blas_single_thread(void);

#endif

/*
 * blas.h -- keeps OpenBLAS single-threaded inside each solve.
 */
#ifndef SRV_BLAS_H
#define SRV_BLAS_H

#include <stdbool.h>

/* True when an OpenBLAS was found in the process and set to one thread. */
bool srv_blas_single_thread(void);

#endif

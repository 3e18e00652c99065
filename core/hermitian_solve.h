/*
 * hermitian_solve.h -- one sparse Hermitian positive-definite solve H x = b
 * (or a real symmetric positive-definite one), by sparse Cholesky.
 */
#ifndef AP_HERMITIAN_SOLVE_H
#define AP_HERMITIAN_SOLVE_H

#include <complex.h>
#include <stdbool.h>
#include <stddef.h>

#include "ap.h"

/* H is n x n, given as nnz triplets (row[k], col[k], val[k]) of its lower
 * triangle (row >= col; duplicates are summed). real: the imaginary parts of
 * val and b are ignored and a real system is solved (x gets zero imaginary
 * parts). Writes x (n values) on success. A matrix that is not numerically
 * positive definite, or a non-finite solution, is AP_ESOLVE with detail;
 * the solver running out of memory is AP_ENOMEM. */
enum ap_status ap_hermitian_solve(int n, size_t nnz, const int *row, const int *col,
                                  const double complex *val, bool real, const double complex *b,
                                  double complex *x, struct ap_error *err);

/* The solver's name, e.g. "CHOLMOD 3.0.14". Static string. */
const char *ap_hermitian_solver_name(void);

#endif

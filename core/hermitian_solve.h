/*
 * hermitian_solve.h -- one sparse Hermitian positive-definite solve H x = b
 * (real symmetric when the caller says so): sparse Cholesky (CHOLMOD) for
 * small systems, conjugate gradients preconditioned by algebraic multigrid
 * (hermitian_amg.h) for large ones, Cholesky again if that does not converge.
 */
#ifndef AP_HERMITIAN_SOLVE_H
#define AP_HERMITIAN_SOLVE_H

#include <complex.h>
#include <stdbool.h>
#include <stddef.h>

#include "ap.h"

/* A square sparse matrix in compressed rows, both triangles stored, each
 * row's diagonal entry present. Borrowed by the solvers. */
struct ap_hermitian {
    int n;
    const int *ptr; /* n + 1 */
    const int *col; /* ptr[n] */
    const double complex *val;
};

/* Systems of at most this many unknowns go to CHOLMOD directly. */
#ifndef AP_HERMITIAN_DIRECT_MAX
#define AP_HERMITIAN_DIRECT_MAX 20000
#endif

/* Solves H x = b, writing x (n values) on success; on entry x holds the
 * initial guess of the iterative solver (ignored by the direct one). real: H and b are real
 * (imaginary parts ignored) and x gets zero imaginary parts. direct_max:
 * systems up to this size are factorized (AP_HERMITIAN_DIRECT_MAX unless a
 * test asks otherwise). A matrix that is not numerically positive definite,
 * or a non-finite solution, is AP_ESOLVE with detail; the solver running out
 * of memory is AP_ENOMEM. *iterations (may be NULL) gets the conjugate
 * gradient iterations, 0 for a direct solve. */
enum ap_status ap_hermitian_solve(const struct ap_hermitian *H, bool real, const double complex *b,
                                  double complex *x, int direct_max, int *iterations,
                                  struct ap_error *err);

/* CHOLMOD's name and version, e.g. "CHOLMOD 3.0.14". Static string. */
const char *ap_hermitian_solver_name(void);

#endif

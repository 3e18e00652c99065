/*
 * hermitian_amg.h -- conjugate gradients preconditioned by smoothed-
 * aggregation algebraic multigrid, for large sparse Hermitian positive-
 * definite systems such as the connection Laplacians of line_field.c.
 */
#ifndef AP_HERMITIAN_AMG_H
#define AP_HERMITIAN_AMG_H

#include "hermitian_solve.h"

/* Relative residual ||b - H x|| / ||b|| at which CG stops. */
#define AP_AMG_TOLERANCE      1e-8
#define AP_AMG_MAX_ITERATIONS 200

/* Solves H x = b (H as in hermitian_solve.h) to AP_AMG_TOLERANCE, starting
 * from the guess in x; real: H, b and x are real (imaginary parts ignored,
 * x gets zero ones) and the solve runs in real arithmetic. Writes x on success; *iterations (may be NULL) gets the CG iterations. Not
 * converging within AP_AMG_MAX_ITERATIONS, or a breakdown (H not positive
 * definite), is AP_ESOLVE; out of memory AP_ENOMEM. */
enum ap_status ap_hermitian_amg_solve(const struct ap_hermitian *H, bool real,
                                      const double complex *b, double complex *x, int *iterations,
                                      struct ap_error *err);

#endif

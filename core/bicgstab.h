/*
 * bicgstab.h -- right-preconditioned BiCGStab for a nonsymmetric system.
 *
 * [V92] H. A. van der Vorst, "Bi-CGSTAB: a fast and smoothly converging
 *       variant of Bi-CG for the solution of nonsymmetric linear systems",
 *       SIAM J. Sci. Stat. Comput. 13 (1992) 631-644, Alg. "preconditioned
 *       Bi-CGSTAB" with the preconditioner applied on the right.
 */
#ifndef AP_BICGSTAB_H
#define AP_BICGSTAB_H

#include "ap.h"
#include "csr.h"

/* out = M^-1 in, a fixed linear operator. */
typedef void (*ap_precondition_fn)(void *ctx, const double *in, double *out);

struct ap_krylov_result {
    int iterations;
    double relres; /* ||b - A x||_2 / ||b||_2 recomputed at the end (||r|| if b = 0) */
    bool converged;
};

/* Solves A x = b from the initial guess in x until the recomputed relative
 * residual is at most rtol or maxit iterations are done. Returns AP_ENOMEM
 * when its 8 work vectors cannot be had, else AP_OK (convergence in *out). */
enum ap_status ap_bicgstab(const struct ap_csr *A, const double *b, double *x, ap_precondition_fn M,
                           void *ctx, double rtol, int maxit, struct ap_krylov_result *out);

#endif

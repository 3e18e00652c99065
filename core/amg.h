/*
 * amg.h -- a classical (Ruge-Stüben) algebraic multigrid hierarchy for the
 * interior system, used as the preconditioner of a Krylov method.
 *
 * [RS87] J. W. Ruge, K. Stüben, "Algebraic multigrid", in Multigrid Methods,
 *        SIAM Frontiers in Applied Mathematics 3 (1987), 73-130.
 * [S01]  K. Stüben, "A review of algebraic multigrid", J. Comput. Appl.
 *        Math. 128 (2001) 281-309; and Appendix A of Trottenberg, Oosterlee,
 *        Schüller, "Multigrid" (2001).
 */
#ifndef AP_AMG_H
#define AP_AMG_H

#include "ap.h"
#include "csr.h"
#include "exec.h"

struct ap_amg;      /* the hierarchy: read-only once built, shareable by threads */
struct ap_amg_work; /* one solve's vectors: one per concurrent solve */

/* Builds the hierarchy of A (borrowed: it must outlive the hierarchy; its
 * diagonal must be positive); the Galerkin products run in chunks on ex
 * (NULL: serial; the result does not depend on it). On failure *out is NULL:
 * AP_ENOMEM, or AP_ESOLVE when a coarse diagonal vanishes (not an M-matrix). */
enum ap_status ap_amg_setup(const struct ap_csr *A, const struct ap_exec *ex, struct ap_amg **out,
                            struct ap_error *err);
void ap_amg_free(struct ap_amg *h); /* NULL-safe */

/* The borrowed finest matrix got new values (same pattern): the cycle's
 * copy of them is refreshed; the coarse levels stay those of the old
 * values (still a preconditioner, a less exact one). */
void ap_amg_refresh_finest(struct ap_amg *h);

int ap_amg_levels(const struct ap_amg *h);
/* Rows and entries of level l's matrix. */
void ap_amg_level_size(const struct ap_amg *h, int l, int *rows, long *entries);
/* Σ over levels of nnz(A_l) / nnz(A_0). */
double ap_amg_operator_complexity(const struct ap_amg *h);

struct ap_amg_work *ap_amg_work_new(const struct ap_amg *h); /* NULL when out of memory */
void ap_amg_work_free(struct ap_amg_work *w);                /* NULL-safe */

/* out = M^-1 in: one V(1,1)-cycle from a zero guess, forward Gauss-Seidel
 * before and backward after the coarse correction. A fixed linear operator,
 * so any Krylov method can use it. */
void ap_amg_vcycle(const struct ap_amg *h, struct ap_amg_work *w, const double *in, double *out);

#endif

/*
 * amg_parts.h -- the steps of one AMG coarsening, shared by core/amg*.c
 * (the symbols of [RS87] and [S01] are mapped in amg.c).
 */
#ifndef AP_AMG_PARTS_H
#define AP_AMG_PARTS_H

#include "csr.h"
#include "exec.h"

#define STRONG_THRESHOLD 0.25 /* θ */
#define MAX_INTERP       3    /* interpolation entries kept per fine row */
#define MAX_CHUNKS       16   /* row chunks of a parallel step, at most */

enum { UNDECIDED = 0, COARSE = 1, FINE = 2 };

/* The C/F split of A [RS87]: strong[k] for every entry of A (row i depends
 * strongly on column j), cf[i] COARSE or FINE. Returns the number of C
 * points, or -1 when out of memory. */
int ap_amg_split(const struct ap_csr *A, unsigned char *strong, unsigned char *cf);

/* P (n x nc) by standard interpolation [S01 §4.2.3], truncated to
 * MAX_INTERP entries per row, in chunks of rows on ex. inv_diag: 1 / a_ii.
 * Returns 0, or -1 when out of memory (P's arrays then for the caller to free). */
int ap_amg_interpolation(const struct ap_csr *A, const double *inv_diag,
                         const unsigned char *strong, const unsigned char *cf, int nc,
                         const struct ap_exec *ex, struct ap_csr *P);

/* R = P^T and Ac = R A P, in chunks of coarse rows on ex. Returns 0, or -1
 * when out of memory (the arrays made so far then for the caller to free). */
int ap_amg_galerkin(const struct ap_csr *P, const struct ap_csr *A, const struct ap_exec *ex,
                    struct ap_csr *R, struct ap_csr *Ac);

#endif

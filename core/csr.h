/*
 * csr.h -- a sparse matrix in compressed rows, the form the solvers share.
 *
 * Row r holds the columns j[p[r] .. p[r+1]-1], no duplicates, with the values
 * x[..]; ascending for the system and the AMG's coarse matrices (UMFPACK and
 * KLU need it), in any order for the AMG's transfer operators. int indices:
 * a 4M-vertex mesh has about 28M entries.
 */
#ifndef AP_CSR_H
#define AP_CSR_H

struct ap_csr {
    int rows, cols;
    int *p; /* rows + 1 */
    int *j; /* p[rows] */
    double *x;
};

/* y = A x. */
void ap_csr_multiply(const struct ap_csr *A, const double *x, double *y);

/* r = b - A x; returns ||r||_2. */
double ap_csr_residual(const struct ap_csr *A, const double *x, const double *b, double *r);

void ap_csr_free(struct ap_csr *A); /* frees the arrays, NULL-safe, idempotent */

#endif

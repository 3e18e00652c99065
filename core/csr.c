/*
 * csr.c -- products and residuals of a compressed-row matrix (csr.h).
 */
#include "core/csr.h"

#include <math.h>
#include <stdlib.h>

void ap_csr_multiply(const struct ap_csr *A, const double *x, double *y)
{
    for (int r = 0; r < A->rows; r++) {
        double s = 0.0;
        for (int k = A->p[r]; k < A->p[r + 1]; k++)
            s += A->x[k] * x[A->j[k]];
        y[r] = s;
    }
}

double ap_csr_residual(const struct ap_csr *A, const double *x, const double *b, double *r)
{
    double rr = 0.0;
    for (int i = 0; i < A->rows; i++) {
        double s = b[i];
        for (int k = A->p[i]; k < A->p[i + 1]; k++)
            s -= A->x[k] * x[A->j[k]];
        r[i] = s;
        rr += s * s;
    }
    return sqrt(rr);
}

void ap_csr_free(struct ap_csr *A)
{
    if (!A)
        return;
    free(A->p);
    free(A->j);
    free(A->x);
    A->p = NULL;
    A->j = NULL;
    A->x = NULL;
    A->rows = A->cols = 0;
}

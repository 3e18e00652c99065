/*
 * hermitian_solve.c -- the solve of a Hermitian (or real symmetric)
 * positive-definite system: CHOLMOD (SuiteSparse) sparse Cholesky up to
 * direct_max unknowns, AMG-preconditioned CG above (hermitian_amg.c), and
 * Cholesky again when CG does not converge.
 *
 * CHOLMOD's complex xtype stores re, im interleaved: the layout of C11's
 * double complex, so values are copied without conversion. Its Common is
 * local to the call (no globals) and prints nothing (print = 0).
 *
 * Measured 2026-12-15 on this 2-core machine (shared, load 2-12; a
 * throwaway driver and tests/bench/bench_field.c; face graphs of bumpy
 * patches, 1 BLAS thread):
 *   - the complex Hermitian form beats the real symmetric one of twice the
 *     size (2x2 blocks): 0.62 s vs 1.24 s at 100k faces;
 *   - simplicial beats supernodal at these sizes (0.17 s vs 0.34 s, real,
 *     100k), and a direct solve at 1M faces takes 10 s (real) or more, the
 *     reason for the multigrid path;
 *   - crossover: at 20k faces CHOLMOD (simplicial) 0.11 s hard / 0.23 s soft
 *     vs multigrid 0.20 s / 0.26 s; at 100k multigrid wins 2-4x. Hence
 *     AP_HERMITIAN_DIRECT_MAX = 20000.
 */
#include "core/hermitian_solve.h"

#include <cholmod.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/hermitian_amg.h"

#define STR_(x) #x
#define STR(x)  STR_(x)

const char *ap_hermitian_solver_name(void)
{
    return "CHOLMOD " STR(CHOLMOD_MAIN_VERSION) "." STR(CHOLMOD_SUB_VERSION) "." STR(
        CHOLMOD_SUBSUB_VERSION);
}

static enum ap_status fail(cholmod_common *c, struct ap_error *err, const char *what)
{
    if (c->status == CHOLMOD_OUT_OF_MEMORY)
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory in CHOLMOD (%s)", what);
    return ap_error_set(err, AP_ESOLVE, -1, "CHOLMOD failed (%s, status %d)", what, c->status);
}

/* The lower triangle of H as a CHOLMOD matrix (stype -1). */
static cholmod_sparse *assemble(const struct ap_hermitian *H, bool real, cholmod_common *c)
{
    size_t nnz = 0;
    for (int i = 0; i < H->n; i++)
        for (int k = H->ptr[i]; k < H->ptr[i + 1]; k++)
            nnz += H->col[k] <= i;
    cholmod_triplet *T = cholmod_allocate_triplet((size_t)H->n, (size_t)H->n, nnz ? nnz : 1, -1,
                                                  real ? CHOLMOD_REAL : CHOLMOD_COMPLEX, c);
    if (!T)
        return NULL;
    int *ti = T->i, *tj = T->j;
    double *tx = T->x;
    double complex *tz = T->x;
    size_t k = 0;
    for (int i = 0; i < H->n; i++) {
        for (int q = H->ptr[i]; q < H->ptr[i + 1]; q++) {
            if (H->col[q] > i)
                continue;
            ti[k] = i;
            tj[k] = H->col[q];
            if (real)
                tx[k] = creal(H->val[q]);
            else
                tz[k] = H->val[q];
            k++;
        }
    }
    T->nnz = nnz;
    cholmod_sparse *A = cholmod_triplet_to_sparse(T, nnz, c);
    cholmod_free_triplet(&T, c);
    return A;
}

/* A simplicial LDL' factorization succeeds on indefinite matrices: positive
 * definite means every pivot of D is positive. */
static bool positive_pivots(const cholmod_factor *L, bool real)
{
    const int *p = L->p;
    const double *x = L->x;
    if (L->is_super || L->is_ll)
        return true; /* LL' already refused non-positive pivots */
    for (size_t j = 0; j < L->n; j++)
        if (!((real ? x[p[j]] : x[2 * (size_t)p[j]]) > 0.0))
            return false;
    return true;
}

static enum ap_status solve_factored(int n, bool real, const double complex *b, double complex *x,
                                     cholmod_sparse *A, cholmod_common *c, struct ap_error *err)
{
    enum ap_status st = AP_OK;
    cholmod_factor *L = cholmod_analyze(A, c);
    cholmod_dense *B = NULL, *X = NULL;
    if (!L)
        return fail(c, err, "analysis");
    if (!cholmod_factorize(A, L, c) || c->status < CHOLMOD_OK) {
        st = fail(c, err, "factorization");
        goto cleanup_factor;
    }
    if (c->status == CHOLMOD_NOT_POSDEF || !positive_pivots(L, real)) {
        st = ap_error_set(err, AP_ESOLVE, -1,
                          "the field system is not positive definite (column %ld of %d)",
                          (long)L->minor, n);
        goto cleanup_factor;
    }
    B = cholmod_allocate_dense((size_t)n, 1, (size_t)n, real ? CHOLMOD_REAL : CHOLMOD_COMPLEX, c);
    if (!B) {
        st = fail(c, err, "right-hand side");
        goto cleanup_factor;
    }
    double *bx = B->x;
    for (int i = 0; i < n; i++) {
        if (real)
            bx[i] = creal(b[i]);
        else
            ((double complex *)B->x)[i] = b[i];
    }
    X = cholmod_solve(CHOLMOD_A, L, B, c);
    if (!X) {
        st = fail(c, err, "solve");
        goto cleanup_factor;
    }
    const double *xx = X->x;
    for (int i = 0; i < n; i++) {
        double complex v = real ? xx[i] : ((const double complex *)X->x)[i];
        if (!isfinite(creal(v)) || !isfinite(cimag(v))) {
            st = ap_error_set(err, AP_ESOLVE, -1, "the field solve gave a non-finite value");
            goto cleanup_factor;
        }
    }
    for (int i = 0; i < n; i++)
        x[i] = real ? xx[i] : ((const double complex *)X->x)[i];
cleanup_factor:
    cholmod_free_dense(&X, c);
    cholmod_free_dense(&B, c);
    cholmod_free_factor(&L, c);
    return st;
}

static enum ap_status cholesky(const struct ap_hermitian *H, bool real, const double complex *b,
                               double complex *x, struct ap_error *err)
{
    cholmod_common c;
    cholmod_start(&c);
    c.print = 0;
    c.supernodal = CHOLMOD_SIMPLICIAL; /* measured faster at these sizes (header) */
    enum ap_status st;
    cholmod_sparse *A = assemble(H, real, &c);
    if (!A)
        st = fail(&c, err, "assembly");
    else
        st = solve_factored(H->n, real, b, x, A, &c, err);
    cholmod_free_sparse(&A, &c);
    cholmod_finish(&c);
    return st;
}

enum ap_status ap_hermitian_solve(const struct ap_hermitian *H, bool real, const double complex *b,
                                  double complex *x, int direct_max, int *iterations,
                                  struct ap_error *err)
{
    if (iterations)
        *iterations = 0;
    if (H->n == 0)
        return AP_OK;
    if (H->n > direct_max) {
        enum ap_status st = ap_hermitian_amg_solve(H, real, b, x, iterations, err);
        if (st != AP_ESOLVE) /* did not converge: the factorization decides */
            return st;
    }
    return cholesky(H, real, b, x, err);
}

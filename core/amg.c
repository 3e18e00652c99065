/*
 * amg.c -- classical algebraic multigrid for the interior system A = I - W:
 * the hierarchy (C/F split in amg_coarsen.c, interpolation in
 * amg_interpolation.c, R A P in amg_galerkin.c) and the V-cycle.
 *
 * [RS87] J. W. Ruge, K. Stüben, "Algebraic multigrid", SIAM Frontiers in
 *        Applied Mathematics 3 (1987): strength of connection, the first
 *        coarsening pass (§4.2, "A1"), Galerkin coarse operators.
 * [S01]  K. Stüben, "A review of algebraic multigrid", J. Comput. Appl. Math.
 *        128 (2001) §4: standard interpolation (strong F neighbours
 *        eliminated, then the direct formula with separate positive and
 *        negative parts), interpolation truncation.
 * A is an M-matrix here (convex weights: a_ii = 1, a_ij = -α_ij <= 0, row
 * sums >= 0), the case classical AMG was designed for. It is nonsymmetric;
 * the coarse operator is R A P with R = P^T, as in [S01] for nonsymmetric A.
 *
 * S_i       strong dependencies of i: j != i with -a_ij >= θ max_k(-a_ik)
 * S_i^T     the points that depend strongly on i; λ_i = |S_i^T| (measure)
 * C, F      coarse and fine points; P_i the interpolatory set of F point i
 *           (strong C points of i and of its strong F neighbours)
 * P, R      prolongation (fine x coarse) and restriction P^T
 * θ         STRONG_THRESHOLD
 *
 * Parameters (STRONG_THRESHOLD, MAX_INTERP in amg_parts.h, COARSEST) are the common
 * defaults for 2D problems; docs/PERF.md has the measurements, and why
 * direct interpolation (V-cycle factor 0.7 here) and dropping small coarse
 * entries (divergence) were left.
 */
#include "core/amg.h"

#include "core/amg_parts.h"
#include "core/exec.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define COARSEST      400 /* dense LU at or below this many unknowns */
#define MAX_LEVELS    30
#define STALLED       0.9 /* coarse/fine ratio above which coarsening stops */
#define COARSE_SWEEPS 20  /* Gauss-Seidel sweeps on a large stalled coarsest level */

/* The cycle reads the values as floats (Af, Pf, Rf): a third less memory
 * traffic in a memory-bound cycle. The preconditioner stays one fixed
 * linear operator, computed in double on float-rounded matrices (relative
 * perturbation 6e-8), so BiCGStab's convergence is unchanged. The double
 * values of P, R and the coarse A are freed once the hierarchy is built. */
struct level {
    struct ap_csr A; /* level 0 borrows the caller's arrays */
    struct ap_csr P; /* to level + 1 (unused on the coarsest) */
    struct ap_csr R;
    double *inv_diag;
    float *Af, *Pf, *Rf;
};

struct ap_amg {
    int nlevels;
    struct level lev[MAX_LEVELS];
    double *lu; /* coarsest level, dense LU with partial pivoting, or NULL */
    int *piv;
};

struct ap_amg_work {
    int nlevels;
    double *b[MAX_LEVELS], *x[MAX_LEVELS], *r[MAX_LEVELS];
};

/* ---------------------------------------------------------------- setup */

static enum ap_status inverse_diagonal(struct level *L, int l, struct ap_error *err)
{
    const struct ap_csr *A = &L->A;
    L->inv_diag = malloc(((size_t)A->rows + 1) * sizeof *L->inv_diag);
    if (!L->inv_diag)
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory for the multigrid hierarchy");
    for (int i = 0; i < A->rows; i++) {
        double d = 0.0;
        for (int k = A->p[i]; k < A->p[i + 1]; k++)
            if (A->j[k] == i)
                d = A->x[k];
        if (!(d > 0.0))
            return ap_error_set(err, AP_ESOLVE, -1,
                                "multigrid level %d, row %d: diagonal %g is not positive", l, i, d);
        L->inv_diag[i] = 1.0 / d;
    }
    return AP_OK;
}

/* The next level below level l: C/F split, P, R, R A P. Returns 1 when
 * coarsening stalls (level l stays the coarsest), 0 on success, -1 when out
 * of memory. */
static int coarsen_level(struct ap_amg *h, int l, const struct ap_exec *ex)
{
    struct level *L = &h->lev[l], *C = &h->lev[l + 1];
    const struct ap_csr *A = &L->A;
    int n = A->rows, rc = -1;
    unsigned char *strong = malloc((size_t)A->p[n] + 1), *cf = malloc((size_t)n + 1);

    if (!strong || !cf)
        goto free_split;
    int nc = ap_amg_split(A, strong, cf);
    if (nc < 0)
        goto free_split;
    if (nc == 0 || nc > STALLED * n) {
        rc = 1;
        goto free_split;
    }
    if (ap_amg_interpolation(A, L->inv_diag, strong, cf, nc, ex, &L->P) != 0 ||
        ap_amg_galerkin(&L->P, A, ex, &L->R, &C->A) != 0)
        goto free_split;
    rc = 0;
free_split:
    free(strong);
    free(cf);
    return rc;
}

/* Dense LU with partial pivoting of the coarsest matrix. */
static enum ap_status factor_coarsest(struct ap_amg *h, struct ap_error *err)
{
    const struct ap_csr *A = &h->lev[h->nlevels - 1].A;
    int n = A->rows;
    h->lu = calloc((size_t)n * n + 1, sizeof *h->lu);
    h->piv = malloc(((size_t)n + 1) * sizeof *h->piv);
    if (!h->lu || !h->piv)
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory for the coarsest level");
    double *M = h->lu;
    for (int i = 0; i < n; i++)
        for (int k = A->p[i]; k < A->p[i + 1]; k++)
            M[(size_t)i * n + A->j[k]] = A->x[k];
    for (int c = 0; c < n; c++) {
        int best = c;
        for (int r = c + 1; r < n; r++)
            if (fabs(M[(size_t)r * n + c]) > fabs(M[(size_t)best * n + c]))
                best = r;
        h->piv[c] = best;
        if (!(fabs(M[(size_t)best * n + c]) > 0.0))
            return ap_error_set(err, AP_ESOLVE, -1, "coarsest multigrid level is singular");
        if (best != c)
            for (int k = 0; k < n; k++) {
                double t = M[(size_t)c * n + k];
                M[(size_t)c * n + k] = M[(size_t)best * n + k];
                M[(size_t)best * n + k] = t;
            }
        for (int r = c + 1; r < n; r++) {
            double f = M[(size_t)r * n + c] / M[(size_t)c * n + c];
            M[(size_t)r * n + c] = f;
            if (f != 0.0)
                for (int k = c + 1; k < n; k++)
                    M[(size_t)r * n + k] -= f * M[(size_t)c * n + k];
        }
    }
    return AP_OK;
}

static float *to_float(const double *x, int n)
{
    float *f = malloc(((size_t)n + 1) * sizeof *f);
    if (f)
        for (int k = 0; k < n; k++)
            f[k] = (float)x[k];
    return f;
}

/* The cycle's float values of every level (see struct level). */
static enum ap_status single_precision(struct ap_amg *h, struct ap_error *err)
{
    for (int l = 0; l < h->nlevels; l++) {
        struct level *L = &h->lev[l];
        bool last = l == h->nlevels - 1;
        L->Af = to_float(L->A.x, L->A.p[L->A.rows]);
        if (!last) {
            L->Pf = to_float(L->P.x, L->P.p[L->P.rows]);
            L->Rf = to_float(L->R.x, L->R.p[L->R.rows]);
        }
        if (!L->Af || (!last && (!L->Pf || !L->Rf)))
            return ap_error_set(err, AP_ENOMEM, -1, "out of memory for the multigrid hierarchy");
        free(L->P.x);
        free(L->R.x);
        L->P.x = L->R.x = NULL;
        if (l > 0) {
            free(L->A.x);
            L->A.x = NULL;
        }
    }
    return AP_OK;
}

enum ap_status ap_amg_setup(const struct ap_csr *A, const struct ap_exec *ex, struct ap_amg **out,
                            struct ap_error *err)
{
    struct ap_amg *h = calloc(1, sizeof *h);
    enum ap_status st;

    *out = NULL;
    if (!h)
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory for the multigrid hierarchy");
    h->lev[0].A = *A;
    h->nlevels = 1;
    for (;;) {
        int l = h->nlevels - 1;
        st = inverse_diagonal(&h->lev[l], l, err);
        if (st != AP_OK)
            goto fail;
        if (h->lev[l].A.rows <= COARSEST || l + 1 == MAX_LEVELS)
            break;
        int rc = coarsen_level(h, l, ex);
        if (rc < 0) {
            st = ap_error_set(err, AP_ENOMEM, -1, "out of memory for the multigrid hierarchy");
            goto fail;
        }
        if (rc > 0)
            break;
        h->nlevels++;
    }
    if (h->lev[h->nlevels - 1].A.rows <= COARSEST) {
        st = factor_coarsest(h, err);
        if (st != AP_OK)
            goto fail;
    }
    st = single_precision(h, err);
    if (st != AP_OK)
        goto fail;
    *out = h;
    return AP_OK;
fail:
    ap_amg_free(h);
    return st;
}

void ap_amg_refresh_finest(struct ap_amg *h)
{
    struct level *L = &h->lev[0];
    for (int k = 0; k < L->A.p[L->A.rows]; k++)
        L->Af[k] = (float)L->A.x[k];
}

void ap_amg_free(struct ap_amg *h)
{
    if (!h)
        return;
    for (int l = 0; l < MAX_LEVELS; l++) {
        if (l > 0)
            ap_csr_free(&h->lev[l].A);
        ap_csr_free(&h->lev[l].P);
        ap_csr_free(&h->lev[l].R);
        free(h->lev[l].inv_diag);
        free(h->lev[l].Af);
        free(h->lev[l].Pf);
        free(h->lev[l].Rf);
    }
    free(h->lu);
    free(h->piv);
    free(h);
}

int ap_amg_levels(const struct ap_amg *h)
{
    return h->nlevels;
}

void ap_amg_level_size(const struct ap_amg *h, int l, int *rows, long *entries)
{
    *rows = h->lev[l].A.rows;
    *entries = h->lev[l].A.p[h->lev[l].A.rows];
}

double ap_amg_operator_complexity(const struct ap_amg *h)
{
    double nz = 0.0;
    for (int l = 0; l < h->nlevels; l++)
        nz += h->lev[l].A.p[h->lev[l].A.rows];
    return nz / h->lev[0].A.p[h->lev[0].A.rows];
}

/* ---------------------------------------------------------------- cycle */

struct ap_amg_work *ap_amg_work_new(const struct ap_amg *h)
{
    struct ap_amg_work *w = calloc(1, sizeof *w);
    if (!w)
        return NULL;
    w->nlevels = h->nlevels;
    for (int l = 0; l < h->nlevels; l++) {
        size_t n = (size_t)h->lev[l].A.rows + 1;
        w->r[l] = malloc(n * sizeof(double));
        if (l > 0) {
            w->b[l] = malloc(n * sizeof(double));
            w->x[l] = malloc(n * sizeof(double));
        }
        if (!w->r[l] || (l > 0 && (!w->b[l] || !w->x[l]))) {
            ap_amg_work_free(w);
            return NULL;
        }
    }
    return w;
}

void ap_amg_work_free(struct ap_amg_work *w)
{
    if (!w)
        return;
    for (int l = 0; l < w->nlevels; l++) {
        free(w->b[l]);
        free(w->x[l]);
        free(w->r[l]);
    }
    free(w);
}

/* b_i - (A x)_i with A's float values, four partial sums: Gauss-Seidel is
 * bound by the latency of one long chain of dependent additions otherwise. */
static inline double row_residual(const struct ap_csr *A, const float *ax, int i, const double *b,
                                  const double *x)
{
    int k = A->p[i], end = A->p[i + 1];
    double s0 = b[i], s1 = 0.0, s2 = 0.0, s3 = 0.0;
    for (; k + 3 < end; k += 4) {
        s0 -= ax[k] * x[A->j[k]];
        s1 -= ax[k + 1] * x[A->j[k + 1]];
        s2 -= ax[k + 2] * x[A->j[k + 2]];
        s3 -= ax[k + 3] * x[A->j[k + 3]];
    }
    for (; k < end; k++)
        s0 -= ax[k] * x[A->j[k]];
    return (s0 + s1) + (s2 + s3);
}

/* One Gauss-Seidel sweep, x_i += (b_i - (A x)_i) / a_ii, in the order
 * 0, h, 1, h+1, ... (h = n/2; the backward sweep is its exact reverse): no
 * slower than 0, 1, 2, ... and it gives the processor two independent
 * chains (docs/PERF.md). One fixed sequential order: a linear,
 * deterministic smoother. */
static void gauss_seidel(const struct level *L, const double *b, double *x, bool forward)
{
    const struct ap_csr *A = &L->A;
    const float *ax = L->Af;
    const double *d = L->inv_diag;
    int n = A->rows, h = n / 2;
    if (forward) {
        for (int i = 0; i < h; i++) {
            x[i] += row_residual(A, ax, i, b, x) * d[i];
            x[i + h] += row_residual(A, ax, i + h, b, x) * d[i + h];
        }
        if (n % 2)
            x[n - 1] += row_residual(A, ax, n - 1, b, x) * d[n - 1];
    } else {
        if (n % 2)
            x[n - 1] += row_residual(A, ax, n - 1, b, x) * d[n - 1];
        for (int i = h - 1; i >= 0; i--) {
            x[i + h] += row_residual(A, ax, i + h, b, x) * d[i + h];
            x[i] += row_residual(A, ax, i, b, x) * d[i];
        }
    }
}

/* y = M x (assign) or y += M x (accumulate) with M's pattern and float values. */
static void multiply_float(const struct ap_csr *M, const float *mx, const double *x, double *y,
                           bool accumulate)
{
    for (int i = 0; i < M->rows; i++) {
        double s = 0.0;
        for (int k = M->p[i]; k < M->p[i + 1]; k++)
            s += mx[k] * x[M->j[k]];
        y[i] = accumulate ? y[i] + s : s;
    }
}

static void residual_float(const struct level *L, const double *x, const double *b, double *r)
{
    const struct ap_csr *A = &L->A;
    for (int i = 0; i < A->rows; i++)
        r[i] = row_residual(A, L->Af, i, b, x);
}

static void solve_coarsest(const struct ap_amg *h, const double *b, double *x)
{
    const struct level *L = &h->lev[h->nlevels - 1];
    int n = L->A.rows;
    if (!h->lu) { /* stalled coarsening: smooth hard instead of solving */
        memset(x, 0, (size_t)n * sizeof *x);
        for (int s = 0; s < COARSE_SWEEPS; s++) {
            gauss_seidel(L, b, x, true);
            gauss_seidel(L, b, x, false);
        }
        return;
    }
    memcpy(x, b, (size_t)n * sizeof *x);
    for (int c = 0; c < n; c++) {
        int p = h->piv[c];
        double t = x[c];
        x[c] = x[p];
        x[p] = t;
        for (int r = c + 1; r < n; r++)
            x[r] -= h->lu[(size_t)r * n + c] * x[c];
    }
    for (int r = n - 1; r >= 0; r--) {
        double s = x[r];
        for (int k = r + 1; k < n; k++)
            s -= h->lu[(size_t)r * n + k] * x[k];
        x[r] = s / h->lu[(size_t)r * n + r];
    }
}

void ap_amg_vcycle(const struct ap_amg *h, struct ap_amg_work *w, const double *in, double *out)
{
    int last = h->nlevels - 1;
    const double *b[MAX_LEVELS];
    double *x[MAX_LEVELS];

    for (int l = 0; l <= last; l++) {
        b[l] = l == 0 ? in : w->b[l];
        x[l] = l == 0 ? out : w->x[l];
    }
    for (int l = 0; l < last; l++) {
        const struct level *L = &h->lev[l];
        memset(x[l], 0, (size_t)L->A.rows * sizeof *x[l]);
        gauss_seidel(L, b[l], x[l], true);
        residual_float(L, x[l], b[l], w->r[l]);
        multiply_float(&L->R, L->Rf, w->r[l], w->b[l + 1], false);
    }
    solve_coarsest(h, b[last], x[last]);
    for (int l = last - 1; l >= 0; l--) {
        const struct level *L = &h->lev[l];
        multiply_float(&L->P, L->Pf, x[l + 1], x[l], true);
        gauss_seidel(L, b[l], x[l], false);
    }
}

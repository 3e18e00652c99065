/*
 * hermitian_amg.c -- CG with a smoothed-aggregation multigrid V-cycle as the
 * preconditioner, in complex arithmetic.
 *
 * [VMB96] P. Vaněk, J. Mandel, M. Brezina, "Algebraic multigrid by smoothed
 *         aggregation for second and fourth order elliptic problems",
 *         Computing 56 (1996): strength of connection, aggregation (their
 *         steps 1-3), prolongator smoothing P = (I - ω D⁻¹ A) P_tent,
 *         Galerkin coarse operators A_c = P^H A P.
 * [S03]   Y. Saad, "Iterative methods for sparse linear systems", 2nd ed.,
 *         Alg. 9.1 (preconditioned CG).
 *
 * Complex twist (our choice): the near-kernel of a connection Laplacian is a
 * parallel field, x_i = r_ij x_j with a_ij = -w_ij r_ij, so a tentative
 * prolongator column is not constant but carries the phases
 * q_i = (-a_ij/|a_ij|) q_j, grown from each aggregate's root. With real
 * matrices of negative off-diagonals every q is 1: plain aggregation.
 *
 * theta     strength: |a_ij|² >= theta² a_ii a_jj            [VMB96 eq. 3.1]
 * omega     4 / (3 ρ), ρ the Gershgorin bound of D⁻¹A          [VMB96 §4]
 * smoother  one forward Gauss-Seidel sweep before the coarse correction and
 *           one backward after: a symmetric V-cycle, so CG stays valid
 * coarsest  dense Cholesky at COARSE_MAX unknowns or fewer; when coarsening
 *           stalls (strongly diagonally dominant rows), four symmetric
 *           Gauss-Seidel sweeps instead
 *
 * Hot loops multiply complex numbers by hand (cmul): C11's `*` on complex
 * operands calls the IEEE-exact __muldc3, several times slower, and the
 * NaN/inf cases it guards do not occur here.
 */
#include "core/hermitian_amg.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define THETA      0.08
#define COARSE_MAX 120
#define MAX_LEVELS 20

struct csr {
    int n, m; /* rows, columns */
    int *ptr, *col;
    double complex *val;
};

struct level {
    struct csr A, P, R; /* R = P^H; P, R unused on the coarsest level */
    double *inv_diag;
    double complex *r, *x, *b;
};

struct amg {
    int nlev;
    struct level lev[MAX_LEVELS];
    double complex *chol; /* dense lower factor of the coarsest A, or NULL */
};

static inline double complex cmul(double complex a, double complex b)
{
    return CMPLX(creal(a) * creal(b) - cimag(a) * cimag(b),
                 creal(a) * cimag(b) + cimag(a) * creal(b));
}

/* |a| without hypot's overflow care: entries here are O(edge weights). */
static inline double magnitude(double complex a)
{
    return sqrt(creal(a) * creal(a) + cimag(a) * cimag(a));
}

static inline double complex cdiv_real(double complex a, double d)
{
    return CMPLX(creal(a) / d, cimag(a) / d);
}

static void csr_free(struct csr *a)
{
    free(a->ptr);
    free(a->col);
    free(a->val);
    memset(a, 0, sizeof *a);
}

static bool csr_alloc(struct csr *a, int n, int m, size_t nnz)
{
    a->n = n;
    a->m = m;
    a->ptr = malloc(sizeof(int) * ((size_t)n + 1));
    a->col = malloc(sizeof(int) * (nnz + 1));
    a->val = malloc(sizeof(double complex) * (nnz + 1));
    return a->ptr && a->col && a->val;
}

static double diag_of(const struct csr *a, int i)
{
    for (int k = a->ptr[i]; k < a->ptr[i + 1]; k++)
        if (a->col[k] == i)
            return creal(a->val[k]);
    return 0.0;
}

/* C = A B by rows (Gustavson): a symbolic pass counts each row's entries,
 * the numeric pass fills them; mark and acc are workspaces of B->m. */
static bool spgemm(const struct csr *A, const struct csr *B, struct csr *C)
{
    int *mark = malloc(sizeof(int) * ((size_t)B->m + 1));
    double complex *acc = malloc(sizeof(double complex) * ((size_t)B->m + 1));
    int *count = malloc(sizeof(int) * ((size_t)A->n + 1));
    bool ok = mark && acc && count;
    size_t nnz = 0;
    for (int j = 0; ok && j < B->m; j++)
        mark[j] = -1;
    for (int i = 0; ok && i < A->n; i++) {
        int c = 0;
        for (int k = A->ptr[i]; k < A->ptr[i + 1]; k++)
            for (int q = B->ptr[A->col[k]]; q < B->ptr[A->col[k] + 1]; q++)
                if (mark[B->col[q]] != i) {
                    mark[B->col[q]] = i;
                    c++;
                }
        count[i] = c;
        nnz += (size_t)c;
    }
    ok = ok && csr_alloc(C, A->n, B->m, nnz);
    for (int j = 0; ok && j < B->m; j++)
        mark[j] = -1;
    size_t at = 0;
    for (int i = 0; ok && i < A->n; i++) {
        C->ptr[i] = (int)at;
        size_t start = at;
        for (int k = A->ptr[i]; k < A->ptr[i + 1]; k++) {
            double complex a = A->val[k];
            for (int q = B->ptr[A->col[k]]; q < B->ptr[A->col[k] + 1]; q++) {
                int j = B->col[q];
                if (mark[j] != i) {
                    mark[j] = i;
                    C->col[at++] = j;
                    acc[j] = 0.0;
                }
                acc[j] += cmul(a, B->val[q]);
            }
        }
        for (size_t q = start; q < at; q++)
            C->val[q] = acc[C->col[q]];
    }
    if (ok)
        C->ptr[A->n] = (int)at;
    free(mark);
    free(acc);
    free(count);
    if (!ok)
        csr_free(C);
    return ok;
}

/* T = A^H. */
static bool conj_transpose(const struct csr *A, struct csr *T)
{
    size_t nnz = (size_t)A->ptr[A->n];
    if (!csr_alloc(T, A->m, A->n, nnz)) {
        csr_free(T);
        return false;
    }
    memset(T->ptr, 0, sizeof(int) * ((size_t)A->m + 1));
    for (size_t k = 0; k < nnz; k++)
        T->ptr[A->col[k] + 1]++;
    for (int j = 0; j < A->m; j++)
        T->ptr[j + 1] += T->ptr[j];
    for (int i = 0; i < A->n; i++)
        for (int k = A->ptr[i]; k < A->ptr[i + 1]; k++) {
            int at = T->ptr[A->col[k]]++;
            T->col[at] = i;
            T->val[at] = conj(A->val[k]);
        }
    for (int j = A->m; j > 0; j--)
        T->ptr[j] = T->ptr[j - 1];
    T->ptr[0] = 0;
    return true;
}

static bool strong(const struct csr *A, const double *d, int i, int k)
{
    int j = A->col[k];
    double re = creal(A->val[k]), im = cimag(A->val[k]);
    return j != i && re * re + im * im >= THETA * THETA * d[i] * d[j];
}

/* Starts aggregate id at root i with its strong neighbours that are still
 * free (all of them in step 1), phases grown from the root. */
static void seed_aggregate(const struct csr *A, const double *d, int i, int id, int *agg,
                           double complex *q)
{
    agg[i] = id;
    q[i] = 1.0;
    for (int k = A->ptr[i]; k < A->ptr[i + 1]; k++) {
        int j = A->col[k];
        if (strong(A, d, i, k) && agg[j] < 0) {
            agg[j] = id;
            q[j] = -conj(A->val[k]) / magnitude(A->val[k]); /* a_ji = conj(a_ij) */
        }
    }
}

/* Aggregates [VMB96 steps 1-3] with phases: agg[i] = aggregate or -1 (no
 * strong neighbour: left to the smoother), q[i] the phase; first[] marks the
 * step-1 members (workspace). Returns the number of aggregates. */
static int aggregate(const struct csr *A, const double *d, int *agg, double complex *q,
                     unsigned char *first)
{
    int n = A->n, nagg = 0;
    for (int i = 0; i < n; i++)
        agg[i] = -1;
    for (int i = 0; i < n; i++) { /* step 1: i and its strong neighbours, all free */
        bool free_all = agg[i] < 0, any = false;
        for (int k = A->ptr[i]; k < A->ptr[i + 1] && free_all; k++)
            if (strong(A, d, i, k)) {
                any = true;
                free_all = agg[A->col[k]] < 0;
            }
        if (free_all && any)
            seed_aggregate(A, d, i, nagg++, agg, q);
    }
    for (int i = 0; i < n; i++)
        first[i] = agg[i] >= 0;
    for (int i = 0; i < n; i++) { /* step 2: join the strongest step-1 neighbour */
        if (agg[i] >= 0)
            continue;
        int best = -1;
        double bw = 0.0;
        for (int k = A->ptr[i]; k < A->ptr[i + 1]; k++)
            if (strong(A, d, i, k) && first[A->col[k]] && magnitude(A->val[k]) > bw) {
                best = k;
                bw = magnitude(A->val[k]);
            }
        if (best >= 0) {
            int j = A->col[best];
            agg[i] = agg[j];
            q[i] = cmul(-A->val[best] / bw, q[j]);
        }
    }
    for (int i = 0; i < n; i++) { /* step 3: what is left, with strong links */
        bool any = false;
        for (int k = A->ptr[i]; k < A->ptr[i + 1] && !any; k++)
            any = strong(A, d, i, k);
        if (agg[i] < 0 && any)
            seed_aggregate(A, d, i, nagg++, agg, q);
    }
    return nagg;
}

/* P = (I - ω D⁻¹ A_F) P_tent with P_tent(i, agg[i]) = q[i] and A_F the
 * strong entries of A (and its diagonal): the filtered smoothing of
 * [VMB96 §4], which keeps P, and so the coarse operators, sparse. */
static bool smooth_prolongator(const struct csr *A, const double *d, const int *agg,
                               const double complex *q, int nagg, struct csr *P)
{
    double rho = 0.0;
    size_t nnz = 0;
    for (int i = 0; i < A->n; i++) {
        double s = d[i];
        for (int k = A->ptr[i]; k < A->ptr[i + 1]; k++)
            if (strong(A, d, i, k)) {
                s += magnitude(A->val[k]);
                nnz++;
            }
        rho = fmax(rho, s / d[i]);
        nnz++;
    }
    double omega = 4.0 / (3.0 * rho);
    int *mark = malloc(sizeof(int) * ((size_t)nagg + 1));
    if (!mark || !csr_alloc(P, A->n, nagg, nnz)) {
        free(mark);
        csr_free(P);
        return false;
    }
    for (int c = 0; c < nagg; c++)
        mark[c] = -1;
    int at = 0;
    for (int i = 0; i < A->n; i++) {
        int start = at;
        P->ptr[i] = at;
        for (int k = A->ptr[i]; k < A->ptr[i + 1]; k++) {
            int j = A->col[k];
            if ((j != i && !strong(A, d, i, k)) || agg[j] < 0)
                continue;
            double complex v = cmul(A->val[k], q[j]) * (-omega / d[i]);
            if (j == i)
                v += q[i];
            if (mark[agg[j]] < start) {
                mark[agg[j]] = at;
                P->col[at] = agg[j];
                P->val[at++] = v;
            } else {
                P->val[mark[agg[j]]] += v;
            }
        }
    }
    P->ptr[A->n] = at;
    free(mark);
    return true;
}

/* Dense Cholesky A = L L^H of the coarsest level, row-major lower L. */
static enum ap_status dense_cholesky(const struct csr *A, double complex **out)
{
    int n = A->n;
    double complex *L = calloc((size_t)n * (size_t)n + 1, sizeof(double complex));
    if (!L)
        return AP_ENOMEM;
    for (int i = 0; i < n; i++)
        for (int k = A->ptr[i]; k < A->ptr[i + 1]; k++)
            if (A->col[k] <= i)
                L[(size_t)i * n + A->col[k]] = A->val[k];
    for (int j = 0; j < n; j++) {
        double complex *Lj = L + (size_t)j * n;
        double s = creal(Lj[j]);
        for (int k = 0; k < j; k++)
            s -= creal(Lj[k]) * creal(Lj[k]) + cimag(Lj[k]) * cimag(Lj[k]);
        if (!(s > 0.0)) {
            free(L);
            return AP_ESOLVE;
        }
        Lj[j] = sqrt(s);
        for (int i = j + 1; i < n; i++) {
            double complex *Li = L + (size_t)i * n, t = Li[j];
            for (int k = 0; k < j; k++)
                t -= cmul(Li[k], conj(Lj[k]));
            Li[j] = cdiv_real(t, creal(Lj[j]));
        }
    }
    *out = L;
    return AP_OK;
}

static void amg_free(struct amg *h)
{
    for (int l = 0; l < MAX_LEVELS; l++) { /* all: a failed setup may leave one more */
        csr_free(&h->lev[l].P);
        csr_free(&h->lev[l].R);
        if (l > 0)
            csr_free(&h->lev[l].A);
        free(h->lev[l].r);
        free(h->lev[l].x);
        free(h->lev[l].b);
        free(h->lev[l].inv_diag);
    }
    free(h->chol);
    memset(h, 0, sizeof *h);
}

/* Coarsens level l into l+1; false when out of memory. *stop when l is to
 * be the coarsest. */
static bool coarsen(struct amg *h, int l, bool *stop)
{
    struct level *L = &h->lev[l];
    int n = L->A.n;
    double *d = malloc(sizeof(double) * ((size_t)n + 1));
    int *agg = malloc(sizeof(int) * ((size_t)n + 1));
    double complex *q = malloc(sizeof(double complex) * ((size_t)n + 1));
    unsigned char *first = malloc((size_t)n + 1);
    bool ok = d && agg && q && first;
    *stop = true;
    if (ok) {
        for (int i = 0; i < n; i++)
            d[i] = diag_of(&L->A, i);
        int nagg = aggregate(&L->A, d, agg, q, first);
        if (nagg > 0 && nagg < 0.8 * n) {
            struct csr AP = {0};
            ok = smooth_prolongator(&L->A, d, agg, q, nagg, &L->P) &&
                 conj_transpose(&L->P, &L->R) && spgemm(&L->A, &L->P, &AP) &&
                 spgemm(&L->R, &AP, &h->lev[l + 1].A);
            csr_free(&AP);
            *stop = !ok;
        }
    }
    free(d);
    free(agg);
    free(q);
    free(first);
    return ok;
}

/* The hierarchy: AP_OK, AP_ENOMEM, or AP_ESOLVE when the coarsest matrix is
 * not positive definite (so neither is H). */
static enum ap_status amg_setup(const struct ap_hermitian *H, struct amg *h)
{
    memset(h, 0, sizeof *h);
    struct level *L0 = &h->lev[0];
    L0->A = (struct csr){H->n, H->n, (int *)H->ptr, (int *)H->col, (double complex *)H->val};
    int l = 0;
    for (;;) {
        struct level *L = &h->lev[l];
        size_t n = (size_t)L->A.n + 1;
        h->nlev = l + 1;
        L->r = malloc(sizeof(double complex) * n);
        L->x = malloc(sizeof(double complex) * n);
        L->b = malloc(sizeof(double complex) * n);
        L->inv_diag = malloc(sizeof(double) * n);
        if (!L->r || !L->x || !L->b || !L->inv_diag)
            return AP_ENOMEM;
        for (int i = 0; i < L->A.n; i++)
            L->inv_diag[i] = 1.0 / diag_of(&L->A, i);
        bool stop = true;
        if (L->A.n > COARSE_MAX && l + 1 < MAX_LEVELS && !coarsen(h, l, &stop))
            return AP_ENOMEM;
        if (stop)
            break;
        l++;
    }
    struct csr *C = &h->lev[h->nlev - 1].A;
    if (C->n > COARSE_MAX)
        return AP_OK;
    return dense_cholesky(C, &h->chol);
}

/* One Gauss-Seidel sweep on A x = b, forward or backward, in the update
 * form x_i += (b_i - (A x)_i) / a_ii (no branch on the diagonal). */
static void gauss_seidel(const struct csr *A, const double *inv_diag, const double complex *b,
                         double complex *x, bool forward)
{
    for (int s = 0; s < A->n; s++) {
        int i = forward ? s : A->n - 1 - s;
        double complex t = b[i];
        for (int k = A->ptr[i]; k < A->ptr[i + 1]; k++)
            t -= cmul(A->val[k], x[A->col[k]]);
        x[i] += t * inv_diag[i];
    }
}

static void dense_solve(const double complex *L, int n, const double complex *b, double complex *x)
{
    for (int i = 0; i < n; i++) {
        double complex t = b[i];
        for (int k = 0; k < i; k++)
            t -= cmul(L[(size_t)i * n + k], x[k]);
        x[i] = cdiv_real(t, creal(L[(size_t)i * n + i]));
    }
    for (int i = n - 1; i >= 0; i--) {
        double complex t = x[i];
        for (int k = i + 1; k < n; k++)
            t -= cmul(conj(L[(size_t)k * n + i]), x[k]);
        x[i] = cdiv_real(t, creal(L[(size_t)i * n + i]));
    }
}

/* x = M⁻¹ b for level l (b in lev[l].b, result in lev[l].x). */
static void vcycle(const struct amg *h, int l)
{
    const struct level *L = &h->lev[l];
    int n = L->A.n;
    memset(L->x, 0, sizeof(double complex) * (size_t)n);
    if (l == h->nlev - 1) {
        if (h->chol) {
            dense_solve(h->chol, n, L->b, L->x);
        } else {
            for (int s = 0; s < 4; s++)
                gauss_seidel(&L->A, L->inv_diag, L->b, L->x, s % 2 == 0);
        }
        return;
    }
    const struct level *C = &h->lev[l + 1];
    gauss_seidel(&L->A, L->inv_diag, L->b, L->x, true);
    for (int i = 0; i < n; i++) {
        double complex t = L->b[i];
        for (int k = L->A.ptr[i]; k < L->A.ptr[i + 1]; k++)
            t -= cmul(L->A.val[k], L->x[L->A.col[k]]);
        L->r[i] = t;
    }
    for (int c = 0; c < C->A.n; c++) {
        double complex t = 0.0;
        for (int k = L->R.ptr[c]; k < L->R.ptr[c + 1]; k++)
            t += cmul(L->R.val[k], L->r[L->R.col[k]]);
        C->b[c] = t;
    }
    vcycle(h, l + 1);
    for (int i = 0; i < n; i++)
        for (int k = L->P.ptr[i]; k < L->P.ptr[i + 1]; k++)
            L->x[i] += cmul(L->P.val[k], C->x[L->P.col[k]]);
    gauss_seidel(&L->A, L->inv_diag, L->b, L->x, false);
}

static double dot_re(const double complex *a, const double complex *b, int n)
{
    double s = 0.0; /* Re(a^H b) */
    for (int i = 0; i < n; i++)
        s += creal(a[i]) * creal(b[i]) + cimag(a[i]) * cimag(b[i]);
    return s;
}

static void matvec(const struct csr *A, const double complex *x, double complex *y)
{
    for (int i = 0; i < A->n; i++) {
        double complex t = 0.0;
        for (int k = A->ptr[i]; k < A->ptr[i + 1]; k++)
            t += cmul(A->val[k], x[A->col[k]]);
        y[i] = t;
    }
}

/* Preconditioned CG [S03 Alg. 9.1] from the guess in x; r, p, w workspaces of n. */
static int pcg(const struct amg *h, const double complex *b, double complex *x, double complex *r,
               double complex *p, double complex *w)
{
    const struct level *L = &h->lev[0];
    int n = L->A.n;
    double bnorm = sqrt(dot_re(b, b, n));
    matvec(&L->A, x, r);
    for (int i = 0; i < n; i++)
        r[i] = b[i] - r[i];
    if (sqrt(dot_re(r, r, n)) <= AP_AMG_TOLERANCE * bnorm)
        return 0;
    memcpy(L->b, r, sizeof(double complex) * (size_t)n);
    vcycle(h, 0);
    memcpy(p, L->x, sizeof(double complex) * (size_t)n);
    double rz = dot_re(r, L->x, n);
    for (int it = 1; it <= AP_AMG_MAX_ITERATIONS; it++) {
        matvec(&L->A, p, w);
        double pw = dot_re(p, w, n);
        if (!(pw > 0.0) || !(rz > 0.0))
            return -1; /* not positive definite, or broken down */
        double alpha = rz / pw;
        for (int i = 0; i < n; i++) {
            x[i] += alpha * p[i];
            r[i] -= alpha * w[i];
        }
        if (sqrt(dot_re(r, r, n)) <= AP_AMG_TOLERANCE * bnorm)
            return it;
        memcpy(L->b, r, sizeof(double complex) * (size_t)n);
        vcycle(h, 0);
        double rz_new = dot_re(r, L->x, n), beta = rz_new / rz;
        rz = rz_new;
        for (int i = 0; i < n; i++)
            p[i] = L->x[i] + beta * p[i];
    }
    return -1;
}

enum ap_status ap_hermitian_amg_solve(const struct ap_hermitian *H, const double complex *b,
                                      double complex *x, int *iterations, struct ap_error *err)
{
    struct amg h;
    size_t n = (size_t)H->n + 1;
    enum ap_status st = AP_OK;
    double complex *sol = malloc(sizeof(double complex) * n);
    double complex *r = malloc(sizeof(double complex) * n);
    double complex *p = malloc(sizeof(double complex) * n);
    double complex *w = malloc(sizeof(double complex) * n);
    enum ap_status setup = amg_setup(H, &h);
    if (setup == AP_ESOLVE) {
        st = ap_error_set(err, AP_ESOLVE, -1, "the field system is not positive definite");
        goto cleanup_amg;
    }
    if (setup != AP_OK || !sol || !r || !p || !w) {
        st = ap_error_set(err, AP_ENOMEM, -1, "out of memory in the multigrid solver (n = %d)",
                          H->n);
        goto cleanup_amg;
    }
    memcpy(sol, x, sizeof(double complex) * (size_t)H->n);
    int it = pcg(&h, b, sol, r, p, w);
    if (it < 0) {
        st = ap_error_set(err, AP_ESOLVE, -1,
                          "multigrid CG did not converge in %d iterations (n = %d)",
                          AP_AMG_MAX_ITERATIONS, H->n);
        goto cleanup_amg;
    }
    memcpy(x, sol, sizeof(double complex) * (size_t)H->n);
    if (iterations)
        *iterations = it;
cleanup_amg:
    amg_free(&h);
    free(sol);
    free(r);
    free(p);
    free(w);
    return st;
}

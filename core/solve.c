/*
 * solve.c -- the one global sparse solve for the interior UVs [G §2], [N].
 *
 * For interior vertex i with ring weights α_ij (aligned with t->ring_vert):
 *     u_i - Σ_{j interior} α_ij u_j = Σ_{j boundary} α_ij u_j      (and v)
 * A is n_interior x n_interior, row r = t->interior_index[i], with a unit
 * diagonal and -α_ij off it; its pattern is the one-ring adjacency, hence
 * structurally symmetric. b_u, b_v collect the boundary terms. A is factorized
 * once (KLU or UMFPACK, by size) and both right-hand sides are solved with
 * that factor.
 *
 * A         the system matrix above; assembled row by row (CSR of A)
 * b_u, b_v  right-hand sides (boundary UVs weighted by α)
 * residual  max over u, v of ||A x - b||_2 / ||b||_2 (||r||_2 when ||b|| = 0)
 *
 * Failures are AP_ESOLVE with the solver's (KLU's or UMFPACK's) status
 * number and meaning (a zero pivot is "singular matrix"), a non-finite weight
 * or solution naming the vertex, or a residual above MAX_RESIDUAL; the solver
 * running out of memory is AP_ENOMEM. uv is written only on success.
 *
 * Choice of UMFPACK settings, measured 2026-12-13 with a throwaway driver in
 * /tmp on this 2-core machine (UMFPACK 5.7.9, OpenBLAS 0.3.21 pthread, -O2): flat n x n
 * grid, random diagonals, mean-value weights. Seconds for symbolic + numeric
 * + both solves (+ the transposition where "A"); peak RSS of the process.
 * Other sessions were loading the machine, so figures vary by ~10-20%.
 *
 *   unknowns  threads  ordering        At (CSR as A^T)       A (CSC by transpose)
 *   10k       1        AMD             0.07-0.10 s, 20 MB    0.08 s, 21 MB
 *   10k       1        METIS           0.10 s                0.11 s
 *   10k       1        CHOLMOD (->AMD) 0.08 s                0.08 s
 *   100k      1        AMD             0.86-1.0 s, 158 MB    0.87-1.0 s, 170 MB
 *   100k      1        METIS           1.22 s, 165 MB        1.21 s
 *   100k      1        CHOLMOD (->AMD) 0.93 s                0.97 s
 *   100k      2        AMD             0.86 s                0.90 s
 *   1M        1        AMD             14.3-15.5 s, 1.95 GB  15.0 s, 2.06 GB
 *   1M        1        METIS           17.5 s, 1.72 GB       18.1 s, 1.83 GB
 *   1M        1        CHOLMOD (->METIS) 17.6 s              18.2 s
 *   1M        2        AMD             14.4 s                13.6 s
 *   1M        2        METIS           18.6 s                16.2 s
 *
 * At 1M with AMD: symbolic 3.7-4.4 s, numeric 9.4-9.7 s (77 GFlop, L+U 117M
 * entries), 2 solves 0.8 s. METIS cuts L+U to 87M and the numeric phase to
 * ~7 s, but its ordering costs ~5 s more in the symbolic phase. Strategy
 * AUTO chooses SYMMETRIC on this pattern every time (same times); the
 * explicit SYMMETRIC saves the test. OpenBLAS threads: 2 gain at most ~7%
 * at 1M and nothing below (UMFPACK's fronts are small on 2D meshes); the
 * core sets nothing (no globals) -- the daemon should run with
 * OPENBLAS_NUM_THREADS=1 so BLAS threads do not fight its workers. A home-made
 * BFS nested dissection (UMFPACK_ORDERING_GIVEN) filled more than AMD (L+U
 * 10.6M, or 8.2M with AMD on 5k-vertex leaves, vs 7.6M at 100k)
 * and was dropped.
 *
 * Hence, for systems of KLU_MAX_UNKNOWNS and more: CSR of A handed to
 * UMFPACK as the CSC of A^T and solved with UMFPACK_At (no transposition
 * pass, ~115 MB less at 1M), UMFPACK_STRATEGY_SYMMETRIC, UMFPACK_ORDERING_AMD,
 * one refinement step. Below that, KLU (see KLU_MAX_UNKNOWNS). Page faults on
 * fresh memory are a large share of the time at every size on this machine;
 * the CLI and the daemon tune malloc in main() (the core sets no globals).
 */
#include "core/solve.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <klu.h>
#include <umfpack.h>

/* A relative residual above this is not a solution: a well-posed system of
 * convex weights gives ~1e-15, so only a numerically singular A gets here. */
#define MAX_RESIDUAL 1e-6

#define STR_(x) #x
#define STR(x)  STR_(x)
#define UMFPACK_NAME                                                                               \
    "UMFPACK " STR(UMFPACK_MAIN_VERSION) "." STR(UMFPACK_SUB_VERSION) "." STR(                     \
        UMFPACK_SUBSUB_VERSION) " (AMD ordering)"
#define KLU_NAME                                                                                   \
    "KLU " STR(KLU_MAIN_VERSION) "." STR(KLU_SUB_VERSION) "." STR(                                 \
        KLU_SUBSUB_VERSION) " (AMD ordering)"

/* Below this many unknowns KLU is faster: UMFPACK's frontal machinery and
 * its workspace (page faults on fresh memory) cost more than they save on a
 * small system. Measured crossover (tuned malloc, flat grids, 1 BLAS thread):
 *     unknowns   KLU (btf off)   UMFPACK
 *     1k         1.1 ms          2.3-2.6 ms   (9.3 ms with default malloc)
 *     5k         10.4 ms         13.6 ms
 *     10k        25.8 ms         34.9 ms
 *     20k        74 ms           67 ms
 *     100k       1.97 s          1.03 s
 * KLU has no BLAS and no refinement; its residual is 1e-15..1e-14. */
#define KLU_MAX_UNKNOWNS 15000

const char *ap_solver_name(int n_interior)
{
    return n_interior < KLU_MAX_UNKNOWNS ? KLU_NAME : UMFPACK_NAME;
}

/* The system in compressed rows: row r holds the columns Aj[Ap[r]..Ap[r+1]-1]
 * ascending, no duplicates (UMFPACK requires both, KLU the latter). */
struct system {
    long n;
    long *Ap, *Aj;
    double *Ax;
    double *b; /* 2n: b_u then b_v */
};

static void system_free(struct system *s)
{
    free(s->Ap);
    free(s->Aj);
    free(s->Ax);
    free(s->b);
}

static const char *umfpack_meaning(int status)
{
    switch (status) {
    case UMFPACK_OK:
        return "ok";
    case UMFPACK_WARNING_singular_matrix:
        return "singular matrix";
    case UMFPACK_WARNING_determinant_underflow:
        return "determinant underflow";
    case UMFPACK_WARNING_determinant_overflow:
        return "determinant overflow";
    case UMFPACK_ERROR_out_of_memory:
        return "out of memory";
    case UMFPACK_ERROR_invalid_Numeric_object:
        return "invalid Numeric object";
    case UMFPACK_ERROR_invalid_Symbolic_object:
        return "invalid Symbolic object";
    case UMFPACK_ERROR_argument_missing:
        return "argument missing";
    case UMFPACK_ERROR_n_nonpositive:
        return "n nonpositive";
    case UMFPACK_ERROR_invalid_matrix:
        return "invalid matrix";
    case UMFPACK_ERROR_different_pattern:
        return "different pattern";
    case UMFPACK_ERROR_invalid_system:
        return "invalid system";
    case UMFPACK_ERROR_invalid_permutation:
        return "invalid permutation";
    case UMFPACK_ERROR_internal_error:
        return "internal error";
    case UMFPACK_ERROR_file_IO:
        return "file I/O error";
    case UMFPACK_ERROR_ordering_failed:
        return "ordering failed";
    default:
        return "unknown status";
    }
}

/* Sorts the entries of one row by column (rows are one-rings: short) and
 * merges duplicates; returns the new length. */
static long sort_row(long *j, double *x, long len)
{
    for (long a = 1; a < len; a++) {
        long kj = j[a];
        double kx = x[a];
        long b = a - 1;
        while (b >= 0 && j[b] > kj) {
            j[b + 1] = j[b];
            x[b + 1] = x[b];
            b--;
        }
        j[b + 1] = kj;
        x[b + 1] = kx;
    }
    long out = 0;
    for (long a = 0; a < len; a++) {
        if (out > 0 && j[out - 1] == j[a]) {
            x[out - 1] += x[a];
        } else {
            j[out] = j[a];
            x[out] = x[a];
            out++;
        }
    }
    return out;
}

static enum ap_status assemble(const struct ap_topology *t, const double *alpha, const double *uv,
                               struct system *s, struct ap_error *err)
{
    long n = t->n_interior;
    long cap = n;
    for (long r = 0; r < n; r++) {
        int v = t->interior_vertex[r];
        cap += t->ring_start[v + 1] - t->ring_start[v];
    }
    s->n = n;
    s->Ap = malloc((size_t)(n + 1) * sizeof *s->Ap);
    s->Aj = malloc((size_t)cap * sizeof *s->Aj);
    s->Ax = malloc((size_t)cap * sizeof *s->Ax);
    s->b = malloc((size_t)(2 * n) * sizeof *s->b);
    if (!s->Ap || !s->Aj || !s->Ax || !s->b)
        return ap_error_set(err, AP_ENOMEM, -1, "no memory for the %ld x %ld system", n, n);

    long nz = 0;
    for (long r = 0; r < n; r++) {
        int v = t->interior_vertex[r];
        long start = nz;
        double bu = 0.0, bv = 0.0;
        s->Aj[nz] = r;
        s->Ax[nz] = 1.0;
        nz++;
        for (int k = t->ring_start[v]; k < t->ring_start[v + 1]; k++) {
            int w = t->ring_vert[k];
            double a = alpha[k];
            if (!isfinite(a))
                return ap_error_set(err, AP_ESOLVE, v,
                                    "weight of neighbour %d at interior vertex %d is not finite", w,
                                    v);
            int c = t->interior_index[w];
            if (c >= 0) {
                s->Aj[nz] = c;
                s->Ax[nz] = -a;
                nz++;
            } else {
                bu += a * uv[2 * w];
                bv += a * uv[2 * w + 1];
            }
        }
        nz = start + sort_row(s->Aj + start, s->Ax + start, nz - start);
        s->Ap[r] = start;
        s->b[r] = bu;
        s->b[n + r] = bv;
    }
    s->Ap[n] = nz;
    return AP_OK;
}

/* ||A x - b||_2 / ||b||_2 for one coordinate (||r||_2 when b = 0). */
static double relative_residual(const struct system *s, const double *x, const double *b)
{
    double rr = 0.0, bb = 0.0;
    for (long r = 0; r < s->n; r++) {
        double ax = 0.0;
        for (long k = s->Ap[r]; k < s->Ap[r + 1]; k++)
            ax += s->Ax[k] * x[s->Aj[k]];
        double d = ax - b[r];
        rr += d * d;
        bb += b[r] * b[r];
    }
    return bb > 0.0 ? sqrt(rr / bb) : sqrt(rr);
}

static enum ap_status umfpack_failure(struct ap_error *err, const char *stage, int status)
{
    enum ap_status st = status == UMFPACK_ERROR_out_of_memory ? AP_ENOMEM : AP_ESOLVE;
    return ap_error_set(err, st, -1, "UMFPACK %s failed: status %d (%s)", stage, status,
                        umfpack_meaning(status));
}

/* Factorizes A once with UMFPACK and solves for both coordinates. The CSR
 * arrays of A are the CSC arrays of A^T: factorize A^T and solve with
 * UMFPACK_At, which saves a transposition. */
static enum ap_status solve_umfpack(const struct system *s, double *x, double *rcond,
                                    struct ap_error *err)
{
    void *symbolic = NULL, *numeric = NULL;
    double control[UMFPACK_CONTROL], info[UMFPACK_INFO];
    enum ap_status st = AP_OK;
    int status;

    umfpack_dl_defaults(control);
    control[UMFPACK_STRATEGY] = UMFPACK_STRATEGY_SYMMETRIC;
    control[UMFPACK_ORDERING] = UMFPACK_ORDERING_AMD;
    /* One refinement step keeps the residual at ~5e-15 and costs half of
     * the default two (1.0 s vs 1.5 s of solves at 1M unknowns). */
    control[UMFPACK_IRSTEP] = 1;

    status = umfpack_dl_symbolic(s->n, s->n, s->Ap, s->Aj, s->Ax, &symbolic, control, info);
    if (status != UMFPACK_OK) {
        st = umfpack_failure(err, "symbolic analysis", status);
        goto free_factors;
    }
    status = umfpack_dl_numeric(s->Ap, s->Aj, s->Ax, symbolic, &numeric, control, info);
    if (status != UMFPACK_OK) {
        st = umfpack_failure(err, "numeric factorization", status);
        goto free_factors;
    }
    *rcond = info[UMFPACK_RCOND];
    for (int c = 0; c < 2; c++) {
        status = umfpack_dl_solve(UMFPACK_At, s->Ap, s->Aj, s->Ax, x + c * s->n, s->b + c * s->n,
                                  numeric, control, info);
        if (status != UMFPACK_OK) {
            st = umfpack_failure(err, "solve", status);
            goto free_factors;
        }
    }

free_factors:
    umfpack_dl_free_numeric(&numeric);
    umfpack_dl_free_symbolic(&symbolic);
    return st;
}

static const char *klu_meaning(int status)
{
    switch (status) {
    case KLU_SINGULAR:
        return "singular matrix";
    case KLU_OUT_OF_MEMORY:
        return "out of memory";
    case KLU_INVALID:
        return "invalid matrix";
    case KLU_TOO_LARGE:
        return "integer overflow";
    default:
        return "unknown status";
    }
}

/* The same with KLU, for small systems (KLU_MAX_UNKNOWNS): factor of A^T,
 * transposed solve, both right-hand sides at once. */
static enum ap_status solve_klu(const struct system *s, double *x, double *rcond,
                                struct ap_error *err)
{
    klu_l_common common;
    klu_l_symbolic *symbolic = NULL;
    klu_l_numeric *numeric = NULL;
    enum ap_status st = AP_OK;

    klu_l_defaults(&common);
    common.btf = 0;      /* one irreducible block: BTF is wasted work */
    common.ordering = 0; /* AMD; COLAMD fills 1.4-1.7x more here */
    symbolic = klu_l_analyze(s->n, s->Ap, s->Aj, &common);
    if (symbolic)
        numeric = klu_l_factor(s->Ap, s->Aj, s->Ax, symbolic, &common);
    if (!symbolic || !numeric || common.status != KLU_OK) {
        st = common.status == KLU_OUT_OF_MEMORY ? AP_ENOMEM : AP_ESOLVE;
        ap_error_set(err, st, -1, "KLU %s failed: status %ld (%s)",
                     symbolic ? "factorization" : "analysis", (long)common.status,
                     klu_meaning(common.status));
        goto free_factors;
    }
    memcpy(x, s->b, 2 * (size_t)s->n * sizeof *x);
    if (!klu_l_tsolve(symbolic, numeric, s->n, 2, x, &common)) {
        st = ap_error_set(err, AP_ESOLVE, -1, "KLU solve failed: status %ld (%s)",
                          (long)common.status, klu_meaning(common.status));
        goto free_factors;
    }
    *rcond = klu_l_rcond(symbolic, numeric, &common) ? common.rcond : NAN;

free_factors:
    klu_l_free_numeric(&numeric, &common);
    klu_l_free_symbolic(&symbolic, &common);
    return st;
}

enum ap_status ap_solve_interior(const struct ap_topology *t, const double *alpha, double *uv,
                                 double *residual, struct ap_error *err)
{
    struct system s = {0};
    double *x = NULL, rcond = NAN;
    enum ap_status st;

    *residual = 0.0;
    if (t->n_interior == 0)
        return AP_OK;
    st = assemble(t, alpha, uv, &s, err);
    if (st != AP_OK)
        goto out_free;
    x = malloc((size_t)(2 * s.n) * sizeof *x);
    if (!x) {
        st = ap_error_set(err, AP_ENOMEM, -1, "no memory for the solution");
        goto out_free;
    }

    if (s.n < KLU_MAX_UNKNOWNS)
        st = solve_klu(&s, x, &rcond, err);
    else
        st = solve_umfpack(&s, x, &rcond, err);
    if (st != AP_OK)
        goto out_free;
    for (long r = 0; r < 2 * s.n; r++) {
        if (!isfinite(x[r])) {
            int v = t->interior_vertex[r % s.n];
            st = ap_error_set(err, AP_ESOLVE, v,
                              "the solver returned a non-finite %s at interior vertex %d",
                              r < s.n ? "u" : "v", v);
            goto out_free;
        }
    }
    /* The residual is of A (not A^T): our CSR rows are A's rows. */
    double ru = relative_residual(&s, x, s.b);
    double rv = relative_residual(&s, x + s.n, s.b + s.n);
    if (!(fmax(ru, rv) <= MAX_RESIDUAL)) {
        st = ap_error_set(err, AP_ESOLVE, -1,
                          "the solution is inaccurate: relative residual %.3g (u) / %.3g (v), "
                          "estimated reciprocal condition number %.3g",
                          ru, rv, rcond);
        goto out_free;
    }
    *residual = fmax(ru, rv);
    for (long r = 0; r < s.n; r++) {
        int v = t->interior_vertex[r];
        uv[2 * v] = x[r];
        uv[2 * v + 1] = x[s.n + r];
    }
    st = AP_OK;

out_free:
    free(x);
    system_free(&s);
    return st;
}

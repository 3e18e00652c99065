/*
 * solve.c -- the global sparse solve for the interior UVs [G §2], [N].
 *
 * For interior vertex i with ring weights α_ij (aligned with t->ring_vert):
 *     u_i - Σ_{j interior} α_ij u_j = Σ_{j boundary} α_ij u_j      (and v)
 * A is n_interior x n_interior, row r = t->interior_index[i], with a unit
 * diagonal and -α_ij off it; its pattern is the one-ring adjacency, hence
 * structurally symmetric, and fixed by the topology: it is built once per
 * solver (slot[] maps each ring entry to its place in A), the values and
 * b_u, b_v are refilled per run.
 *
 * A         the system matrix above (CSR of A = CSC of A^T)
 * b_u, b_v  right-hand sides (boundary UVs weighted by α)
 * residual  max over u, v of ||A x - b||_2 / ||b||_2 (||r||_2 when ||b|| = 0)
 *
 * Methods (choice and figures: docs/PERF.md): KLU for small systems, an
 * AMG-preconditioned BiCGStab (amg.c, bicgstab.c) for large ones, UMFPACK
 * when forced or when the iteration does not converge. The direct methods
 * factorize A^T and solve transposed, which saves a transposition; their
 * symbolic analysis is kept across runs.
 *
 * Failures are AP_ESOLVE with the solver's status number and meaning (a zero
 * pivot is "singular matrix"), a non-finite weight or solution naming the
 * vertex, or a residual above MAX_RESIDUAL; running out of memory is
 * AP_ENOMEM. uv is written only on success.
 */
#include "core/solve.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <klu.h>
#include <umfpack.h>

#include "core/amg.h"
#include "core/bicgstab.h"
#include "core/csr.h"

/* A relative residual above this is not a solution: a well-posed system of
 * convex weights gives ~1e-15, so only a numerically singular A gets here. */
#define MAX_RESIDUAL 1e-6

/* The iterative stopping rule: ||r|| / ||b|| <= min(AMG_RTOL_MAX,
 * AMG_RTOL_SCALE / sqrt(n)). The error of the UVs grew as ~0.3 sqrt(n) times
 * the relative residual on the bench disks (docs/PERF.md), so this keeps it
 * near 1e-9, ten times inside the 1e-8 agreement with a direct solve that
 * test_solve.c checks. */
#define AMG_RTOL_SCALE 3e-9
#define AMG_RTOL_MAX   1e-10
#define AMG_MAXIT      200

/* Below this many unknowns KLU is faster than UMFPACK (docs/PERF.md). */
#define KLU_MAX_UNKNOWNS 15000
/* From this many unknowns on, AMG + BiCGStab beats the direct solvers. */
#define AMG_MIN_UNKNOWNS 15000

#define STR_(x) #x
#define STR(x)  STR_(x)
#define UMFPACK_VERSION_TEXT                                                                       \
    "UMFPACK " STR(UMFPACK_MAIN_VERSION) "." STR(UMFPACK_SUB_VERSION) "." STR(                     \
        UMFPACK_SUBSUB_VERSION)
#define UMFPACK_NAME          UMFPACK_VERSION_TEXT " (AMD ordering)"
#define UMFPACK_FALLBACK_NAME UMFPACK_VERSION_TEXT " (AMD ordering; AMG did not converge)"
#define KLU_NAME                                                                                   \
    "KLU " STR(KLU_MAIN_VERSION) "." STR(KLU_SUB_VERSION) "." STR(                                 \
        KLU_SUBSUB_VERSION) " (AMD ordering)"
#define AMG_NAME "BiCGStab + classical AMG V(1,1) (Ruge-Stueben, standard interpolation)"

struct ap_solver {
    const struct ap_topology *t;
    enum ap_solver_choice method;
    struct ap_csr A;
    int *slot;                /* ring entry -> index in A.x, -1 for a boundary neighbour */
    double *b;                /* 2n: b_u then b_v */
    double *x;                /* 2n: the last solution */
    bool have_x;              /* x is the last successful run's solution */
    struct ap_amg *amg;       /* the last run's hierarchy (level 0 is A itself) */
    int amg_fresh_iterations; /* what it took when it was built */
    double rtol;              /* > 0: the iterative stopping rule instead of the default */
    void *umf_symbolic;
    klu_symbolic *klu_sym;
    klu_common klu;
};

static enum ap_solver_choice auto_method(int n)
{
    if (n < KLU_MAX_UNKNOWNS && n < AMG_MIN_UNKNOWNS)
        return AP_SOLVER_KLU;
    return n >= AMG_MIN_UNKNOWNS ? AP_SOLVER_AMG : AP_SOLVER_UMFPACK;
}

const char *ap_solver_name(int n_interior)
{
    switch (auto_method(n_interior)) {
    case AP_SOLVER_KLU:
        return KLU_NAME;
    case AP_SOLVER_AMG:
        return AMG_NAME;
    default:
        return UMFPACK_NAME;
    }
}

/* ---------------------------------------------------------------- pattern */

/* Row r's columns: r and its interior neighbours, sorted, without repeats. */
static int row_pattern(const struct ap_topology *t, int r, int *cols)
{
    int v = t->interior_vertex[r], m = 0;
    cols[m++] = r;
    for (int k = t->ring_start[v]; k < t->ring_start[v + 1]; k++) {
        int c = t->interior_index[t->ring_vert[k]];
        if (c < 0)
            continue;
        int a = m;
        while (a > 0 && cols[a - 1] > c) {
            cols[a] = cols[a - 1];
            a--;
        }
        if (a > 0 && cols[a - 1] == c) { /* a repeated neighbour: undo the shift */
            memmove(cols + a, cols + a + 1, (size_t)(m - a) * sizeof *cols);
            continue;
        }
        cols[a] = c;
        m++;
    }
    return m;
}

static enum ap_status build_pattern(struct ap_solver *s, struct ap_error *err)
{
    const struct ap_topology *t = s->t;
    int n = t->n_interior;
    long cap = n;
    for (int r = 0; r < n; r++) {
        int v = t->interior_vertex[r];
        cap += t->ring_start[v + 1] - t->ring_start[v];
    }
    if (cap > 0x7fffffffL)
        return ap_error_set(err, AP_ELIMIT, -1, "the system has more than 2^31 entries");
    s->A.rows = s->A.cols = n;
    s->A.p = malloc(((size_t)n + 1) * sizeof *s->A.p);
    s->A.j = malloc((size_t)cap * sizeof *s->A.j);
    s->A.x = malloc((size_t)cap * sizeof *s->A.x);
    s->slot = malloc(((size_t)t->ring_start[t->nv] + 1) * sizeof *s->slot);
    s->b = malloc(2 * (size_t)n * sizeof *s->b);
    s->x = malloc(2 * (size_t)n * sizeof *s->x);
    if (!s->A.p || !s->A.j || !s->A.x || !s->slot || !s->b || !s->x)
        return ap_error_set(err, AP_ENOMEM, -1, "no memory for the %d x %d system", n, n);
    int nz = 0;
    for (int r = 0; r < n; r++) {
        int v = t->interior_vertex[r];
        s->A.p[r] = nz;
        int m = row_pattern(t, r, s->A.j + nz);
        for (int k = t->ring_start[v]; k < t->ring_start[v + 1]; k++) {
            int c = t->interior_index[t->ring_vert[k]], q = nz;
            if (c < 0) {
                s->slot[k] = -1;
                continue;
            }
            while (s->A.j[q] != c)
                q++;
            s->slot[k] = q;
        }
        nz += m;
    }
    s->A.p[n] = nz;
    return AP_OK;
}

/* A's values and b from alpha and the boundary UVs. */
static enum ap_status fill_values(struct ap_solver *s, const double *alpha, const double *uv,
                                  struct ap_error *err)
{
    const struct ap_topology *t = s->t;
    int n = t->n_interior;
    for (int r = 0; r < n; r++) {
        int v = t->interior_vertex[r];
        double bu = 0.0, bv = 0.0;
        for (int k = s->A.p[r]; k < s->A.p[r + 1]; k++)
            s->A.x[k] = s->A.j[k] == r ? 1.0 : 0.0;
        for (int k = t->ring_start[v]; k < t->ring_start[v + 1]; k++) {
            int w = t->ring_vert[k];
            double a = alpha[k];
            if (!isfinite(a))
                return ap_error_set(err, AP_ESOLVE, v,
                                    "weight of neighbour %d at interior vertex %d is not finite", w,
                                    v);
            if (s->slot[k] >= 0) {
                s->A.x[s->slot[k]] -= a;
            } else {
                bu += a * uv[2 * w];
                bv += a * uv[2 * w + 1];
            }
        }
        s->b[r] = bu;
        s->b[n + r] = bv;
    }
    return AP_OK;
}

enum ap_status ap_solver_create(const struct ap_topology *t, enum ap_solver_choice choice,
                                struct ap_solver **out, struct ap_error *err)
{
    struct ap_solver *s = calloc(1, sizeof *s);
    enum ap_status st;

    *out = NULL;
    if (!s)
        return ap_error_set(err, AP_ENOMEM, -1, "no memory for the solver");
    s->t = t;
    s->method = choice == AP_SOLVER_AUTO ? auto_method(t->n_interior) : choice;
    klu_defaults(&s->klu);
    s->klu.btf = 0;      /* one irreducible block: BTF is wasted work */
    s->klu.ordering = 0; /* AMD; COLAMD fills 1.4-1.7x more here */
    st = build_pattern(s, err);
    if (st != AP_OK) {
        ap_solver_free(s);
        return st;
    }
    *out = s;
    return AP_OK;
}

void ap_solver_set_tolerance(struct ap_solver *s, double rtol)
{
    if (rtol != s->rtol) /* iteration counts at another tolerance do not compare */
        s->amg_fresh_iterations = -1;
    s->rtol = rtol;
}

void ap_solver_free(struct ap_solver *s)
{
    if (!s)
        return;
    if (s->umf_symbolic)
        umfpack_di_free_symbolic(&s->umf_symbolic);
    if (s->klu_sym)
        klu_free_symbolic(&s->klu_sym, &s->klu);
    ap_amg_free(s->amg);
    ap_csr_free(&s->A);
    free(s->slot);
    free(s->b);
    free(s->x);
    free(s);
}

/* ---------------------------------------------------------------- direct */

static const char *umfpack_meaning(int status)
{
    switch (status) {
    case UMFPACK_WARNING_singular_matrix:
        return "singular matrix";
    case UMFPACK_WARNING_determinant_underflow:
        return "determinant underflow";
    case UMFPACK_WARNING_determinant_overflow:
        return "determinant overflow";
    case UMFPACK_ERROR_out_of_memory:
        return "out of memory";
    case UMFPACK_ERROR_invalid_matrix:
        return "invalid matrix";
    case UMFPACK_ERROR_different_pattern:
        return "different pattern";
    case UMFPACK_ERROR_ordering_failed:
        return "ordering failed";
    case UMFPACK_ERROR_internal_error:
        return "internal error";
    default:
        return "unexpected status";
    }
}

static enum ap_status umfpack_failure(struct ap_error *err, const char *stage, int status)
{
    enum ap_status st = status == UMFPACK_ERROR_out_of_memory ? AP_ENOMEM : AP_ESOLVE;
    return ap_error_set(err, st, -1, "UMFPACK %s failed: status %d (%s)", stage, status,
                        umfpack_meaning(status));
}

/* Factorizes A^T (our CSR read as CSC) and solves with UMFPACK_At for both
 * coordinates; the symbolic analysis is kept for the next run. */
static enum ap_status solve_umfpack(struct ap_solver *s, double *rcond, struct ap_error *err)
{
    void *numeric = NULL;
    double control[UMFPACK_CONTROL], info[UMFPACK_INFO];
    enum ap_status st = AP_OK;
    int n = s->A.rows, status;

    umfpack_di_defaults(control);
    control[UMFPACK_STRATEGY] = UMFPACK_STRATEGY_SYMMETRIC;
    control[UMFPACK_ORDERING] = UMFPACK_ORDERING_AMD;
    control[UMFPACK_IRSTEP] = 1; /* half the default's cost, residual still ~5e-15 */
    if (!s->umf_symbolic) {
        status = umfpack_di_symbolic(n, n, s->A.p, s->A.j, s->A.x, &s->umf_symbolic, control, info);
        if (status != UMFPACK_OK) {
            s->umf_symbolic = NULL;
            return umfpack_failure(err, "symbolic analysis", status);
        }
    }
    status = umfpack_di_numeric(s->A.p, s->A.j, s->A.x, s->umf_symbolic, &numeric, control, info);
    if (status != UMFPACK_OK) {
        st = umfpack_failure(err, "numeric factorization", status);
        goto free_numeric;
    }
    *rcond = info[UMFPACK_RCOND];
    for (int c = 0; c < 2; c++) {
        status = umfpack_di_solve(UMFPACK_At, s->A.p, s->A.j, s->A.x, s->x + (size_t)c * n,
                                  s->b + (size_t)c * n, numeric, control, info);
        if (status != UMFPACK_OK) {
            st = umfpack_failure(err, "solve", status);
            goto free_numeric;
        }
    }
free_numeric:
    umfpack_di_free_numeric(&numeric);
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
        return "unexpected status";
    }
}

/* The same with KLU, for small systems: both right-hand sides at once. */
static enum ap_status solve_klu(struct ap_solver *s, double *rcond, struct ap_error *err)
{
    klu_numeric *numeric = NULL;
    enum ap_status st = AP_OK;
    int n = s->A.rows;

    if (!s->klu_sym)
        s->klu_sym = klu_analyze(n, s->A.p, s->A.j, &s->klu);
    if (s->klu_sym)
        numeric = klu_factor(s->A.p, s->A.j, s->A.x, s->klu_sym, &s->klu);
    if (!s->klu_sym || !numeric || s->klu.status != KLU_OK) {
        st = s->klu.status == KLU_OUT_OF_MEMORY ? AP_ENOMEM : AP_ESOLVE;
        ap_error_set(err, st, -1, "KLU %s failed: status %d (%s)",
                     s->klu_sym ? "factorization" : "analysis", s->klu.status,
                     klu_meaning(s->klu.status));
        goto free_numeric;
    }
    memcpy(s->x, s->b, 2 * (size_t)n * sizeof *s->x);
    if (!klu_tsolve(s->klu_sym, numeric, n, 2, s->x, &s->klu)) {
        st = ap_error_set(err, AP_ESOLVE, -1, "KLU solve failed: status %d (%s)", s->klu.status,
                          klu_meaning(s->klu.status));
        goto free_numeric;
    }
    *rcond = klu_rcond(s->klu_sym, numeric, &s->klu) ? s->klu.rcond : NAN;
free_numeric:
    if (numeric)
        klu_free_numeric(&numeric, &s->klu);
    return st;
}

/* ---------------------------------------------------------------- AMG */

struct amg_task {
    const struct ap_solver *s;
    const struct ap_amg *h;
    bool warm;
    enum ap_status st[2];
    struct ap_krylov_result kr[2];
};

static void precondition(void *ctx, const double *in, double *out)
{
    void **c = ctx;
    ap_amg_vcycle(c[0], c[1], in, out);
}

/* One coordinate (i = 0: u, 1: v): BiCGStab from zero or the last solution. */
static void amg_coordinate(void *arg, int i)
{
    struct amg_task *task = arg;
    const struct ap_solver *s = task->s;
    size_t n = (size_t)s->A.rows;
    double *x = s->x + i * n;
    struct ap_amg_work *w = ap_amg_work_new(task->h);

    task->st[i] = AP_ENOMEM;
    if (!w)
        return;
    if (!task->warm)
        memset(x, 0, n * sizeof *x);
    void *ctx[2] = {(void *)task->h, w};
    double rtol = s->rtol > 0 ? s->rtol : fmin(AMG_RTOL_MAX, AMG_RTOL_SCALE / sqrt((double)n));
    task->st[i] =
        ap_bicgstab(&s->A, s->b + i * n, x, precondition, ctx, rtol, AMG_MAXIT, &task->kr[i]);
    ap_amg_work_free(w);
}

/* Both coordinates on hierarchy h, side by side on ex. */
static enum ap_status run_coordinates(struct ap_solver *s, const struct ap_amg *h, bool warm,
                                      const struct ap_exec *ex, int *iterations, bool *converged,
                                      struct ap_error *err)
{
    struct amg_task task = {s, h, warm, {AP_OK, AP_OK}, {{0}, {0}}};
    ap_exec_for(ex, 2, amg_coordinate, &task);
    if (task.st[0] != AP_OK || task.st[1] != AP_OK)
        return ap_error_set(err, AP_ENOMEM, -1, "no memory for the iterative solve");
    *iterations = task.kr[0].iterations > task.kr[1].iterations ? task.kr[0].iterations
                                                                : task.kr[1].iterations;
    *converged = task.kr[0].converged && task.kr[1].converged;
    return AP_OK;
}

/* A warm run (the next β of a sweep) first tries the previous run's
 * hierarchy: the pattern is the same and the coarse levels of a nearby β
 * still precondition well, so the setup is saved. The hierarchy is rebuilt
 * when that fails to converge, and dropped for the next run when it needed
 * more than REUSE_EXTRA iterations beyond what it took when fresh: a setup
 * costs about as much as eight iterations (at 100k vertices about 150 ms
 * against 17; docs/auto.md), whatever the tolerance. */
#define REUSE_EXTRA 8

static enum ap_status solve_amg(struct ap_solver *s, bool warm, const struct ap_exec *ex,
                                int *iterations, bool *converged, struct ap_error *err)
{
    enum ap_status st;
    if (warm && s->amg) {
        ap_amg_refresh_finest(s->amg);
        st = run_coordinates(s, s->amg, true, ex, iterations, converged, err);
        if (st == AP_OK && s->amg_fresh_iterations < 0)
            s->amg_fresh_iterations = *iterations; /* the baseline at a new tolerance */
        if (st != AP_OK || *converged) {
            if (st == AP_OK && *iterations > s->amg_fresh_iterations + REUSE_EXTRA) {
                ap_amg_free(s->amg);
                s->amg = NULL;
            }
            return st;
        }
    }
    ap_amg_free(s->amg);
    s->amg = NULL;
    st = ap_amg_setup(&s->A, ex, &s->amg, err);
    if (st != AP_OK)
        return st;
    st = run_coordinates(s, s->amg, warm, ex, iterations, converged, err);
    s->amg_fresh_iterations = *iterations;
    return st;
}

/* ---------------------------------------------------------------- run */

/* ||A x - b||_2 / ||b||_2 for one coordinate (||r||_2 when b = 0). */
static double relative_residual(const struct ap_csr *A, const double *x, const double *b)
{
    double rr = 0.0, bb = 0.0;
    for (int r = 0; r < A->rows; r++) {
        double ax = 0.0;
        for (int k = A->p[r]; k < A->p[r + 1]; k++)
            ax += A->x[k] * x[A->j[k]];
        double d = ax - b[r];
        rr += d * d;
        bb += b[r] * b[r];
    }
    return bb > 0.0 ? sqrt(rr / bb) : sqrt(rr);
}

static enum ap_status run_method(struct ap_solver *s, bool warm, const struct ap_exec *ex,
                                 struct ap_solve_report *rep, double *rcond, struct ap_error *err)
{
    bool converged = true;
    enum ap_status st;

    rep->iterations = 0;
    switch (s->method) {
    case AP_SOLVER_KLU:
        rep->name = KLU_NAME;
        return solve_klu(s, rcond, err);
    case AP_SOLVER_AMG:
        rep->name = AMG_NAME;
        st = solve_amg(s, warm, ex, &rep->iterations, &converged, err);
        if (st != AP_ESOLVE && (st != AP_OK || converged))
            return st;
        if (err) { /* not an M-matrix, or too slow: go direct */
            err->status = AP_OK;
            err->element = -1;
            err->detail[0] = '\0';
        }
        rep->name = UMFPACK_FALLBACK_NAME;
        return solve_umfpack(s, rcond, err);
    default:
        rep->name = UMFPACK_NAME;
        return solve_umfpack(s, rcond, err);
    }
}

enum ap_status ap_solver_run(struct ap_solver *s, const double *alpha, double *uv, bool warm,
                             const struct ap_exec *ex, struct ap_solve_report *rep,
                             struct ap_error *err)
{
    const struct ap_topology *t = s->t;
    int n = t->n_interior;
    double rcond = NAN;
    bool had_x = s->have_x;
    enum ap_status st;

    rep->name = ap_solver_name(n);
    rep->residual = 0.0;
    rep->iterations = 0;
    if (n == 0)
        return AP_OK;
    st = fill_values(s, alpha, uv, err);
    if (st != AP_OK)
        return st;
    s->have_x = false;
    st = run_method(s, warm && had_x, ex, rep, &rcond, err);
    if (st != AP_OK)
        return st;
    for (long r = 0; r < 2L * n; r++) {
        if (!isfinite(s->x[r])) {
            int v = t->interior_vertex[r % n];
            return ap_error_set(err, AP_ESOLVE, v,
                                "the solver returned a non-finite %s at interior vertex %d",
                                r < n ? "u" : "v", v);
        }
    }
    double ru = relative_residual(&s->A, s->x, s->b);
    double rv = relative_residual(&s->A, s->x + n, s->b + n);
    /* A coarse run asked for less; the check still catches a diverged solve. */
    double max_residual = fmax(MAX_RESIDUAL, 100.0 * s->rtol);
    if (!(fmax(ru, rv) <= max_residual))
        return ap_error_set(err, AP_ESOLVE, -1,
                            "the solution is inaccurate: relative residual %.3g (u) / %.3g (v), "
                            "estimated reciprocal condition number %.3g",
                            ru, rv, rcond);
    rep->residual = fmax(ru, rv);
    for (int r = 0; r < n; r++) {
        int v = t->interior_vertex[r];
        uv[2 * v] = s->x[r];
        uv[2 * v + 1] = s->x[n + r];
    }
    s->have_x = true;
    return AP_OK;
}

enum ap_status ap_solve_interior(const struct ap_topology *t, const double *alpha, double *uv,
                                 double *residual, struct ap_error *err)
{
    struct ap_solver *s = NULL;
    struct ap_solve_report rep;
    enum ap_status st = ap_solver_create(t, AP_SOLVER_AUTO, &s, err);

    *residual = 0.0;
    if (st != AP_OK)
        return st;
    st = ap_solver_run(s, alpha, uv, false, NULL, &rep, err);
    if (st == AP_OK)
        *residual = rep.residual;
    ap_solver_free(s);
    return st;
}

/*
 * amg.c -- classical algebraic multigrid for the interior system A = I - W.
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
 * C, F      coarse and fine points; P_i = C ∩ S_i, the interpolatory set
 * P, R      prolongation (fine x coarse) and restriction P^T
 * θ         STRONG_THRESHOLD
 *
 * Parameters (STRONG_THRESHOLD, MAX_INTERP, COARSEST) are the common
 * defaults for 2D problems; docs/PERF.md has the measurements, and why
 * direct interpolation (V-cycle factor 0.7 here) and dropping small coarse
 * entries (divergence) were left.
 */
#include "core/amg.h"

#include "core/exec.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define STRONG_THRESHOLD 0.25
#define MAX_INTERP       4   /* interpolation entries kept per fine row */
#define COARSEST         400 /* dense LU at or below this many unknowns */
#define MAX_LEVELS       30
#define MAX_CHUNKS       16
#define STALLED          0.9 /* coarse/fine ratio above which coarsening stops */
#define COARSE_SWEEPS    20  /* Gauss-Seidel sweeps on a large stalled coarsest level */

enum { UNDECIDED = 0, COARSE = 1, FINE = 2 };

struct level {
    struct ap_csr A; /* level 0 borrows the caller's arrays */
    struct ap_csr P; /* to level + 1 (unused on the coarsest) */
    struct ap_csr R;
    double *inv_diag;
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

/* ---------------------------------------------------------------- coarsening */

/* strong[k] for every entry of A: does row i depend strongly on column j? */
static void strength(const struct ap_csr *A, unsigned char *strong)
{
    for (int i = 0; i < A->rows; i++) {
        double big = 0.0;
        for (int k = A->p[i]; k < A->p[i + 1]; k++)
            if (A->j[k] != i)
                big = fmax(big, -A->x[k]);
        for (int k = A->p[i]; k < A->p[i + 1]; k++)
            strong[k] = A->j[k] != i && big > 0.0 && -A->x[k] >= STRONG_THRESHOLD * big;
    }
}

/* S^T as CSR: tp[i] .. tp[i+1]-1 in tj list the rows that depend on i. */
static int strength_transpose(const struct ap_csr *A, const unsigned char *strong, int *tp,
                              int **tj_out)
{
    int n = A->rows;
    memset(tp, 0, ((size_t)n + 1) * sizeof *tp);
    for (int k = 0; k < A->p[n]; k++)
        if (strong[k])
            tp[A->j[k] + 1]++;
    for (int i = 0; i < n; i++)
        tp[i + 1] += tp[i];
    int *tj = malloc(((size_t)tp[n] + 1) * sizeof *tj);
    int *fill = malloc(((size_t)n + 1) * sizeof *fill);
    if (!tj || !fill) {
        free(tj);
        free(fill);
        return -1;
    }
    memcpy(fill, tp, (size_t)n * sizeof *fill);
    for (int i = 0; i < n; i++)
        for (int k = A->p[i]; k < A->p[i + 1]; k++)
            if (strong[k])
                tj[fill[A->j[k]]++] = i;
    free(fill);
    *tj_out = tj;
    return 0;
}

/* Buckets of undecided points by measure: doubly linked lists. */
struct buckets {
    int *head, *next, *prev, *lam;
    int top;
};

static void bucket_insert(struct buckets *b, int i)
{
    int m = b->lam[i];
    b->prev[i] = -1;
    b->next[i] = b->head[m];
    if (b->head[m] >= 0)
        b->prev[b->head[m]] = i;
    b->head[m] = i;
    if (m > b->top)
        b->top = m;
}

static void bucket_remove(struct buckets *b, int i)
{
    if (b->prev[i] >= 0)
        b->next[b->prev[i]] = b->next[i];
    else
        b->head[b->lam[i]] = b->next[i];
    if (b->next[i] >= 0)
        b->prev[b->next[i]] = b->prev[i];
}

/* [RS87] first pass: take the undecided point of largest λ as C, make the
 * points that depend on it F, and raise the measure of the points those F
 * points depend on (they become better C candidates). What remains at λ = 0
 * depends on no C point: it becomes C. Returns the number of C points. */
static int coarsen(const struct ap_csr *A, const unsigned char *strong, const int *tp,
                   const int *tj, struct buckets *b, unsigned char *cf)
{
    int n = A->rows, nc = 0;
    b->top = 0;
    for (int i = 0; i < n; i++) {
        bool depends = false;
        for (int k = A->p[i]; k < A->p[i + 1]; k++)
            depends = depends || strong[k];
        b->lam[i] = tp[i + 1] - tp[i];
        cf[i] = UNDECIDED;
        if (b->lam[i] == 0 && !depends)
            cf[i] = FINE; /* isolated: nothing to interpolate from, nothing needs it */
        else
            bucket_insert(b, i);
    }
    for (;;) {
        while (b->top > 0 && b->head[b->top] < 0)
            b->top--;
        if (b->top == 0)
            break;
        int c = b->head[b->top];
        bucket_remove(b, c);
        cf[c] = COARSE;
        nc++;
        for (int q = tp[c]; q < tp[c + 1]; q++) {
            int f = tj[q];
            if (cf[f] != UNDECIDED)
                continue;
            bucket_remove(b, f);
            cf[f] = FINE;
            for (int k = A->p[f]; k < A->p[f + 1]; k++) {
                int g = A->j[k];
                if (strong[k] && cf[g] == UNDECIDED) {
                    bucket_remove(b, g);
                    b->lam[g]++;
                    bucket_insert(b, g);
                }
            }
        }
    }
    for (int i = 0; i < n; i++)
        if (cf[i] == UNDECIDED) {
            cf[i] = COARSE;
            nc++;
        }
    return nc;
}

/* ---------------------------------------------------------------- interpolation */

/* Keeps the MAX_INTERP largest |w| of one row (cols c, weights w, count m)
 * and rescales them to the row's old sum [S01 §4.2.2]; returns the count. */
static int truncate_row(int *c, double *w, int m)
{
    if (m <= MAX_INTERP)
        return m;
    double before = 0.0, after = 0.0;
    for (int a = 0; a < m; a++)
        before += w[a];
    for (int a = 0; a < MAX_INTERP; a++) { /* partial selection sort by |w| */
        int best = a;
        for (int q = a + 1; q < m; q++)
            if (fabs(w[q]) > fabs(w[best]))
                best = q;
        int tc = c[a];
        double tw = w[a];
        c[a] = c[best];
        w[a] = w[best];
        c[best] = tc;
        w[best] = tw;
    }
    for (int a = 0; a < MAX_INTERP; a++)
        after += w[a];
    if (after != 0.0)
        for (int a = 0; a < MAX_INTERP; a++)
            w[a] *= before / after;
    return MAX_INTERP;
}

/* Row i with its strong F neighbours eliminated [S01 §4.2.3]: a scratch
 * row over columns (pos: column -> place, -1 when absent). */
struct expanded {
    int *pos;
    int *col;
    double *val;
    unsigned char *interp; /* the column is in P_i */
    int m;
};

static void expanded_add(struct expanded *e, int col, double v, bool interp)
{
    int q = e->pos[col];
    if (q < 0) {
        q = e->pos[col] = e->m++;
        e->col[q] = col;
        e->val[q] = 0.0;
        e->interp[q] = 0;
    }
    e->val[q] += v;
    e->interp[q] |= interp;
}

/* Standard interpolation of F row i into c[], w[] [S01 §4.2.3]: each strong
 * F neighbour j is replaced by its own row, e_j ≈ -Σ_k a_jk e_k / a_jj, so
 * P_i = the strong C points of i and of those j; then the direct formula
 * [S01 eq. 4.7-4.8] on the new row: w_ik = -α â_ik / â_ii (â_ik < 0),
 * -β â_ik / â_ii (â_ik > 0), α, β the ratios of all negative (positive)
 * off-diagonal entries to those in P_i; positive entries with none in P_i
 * are lumped into the diagonal. */
static int interpolate_row(const struct ap_csr *A, const double *inv_diag,
                           const unsigned char *strong, const unsigned char *cf, const int *cidx,
                           int i, struct expanded *e, int *c, double *w)
{
    double diag = 0.0, neg = 0.0, pos = 0.0, neg_p = 0.0, pos_p = 0.0;
    int m = 0;
    e->m = 0;
    for (int k = A->p[i]; k < A->p[i + 1]; k++) {
        int j = A->j[k];
        double a = A->x[k];
        if (j == i) {
            diag += a;
        } else if (strong[k] && cf[j] == FINE) {
            double f = a * inv_diag[j];
            for (int q = A->p[j]; q < A->p[j + 1]; q++) {
                int kk = A->j[q];
                if (kk == j)
                    continue;
                if (kk == i)
                    diag -= f * A->x[q];
                else
                    expanded_add(e, kk, -f * A->x[q], strong[q] && cf[kk] == COARSE);
            }
        } else {
            expanded_add(e, j, a, strong[k] && cf[j] == COARSE);
        }
    }
    for (int q = 0; q < e->m; q++) {
        double a = e->val[q];
        if (a < 0.0)
            neg += a;
        else
            pos += a;
        if (e->interp[q]) {
            if (a < 0.0)
                neg_p += a;
            else
                pos_p += a;
        }
    }
    if (pos_p == 0.0)
        diag += pos;
    for (int q = 0; q < e->m; q++) {
        double a = e->val[q];
        e->pos[e->col[q]] = -1;
        if (!e->interp[q] || a == 0.0 || (a < 0.0 ? neg_p == 0.0 : pos_p == 0.0))
            continue;
        c[m] = cidx[e->col[q]];
        w[m] = -(a < 0.0 ? neg / neg_p : pos / pos_p) * a / diag;
        m++;
    }
    return truncate_row(c, w, m);
}

/* Interpolation in chunks of fine rows: each chunk has its own scratch row
 * and writes row i into the fixed slots i * MAX_INTERP.. of P (compacted
 * afterwards), so chunks share nothing. */
struct interp_job {
    const struct ap_csr *A;
    const double *inv_diag;
    const unsigned char *strong, *cf;
    const int *cidx;
    struct ap_csr *P;
    int *len; /* n: entries of row i */
    int chunks, maxrow;
    bool *failed;
};

static void interp_chunk(void *arg, int c)
{
    struct interp_job *job = arg;
    int n = job->A->rows, i0 = (int)((long long)n * c / job->chunks);
    int i1 = (int)((long long)n * (c + 1) / job->chunks);
    size_t cap = (size_t)job->maxrow * (size_t)job->maxrow + 1;
    struct expanded e = {malloc((size_t)n * sizeof(int)), malloc(cap * sizeof(int)),
                         malloc(cap * sizeof(double)), malloc(cap), 0};
    int *cols = malloc(cap * sizeof *cols);
    double *w = malloc(cap * sizeof *w);

    job->failed[c] = !e.pos || !e.col || !e.val || !e.interp || !cols || !w;
    if (!job->failed[c]) {
        for (int i = 0; i < n; i++)
            e.pos[i] = -1;
        for (int i = i0; i < i1; i++) {
            size_t at = (size_t)i * MAX_INTERP;
            if (job->cf[i] == COARSE) {
                job->P->j[at] = job->cidx[i];
                job->P->x[at] = 1.0;
                job->len[i] = 1;
                continue;
            }
            int m = interpolate_row(job->A, job->inv_diag, job->strong, job->cf, job->cidx, i, &e,
                                    cols, w);
            memcpy(job->P->j + at, cols, (size_t)m * sizeof *cols);
            memcpy(job->P->x + at, w, (size_t)m * sizeof *w);
            job->len[i] = m;
        }
    }
    free(e.pos);
    free(e.col);
    free(e.val);
    free(e.interp);
    free(cols);
    free(w);
}

static int build_prolongation(const struct ap_csr *A, const double *inv_diag,
                              const unsigned char *strong, const unsigned char *cf, int nc,
                              const struct ap_exec *ex, struct ap_csr *P)
{
    int n = A->rows, rc = -1;
    struct interp_job job = {A, inv_diag, strong, cf, NULL, P, NULL, 1, 0, NULL};
    int *cidx = malloc(((size_t)n + 1) * sizeof *cidx);

    job.chunks = n < 20000 ? 1 : ap_exec_workers(ex);
    job.len = malloc(((size_t)n + 1) * sizeof *job.len);
    job.failed = calloc((size_t)job.chunks, sizeof *job.failed);
    P->rows = n;
    P->cols = nc;
    P->p = malloc(((size_t)n + 1) * sizeof *P->p);
    P->j = malloc(((size_t)n * MAX_INTERP + 1) * sizeof *P->j);
    P->x = malloc(((size_t)n * MAX_INTERP + 1) * sizeof *P->x);
    if (!cidx || !job.len || !job.failed || !P->p || !P->j || !P->x)
        goto free_scratch;
    for (int i = 0, k = 0; i < n; i++) {
        cidx[i] = cf[i] == COARSE ? k++ : -1;
        if (A->p[i + 1] - A->p[i] > job.maxrow)
            job.maxrow = A->p[i + 1] - A->p[i];
    }
    job.cidx = cidx;
    ap_exec_for(ex, job.chunks, interp_chunk, &job);
    for (int c = 0; c < job.chunks; c++)
        if (job.failed[c])
            goto free_scratch;
    int nz = 0;
    for (int i = 0; i < n; i++) { /* compact the fixed slots, in place, forward */
        P->p[i] = nz;
        memmove(P->j + nz, P->j + (size_t)i * MAX_INTERP, (size_t)job.len[i] * sizeof *P->j);
        memmove(P->x + nz, P->x + (size_t)i * MAX_INTERP, (size_t)job.len[i] * sizeof *P->x);
        nz += job.len[i];
    }
    P->p[n] = nz;
    rc = 0;
free_scratch:
    free(cidx);
    free(job.len);
    free(job.failed);
    return rc;
}

/* ---------------------------------------------------------------- Galerkin */

static int transpose(const struct ap_csr *P, struct ap_csr *R)
{
    int n = P->rows, nc = P->cols, nz = P->p[n];
    R->rows = nc;
    R->cols = n;
    R->p = calloc((size_t)nc + 2, sizeof *R->p);
    R->j = malloc(((size_t)nz + 1) * sizeof *R->j);
    R->x = malloc(((size_t)nz + 1) * sizeof *R->x);
    if (!R->p || !R->j || !R->x)
        return -1;
    for (int k = 0; k < nz; k++)
        R->p[P->j[k] + 2]++;
    for (int I = 0; I < nc; I++)
        R->p[I + 2] += R->p[I + 1];
    for (int i = 0; i < n; i++)
        for (int k = P->p[i]; k < P->p[i + 1]; k++) {
            int q = R->p[P->j[k] + 1]++;
            R->j[q] = i;
            R->x[q] = P->x[k];
        }
    return 0; /* R->p[0..nc] now holds the row starts */
}

static void sort_row(int *j, double *x, int len)
{
    for (int a = 1; a < len; a++) {
        int kj = j[a];
        double kx = x[a];
        int b = a - 1;
        while (b >= 0 && j[b] > kj) {
            j[b + 1] = j[b];
            x[b + 1] = x[b];
            b--;
        }
        j[b + 1] = kj;
        x[b + 1] = kx;
    }
}

/* The rows [I0, I1) of Ac = R A P, computed by one task into its own
 * growing buffers; concatenated afterwards. */
struct rap_chunk {
    int I0, I1;
    int *j, *len, *mark; /* len: per row; mark: per coarse column */
    double *x;
    int nz, cap;
    bool failed;
};

struct rap_job {
    const struct ap_csr *R, *A, *P;
    struct rap_chunk *chunk;
};

static bool reserve(struct rap_chunk *c, int more)
{
    if (c->nz + more <= c->cap)
        return true;
    int cap = 2 * c->cap > c->nz + more ? 2 * c->cap : c->nz + more;
    int *j = realloc(c->j, (size_t)cap * sizeof *j);
    if (j)
        c->j = j;
    double *x = realloc(c->x, (size_t)cap * sizeof *x);
    if (x)
        c->x = x;
    if (!j || !x)
        return false;
    c->cap = cap;
    return true;
}

/* Row by row with a marker per coarse column: one pass, the buffers grow. */
static void rap_rows(void *arg, int c)
{
    struct rap_job *job = arg;
    struct rap_chunk *ch = &job->chunk[c];
    const struct ap_csr *R = job->R, *A = job->A, *P = job->P;
    for (int I = ch->I0; I < ch->I1; I++) {
        int start = ch->nz;
        for (int q = R->p[I]; q < R->p[I + 1]; q++) {
            int i = R->j[q];
            for (int k = A->p[i]; k < A->p[i + 1]; k++) {
                int jj = A->j[k];
                double ra = R->x[q] * A->x[k];
                if (!reserve(ch, P->p[jj + 1] - P->p[jj])) {
                    ch->failed = true;
                    return;
                }
                for (int s = P->p[jj]; s < P->p[jj + 1]; s++) {
                    int J = P->j[s], m = ch->mark[J];
                    if (m < start) { /* not yet in this row */
                        m = ch->mark[J] = ch->nz;
                        ch->j[ch->nz] = J;
                        ch->x[ch->nz++] = 0.0;
                    }
                    ch->x[m] += ra * P->x[s];
                }
            }
        }
        sort_row(ch->j + start, ch->x + start, ch->nz - start);
        ch->len[I - ch->I0] = ch->nz - start;
    }
}

/* Ac from the chunks: the first chunk's buffers grow into Ac's arrays (no
 * fresh copy of the level: page faults on new memory are a large share of
 * the setup), the others are appended. */
static int gather_chunks(struct rap_chunk *ch, int chunks, int nc, struct ap_csr *Ac)
{
    long nz = 0;
    for (int c = 0; c < chunks; c++)
        nz += ch[c].nz;
    if (nz > 0x7fffffffL)
        return -1;
    Ac->rows = Ac->cols = nc;
    Ac->p = malloc(((size_t)nc + 1) * sizeof *Ac->p);
    int *j = realloc(ch[0].j, ((size_t)nz + 1) * sizeof *j);
    if (j)
        ch[0].j = j;
    double *x = realloc(ch[0].x, ((size_t)nz + 1) * sizeof *x);
    if (x)
        ch[0].x = x;
    if (!Ac->p || !j || !x)
        return -1;
    Ac->j = j;
    Ac->x = x;
    ch[0].j = NULL;
    ch[0].x = NULL;
    int at = 0;
    for (int c = 0; c < chunks; c++) {
        for (int I = ch[c].I0; I < ch[c].I1; I++) {
            Ac->p[I] = at;
            at += ch[c].len[I - ch[c].I0];
        }
        if (c > 0) {
            memcpy(Ac->j + Ac->p[ch[c].I0], ch[c].j, (size_t)ch[c].nz * sizeof *Ac->j);
            memcpy(Ac->x + Ac->p[ch[c].I0], ch[c].x, (size_t)ch[c].nz * sizeof *Ac->x);
        }
    }
    Ac->p[nc] = at;
    return 0;
}

/* Ac = R A P, in chunks of coarse rows on ex. */
static int galerkin(const struct ap_csr *R, const struct ap_csr *A, const struct ap_csr *P,
                    const struct ap_exec *ex, struct ap_csr *Ac)
{
    int nc = R->rows, chunks = ap_exec_workers(ex), rc = -1;
    if (chunks > 1 && nc < 20000)
        chunks = 1; /* small levels: not worth a thread */
    struct rap_chunk ch[MAX_CHUNKS];
    struct rap_job job = {R, A, P, ch};
    if (chunks > MAX_CHUNKS)
        chunks = MAX_CHUNKS;
    memset(ch, 0, sizeof ch);
    for (int c = 0; c < chunks; c++) {
        ch[c].I0 = (int)((long long)nc * c / chunks);
        ch[c].I1 = (int)((long long)nc * (c + 1) / chunks);
        ch[c].len = malloc(((size_t)(ch[c].I1 - ch[c].I0) + 1) * sizeof *ch[c].len);
        ch[c].mark = malloc(((size_t)nc + 1) * sizeof *ch[c].mark);
        if (!ch[c].len || !ch[c].mark || !reserve(&ch[c], 16 * (ch[c].I1 - ch[c].I0) + 16))
            goto free_chunks;
        for (int J = 0; J < nc; J++)
            ch[c].mark[J] = -1;
    }
    ap_exec_for(ex, chunks, rap_rows, &job);
    for (int c = 0; c < chunks; c++)
        if (ch[c].failed)
            goto free_chunks;
    rc = gather_chunks(ch, chunks, nc, Ac);
free_chunks:
    for (int c = 0; c < chunks; c++) {
        free(ch[c].j);
        free(ch[c].x);
        free(ch[c].len);
        free(ch[c].mark);
    }
    return rc;
}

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

/* The next level below level l: strength, coarsening, P, R, R A P. Returns
 * 1 when coarsening stalls (level l stays the coarsest), 0 on success, -1
 * when out of memory. */
static int coarsen_level(struct ap_amg *h, int l, const struct ap_exec *ex)
{
    struct level *L = &h->lev[l], *C = &h->lev[l + 1];
    const struct ap_csr *A = &L->A;
    int n = A->rows, rc = -1;
    unsigned char *strong = malloc((size_t)A->p[n] + 1), *cf = malloc((size_t)n + 1);
    int *tp = malloc(((size_t)n + 1) * sizeof *tp), *tj = NULL;
    struct buckets b = {NULL, NULL, NULL, NULL, 0};

    if (!strong || !cf || !tp)
        goto free_scratch;
    strength(A, strong);
    if (strength_transpose(A, strong, tp, &tj) != 0)
        goto free_scratch;
    int cap = 0;
    for (int i = 0; i < n; i++)
        cap = tp[i + 1] - tp[i] > cap ? tp[i + 1] - tp[i] : cap;
    cap = 2 * cap + 2;
    b.head = malloc((size_t)cap * sizeof *b.head);
    b.next = malloc((size_t)n * sizeof *b.next);
    b.prev = malloc((size_t)n * sizeof *b.prev);
    b.lam = malloc((size_t)n * sizeof *b.lam);
    if (!b.head || !b.next || !b.prev || !b.lam)
        goto free_scratch;
    for (int m = 0; m < cap; m++)
        b.head[m] = -1;
    int nc = coarsen(A, strong, tp, tj, &b, cf);
    if (nc == 0 || nc > STALLED * n) {
        rc = 1;
        goto free_scratch;
    }
    if (build_prolongation(A, L->inv_diag, strong, cf, nc, ex, &L->P) != 0 ||
        transpose(&L->P, &L->R) != 0 || galerkin(&L->R, A, &L->P, ex, &C->A) != 0)
        goto free_scratch;
    rc = 0;
free_scratch:
    free(strong);
    free(cf);
    free(tp);
    free(tj);
    free(b.head);
    free(b.next);
    free(b.prev);
    free(b.lam);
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
    *out = h;
    return AP_OK;
fail:
    ap_amg_free(h);
    return st;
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

/* b_i - (A x)_i with four partial sums: Gauss-Seidel is bound by the
 * latency of one long chain of dependent additions otherwise. */
static inline double row_residual(const struct ap_csr *A, int i, const double *b, const double *x)
{
    int k = A->p[i], end = A->p[i + 1];
    double s0 = b[i], s1 = 0.0, s2 = 0.0, s3 = 0.0;
    for (; k + 3 < end; k += 4) {
        s0 -= A->x[k] * x[A->j[k]];
        s1 -= A->x[k + 1] * x[A->j[k + 1]];
        s2 -= A->x[k + 2] * x[A->j[k + 2]];
        s3 -= A->x[k + 3] * x[A->j[k + 3]];
    }
    for (; k < end; k++)
        s0 -= A->x[k] * x[A->j[k]];
    return (s0 + s1) + (s2 + s3);
}

/* One Gauss-Seidel sweep, x_i += (b_i - (A x)_i) / a_ii, in the order
 * 0, h, 1, h+1, ... (h = n/2; the backward sweep is its exact reverse).
 * Rows i and i+h are far apart in the mesh, so the processor overlaps their
 * dependency chains; a plain 0, 1, 2, ... order waits on each row's
 * predecessor (docs/PERF.md). Still one fixed sequential order: a linear,
 * deterministic smoother. */
static void gauss_seidel(const struct level *L, const double *b, double *x, bool forward)
{
    const struct ap_csr *A = &L->A;
    const double *d = L->inv_diag;
    int n = A->rows, h = n / 2;
    if (forward) {
        for (int i = 0; i < h; i++) {
            x[i] += row_residual(A, i, b, x) * d[i];
            x[i + h] += row_residual(A, i + h, b, x) * d[i + h];
        }
        if (n % 2)
            x[n - 1] += row_residual(A, n - 1, b, x) * d[n - 1];
    } else {
        if (n % 2)
            x[n - 1] += row_residual(A, n - 1, b, x) * d[n - 1];
        for (int i = h - 1; i >= 0; i--) {
            x[i + h] += row_residual(A, i + h, b, x) * d[i + h];
            x[i] += row_residual(A, i, b, x) * d[i];
        }
    }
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
        ap_csr_residual(&L->A, x[l], b[l], w->r[l]);
        ap_csr_multiply(&L->R, w->r[l], w->b[l + 1]);
    }
    solve_coarsest(h, b[last], x[last]);
    for (int l = last - 1; l >= 0; l--) {
        const struct level *L = &h->lev[l];
        const struct ap_csr *P = &L->P;
        for (int i = 0; i < P->rows; i++) {
            double s = 0.0;
            for (int k = P->p[i]; k < P->p[i + 1]; k++)
                s += P->x[k] * x[l + 1][P->j[k]];
            x[l][i] += s;
        }
        gauss_seidel(L, b[l], x[l], false);
    }
}

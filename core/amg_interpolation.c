/*
 * amg_interpolation.c -- the prolongation P of classical AMG: standard
 * interpolation with separate positive and negative parts, truncated.
 *
 * [S01] K. Stüben, "A review of algebraic multigrid", J. Comput. Appl. Math.
 *       128 (2001): §4.2.3 standard interpolation, eq. 4.7-4.8 the direct
 *       formula it ends in, §4.2.2 truncation.
 * P_i      the interpolatory set: strong C points of i and of its strong F
 *          neighbours
 * â_ik     row i after the strong F neighbours are eliminated
 * α, β     ratios of all negative (positive) off-diagonal entries of â to
 *          those in P_i
 */
#include "core/amg_parts.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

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

int ap_amg_interpolation(const struct ap_csr *A, const double *inv_diag,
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

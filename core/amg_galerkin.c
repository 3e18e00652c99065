/*
 * amg_galerkin.c -- the coarse operator A_c = R A P with R = P^T, the
 * Galerkin product [RS87], [S01] §2 (also for nonsymmetric A).
 *
 * [RS87] J. W. Ruge, K. Stüben, "Algebraic multigrid" (1987).
 * [S01]  K. Stüben, "A review of algebraic multigrid" (2001).
 * One pass per coarse row with a marker per coarse column (Gustavson's
 * sparse product); chunks of coarse rows run on the executor, each into its
 * own growing buffers.
 */
#include "core/amg_parts.h"

#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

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
static int rap(const struct ap_csr *R, const struct ap_csr *A, const struct ap_csr *P,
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

int ap_amg_galerkin(const struct ap_csr *P, const struct ap_csr *A, const struct ap_exec *ex,
                    struct ap_csr *R, struct ap_csr *Ac)
{
    if (transpose(P, R) != 0)
        return -1;
    return rap(R, A, P, ex, Ac);
}

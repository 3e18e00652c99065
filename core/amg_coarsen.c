/*
 * amg_coarsen.c -- the C/F split of classical AMG [RS87] §4.2: strength of
 * connection and the first coarsening pass.
 *
 * [RS87] J. W. Ruge, K. Stüben, "Algebraic multigrid", SIAM Frontiers in
 *        Applied Mathematics 3 (1987).
 * S_i    strong dependencies of i: j != i with -a_ij >= θ max_k(-a_ik)
 * S_i^T  the points that depend strongly on i; λ_i = |S_i^T| (the measure)
 */
#include "core/amg_parts.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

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

/* The C/F split: strength, S^T, the first pass. */
int ap_amg_split(const struct ap_csr *A, unsigned char *strong, unsigned char *cf)
{
    int n = A->rows, nc = -1;
    int *tp = malloc(((size_t)n + 1) * sizeof *tp), *tj = NULL;
    struct buckets b = {NULL, NULL, NULL, NULL, 0};

    if (!tp)
        return -1;
    strength(A, strong);
    if (strength_transpose(A, strong, tp, &tj) != 0)
        goto free_scratch;
    int cap = 0;
    for (int i = 0; i < n; i++)
        cap = tp[i + 1] - tp[i] > cap ? tp[i + 1] - tp[i] : cap;
    cap = 2 * cap + 2; /* a measure grows at most by |S_i^T| */
    b.head = malloc((size_t)cap * sizeof *b.head);
    b.next = malloc(((size_t)n + 1) * sizeof *b.next);
    b.prev = malloc(((size_t)n + 1) * sizeof *b.prev);
    b.lam = malloc(((size_t)n + 1) * sizeof *b.lam);
    if (!b.head || !b.next || !b.prev || !b.lam)
        goto free_scratch;
    for (int m = 0; m < cap; m++)
        b.head[m] = -1;
    nc = coarsen(A, strong, tp, tj, &b, cf);
free_scratch:
    free(tp);
    free(tj);
    free(b.head);
    free(b.next);
    free(b.prev);
    free(b.lam);
    return nc;
}

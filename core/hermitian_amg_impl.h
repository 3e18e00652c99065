/*
 * hermitian_amg_impl.h -- the multigrid-preconditioned CG of hermitian_amg.c,
 * written once for a scalar type and included twice by that file: complex
 * (the connection Laplacians of direction fields) and real (the face
 * Laplacian of the length, half the memory traffic). Not a header to include
 * anywhere else; no include guard on purpose. hermitian_amg.c defines:
 *
 *   SCALAR        the scalar type            NAME(x)    x with a type suffix
 *   MUL(a, b)     a b                        CONJ(a)    the conjugate
 *   RE(a)         the real part              ABS(a)     |a|
 *   ABS2(a)       |a|²                       DIVR(a, d) a / d, d real
 *   DOTRE(a, b)   Re(conj(a) b)
 *
 * The method and its references are in hermitian_amg.c.
 */

struct NAME(csr) {
    int n, m; /* rows, columns */
    int *ptr, *col;
    SCALAR *val;
};

struct NAME(level) {
    struct NAME(csr) A, P, R; /* R = P^H; P, R unused on the coarsest level */
    double *inv_diag;
    SCALAR *r, *x, *b;
};

struct NAME(amg) {
    int nlev;
    struct NAME(level) lev[MAX_LEVELS];
    SCALAR *chol; /* dense lower factor of the coarsest A, or NULL */
};

static void NAME(csr_free)(struct NAME(csr) * a)
{
    free(a->ptr);
    free(a->col);
    free(a->val);
    memset(a, 0, sizeof *a);
}

static bool NAME(csr_alloc)(struct NAME(csr) * a, int n, int m, size_t nnz)
{
    a->n = n;
    a->m = m;
    a->ptr = malloc(sizeof(int) * ((size_t)n + 1));
    a->col = malloc(sizeof(int) * (nnz + 1));
    a->val = malloc(sizeof(SCALAR) * (nnz + 1));
    return a->ptr && a->col && a->val;
}

static double NAME(diag_of)(const struct NAME(csr) * a, int i)
{
    for (int k = a->ptr[i]; k < a->ptr[i + 1]; k++)
        if (a->col[k] == i)
            return RE(a->val[k]);
    return 0.0;
}

/* Doubles the capacity of C's column and value arrays. */
static bool NAME(grow)(struct NAME(csr) * C, size_t *cap)
{
    size_t c = 2 * *cap;
    int *col = realloc(C->col, sizeof(int) * c);
    if (col)
        C->col = col;
    SCALAR *val = col ? realloc(C->val, sizeof(SCALAR) * c) : NULL;
    if (!val)
        return false;
    C->val = val;
    *cap = c;
    return true;
}

/* C = R A P (R = P^H) row by row in one pass (Gustavson's scheme on the
 * triple product): each coarse row ci accumulates r_(ci,i) a_ij p_(j,cj)
 * over R's row ci, A's rows and P's rows; mark and acc are workspaces of P->m. */
static bool NAME(galerkin)(const struct NAME(csr) * A, const struct NAME(csr) * P,
                           const struct NAME(csr) * R, struct NAME(csr) * C)
{
    int nc = R->n;
    size_t cap = (size_t)A->ptr[A->n] + 16, at = 0;
    int *mark = malloc(sizeof(int) * ((size_t)P->m + 1));
    SCALAR *acc = malloc(sizeof(SCALAR) * ((size_t)P->m + 1));
    bool ok = mark && acc && NAME(csr_alloc)(C, nc, nc, cap);
    for (int cj = 0; ok && cj < P->m; cj++)
        mark[cj] = -1;
    for (int ci = 0; ok && ci < nc; ci++) {
        size_t start = at;
        C->ptr[ci] = (int)at;
        for (int k = R->ptr[ci]; ok && k < R->ptr[ci + 1]; k++) {
            for (int q = A->ptr[R->col[k]]; ok && q < A->ptr[R->col[k] + 1]; q++) {
                SCALAR ra = MUL(R->val[k], A->val[q]);
                int j = A->col[q];
                for (int t = P->ptr[j]; t < P->ptr[j + 1]; t++) {
                    int cj = P->col[t];
                    if (mark[cj] != ci) {
                        if (at == cap && !(ok = NAME(grow)(C, &cap)))
                            break;
                        mark[cj] = ci;
                        C->col[at++] = cj;
                        acc[cj] = 0.0;
                    }
                    acc[cj] += MUL(ra, P->val[t]);
                }
            }
        }
        for (size_t t = start; ok && t < at; t++)
            C->val[t] = acc[C->col[t]];
    }
    if (ok)
        C->ptr[nc] = (int)at;
    else
        NAME(csr_free)(C);
    free(mark);
    free(acc);
    return ok;
}

/* T = A^H. */
static bool NAME(conj_transpose)(const struct NAME(csr) * A, struct NAME(csr) * T)
{
    size_t nnz = (size_t)A->ptr[A->n];
    if (!NAME(csr_alloc)(T, A->m, A->n, nnz)) {
        NAME(csr_free)(T);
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
            T->val[at] = CONJ(A->val[k]);
        }
    for (int j = A->m; j > 0; j--)
        T->ptr[j] = T->ptr[j - 1];
    T->ptr[0] = 0;
    return true;
}

static bool NAME(strong)(const struct NAME(csr) * A, const double *d, int i, int k)
{
    int j = A->col[k];
    return j != i && ABS2(A->val[k]) >= THETA * THETA * d[i] * d[j];
}

/* Starts aggregate id at root i with its strong neighbours that are still
 * free (all of them in step 1), phases grown from the root. */
static void NAME(seed_aggregate)(const struct NAME(csr) * A, const double *d, int i, int id,
                                 int *agg, SCALAR *q)
{
    agg[i] = id;
    q[i] = 1.0;
    for (int k = A->ptr[i]; k < A->ptr[i + 1]; k++) {
        int j = A->col[k];
        if (NAME(strong)(A, d, i, k) && agg[j] < 0) {
            agg[j] = id;
            q[j] = -CONJ(A->val[k]) / ABS(A->val[k]); /* a_ji = CONJ(a_ij) */
        }
    }
}

/* Aggregates [VMB96 steps 1-3] with phases: agg[i] = aggregate or -1 (no
 * strong neighbour: left to the smoother), q[i] the phase; first[] marks the
 * step-1 members (workspace). Returns the number of aggregates. */
static int NAME(aggregate)(const struct NAME(csr) * A, const double *d, int *agg, SCALAR *q,
                           unsigned char *first)
{
    int n = A->n, nagg = 0;
    for (int i = 0; i < n; i++)
        agg[i] = -1;
    for (int i = 0; i < n; i++) { /* step 1: i and its strong neighbours, all free */
        bool free_all = agg[i] < 0, any = false;
        for (int k = A->ptr[i]; k < A->ptr[i + 1] && free_all; k++)
            if (NAME(strong)(A, d, i, k)) {
                any = true;
                free_all = agg[A->col[k]] < 0;
            }
        if (free_all && any)
            NAME(seed_aggregate)(A, d, i, nagg++, agg, q);
    }
    for (int i = 0; i < n; i++)
        first[i] = agg[i] >= 0;
    for (int i = 0; i < n; i++) { /* step 2: join the strongest step-1 neighbour */
        if (agg[i] >= 0)
            continue;
        int best = -1;
        double bw = 0.0;
        for (int k = A->ptr[i]; k < A->ptr[i + 1]; k++)
            if (NAME(strong)(A, d, i, k) && first[A->col[k]] && ABS(A->val[k]) > bw) {
                best = k;
                bw = ABS(A->val[k]);
            }
        if (best >= 0) {
            int j = A->col[best];
            agg[i] = agg[j];
            q[i] = MUL(-A->val[best] / bw, q[j]);
        }
    }
    for (int i = 0; i < n; i++) { /* step 3: what is left, with strong links */
        bool any = false;
        for (int k = A->ptr[i]; k < A->ptr[i + 1] && !any; k++)
            any = NAME(strong)(A, d, i, k);
        if (agg[i] < 0 && any)
            NAME(seed_aggregate)(A, d, i, nagg++, agg, q);
    }
    return nagg;
}

/* P = (I - ω D⁻¹ A_F) P_tent with P_tent(i, agg[i]) = q[i] and A_F the
 * strong entries of A (and its diagonal): the filtered smoothing of
 * [VMB96], which keeps P, and so the coarse operators, sparse. */
static bool NAME(smooth_prolongator)(const struct NAME(csr) * A, const double *d, const int *agg,
                                     const SCALAR *q, int nagg, struct NAME(csr) * P)
{
    double rho = 0.0;
    size_t nnz = 0;
    for (int i = 0; i < A->n; i++) {
        double s = d[i];
        for (int k = A->ptr[i]; k < A->ptr[i + 1]; k++)
            if (NAME(strong)(A, d, i, k)) {
                s += ABS(A->val[k]);
                nnz++;
            }
        rho = fmax(rho, s / d[i]);
        nnz++;
    }
    double omega = 4.0 / (3.0 * rho);
    int *mark = malloc(sizeof(int) * ((size_t)nagg + 1));
    if (!mark || !NAME(csr_alloc)(P, A->n, nagg, nnz)) {
        free(mark);
        NAME(csr_free)(P);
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
            if ((j != i && !NAME(strong)(A, d, i, k)) || agg[j] < 0)
                continue;
            SCALAR v = MUL(A->val[k], q[j]) * (-omega / d[i]);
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
static enum ap_status NAME(dense_cholesky)(const struct NAME(csr) * A, SCALAR **out)
{
    int n = A->n;
    SCALAR *L = calloc((size_t)n * (size_t)n + 1, sizeof(SCALAR));
    if (!L)
        return AP_ENOMEM;
    for (int i = 0; i < n; i++)
        for (int k = A->ptr[i]; k < A->ptr[i + 1]; k++)
            if (A->col[k] <= i)
                L[(size_t)i * n + A->col[k]] = A->val[k];
    for (int j = 0; j < n; j++) {
        SCALAR *Lj = L + (size_t)j * n;
        double s = RE(Lj[j]);
        for (int k = 0; k < j; k++)
            s -= ABS2(Lj[k]);
        if (!(s > 0.0)) {
            free(L);
            return AP_ESOLVE;
        }
        Lj[j] = sqrt(s);
        for (int i = j + 1; i < n; i++) {
            SCALAR *Li = L + (size_t)i * n, t = Li[j];
            for (int k = 0; k < j; k++)
                t -= MUL(Li[k], CONJ(Lj[k]));
            Li[j] = DIVR(t, RE(Lj[j]));
        }
    }
    *out = L;
    return AP_OK;
}

static void NAME(amg_free)(struct NAME(amg) * h)
{
    for (int l = 0; l < MAX_LEVELS; l++) { /* all: a failed setup may leave one more */
        NAME(csr_free)(&h->lev[l].P);
        NAME(csr_free)(&h->lev[l].R);
        if (l > 0)
            NAME(csr_free)(&h->lev[l].A);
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
static bool NAME(coarsen)(struct NAME(amg) * h, int l, bool *stop)
{
    struct NAME(level) *L = &h->lev[l];
    int n = L->A.n;
    double *d = malloc(sizeof(double) * ((size_t)n + 1));
    int *agg = malloc(sizeof(int) * ((size_t)n + 1));
    SCALAR *q = malloc(sizeof(SCALAR) * ((size_t)n + 1));
    unsigned char *first = malloc((size_t)n + 1);
    bool ok = d && agg && q && first;
    *stop = true;
    if (ok) {
        for (int i = 0; i < n; i++)
            d[i] = NAME(diag_of)(&L->A, i);
        int nagg = NAME(aggregate)(&L->A, d, agg, q, first);
        if (nagg > 0 && nagg < 0.8 * n) {
            ok = NAME(smooth_prolongator)(&L->A, d, agg, q, nagg, &L->P) &&
                 NAME(conj_transpose)(&L->P, &L->R) &&
                 NAME(galerkin)(&L->A, &L->P, &L->R, &h->lev[l + 1].A);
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
static enum ap_status NAME(amg_setup)(int n0, const int *ptr, const int *col, const SCALAR *val,
                                      struct NAME(amg) * h)
{
    memset(h, 0, sizeof *h);
    struct NAME(level) *L0 = &h->lev[0];
    L0->A = (struct NAME(csr)){n0, n0, (int *)ptr, (int *)col, (SCALAR *)val};
    int l = 0;
    for (;;) {
        struct NAME(level) *L = &h->lev[l];
        size_t n = (size_t)L->A.n + 1;
        h->nlev = l + 1;
        L->r = malloc(sizeof(SCALAR) * n);
        L->x = malloc(sizeof(SCALAR) * n);
        L->b = malloc(sizeof(SCALAR) * n);
        L->inv_diag = malloc(sizeof(double) * n);
        if (!L->r || !L->x || !L->b || !L->inv_diag)
            return AP_ENOMEM;
        for (int i = 0; i < L->A.n; i++)
            L->inv_diag[i] = 1.0 / NAME(diag_of)(&L->A, i);
        bool stop = true;
        if (L->A.n > COARSE_MAX && l + 1 < MAX_LEVELS && !NAME(coarsen)(h, l, &stop))
            return AP_ENOMEM;
        if (stop)
            break;
        l++;
    }
    struct NAME(csr) *C = &h->lev[h->nlev - 1].A;
    if (C->n > COARSE_MAX)
        return AP_OK;
    return NAME(dense_cholesky)(C, &h->chol);
}

/* One Gauss-Seidel sweep on A x = b, forward or backward, in the update
 * form x_i += (b_i - (A x)_i) / a_ii (no branch on the diagonal). */
static void NAME(gauss_seidel)(const struct NAME(csr) * A, const double *inv_diag, const SCALAR *b,
                               SCALAR *x, bool forward)
{
    for (int s = 0; s < A->n; s++) {
        int i = forward ? s : A->n - 1 - s;
        SCALAR t = b[i];
        for (int k = A->ptr[i]; k < A->ptr[i + 1]; k++)
            t -= MUL(A->val[k], x[A->col[k]]);
        x[i] += t * inv_diag[i];
    }
}

static void NAME(dense_solve)(const SCALAR *L, int n, const SCALAR *b, SCALAR *x)
{
    for (int i = 0; i < n; i++) {
        SCALAR t = b[i];
        for (int k = 0; k < i; k++)
            t -= MUL(L[(size_t)i * n + k], x[k]);
        x[i] = DIVR(t, RE(L[(size_t)i * n + i]));
    }
    for (int i = n - 1; i >= 0; i--) {
        SCALAR t = x[i];
        for (int k = i + 1; k < n; k++)
            t -= MUL(CONJ(L[(size_t)k * n + i]), x[k]);
        x[i] = DIVR(t, RE(L[(size_t)i * n + i]));
    }
}

/* x = M⁻¹ b for level l (b in lev[l].b, result in lev[l].x). */
static void NAME(vcycle)(const struct NAME(amg) * h, int l)
{
    const struct NAME(level) *L = &h->lev[l];
    int n = L->A.n;
    memset(L->x, 0, sizeof(SCALAR) * (size_t)n);
    if (l == h->nlev - 1) {
        if (h->chol) {
            NAME(dense_solve)(h->chol, n, L->b, L->x);
        } else {
            for (int s = 0; s < 4; s++)
                NAME(gauss_seidel)(&L->A, L->inv_diag, L->b, L->x, s % 2 == 0);
        }
        return;
    }
    const struct NAME(level) *C = &h->lev[l + 1];
    NAME(gauss_seidel)(&L->A, L->inv_diag, L->b, L->x, true);
    for (int i = 0; i < n; i++) {
        SCALAR t = L->b[i];
        for (int k = L->A.ptr[i]; k < L->A.ptr[i + 1]; k++)
            t -= MUL(L->A.val[k], L->x[L->A.col[k]]);
        L->r[i] = t;
    }
    for (int c = 0; c < C->A.n; c++) {
        SCALAR t = 0.0;
        for (int k = L->R.ptr[c]; k < L->R.ptr[c + 1]; k++)
            t += MUL(L->R.val[k], L->r[L->R.col[k]]);
        C->b[c] = t;
    }
    NAME(vcycle)(h, l + 1);
    for (int i = 0; i < n; i++)
        for (int k = L->P.ptr[i]; k < L->P.ptr[i + 1]; k++)
            L->x[i] += MUL(L->P.val[k], C->x[L->P.col[k]]);
    NAME(gauss_seidel)(&L->A, L->inv_diag, L->b, L->x, false);
}

static double NAME(dot_re)(const SCALAR *a, const SCALAR *b, int n)
{
    double s = 0.0; /* Re(a^H b) */
    for (int i = 0; i < n; i++)
        s += DOTRE(a[i], b[i]);
    return s;
}

static void NAME(matvec)(const struct NAME(csr) * A, const SCALAR *x, SCALAR *y)
{
    for (int i = 0; i < A->n; i++) {
        SCALAR t = 0.0;
        for (int k = A->ptr[i]; k < A->ptr[i + 1]; k++)
            t += MUL(A->val[k], x[A->col[k]]);
        y[i] = t;
    }
}

/* Preconditioned CG [S03 Alg. 9.1] from the guess in x; r, p, w workspaces of n. */
static int NAME(pcg)(const struct NAME(amg) * h, const SCALAR *b, SCALAR *x, SCALAR *r, SCALAR *p,
                     SCALAR *w)
{
    const struct NAME(level) *L = &h->lev[0];
    int n = L->A.n;
    double bnorm = sqrt(NAME(dot_re)(b, b, n));
    NAME(matvec)(&L->A, x, r);
    for (int i = 0; i < n; i++)
        r[i] = b[i] - r[i];
    if (sqrt(NAME(dot_re)(r, r, n)) <= AP_AMG_TOLERANCE * bnorm)
        return 0;
    memcpy(L->b, r, sizeof(SCALAR) * (size_t)n);
    NAME(vcycle)(h, 0);
    memcpy(p, L->x, sizeof(SCALAR) * (size_t)n);
    double rz = NAME(dot_re)(r, L->x, n);
    for (int it = 1; it <= AP_AMG_MAX_ITERATIONS; it++) {
        NAME(matvec)(&L->A, p, w);
        double pw = NAME(dot_re)(p, w, n);
        if (!(pw > 0.0) || !(rz > 0.0))
            return -1; /* not positive definite, or broken down */
        double alpha = rz / pw;
        for (int i = 0; i < n; i++) {
            x[i] += alpha * p[i];
            r[i] -= alpha * w[i];
        }
        if (sqrt(NAME(dot_re)(r, r, n)) <= AP_AMG_TOLERANCE * bnorm)
            return it;
        memcpy(L->b, r, sizeof(SCALAR) * (size_t)n);
        NAME(vcycle)(h, 0);
        double rz_new = NAME(dot_re)(r, L->x, n), beta = rz_new / rz;
        rz = rz_new;
        for (int i = 0; i < n; i++)
            p[i] = L->x[i] + beta * p[i];
    }
    return -1;
}

/* Solves A x = b for the n x n matrix (ptr, col, val), from the guess in x. */
static enum ap_status NAME(amg_solve)(int n, const int *ptr, const int *col, const SCALAR *val,
                                      const SCALAR *b, SCALAR *x, int *iterations,
                                      struct ap_error *err)
{
    struct NAME(amg) h;
    size_t m = (size_t)n + 1;
    enum ap_status st = AP_OK;
    SCALAR *sol = malloc(sizeof(SCALAR) * m);
    SCALAR *r = malloc(sizeof(SCALAR) * m);
    SCALAR *p = malloc(sizeof(SCALAR) * m);
    SCALAR *w = malloc(sizeof(SCALAR) * m);
    enum ap_status setup = NAME(amg_setup)(n, ptr, col, val, &h);
    if (setup == AP_ESOLVE) {
        st = ap_error_set(err, AP_ESOLVE, -1, "the field system is not positive definite");
        goto cleanup_amg;
    }
    if (setup != AP_OK || !sol || !r || !p || !w) {
        st = ap_error_set(err, AP_ENOMEM, -1, "out of memory in the multigrid solver (n = %d)", n);
        goto cleanup_amg;
    }
    memcpy(sol, x, sizeof(SCALAR) * (size_t)n);
    int it = NAME(pcg)(&h, b, sol, r, p, w);
    if (it < 0) {
        st = ap_error_set(err, AP_ESOLVE, -1,
                          "multigrid CG did not converge in %d iterations (n = %d)",
                          AP_AMG_MAX_ITERATIONS, n);
        goto cleanup_amg;
    }
    memcpy(x, sol, sizeof(SCALAR) * (size_t)n);
    if (iterations)
        *iterations = it;
cleanup_amg:
    NAME(amg_free)(&h);
    free(sol);
    free(r);
    free(p);
    free(w);
    return st;
}

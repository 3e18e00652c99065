/*
 * weights.c -- the convex-combination weights of the six schemes, β_max and
 * β_eff, one interior vertex at a time.
 *
 * [G]   I. Guskov, "An anisotropic mesh parameterization scheme", §2.2-3.2.
 * [F97] M. S. Floater, CAGD 14 (1997).
 * [N]   shared/PAPER-NOTES.md.
 *
 * v̄, v_k     centre and ring, counter-clockwise; t_k = (v̄, v_k, v_{k+1})
 * xi, phi     polar map ξ_k and scaled cumulative angles φ_k        [F97]
 * l(k)        ray from ξ_k through ξ(v̄) crosses [ξ_l, ξ_{l+1}]      [G §2.2]
 * c1..c4      Δ² on (v̄, v_l, v_{l+1}, v_k)                         [G §2.1]
 * d0..d2      f_[1],h on t_k                                        [G §3.1]
 * A_iso       -Σ_τ w_τ λ_{τ,s} λ_{τ,v̄} over the Δ² stencils        [G eq. 3]
 * A_stretch   -Σ_{t∋s} d_s(t) d_0(t)                                [G §3.2], [N]
 * A_cons      A_stretch over the ring triangles whose corner at v̄ h splits
 * mu97        Σ_k μ^k, μ^k the barycentric coordinates of ξ(v̄) in
 *             (ξ_k, ξ_l, ξ_{l+1}): Floater's 1997 average              [F97], [N]
 * beta_max    min_s A_iso_s / (-A_stretch_s) over A_stretch_s < 0    [G §3.2]
 * A, B        the β-independent terms a scheme keeps: α = (A + β_eff B) / Σ
 *
 * The work is split in two so that a β sweep computes the terms once
 * (ring_terms: polar map, Δ² and stretch terms, β_max) and only combines
 * them per β (ring_combine). The mesh-level loops run in chunks of vertices
 * on the caller's executor.
 */
#include "core/weights.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/exec.h"
#include "core/polar_map.h"
#include "core/stencil.h"

/* [N] "Degenerate ray": |Θ_k(i) - π| at or below this is a ray through v_{k+i}. */
#define RAY_THROUGH_VERTEX 1e-10
/* [N] "β_max": A_stretch_s counts as negative only below -this · max|A_stretch|. */
#define STRETCH_NOISE 1e-12
/* [N] "conservative": s1 or s2 within this · |h| |ξ| of zero counts as split. */
#define SPLIT_EDGE 1e-12

static const double TWO_PI = 2.0 * AP_PI;

/* Θ_k(i): scaled angle from ξ_k counter-clockwise to ξ_{k+i}, 0 <= i <= n. */
static double sweep(const double *phi, int n, int k, int i)
{
    int j = k + i;
    return j < n ? phi[j] - phi[k] : phi[j - n] + TWO_PI - phi[k];
}

/* Adds one Δ² stencil (v̄, v_l, v_{l+1}, v_k) with weight w to A_iso [G eq. 3]
 * and its barycentric coordinates to mu97. */
static void add_stencil(const double *xi, int n, int k, int l, double w, double *A_iso,
                        double *mu97)
{
    int l1 = (l + 1) % n;
    double p[4][2] = {{0.0, 0.0},
                      {xi[2 * l], xi[2 * l + 1]},
                      {xi[2 * l1], xi[2 * l1 + 1]},
                      {xi[2 * k], xi[2 * k + 1]}};
    double c[4];

    ap_second_difference(p, c);
    /* λ_v̄ = c1; A_s = -w λ_s λ_v̄. */
    A_iso[k] -= w * c[3] * c[0];
    A_iso[l] -= w * c[1] * c[0];
    A_iso[l1] -= w * c[2] * c[0];
    /* μ = -(c4, c2, c3) / c1, the barycentric coordinates of ξ(v̄) in
     * (ξ_k, ξ_l, ξ_{l+1}); they sum to one because Σc = 0. */
    mu97[k] -= w * c[3] / c[0];
    mu97[l] -= w * c[1] / c[0];
    mu97[l1] -= w * c[2] / c[0];
}

/* The Δ² stencils of every k [G §2.2]: l(k) by the angle walk of [N], both
 * neighbouring stencils at weight 1/2 when the ray passes through a vertex. */
static void floater_terms(const double *xi, const double *phi, int n, double *A_iso, double *mu97)
{
    for (int k = 0; k < n; k++) {
        int i = 1;
        while (i + 1 < n && sweep(phi, n, k, i + 1) <= AP_PI)
            i++;
        /* Θ_k(i) <= π < Θ_k(i+1); i in [1, n-2] because every sector < π. */
        if (fabs(sweep(phi, n, k, i) - AP_PI) <= RAY_THROUGH_VERTEX) {
            int m = (k + i) % n;
            add_stencil(xi, n, k, (m + n - 1) % n, 0.5, A_iso, mu97);
            add_stencil(xi, n, k, m, 0.5, A_iso, mu97);
        } else if (fabs(sweep(phi, n, k, i + 1) - AP_PI) <= RAY_THROUGH_VERTEX) {
            int m = (k + i + 1) % n;
            add_stencil(xi, n, k, (m + n - 1) % n, 0.5, A_iso, mu97);
            add_stencil(xi, n, k, m, 0.5, A_iso, mu97);
        } else {
            add_stencil(xi, n, k, (k + i) % n, 1.0, A_iso, mu97);
        }
    }
}

/* Does h split the corner of t_k at v̄? [G §3.2], [N] "conservative". */
static bool splits_corner(const double h[2], const double xik[2], const double xik1[2])
{
    double hp[2] = {h[1], -h[0]}; /* h⊥ = (h², -h¹) */
    double s1 = hp[0] * xik[0] + hp[1] * xik[1];
    double s2 = hp[0] * xik1[0] + hp[1] * xik1[1];
    /* sqrt, not hypot: polar-map coordinates cannot overflow when squared
     * where the areas of the same ring do not, and hypot is a slow call */
    double hn = sqrt(h[0] * h[0] + h[1] * h[1]);

    return s1 * s2 < 0.0 || fabs(s1) <= SPLIT_EDGE * hn * sqrt(xik[0] * xik[0] + xik[1] * xik[1]) ||
           fabs(s2) <= SPLIT_EDGE * hn * sqrt(xik1[0] * xik1[0] + xik1[1] * xik1[1]);
}

/* The stretch terms of the ring triangles [G §3.1]; A_cons keeps only those
 * whose corner at v̄ the direction splits. Returns false when no triangle
 * carries a non-zero direction. */
static bool stretch_terms(const struct ap_ring *r, const double *xi, double *A_st, double *A_cons)
{
    int n = r->n;
    bool any = false;

    for (int k = 0; k < n; k++) {
        int k1 = (k + 1) % n;
        const double *h3 = r->h + 3 * k;
        double h[2], d[3];
        double p[3][2] = {{0.0, 0.0}, {xi[2 * k], xi[2 * k + 1]}, {xi[2 * k1], xi[2 * k1 + 1]}};

        if (h3[0] == 0.0 && h3[1] == 0.0 && h3[2] == 0.0)
            continue; /* [N]: a zero vector means no stretch on this face */
        ap_direction_to_polar(r->xc, r->x + 3 * k, r->x + 3 * k1, h3, p[1], p[2], h);
        ap_directional_difference(p, h, d);
        A_st[k] -= d[1] * d[0];
        A_st[k1] -= d[2] * d[0];
        if (splits_corner(h, p[1], p[2])) {
            A_cons[k] -= d[1] * d[0];
            A_cons[k1] -= d[2] * d[0];
        }
        any = true;
    }
    return any;
}

/* β_max = min over s with A_stretch_s < 0 of A_iso_s / (-A_stretch_s) [G §3.2]. */
static double beta_max_of(const double *A_iso, const double *A_st, int n)
{
    double big = 0.0, bmax = INFINITY;

    for (int s = 0; s < n; s++)
        big = fmax(big, fabs(A_st[s]));
    for (int s = 0; s < n; s++)
        if (A_st[s] < -STRETCH_NOISE * big)
            bmax = fmin(bmax, A_iso[s] / -A_st[s]);
    return bmax;
}

/* α_s = (A_s + β B_s) / Σ (A + β B); B may be NULL. */
static void normalize(const double *A, const double *B, double beta, int n, double *alpha)
{
    double sum = 0.0;

    for (int s = 0; s < n; s++) {
        alpha[s] = B ? A[s] + beta * B[s] : A[s];
        sum += alpha[s];
    }
    for (int s = 0; s < n; s++)
        alpha[s] /= sum;
}

bool ap_scheme_uses_stretch(enum ap_scheme s)
{
    return s == AP_SCHEME_ANISOTROPIC || s == AP_SCHEME_CLAMPED || s == AP_SCHEME_CONSERVATIVE;
}

/* The β-independent terms of one ring under scheme s into A (and B for the
 * schemes with a stretch term) and *beta_max. keep_A: A already holds this
 * ring's A_iso (a stretch scheme with a new field), so the Δ² stencils are
 * not recomputed. */
static enum ap_status ring_terms(const struct ap_ring *r, enum ap_scheme s, bool keep_A,
                                 struct ap_ring_work *w, double *A, double *B, double *beta_max)
{
    int n = r->n;
    double *xi = w->buf, *phi = xi + 2 * n, *A_iso = phi + n, *mu97 = A_iso + n;
    double *A_st = mu97 + n, *A_cons = A_st + n;

    if (n > w->cap)
        return AP_EINVAL;
    double widest = ap_polar_map(n, r->xc, r->x, xi, phi);
    /* A sector of π or more leaves ξ(v̄) outside the ring polygon: no
     * Floater stencil exists (and l(k) would coincide with k). */
    if (!(widest < AP_PI - 2.0 * RAY_THROUGH_VERTEX)) {
        if (s != AP_SCHEME_UNIFORM)
            return AP_EPOLAR;
        for (int k = 0; k < n; k++)
            A[k] = 1.0;
        *beta_max = NAN;
        return AP_OK;
    }
    memset(A_iso, 0, 4 * (size_t)n * sizeof *A_iso);
    if (keep_A)
        memcpy(A_iso, A, (size_t)n * sizeof *A);
    else
        floater_terms(xi, phi, n, A_iso, mu97);
    bool has_field = r->h && stretch_terms(r, xi, A_st, A_cons);
    *beta_max = has_field ? beta_max_of(A_iso, A_st, n) : INFINITY;

    const double *keep = s == AP_SCHEME_FLOATER1997 ? mu97 : A_iso;
    for (int k = 0; k < n; k++)
        A[k] =
            s == AP_SCHEME_UNIFORM ? 1.0 : keep[k]; /* [G §2.3] the umbrella: n f(v̄) = Σ f(v_i) */
    if (ap_scheme_uses_stretch(s))
        memcpy(B, s == AP_SCHEME_CONSERVATIVE ? A_cons : A_st, (size_t)n * sizeof *B);
    return AP_OK;
}

/* α and β_eff of one ring from its terms [G §2.3-3.2], [F97]. */
static double ring_combine(enum ap_scheme s, int n, const double *A, const double *B,
                           double beta_max, double beta, double kappa, double *alpha)
{
    switch (s) {
    case AP_SCHEME_ANISOTROPIC:  /* [G §3.1]: A_iso + β A_stretch, unclamped */
    case AP_SCHEME_CONSERVATIVE: /* [G §3.2]: split corners only, any β */
        normalize(A, B, beta, n, alpha);
        return beta;
    case AP_SCHEME_CLAMPED: { /* [G §3.2]: β_eff = min(β, κ β_max), [N] */
        double beta_eff = fmin(beta, kappa * beta_max);
        normalize(A, B, beta_eff, n, alpha);
        return beta_eff;
    }
    default: /* uniform, [F97] (1/n) Σ_k μ^k, [G eq. 3] A_iso: no β */
        normalize(A, NULL, 0.0, n, alpha);
        return 0.0;
    }
}

enum ap_status ap_ring_weights(const struct ap_ring *r, enum ap_scheme s, double beta, double kappa,
                               struct ap_ring_work *w, struct ap_ring_weights *out)
{
    int n = r->n;
    if ((int)s < 0 || s >= AP_SCHEME_COUNT || n > w->cap)
        return AP_EINVAL;
    /* A and B after the kernel's 7n doubles of AP_RING_WORK_DOUBLES. */
    double *A = w->buf + 7 * (size_t)n, *B = A + n;
    enum ap_status st = ring_terms(r, s, false, w, A, B, &out->beta_max);
    if (st != AP_OK)
        return st;
    out->beta_eff = ring_combine(s, n, A, B, out->beta_max, beta, kappa, out->alpha);
    return AP_OK;
}

/* ---------------------------------------------------------------- mesh */

#define CHUNK_MIN_VERTICES 4096 /* below this a chunk costs more than it saves */

/* Chunks of vertices for nv on ex: one on a single worker. */
static int chunk_count(const struct ap_exec *ex, int nv)
{
    int workers = ap_exec_workers(ex);
    if (workers <= 1)
        return 1;
    int chunks = nv / CHUNK_MIN_VERTICES;
    if (chunks > 4 * workers)
        chunks = 4 * workers; /* a few per worker evens out uneven chunks */
    return chunks < 1 ? 1 : chunks;
}

struct terms_job {
    const struct ap_mesh *m;
    const struct ap_topology *t;
    const double *directions;
    enum ap_scheme s;
    bool keep_A;
    struct ap_mesh_terms *out;
    int chunks, cap;
    enum ap_status *st; /* per chunk */
    int *bad;           /* per chunk: the failing vertex */
};

static void terms_chunk(void *arg, int c)
{
    struct terms_job *job = arg;
    const struct ap_mesh *m = job->m;
    const struct ap_topology *t = job->t;
    int v0 = (int)((long long)m->nv * c / job->chunks);
    int v1 = (int)((long long)m->nv * (c + 1) / job->chunks);
    double *x = malloc(3 * (size_t)job->cap * sizeof *x);
    double *h = malloc(3 * (size_t)job->cap * sizeof *h);
    struct ap_ring_work work = {job->cap, malloc(AP_RING_WORK_DOUBLES(job->cap) * sizeof(double))};

    job->st[c] = AP_ENOMEM;
    job->bad[c] = -1;
    if (!x || !h || !work.buf)
        goto free_scratch;
    job->st[c] = AP_OK;
    for (int v = v0; v < v1; v++) {
        int j0 = t->ring_start[v], n = t->ring_start[v + 1] - j0;
        struct ap_ring ring = {n, m->xyz + 3 * (size_t)v, x, job->directions ? h : NULL};
        if (t->is_boundary[v]) {
            job->out->beta_max[v] = NAN;
            continue;
        }
        for (int k = 0; k < n; k++) {
            memcpy(x + 3 * k, m->xyz + 3 * (size_t)t->ring_vert[j0 + k], 3 * sizeof *x);
            if (job->directions)
                memcpy(h + 3 * k, job->directions + 3 * (size_t)t->ring_face[j0 + k],
                       3 * sizeof *h);
        }
        enum ap_status st =
            ring_terms(&ring, job->s, job->keep_A, &work, job->out->A + j0,
                       job->out->B ? job->out->B + j0 : NULL, &job->out->beta_max[v]);
        if (st != AP_OK) {
            job->st[c] = st;
            job->bad[c] = v;
            break;
        }
    }
free_scratch:
    free(work.buf);
    free(h);
    free(x);
}

static int max_valence(const struct ap_topology *t)
{
    int cap = 3;
    for (int v = 0; v < t->nv; v++)
        if (t->ring_start[v + 1] - t->ring_start[v] > cap)
            cap = t->ring_start[v + 1] - t->ring_start[v];
    return cap;
}

/* Runs terms_chunk over the mesh; the first failing vertex (lowest id) names
 * the error, as a serial loop would. */
static enum ap_status run_terms(struct terms_job *job, const struct ap_exec *ex,
                                struct ap_error *err)
{
    enum ap_status st = AP_OK;
    job->cap = max_valence(job->t);
    job->chunks = chunk_count(ex, job->m->nv);
    job->st = malloc((size_t)job->chunks * sizeof *job->st);
    job->bad = malloc((size_t)job->chunks * sizeof *job->bad);
    if (!job->st || !job->bad) {
        st = ap_error_set(err, AP_ENOMEM, -1, "out of memory for the weights");
        goto free_status;
    }
    ap_exec_for(ex, job->chunks, terms_chunk, job);
    for (int c = 0; c < job->chunks && st == AP_OK; c++) {
        int v = job->bad[c];
        st = job->st[c];
        if (st == AP_EPOLAR)
            ap_error_set(err, st, v,
                         "vertex %d: its one-ring has a polar angle of 180 degrees or more "
                         "(a spike or fold), so it cannot be flattened star-shaped",
                         v);
        else if (st == AP_ENOMEM)
            ap_error_set(err, st, -1, "out of memory for ring scratch (valence %d)", job->cap);
        else if (st != AP_OK)
            ap_error_set(err, st, v, "vertex %d: weights could not be computed", v);
    }
free_status:
    free(job->st);
    free(job->bad);
    return st;
}

enum ap_status ap_mesh_terms(const struct ap_mesh *m, const struct ap_topology *t,
                             const double *directions, enum ap_scheme s, bool field_only,
                             const struct ap_exec *ex, struct ap_mesh_terms *out,
                             struct ap_error *err)
{
    struct terms_job job = {m,   t, directions, s,    field_only && ap_scheme_uses_stretch(s),
                            out, 0, 0,          NULL, NULL};
    return run_terms(&job, ex, err);
}

struct combine_job {
    const struct ap_topology *t;
    enum ap_scheme s;
    double beta, kappa;
    const struct ap_mesh_terms *terms;
    double *alpha, *beta_eff;
    int chunks;
    int *negative; /* per chunk */
};

static void combine_chunk(void *arg, int c)
{
    struct combine_job *job = arg;
    const struct ap_topology *t = job->t;
    const struct ap_mesh_terms *T = job->terms;
    int v0 = (int)((long long)t->nv * c / job->chunks);
    int v1 = (int)((long long)t->nv * (c + 1) / job->chunks);
    int nneg = 0;

    for (int v = v0; v < v1; v++) {
        int j0 = t->ring_start[v], n = t->ring_start[v + 1] - j0;
        if (t->is_boundary[v]) {
            job->beta_eff[v] = NAN;
            continue;
        }
        job->beta_eff[v] = ring_combine(job->s, n, T->A + j0, T->B ? T->B + j0 : NULL,
                                        T->beta_max[v], job->beta, job->kappa, job->alpha + j0);
        for (int k = 0; k < n; k++) {
            if (!(job->alpha[j0 + k] > 0.0)) {
                nneg++;
                break;
            }
        }
    }
    job->negative[c] = nneg;
}

enum ap_status ap_mesh_combine(const struct ap_topology *t, enum ap_scheme s, double beta,
                               double kappa, const struct ap_mesh_terms *terms,
                               const struct ap_exec *ex, double *alpha, double *beta_eff,
                               int *negative, struct ap_error *err)
{
    struct combine_job job = {t, s, beta, kappa, terms, alpha, beta_eff, 0, NULL};
    job.chunks = chunk_count(ex, t->nv);
    job.negative = malloc((size_t)job.chunks * sizeof *job.negative);
    if (!job.negative)
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory for the weights");
    ap_exec_for(ex, job.chunks, combine_chunk, &job);
    *negative = 0;
    for (int c = 0; c < job.chunks; c++)
        *negative += job.negative[c];
    free(job.negative);
    return AP_OK;
}

enum ap_status ap_mesh_weights(const struct ap_mesh *m, const struct ap_topology *t,
                               const double *directions, enum ap_scheme s, double beta,
                               double kappa, double *alpha, double *beta_max, double *beta_eff,
                               int *negative, struct ap_error *err)
{
    size_t nh = (size_t)t->ring_start[t->nv] + 1;
    struct ap_mesh_terms terms = {alpha, NULL, beta_max};
    enum ap_status st;

    if ((int)s < 0 || s >= AP_SCHEME_COUNT)
        return ap_error_set(err, AP_EINVAL, -1, "scheme: unknown scheme %d", (int)s);
    /* alpha doubles as A: ring_combine reads A[k] before writing alpha[k]. */
    if (ap_scheme_uses_stretch(s)) {
        terms.B = malloc(nh * sizeof *terms.B);
        if (!terms.B)
            return ap_error_set(err, AP_ENOMEM, -1, "out of memory for the stretch terms");
    }
    st = ap_mesh_terms(m, t, directions, s, false, NULL, &terms, err);
    if (st == AP_OK)
        st = ap_mesh_combine(t, s, beta, kappa, &terms, NULL, alpha, beta_eff, negative, err);
    free(terms.B);
    return st;
}

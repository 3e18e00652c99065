/*
 * weights.h -- the convex-combination weights α of every scheme, β_max and
 * β_eff [G §2.2-3.2], [N].
 */
#ifndef AP_WEIGHTS_H
#define AP_WEIGHTS_H

#include "ap.h"
#include "exec.h"
#include "topology.h"

/* One interior vertex's ring, as the weights kernel sees it. */
struct ap_ring {
    int n;            /* valence, >= 3 */
    const double *xc; /* centre x̄, 3 doubles */
    const double *x;  /* 3n: x_0..x_{n-1}, counter-clockwise */
    const double *h;  /* 3n: 3D direction on ring triangle t_k, or NULL */
};

/* Scratch a caller provides for rings up to valence cap (no allocation in
 * the per-vertex kernel). */
struct ap_ring_work {
    int cap;
    double *buf; /* AP_RING_WORK_DOUBLES(cap) doubles */
};
#define AP_RING_WORK_DOUBLES(cap) (12 * (size_t)(cap) + 8)

/* Per-vertex output of the kernel. */
struct ap_ring_weights {
    double *alpha;   /* n, sums to 1 */
    double beta_max; /* +inf when unbounded (or no field) */
    double beta_eff; /* the β that entered the weights */
};

/* Computes α for one ring under scheme s with β and κ. Fails with AP_EPOLAR
 * when the polar map has a scaled sector angle >= π (no Floater stencil),
 * AP_ESOLVE never. Pure and start-independent. */
enum ap_status ap_ring_weights(const struct ap_ring *r, enum ap_scheme s, double beta, double kappa,
                               struct ap_ring_work *w, struct ap_ring_weights *out);

/* True for the schemes whose weights have a stretch term B (their α
 * depends on β): anisotropic, clamped, conservative. */
bool ap_scheme_uses_stretch(enum ap_scheme s);

/* The β-independent terms of every interior ring, aligned with
 * t->ring_vert: α = (A + β_eff B) / Σ (A + β_eff B). A is A_iso for the
 * Floater-based schemes, Σ_k μ^k for floater1997, ones for uniform; B is
 * A_stretch (anisotropic, clamped) or A_cons (conservative) and NULL for the
 * others. beta_max has nv entries (NaN on the boundary). */
struct ap_mesh_terms {
    double *A, *B, *beta_max;
};

/* Fills *out (arrays the caller sized: ring_start[nv] entries, nv for
 * beta_max) for scheme s. field_only: A already holds this mesh's terms and
 * only the direction field changed, so a stretch scheme recomputes just B
 * and β_max. Chunks of vertices run on ex (NULL: serial). Fails like
 * ap_mesh_weights(), naming the lowest failing vertex. */
enum ap_status ap_mesh_terms(const struct ap_mesh *m, const struct ap_topology *t,
                             const double *directions, enum ap_scheme s, bool field_only,
                             const struct ap_exec *ex, struct ap_mesh_terms *out,
                             struct ap_error *err);

/* α and β_eff at β and κ from the terms; *negative as in ap_mesh_weights().
 * Fails only with AP_ENOMEM. */
enum ap_status ap_mesh_combine(const struct ap_topology *t, enum ap_scheme s, double beta,
                               double kappa, const struct ap_mesh_terms *terms,
                               const struct ap_exec *ex, double *alpha, double *beta_eff,
                               int *negative, struct ap_error *err);

/* Weights for the whole mesh (terms, then combine, serial): alpha[j] aligned with t->ring_vert[j] for
 * interior vertices (entries of boundary vertices untouched), beta_max[v] and
 * beta_eff[v] for every v (NaN on the boundary). directions may be NULL. Sets
 * *negative to the number of interior vertices with some α <= 0. */
enum ap_status ap_mesh_weights(const struct ap_mesh *m, const struct ap_topology *t,
                               const double *directions, enum ap_scheme s, double beta,
                               double kappa, double *alpha, double *beta_max, double *beta_eff,
                               int *negative, struct ap_error *err);

#endif

/*
 * weights.h -- the convex-combination weights α of every scheme, β_max and
 * β_eff [G §2.2-3.2], [N].
 */
#ifndef AP_WEIGHTS_H
#define AP_WEIGHTS_H

#include "ap.h"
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

/* Weights for the whole mesh: alpha[j] aligned with t->ring_vert[j] for
 * interior vertices (entries of boundary vertices untouched), beta_max[v] and
 * beta_eff[v] for every v (NaN on the boundary). directions may be NULL. Sets
 * *negative to the number of interior vertices with some α <= 0. */
enum ap_status ap_mesh_weights(const struct ap_mesh *m, const struct ap_topology *t,
                               const double *directions, enum ap_scheme s, double beta,
                               double kappa, double *alpha, double *beta_max, double *beta_eff,
                               int *negative, struct ap_error *err);

#endif

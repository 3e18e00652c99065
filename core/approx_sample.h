/*
 * approx_sample.h -- the sample points of core/approx.c: stratified along a
 * cumulative weight over a surface's triangles (slots), low-discrepancy
 * inside each triangle. Internal to core/approx.c.
 */
#ifndef AP_APPROX_SAMPLE_H
#define AP_APPROX_SAMPLE_H

#include <stdint.h>

/* Groups of `group` consecutive slots (the last may be shorter), weighted:
 * lambda_k = cum[k] - cum[k-1] >= 0. cum NULL: one slot per group and the
 * weights are the areas (plain area-uniform sampling). */
struct ap_importance {
    int group, ngroups;
    double *cum;
};

/* n points along the weights. Point k (in turn, k = 0 .. n-1) lies in
 * stratum [k, k+1) Lambda/n of the cumulative weight, at a seeded offset;
 * the offset picks the group, then (by area) the slot in it; inside the
 * slot the slot's points are a seeded shift of the R2 sequence. */
struct ap_sampler {
    const struct ap_importance *imp;
    const double *area; /* per slot: cumulative area */
    int nslots, n;
    double step; /* Lambda / n */
    uint64_t seed;
    int group, slot, rank;
    double shift[2];
};

void ap_sampler_init(struct ap_sampler *sp, const struct ap_importance *imp, const double *area,
                     int nslots, int n, uint64_t seed);

/* Point k: its slot, its place (x, y) in the unit triangle (x, y >= 0,
 * x + y <= 1; the point is corner0 + x (corner1 - corner0) + y (corner2 -
 * corner0)), and *w the area it stands for (Σ w estimates the area: the
 * sum of w f estimates ∫ f dA without bias). */
int ap_sampler_next(struct ap_sampler *sp, int k, double *x, double *y, double *w);

/* SplitMix64 (Steele, Lea, Flood, OOPSLA 2014): a stateless hash, so every
 * sample is reproducible on its own. */
uint64_t ap_mix64(uint64_t z);

#endif

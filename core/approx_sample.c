/*
 * approx_sample.c -- stratified, importance-weighted sample points on a
 * triangulated surface (for core/approx.c).
 *
 * [C77] W. G. Cochran, "Sampling Techniques", 3rd ed. (1977), §5 and §8:
 *       stratified sampling, one point per stratum of equal weight, and
 *       unequal selection probabilities with weights 1/p (Horvitz-Thompson).
 * [R18] M. Roberts, "The unreasonable effectiveness of quasirandom
 *       sequences" (2018): the R2 sequence frac(s + i (1/g, 1/g²)), g the
 *       plastic number, with a random shift s (Cranley-Patterson).
 *
 * lambda_k   weight of group k (cum[k] - cum[k-1])      [C77] size measure
 * Lambda     their sum; step = Lambda / n, one stratum
 * w          area a point stands for: A_k / lambda_k * step
 *
 * A group is chosen with probability lambda_k / Lambda per stratum and a slot
 * in it with probability area / A_k, so a point in slot s has density
 * lambda_k / (A_k Lambda) per unit area and w = 1/(n density) makes Σ w f an
 * unbiased estimate of ∫ f dA for any weights that are positive wherever f
 * is not zero. Good weights (close to f) make it far less noisy.
 */
#include "core/approx_sample.h"

#include <math.h>
#include <stddef.h>

uint64_t ap_mix64(uint64_t z)
{
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static double unit(uint64_t h)
{
    return (double)(h >> 11) * (1.0 / 9007199254740992.0);
}

static double weight_upto(const struct ap_sampler *sp, int k)
{
    return sp->imp->cum ? sp->imp->cum[k] : sp->area[k];
}

void ap_sampler_init(struct ap_sampler *sp, const struct ap_importance *imp, const double *area,
                     int nslots, int n, uint64_t seed)
{
    *sp = (struct ap_sampler){imp, area, nslots, n, 0.0, seed, 0, 0, -1, {0.0, 0.0}};
    int ng = imp->cum ? imp->ngroups : nslots;
    sp->step = weight_upto(sp, ng - 1) / n;
}

/* The slot's R2 points restart, with the slot's own shift. */
static void enter_slot(struct ap_sampler *sp, int s)
{
    uint64_t h = ap_mix64(sp->seed ^ ap_mix64(~(uint64_t)s));
    sp->shift[0] = unit(h);
    sp->shift[1] = unit(ap_mix64(h));
    sp->rank = 0;
    sp->slot = s;
}

int ap_sampler_next(struct ap_sampler *sp, int k, double *x, double *y, double *w)
{
    const double g = 1.32471795724474602596, a1 = 1.0 / g, a2 = 1.0 / (g * g);
    int per = sp->imp->cum ? sp->imp->group : 1, ng = sp->imp->cum ? sp->imp->ngroups : sp->nslots;
    double at = (k + unit(ap_mix64(sp->seed ^ ap_mix64((uint64_t)k)))) * sp->step;
    while (sp->group < ng - 1 && weight_upto(sp, sp->group) <= at)
        sp->group++;
    double lo = sp->group > 0 ? weight_upto(sp, sp->group - 1) : 0.0,
           lambda = weight_upto(sp, sp->group) - lo;
    int s0 = sp->group * per, s1 = s0 + per < sp->nslots ? s0 + per : sp->nslots;
    double a0 = s0 > 0 ? sp->area[s0 - 1] : 0.0, a1s = sp->area[s1 - 1];
    double phi = lambda > 0.0 ? (at - lo) / lambda : 0.5, target = a0 + phi * (a1s - a0);
    int s = sp->slot > s0 ? sp->slot : s0;
    while (s < s1 - 1 && sp->area[s] <= target)
        s++;
    if (s != sp->slot)
        enter_slot(sp, s);
    double a = sp->shift[0] + sp->rank * a1, b = sp->shift[1] + sp->rank * a2;
    sp->rank++;
    a -= floor(a);
    b -= floor(b);
    if (a + b > 1.0) { /* fold the square's upper half onto the lower */
        a = 1.0 - a;
        b = 1.0 - b;
    }
    *x = a;
    *y = b;
    *w = lambda > 0.0 ? (a1s - a0) / lambda * sp->step : 0.0;
    return s;
}

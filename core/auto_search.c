/*
 * auto_search.c -- the bounded search behind `beta: "auto"`.
 *
 * [K53] J. Kiefer, "Sequential minimax search for a maximum", Proc. AMS 4
 *       (1953): golden-section search, one new evaluation per step, the
 *       bracket shrinking by 1/φ = 0.618 each time.
 * [G]   I. Guskov, §3.2: the clamped scheme uses β_eff = min(β, κ β_max).
 *
 * Why this shape. The forward RMS as a function of β is flat near β = 0
 * (the isotropic map), changes over a few decades, and is flat again once
 * every vertex is clamped (β >= κ β_max everywhere), so the natural variable
 * is log β and a coarse scan over a few decades finds the basin; golden
 * section then narrows it with one evaluation per step. The field's region
 * (quantile Q) matters less once β is right, so it is tried last, at the
 * chosen β. β = 0 is always a candidate, evaluated exactly, so the result is
 * never worse than the isotropic map. Only the two decisive evaluations are
 * exact; the rest may be coarse (looser solve, fewer samples), since they
 * are only compared with each other.
 */
#include "core/auto_search.h"

#include <math.h>
#include <string.h>

void ap_auto_config_init(struct ap_auto_config *c)
{
    memset(c, 0, sizeof *c);
    c->beta_lo = 1.0;
    c->beta_hi = 1000.0;
    c->scan = 4;
    c->golden = 2;
    c->quantile = 0.8;
    c->ramp = 0.05;
    c->nalt = 1; /* 0.7 as a second one never won on the benchmark (docs/auto.md) */
    c->alt_quantile[0] = 0.9;
    c->alt_quantile[1] = 0.7;
}

struct search {
    const struct ap_auto_ops *ops;
    struct ap_auto_trace *trace;
    struct ap_auto_point best; /* best coarse point so far */
    double best_rms;
    struct ap_error *err;
};

static enum ap_status eval(struct search *s, struct ap_auto_point p, bool coarse, double *rms)
{
    enum ap_status st = s->ops->evaluate(s->ops->ctx, &p, coarse, rms, s->err);
    if (st != AP_OK)
        return st;
    if (!isfinite(*rms))
        *rms = INFINITY; /* a failed grid never wins */
    if (s->trace->n < AP_AUTO_MAX_EVALS)
        s->trace->e[s->trace->n++] = (struct ap_auto_eval){p, coarse, *rms};
    if (coarse && *rms < s->best_rms) {
        s->best = p;
        s->best_rms = *rms;
    }
    return AP_OK;
}

static enum ap_status check_config(const struct ap_auto_config *c, struct ap_error *err)
{
    if (!(c->beta_lo > 0.0 && c->beta_hi > c->beta_lo && isfinite(c->beta_hi)))
        return ap_error_set(err, AP_EINVAL, -1, "auto: need 0 < beta_lo < beta_hi, got %g, %g",
                            c->beta_lo, c->beta_hi);
    if (c->scan < 2 || c->golden < 0 || c->nalt < 0 || c->nalt > AP_AUTO_ALT_MAX)
        return ap_error_set(err, AP_EINVAL, -1, "auto: scan %d (>= 2), golden %d, alternatives %d",
                            c->scan, c->golden, c->nalt);
    if (2 + c->scan + c->golden + c->nalt > AP_AUTO_MAX_EVALS)
        return ap_error_set(err, AP_EINVAL, -1, "auto: more than %d evaluations",
                            AP_AUTO_MAX_EVALS);
    return AP_OK;
}

/* Golden section on t = log β over the bracket [a, b] around the best point
 * so far, x (f(x) = fx), with `steps` new evaluations: each goes into the
 * larger of [a, x] and [x, b] at the golden fraction 0.382 from x; the
 * bracket then shrinks to the side that holds the lower of the two. */
static enum ap_status golden(struct search *s, struct ap_auto_point p, double a, double b, double x,
                             double fx, int steps)
{
    const double c = 0.38196601125010515180; /* 2 - φ */
    while (steps-- > 0) {
        double u = b - x > x - a ? x + c * (b - x) : x - c * (x - a), fu;
        p.beta = exp(u);
        enum ap_status st = eval(s, p, true, &fu);
        if (st != AP_OK)
            return st;
        if (fu < fx) {
            if (u > x)
                a = x;
            else
                b = x;
            x = u;
            fx = fu;
        } else if (u > x) {
            b = u;
        } else {
            a = u;
        }
    }
    return AP_OK;
}

/* Stages 2 and 3: the scan in log β, then golden section around its best. */
static enum ap_status search_beta(struct search *s, const struct ap_auto_config *c)
{
    struct ap_auto_point p = {0.0, c->quantile, c->ramp};
    double lo = log(c->beta_lo), step = (log(c->beta_hi) - lo) / (c->scan - 1);
    double f[AP_AUTO_MAX_EVALS];
    int k_best = 0;
    for (int k = 0; k < c->scan; k++) {
        p.beta = exp(lo + k * step);
        enum ap_status st = eval(s, p, true, &f[k]);
        if (st != AP_OK)
            return st;
        if (f[k] < f[k_best])
            k_best = k;
    }
    /* bracket: the neighbours of the best; at an end, half a step beyond */
    double t = lo + k_best * step;
    double a = k_best > 0 ? t - step : t - 0.5 * step;
    double b = k_best + 1 < c->scan ? t + step : t + 0.5 * step;
    return golden(s, p, a, b, t, f[k_best], c->golden);
}

enum ap_status ap_auto_search(const struct ap_auto_ops *ops, const struct ap_auto_config *c,
                              struct ap_auto_point *best, double *best_rms,
                              struct ap_auto_trace *trace, struct ap_error *err)
{
    struct ap_auto_trace local;
    struct search s = {ops, trace ? trace : &local, {0.0, c->quantile, c->ramp}, INFINITY, err};
    enum ap_status st = check_config(c, err);
    if (st != AP_OK)
        return st;
    s.trace->n = 0;
    double iso;
    struct ap_auto_point zero = {0.0, c->quantile, c->ramp};
    st = eval(&s, zero, false, &iso);
    if (st == AP_OK)
        st = search_beta(&s, c);
    for (int q = 0; st == AP_OK && q < c->nalt; q++) {
        struct ap_auto_point p = s.best;
        double rms;
        p.quantile = c->alt_quantile[q];
        st = eval(&s, p, true, &rms);
    }
    if (st != AP_OK)
        return st;
    double final_rms;
    st = eval(&s, s.best, false, &final_rms);
    if (st != AP_OK)
        return st;
    if (final_rms < iso) {
        *best = s.best;
        *best_rms = final_rms;
    } else {
        *best = zero;
        *best_rms = iso;
    }
    return AP_OK;
}

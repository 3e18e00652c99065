/*
 * stats.c -- summaries of per-vertex β_max and β_eff [G §3.2], [N] "The
 * scale of β" (users need the β_max statistics to choose β).
 *
 * count      finite values; NaN (boundary vertices) and -inf are skipped
 * unbounded  +inf values (β_max of a vertex with no negative stretch term)
 * median     of the finite values (mean of the two middle ones for an even
 *            count), by selection on the scratch copy: O(n) expected
 * histogram  HIST_BINS bins between the finite min and max, each described
 *            by its upper edge; a value x falls in the first bin whose upper
 *            edge is >= x. Log-spaced when 0 < min < max (β spans decades),
 *            linear when min <= 0, a single bin when min == max.
 */
#include "core/stats.h"

#include <math.h>

#define HIST_BINS 12

static void swap(double *a, double *b)
{
    double t = *a;
    *a = *b;
    *b = t;
}

/* Rearranges x[0..n-1] so that x[k] is the k-th smallest, everything before
 * it <= x[k] and everything after >= x[k] (Hoare's selection). */
static void select_kth(double *x, int n, int k)
{
    int lo = 0, hi = n - 1;
    while (lo < hi) {
        int mid = lo + (hi - lo) / 2;
        /* median of three as pivot */
        if (x[mid] < x[lo])
            swap(&x[mid], &x[lo]);
        if (x[hi] < x[lo])
            swap(&x[hi], &x[lo]);
        if (x[hi] < x[mid])
            swap(&x[hi], &x[mid]);
        double pivot = x[mid];
        int i = lo, j = hi;
        while (i <= j) {
            while (x[i] < pivot)
                i++;
            while (x[j] > pivot)
                j--;
            if (i <= j) {
                swap(&x[i], &x[j]);
                i++;
                j--;
            }
        }
        if (k <= j)
            hi = j;
        else if (k >= i)
            lo = i;
        else
            return;
    }
}

void ap_stats_compute(const double *values, int n, double *scratch, struct ap_stats *s)
{
    double sum = 0.0, lo = INFINITY, hi = -INFINITY;
    int m = 0;

    s->count = 0;
    s->min = s->median = s->mean = s->max = NAN;
    s->unbounded = 0;
    s->clamped = 0;
    s->nbins = 0;
    for (int b = 0; b < AP_HIST_BINS_MAX; b++) {
        s->bin_upper[b] = 0.0;
        s->bin_count[b] = 0;
    }

    for (int i = 0; i < n; i++) {
        double x = values[i];
        if (isfinite(x)) {
            scratch[m++] = x;
            sum += x;
            lo = fmin(lo, x);
            hi = fmax(hi, x);
        } else if (x == INFINITY) {
            s->unbounded++;
        }
    }
    s->count = m;
    if (m == 0)
        return;
    s->min = lo;
    s->max = hi;
    s->mean = sum / m;

    int k = m / 2;
    select_kth(scratch, m, k);
    if (m % 2 == 1) {
        s->median = scratch[k];
    } else {
        double below = scratch[0]; /* the largest of scratch[0..k-1] */
        for (int i = 1; i < k; i++)
            below = fmax(below, scratch[i]);
        s->median = 0.5 * (below + scratch[k]);
    }

    if (lo == hi) {
        s->nbins = 1;
        s->bin_upper[0] = hi;
        s->bin_count[0] = m;
        return;
    }
    bool logspace = lo > 0.0;
    double span = logspace ? log(hi) - log(lo) : hi - lo; /* hi / lo may overflow */
    s->nbins = HIST_BINS;
    for (int b = 0; b < HIST_BINS; b++) {
        double f = (double)(b + 1) / HIST_BINS;
        s->bin_upper[b] = logspace ? exp(log(lo) + f * span) : lo + f * span;
    }
    s->bin_upper[HIST_BINS - 1] = hi; /* exact, so that max falls in the last bin */
    for (int i = 0; i < m; i++) {
        double x = scratch[i];
        double f = logspace ? (log(x) - log(lo)) / span : (x - lo) / span;
        int b = (int)(f * HIST_BINS);
        if (b < 0)
            b = 0;
        if (b > HIST_BINS - 1)
            b = HIST_BINS - 1;
        /* make the rounding of f agree with the stored edges */
        while (b > 0 && x <= s->bin_upper[b - 1])
            b--;
        while (b < HIST_BINS - 1 && x > s->bin_upper[b])
            b++;
        s->bin_count[b]++;
    }
}

/*
 * stats.h -- summaries of per-vertex β_max and β_eff.
 */
#ifndef AP_STATS_H
#define AP_STATS_H

#include "ap.h"

/* Summarizes values[i] for the n entries, skipping NaN (boundary vertices),
 * counting +inf as unbounded. Histogram: log-spaced bins between the finite
 * min and max (up to AP_HIST_BINS_MAX; one bin if min == max or min <= 0
 * makes log spacing impossible, then bins are linear). clamped is left 0.
 * Needs a scratch array of n doubles for the median. */
void ap_stats_compute(const double *values, int n, double *scratch, struct ap_stats *s);

#endif

/*
 * test_stats.c -- β_max / β_eff summaries on small arrays whose statistics
 * are known by hand.
 */
#include "core/stats.h"
#include "tests/support/testlib.h"

#include <math.h>
#include <stdlib.h>

static int bin_total(const struct ap_stats *s)
{
    int t = 0;
    for (int b = 0; b < s->nbins; b++)
        t += s->bin_count[b];
    return t;
}

static void test_odd_count(void)
{
    double x[] = {5, 1, 4, 2, 3}, scratch[5];
    struct ap_stats s;
    ap_stats_compute(x, 5, scratch, &s);
    CHECK(s.count == 5 && s.unbounded == 0, "count %d unbounded %d", s.count, s.unbounded);
    CHECK(s.min == 1 && s.max == 5 && s.median == 3 && s.mean == 3, "%g %g %g %g", s.min, s.median,
          s.mean, s.max);
    CHECK(bin_total(&s) == 5, "bins hold %d", bin_total(&s));
    CHECK(x[0] == 5 && x[4] == 3, "input modified");
}

static void test_even_count_nan_inf(void)
{
    double x[] = {NAN, 8, INFINITY, 2, 6, NAN, 4, INFINITY, INFINITY}, scratch[9];
    struct ap_stats s;
    ap_stats_compute(x, 9, scratch, &s);
    CHECK(s.count == 4, "count %d", s.count);
    CHECK(s.unbounded == 3, "unbounded %d", s.unbounded);
    CHECK(s.median == 5, "median of 2,4,6,8 is 5, got %g", s.median);
    CHECK(s.mean == 5 && s.min == 2 && s.max == 8, "mean %g min %g max %g", s.mean, s.min, s.max);
    CHECK(s.clamped == 0, "clamped %d", s.clamped);
    CHECK(bin_total(&s) == 4, "bins hold %d", bin_total(&s));
}

static void test_log_histogram(void)
{
    /* 1 .. 1e6 in decades: log-spaced bins put one value per two bins */
    double x[7], scratch[7];
    for (int i = 0; i < 7; i++)
        x[i] = pow(10.0, i);
    struct ap_stats s;
    ap_stats_compute(x, 7, scratch, &s);
    CHECK(s.nbins >= 2 && s.nbins <= AP_HIST_BINS_MAX, "nbins %d", s.nbins);
    CHECK(bin_total(&s) == 7, "bins hold %d", bin_total(&s));
    CHECK(s.bin_upper[s.nbins - 1] == 1e6, "last upper edge %g", s.bin_upper[s.nbins - 1]);
    for (int b = 1; b < s.nbins; b++) {
        CHECK(s.bin_upper[b] > s.bin_upper[b - 1], "edges not increasing at %d", b);
        /* log spacing: constant ratio between edges */
        if (b >= 2)
            CHECK(fabs(s.bin_upper[b] / s.bin_upper[b - 1] -
                       s.bin_upper[b - 1] / s.bin_upper[b - 2]) < 1e-9 * s.bin_upper[b],
                  "edges not log-spaced at %d", b);
    }
    /* each value is in the first bin whose upper edge is >= it */
    for (int i = 0; i < 7; i++) {
        int b = 0;
        while (x[i] > s.bin_upper[b])
            b++;
        CHECK(s.bin_count[b] >= 1, "value %g not in bin %d", x[i], b);
    }
    CHECK(s.median == 1000, "median %g", s.median);
}

static void test_all_equal_and_nonpositive(void)
{
    double x[] = {2.5, 2.5, 2.5}, scratch[4];
    struct ap_stats s;
    ap_stats_compute(x, 3, scratch, &s);
    CHECK(s.nbins == 1 && s.bin_count[0] == 3 && s.bin_upper[0] == 2.5, "nbins %d", s.nbins);
    CHECK(s.median == 2.5, "median %g", s.median);

    double y[] = {0, -1, 3, 1}, sy[4];
    ap_stats_compute(y, 4, sy, &s);
    CHECK(s.nbins >= 1 && bin_total(&s) == 4, "nbins %d total %d", s.nbins, bin_total(&s));
    for (int b = 0; b < s.nbins; b++)
        CHECK(isfinite(s.bin_upper[b]), "edge %d not finite", b);
    CHECK(s.median == 0.5 && s.min == -1, "median %g", s.median);
}

static void test_empty(void)
{
    double x[] = {NAN, INFINITY}, scratch[2];
    struct ap_stats s;
    ap_stats_compute(x, 2, scratch, &s);
    CHECK(s.count == 0 && s.unbounded == 1 && s.nbins == 0, "count %d", s.count);
    CHECK(isnan(s.min) && isnan(s.median) && isnan(s.mean) && isnan(s.max), "not NaN");
}

/* A span wider than the double range (hi / lo overflows): finite, increasing
 * edges, the extremes in the first and last bins. */
static void test_log_histogram_wide(void)
{
    double x[] = {1e-300, 1.0, 1e300}, scratch[3];
    struct ap_stats s;
    ap_stats_compute(x, 3, scratch, &s);
    CHECK(s.nbins > 1 && bin_total(&s) == 3, "nbins %d total %d", s.nbins, bin_total(&s));
    for (int b = 0; b < s.nbins; b++) {
        CHECK(isfinite(s.bin_upper[b]), "edge %d is %g", b, s.bin_upper[b]);
        CHECK(b == 0 || s.bin_upper[b] > s.bin_upper[b - 1], "edges not increasing at %d", b);
    }
    CHECK(s.bin_count[0] == 1 && s.bin_count[s.nbins - 1] == 1, "first %d last %d", s.bin_count[0],
          s.bin_count[s.nbins - 1]);
    CHECK(x[0] <= s.bin_upper[0] && s.bin_upper[s.nbins - 1] == 1e300, "edges %g .. %g",
          s.bin_upper[0], s.bin_upper[s.nbins - 1]);
}

static void test_median_large_random(void)
{
    /* a permutation of 0..n-1: the median is known whatever the order */
    enum { N = 10001 };
    double *x = malloc(N * sizeof *x), *scratch = malloc(N * sizeof *scratch);
    for (int i = 0; i < N; i++)
        x[i] = i;
    unsigned long long r = 12345;
    for (int i = N - 1; i > 0; i--) {
        r = r * 6364136223846793005ULL + 1442695040888963407ULL;
        int j = (int)((r >> 33) % (unsigned long long)(i + 1));
        double t = x[i];
        x[i] = x[j];
        x[j] = t;
    }
    struct ap_stats s;
    ap_stats_compute(x, N, scratch, &s);
    CHECK(s.median == (N - 1) / 2, "median %g", s.median);
    ap_stats_compute(x, N - 1, scratch, &s); /* even count: drops one value */
    double kept_mid;
    {
        /* median of all but the last element, by counting */
        double drop = x[N - 1];
        double lo = (N - 2) / 2, hi = (N - 2) / 2 + 1; /* of 0..N-1 minus drop */
        if (drop <= lo) {
            lo++;
            hi++;
        } else if (drop <= hi) {
            hi++;
        }
        kept_mid = 0.5 * (lo + hi);
    }
    CHECK(s.median == kept_mid, "median %g, expected %g", s.median, kept_mid);
    CHECK(bin_total(&s) == N - 1, "bins hold %d", bin_total(&s));
    free(x);
    free(scratch);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"odd count: min, median, mean, max", test_odd_count},
        {"even count: median of the two middle; NaN skipped, inf unbounded",
         test_even_count_nan_inf},
        {"log-spaced histogram: counts sum to the finite count", test_log_histogram},
        {"log-spaced histogram over 600 decades stays finite", test_log_histogram_wide},
        {"all equal: one bin; nonpositive min: linear bins", test_all_equal_and_nonpositive},
        {"no finite value: NaN summaries, no bins", test_empty},
        {"median by selection on a shuffled range", test_median_large_random},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

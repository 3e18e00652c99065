/*
 * bench_clock.h -- what the codec benchmarks time with: the process's CPU
 * time (one thread; other load on a shared machine disturbs it far less
 * than the wall clock) and the median of a few runs.
 */
#ifndef TEST_BENCH_CLOCK_H
#define TEST_BENCH_CLOCK_H

/* CPU time of this process, in milliseconds. */
double bench_cpu_ms(void);
/* The median of v[0..n) (n >= 1); sorts v. */
double bench_median(double *v, int n);

#endif

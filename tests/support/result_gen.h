/*
 * result_gen.h -- a synthetic parameterization result for the benchmarks
 * of the writers (the document codecs, gzip): the arrays a real result of
 * that size holds, filled with seeded uniform values, so its JSON has the
 * size and the digits of a real one without running the solver.
 */
#ifndef TEST_RESULT_GEN_H
#define TEST_RESULT_GEN_H

#include <stdint.h>

#include "core/ap.h"

/* nv vertices (2 nv faces), uv, beta_max and beta_eff per vertex, and a
 * rows x cols grid. Returns 0, or -1 when out of memory (r then holds
 * nothing). Free with test_result_synthetic_free. */
int test_result_synthetic(int nv, int rows, int cols, uint64_t seed, struct ap_result *r);
void test_result_synthetic_free(struct ap_result *r);

#endif

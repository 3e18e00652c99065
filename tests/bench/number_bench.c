/*
 * number_bench.c -- how fast api_buf_number prints, and how long the
 * result document of a 1M-vertex job takes to write.
 *
 *   number_bench [RUNS]
 *
 * Prints, for four kinds of doubles (uv-like uniform [0,1), short decimals
 * as read from text meshes, integers, random bits over every exponent), the
 * median ns per number of api_buf_number and of the classic snprintf form
 * ("%.15g", "%.16g", "%.17g" until strtod reads it back), then the median
 * time of api_result_json on a synthetic 1M-vertex result with a 256x256
 * grid, without and with per-vertex arrays, and the document sizes. Times
 * are the process's CPU time (one thread), which other load on a shared
 * machine disturbs far less than the wall clock. Build the same file
 * against another revision's library to compare revisions.
 */
#include "api/result_json.h"
#include "tests/support/mesh_gen.h"
#include "tests/support/bench_clock.h"
#include "tests/support/result_gen.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define COUNT 1000000

static struct test_rng rng = {0x9E3779B97F4A7C15ull};

static uint64_t next_u64(void)
{
    return test_rng_next(&rng);
}

static double uniform(void)
{
    return (double)(next_u64() >> 11) / 9007199254740992.0;
}

static void printf_number(struct api_buf *b, double x)
{
    char s[32];
    int n = 0;
    for (int p = 15; p <= 17; p++) {
        n = snprintf(s, sizeof s, "%.*g", p, x);
        if (strtod(s, NULL) == x)
            break;
    }
    api_buf_append(b, s, (size_t)n);
}

/* Median ns per number over runs, printing xs[0..COUNT) with put into a
 * buffer whose pages are already touched (the printer's cost alone; the
 * document timing below includes the fresh pages). */
static double time_numbers(const double *xs, int runs, void (*put)(struct api_buf *, double))
{
    double t[32];
    struct api_buf b;
    api_buf_init(&b);
    api_buf_reserve(&b, (size_t)COUNT * 26);
    memset(b.data, ' ', b.cap);
    for (int r = 0; r < runs; r++) {
        b.len = 0;
        double t0 = bench_cpu_ms();
        for (int i = 0; i < COUNT; i++) {
            put(&b, xs[i]);
            api_buf_append(&b, ",", 1);
        }
        t[r] = (bench_cpu_ms() - t0) * 1e6 / COUNT;
    }
    api_buf_free(&b);
    return bench_median(t, runs);
}

static void fill(double *xs, int kind)
{
    static const double p10[] = {1, 10, 100, 1e3, 1e4, 1e5, 1e6};
    for (int i = 0; i < COUNT; i++) {
        double x;
        switch (kind) {
        case 0:
            x = uniform();
            break;
        case 1:
            x = (double)((int64_t)(next_u64() % 2000001) - 1000000) / p10[next_u64() % 7];
            break;
        case 2:
            x = (double)(int64_t)(next_u64() % 100000);
            break;
        default:
            do {
                uint64_t u = next_u64();
                memcpy(&x, &u, sizeof x);
            } while (!isfinite(x));
        }
        xs[i] = x;
    }
}

static void time_document(int runs)
{
    struct ap_result r;
    if (test_result_synthetic(1000000, 256, 256, 1, &r) != 0) {
        fprintf(stderr, "number_bench: out of memory\n");
        exit(1);
    }
    for (int per_vertex = 0; per_vertex <= 1; per_vertex++) {
        double t[32];
        size_t len = 0;
        for (int k = 0; k < runs; k++) {
            struct api_buf b;
            api_buf_init(&b);
            double t0 = bench_cpu_ms();
            api_result_json(&(struct api_document){.res = &r, .per_vertex = per_vertex}, &b);
            t[k] = bench_cpu_ms() - t0;
            len = b.len;
            api_buf_free(&b);
        }
        printf("api_result_json 1M vertices, grid 256x256%s: %.1f ms median (%.1f MB)\n",
               per_vertex ? ", per_vertex" : "", bench_median(t, runs), (double)len / 1e6);
    }
    test_result_synthetic_free(&r);
}

int main(int argc, char **argv)
{
    int runs = argc > 1 ? atoi(argv[1]) : 7;
    if (runs < 1 || runs > 32)
        runs = 7;
    static const char *const kinds[] = {"uniform [0,1)", "short decimals", "integers",
                                        "random bits"};
    double *xs = malloc(sizeof(double) * COUNT);
    if (!xs)
        return 1;
    printf("ns per number, median of %d runs of %d numbers\n", runs, COUNT);
    printf("%-16s %14s %14s %8s\n", "kind", "api_buf_number", "snprintf loop", "ratio");
    for (int k = 0; k < 4; k++) {
        fill(xs, k);
        double fast = time_numbers(xs, runs, api_buf_number);
        double slow = time_numbers(xs, runs, printf_number);
        printf("%-16s %14.1f %14.1f %8.1f\n", kinds[k], fast, slow, slow / fast);
    }
    free(xs);
    time_document(runs);
    return 0;
}

/*
 * bench_approx.c -- the approximation figures (core/approx.c, issue 10 §1):
 * their cost next to the solve they measure, and their stability.
 *
 *   bench_approx cost MESH.obj N [RUNS]  CPU time of the solve
 *       (ap_parameterize: clamped, radial field, β 10, N x N grid), of the
 *       reference build and of one full measurement, medians of RUNS (5),
 *       all in this one run: one table row (tests/bench/approx.sh heads it)
 *   bench_approx accuracy MESH.obj ...  per mesh and grid 16, 32, 64, 256
 *       (isotropic map): over 16 seeds at the default count, the relative
 *       standard deviation of the forward and back RMS and the offset of
 *       their mean from a dense estimate (16x the points), in %;
 *       BENCH_LEVELS=k adds the columns for half, a quarter ... the count
 *
 * CPU time (CLOCK_PROCESS_CPUTIME_ID) with one BLAS thread and the binaries'
 * memory settings: the machine is shared, wall time says little.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/ap.h"
#include "core/approx.h"
#include "platform/blas_threads.h"
#include "platform/process_tuning.h"
#include "tests/support/bench_clock.h"
#include "tests/support/mesh_gen.h"
#include "tests/support/mesh_load.h"

enum { MAX_RUNS = 31 };

/* One solve and its measurement, timed stage by stage (ms of CPU). */
static int cost_once(const struct ap_mesh *m, const double *dirs, int grid, double t[3],
                     struct ap_approx *a)
{
    struct ap_options o;
    struct ap_result res;
    struct ap_error err = {0};
    struct ap_approx_ref *ref = NULL;
    ap_options_init(&o);
    o.directions = dirs;
    o.beta = 10.0;
    o.grid_rows = o.grid_cols = grid;
    double t0 = bench_cpu_ms();
    if (ap_parameterize(m, &o, &res, &err) != AP_OK) {
        fprintf(stderr, "bench_approx: %s\n", err.detail);
        return -1;
    }
    double t1 = bench_cpu_ms();
    enum ap_status st = ap_approx_ref_build(m, AP_APPROX_SAMPLES, AP_APPROX_COARSE_SAMPLES,
                                            AP_APPROX_SEED, &ref, &err);
    double t2 = bench_cpu_ms();
    if (st == AP_OK)
        st = ap_approx_measure(ref, &res.grid, res.uv, AP_APPROX_FULL, a, NULL, &err);
    double t3 = bench_cpu_ms();
    ap_approx_ref_free(ref);
    ap_result_free(&res);
    if (st != AP_OK) {
        fprintf(stderr, "bench_approx: %s\n", err.detail);
        return -1;
    }
    t[0] = t1 - t0;
    t[1] = t2 - t1;
    t[2] = t3 - t2;
    return 0;
}

static int run_cost(const char *path, int grid, int runs)
{
    struct test_mesh tm;
    if (test_mesh_load_obj(path, &tm) != 0) {
        fprintf(stderr, "bench_approx: cannot load %s\n", path);
        return 1;
    }
    double centre[3];
    test_mesh_bbox_centre(&tm, centre);
    double *dirs = test_field_radial(&tm, centre, 1.0);
    struct ap_mesh m = test_mesh_view(&tm);
    double t[3][MAX_RUNS];
    struct ap_approx a = {0};
    int rc = 0;
    for (int r = 0; r < runs && rc == 0; r++) {
        double tr[3] = {0, 0, 0};
        rc = cost_once(&m, dirs, grid, tr, &a);
        for (int k = 0; k < 3; k++)
            t[k][r] = tr[k];
    }
    if (rc == 0) {
        double solve = bench_median(t[0], runs), ref = bench_median(t[1], runs),
               meas = bench_median(t[2], runs);
        printf("| %d | %d | %dx%d | %.2f | %.2f | %.2f | %.4f | %.4g | %.4g |\n", m.nv, m.nf, grid,
               grid, solve, ref, meas, (ref + meas) / solve, a.rms, a.rms_back);
    }
    free(dirs);
    test_mesh_free(&tm);
    return rc;
}

/* One measurement of res with a reference of k points and seed. */
static struct ap_approx measure_k(const struct ap_mesh *m, const struct ap_result *res, int k,
                                  uint64_t seed)
{
    struct ap_approx a = {NAN, NAN, NAN, NAN};
    struct ap_approx_ref *ref = NULL;
    struct ap_error err = {0};
    if (ap_approx_ref_build(m, k, k, seed, &ref, &err) == AP_OK)
        ap_approx_measure(ref, &res->grid, res->uv, AP_APPROX_FULL, &a, NULL, &err);
    ap_approx_ref_free(ref);
    return a;
}

enum { SEEDS = 16, DENSE = 16 };

/* Over SEEDS seeds at k points: the relative standard deviation of the
 * forward and back RMS and the offset of their mean from the dense value. */
static void spread_at(const struct ap_mesh *m, const struct ap_result *res, int k,
                      const struct ap_approx *dense, double out[4])
{
    double f[SEEDS], b[SEEDS], mf = 0, mb = 0, vf = 0, vb = 0;
    for (int s = 0; s < SEEDS; s++) {
        struct ap_approx a = measure_k(m, res, k, 100 + s);
        f[s] = a.rms;
        b[s] = a.rms_back;
        mf += f[s] / SEEDS;
        mb += b[s] / SEEDS;
    }
    for (int s = 0; s < SEEDS; s++) {
        vf += (f[s] - mf) * (f[s] - mf) / (SEEDS - 1);
        vb += (b[s] - mb) * (b[s] - mb) / (SEEDS - 1);
    }
    out[0] = 100 * sqrt(vf) / mf;
    out[1] = 100 * (mf / dense->rms - 1);
    out[2] = 100 * sqrt(vb) / mb;
    out[3] = 100 * (mb / dense->rms_back - 1);
}

/* The row of one mesh and grid: at each count (the default, times 2^-i for
 * i < levels), rsd and offset, forward then back, in %. */
static void accuracy_row(const char *name, const struct ap_mesh *m, int grid, int levels)
{
    struct ap_options o;
    struct ap_result res;
    struct ap_error err = {0};
    ap_options_init(&o);
    o.grid_rows = o.grid_cols = grid;
    if (ap_parameterize(m, &o, &res, &err) != AP_OK) {
        fprintf(stderr, "%s: %s\n", name, err.detail);
        return;
    }
    struct ap_approx dense = measure_k(m, &res, DENSE * AP_APPROX_SAMPLES, 7777);
    printf("| %s | %d | %.4g |", name, grid, dense.rms);
    for (int i = 0; i < levels; i++) {
        double r[4];
        spread_at(m, &res, AP_APPROX_SAMPLES >> i, &dense, r);
        printf(" %.2f / %+.2f | %.2f / %+.2f |", r[0], r[1], r[2], r[3]);
    }
    printf("\n");
    fflush(stdout);
    ap_result_free(&res);
}

static int run_accuracy(int argc, char **argv)
{
    const int grids[] = {16, 32, 64, 256};
    int levels = getenv("BENCH_LEVELS") ? atoi(getenv("BENCH_LEVELS")) : 1;
    for (int i = 0; i < argc; i++) {
        struct test_mesh tm;
        if (test_mesh_load_obj(argv[i], &tm) != 0) {
            fprintf(stderr, "bench_approx: cannot load %s\n", argv[i]);
            return 1;
        }
        struct ap_mesh m = test_mesh_view(&tm);
        const char *name = strrchr(argv[i], '/') ? strrchr(argv[i], '/') + 1 : argv[i];
        for (int gi = 0; gi < 4; gi++)
            accuracy_row(name, &m, grids[gi], levels < 1 ? 1 : levels);
        test_mesh_free(&tm);
    }
    return 0;
}

int main(int argc, char **argv)
{
    platform_tune_memory(argv);    /* as the CLI and the daemon: huge pages, kept heap, */
    platform_blas_single_thread(); /* one BLAS thread (the daemon's setting) */
    if (argc >= 3 && strcmp(argv[1], "accuracy") == 0)
        return run_accuracy(argc - 2, argv + 2);
    if (argc >= 4 && strcmp(argv[1], "cost") == 0) {
        int runs = argc > 4 ? atoi(argv[4]) : 5;
        return run_cost(argv[2], atoi(argv[3]), runs < 1 ? 1 : runs > MAX_RUNS ? MAX_RUNS : runs);
    }
    fprintf(stderr, "usage: bench_approx cost MESH.obj N [RUNS] | accuracy MESH.obj ...\n");
    return 2;
}

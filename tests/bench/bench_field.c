/*
 * bench_field.c -- timing of the direction-field functions (issue 9 §5):
 * smoothing (soft on a full noisy field, hard on a sparse one) and every
 * generator, against the parameterization solve of the same mesh.
 *
 *   bench_field [FACES ...]      default 100000 1000000
 *
 * Meshes: bumpy height-field patches of tests/support/mesh_gen.h with about
 * FACES faces. Each function runs BENCH_FIELD_RUNS times (default 3; 1 at
 * 500k faces and more) and the median wall time is printed, with its ratio
 * to the median time of ap_parameterize's solve stage (res.ms.solve, clamped
 * scheme, unit radial field, β = 1) on the same mesh, measured in the same
 * run. Memory is tuned as in the CLI and the daemon (platform/process_tuning.h).
 * Writes nothing.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "platform/process_tuning.h"
#include "api/exec_pthreads.h"
#include "core/field.h"
#include "tests/support/mesh_gen.h"

static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return 1e3 * (double)t.tv_sec + 1e-6 * (double)t.tv_nsec;
}

static int compare_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof(double), compare_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct input {
    struct ap_mesh m;
    const double *noisy, *sparse;
    const unsigned char *given;
    double *out;
    const struct ap_exec *exec; /* the CLI's: every CPU, for smoothing and solve alike */
};

enum task { SMOOTH_SOFT, SMOOTH_HARD, GEN_FIRST };

static const char *task_name(int t)
{
    static char name[64];
    if (t == SMOOTH_SOFT)
        return "smooth soft 0.01, all faces";
    if (t == SMOOTH_HARD)
        return "smooth hard, 10% faces";
    snprintf(name, sizeof name, "generate %s", ap_field_kind_name(t - GEN_FIRST));
    return name;
}

/* One run of task t; returns its wall time in ms, or -1 on failure. */
static double run(const struct input *in, int t)
{
    struct ap_error err;
    enum ap_status st;
    double t0 = now_ms();
    if (t == SMOOTH_SOFT || t == SMOOTH_HARD) {
        struct ap_field_report rep;
        st = t == SMOOTH_SOFT
                 ? ap_field_smooth(&in->m, in->noisy, NULL, 0.01, in->exec, in->out, &rep, &err)
                 : ap_field_smooth(&in->m, in->sparse, in->given, NAN, in->exec, in->out, &rep,
                                   &err);
        if (st == AP_OK)
            ap_field_report_free(&rep);
    } else {
        struct ap_field_spec s;
        ap_field_spec_init(&s, (enum ap_field_kind)(t - GEN_FIRST));
        s.point[0] = 1.0;
        s.point[1] = 0.5;
        s.vertex = in->m.nv / 3;
        st = ap_field_generate(&in->m, &s, in->out, NULL, &err);
    }
    double ms = now_ms() - t0;
    if (st != AP_OK) {
        fprintf(stderr, "bench_field: %s failed: %s: %s\n", task_name(t), ap_status_code(st),
                err.detail);
        return -1.0;
    }
    return ms;
}

static double solve_ms(const struct input *in, const double *field)
{
    struct ap_options o;
    struct ap_result res;
    struct ap_error err;
    ap_options_init(&o);
    o.beta = 1.0;
    o.directions = field;
    o.exec = in->exec;
    if (ap_parameterize(&in->m, &o, &res, &err) != AP_OK) {
        fprintf(stderr, "bench_field: ap_parameterize failed: %s\n", err.detail);
        return -1.0;
    }
    double ms = res.ms.solve;
    ap_result_free(&res);
    return ms;
}

static int bench_size(long faces, int runs)
{
    struct test_mesh tm;
    if (test_mesh_bumpy_patch((int)(faces / 2), 1, &tm) != 0)
        return -1;
    int nf = tm.nf;
    double *radial = test_field_radial(&tm, NULL, 1.0);
    double *noisy = malloc(sizeof(double) * 3 * (size_t)nf);
    double *out = malloc(sizeof(double) * 3 * (size_t)nf);
    unsigned char *given = calloc((size_t)nf, 1);
    if (!radial || !noisy || !out || !given)
        return -1;
    struct test_rng r;
    test_rng_seed(&r, 7);
    memcpy(noisy, radial, sizeof(double) * 3 * (size_t)nf);
    for (int f = 0; f < nf; f++) {
        given[f] = f % 10 == 0;
        if (test_rng_uniform(&r) < 0.3)
            for (int k = 0; k < 3; k++)
                noisy[3 * f + k] = test_rng_range(&r, -1.0, 1.0);
    }
    struct api_exec_pthreads ex;
    api_exec_pthreads_init(&ex, 0);
    struct input in = {test_mesh_view(&tm), noisy, radial, given, out, &ex.exec};
    double *t = malloc(sizeof(double) * (size_t)runs);
    for (int i = 0; i < runs; i++)
        t[i] = solve_ms(&in, radial);
    double solve = median(t, runs);
    printf("%-34s %9d %10.1f %8s\n", "parameterization solve (clamped)", nf, solve, "1.00");
    int failed = 0;
    for (int task = 0; task < GEN_FIRST + AP_FIELD_KIND_COUNT; task++) {
        bool ok = true;
        for (int i = 0; i < runs && ok; i++)
            ok = (t[i] = run(&in, task)) >= 0.0;
        if (!ok) {
            failed = 1;
            continue;
        }
        double ms = median(t, runs);
        printf("%-34s %9d %10.1f %8.2f\n", task_name(task), nf, ms, ms / solve);
        fflush(stdout);
    }
    free(t);
    free(radial);
    free(noisy);
    free(out);
    free(given);
    test_mesh_free(&tm);
    return failed ? -1 : 0;
}

int main(int argc, char **argv)
{
    platform_tune_memory(argv); /* the CLI's and the daemon's malloc settings */
    long sizes[8] = {100000, 1000000};
    int n = 2;
    if (argc > 1) {
        n = 0;
        for (int i = 1; i < argc && n < 8; i++)
            sizes[n++] = atol(argv[i]);
    }
    const char *env = getenv("BENCH_FIELD_RUNS");
    int runs = env ? atoi(env) : 3;
    if (runs < 1)
        runs = 1;
    printf("%-34s %9s %10s %8s\n", "median wall time of", "faces", "ms", "/solve");
    int rc = 0;
    for (int i = 0; i < n; i++)
        if (bench_size(sizes[i], sizes[i] >= 500000 ? 1 : runs) != 0)
            rc = 1;
    return rc;
}

/*
 * solver_bench.c -- the solve on real matrices (issue 12 §2): one mesh and
 * its field, clamped weights, every solver path forced in turn, serial and
 * on the pthread executor; then a β sweep through one plan (warm starts)
 * against separate requests.
 *
 *   solver_bench MESH.obj DIRS.txt BETA [PATHS]
 *
 * BETA: a number, or "xF" for F times the median β_max (the bench's
 * choice), or "max" for a β above κ β_max everywhere (every vertex clamped:
 * the most anisotropic matrix). PATHS: letters k (KLU), u (UMFPACK), a (AMG),
 * s (sweep); default "kuas" (KLU skipped above 200k unknowns).
 * Prints one line per run: path, workers, wall ms of the plan and of the
 * run's stages, the run's CPU ms (all threads), Krylov iterations, residual,
 * max |Δuv| against UMFPACK.
 */
#include "api/exec_pthreads.h"
#include "api/mesh_io.h"
#include "platform/process_tuning.h"
#include "tests/support/testlib.h"
#include "core/ap.h"
#include "core/plan.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

/* CPU time of the process (all threads): the load-independent figure on a
 * shared machine. */
static double cpu_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

static double max_diff(const double *a, const double *b, int n)
{
    double d = 0.0;
    for (int i = 0; i < 2 * n; i++)
        d = fmax(d, fabs(a[i] - b[i]));
    return d;
}

static int run_path(const struct ap_mesh *m, struct ap_options o, const char *label,
                    const double *ref, double **uv_out)
{
    struct ap_plan *plan = NULL;
    struct ap_result res;
    struct ap_error err;
    double t0 = now_ms();
    if (ap_plan_create(m, &o, &plan, &err) != AP_OK) {
        fprintf(stderr, "%s: plan: %s\n", label, err.detail);
        return 1;
    }
    double t1 = now_ms(), c1 = cpu_ms();
    if (ap_plan_run(plan, o.beta, &res, &err) != AP_OK) {
        fprintf(stderr, "%s: run: %s\n", label, err.detail);
        ap_plan_free(plan);
        return 1;
    }
    double t2 = now_ms(), c2 = cpu_ms();
    printf("%-8s workers %d  plan %8.1f  weights %7.1f  solve %8.1f  rest %7.1f  run cpu %8.1f  "
           "iters %3d  residual %.2e  max|duv| %s%.2e  [%s]\n",
           label, o.exec ? o.exec->workers : 1, t1 - t0, res.ms.weights, res.ms.solve,
           (t2 - t1) - res.ms.weights - res.ms.solve, c2 - c1, res.solver_iterations, res.residual,
           ref ? "" : "(ref) ", ref ? max_diff(ref, res.uv, m->nv) : 0.0, res.solver_name);
    fflush(stdout);
    if (uv_out) {
        *uv_out = res.uv;
        res.uv = NULL;
    }
    ap_result_free(&res);
    ap_plan_free(plan);
    return 0;
}

/* n values of β around b through one plan vs n separate plans. */
static int sweep(const struct ap_mesh *m, struct ap_options o, double b)
{
    const double f[] = {0.0, 0.25, 0.5, 1.0, 2.0, 4.0};
    int n = (int)(sizeof f / sizeof f[0]);
    struct ap_plan *plan = NULL;
    struct ap_result res;
    struct ap_error err;
    double t0 = now_ms(), c0 = cpu_ms(), worst = 0.0;
    double **uvs = calloc((size_t)n, sizeof *uvs);
    if (ap_plan_create(m, &o, &plan, &err) != AP_OK)
        return 1;
    printf("sweep, one plan:");
    for (int k = 0; k < n; k++) {
        if (ap_plan_run(plan, f[k] * b, &res, &err) != AP_OK)
            return 1;
        printf(" %.3g:%d", f[k] * b, res.solver_iterations);
        uvs[k] = res.uv;
        res.uv = NULL;
        ap_result_free(&res);
    }
    ap_plan_free(plan);
    double t1 = now_ms(), c1 = cpu_ms();
    for (int k = 0; k < n; k++) {
        o.beta = f[k] * b;
        if (ap_parameterize(m, &o, &res, &err) != AP_OK)
            return 1;
        worst = fmax(worst, max_diff(uvs[k], res.uv, m->nv));
        ap_result_free(&res);
        free(uvs[k]);
    }
    double t2 = now_ms(), c2 = cpu_ms();
    printf("\n  %d values: one plan %.1f ms (cpu %.1f), %d separate %.1f ms (cpu %.1f); "
           "ratio %.2f (cpu %.2f), max|duv| plan vs separate %.2e\n",
           n, t1 - t0, c1 - c0, n, t2 - t1, c2 - c1, (t1 - t0) / (t2 - t1), (c1 - c0) / (c2 - c1),
           worst);
    free(uvs);
    return 0;
}

int main(int argc, char **argv)
{
    struct api_mesh mesh;
    struct api_error aerr;
    double *dirs = NULL;
    char *text = NULL;
    size_t len;
    if (argc < 4) {
        fprintf(stderr, "usage: solver_bench MESH.obj DIRS.txt BETA [PATHS]\n");
        return 2;
    }
    platform_tune_memory(argv); /* as the CLI: huge pages, one arena */
    const char *paths = argc > 4 ? argv[4] : "kuas";
    if (!(text = test_read_file(argv[1], &len)) || !api_mesh_read_any(text, len, &mesh, &aerr)) {
        fprintf(stderr, "mesh: %s\n", aerr.detail);
        return 1;
    }
    free(text);
    if (!(text = test_read_file(argv[2], &len)) ||
        !api_directions_read(text, len, mesh.nf, &dirs, &aerr)) {
        fprintf(stderr, "directions: %s\n", aerr.detail);
        return 1;
    }
    free(text);
    struct ap_mesh m = api_mesh_view(&mesh);
    struct ap_options o;
    ap_options_init(&o);
    o.directions = dirs;
    o.grid_rows = o.grid_cols = 256;
    struct api_exec_pthreads ex;
    api_exec_pthreads_init(&ex, 2);

    /* β from the median β_max (a probe run at β = 0). */
    struct ap_result probe;
    struct ap_error err;
    o.solver = AP_SOLVER_UMFPACK;
    if (ap_parameterize(&m, &o, &probe, &err) != AP_OK) {
        fprintf(stderr, "probe: %s\n", err.detail);
        return 1;
    }
    if (argv[3][0] == 'x')
        o.beta = atof(argv[3] + 1) * probe.beta_max_stats.median;
    else if (strcmp(argv[3], "max") == 0)
        o.beta = 10.0 * probe.beta_max_stats.max;
    else
        o.beta = atof(argv[3]);
    printf("mesh %s: %d vertices, %d interior; beta %.4g (median beta_max %.4g)\n", argv[1], m.nv,
           probe.n_interior, o.beta, probe.beta_max_stats.median);
    int big = probe.n_interior > 200000;
    ap_result_free(&probe);

    double *ref = NULL;
    int rc = 0;
    o.solver = AP_SOLVER_UMFPACK;
    if (strchr(paths, 'u') || strchr(paths, 'k') || strchr(paths, 'a'))
        rc |= run_path(&m, o, "umfpack", NULL, &ref);
    if (strchr(paths, 'k') && !big) {
        o.solver = AP_SOLVER_KLU;
        rc |= run_path(&m, o, "klu", ref, NULL);
    }
    if (strchr(paths, 'a')) {
        o.solver = AP_SOLVER_AMG;
        rc |= run_path(&m, o, "amg", ref, NULL);
        o.exec = &ex.exec;
        rc |= run_path(&m, o, "amg", ref, NULL);
        o.exec = NULL;
    }
    if (strchr(paths, 's')) {
        o.solver = AP_SOLVER_AUTO;
        o.exec = &ex.exec;
        rc |= sweep(&m, o, o.beta);
    }
    free(ref);
    free(dirs);
    api_mesh_free(&mesh);
    return rc;
}

/*
 * stage_bench.c -- the whole CLI path cut into stages, each timed on its own
 * (wall and CPU time of the process), so the api/ stages the CLI's
 * timing_ms does not show (reading and parsing the OBJ and the field,
 * formatting and writing the JSON) get their own figures.
 *
 *   stage_bench MESH.obj DIRS.txt BETA [THREADS]
 *
 * THREADS: 0 (default) serial core, N > 0 the pthread executor with N workers.
 * Prints one "stage wall_ms cpu_ms" line per stage and the document's size.
 */
#include "api/buf.h"
#include "api/exec_pthreads.h"
#include "api/mesh_io.h"
#include "api/process_tuning.h"
#include "api/request.h"
#include "core/ap.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double clock_ms(clockid_t c)
{
    struct timespec ts;
    clock_gettime(c, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

struct stamp {
    double wall, cpu;
};

static struct stamp now(void)
{
    struct stamp s = {clock_ms(CLOCK_MONOTONIC), clock_ms(CLOCK_PROCESS_CPUTIME_ID)};
    return s;
}

static void report(const char *stage, struct stamp *t)
{
    struct stamp u = now();
    printf("%-22s %9.1f %9.1f\n", stage, u.wall - t->wall, u.cpu - t->cpu);
    *t = u;
}

int main(int argc, char **argv)
{
    struct api_mesh mesh;
    struct api_error err;
    struct ap_error cerr;
    struct ap_result res;
    struct api_buf out;
    double *dirs = NULL;
    char *text = NULL;
    size_t len;

    api_tune_process_memory(argv);
    if (argc < 4) {
        fprintf(stderr, "usage: stage_bench MESH.obj DIRS.txt BETA [THREADS]\n");
        return 2;
    }
    int threads = argc > 4 ? atoi(argv[4]) : 0;
    printf("%-22s %9s %9s\n", "stage", "wall_ms", "cpu_ms");
    struct stamp t = now(), t0 = t;
    if (!api_read_file(argv[1], &text, &len, &err))
        return 1;
    report("read mesh file", &t);
    if (!api_mesh_read_any(text, len, &mesh, &err))
        return 1;
    free(text);
    report("parse OBJ", &t);
    if (!api_read_file(argv[2], &text, &len, &err) ||
        !api_directions_read(text, len, mesh.nf, &dirs, &err))
        return 1;
    free(text);
    report("read+parse field", &t);

    struct ap_options o;
    struct api_exec_pthreads ex;
    ap_options_init(&o);
    o.scheme = AP_SCHEME_CLAMPED;
    o.beta = atof(argv[3]);
    o.directions = dirs;
    o.grid_rows = o.grid_cols = 256;
    if (threads > 0) {
        api_exec_pthreads_init(&ex, threads);
        o.exec = &ex.exec;
    }
    struct ap_mesh view = api_mesh_view(&mesh);
    if (ap_parameterize(&view, &o, &res, &cerr) != AP_OK) {
        fprintf(stderr, "core: %s\n", cerr.detail);
        return 1;
    }
    struct stamp core = t;
    report("core (ap_parameterize)", &t);
    printf("  %-20s %9.1f\n  %-20s %9.1f\n  %-20s %9.1f\n  %-20s %9.1f\n  %-20s %9.1f\n",
           "validate", res.ms.validate, "weights", res.ms.weights, "solve", res.ms.solve, "remesh",
           res.ms.remesh, "other (validity..)",
           res.ms.total - res.ms.validate - res.ms.weights - res.ms.solve - res.ms.remesh);
    (void)core;

    api_buf_init(&out);
    api_result_json(&res, false, &out);
    report("format JSON", &t);
    FILE *f = fopen("/dev/null", "wb");
    if (!f || fwrite(out.data, 1, out.len, f) != out.len || fclose(f) != 0)
        return 1;
    report("write JSON", &t);
    printf("%-22s %9.1f %9.1f   (document %zu bytes, solver %s, %d iterations)\n", "total",
           t.wall - t0.wall, t.cpu - t0.cpu, out.len, res.solver_name, res.solver_iterations);
    api_buf_free(&out);
    ap_result_free(&res);
    api_mesh_free(&mesh);
    free(dirs);
    return 0;
}

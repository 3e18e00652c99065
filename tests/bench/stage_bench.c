/*
 * stage_bench.c -- the whole CLI path cut into stages, each timed on its own
 * (wall and CPU time of the process), so the api/ stages the CLI's
 * timing_ms does not show (reading and parsing the OBJ and the field,
 * formatting and writing the JSON) get their own figures. The same calls as
 * cli/anisoparam.c: api_request_read_mesh, api_solve (field stage, core,
 * approximation), api_render.
 *
 *   stage_bench MESH.obj DIRS.txt BETA [THREADS]
 *
 * THREADS: 0 serial core, N > 0 (default 2) the pthread executor with N
 * workers. Prints one "stage wall_ms cpu_ms" line per stage, the core's own
 * stages and the document's size.
 */
#include "api/buf.h"
#include "api/exec_pthreads.h"
#include "api/output.h"
#include "api/pipeline.h"
#include "platform/process_tuning.h"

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

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    long n;
    if (!f || fseek(f, 0, SEEK_END) != 0 || (n = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0 ||
        !(buf = malloc((size_t)n + 1)) || fread(buf, 1, (size_t)n, f) != (size_t)n) {
        fprintf(stderr, "stage_bench: cannot read %s\n", path);
        exit(1);
    }
    fclose(f);
    buf[n] = 0;
    *len = (size_t)n;
    return buf;
}

static void fail(const struct api_error *err)
{
    fprintf(stderr, "stage_bench: %s: %s\n", api_error_code(err), err->detail);
    exit(1);
}

static void set(struct api_request *r, const char *name, const char *value)
{
    struct api_error err;
    if (!api_request_set_param(r, name, value, API_IN_QUERY, &err))
        fail(&err);
}

static void core_stages(const struct api_solution *s)
{
    const struct ap_timing *ms = &s->res.ms;
    printf("  %-20s %9.1f\n  %-20s %9.1f\n  %-20s %9.1f\n  %-20s %9.1f\n  %-20s %9.1f\n"
           "  %-20s %9.1f\n  %-20s %9.1f\n",
           "field", s->field.ms, "validate", ms->validate, "weights", ms->weights, "solve",
           ms->solve, "remesh", ms->remesh, "other (validity..)",
           ms->total - ms->validate - ms->weights - ms->solve - ms->remesh, "approximation",
           s->approx_ms);
}

int main(int argc, char **argv)
{
    struct api_request req;
    struct api_solution sol;
    struct api_error err;
    struct api_buf out;
    struct api_exec_pthreads ex;
    size_t len;

    platform_tune_memory(argv);
    if (argc < 4) {
        fprintf(stderr, "usage: stage_bench MESH.obj DIRS.txt BETA [THREADS]\n");
        return 2;
    }
    int threads = argc > 4 ? atoi(argv[4]) : 2;
    if (threads > 0)
        api_exec_pthreads_init(&ex, threads);
    api_request_init(&req);
    printf("%-22s %9s %9s\n", "stage", "wall_ms", "cpu_ms");
    struct stamp t = now(), t0 = t;
    char *text = slurp(argv[1], &len);
    report("read mesh file", &t);
    if (!api_request_read_mesh(&req, text, len, false, &err))
        fail(&err);
    free(text);
    report("parse mesh", &t);
    set(&req, "directions", "");
    struct api_value *d = &req.value[API_P_DIRECTIONS];
    free(d->text);
    d->text = slurp(argv[2], &d->len);
    report("read field file", &t);
    set(&req, "scheme", "clamped");
    set(&req, "beta", argv[3]);
    set(&req, "grid", "256x256");
    if (!api_solve(&req, NULL, threads > 0 ? &ex.exec : NULL, &sol, &err))
        fail(&err);
    report("solve (parse field..)", &t);
    core_stages(&sol);
    api_buf_init(&out);
    if (!api_render(API_FORMAT_DOCUMENT, &req, &sol, &out, &err))
        fail(&err);
    report("format JSON", &t);
    FILE *f = fopen("/dev/null", "wb");
    if (!f || fwrite(out.data, 1, out.len, f) != out.len || fclose(f) != 0)
        return 1;
    report("write JSON", &t);
    printf("%-22s %9.1f %9.1f   (document %zu bytes, solver %s, %d iterations)\n", "total",
           t.wall - t0.wall, t.cpu - t0.cpu, out.len, sol.res.solver_name,
           sol.res.solver_iterations);
    api_buf_free(&out);
    api_solution_free(&sol);
    api_request_free(&req);
    return 0;
}

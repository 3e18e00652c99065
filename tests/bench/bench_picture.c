/*
 * bench_picture.c -- how long each picture takes on big meshes, next to the
 * solve that made its UVs.
 *
 *   bench_picture [N ...]        default: 100000 1000000 vertices
 *
 * Per N: a bumpy height-field disk patch of about N vertices
 * (tests/support/mesh_gen.c), its radial field, one clamped solve (beta 10,
 * grid 256 x 256, timed), then every kind x format at 512 px, RUNS times
 * (BENCH_PICTURE_RUNS, default 5; 3 from 500k vertices), printing the median
 * and the fastest wall time, the median CPU time, the output size and the
 * picture / solve ratio. Writes nothing, unless BENCH_PICTURE_OUT names a
 * folder: then the last run of each picture is saved there as
 * disk<N>_<kind>.<fmt> (to look at what the decimation draws).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "api/picture.h"
#include "core/ap.h"
#include "tests/support/mesh_gen.h"

static double clock_ms(clockid_t id)
{
    struct timespec t;
    clock_gettime(id, &t);
    return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static void save(const char *dir, int nv, const char *kind, const char *ext,
                 const struct api_buf *b)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/disk%d_%s.%s", dir, nv, kind, ext);
    FILE *f = fopen(path, "wb");
    if (!f || fwrite(b->data, 1, b->len, f) != b->len)
        fprintf(stderr, "bench_picture: cannot write %s\n", path);
    if (f)
        fclose(f);
}

static void bench_kinds(const struct api_picture_input *in, int runs, double solve_ms)
{
    const char *dir = getenv("BENCH_PICTURE_OUT");
    for (int k = 0; k < API_PICTURE_KIND_COUNT; k++)
        for (int fmt = 0; fmt < API_PICTURE_FORMAT_COUNT; fmt++) {
            struct api_picture_options o;
            api_picture_options_init(&o);
            o.kind = (enum api_picture_kind)k;
            o.format = (enum api_picture_format)fmt;
            double wall[16], cpu[16];
            size_t bytes = 0;
            struct api_picture_report rep;
            int ok = 1;
            for (int r = 0; r < runs && ok; r++) {
                struct api_buf out;
                api_buf_init(&out);
                struct api_error err;
                double w0 = clock_ms(CLOCK_MONOTONIC), c0 = clock_ms(CLOCK_PROCESS_CPUTIME_ID);
                ok = api_picture_render(in, &o, &out, &rep, &err);
                wall[r] = clock_ms(CLOCK_MONOTONIC) - w0;
                cpu[r] = clock_ms(CLOCK_PROCESS_CPUTIME_ID) - c0;
                bytes = out.len;
                if (!ok)
                    fprintf(stderr, "bench_picture: %s: %s\n", api_picture_kind_name(o.kind),
                            err.detail);
                else if (dir && r == runs - 1)
                    save(dir, in->mesh->nv, api_picture_kind_name(o.kind),
                         fmt == API_PICTURE_PNG ? "png" : "svg", &out);
                api_buf_free(&out);
            }
            if (!ok)
                continue;
            double w = median(wall, runs), fastest = wall[0];
            printf("  %-8s %-3s %9.1f %9.1f %9.1f %10zu %8d %8d %8.3f\n",
                   api_picture_kind_name(o.kind), fmt == API_PICTURE_PNG ? "png" : "svg", w,
                   fastest, median(cpu, runs), bytes, rep.faces_vector, rep.faces_raster,
                   w / solve_ms);
        }
}

static int bench_size(int n, int runs)
{
    struct test_mesh tm;
    if (test_mesh_bumpy_patch(n, 7, &tm) != 0)
        return -1;
    double *h = test_field_radial(&tm, NULL, 1.0 / test_mesh_bbox_diagonal(&tm));
    struct ap_mesh m = test_mesh_view(&tm);
    struct ap_options o;
    ap_options_init(&o);
    o.beta = 10;
    o.directions = h;
    o.grid_rows = o.grid_cols = 256;
    struct ap_result res;
    struct ap_error err;
    double t0 = clock_ms(CLOCK_MONOTONIC);
    enum ap_status st = h ? ap_parameterize(&m, &o, &res, &err) : AP_ENOMEM;
    double solve_ms = clock_ms(CLOCK_MONOTONIC) - t0;
    if (st != AP_OK) {
        fprintf(stderr, "bench_picture: solve failed: %s\n", ap_status_code(st));
        free(h);
        test_mesh_free(&tm);
        return -1;
    }
    printf("%d vertices, %d faces: clamped solve + grid 256x256 %.1f ms (wall); pictures at "
           "512 px, %d runs\n",
           tm.nv, tm.nf, solve_ms, runs);
    printf("  %-8s %-3s %9s %9s %9s %10s %8s %8s %8s\n", "picture", "fmt", "wall_ms", "fastest",
           "cpu_ms", "bytes", "polygons", "raster", "/solve");
    struct api_picture_input in;
    api_picture_input_from_result(&in, &m, &res, h);
    bench_kinds(&in, runs, solve_ms);
    ap_result_free(&res);
    free(h);
    test_mesh_free(&tm);
    return 0;
}

int main(int argc, char **argv)
{
    static const int defaults[] = {100000, 1000000};
    const char *env = getenv("BENCH_PICTURE_RUNS");
    int runs = env ? atoi(env) : 5, failed = 0;
    if (runs < 1 || runs > 16)
        runs = 5;
    printf("load average: ");
    FILE *f = fopen("/proc/loadavg", "r");
    char line[128] = "?";
    if (f && fgets(line, sizeof line, f))
        printf("%s", line);
    else
        printf("?\n");
    if (f)
        fclose(f);
    int count = argc > 1 ? argc - 1 : 2;
    for (int i = 0; i < count; i++) {
        int n = argc > 1 ? atoi(argv[i + 1]) : defaults[i];
        failed |= bench_size(n, n >= 500000 && runs > 3 ? 3 : runs) != 0;
    }
    return failed;
}

/*
 * ply_bench.c -- reading and writing a big mesh: OBJ text against binary
 * and ASCII PLY.
 *
 *   ply_bench [VERTICES] [RUNS]
 *
 * A bumpy patch of about VERTICES vertices (default 1000000) with random
 * UVs is written as OBJ (17 significant digits, tests/support/mesh_gen.c),
 * as binary PLY and as ASCII PLY (api_ply_write_uv); then each is read back
 * (api_mesh_read_obj, api_mesh_read_ply). Prints the file sizes and the
 * median CPU time of each write and read.
 */
#include "api/mesh_io.h"
#include "tests/support/bench_clock.h"
#include "tests/support/mesh_gen.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef bool (*reader)(const char *, size_t, struct api_mesh *, struct api_error *);

static double time_read(reader read, const char *text, size_t len, int nv, int runs)
{
    double t[32];
    for (int k = 0; k < runs; k++) {
        struct api_mesh m = {0, 0, NULL, NULL};
        struct api_error e;
        double t0 = bench_cpu_ms();
        bool ok = read(text, len, &m, &e);
        t[k] = bench_cpu_ms() - t0;
        if (!ok || m.nv != nv)
            fprintf(stderr, "ply_bench: read failed: %s\n", ok ? "vertex count" : e.detail);
        api_mesh_free(&m);
    }
    return bench_median(t, runs);
}

static double time_write(const struct ap_mesh *m, const double *uv, enum api_ply_encoding enc,
                         int runs, struct api_buf *keep)
{
    double t[32];
    for (int k = 0; k < runs; k++) {
        struct api_buf b;
        api_buf_init(&b);
        double t0 = bench_cpu_ms();
        api_ply_write_uv(m, uv, enc, &b);
        t[k] = bench_cpu_ms() - t0;
        if (k == 0)
            *keep = b;
        else
            api_buf_free(&b);
    }
    return bench_median(t, runs);
}

int main(int argc, char **argv)
{
    int nv = argc > 1 ? atoi(argv[1]) : 1000000;
    int runs = argc > 2 ? atoi(argv[2]) : 3;
    if (runs < 1 || runs > 32)
        runs = 3;
    struct test_mesh g;
    if (test_mesh_bumpy_patch(nv, 17, &g) != 0)
        return 1;
    double *uv = malloc(sizeof(double) * 2 * (size_t)g.nv);
    struct test_rng r;
    test_rng_seed(&r, 3);
    for (size_t i = 0; uv && i < 2 * (size_t)g.nv; i++)
        uv[i] = test_rng_uniform(&r);
    char *obj = NULL;
    size_t obj_len = 0;
    FILE *f = open_memstream(&obj, &obj_len);
    if (!uv || !f || test_mesh_write_obj(f, &g) != 0 || fclose(f) != 0)
        return 1;
    struct ap_mesh view = test_mesh_view(&g);
    struct api_buf bin, txt;
    double w_bin = time_write(&view, uv, API_PLY_BINARY_LE, runs, &bin);
    double w_txt = time_write(&view, uv, API_PLY_ASCII, runs, &txt);
    printf("mesh: %d vertices, %d faces; median CPU ms of %d runs\n", g.nv, g.nf, runs);
    printf("%-18s %10s %10s %10s\n", "format", "MB", "write ms", "read ms");
    printf("%-18s %10.1f %10s %10.1f\n", "OBJ (17 digits)", (double)obj_len / 1e6, "-",
           time_read(api_mesh_read_obj, obj, obj_len, g.nv, runs));
    printf("%-18s %10.1f %10.1f %10.1f\n", "PLY binary LE", (double)bin.len / 1e6, w_bin,
           time_read(api_mesh_read_ply, bin.data, bin.len, g.nv, runs));
    printf("%-18s %10.1f %10.1f %10.1f\n", "PLY ASCII", (double)txt.len / 1e6, w_txt,
           time_read(api_mesh_read_ply, txt.data, txt.len, g.nv, runs));
    api_buf_free(&bin);
    api_buf_free(&txt);
    free(obj);
    free(uv);
    test_mesh_free(&g);
    return 0;
}

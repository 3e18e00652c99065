/*
 * picture_gallery.c -- renders every picture kind of one mesh, as PNG and
 * SVG, at a clamped beta and at the smallest anisotropic beta of a ladder
 * that flips faces, for looking at by eye.
 *
 *   picture_gallery OUTDIR MESH.obj DIRS.txt [BETA [SIZE]]
 *
 * BETA (default 30) is the clamped run's; the anisotropic run tries beta =
 * 30, 45, 67.5, ... (x 1.5) up to 1e6 and keeps the first with flipped faces. Files are
 * OUTDIR/<run>_<kind>.png|svg (run: clamped, anisotropic), with a 32 x 32
 * grid. Prints one line per picture: size, bytes, milliseconds, what the
 * report says.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "api/picture.h"
#include "core/ap.h"
#include "tests/support/mesh_load.h"

static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

static double *read_directions(const char *path, int nf)
{
    FILE *f = fopen(path, "r");
    double *h = f ? malloc(3 * (size_t)nf * sizeof *h) : NULL;
    for (int i = 0; h && i < 3 * nf; i++)
        if (fscanf(f, "%lf", &h[i]) != 1) {
            free(h);
            h = NULL;
        }
    if (f)
        fclose(f);
    return h;
}

static int solve(const struct ap_mesh *m, const double *h, enum ap_scheme s, double beta,
                 struct ap_result *res)
{
    struct ap_options o;
    ap_options_init(&o);
    o.scheme = s;
    o.beta = beta;
    o.directions = h;
    o.grid_rows = o.grid_cols = 32;
    struct ap_error err;
    enum ap_status st = ap_parameterize(m, &o, res, &err);
    if (st != AP_OK)
        fprintf(stderr, "gallery: %s beta %g: %s: %s\n", ap_scheme_name(s), beta,
                ap_status_code(st), err.detail);
    return st == AP_OK ? 0 : -1;
}

static int render_all(const char *dir, const char *run, const struct ap_mesh *m,
                      const struct ap_result *res, const double *h, int size)
{
    struct api_picture_input in;
    api_picture_input_from_result(&in, m, res, h);
    int failed = 0;
    for (int k = 0; k < API_PICTURE_KIND_COUNT; k++)
        for (int fmt = 0; fmt < API_PICTURE_FORMAT_COUNT; fmt++) {
            struct api_picture_options o;
            api_picture_options_init(&o);
            o.kind = (enum api_picture_kind)k;
            o.format = (enum api_picture_format)fmt;
            o.size = size;
            struct api_buf out;
            api_buf_init(&out);
            struct api_picture_report rep;
            struct api_error err;
            double t0 = now_ms();
            bool ok = api_picture_render(&in, &o, &out, &rep, &err);
            double ms = now_ms() - t0;
            char path[4096];
            snprintf(path, sizeof path, "%s/%s_%s.%s", dir, run, api_picture_kind_name(o.kind),
                     fmt == API_PICTURE_PNG ? "png" : "svg");
            FILE *f = ok ? fopen(path, "wb") : NULL;
            if (!ok || !f || fwrite(out.data, 1, out.len, f) != out.len) {
                fprintf(stderr, "gallery: %s: %s\n", path, ok ? strerror(errno) : err.detail);
                failed = 1;
            } else {
                printf("%-40s %4dx%-4d %8zu bytes %7.1f ms  polygons %d raster %d flipped %d "
                       "degenerate %d segments %d color %s [%.4g, %.4g]\n",
                       path, rep.width, rep.height, out.len, ms, rep.faces_vector, rep.faces_raster,
                       rep.flipped, rep.degenerate, rep.segments, api_picture_color_name(rep.color),
                       rep.color_lo, rep.color_hi);
            }
            if (f)
                fclose(f);
            api_buf_free(&out);
        }
    return failed;
}

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: picture_gallery OUTDIR MESH.obj DIRS.txt [BETA [SIZE]]\n");
        return 2;
    }
    double beta = argc > 4 ? atof(argv[4]) : 30;
    int size = argc > 5 ? atoi(argv[5]) : 512;
    mkdir(argv[1], 0777);
    struct test_mesh tm;
    if (test_mesh_load_obj(argv[2], &tm) != 0) {
        fprintf(stderr, "gallery: cannot read %s\n", argv[2]);
        return 1;
    }
    struct ap_mesh m = test_mesh_view(&tm);
    double *h = read_directions(argv[3], tm.nf);
    if (!h) {
        fprintf(stderr, "gallery: cannot read %d directions from %s\n", tm.nf, argv[3]);
        return 1;
    }
    int failed = 0;
    struct ap_result res;
    if (solve(&m, h, AP_SCHEME_CLAMPED, beta, &res) == 0) {
        failed |= render_all(argv[1], "clamped", &m, &res, h, size);
        ap_result_free(&res);
    }
    for (double b = 30; b <= 1e6; b *= 1.5) {
        if (solve(&m, h, AP_SCHEME_ANISOTROPIC, b, &res) != 0)
            continue;
        if (res.validity.flipped > 0) {
            printf("anisotropic beta %g: %d flipped faces\n", b, res.validity.flipped);
            failed |= render_all(argv[1], "anisotropic", &m, &res, h, size);
            ap_result_free(&res);
            break;
        }
        ap_result_free(&res);
    }
    free(h);
    test_mesh_free(&tm);
    return failed;
}

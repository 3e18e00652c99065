/*
 * bench_auto_product.c -- issue 10 §5's table through the product: for every
 * mesh (the repository's real meshes, the generated feature patches, and
 * any OBJ given on the command line) and grid, the request pipeline
 * (api_solve) at beta=0 and at beta=auto: the isotropic and the auto grid's
 * forward RMS, their ratio, the chosen β and Q, the evaluations, and the CPU
 * time of auto against the β = 0 request (one thread; medians over the
 * table at the end).
 *
 *   bench_auto_product [MESH.obj ...]      Environment: BENCH_GRIDS ("32 64")
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "api/pipeline.h"
#include "tests/support/feature_mesh.h"
#include "tests/support/mesh_load.h"
#include "tests/support/testlib.h"

#define MAX_ROWS 256

static double cpu_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

/* The mesh as OBJ text, so it goes through the product's reader. */
static char *obj_text(const struct test_mesh *m)
{
    struct api_buf b;
    api_buf_init(&b);
    for (int v = 0; v < m->nv; v++)
        api_buf_printf(&b, "v %.17g %.17g %.17g\n", m->xyz[3 * v], m->xyz[3 * v + 1],
                       m->xyz[3 * v + 2]);
    for (int f = 0; f < m->nf; f++)
        api_buf_printf(&b, "f %d %d %d\n", m->tri[3 * f] + 1, m->tri[3 * f + 1] + 1,
                       m->tri[3 * f + 2] + 1);
    return b.data;
}

/* One request; false with the detail on stderr. */
static bool run(const char *mesh, const char *beta, int grid, struct api_solution *s,
                struct api_request *r, double *ms)
{
    char g[32];
    struct api_error e;
    snprintf(g, sizeof g, "%dx%d", grid, grid);
    api_request_init(r);
    double t0 = cpu_ms();
    bool ok = api_request_read_mesh(r, mesh, strlen(mesh), false, &e) &&
              api_request_set_param(r, "beta", beta, API_IN_QUERY, &e) &&
              api_request_set_param(r, "grid", g, API_IN_QUERY, &e) &&
              api_solve(r, NULL, NULL, s, &e);
    *ms = cpu_ms() - t0;
    if (!ok)
        fprintf(stderr, "bench_auto_product: %s\n", e.detail);
    return ok;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *x, int n)
{
    qsort(x, (size_t)n, sizeof *x, cmp);
    return n ? (n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2])) : NAN;
}

static double ratios[MAX_ROWS], costs[MAX_ROWS];
static int rows;

static void row(const char *name, const char *mesh, int grid)
{
    struct api_request ri, ra;
    struct api_solution si, sa;
    double ms_iso, ms_auto;
    if (!run(mesh, "0", grid, &si, &ri, &ms_iso) || !run(mesh, "auto", grid, &sa, &ra, &ms_auto))
        return;
    const struct api_sweep_entry *b = &sa.sweep.e[sa.sweep.best];
    double ratio = sa.approx.rms / si.approx.rms;
    printf("| %s | %d | %.4g | %.4g | %.3f | %.3g | %.2f | %d | %.0f | %.0f | %.1f |\n", name, grid,
           si.approx.rms, sa.approx.rms, ratio, b->beta, b->quantile, sa.sweep.n, ms_auto, ms_iso,
           ms_auto / ms_iso);
    if (rows < MAX_ROWS) {
        ratios[rows] = ratio;
        costs[rows++] = ms_auto / ms_iso;
    }
    api_solution_free(&si);
    api_solution_free(&sa);
    api_request_free(&ri);
    api_request_free(&ra);
}

static void file_rows(const char *path, const char *name, const int *grids, int ng)
{
    size_t len;
    char *mesh = test_read_file(path, &len);
    for (int g = 0; mesh && g < ng; g++)
        row(name, mesh, grids[g]);
    free(mesh);
}

int main(int argc, char **argv)
{
    int grids[8], ng = 0;
    char *gl = strdup(getenv("BENCH_GRIDS") ? getenv("BENCH_GRIDS") : "32 64");
    for (char *t = strtok(gl, " "); t && ng < 8; t = strtok(NULL, " "))
        grids[ng++] = atoi(t);
    printf("| mesh | grid | iso RMS | auto RMS | ratio | β | Q | evals | auto CPU ms | β=0 CPU ms "
           "| auto / β=0 |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    struct test_mesh_set set;
    int n = test_mesh_set_load(test_meshes_dir(), &set);
    for (int i = 0; i < n; i++) {
        char path[600];
        snprintf(path, sizeof path, "%s/%s", test_meshes_dir(), set.names[i]);
        file_rows(path, set.names[i], grids, ng);
    }
    if (n > 0)
        test_mesh_set_free(&set);
    for (int f = TEST_FEATURE_BUMPS; f <= TEST_FEATURE_STEP; f++) {
        struct test_mesh m;
        if (test_mesh_feature_patch((enum test_feature)f, 2500, 7, &m) != 0)
            continue;
        char *mesh = obj_text(&m);
        for (int g = 0; mesh && g < ng; g++)
            row(test_feature_name((enum test_feature)f), mesh, grids[g]);
        free(mesh);
        test_mesh_free(&m);
    }
    for (int a = 1; a < argc; a++)
        file_rows(argv[a], argv[a], grids, ng);
    double worst = 0;
    for (int i = 0; i < rows; i++)
        worst = fmax(worst, ratios[i]);
    printf("\nmedian ratio %.3f over %d rows (worst %.3f); median auto / beta=0 CPU %.1f\n",
           median(ratios, rows), rows, worst, median(costs, rows));
    free(gl);
    return 0;
}

/*
 * bench_auto.c -- research driver for `beta: "auto"` (issue 10): on every
 * shared mesh and on generated feature patches, grids 32x32 and 64x64, the
 * isotropic (β = 0) grid's forward RMS, the `auto` search's, their ratio,
 * the chosen β and Q, the number of evaluations and the time.
 *
 *   bench_auto                the table
 *   bench_auto sweep          per mesh and grid, RMS over a β x Q lattice
 *   bench_auto cost MESH.obj  the measurement's cost against one solve, at
 *                             grids 32, 64 and 256 (medians of 3 runs)
 *   bench_auto one MESH.obj N `auto` on one mesh at an N x N grid, with the
 *                             time of each stage of the search
 *
 * The evaluation callback here is one ap_parameterize() per point (clamped
 * scheme, field from core/field_error.c): slow but correct. The plan API
 * will make each β evaluation cheaper; the evaluation count is printed so
 * the time can be projected onto it. Environment: AP_MESHES, BENCH_GRIDS
 * ("32 64"); research overrides of the search (struct ap_auto_config):
 * AP_AUTO_RAMP, AP_AUTO_Q, AP_AUTO_BLO, AP_AUTO_BHI, AP_AUTO_SCAN,
 * AP_AUTO_GOLDEN, AP_AUTO_NALT; of the solve: AP_SCHEME, AP_KAPPA.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/ap.h"
#include "core/approx.h"
#include "core/auto_search.h"
#include "core/field_error.h"
#include "tests/support/feature_mesh.h"
#include "tests/support/mesh_load.h"
#include "tests/support/testlib.h"

static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

struct ctx {
    const struct ap_mesh *m;
    struct ap_approx_ref *ref;
    int grid;
    double *density;    /* nf, from the β = 0 grid */
    double *directions; /* 3 nf */
    double field_q, field_ramp;
    double solve_ms; /* of the β = 0 ap_parameterize() call */
};

static enum ap_status solve_measure(struct ctx *c, const double *dirs, double beta, bool coarse,
                                    double *vertex_dist, double *rms, struct ap_error *err)
{
    struct ap_options o;
    struct ap_result res;
    ap_options_init(&o);
    o.scheme = AP_SCHEME_CLAMPED;
    if (getenv("AP_SCHEME")) /* research override */
        ap_scheme_from_name(getenv("AP_SCHEME"), &o.scheme);
    if (getenv("AP_KAPPA"))
        o.clamp_factor = atof(getenv("AP_KAPPA"));
    o.beta = beta;
    o.directions = dirs;
    o.grid_rows = o.grid_cols = c->grid;
    double t0 = now_ms();
    enum ap_status st = ap_parameterize(c->m, &o, &res, err);
    if (st != AP_OK)
        return st;
    if (!dirs)
        c->solve_ms = now_ms() - t0;
    struct ap_approx a;
    st = ap_approx_measure(c->ref, &res.grid, res.uv, coarse ? AP_APPROX_COARSE : AP_APPROX_FULL,
                           &a, vertex_dist, err);
    if (st == AP_OK && res.validity.flipped > 0)
        a.rms = INFINITY; /* never acceptable: not a bijection */
    ap_result_free(&res);
    *rms = a.rms;
    return st;
}

static enum ap_status evaluate(void *vc, const struct ap_auto_point *p, bool coarse, double *rms,
                               struct ap_error *err)
{
    struct ctx *c = vc;
    if (p->beta == 0.0) {
        double *vd = malloc((size_t)c->m->nv * sizeof *vd);
        if (!vd)
            return ap_error_set(err, AP_ENOMEM, -1, "no memory");
        enum ap_status st = solve_measure(c, NULL, 0.0, coarse, vd, rms, err);
        if (st == AP_OK)
            ap_face_error_density(c->m, vd, c->density);
        free(vd);
        c->field_q = -1.0;
        return st;
    }
    if (p->quantile != c->field_q || p->ramp != c->field_ramp) {
        struct ap_error_field_params fp = {p->quantile, p->ramp};
        enum ap_status st = ap_field_from_error(c->m, c->density, &fp, c->directions, err);
        if (st != AP_OK)
            return st;
        c->field_q = p->quantile;
        c->field_ramp = p->ramp;
    }
    return solve_measure(c, c->directions, p->beta, coarse, NULL, rms, err);
}

struct row {
    char name[64];
    int grid;
    double iso, best, ratio, beta, q, ms, solve_ms;
    int evals;
};

/* The evaluation context of mesh m at an N x N grid, with its reference. */
static int ctx_open(struct ctx *c, const struct ap_mesh *m, int grid, struct ap_error *err)
{
    *c = (struct ctx){m,
                      NULL,
                      grid,
                      malloc((size_t)m->nf * sizeof(double)),
                      malloc(3 * (size_t)m->nf * sizeof(double)),
                      -1.0,
                      -1.0,
                      0.0};
    if (!c->density || !c->directions)
        return -1;
    return ap_approx_ref_build(m, AP_APPROX_SAMPLES, AP_APPROX_COARSE_SAMPLES, AP_APPROX_SEED,
                               &c->ref, err) == AP_OK
               ? 0
               : -1;
}

static void ctx_close(struct ctx *c)
{
    ap_approx_ref_free(c->ref);
    free(c->density);
    free(c->directions);
}

static int run_auto(const char *name, const struct ap_mesh *m, int grid,
                    const struct ap_auto_config *cfg, struct row *r)
{
    struct ctx c;
    struct ap_error err = {0};
    struct ap_auto_trace trace;
    struct ap_auto_point best;
    double best_rms, t0 = now_ms();
    int rc = -1;
    if (ctx_open(&c, m, grid, &err) != 0)
        goto done;
    struct ap_auto_ops ops = {&c, evaluate};
    if (ap_auto_search(&ops, cfg, &best, &best_rms, &trace, &err) != AP_OK)
        goto done;
    snprintf(r->name, sizeof r->name, "%s", name);
    r->grid = grid;
    r->iso = trace.e[0].rms;
    r->best = best_rms;
    r->ratio = best_rms / trace.e[0].rms;
    r->beta = best.beta;
    r->q = best.quantile;
    r->evals = trace.n;
    r->ms = now_ms() - t0;
    r->solve_ms = c.solve_ms;
    rc = 0;
done:
    if (rc)
        fprintf(stderr, "%s %d: %s\n", name, grid, err.detail);
    ctx_close(&c);
    return rc;
}

/* β x Q lattice: what the best achievable is, to judge the search. */
static void run_sweep(const char *name, const struct ap_mesh *m, int grid)
{
    struct ctx c;
    struct ap_error err = {0};
    double iso, rms;
    const double qs[] = {0.5, 0.7, 0.8, 0.9, 0.95};
    const double ramps[] = {0.0, 0.05};
    if (ctx_open(&c, m, grid, &err) != 0) {
        fprintf(stderr, "%s %d: %s\n", name, grid, err.detail);
        ctx_close(&c);
        return;
    }
    struct ap_auto_point p0 = {0, 0, 0};
    evaluate(&c, &p0, true, &iso, &err);
    printf("%s grid %d iso %.4g\n", name, grid, iso);
    for (int ri = 0; ri < 2; ri++)
        for (int qi = 0; qi < 5; qi++) {
            printf("  ramp %.2f Q %.2f:", ramps[ri], qs[qi]);
            for (double b = 0.1; b < 5000; b *= 3.1623) {
                struct ap_auto_point p = {b, qs[qi], ramps[ri]};
                evaluate(&c, &p, true, &rms, &err);
                printf(" %.3f", rms / iso);
            }
            printf("\n");
        }
    ctx_close(&c);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* `auto` on one OBJ: the row, and the evaluations with their cost. */
static int run_one(const char *path, int grid)
{
    struct test_mesh tm;
    struct row r;
    struct ap_auto_config cfg;
    if (test_mesh_load_obj(path, &tm) != 0 || grid < 2) {
        fprintf(stderr, "bench_auto: cannot load %s (or grid %d)\n", path, grid);
        return 1;
    }
    ap_auto_config_init(&cfg);
    struct ap_mesh m = test_mesh_view(&tm);
    int rc = run_auto(path, &m, grid, &cfg, &r);
    if (rc == 0)
        printf("%s, %d vertices, grid %d: iso %.4g, auto %.4g, ratio %.3f (β %.3g, Q %.2f); %d "
               "evaluations in %.0f ms = %.1f β=0 calls (%.0f ms each, ap_parameterize)\n",
               path, m.nv, grid, r.iso, r.best, r.ratio, r.beta, r.q, r.evals, r.ms,
               r.ms / r.solve_ms, r.solve_ms);
    test_mesh_free(&tm);
    return rc;
}

static double median3(double a, double b, double c)
{
    return fmax(fmin(a, b), fmin(fmax(a, b), c));
}

/* The approximation figures' cost next to the solve they measure. */
static int run_cost(const char *path)
{
    struct test_mesh tm;
    if (test_mesh_load_obj(path, &tm) != 0) {
        fprintf(stderr, "bench_auto: cannot load %s\n", path);
        return 1;
    }
    struct ap_mesh m = test_mesh_view(&tm);
    struct ap_error err = {0};
    struct ap_approx_ref *ref = NULL;
    double t0 = now_ms();
    if (ap_approx_ref_build(&m, AP_APPROX_SAMPLES, AP_APPROX_COARSE_SAMPLES, AP_APPROX_SEED, &ref,
                            &err) != AP_OK) {
        fprintf(stderr, "bench_auto: %s\n", err.detail);
        return 1;
    }
    printf("cost: %s, %d vertices; reference (once) %.0f ms\n", path, m.nv, now_ms() - t0);
    printf("| grid | solve ms | coarse ms | full ms | + vertex distances ms | coarse/solve | "
           "full/solve |\n|---|---|---|---|---|---|---|\n");
    double *vd = malloc(sizeof(double) * (size_t)m.nv);
    const int grids[] = {32, 64, 256};
    for (int gi = 0; gi < 3; gi++) {
        struct ap_options o;
        struct ap_result res;
        ap_options_init(&o);
        o.grid_rows = o.grid_cols = grids[gi];
        double t[4][3];
        for (int r = 0; r < 3; r++) {
            if (ap_parameterize(&m, &o, &res, &err) != AP_OK)
                break;
            struct ap_approx a;
            t[0][r] = res.ms.solve;
            double t1 = now_ms();
            ap_approx_measure(ref, &res.grid, res.uv, AP_APPROX_COARSE, &a, NULL, &err);
            double t2 = now_ms();
            ap_approx_measure(ref, &res.grid, res.uv, AP_APPROX_FULL, &a, NULL, &err);
            double t3 = now_ms();
            ap_approx_measure(ref, &res.grid, res.uv, AP_APPROX_COARSE, &a, vd, &err);
            t[1][r] = t2 - t1;
            t[2][r] = t3 - t2;
            t[3][r] = now_ms() - t3 - t[1][r];
            ap_result_free(&res);
        }
        double md[4];
        for (int k = 0; k < 4; k++)
            md[k] = median3(t[k][0], t[k][1], t[k][2]);
        printf("| %d | %.0f | %.1f | %.1f | %.1f | %.3f | %.3f |\n", grids[gi], md[0], md[1], md[2],
               md[3], md[1] / md[0], md[2] / md[0]);
    }
    free(vd);
    ap_approx_ref_free(ref);
    test_mesh_free(&tm);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc > 2 && strcmp(argv[1], "cost") == 0)
        return run_cost(argv[2]);
    if (argc > 3 && strcmp(argv[1], "one") == 0)
        return run_one(argv[2], atoi(argv[3]));
    bool sweep = argc > 1 && strcmp(argv[1], "sweep") == 0;
    struct test_mesh_set set;
    int nshared = test_mesh_set_load(test_meshes_dir(), &set);
    if (nshared < 0) {
        fprintf(stderr, "bench_auto: cannot load the meshes of %s\n", test_meshes_dir());
        return 1;
    }
    enum { NGEN = 4 };
    struct test_mesh gen[NGEN];
    for (int f = 0; f < NGEN; f++)
        if (test_mesh_feature_patch((enum test_feature)f, 2500, 17 + f, &gen[f])) {
            fprintf(stderr, "bench_auto: out of memory\n");
            return 1;
        }
    const char *env = getenv("BENCH_GRIDS");
    int grids[8], ng = 0;
    for (const char *s = env && *env ? env : "32 64"; ng < 8 && *s;) {
        char *end;
        long g = strtol(s, &end, 10);
        if (end == s)
            break;
        grids[ng++] = (int)g;
        s = end;
    }
    struct ap_auto_config cfg;
    ap_auto_config_init(&cfg);
    if (getenv("AP_AUTO_RAMP")) /* research overrides */
        cfg.ramp = atof(getenv("AP_AUTO_RAMP"));
    if (getenv("AP_AUTO_Q"))
        cfg.quantile = atof(getenv("AP_AUTO_Q"));
    if (getenv("AP_AUTO_BHI"))
        cfg.beta_hi = atof(getenv("AP_AUTO_BHI"));
    if (getenv("AP_AUTO_BLO"))
        cfg.beta_lo = atof(getenv("AP_AUTO_BLO"));
    if (getenv("AP_AUTO_SCAN"))
        cfg.scan = atoi(getenv("AP_AUTO_SCAN"));
    if (getenv("AP_AUTO_GOLDEN"))
        cfg.golden = atoi(getenv("AP_AUTO_GOLDEN"));
    if (getenv("AP_AUTO_NALT"))
        cfg.nalt = atoi(getenv("AP_AUTO_NALT"));
    struct row rows[64];
    int nr = 0;
    for (int gi = 0; gi < ng; gi++)
        for (int i = 0; i < nshared + NGEN; i++) {
            struct test_mesh *tm = i < nshared ? &set.meshes[i] : &gen[i - nshared];
            const char *name =
                i < nshared ? set.names[i] : test_feature_name((enum test_feature)(i - nshared));
            struct ap_mesh m = test_mesh_view(tm);
            if (sweep) {
                run_sweep(name, &m, grids[gi]);
                continue;
            }
            if (nr < 64 && run_auto(name, &m, grids[gi], &cfg, &rows[nr]) == 0)
                nr++;
        }
    if (!sweep) {
        printf("| mesh | grid | iso RMS | auto RMS | ratio | β | Q | evals | auto ms | "
               "β=0 call ms |\n|---|---|---|---|---|---|---|---|---|---|\n");
        double ratios[64];
        for (int r = 0; r < nr; r++) {
            printf("| %s | %d | %.4g | %.4g | %.3f | %.3g | %.2f | %d | %.0f | %.1f |\n",
                   rows[r].name, rows[r].grid, rows[r].iso, rows[r].best, rows[r].ratio,
                   rows[r].beta, rows[r].q, rows[r].evals, rows[r].ms, rows[r].solve_ms);
            ratios[r] = rows[r].ratio;
        }
        qsort(ratios, (size_t)nr, sizeof *ratios, cmp_double);
        if (nr > 0)
            printf("median ratio %.3f, best %.3f, worst %.3f over %d runs\n",
                   nr % 2 ? ratios[nr / 2] : 0.5 * (ratios[nr / 2 - 1] + ratios[nr / 2]), ratios[0],
                   ratios[nr - 1], nr);
    }
    for (int f = 0; f < NGEN; f++)
        test_mesh_free(&gen[f]);
    test_mesh_set_free(&set);
    return 0;
}

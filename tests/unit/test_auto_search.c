/*
 * test_auto_search.c -- the bounded search of `auto` (core/auto_search.c):
 * on synthetic objectives it finds the minimum within the tolerance its
 * evaluation count allows, never returns worse than β = 0, asks for exactly
 * two exact evaluations, stops on a callback error; on a shared mesh with
 * real solves it is never worse than the isotropic grid.
 */
#include "core/approx.h"
#include "core/auto_search.h"
#include "core/field_error.h"
#include "tests/support/mesh_load.h"
#include "tests/support/testlib.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

struct synthetic {
    double beta_star, q_star, iso;
    int calls, exact, fail_at;
    bool first_exact_at_zero;
};

/* f = 1 + (log β - log β*)^2 + (Q - Q*)^2, f(0) = iso. */
static enum ap_status synthetic_eval(void *vc, const struct ap_auto_point *p, bool coarse,
                                     double *rms, struct ap_error *err)
{
    struct synthetic *s = vc;
    s->calls++;
    if (s->calls == s->fail_at)
        return ap_error_set(err, AP_ESOLVE, -1, "synthetic failure");
    if (!coarse) {
        if (s->exact == 0)
            s->first_exact_at_zero = p->beta == 0.0;
        s->exact++;
    }
    if (p->beta == 0.0) {
        *rms = s->iso;
        return AP_OK;
    }
    double t = log(p->beta) - log(s->beta_star), q = p->quantile - s->q_star;
    *rms = 1.0 + t * t + q * q;
    return AP_OK;
}

static void test_finds_the_minimum_in_log_beta(void)
{
    struct ap_auto_config c;
    ap_auto_config_init(&c);
    c.nalt = 0;
    const double stars[] = {1.3, 7.0, 20.0, 150.0, 900.0};
    for (int k = 0; k < 5; k++) {
        struct synthetic s = {stars[k], c.quantile, 5.0, 0, 0, 0, false};
        struct ap_auto_ops ops = {&s, synthetic_eval};
        struct ap_auto_point best;
        struct ap_auto_trace tr;
        double rms;
        struct ap_error err = {0};
        CHECK(ap_auto_search(&ops, &c, &best, &rms, &tr, &err) == AP_OK, "%s", err.detail);
        int want = 1 + c.scan + c.golden + c.nalt + 1;
        CHECK(s.calls == want && tr.n == want, "%d calls, %d traced, want %d", s.calls, tr.n, want);
        /* scan step h = ln(1000)/4 = 1.73; the bracket [-h, h] around the
         * best scanned point, after 3 golden steps, holds the minimum within
         * 0.382^... : the best point is within 0.45 in log β */
        double off = fabs(log(best.beta) - log(stars[k]));
        CHECK(off < 0.45, "β* %g: found %g (%.3f in log)", stars[k], best.beta, off);
        CHECK(fabs(rms - (1 + off * off)) < 1e-12, "reported %g", rms);
        CHECK(s.exact == 2 && s.first_exact_at_zero, "exact evaluations: %d", s.exact);
        CHECK(!tr.e[0].coarse && tr.e[0].p.beta == 0.0 && !tr.e[tr.n - 1].coarse,
              "trace: exact first and last");
    }
    /* more golden steps: tighter */
    c.golden = 12;
    struct synthetic s = {33.0, c.quantile, 5.0, 0, 0, 0, false};
    struct ap_auto_ops ops = {&s, synthetic_eval};
    struct ap_auto_point best;
    double rms;
    struct ap_error err = {0};
    CHECK(ap_auto_search(&ops, &c, &best, &rms, NULL, &err) == AP_OK, "%s", err.detail);
    CHECK(fabs(log(best.beta) - log(33.0)) < 0.02, "found %g", best.beta);
}

static void test_never_worse_than_isotropic(void)
{
    struct ap_auto_config c;
    ap_auto_config_init(&c);
    struct synthetic s = {20.0, 0.8, 0.5, 0, 0, 0, false}; /* every β > 0 gives >= 1 */
    struct ap_auto_ops ops = {&s, synthetic_eval};
    struct ap_auto_point best = {-1, -1, -1};
    double rms;
    struct ap_error err = {0};
    CHECK(ap_auto_search(&ops, &c, &best, &rms, NULL, &err) == AP_OK, "%s", err.detail);
    CHECK(best.beta == 0.0 && rms == 0.5, "chose β %g, rms %g", best.beta, rms);
}

static void test_quantile_stage_picks_the_better_region(void)
{
    struct ap_auto_config c;
    ap_auto_config_init(&c);
    double q = c.alt_quantile[c.nalt - 1]; /* the last alternative tried */
    struct synthetic s = {20.0, q, 5.0, 0, 0, 0, false};
    struct ap_auto_ops ops = {&s, synthetic_eval};
    struct ap_auto_point best;
    double rms;
    struct ap_error err = {0};
    CHECK(c.nalt >= 1, "the default search tries another quantile");
    CHECK(ap_auto_search(&ops, &c, &best, &rms, NULL, &err) == AP_OK, "%s", err.detail);
    CHECK(best.quantile == q, "chose Q %g", best.quantile);
}

static void test_errors_stop_the_search(void)
{
    struct ap_auto_config c;
    ap_auto_config_init(&c);
    for (int at = 1; at <= 2 + c.scan + c.golden + c.nalt; at += 4) { /* every stage */
        struct synthetic s = {20.0, 0.8, 5.0, 0, 0, at, false};
        struct ap_auto_ops ops = {&s, synthetic_eval};
        struct ap_auto_point best = {-1, -1, -1};
        double rms = -1;
        struct ap_error err = {0};
        CHECK(ap_auto_search(&ops, &c, &best, &rms, NULL, &err) == AP_ESOLVE, "at %d", at);
        CHECK(s.calls == at && best.beta == -1 && rms == -1, "went on after the failure");
    }
    struct synthetic s = {20.0, 0.8, 5.0, 0, 0, 0, false};
    struct ap_auto_ops ops = {&s, synthetic_eval};
    struct ap_auto_point best;
    double rms;
    struct ap_error err = {0};
    c.beta_lo = 0;
    CHECK(ap_auto_search(&ops, &c, &best, &rms, NULL, &err) == AP_EINVAL, "beta_lo 0");
    ap_auto_config_init(&c);
    c.scan = 1;
    CHECK(ap_auto_search(&ops, &c, &best, &rms, NULL, &err) == AP_EINVAL, "scan 1");
    CHECK(s.calls == 0, "evaluated with a bad config");
}

/* Real solves (one ap_parameterize per point) on the smallest shared mesh. */
struct real {
    const struct ap_mesh *m;
    struct ap_approx_ref *ref;
    double *density, *dirs, q;
};

static enum ap_status real_eval(void *vc, const struct ap_auto_point *p, bool coarse, double *rms,
                                struct ap_error *err)
{
    struct real *r = vc;
    struct ap_options o;
    struct ap_result res;
    ap_options_init(&o);
    o.grid_rows = o.grid_cols = 16;
    o.beta = p->beta;
    if (p->beta > 0.0) {
        if (p->quantile != r->q) {
            struct ap_error_field_params fp = {p->quantile, p->ramp};
            enum ap_status st = ap_field_from_error(r->m, r->density, &fp, r->dirs, err);
            if (st != AP_OK)
                return st;
            r->q = p->quantile;
        }
        o.directions = r->dirs;
    }
    enum ap_status st = ap_parameterize(r->m, &o, &res, err);
    if (st != AP_OK)
        return st;
    double *vd = p->beta == 0.0 ? malloc(sizeof(double) * (size_t)r->m->nv) : NULL;
    struct ap_approx a;
    st = ap_approx_measure(r->ref, &res.grid, res.uv, coarse ? AP_APPROX_COARSE : AP_APPROX_FULL,
                           &a, vd, err);
    if (st == AP_OK && vd)
        ap_face_error_density(r->m, vd, r->density);
    free(vd);
    ap_result_free(&res);
    *rms = a.rms;
    return st;
}

static void test_never_worse_on_a_shared_mesh(void)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/nefertiti.obj", test_meshes_dir());
    struct test_mesh tm;
    if (test_mesh_load_obj(path, &tm) != 0) {
        CHECK(0, "cannot load %s (set AP_MESHES)", path);
        return;
    }
    struct ap_mesh m = test_mesh_view(&tm);
    struct real r = {&m, NULL, malloc(sizeof(double) * tm.nf), malloc(sizeof(double) * 3 * tm.nf),
                     -1};
    struct ap_error err = {0};
    CHECK(ap_approx_ref_build(&m, 8000, 2000, 1, &r.ref, &err) == AP_OK, "%s", err.detail);
    struct ap_auto_config c;
    ap_auto_config_init(&c);
    struct ap_auto_ops ops = {&r, real_eval};
    struct ap_auto_point best;
    struct ap_auto_trace tr;
    double rms;
    CHECK(ap_auto_search(&ops, &c, &best, &rms, &tr, &err) == AP_OK, "%s", err.detail);
    CHECK(rms <= tr.e[0].rms, "auto %g worse than β = 0 %g", rms, tr.e[0].rms);
    ap_approx_ref_free(r.ref);
    free(r.density);
    free(r.dirs);
    test_mesh_free(&tm);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"finds the minimum in log β with the stated evaluations",
         test_finds_the_minimum_in_log_beta},
        {"never worse than β = 0", test_never_worse_than_isotropic},
        {"quantile stage picks the better region", test_quantile_stage_picks_the_better_region},
        {"callback errors and bad configs stop the search", test_errors_stop_the_search},
        {"never worse than β = 0 on a shared mesh (real solves)",
         test_never_worse_on_a_shared_mesh},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

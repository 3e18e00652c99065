/*
 * test_field_error.c -- the error-driven field (core/field_error.c): null on
 * the hot faces, unit and tangent elsewhere (ramp 0), pointing away from the
 * hot region, hot area = 1 - Q of the total, the ramp profile, bad input.
 */
#include "core/field_error.h"
#include "tests/support/mesh_gen.h"
#include "tests/support/testlib.h"

#include <math.h>
#include <stdlib.h>

static void centroid(const struct test_mesh *m, int f, double *c)
{
    for (int d = 0; d < 3; d++) {
        c[d] = 0;
        for (int k = 0; k < 3; k++)
            c[d] += m->xyz[3 * m->tri[3 * f + k] + d] / 3.0;
    }
}

static double area(const struct test_mesh *m, int f)
{
    const double *a = m->xyz + 3 * m->tri[3 * f], *b = m->xyz + 3 * m->tri[3 * f + 1],
                 *c = m->xyz + 3 * m->tri[3 * f + 2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]},
           v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    return 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

/* Density peaked at the centre of a bumpy patch: the field is zero on the
 * hot faces (about 1 - Q of the area, around the centre), unit and tangent
 * elsewhere, and points away from the centre on nearly every face. */
static void test_points_away_null_on_hot(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_bumpy_patch(2500, 6, &tm) == 0, "out of memory");
    struct ap_mesh m = test_mesh_view(&tm);
    double *vd = malloc(sizeof(double) * tm.nv), *dens = malloc(sizeof(double) * tm.nf),
           *h = malloc(sizeof(double) * 3 * tm.nf);
    for (int v = 0; v < tm.nv; v++) {
        const double *p = tm.xyz + 3 * v;
        vd[v] = exp(-(p[0] * p[0] + p[1] * p[1]) / 0.2);
    }
    ap_face_error_density(&m, vd, dens);
    struct ap_error_field_params fp = {0.8, 0.0};
    struct ap_error err = {0};
    CHECK(ap_field_from_error(&m, dens, &fp, h, &err) == AP_OK, "%s", err.detail);
    double hot_area = 0, total = 0;
    int cold = 0, away = 0, bad_len = 0, bad_tangent = 0;
    for (int f = 0; f < tm.nf; f++) {
        double *x = h + 3 * f, len = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]), c[3];
        total += area(&tm, f);
        if (len == 0) {
            hot_area += area(&tm, f);
            continue;
        }
        cold++;
        bad_len += fabs(len - 1) > 1e-12;
        /* tangent: orthogonal to the face normal */
        const double *a = tm.xyz + 3 * tm.tri[3 * f], *b = tm.xyz + 3 * tm.tri[3 * f + 1],
                     *cc = tm.xyz + 3 * tm.tri[3 * f + 2];
        double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]},
               v[3] = {cc[0] - a[0], cc[1] - a[1], cc[2] - a[2]};
        double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                       u[0] * v[1] - u[1] * v[0]};
        double nl = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        bad_tangent += fabs(x[0] * n[0] + x[1] * n[1] + x[2] * n[2]) > 1e-9 * nl;
        centroid(&tm, f, c);
        away += x[0] * c[0] + x[1] * c[1] > 0;
    }
    CHECK(bad_len == 0 && bad_tangent == 0, "%d not unit, %d not tangent", bad_len, bad_tangent);
    CHECK(fabs(hot_area / total - 0.2) < 0.02, "hot area fraction %.3f", hot_area / total);
    CHECK(away >= 0.95 * cold, "%d of %d point away", away, cold);
    free(vd);
    free(dens);
    free(h);
    test_mesh_free(&tm);
}

/* The ramp: |h| = min(1, D / (ramp L)) grows with the distance from the hot
 * set, never above 1; Q = 0 makes every face hot (no field); a zero density
 * gives no field; bad parameters are AP_EINVAL with the output untouched. */
static void test_ramp_and_limits(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_bumpy_patch(900, 7, &tm) == 0, "out of memory");
    struct ap_mesh m = test_mesh_view(&tm);
    double *dens = malloc(sizeof(double) * tm.nf), *h = malloc(sizeof(double) * 3 * tm.nf);
    for (int f = 0; f < tm.nf; f++) {
        double c[3];
        centroid(&tm, f, c);
        dens[f] = c[0] > 0.6 ? 1.0 : 0.01;
    }
    struct ap_error_field_params fp = {0.85, 0.3}; /* hot: x > 0.6, 20% */
    struct ap_error err = {0};
    CHECK(ap_field_from_error(&m, dens, &fp, h, &err) == AP_OK, "%s", err.detail);
    int partial = 0, over = 0;
    for (int f = 0; f < tm.nf; f++) {
        double len =
            sqrt(h[3 * f] * h[3 * f] + h[3 * f + 1] * h[3 * f + 1] + h[3 * f + 2] * h[3 * f + 2]);
        partial += len > 0 && len < 1 - 1e-9;
        over += len > 1 + 1e-12;
    }
    CHECK(partial > 0 && over == 0, "%d partial, %d over 1", partial, over);
    fp.quantile = 0.0;
    ap_field_from_error(&m, dens, &fp, h, &err);
    double sum = 0;
    for (int i = 0; i < 3 * tm.nf; i++)
        sum += fabs(h[i]);
    CHECK(sum == 0, "Q = 0 left a field");
    for (int f = 0; f < tm.nf; f++)
        dens[f] = 0;
    fp.quantile = 0.8;
    ap_field_from_error(&m, dens, &fp, h, &err);
    for (int i = 0; i < 3 * tm.nf; i++)
        sum += fabs(h[i]);
    CHECK(sum == 0, "zero density left a field");
    h[0] = 42;
    fp.quantile = 1.0;
    CHECK(ap_field_from_error(&m, dens, &fp, h, &err) == AP_EINVAL, "Q = 1");
    fp.quantile = 0.5;
    fp.ramp = NAN;
    CHECK(ap_field_from_error(&m, dens, &fp, h, &err) == AP_EINVAL, "ramp NaN");
    CHECK(h[0] == 42, "output touched on failure");
    free(dens);
    free(h);
    test_mesh_free(&tm);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"points away from the hot region, null on it, unit and tangent",
         test_points_away_null_on_hot},
        {"ramp profile, Q = 0, zero density, bad parameters", test_ramp_and_limits},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

/*
 * test_field_gen.c -- the field generators (core/field_gen.c) and the
 * singularities of the fields they make (core/field_index.c): principal
 * directions on a cylinder, the index theorem on a sphere cap, the feature
 * field of [G] Fig. 6 on a ridge, bad specs.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/field.h"
#include "tests/support/mesh_load.h"
#include "tests/support/surface_gen.h"
#include "tests/support/testlib.h"

static void centroid(const struct test_mesh *m, int f, double c[3])
{
    c[0] = c[1] = c[2] = 0.0;
    for (int k = 0; k < 3; k++)
        for (int i = 0; i < 3; i++)
            c[i] += m->xyz[3 * m->tri[3 * f + k] + i] / 3.0;
}

static enum ap_status generate(const struct test_mesh *m, enum ap_field_kind k, double *h)
{
    struct ap_mesh v = test_mesh_view(m);
    struct ap_field_spec s;
    struct ap_error err;
    ap_field_spec_init(&s, k);
    return ap_field_generate(&v, &s, h, NULL, &err);
}

static void test_cylinder_curvature_directions(void)
{
    const int n = 40;
    struct test_mesh m;
    CHECK(test_mesh_cylinder(n, 0.1, 7, 0.8, 1.0, 2.0, &m) == 0, "mesh");
    double *hmax = malloc(sizeof(double) * 3 * m.nf), *hmin = malloc(sizeof(double) * 3 * m.nf);
    CHECK(generate(&m, AP_FIELD_CURVATURE_MAX, hmax) == AP_OK, "max");
    CHECK(generate(&m, AP_FIELD_CURVATURE_MIN, hmin) == AP_OK, "min");
    int count = 0, around = 0, along = 0, unit = 0;
    const double axis[3] = {0.0, 1.0, 0.0};
    for (int f = 0; f < m.nf; f++) {
        if (!test_surface_interior_face(&m, f, n, 0.1))
            continue;
        double c[3];
        centroid(&m, f, c);
        double u = atan2(c[0], c[2]), circle[3] = {cos(u), 0.0, -sin(u)};
        count++;
        around += test_line_angle(hmax + 3 * f, circle) <= 5.0;
        along += test_line_angle(hmin + 3 * f, axis) <= 5.0;
        unit += fabs(sqrt(hmax[3 * f] * hmax[3 * f] + hmax[3 * f + 1] * hmax[3 * f + 1] +
                          hmax[3 * f + 2] * hmax[3 * f + 2]) -
                     1.0) < 1e-12;
    }
    CHECK(around >= 0.9 * count, "curvature-max: %d of %d faces around the axis", around, count);
    CHECK(along >= 0.9 * count, "curvature-min: %d of %d faces along the axis", along, count);
    CHECK(unit == count, "unit length on %d of %d", unit, count);
    free(hmax);
    free(hmin);
    test_mesh_free(&m);
}

static void test_constant_and_radial_fields_are_projections(void)
{
    struct test_mesh m;
    CHECK(test_mesh_bumpy_patch(500, 3, &m) == 0, "mesh");
    struct ap_mesh v = test_mesh_view(&m);
    double *h = malloc(sizeof(double) * 3 * m.nf);
    struct ap_field_spec s;
    struct ap_error err;
    ap_field_spec_init(&s, AP_FIELD_CONSTANT);
    s.point[0] = 0.3;
    s.point[1] = -0.2;
    s.point[2] = 0.9;
    CHECK(ap_field_generate(&v, &s, h, NULL, &err) == AP_OK, "%s", err.detail);
    int bad = 0;
    for (int f = 0; f < m.nf; f++) { /* h ⟂ n and X - h ∥ n */
        const double *p = m.xyz + 3 * m.tri[3 * f], *q = m.xyz + 3 * m.tri[3 * f + 1],
                     *r = m.xyz + 3 * m.tri[3 * f + 2];
        double a[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]},
               b[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
        double nrm[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                         a[0] * b[1] - a[1] * b[0]};
        double ln = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
        double hn = (h[3 * f] * nrm[0] + h[3 * f + 1] * nrm[1] + h[3 * f + 2] * nrm[2]) / ln;
        double rest[3] = {s.point[0] - h[3 * f], s.point[1] - h[3 * f + 1],
                          s.point[2] - h[3 * f + 2]};
        bad += fabs(hn) > 1e-12 || (test_line_angle(rest, nrm) > 1e-6 &&
                                    fabs(rest[0]) + fabs(rest[1]) + fabs(rest[2]) > 1e-12);
    }
    CHECK(bad == 0, "constant: %d faces not a projection", bad);
    ap_field_spec_init(&s, AP_FIELD_RADIAL_POINT);
    s.point[2] = 5.0;
    CHECK(ap_field_generate(&v, &s, h, NULL, &err) == AP_OK, "%s", err.detail);
    bad = 0;
    for (int f = 0; f < m.nf; f++) { /* away from the point, at most unit */
        double c[3];
        centroid(&m, f, c);
        double away = (c[0] - s.point[0]) * h[3 * f] + (c[1] - s.point[1]) * h[3 * f + 1] +
                      (c[2] - s.point[2]) * h[3 * f + 2];
        double len =
            sqrt(h[3 * f] * h[3 * f] + h[3 * f + 1] * h[3 * f + 1] + h[3 * f + 2] * h[3 * f + 2]);
        bad += away < 0.0 || len > 1.0 + 1e-12;
    }
    CHECK(bad == 0, "radial: %d faces not pointing away", bad);
    free(h);
    test_mesh_free(&m);
}

static void singularities(const struct test_mesh *m, const double *h,
                          struct ap_field_singularities *s)
{
    struct ap_mesh v = test_mesh_view(m);
    struct ap_error err;
    CHECK(ap_field_singularities(&v, h, s, &err) == AP_OK, "%s", err.detail);
}

/* A sphere cap (a disk): Poincaré–Hopf fixes the sum of the indices by the
 * boundary; a constant field turns 0 times with it, a radial one once. */
static void test_sphere_cap_singularities_follow_the_index_theorem(void)
{
    const int n = 31;
    struct test_mesh m;
    CHECK(test_mesh_sphere_cap(n, 0.0, 9, 0.6, &m) == 0, "mesh");
    struct ap_mesh v = test_mesh_view(&m);
    int pole = (n / 2) * n + n / 2;
    CHECK(fabs(m.xyz[3 * pole + 2] - 1.0) < 1e-15, "pole vertex");
    double *h = malloc(sizeof(double) * 3 * m.nf);
    struct ap_field_spec s;
    struct ap_error err;
    struct ap_field_singularities sg;

    ap_field_spec_init(&s, AP_FIELD_CONSTANT);
    s.point[0] = 1.0;
    CHECK(ap_field_generate(&v, &s, h, NULL, &err) == AP_OK, "%s", err.detail);
    singularities(&m, h, &sg);
    CHECK(sg.count == 0 && sg.index_sum_x2 == 0 && sg.boundary_sum_x2 == 0 && sg.skipped == 0,
          "constant: %d singular, sum %d, boundary %d", sg.count, sg.index_sum_x2,
          sg.boundary_sum_x2);
    ap_field_singularities_free(&sg);

    for (int k = 0; k < 2; k++) {
        ap_field_spec_init(&s, k ? AP_FIELD_RADIAL_VERTEX : AP_FIELD_RADIAL_POINT);
        s.point[2] = 1.0;
        s.vertex = pole;
        CHECK(ap_field_generate(&v, &s, h, NULL, &err) == AP_OK, "%s", err.detail);
        singularities(&m, h, &sg);
        CHECK(sg.count == 1 && sg.vertex[0] == pole && sg.index_x2[0] == 2 &&
                  sg.boundary_sum_x2 == 2,
              "%s: %d singular (first %d, index/2 %d), boundary %d", ap_field_kind_name(s.kind),
              sg.count, sg.count ? sg.vertex[0] : -1, sg.count ? sg.index_x2[0] : 0,
              sg.boundary_sum_x2);
        ap_field_singularities_free(&sg);
    }
    /* umbilic: the curvature fields are arbitrary, but the theorem still holds */
    for (int k = AP_FIELD_CURVATURE_MIN; k <= AP_FIELD_CURVATURE_MAX; k++) {
        CHECK(generate(&m, (enum ap_field_kind)k, h) == AP_OK, "%s", ap_field_kind_name(k));
        singularities(&m, h, &sg);
        CHECK(sg.skipped == 0 && sg.index_sum_x2 == sg.boundary_sum_x2, "%s: sum %d, boundary %d",
              ap_field_kind_name(k), sg.index_sum_x2, sg.boundary_sum_x2);
        ap_field_singularities_free(&sg);
    }
    free(h);
    test_mesh_free(&m);
}

static void test_index_sum_matches_the_boundary_on_shared_meshes(void)
{
    struct test_mesh_set set;
    int n = test_mesh_set_load(test_meshes_dir(), &set);
    CHECK(n > 0, "no shared meshes in %s", test_meshes_dir());
    for (int i = 0; i < n; i++) {
        double *h = malloc(sizeof(double) * 3 * set.meshes[i].nf);
        for (int k = AP_FIELD_RADIAL_VERTEX; k <= AP_FIELD_CURVATURE_MAX; k++) {
            struct ap_mesh v = test_mesh_view(&set.meshes[i]);
            struct ap_field_spec s;
            struct ap_error err;
            struct ap_field_singularities sg;
            ap_field_spec_init(&s, (enum ap_field_kind)k);
            s.vertex = v.nv / 2;
            CHECK(ap_field_generate(&v, &s, h, NULL, &err) == AP_OK, "%s %s: %s", set.names[i],
                  ap_field_kind_name(k), err.detail);
            singularities(&set.meshes[i], h, &sg);
            CHECK(sg.skipped > 0 || sg.index_sum_x2 == sg.boundary_sum_x2,
                  "%s %s: sum %d, boundary %d", set.names[i], ap_field_kind_name(k),
                  sg.index_sum_x2, sg.boundary_sum_x2);
            ap_field_singularities_free(&sg);
        }
        free(h);
    }
    test_mesh_set_free(&set);
}

static int compare_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* A flat square with a sharp ridge along x = 0.5. */
static int ridge(struct test_mesh *m)
{
    if (test_mesh_square(41, 0.1, 12, m) != 0)
        return -1;
    for (int v = 0; v < m->nv; v++) {
        double x = m->xyz[3 * v] - 0.5;
        m->xyz[3 * v + 2] = 0.15 * exp(-x * x / (2 * 0.03 * 0.03));
    }
    return 0;
}

static void test_feature_field_points_away_from_the_ridge(void)
{
    struct test_mesh m;
    CHECK(ridge(&m) == 0, "mesh");
    struct ap_mesh v = test_mesh_view(&m);
    double *h = malloc(sizeof(double) * 3 * m.nf), *kappa = malloc(sizeof(double) * m.nf);
    int nulls[2];
    const double q[2] = {0.8, 0.9};
    for (int i = 0; i < 2; i++) {
        struct ap_field_spec s;
        struct ap_error err;
        ap_field_spec_init(&s, AP_FIELD_FEATURE);
        s.quantile = q[i];
        CHECK(ap_field_generate(&v, &s, h, kappa, &err) == AP_OK, "%s", err.detail);
        double *sorted = malloc(sizeof(double) * m.nf), tau;
        memcpy(sorted, kappa, sizeof(double) * m.nf);
        qsort(sorted, m.nf, sizeof(double), compare_double);
        tau = sorted[(int)floor(q[i] * (m.nf - 1))];
        free(sorted);
        int far = 0, away = 0, unit = 0, region = 0, region_null = 0;
        nulls[i] = 0;
        for (int f = 0; f < m.nf; f++) {
            double len = sqrt(h[3 * f] * h[3 * f] + h[3 * f + 1] * h[3 * f + 1] +
                              h[3 * f + 2] * h[3 * f + 2]);
            double c[3];
            centroid(&m, f, c);
            nulls[i] += len == 0.0;
            region += kappa[f] > tau;
            region_null += kappa[f] > tau && len == 0.0;
            if (fabs(c[0] - 0.5) > 0.25) {
                far++;
                away += h[3 * f] * (c[0] - 0.5) > 0.0;
                unit += fabs(len - 1.0) < 1e-9;
            }
        }
        CHECK(away >= 0.95 * far && unit >= 0.95 * far, "Q %g: %d / %d away, %d unit", q[i], away,
              far, unit);
        CHECK(region_null == region && region <= (1.0 - q[i]) * m.nf + 1,
              "Q %g: %d of the %d region faces null", q[i], region_null, region);
        /* beyond the region only its immediate fringe (distance 0) is null */
        CHECK(nulls[i] - region <= 0.5 * region, "Q %g: %d null faces outside a region of %d", q[i],
              nulls[i] - region, region);
    }
    CHECK(nulls[1] < nulls[0], "a larger Q nulls fewer faces: %d vs %d", nulls[1], nulls[0]);
    free(h);
    free(kappa);
    test_mesh_free(&m);
}

static void test_bad_specs_have_their_own_status(void)
{
    struct test_mesh m;
    CHECK(test_mesh_square(10, 0.1, 1, &m) == 0, "mesh");
    struct ap_mesh v = test_mesh_view(&m);
    double *h = malloc(sizeof(double) * 3 * m.nf);
    for (int i = 0; i < 3 * m.nf; i++)
        h[i] = 7.0;
    struct ap_field_spec s;
    struct ap_error err;
    ap_field_spec_init(&s, AP_FIELD_RADIAL_VERTEX);
    s.vertex = m.nv;
    CHECK(ap_field_generate(&v, &s, h, NULL, &err) == AP_EINVAL && err.element == m.nv,
          "vertex out of range: %s", ap_status_code(err.status));
    ap_field_spec_init(&s, AP_FIELD_FEATURE);
    double bad_q[] = {0.0, 1.0, NAN, -0.5};
    for (int i = 0; i < 4; i++) {
        s.quantile = bad_q[i];
        CHECK(ap_field_generate(&v, &s, h, NULL, &err) == AP_EINVAL, "quantile %g", bad_q[i]);
    }
    ap_field_spec_init(&s, AP_FIELD_CONSTANT);
    CHECK(ap_field_generate(&v, &s, h, NULL, &err) == AP_EINVAL, "zero constant");
    ap_field_spec_init(&s, AP_FIELD_RADIAL_POINT);
    s.point[1] = INFINITY;
    CHECK(ap_field_generate(&v, &s, h, NULL, &err) == AP_EINVAL, "infinite point");
    for (int k = AP_FIELD_CURVATURE_MIN; k <= AP_FIELD_FEATURE; k++)
        CHECK(generate(&m, (enum ap_field_kind)k, h) == AP_EFIELD_ZERO, "flat: %s",
              ap_field_kind_name(k));
    int written = 0;
    for (int i = 0; i < 3 * m.nf; i++)
        written += h[i] != 7.0;
    CHECK(written == 0, "%d values written on failure", written);
    enum ap_field_kind k;
    CHECK(ap_field_kind_from_name("radial-vertex", &k) && k == AP_FIELD_RADIAL_VERTEX &&
              !ap_field_kind_from_name("radial-point", &k),
          "names");
    for (int i = 0; i < AP_FIELD_KIND_COUNT; i++)
        CHECK(ap_field_kind_from_name(ap_field_kind_name(i), &k) && (int)k == i, "round trip %d",
              i);
    free(h);
    test_mesh_free(&m);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"cylinder: curvature-max around the axis, curvature-min along it",
         test_cylinder_curvature_directions},
        {"constant and radial fields are projections onto the faces",
         test_constant_and_radial_fields_are_projections},
        {"sphere cap: singularities as the index theorem requires",
         test_sphere_cap_singularities_follow_the_index_theorem},
        {"shared meshes: index sum equals the boundary's (Poincare-Hopf)",
         test_index_sum_matches_the_boundary_on_shared_meshes},
        {"feature field points away from a ridge, null on it, Q sets the region",
         test_feature_field_points_away_from_the_ridge},
        {"bad generator specs have their own status", test_bad_specs_have_their_own_status},
    };
    return test_main(argc, argv, cases, sizeof cases / sizeof cases[0]);
}

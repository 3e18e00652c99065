/*
 * test_curvature.c -- the per-face curvature tensor [R04] (core/curvature.c):
 * principal curvatures and directions on surfaces where they are known.
 */
#include <math.h>
#include <stdlib.h>

#include "core/curvature.h"
#include "tests/support/surface_gen.h"
#include "tests/support/testlib.h"

struct tensor {
    struct ap_topology t;
    struct ap_face_graph g;
    double *II;
};

static bool tensor_build(const struct test_mesh *tm, struct tensor *s)
{
    struct ap_mesh m = test_mesh_view(tm);
    struct ap_error err;
    s->II = malloc(sizeof(double) * 3 * (size_t)m.nf);
    return ap_topology_build(&m, &s->t, &err) == AP_OK &&
           ap_face_graph_build(&m, &s->t, &s->g, &err) == AP_OK &&
           ap_curvature_faces(&m, &s->g, s->II, &err) == AP_OK;
}

static void tensor_free(struct tensor *s)
{
    ap_face_graph_free(&s->g);
    ap_topology_free(&s->t);
    free(s->II);
}

/* The 3D unit direction of the max-|κ| 2-power on face f. */
static void max_direction(const struct tensor *s, int f, double out[3])
{
    double mag, an;
    double complex z;
    ap_curvature_principal(s->II + 3 * f, &mag, &z, &an);
    ap_face_vector(&s->g, f, csqrt(z), out);
}
static void test_cylinder_max_curvature_runs_around_the_axis(void)
{
    const int n = 40;
    const double R = 0.7;
    struct test_mesh m;
    struct tensor s;
    CHECK(test_mesh_cylinder(n, 0.1, 3, R, 1.0, 2.0, &m) == 0 && tensor_build(&m, &s), "build");
    int count = 0, good = 0, mag_good = 0;
    for (int f = 0; f < m.nf; f++) {
        if (!test_surface_interior_face(&m, f, n, 0.1))
            continue;
        double c[3] = {0, 0, 0}, d[3], mag, an;
        double complex z;
        for (int k = 0; k < 3; k++)
            for (int i = 0; i < 3; i++)
                c[i] += m.xyz[3 * m.tri[3 * f + k] + i] / 3.0;
        double u = atan2(c[0], c[2]), around[3] = {cos(u), 0.0, -sin(u)};
        max_direction(&s, f, d);
        ap_curvature_principal(s.II + 3 * f, &mag, &z, &an);
        count++;
        good += test_line_angle(d, around) <= 5.0;
        mag_good += fabs(mag * R - 1.0) < 0.05 && fabs(an * R - 1.0) < 0.05;
    }
    CHECK(good >= 0.9 * count, "%d of %d faces within 5 deg of the circle", good, count);
    CHECK(mag_good >= 0.9 * count, "%d of %d faces with |k| = 1/R within 5%%", mag_good, count);
    tensor_free(&s);
    test_mesh_free(&m);
}

static void test_sphere_is_umbilic_with_magnitude_sqrt2_over_r(void)
{
    struct test_mesh m;
    struct tensor s;
    CHECK(test_mesh_sphere_cap(31, 0.1, 5, 0.6, &m) == 0 && tensor_build(&m, &s), "build");
    int count = 0, good = 0;
    for (int f = 0; f < m.nf; f++) {
        if (!test_surface_interior_face(&m, f, 31, 0.1))
            continue;
        double mag, an;
        double complex z;
        ap_curvature_principal(s.II + 3 * f, &mag, &z, &an);
        count++;
        good += fabs(mag / sqrt(2.0) - 1.0) < 0.05 && an < 0.1 * mag;
    }
    CHECK(good >= 0.9 * count, "%d of %d faces umbilic with k = 1", good, count);
    tensor_free(&s);
    test_mesh_free(&m);
}

static void test_plane_has_no_curvature(void)
{
    struct test_mesh m;
    struct tensor s;
    CHECK(test_mesh_square(12, 0.15, 2, &m) == 0 && tensor_build(&m, &s), "build");
    double worst = 0.0;
    for (int i = 0; i < 3 * m.nf; i++)
        worst = fmax(worst, fabs(s.II[i]));
    CHECK(worst < 1e-12, "largest II entry %g", worst);
    tensor_free(&s);
    test_mesh_free(&m);
}

static void test_flipping_the_orientation_keeps_the_directions(void)
{
    struct test_mesh m, f;
    struct tensor a, b;
    CHECK(test_mesh_bumpy_patch(600, 4, &m) == 0 && test_mesh_bumpy_patch(600, 4, &f) == 0, "mesh");
    for (int i = 0; i < f.nf; i++) { /* reverse every face: normals and II change sign */
        int t = f.tri[3 * i + 1];
        f.tri[3 * i + 1] = f.tri[3 * i + 2];
        f.tri[3 * i + 2] = t;
    }
    CHECK(tensor_build(&m, &a) && tensor_build(&f, &b), "build");
    int bad = 0;
    for (int i = 0; i < m.nf; i++) {
        double da[3], db[3], ma, mb, aa, ab;
        double complex za, zb;
        ap_curvature_principal(a.II + 3 * i, &ma, &za, &aa);
        ap_curvature_principal(b.II + 3 * i, &mb, &zb, &ab);
        max_direction(&a, i, da);
        max_direction(&b, i, db);
        bad += (aa > 1e-6 && test_line_angle(da, db) > 1e-6) || fabs(ma - mb) > 1e-9 * (1 + ma);
    }
    CHECK(bad == 0, "%d faces changed", bad);
    tensor_free(&a);
    tensor_free(&b);
    test_mesh_free(&m);
    test_mesh_free(&f);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"cylinder: max |k| = 1/R around the axis",
         test_cylinder_max_curvature_runs_around_the_axis},
        {"sphere: umbilic, sqrt(k1^2 + k2^2) = sqrt(2)/R",
         test_sphere_is_umbilic_with_magnitude_sqrt2_over_r},
        {"plane: II = 0", test_plane_has_no_curvature},
        {"reversing every face keeps directions and magnitudes",
         test_flipping_the_orientation_keeps_the_directions},
    };
    return test_main(argc, argv, cases, sizeof cases / sizeof cases[0]);
}

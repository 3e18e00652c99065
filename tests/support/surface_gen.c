/*
 * surface_gen.c -- the cylinder patch and sphere cap of surface_gen.h.
 */
#include "tests/support/surface_gen.h"

#include <math.h>

int test_mesh_cylinder(int n, double jitter, uint64_t seed, double radius, double half_angle,
                       double length, struct test_mesh *m)
{
    if (test_mesh_square(n, jitter, seed, m) != 0)
        return -1;
    for (int v = 0; v < m->nv; v++) {
        double *p = m->xyz + 3 * v, u = (2.0 * p[0] - 1.0) * half_angle, y = p[1];
        p[0] = radius * sin(u);
        p[1] = length * y;
        p[2] = radius * cos(u);
    }
    return 0;
}

int test_mesh_sphere_cap(int n, double jitter, uint64_t seed, double half_width,
                         struct test_mesh *m)
{
    if (test_mesh_square(n, jitter, seed, m) != 0)
        return -1;
    for (int v = 0; v < m->nv; v++) {
        double *p = m->xyz + 3 * v;
        double X = half_width * (2.0 * p[0] - 1.0), Y = half_width * (2.0 * p[1] - 1.0);
        double r = sqrt(X * X + Y * Y + 1.0);
        p[0] = X / r;
        p[1] = Y / r;
        p[2] = 1.0 / r;
    }
    return 0;
}

void test_surface_param(const struct test_mesh *m, int v, int n, double xy[2])
{
    (void)m;
    xy[0] = (double)(v % n) / (n - 1);
    xy[1] = (double)(v / n) / (n - 1);
}

bool test_surface_interior_face(const struct test_mesh *m, int f, int n, double margin)
{
    for (int k = 0; k < 3; k++) {
        double xy[2];
        test_surface_param(m, m->tri[3 * f + k], n, xy);
        if (xy[0] < margin || xy[0] > 1 - margin || xy[1] < margin || xy[1] > 1 - margin)
            return false;
    }
    return true;
}

double test_line_angle(const double a[3], const double b[3])
{
    double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    return atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]),
                 fabs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2])) *
           57.29577951308232;
}

/*
 * feature_mesh.c -- see feature_mesh.h.
 */
#include "tests/support/feature_mesh.h"

#include <math.h>

static double height(enum test_feature f, double x, double y)
{
    switch (f) {
    case TEST_FEATURE_BUMPS: {
        const double c[3][3] = {{-0.4, -0.3, 0.12}, {0.45, 0.1, 0.2}, {-0.1, 0.55, 0.08}};
        double z = 0.0;
        for (int k = 0; k < 3; k++) {
            double dx = x - c[k][0], dy = y - c[k][1], w = c[k][2];
            z += 0.35 * exp(-(dx * dx + dy * dy) / (w * w));
        }
        return z;
    }
    case TEST_FEATURE_RIDGE: {
        double d = (x - 0.4 * y - 0.1) / sqrt(1.16);
        return 0.3 * exp(-d * d / (0.08 * 0.08));
    }
    case TEST_FEATURE_CREASE:
        return 0.5 * fabs(x - 0.3 * y - 0.15);
    case TEST_FEATURE_STEP:
        return 0.25 * tanh((y + 0.2 * x) / 0.06);
    }
    return 0.0;
}

int test_mesh_feature_patch(enum test_feature f, int approx_nv, uint64_t seed, struct test_mesh *m)
{
    int n = (int)lround(sqrt(approx_nv > 9 ? (double)approx_nv : 9.0));
    if (test_mesh_square(n, 0.15, seed, m) != 0)
        return -1;
    for (int v = 0; v < m->nv; v++) {
        double *p = m->xyz + 3 * (size_t)v;
        p[0] = 2.0 * p[0] - 1.0;
        p[1] = 2.0 * p[1] - 1.0;
        p[2] = height(f, p[0], p[1]);
    }
    return 0;
}

const char *test_feature_name(enum test_feature f)
{
    static const char *names[] = {"bumps", "ridge", "crease", "step"};
    return (int)f >= 0 && f <= TEST_FEATURE_STEP ? names[f] : "?";
}

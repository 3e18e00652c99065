/*
 * mesh_gen.c -- see mesh_gen.h.
 *
 * SplitMix64 (S. Vigna's public-domain constants) drives every random choice,
 * so a seed fixes a mesh bit for bit.
 */
#include "tests/support/mesh_gen.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void test_rng_seed(struct test_rng *r, uint64_t seed)
{
    r->state = seed;
}

uint64_t test_rng_next(struct test_rng *r)
{
    uint64_t z = (r->state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

double test_rng_uniform(struct test_rng *r)
{
    return (double)(test_rng_next(r) >> 11) * (1.0 / 9007199254740992.0);
}

double test_rng_range(struct test_rng *r, double lo, double hi)
{
    return lo + (hi - lo) * test_rng_uniform(r);
}

void test_mesh_free(struct test_mesh *m)
{
    if (!m)
        return;
    free(m->xyz);
    free(m->tri);
    memset(m, 0, sizeof *m);
}

struct ap_mesh test_mesh_view(const struct test_mesh *m)
{
    struct ap_mesh v = {m->nv, m->nf, m->xyz, m->tri};
    return v;
}

/* The grid of nx x ny vertices over [x0, x0+size]^2, interior jittered, cells
 * split by a random diagonal (or all SW-NE); z = 0. */
static int grid(int nx, int ny, double x0, double size, double jitter, enum test_diagonals diag,
                struct test_rng *rng, struct test_mesh *m)
{
    memset(m, 0, sizeof *m);
    if (nx < 2 || ny < 2)
        return -1;
    if (!(jitter > 0))
        jitter = 0;
    if (jitter > 0.15)
        jitter = 0.15;
    size_t nv = (size_t)nx * (size_t)ny, nf = 2 * (size_t)(nx - 1) * (size_t)(ny - 1);
    m->xyz = malloc(3 * nv * sizeof *m->xyz);
    m->tri = malloc(3 * nf * sizeof *m->tri);
    if (!m->xyz || !m->tri) {
        test_mesh_free(m);
        return -1;
    }
    m->nv = (int)nv;
    m->nf = (int)nf;
    double hx = size / (nx - 1), hy = size / (ny - 1);
    for (int j = 0; j < ny; j++) {
        for (int i = 0; i < nx; i++) {
            double *p = m->xyz + 3 * ((size_t)j * nx + i);
            /* Boundary coordinates are computed exactly as i/(n-1) so the
             * sides' vertices are evenly spaced to the last bit we can. */
            p[0] = (i == nx - 1) ? x0 + size : x0 + size * ((double)i / (nx - 1));
            p[1] = (j == ny - 1) ? x0 + size : x0 + size * ((double)j / (ny - 1));
            p[2] = 0;
            if (i > 0 && i < nx - 1 && j > 0 && j < ny - 1 && jitter > 0) {
                p[0] += test_rng_range(rng, -jitter, jitter) * hx;
                p[1] += test_rng_range(rng, -jitter, jitter) * hy;
            }
        }
    }
    int *t = m->tri;
    for (int j = 0; j < ny - 1; j++) {
        for (int i = 0; i < nx - 1; i++) {
            int a = j * nx + i, b = a + 1, c = a + nx + 1, d = a + nx;
            if (diag == TEST_DIAG_SW_NE || test_rng_next(rng) >> 63) { /* diagonal a-c */
                t[0] = a, t[1] = b, t[2] = c;
                t[3] = a, t[4] = c, t[5] = d;
            } else { /* diagonal b-d */
                t[0] = a, t[1] = b, t[2] = d;
                t[3] = b, t[4] = c, t[5] = d;
            }
            t += 6;
        }
    }
    return 0;
}

int test_mesh_square(int n, double jitter, uint64_t seed, struct test_mesh *m)
{
    struct test_rng rng;
    test_rng_seed(&rng, seed);
    return grid(n, n, 0.0, 1.0, jitter, TEST_DIAG_RANDOM, &rng, m);
}

int test_mesh_grid(int nx, int ny, enum test_diagonals diag, uint64_t seed, struct test_mesh *m)
{
    struct test_rng rng;
    test_rng_seed(&rng, seed);
    return grid(nx, ny, 0.0, 1.0, 0.0, diag, &rng, m);
}

void test_square_corners(int n, int corners[4])
{
    corners[0] = 0;
    corners[1] = n - 1;
    corners[2] = n * n - 1;
    corners[3] = n * (n - 1);
}

int test_mesh_bumpy_patch(int approx_nv, uint64_t seed, struct test_mesh *m)
{
    struct test_rng rng;
    test_rng_seed(&rng, seed);
    int n = (int)lround(sqrt(approx_nv > 9 ? (double)approx_nv : 9.0));
    if (grid(n, n, -1.0, 2.0, 0.15, TEST_DIAG_RANDOM, &rng, m) != 0)
        return -1;
    double fx[4], fy[4], ph[4];
    for (int q = 0; q < 4; q++) {
        fx[q] = test_rng_range(&rng, -4.0, 4.0);
        fy[q] = test_rng_range(&rng, -4.0, 4.0);
        ph[q] = test_rng_range(&rng, 0.0, 6.283185307179586);
    }
    for (int v = 0; v < m->nv; v++) {
        double *p = m->xyz + 3 * (size_t)v, z = 0;
        for (int q = 0; q < 4; q++)
            z += 0.06 * sin(fx[q] * p[0] + fy[q] * p[1] + ph[q]);
        p[2] = z;
    }
    return 0;
}

void test_mesh_bbox_centre(const struct test_mesh *m, double c[3])
{
    for (int d = 0; d < 3; d++) {
        double lo = INFINITY, hi = -INFINITY;
        for (int v = 0; v < m->nv; v++) {
            double x = m->xyz[3 * (size_t)v + d];
            lo = x < lo ? x : lo;
            hi = x > hi ? x : hi;
        }
        c[d] = m->nv ? 0.5 * (lo + hi) : 0;
    }
}

double test_mesh_bbox_diagonal(const struct test_mesh *m)
{
    double s = 0;
    for (int d = 0; d < 3; d++) {
        double lo = INFINITY, hi = -INFINITY;
        for (int v = 0; v < m->nv; v++) {
            double x = m->xyz[3 * (size_t)v + d];
            lo = x < lo ? x : lo;
            hi = x > hi ? x : hi;
        }
        if (m->nv)
            s += (hi - lo) * (hi - lo);
    }
    return sqrt(s);
}

double *test_field_radial(const struct test_mesh *m, const double centre[3], double scale)
{
    double c[3];
    if (centre)
        memcpy(c, centre, sizeof c);
    else
        test_mesh_bbox_centre(m, c);
    double *h = malloc(3 * (size_t)(m->nf > 0 ? m->nf : 1) * sizeof *h);
    if (!h)
        return NULL;
    for (int f = 0; f < m->nf; f++) {
        const double *a = m->xyz + 3 * (size_t)m->tri[3 * f];
        const double *b = m->xyz + 3 * (size_t)m->tri[3 * f + 1];
        const double *d = m->xyz + 3 * (size_t)m->tri[3 * f + 2];
        double r[3], e1[3], e2[3], nrm[3];
        for (int k = 0; k < 3; k++) {
            r[k] = (a[k] + b[k] + d[k]) / 3.0 - c[k];
            e1[k] = b[k] - a[k];
            e2[k] = d[k] - a[k];
        }
        nrm[0] = e1[1] * e2[2] - e1[2] * e2[1];
        nrm[1] = e1[2] * e2[0] - e1[0] * e2[2];
        nrm[2] = e1[0] * e2[1] - e1[1] * e2[0];
        double nn = nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2];
        double rn = r[0] * nrm[0] + r[1] * nrm[1] + r[2] * nrm[2];
        for (int k = 0; k < 3; k++)
            h[3 * (size_t)f + k] = scale * (nn > 0 ? r[k] - rn / nn * nrm[k] : r[k]);
    }
    return h;
}

int test_mesh_write_obj(FILE *f, const struct test_mesh *m)
{
    for (int v = 0; v < m->nv; v++) {
        const double *p = m->xyz + 3 * (size_t)v;
        if (fprintf(f, "v %.17g %.17g %.17g\n", p[0], p[1], p[2]) < 0)
            return -1;
    }
    for (int t = 0; t < m->nf; t++) {
        const int *q = m->tri + 3 * (size_t)t;
        if (fprintf(f, "f %d %d %d\n", q[0] + 1, q[1] + 1, q[2] + 1) < 0)
            return -1;
    }
    return ferror(f) ? -1 : 0;
}

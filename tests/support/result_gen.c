/*
 * result_gen.c -- see result_gen.h.
 */
#include "tests/support/result_gen.h"
#include "tests/support/mesh_gen.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void test_result_synthetic_free(struct ap_result *r)
{
    free(r->uv);
    free(r->beta_max);
    free(r->beta_eff);
    free(r->grid.points);
    free(r->grid.face);
    free(r->grid.bary);
    memset(r, 0, sizeof *r);
}

int test_result_synthetic(int nv, int rows, int cols, uint64_t seed, struct ap_result *r)
{
    struct test_rng g;
    size_t ns = (size_t)rows * (size_t)cols;
    memset(r, 0, sizeof *r);
    test_rng_seed(&g, seed);
    r->nv = nv;
    r->nf = 2 * nv;
    r->n_boundary = nv / 250 + 4;
    r->n_interior = nv - r->n_boundary;
    r->uv = malloc(sizeof(double) * 2 * (size_t)nv);
    r->beta_max = malloc(sizeof(double) * (size_t)nv);
    r->beta_eff = malloc(sizeof(double) * (size_t)nv);
    r->grid.rows = rows;
    r->grid.cols = cols;
    r->grid.points = malloc(sizeof(double) * 3 * ns);
    r->grid.face = malloc(sizeof(int) * ns);
    r->grid.bary = malloc(sizeof(double) * 3 * ns);
    if (!r->uv || !r->beta_max || !r->beta_eff || !r->grid.points || !r->grid.face ||
        !r->grid.bary) {
        test_result_synthetic_free(r);
        return -1;
    }
    for (size_t i = 0; i < 2 * (size_t)nv; i++)
        r->uv[i] = test_rng_uniform(&g);
    for (int i = 0; i < nv; i++) {
        r->beta_max[i] = 10 * test_rng_uniform(&g);
        r->beta_eff[i] = fmin(r->beta_max[i], 2.0);
    }
    for (size_t s = 0; s < ns; s++) {
        for (int k = 0; k < 3; k++) {
            r->grid.points[3 * s + k] = test_rng_range(&g, -1, 1);
            r->grid.bary[3 * s + k] = test_rng_uniform(&g);
        }
        r->grid.face[s] = (int)(test_rng_next(&g) % (uint64_t)r->nf);
    }
    r->solver_name = "synthetic";
    return 0;
}

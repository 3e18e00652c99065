/*
 * feature_mesh.h -- height-field disk patches with one kind of geometric
 * feature each, for the approximation tests and the `auto` research: a flat
 * jittered square grid of [-1,1]^2 (test_mesh_bumpy_patch's base, see
 * mesh_gen.h) lifted to z = f(x, y).
 *
 * bumps   three narrow Gaussian bumps of different widths on a flat plane
 * ridge   one sharp Gaussian ridge along a slanted line
 * crease  a V-shaped crease z = a |x - 0.3 y| (a sharp fold) on a plane
 * step    a smooth step (tanh) across the patch: a steep band between flats
 */
#ifndef TEST_FEATURE_MESH_H
#define TEST_FEATURE_MESH_H

#include "tests/support/mesh_gen.h"

enum test_feature {
    TEST_FEATURE_BUMPS,
    TEST_FEATURE_RIDGE,
    TEST_FEATURE_CREASE,
    TEST_FEATURE_STEP
};

/* The patch of about approx_nv vertices with feature f. Returns 0, or -1
 * (out of memory; m then holds nothing). */
int test_mesh_feature_patch(enum test_feature f, int approx_nv, uint64_t seed, struct test_mesh *m);

/* "bumps", "ridge", "crease", "step". */
const char *test_feature_name(enum test_feature f);

#endif

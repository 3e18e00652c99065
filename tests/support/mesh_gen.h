/*
 * mesh_gen.h -- deterministic mesh and direction-field generators shared by
 * the tests and the benchmarks.
 *
 * Every mesh is plain malloc'd arrays (struct test_mesh): xyz holds 3*nv
 * doubles, tri 3*nf 0-based vertex ids, faces counter-clockwise seen from +z
 * for the planar and height-field generators. Everything is reproducible from
 * a seed (struct test_rng, SplitMix64), on every platform.
 *
 * square grid   n x n (or nx x ny) vertices (i/(n-1), j/(n-1), 0), vertex id j*n + i, row j,
 *               column i; each cell split by a random diagonal; interior
 *               vertices optionally jittered. The boundary vertices keep their
 *               regular spacing, so with corners test_square_corners() the
 *               boundary map onto the unit square is the identity [N] "Corners".
 * bumpy patch   a jittered square grid of [-1,1]^2 lifted to the height field
 *               z = a sum of a few sines: a disk-topology patch.
 * radial field  per face, the vector from a centre to the face centroid,
 *               projected onto the face plane, times a scale [N] "Direction
 *               field" (never normalised).
 */
#ifndef TEST_MESH_GEN_H
#define TEST_MESH_GEN_H

#include <stdint.h>
#include <stdio.h>

#include "core/ap.h"

struct test_rng {
    uint64_t state;
};

void test_rng_seed(struct test_rng *r, uint64_t seed);
uint64_t test_rng_next(struct test_rng *r);
/* Uniform in [0, 1), 53 random bits. */
double test_rng_uniform(struct test_rng *r);
/* Uniform in [lo, hi). */
double test_rng_range(struct test_rng *r, double lo, double hi);

struct test_mesh {
    int nv, nf;
    double *xyz; /* 3*nv */
    int *tri;    /* 3*nf */
};

/* Frees the arrays and zeroes m. NULL-safe, idempotent. */
void test_mesh_free(struct test_mesh *m);
/* A borrowed view for the core. */
struct ap_mesh test_mesh_view(const struct test_mesh *m);

/* The n x n square grid above (n >= 2). Interior vertices move by up to
 * jitter*h in x and in y (h = 1/(n-1)); jitter is clamped to [0, 0.15], which
 * keeps every triangle counter-clockwise whichever diagonal is chosen.
 * jitter 0 is the flat regular grid with random diagonals (Figure 5 of [G]).
 * Returns 0, or -1 when out of memory (m then holds nothing). */
int test_mesh_square(int n, double jitter, uint64_t seed, struct test_mesh *m);

/* How test_mesh_grid() splits each cell. */
enum test_diagonals {
    TEST_DIAG_RANDOM, /* a seeded random diagonal per cell */
    TEST_DIAG_SW_NE   /* every diagonal from (i, j) to (i+1, j+1): no random draw */
};

/* The flat nx x ny grid over [0,1]^2 (nx, ny >= 2), vertex id j*nx + i,
 * (i/(nx-1), j/(ny-1), 0), no jitter, faces counter-clockwise. Returns 0, or
 * -1 when out of memory or too small (m then holds nothing). */
int test_mesh_grid(int nx, int ny, enum test_diagonals diag, uint64_t seed, struct test_mesh *m);

/* The four corner vertices of test_mesh_square(n): (0,0), (1,0), (1,1), (0,1),
 * in boundary loop order. */
void test_square_corners(int n, int corners[4]);

/* A bumpy height-field patch of about approx_nv vertices (at least 3x3): a
 * jittered square grid of [-1,1]^2 with random diagonals, z = sum of four
 * sines with seeded frequencies and phases (amplitude about 0.25). Returns 0
 * or -1 (out of memory). */
int test_mesh_bumpy_patch(int approx_nv, uint64_t seed, struct test_mesh *m);

/* Centre of the bounding box, and its diagonal (the mesh's scale). */
void test_mesh_bbox_centre(const struct test_mesh *m, double c[3]);
double test_mesh_bbox_diagonal(const struct test_mesh *m);

/* The radial field of the header comment: a new array of 3*nf doubles (NULL
 * when out of memory). centre NULL means the bounding-box centre. */
double *test_field_radial(const struct test_mesh *m, const double centre[3], double scale);

/* Writes m as OBJ text ("v x y z" with 17 significant digits, "f a b c"
 * 1-based). Returns 0, or -1 on a write error. */
int test_mesh_write_obj(FILE *f, const struct test_mesh *m);

#endif

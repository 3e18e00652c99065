/*
 * surface_gen.h -- curved disk patches for the field tests, made from the
 * square grid of mesh_gen.h (so faces stay counter-clockwise seen from
 * outside):
 *
 * cylinder patch  (x, y) in [0,1]^2 -> (R sin u, L y, R cos u), u = (2x - 1) a:
 *                 an arc of 2a radians of a cylinder of radius R around the
 *                 y axis, length L. Outward normal (sin u, 0, cos u).
 * sphere cap      (x, y) -> (X, Y, 1)/|(X, Y, 1)|, (X, Y) = t (2x - 1, 2y - 1):
 *                 the gnomonic image of a square on the unit sphere around
 *                 the pole (0, 0, 1). With n odd and no jitter the grid's
 *                 centre vertex (n/2, n/2) is exactly the pole.
 */
#ifndef TEST_SURFACE_GEN_H
#define TEST_SURFACE_GEN_H

#include <stdbool.h>

#include "tests/support/mesh_gen.h"

/* Returns 0, or -1 when out of memory (m then holds nothing). */
int test_mesh_cylinder(int n, double jitter, uint64_t seed, double radius, double half_angle,
                       double length, struct test_mesh *m);
int test_mesh_sphere_cap(int n, double jitter, uint64_t seed, double half_width,
                         struct test_mesh *m);

/* The square-grid (x, y) a vertex of those patches came from. */
void test_surface_param(const struct test_mesh *m, int v, int n, double xy[2]);
/* True when the three vertices of face f came from [margin, 1 - margin]^2. */
bool test_surface_interior_face(const struct test_mesh *m, int f, int n, double margin);

/* The angle between two lines (the signs of a and b ignored), in degrees. */
double test_line_angle(const double a[3], const double b[3]);

#endif

/*
 * mesh_load.h -- a small Wavefront OBJ loader for the tests (independent of
 * api/, so the property tests need only the core): "v x y z" and "f a b c ..."
 * lines (a/b/c index forms and negative indices accepted, polygons fanned into
 * triangles), everything else ignored.
 */
#ifndef TEST_MESH_LOAD_H
#define TEST_MESH_LOAD_H

#include "tests/support/mesh_gen.h"

/* Loads path into m (0-based ids). Returns 0, or -1 when the file cannot be
 * read or a line is malformed (m then holds nothing). */
int test_mesh_load_obj(const char *path, struct test_mesh *m);

/* Every *.obj file of a folder, sorted by file name. */
struct test_mesh_set {
    int count;
    char **names; /* file names, without the folder */
    struct test_mesh *meshes;
};

/* Loads every *.obj of dir (e.g. test_meshes_dir()). Returns the number
 * loaded (0 when there are none), or -1 when the folder cannot be read or a
 * file fails to load (s then holds nothing). */
int test_mesh_set_load(const char *dir, struct test_mesh_set *s);
void test_mesh_set_free(struct test_mesh_set *s); /* NULL-safe, idempotent */

#endif

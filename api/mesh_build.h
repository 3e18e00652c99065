/*
 * mesh_build.h -- the one way the mesh readers (OBJ, OFF, JSON, PLY) put a
 * mesh together: vertices appended, polygons fan-triangulated, arrays grown
 * geometrically, sizes held below what an int id can name. Internal to api/.
 */
#ifndef API_MESH_BUILD_H
#define API_MESH_BUILD_H

#include <stdbool.h>
#include <stddef.h>

#include "api/error.h"
#include "api/mesh_io.h"

struct api_mesh_builder {
    double *xyz;
    int *tri;
    size_t nv, nf, xyz_cap, tri_cap;
    bool nomem; /* the last failure was an allocation, not a size limit */
};

void api_builder_init(struct api_mesh_builder *b);
void api_builder_free(struct api_mesh_builder *b);
/* Room for n more vertices / triangles at once (a count the input promised
 * and its size can back); false on no memory or past the size limit. */
bool api_builder_reserve(struct api_mesh_builder *b, size_t vertices, size_t triangles);
bool api_builder_vertex(struct api_mesh_builder *b, double x, double y, double z);
/* The polygon ids[0..n-1] (n >= 3) as the fan (0 1 2) (0 2 3) ... */
bool api_builder_polygon(struct api_mesh_builder *b, const int *ids, size_t n);
/* Moves the arrays into *out; b is left empty. */
void api_builder_finish(struct api_mesh_builder *b, struct api_mesh *out);
/* Sets err for the builder's last failure: out of memory, or `code` with
 * "<where>: the mesh is too large" (where: "line 12", "mesh.faces[3]"). */
bool api_builder_fail(const struct api_mesh_builder *b, struct api_error *err, enum api_code code,
                      const char *where);

#endif

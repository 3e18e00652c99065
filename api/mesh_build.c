/*
 * mesh_build.c -- see mesh_build.h.
 */
#include "api/mesh_build.h"

#include <limits.h>
#include <stdlib.h>

#include "api/text_scan.h"

/* 3 * count must fit an int (the core's ids and CSR offsets). */
#define MAX_ELEMENTS ((size_t)INT_MAX / 3 - 1)

void api_builder_init(struct api_mesh_builder *b)
{
    b->xyz = NULL;
    b->tri = NULL;
    b->nv = b->nf = b->xyz_cap = b->tri_cap = 0;
    b->nomem = false;
}

void api_builder_free(struct api_mesh_builder *b)
{
    free(b->xyz);
    free(b->tri);
    api_builder_init(b);
}

static bool grow(struct api_mesh_builder *b, void **arr, size_t *cap, size_t count, size_t have,
                 size_t elem)
{
    if (count > MAX_ELEMENTS - have) {
        b->nomem = false;
        return false;
    }
    if (!api_grow(arr, cap, 3 * (have + count), elem)) {
        b->nomem = true;
        return false;
    }
    return true;
}

bool api_builder_reserve(struct api_mesh_builder *b, size_t vertices, size_t triangles)
{
    return grow(b, (void **)&b->xyz, &b->xyz_cap, vertices, b->nv, sizeof(double)) &&
           grow(b, (void **)&b->tri, &b->tri_cap, triangles, b->nf, sizeof(int));
}

bool api_builder_vertex(struct api_mesh_builder *b, double x, double y, double z)
{
    if (!grow(b, (void **)&b->xyz, &b->xyz_cap, 1, b->nv, sizeof(double)))
        return false;
    double *p = b->xyz + 3 * b->nv++;
    p[0] = x;
    p[1] = y;
    p[2] = z;
    return true;
}

bool api_builder_polygon(struct api_mesh_builder *b, const int *ids, size_t n)
{
    if (!grow(b, (void **)&b->tri, &b->tri_cap, n - 2, b->nf, sizeof(int)))
        return false;
    int *t = b->tri + 3 * b->nf;
    for (size_t k = 1; k + 1 < n; k++) {
        *t++ = ids[0];
        *t++ = ids[k];
        *t++ = ids[k + 1];
    }
    b->nf += n - 2;
    return true;
}

void api_builder_finish(struct api_mesh_builder *b, struct api_mesh *out)
{
    out->nv = (int)b->nv;
    out->nf = (int)b->nf;
    out->xyz = b->xyz;
    out->tri = b->tri;
    api_builder_init(b);
}

bool api_builder_fail(const struct api_mesh_builder *b, struct api_error *err, enum api_code code,
                      const char *where)
{
    if (b->nomem)
        return api_fail(err, API_CODE_OUT_OF_MEMORY, "%s: out of memory reading the mesh", where);
    return api_fail(err, code, "%s: the mesh is too large (ids must fit in %d)", where,
                    (int)MAX_ELEMENTS);
}

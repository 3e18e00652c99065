/*
 * json_mesh.c -- meshes as JSON: {"vertices": [[x,y,z],...],
 * "faces": [[a,b,c],...]} with 0-based ids (polygons fan-triangulated).
 * Parsed with cJSON; a document that is JSON but not such an object is
 * malformed_json_mesh, and errors name the field and the index, e.g.
 * "mesh.faces[3][1] is not an integer". Ids are range-checked by the core.
 */
#include "api/json.h"
#include "api/json_cut.h"
#include "api/mesh_build.h"
#include "api/mesh_io.h"
#include "api/text_scan.h"

#include <cjson/cJSON.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define NOT_A_MESH API_CODE_MALFORMED_JSON_MESH

/* True when j is a number holding an integer; one beyond an int is clamped
 * (out of range either way, and the core names it index_out_of_range). */
static bool json_int(const cJSON *j, int *out)
{
    if (!cJSON_IsNumber(j))
        return false;
    double x = j->valuedouble;
    if (!isfinite(x) || x != floor(x))
        return false;
    *out = x > INT_MAX ? INT_MAX : x < INT_MIN ? INT_MIN : (int)x;
    return true;
}

static bool read_vertices(const cJSON *jv, const char *field, struct api_mesh_builder *b,
                          struct api_error *err)
{
    int i = 0;
    if (!api_builder_reserve(b, (size_t)cJSON_GetArraySize(jv), 0))
        return api_builder_fail(b, err, NOT_A_MESH, field);
    for (const cJSON *v = jv->child; v; v = v->next, i++) {
        double x[3];
        if (!cJSON_IsArray(v) || cJSON_GetArraySize(v) != 3)
            return api_fail(err, NOT_A_MESH, "%s.vertices[%d] is not an array of 3 numbers", field,
                            i);
        int k = 0;
        for (const cJSON *c = v->child; c; c = c->next, k++) {
            if (!cJSON_IsNumber(c))
                return api_fail(err, NOT_A_MESH, "%s.vertices[%d][%d] is not a number", field, i,
                                k);
            x[k] = c->valuedouble;
        }
        api_builder_vertex(b, x[0], x[1], x[2]); /* reserved: cannot fail */
    }
    return true;
}

/* One face's ids into poly (room for n); false with err naming the entry. */
static bool read_face(const cJSON *f, const char *field, int i, int *poly, struct api_error *err)
{
    int k = 0;
    for (const cJSON *c = f->child; c; c = c->next, k++)
        if (!json_int(c, &poly[k]))
            return api_fail(err, NOT_A_MESH, "%s.faces[%d][%d] is not an integer", field, i, k);
    return true;
}

static bool read_faces(const cJSON *jf, const char *field, struct api_mesh_builder *b,
                       struct api_error *err)
{
    int *poly = NULL;
    size_t cap = 0;
    int i = 0;
    bool ok = true;
    for (const cJSON *f = jf->child; f && ok; f = f->next, i++) {
        int n = cJSON_IsArray(f) ? cJSON_GetArraySize(f) : -1;
        char where[64];
        if (n < 3) {
            ok = n < 0 ? api_fail(err, NOT_A_MESH, "%s.faces[%d] is not an array", field, i)
                       : api_fail(err, NOT_A_MESH, "%s.faces[%d] has %d vertices, needs at least 3",
                                  field, i, n);
        } else if (!api_grow((void **)&poly, &cap, (size_t)n, sizeof *poly)) {
            ok = api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory reading %s.faces", field);
        } else if ((ok = read_face(f, field, i, poly, err)) &&
                   !api_builder_polygon(b, poly, (size_t)n)) {
            snprintf(where, sizeof where, "%s.faces[%d]", field, i);
            ok = api_builder_fail(b, err, NOT_A_MESH, where);
        }
    }
    free(poly);
    return ok;
}

/* The mesh of obj into b, which may hold arrays read already (their
 * members in obj are then []); b is emptied either way. */
static bool mesh_into(const cJSON *obj, const char *field, struct api_mesh_builder *b,
                      struct api_mesh *out, struct api_error *err)
{
    bool ok = false;
    const cJSON *jv = cJSON_GetObjectItemCaseSensitive(obj, "vertices");
    const cJSON *jf = cJSON_GetObjectItemCaseSensitive(obj, "faces");
    if (!cJSON_IsObject(obj)) {
        api_fail(err, NOT_A_MESH, "%s is not an object with \"vertices\" and \"faces\"", field);
    } else if (!cJSON_IsArray(jv) || !cJSON_IsArray(jf)) {
        bool v = !cJSON_IsArray(jv);
        api_fail(err, NOT_A_MESH, "%s.%s is %s, expected an array", field, v ? "vertices" : "faces",
                 (v ? jv : jf) ? "not an array" : "missing");
    } else {
        ok = read_vertices(jv, field, b, err) && read_faces(jf, field, b, err);
    }
    if (!ok) {
        api_builder_free(b);
        return false;
    }
    api_builder_finish(b, out);
    return true;
}

bool api_mesh_from_cut(const struct cJSON *obj, const char *field, struct api_json_cut *c,
                       int place, struct api_mesh *out, struct api_error *err)
{
    return mesh_into(obj, field, &c->mesh[place], out, err);
}

bool api_mesh_read_json_max(const char *text, size_t len, long max_vertices, struct api_mesh *out,
                            struct api_error *err)
{
    struct api_json_cut c;
    if (!api_json_cut(text, len, max_vertices, &c, err))
        return false;
    cJSON *root = api_json_parse(c.rest, c.rest_len, &c, API_CODE_MALFORMED_JSON, "the mesh", err);
    bool ok = false;
    if (root) {
        /* A whole request document ({"mesh": {...}}) is accepted as well. */
        const cJSON *m = root;
        int place = API_CUT_ROOT;
        if (cJSON_IsObject(root) && !cJSON_GetObjectItemCaseSensitive(root, "vertices") &&
            cJSON_IsObject(cJSON_GetObjectItemCaseSensitive(root, "mesh"))) {
            m = cJSON_GetObjectItemCaseSensitive(root, "mesh");
            place = API_CUT_MESH;
        }
        ok = api_mesh_from_cut(m, "mesh", &c, place, out, err);
        cJSON_Delete(root);
    }
    api_json_cut_free(&c);
    return ok;
}

bool api_mesh_read_json(const char *text, size_t len, struct api_mesh *out, struct api_error *err)
{
    return api_mesh_read_json_max(text, len, 0, out, err);
}

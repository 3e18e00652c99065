/*
 * json_mesh.c -- meshes as JSON: {"vertices": [[x,y,z],...],
 * "faces": [[a,b,c],...]} with 0-based ids (polygons fan-triangulated).
 * Parsed with cJSON; errors name the field and the index, e.g.
 * "mesh.faces[3][1] is not an integer". Ids are range-checked by the core.
 */
#include "api/mesh_io.h"

#include <cjson/cJSON.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>

/* True when j is a number holding an integer that fits an int. */
static bool json_int(const cJSON *j, int *out)
{
    if (!cJSON_IsNumber(j))
        return false;
    double x = j->valuedouble;
    if (!(x == floor(x)) || x < INT_MIN || x > INT_MAX)
        return false;
    *out = (int)x;
    return true;
}

bool api_mesh_from_cjson(const struct cJSON *obj, const char *field, struct api_mesh *out,
                         struct api_error *err)
{
    if (!cJSON_IsObject(obj))
        return api_fail(err, API_CODE_BAD_PARAMETER,
                        "%s is not an object with \"vertices\" and \"faces\"", field);
    const cJSON *jv = cJSON_GetObjectItemCaseSensitive(obj, "vertices");
    const cJSON *jf = cJSON_GetObjectItemCaseSensitive(obj, "faces");
    if (!cJSON_IsArray(jv))
        return api_fail(err, API_CODE_BAD_PARAMETER, "%s.vertices is %s, expected an array", field,
                        jv ? "not an array" : "missing");
    if (!cJSON_IsArray(jf))
        return api_fail(err, API_CODE_BAD_PARAMETER, "%s.faces is %s, expected an array", field,
                        jf ? "not an array" : "missing");
    int nv = cJSON_GetArraySize(jv), nfaces = cJSON_GetArraySize(jf);
    if (nv > INT_MAX / 3)
        return api_fail(err, API_CODE_BAD_PARAMETER, "%s.vertices is too long", field);
    double *xyz = malloc(sizeof(double) * 3 * (size_t)(nv ? nv : 1));
    int *tri = NULL;
    size_t ntri = 0, cap = 0;
    if (!xyz)
        return api_fail(err, API_CODE_INTERNAL, "out of memory reading %s", field);
    int i = 0;
    for (const cJSON *v = jv->child; v; v = v->next, i++) {
        if (!cJSON_IsArray(v) || cJSON_GetArraySize(v) != 3) {
            api_fail(err, API_CODE_BAD_PARAMETER, "%s.vertices[%d] is not an array of 3 numbers",
                     field, i);
            goto cleanup_arrays;
        }
        int k = 0;
        for (const cJSON *c = v->child; c; c = c->next, k++) {
            if (!cJSON_IsNumber(c)) {
                api_fail(err, API_CODE_BAD_PARAMETER, "%s.vertices[%d][%d] is not a number", field,
                         i, k);
                goto cleanup_arrays;
            }
            xyz[3 * i + k] = c->valuedouble;
        }
    }
    i = 0;
    for (const cJSON *f = jf->child; f; f = f->next, i++) {
        int n = cJSON_IsArray(f) ? cJSON_GetArraySize(f) : -1;
        if (n < 3) {
            if (n < 0)
                api_fail(err, API_CODE_BAD_PARAMETER, "%s.faces[%d] is not an array", field, i);
            else
                api_fail(err, API_CODE_BAD_PARAMETER,
                         "%s.faces[%d] has %d vertices, needs at least 3", field, i, n);
            goto cleanup_arrays;
        }
        if (ntri + (size_t)n - 2 > (size_t)INT_MAX / 3) {
            api_fail(err, API_CODE_BAD_PARAMETER, "%s.faces is too long", field);
            goto cleanup_arrays;
        }
        size_t need = 3 * (ntri + (size_t)n - 2);
        if (need > cap) {
            size_t c = cap ? cap : 3 * (size_t)(nfaces > 0 ? nfaces : 1);
            while (c < need)
                c *= 2;
            int *t = realloc(tri, sizeof(int) * c);
            if (!t) {
                api_fail(err, API_CODE_INTERNAL, "out of memory reading %s", field);
                goto cleanup_arrays;
            }
            tri = t;
            cap = c;
        }
        const cJSON *c = f->child;
        int first, prev = 0;
        for (int k = 0; c; c = c->next, k++) {
            int id;
            if (!json_int(c, &id)) {
                api_fail(err, API_CODE_BAD_PARAMETER, "%s.faces[%d][%d] is not an integer", field,
                         i, k);
                goto cleanup_arrays;
            }
            if (k == 0) {
                first = id;
            } else if (k >= 2) {
                tri[3 * ntri] = first;
                tri[3 * ntri + 1] = prev;
                tri[3 * ntri + 2] = id;
                ntri++;
            }
            prev = id;
        }
    }
    out->nv = nv;
    out->nf = (int)ntri;
    out->xyz = xyz;
    out->tri = tri;
    return true;
cleanup_arrays:
    free(xyz);
    free(tri);
    return false;
}

bool api_mesh_read_json(const char *text, size_t len, struct api_mesh *out, struct api_error *err)
{
    const char *at = NULL; /* not cJSON_GetErrorPtr(): that is a global */
    cJSON *root = cJSON_ParseWithLengthOpts(text, len, &at, 0);
    if (!root) {
        long off = at && at >= text && at <= text + len ? (long)(at - text) : -1;
        return api_fail(err, API_CODE_MALFORMED_JSON, "the mesh is not valid JSON (near byte %ld)",
                        off);
    }
    /* A whole request document ({"mesh": {...}}) is accepted as well. */
    const cJSON *m = root;
    if (cJSON_IsObject(root) && !cJSON_GetObjectItemCaseSensitive(root, "vertices") &&
        cJSON_IsObject(cJSON_GetObjectItemCaseSensitive(root, "mesh")))
        m = cJSON_GetObjectItemCaseSensitive(root, "mesh");
    bool ok = api_mesh_from_cjson(m, "mesh", out, err);
    cJSON_Delete(root);
    return ok;
}

/*
 * directions_reader.c -- the direction field: one 3D vector per face, as
 * text lines "x y z" (blank lines and '#' comments skipped; commas accepted
 * as separators) or as a JSON array [[x,y,z], ...]. The count must equal the
 * face count (API_CODE_DIRECTIONS_COUNT, naming both numbers).
 *
 * Non-finite values ("nan", "inf", 1e999) are passed through unchanged: the
 * core rejects them with AP_EDIRECTIONS (422 bad_direction), naming the face.
 */
#include "api/json.h"
#include "api/mesh_io.h"
#include "api/text_scan.h"

#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>

static bool count_mismatch(struct api_error *err, size_t have, int nf)
{
    return api_fail(err, API_CODE_DIRECTIONS_COUNT,
                    "the direction field has %zu vectors, the mesh has %d faces (one per face)",
                    have, nf);
}

bool api_directions_from_cjson(const struct cJSON *arr, const char *field, int nf, double **out,
                               struct api_error *err)
{
    if (!cJSON_IsArray(arr))
        return api_fail(err, API_CODE_MALFORMED_DIRECTIONS,
                        "%s is not an array of [x, y, z] vectors", field);
    int n = cJSON_GetArraySize(arr);
    if (n != nf)
        return count_mismatch(err, (size_t)(n < 0 ? 0 : n), nf);
    double *d = malloc(sizeof(double) * 3 * (size_t)(nf ? nf : 1));
    if (!d)
        return api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory reading %s", field);
    int i = 0;
    for (const cJSON *v = arr->child; v; v = v->next, i++) {
        if (!cJSON_IsArray(v) || cJSON_GetArraySize(v) != 3) {
            free(d);
            return api_fail(err, API_CODE_MALFORMED_DIRECTIONS,
                            "%s[%d] is not an array of 3 numbers", field, i);
        }
        int k = 0;
        for (const cJSON *c = v->child; c; c = c->next, k++) {
            if (!cJSON_IsNumber(c)) {
                free(d);
                return api_fail(err, API_CODE_MALFORMED_DIRECTIONS, "%s[%d][%d] is not a number",
                                field, i, k);
            }
            d[3 * i + k] = c->valuedouble;
        }
    }
    *out = d;
    return true;
}

static bool read_json(const char *text, size_t len, int nf, double **out, struct api_error *err)
{
    cJSON *root =
        api_json_parse(text, len, API_CODE_MALFORMED_DIRECTIONS, "the direction field", err);
    if (!root)
        return false;
    bool ok = api_directions_from_cjson(root, "directions", nf, out, err);
    cJSON_Delete(root);
    return ok;
}

static bool is_sep(char c)
{
    return api_is_blank(c) || c == ',';
}

bool api_directions_read(const char *text, size_t len, int nf, double **out, struct api_error *err)
{
    const char *p = text, *end = text + len;
    while (p < end && (is_sep(*p) || *p == '\n'))
        p++;
    if (p < end && *p == '[')
        return read_json(text, len, nf, out, err);
    double *d = NULL;
    size_t n = 0, cap = 0;
    long line = 1;
    p = text;
    while (p < end) {
        while (p < end && is_sep(*p))
            p++;
        if (p < end && *p != '\n' && *p != '#') {
            if (!api_grow((void **)&d, &cap, 3 * (n + 1), sizeof(double))) {
                api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory reading the direction field");
                goto cleanup_d;
            }
            for (int k = 0; k < 3; k++) {
                while (p < end && is_sep(*p))
                    p++;
                if (p >= end || *p == '\n' || *p == '#') {
                    api_fail(err, API_CODE_MALFORMED_DIRECTIONS,
                             "line %ld: direction has %d components, needs 3 (x y z)", line, k);
                    goto cleanup_d;
                }
                if (!api_scan_double(&p, end, &d[3 * n + k]) ||
                    (p < end && !is_sep(*p) && *p != '\n' && *p != '#')) {
                    api_fail(err, API_CODE_MALFORMED_DIRECTIONS,
                             "line %ld: direction component %d is not a number", line, k + 1);
                    goto cleanup_d;
                }
            }
            while (p < end && is_sep(*p))
                p++;
            if (p < end && *p != '\n' && *p != '#') {
                api_fail(err, API_CODE_MALFORMED_DIRECTIONS,
                         "line %ld: direction has more than 3 components", line);
                goto cleanup_d;
            }
            n++;
        }
        const char *nl = memchr(p, '\n', (size_t)(end - p));
        p = nl ? nl + 1 : end;
        line++;
    }
    if (n != (size_t)nf) {
        count_mismatch(err, n, nf);
        goto cleanup_d;
    }
    if (!d && !(d = malloc(sizeof(double)))) { /* nf == 0: still a valid pointer */
        api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory reading the direction field");
        goto cleanup_d;
    }
    *out = d;
    return true;
cleanup_d:
    free(d);
    return false;
}

/*
 * directions_sparse.c -- reading a sparse direction field (see
 * directions_sparse.h for the forms and errors).
 */
#include "api/directions_sparse.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "api/json.h"
#include "api/text_scan.h"

static bool alloc_field(int nf, double **d, unsigned char **g, struct api_error *err)
{
    *d = calloc(3 * (size_t)(nf > 0 ? nf : 1), sizeof(double));
    *g = calloc((size_t)(nf > 0 ? nf : 1), 1);
    if (*d && *g)
        return true;
    free(*d);
    free(*g);
    return api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory reading the direction field");
}

/* [x, y, z] of numbers into v. */
static bool read_vector(const cJSON *a, double *v)
{
    if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != 3)
        return false;
    int k = 0;
    for (const cJSON *c = a->child; c; c = c->next, k++) {
        if (!cJSON_IsNumber(c))
            return false;
        v[k] = c->valuedouble;
    }
    return true;
}

static bool read_null_array(const cJSON *arr, const char *field, int nf, double *d,
                            unsigned char *g, struct api_error *err)
{
    int n = cJSON_GetArraySize(arr), i = 0;
    if (n != nf)
        return api_fail(err, API_CODE_DIRECTIONS_COUNT,
                        "%s has %d entries, the mesh has %d faces (one per face, null for none)",
                        field, n, nf);
    for (const cJSON *v = arr->child; v; v = v->next, i++) {
        if (cJSON_IsNull(v))
            continue;
        if (!read_vector(v, d + 3 * i))
            return api_fail(err, API_CODE_MALFORMED_DIRECTIONS,
                            "%s[%d] is neither [x, y, z] nor null", field, i);
        g[i] = 1;
    }
    return true;
}

static bool read_face_list(const cJSON *arr, const char *field, int nf, double *d, unsigned char *g,
                           struct api_error *err)
{
    int i = 0;
    for (const cJSON *o = arr->child; o; o = o->next, i++) {
        const cJSON *face = cJSON_GetObjectItemCaseSensitive(o, "face");
        const cJSON *vec = cJSON_GetObjectItemCaseSensitive(o, "vector");
        if (!cJSON_IsObject(o) || !cJSON_IsNumber(face) ||
            face->valuedouble != floor(face->valuedouble))
            return api_fail(err, API_CODE_MALFORMED_DIRECTIONS,
                            "%s[%d] is not {\"face\": integer, \"vector\": [x, y, z]}", field, i);
        double fd = face->valuedouble;
        if (!(fd >= 0 && fd < nf)) {
            struct ap_error ce;
            ap_error_set(&ce, AP_EFIELD_RANGE, fd >= 0 && fd < 2e9 ? (long)fd : -1L,
                         "%s[%d]: face %.0f does not exist (the mesh has %d faces, 0-based)", field,
                         i, fd, nf);
            return api_fail_core(err, &ce);
        }
        int f = (int)fd;
        if (g[f])
            return api_fail(err, API_CODE_MALFORMED_DIRECTIONS, "%s[%d]: face %d is given twice",
                            field, i, f);
        if (!read_vector(vec, d + 3 * f))
            return api_fail(err, API_CODE_MALFORMED_DIRECTIONS,
                            "%s[%d].vector is not an array of 3 numbers", field, i);
        g[f] = 1;
    }
    return true;
}

bool api_directions_sparse_from_cjson(const cJSON *arr, const char *field, int nf, double **out,
                                      unsigned char **given, struct api_error *err)
{
    if (!cJSON_IsArray(arr))
        return api_fail(err, API_CODE_MALFORMED_DIRECTIONS,
                        "%s is not an array ([x, y, z] or null per face, or {\"face\", "
                        "\"vector\"} objects)",
                        field);
    double *d;
    unsigned char *g;
    if (!alloc_field(nf, &d, &g, err))
        return false;
    bool list = !arr->child || cJSON_IsObject(arr->child);
    bool ok = list ? read_face_list(arr, field, nf, d, g, err)
                   : read_null_array(arr, field, nf, d, g, err);
    if (!ok) {
        free(d);
        free(g);
        return false;
    }
    *out = d;
    *given = g;
    return true;
}

static bool is_sep(char c)
{
    return api_is_blank(c) || c == ',';
}

/* One non-blank line [p, end) into v; false with *why set on bad syntax. */
static bool read_line(const char *p, const char *end, double *v, bool *has, const char **why)
{
    while (p < end && is_sep(*p))
        p++;
    if (p < end && *p == '-' && (p + 1 == end || is_sep(p[1]) || p[1] == '#')) {
        const char *q = p + 1;
        while (q < end && is_sep(*q))
            q++;
        *has = false;
        *why = "a '-' line takes nothing else";
        return q == end || *q == '#';
    }
    for (int k = 0; k < 3; k++) {
        while (p < end && is_sep(*p))
            p++;
        *why = "needs 3 numbers (x y z) or '-'";
        if (p >= end || *p == '#' || !api_scan_double(&p, end, &v[k]) ||
            (p < end && !is_sep(*p) && *p != '#'))
            return false;
    }
    while (p < end && is_sep(*p))
        p++;
    *has = true;
    *why = "has more than 3 numbers";
    return p == end || *p == '#';
}

static bool read_text(const char *text, size_t len, int nf, double *d, unsigned char *g,
                      struct api_error *err)
{
    const char *p = text, *end = text + len;
    long line = 1, n = 0;
    for (; p < end; line++) {
        const char *eol = p; /* a line ends at LF, CR or CRLF */
        while (eol < end && *eol != '\n' && *eol != '\r')
            eol++;
        const char *nl = eol < end ? eol + (*eol == '\r' && eol + 1 < end && eol[1] == '\n') : NULL;
        const char *q = p;
        while (q < eol && is_sep(*q))
            q++;
        if (q < eol && *q != '#') {
            double v[3] = {0, 0, 0};
            bool has;
            const char *why;
            if (!read_line(q, eol, v, &has, &why))
                return api_fail(err, API_CODE_MALFORMED_DIRECTIONS, "line %ld: a direction %s",
                                line, why);
            if (n < nf) {
                memcpy(d + 3 * n, v, sizeof v);
                g[n] = has;
            }
            n++;
        }
        p = nl ? nl + 1 : end;
    }
    if (n != nf)
        return api_fail(err, API_CODE_DIRECTIONS_COUNT,
                        "the direction field has %ld lines, the mesh has %d faces (one per face, "
                        "'-' for none)",
                        n, nf);
    return true;
}

bool api_directions_read_sparse(const char *text, size_t len, int nf, double **out,
                                unsigned char **given, struct api_error *err)
{
    const char *p = text, *end = text + len;
    while (p < end && (is_sep(*p) || *p == '\n'))
        p++;
    if (p < end && *p == '[') {
        cJSON *root = api_json_parse(text, len, NULL, API_CODE_MALFORMED_DIRECTIONS,
                                     "the direction field", err);
        if (!root)
            return false;
        bool ok = api_directions_sparse_from_cjson(root, "directions", nf, out, given, err);
        cJSON_Delete(root);
        return ok;
    }
    double *d;
    unsigned char *g;
    if (!alloc_field(nf, &d, &g, err))
        return false;
    if (!read_text(text, len, nf, d, g, err)) {
        free(d);
        free(g);
        return false;
    }
    *out = d;
    *given = g;
    return true;
}

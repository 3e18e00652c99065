/*
 * off_reader.c -- OFF meshes (Geomview/CGAL): a header "OFF" (or COFF,
 * NOFF, ... whose extra per-vertex values are skipped), the counts
 * "nv nf ne", nv lines "x y z ...", then nf lines "n i_1 ... i_n ..."
 * with 0-based ids (polygons fan-triangulated, trailing colour values
 * ignored). '#' starts a comment. Errors name the 1-based line.
 */
#include "api/mesh_io.h"
#include "api/text_scan.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>

struct scan {
    const char *p, *end;
    long line;
};

/* Skips blanks, newlines and comments; false at the end of the text. */
static bool next_token(struct scan *s)
{
    while (s->p < s->end) {
        char c = *s->p;
        if (c == '\n') {
            s->line++;
            s->p++;
        } else if (api_is_blank(c)) {
            s->p++;
        } else if (c == '#') {
            while (s->p < s->end && *s->p != '\n')
                s->p++;
        } else {
            return true;
        }
    }
    return false;
}

/* Skips the rest of the current line (extra values, comments). */
static void skip_line(struct scan *s)
{
    const char *nl = memchr(s->p, '\n', (size_t)(s->end - s->p));
    s->p = nl ? nl : s->end;
}

static bool token_ended(const struct scan *s)
{
    return s->p >= s->end || api_is_blank(*s->p) || *s->p == '\n' || *s->p == '#';
}

static bool read_count(struct scan *s, const char *what, long long max, long long *out,
                       struct api_error *err)
{
    if (!next_token(s))
        return api_fail(err, API_CODE_MALFORMED_OBJ, "line %ld: OFF header has no %s count",
                        s->line, what);
    if (!api_scan_llong(&s->p, s->end, out) || !token_ended(s) || *out < 0 || *out > max)
        return api_fail(err, API_CODE_MALFORMED_OBJ,
                        "line %ld: OFF %s count is not a non-negative integer", s->line, what);
    return true;
}

bool api_mesh_read_off(const char *text, size_t len, struct api_mesh *out, struct api_error *err)
{
    struct scan s = {text, text + len, 1};
    double *xyz = NULL;
    int *tri = NULL;
    long long *poly = NULL;
    size_t tri_cap = 0, poly_cap = 0, nf = 0;
    long long nv, nfaces, ne;
    if (len >= 3 && memcmp(s.p, "\xEF\xBB\xBF", 3) == 0)
        s.p += 3;
    if (!next_token(&s))
        return api_fail(err, API_CODE_MALFORMED_OBJ, "line 1: empty OFF file");
    const char *h = s.p;
    while (!token_ended(&s))
        s.p++;
    size_t hl = (size_t)(s.p - h);
    if (hl < 3 || memcmp(s.p - 3, "OFF", 3) != 0 || strspn(h, "STCN") < hl - 3)
        return api_fail(err, API_CODE_MALFORMED_OBJ, "line %ld: not an OFF header", s.line);
    if (!read_count(&s, "vertex", INT_MAX / 3, &nv, err) ||
        !read_count(&s, "face", INT_MAX / 3, &nfaces, err))
        return false;
    long counts_line = s.line;
    if (next_token(&s) && s.line == counts_line && api_scan_llong(&s.p, s.end, &ne))
        skip_line(&s);               /* the edge count: optional, unused */
    if (nv > (long long)len / 6 + 1) /* each vertex takes at least "0 0 0\n" */
        return api_fail(err, API_CODE_MALFORMED_OBJ,
                        "line %ld: the header promises %lld vertices, more than the file holds",
                        counts_line, nv);
    xyz = malloc(sizeof(double) * 3 * (size_t)(nv ? nv : 1));
    if (!xyz)
        return api_fail(err, API_CODE_INTERNAL, "out of memory reading the OFF vertices");
    for (long long i = 0; i < nv; i++) {
        for (int k = 0; k < 3; k++) {
            if (!next_token(&s)) {
                api_fail(err, API_CODE_MALFORMED_OBJ,
                         "line %ld: the file ends after %lld of %lld vertices", s.line, i, nv);
                goto cleanup_arrays;
            }
            if (!api_scan_double(&s.p, s.end, &xyz[3 * i + k]) || !token_ended(&s)) {
                api_fail(err, API_CODE_MALFORMED_OBJ,
                         "line %ld: vertex %lld coordinate %d is not a number", s.line, i, k + 1);
                goto cleanup_arrays;
            }
        }
        skip_line(&s);
    }
    for (long long f = 0; f < nfaces; f++) {
        long long n;
        if (!next_token(&s)) {
            api_fail(err, API_CODE_MALFORMED_OBJ,
                     "line %ld: the file ends after %lld of %lld faces", s.line, f, nfaces);
            goto cleanup_arrays;
        }
        if (!api_scan_llong(&s.p, s.end, &n) || !token_ended(&s) || n < 0) {
            api_fail(err, API_CODE_MALFORMED_OBJ,
                     "line %ld: face %lld does not start with its vertex count", s.line, f);
            goto cleanup_arrays;
        }
        if (n > (long long)(s.end - s.p) / 2 + 1) { /* each id takes at least " 0" */
            api_fail(err, API_CODE_MALFORMED_OBJ,
                     "line %ld: face %lld claims %lld vertices, more than the file holds", s.line,
                     f, n);
            goto cleanup_arrays;
        }
        if (n < 3) {
            api_fail(err, API_CODE_MALFORMED_OBJ,
                     "line %ld: face %lld has %lld vertices, needs at least 3", s.line, f, n);
            goto cleanup_arrays;
        }
        if (!api_grow((void **)&poly, &poly_cap, (size_t)n, sizeof(long long)) ||
            nf + (size_t)n - 2 >= (size_t)INT_MAX / 3 ||
            !api_grow((void **)&tri, &tri_cap, 3 * (nf + (size_t)n - 2), sizeof(int))) {
            api_fail(err, API_CODE_MALFORMED_OBJ, "line %ld: face %lld is too large", s.line, f);
            goto cleanup_arrays;
        }
        for (long long k = 0; k < n; k++) {
            long long id;
            if (!next_token(&s) || !api_scan_llong(&s.p, s.end, &id) || !token_ended(&s)) {
                api_fail(err, API_CODE_MALFORMED_OBJ,
                         "line %ld: face %lld corner %lld is not a vertex id", s.line, f, k + 1);
                goto cleanup_arrays;
            }
            /* Range is the core's check; clamp so it still sees out of range. */
            poly[k] = id < INT_MIN ? INT_MIN : id > INT_MAX ? INT_MAX : id;
        }
        skip_line(&s);
        for (long long k = 1; k + 1 < n; k++) {
            tri[3 * nf] = (int)poly[0];
            tri[3 * nf + 1] = (int)poly[k];
            tri[3 * nf + 2] = (int)poly[k + 1];
            nf++;
        }
    }
    free(poly);
    out->nv = (int)nv;
    out->nf = (int)nf;
    out->xyz = xyz;
    out->tri = tri;
    return true;
cleanup_arrays:
    free(xyz);
    free(tri);
    free(poly);
    return false;
}

/*
 * obj_reader.c -- Wavefront OBJ meshes: "v x y z" and "f a b c ..." records.
 *
 * Face corners may be "a", "a/t", "a//n" or "a/t/n" (only a is used); a
 * negative a counts back from the last vertex read so far (-1 is the last);
 * a polygon (a b c d ...) becomes the fan (a b c) (a c d) ... Every other
 * record (vt, vn, g, o, s, usemtl, mtllib, l, p, ...) and '#' comments are
 * ignored. Ids are made 0-based; whether they are below nv is the core's
 * check (it names the face), 0 or a negative id before the first vertex is a
 * syntax error here. Errors name the 1-based line.
 */
#include "api/mesh_io.h"
#include "api/text_scan.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>

struct obj_state {
    double *xyz;
    int *tri;
    long long *poly; /* the corners of the face being read */
    size_t xyz_cap, tri_cap, poly_cap;
    size_t nv, nf;
};

static const char *skip_blank(const char *p, const char *end)
{
    while (p < end && api_is_blank(*p))
        p++;
    return p;
}

static bool at_field_end(const char *p, const char *end)
{
    return p >= end || api_is_blank(*p) || *p == '\n' || *p == '#';
}

static bool read_vertex(struct obj_state *s, const char **pp, const char *end, long line,
                        struct api_error *err)
{
    const char *p = *pp;
    if (s->nv >= (size_t)INT_MAX / 3)
        return api_fail(err, API_CODE_MALFORMED_OBJ, "line %ld: too many vertices", line);
    if (!api_grow((void **)&s->xyz, &s->xyz_cap, 3 * (s->nv + 1), sizeof(double)))
        return api_fail(err, API_CODE_INTERNAL, "out of memory reading the OBJ vertices");
    double *v = s->xyz + 3 * s->nv;
    for (int k = 0; k < 3; k++) {
        p = skip_blank(p, end);
        if (at_field_end(p, end))
            return api_fail(err, API_CODE_MALFORMED_OBJ,
                            "line %ld: vertex has %d coordinates, needs 3", line, k);
        if (!api_scan_double(&p, end, &v[k]) || !at_field_end(p, end))
            return api_fail(err, API_CODE_MALFORMED_OBJ,
                            "line %ld: vertex coordinate %d is not a number", line, k + 1);
    }
    /* An optional w or colour may follow; ignored. */
    s->nv++;
    *pp = p;
    return true;
}

static bool read_face(struct obj_state *s, const char **pp, const char *end, long line,
                      struct api_error *err)
{
    const char *p = *pp;
    size_t n = 0;
    for (;;) {
        p = skip_blank(p, end);
        if (at_field_end(p, end))
            break;
        long long id;
        if (!api_scan_llong(&p, end, &id))
            return api_fail(err, API_CODE_MALFORMED_OBJ,
                            "line %ld: face corner %zu is not a vertex number", line, n + 1);
        if (p < end && *p == '/') /* texture and normal ids: skipped */
            while (p < end && !at_field_end(p, end))
                p++;
        if (!at_field_end(p, end))
            return api_fail(err, API_CODE_MALFORMED_OBJ,
                            "line %ld: face corner %zu is not a vertex number", line, n + 1);
        if (id == 0)
            return api_fail(err, API_CODE_MALFORMED_OBJ,
                            "line %ld: face corner %zu is 0; OBJ vertex numbers start at 1", line,
                            n + 1);
        long long v0 = id > 0 ? id - 1 : (long long)s->nv + id;
        if (v0 < 0)
            return api_fail(err, API_CODE_MALFORMED_OBJ,
                            "line %ld: face corner %zu (%lld) refers before the first vertex", line,
                            n + 1, id);
        if (v0 > INT_MAX)
            v0 = INT_MAX; /* out of range either way: the core names it */
        if (!api_grow((void **)&s->poly, &s->poly_cap, n + 1, sizeof(long long)))
            return api_fail(err, API_CODE_INTERNAL, "out of memory reading the OBJ faces");
        s->poly[n++] = v0;
    }
    if (n < 3)
        return api_fail(err, API_CODE_MALFORMED_OBJ,
                        "line %ld: face has %zu vertices, needs at least 3", line, n);
    if (s->nf + (n - 2) >= (size_t)INT_MAX / 3)
        return api_fail(err, API_CODE_MALFORMED_OBJ, "line %ld: too many faces", line);
    if (!api_grow((void **)&s->tri, &s->tri_cap, 3 * (s->nf + n - 2), sizeof(int)))
        return api_fail(err, API_CODE_INTERNAL, "out of memory reading the OBJ faces");
    int *t = s->tri + 3 * s->nf;
    for (size_t k = 1; k + 1 < n; k++) {
        *t++ = (int)s->poly[0];
        *t++ = (int)s->poly[k];
        *t++ = (int)s->poly[k + 1];
    }
    s->nf += n - 2;
    *pp = p;
    return true;
}

bool api_mesh_read_obj(const char *text, size_t len, struct api_mesh *out, struct api_error *err)
{
    struct obj_state s;
    memset(&s, 0, sizeof s);
    const char *p = text, *end = text + len;
    long line = 1;
    bool ok = true;
    if (len >= 3 && memcmp(p, "\xEF\xBB\xBF", 3) == 0)
        p += 3;
    while (p < end) {
        p = skip_blank(p, end);
        if (p < end && (p[0] == 'v' || p[0] == 'f') &&
            (p + 1 == end || api_is_blank(p[1]) || p[1] == '\n')) {
            const char *q = p + 1;
            ok = p[0] == 'v' ? read_vertex(&s, &q, end, line, err)
                             : read_face(&s, &q, end, line, err);
            if (!ok)
                goto cleanup_state;
            p = q;
        }
        /* The rest of the line: a comment, an ignored record or trailing bytes. */
        const char *nl = memchr(p, '\n', (size_t)(end - p));
        p = nl ? nl + 1 : end;
        line++;
    }
    out->nv = (int)s.nv;
    out->nf = (int)s.nf;
    out->xyz = s.xyz;
    out->tri = s.tri;
    free(s.poly);
    return true;
cleanup_state:
    free(s.xyz);
    free(s.tri);
    free(s.poly);
    return false;
}

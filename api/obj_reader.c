/*
 * obj_reader.c -- Wavefront OBJ meshes: "v x y z" and "f a b c ..." records.
 *
 * Face corners may be "a", "a/t", "a//n" or "a/t/n" (only a is used); a
 * negative a counts back from the last vertex read so far (-1 is the last);
 * a polygon becomes a fan (api/mesh_build.c). Every other record (vt, vn, g,
 * o, s, usemtl, mtllib, l, p, ...) and '#' comments are ignored. Ids are made
 * 0-based; whether they are below nv is the core's check (it names the
 * face), 0 or a negative id before the first vertex is a syntax error here.
 * Lines end at LF, CRLF or a lone CR. Errors name the 1-based line.
 */
#include "api/mesh_build.h"
#include "api/mesh_io.h"
#include "api/text_scan.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct obj_state {
    struct api_mesh_builder b;
    int *poly; /* the corners of the face being read */
    size_t poly_cap;
    long line;
};

static bool is_eol(char c)
{
    return c == '\n' || c == '\r';
}

static const char *skip_blank(const char *p, const char *end)
{
    while (p < end && api_is_blank(*p) && *p != '\r')
        p++;
    return p;
}

static bool at_field_end(const char *p, const char *end)
{
    return p >= end || api_is_blank(*p) || is_eol(*p) || *p == '#';
}

static bool builder_failed(struct obj_state *s, struct api_error *err)
{
    char where[32];
    snprintf(where, sizeof where, "line %ld", s->line);
    return api_builder_fail(&s->b, err, API_CODE_MALFORMED_OBJ, where);
}

static bool read_vertex(struct obj_state *s, const char **pp, const char *end,
                        struct api_error *err)
{
    const char *p = *pp;
    double v[3];
    for (int k = 0; k < 3; k++) {
        p = skip_blank(p, end);
        if (at_field_end(p, end))
            return api_fail(err, API_CODE_MALFORMED_OBJ,
                            "line %ld: vertex has %d coordinates, needs 3", s->line, k);
        if (!api_scan_double(&p, end, &v[k]) || !at_field_end(p, end))
            return api_fail(err, API_CODE_MALFORMED_OBJ,
                            "line %ld: vertex coordinate %d is not a number", s->line, k + 1);
    }
    if (!api_builder_vertex(&s->b, v[0], v[1], v[2])) /* an optional w or colour: ignored */
        return builder_failed(s, err);
    *pp = p;
    return true;
}

/* One corner "a[/t[/n]]" as a 0-based id (clamped to INT_MAX: out of range
 * either way, and the core names it). */
static bool read_corner(struct obj_state *s, const char **pp, const char *end, size_t n, int *id,
                        struct api_error *err)
{
    long long v;
    if (!api_scan_llong(pp, end, &v))
        return api_fail(err, API_CODE_MALFORMED_OBJ,
                        "line %ld: face corner %zu is not a vertex number", s->line, n + 1);
    if (*pp < end && **pp == '/') /* texture and normal ids: skipped */
        while (*pp < end && !at_field_end(*pp, end))
            (*pp)++;
    if (!at_field_end(*pp, end))
        return api_fail(err, API_CODE_MALFORMED_OBJ,
                        "line %ld: face corner %zu is not a vertex number", s->line, n + 1);
    if (v == 0)
        return api_fail(err, API_CODE_MALFORMED_OBJ,
                        "line %ld: face corner %zu is 0; OBJ vertex numbers start at 1", s->line,
                        n + 1);
    long long v0 = v > 0 ? v - 1 : (long long)s->b.nv + v;
    if (v0 < 0)
        return api_fail(err, API_CODE_MALFORMED_OBJ,
                        "line %ld: face corner %zu (%lld) refers before the first vertex", s->line,
                        n + 1, v);
    *id = v0 > INT_MAX ? INT_MAX : (int)v0;
    return true;
}

static bool read_face(struct obj_state *s, const char **pp, const char *end, struct api_error *err)
{
    const char *p = *pp;
    size_t n = 0;
    for (;;) {
        p = skip_blank(p, end);
        if (at_field_end(p, end))
            break;
        if (!api_grow((void **)&s->poly, &s->poly_cap, n + 1, sizeof *s->poly))
            return api_fail(err, API_CODE_OUT_OF_MEMORY, "line %ld: out of memory", s->line);
        if (!read_corner(s, &p, end, n, &s->poly[n], err))
            return false;
        n++;
    }
    if (n < 3)
        return api_fail(err, API_CODE_MALFORMED_OBJ,
                        "line %ld: face has %zu vertices, needs at least 3", s->line, n);
    if (!api_builder_polygon(&s->b, s->poly, n))
        return builder_failed(s, err);
    *pp = p;
    return true;
}

/* p past the end of its line (LF, CRLF or CR). */
static const char *next_line(const char *p, const char *end)
{
    while (p < end && !is_eol(*p))
        p++;
    if (p < end && *p == '\r' && ++p < end && *p == '\n')
        return p + 1;
    return p < end && *p == '\n' ? p + 1 : p;
}

bool api_mesh_read_obj(const char *text, size_t len, struct api_mesh *out, struct api_error *err)
{
    struct obj_state s = {.poly = NULL, .poly_cap = 0, .line = 1};
    const char *end = text + len, *p = api_skip_bom(text, end);
    bool ok = true;
    api_builder_init(&s.b);
    for (; p < end && ok; s.line++) {
        p = skip_blank(p, end);
        if (p < end && (p[0] == 'v' || p[0] == 'f') && at_field_end(p + 1, end) &&
            (p + 1 == end || p[1] != '#')) {
            const char *q = p + 1;
            ok = p[0] == 'v' ? read_vertex(&s, &q, end, err) : read_face(&s, &q, end, err);
            p = q;
        }
        /* The rest of the line: a comment, an ignored record or trailing bytes. */
        p = next_line(p, end);
    }
    free(s.poly);
    if (!ok) {
        api_builder_free(&s.b);
        return false;
    }
    api_builder_finish(&s.b, out);
    return true;
}

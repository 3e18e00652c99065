/*
 * off_reader.c -- OFF meshes (Geomview/CGAL): a header "OFF" (or COFF,
 * NOFF, ... whose extra per-vertex values are skipped), the counts
 * "nv nf ne", nv lines "x y z ...", then nf lines "n i_1 ... i_n ..."
 * with 0-based ids (polygons fan-triangulated, trailing colour values
 * ignored). '#' starts a comment. Counts the file's size cannot back are
 * refused before anything is allocated. Errors name the 1-based line.
 */
#include "api/mesh_build.h"
#include "api/mesh_io.h"
#include "api/text_scan.h"

#include <limits.h>
#include <stdio.h>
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

static bool malformed(const struct scan *s, struct api_error *err, const char *what)
{
    return api_fail(err, API_CODE_MALFORMED_OFF, "line %ld: %s", s->line, what);
}

static bool read_llong(struct scan *s, long long *out)
{
    return next_token(s) && api_scan_llong(&s->p, s->end, out) && token_ended(s);
}

/* "OFF" (with optional S/T/C/N prefixes), then the vertex and face counts
 * and the optional edge count. */
static bool read_header(struct scan *s, long long *nv, long long *nf, struct api_error *err)
{
    long long ne;
    if (!next_token(s))
        return malformed(s, err, "empty OFF file");
    const char *h = s->p;
    while (!token_ended(s))
        s->p++;
    size_t hl = (size_t)(s->p - h);
    if (hl < 3 || memcmp(s->p - 3, "OFF", 3) != 0 || strspn(h, "STCN") < hl - 3)
        return malformed(s, err, "not an OFF header");
    if (!read_llong(s, nv) || *nv < 0 || *nv > INT_MAX / 3)
        return malformed(s, err, "the OFF vertex count is not a non-negative integer");
    if (!read_llong(s, nf) || *nf < 0 || *nf > INT_MAX / 3)
        return malformed(s, err, "the OFF face count is not a non-negative integer");
    long counts_line = s->line;
    if (next_token(s) && s->line == counts_line && api_scan_llong(&s->p, s->end, &ne))
        skip_line(s);                             /* the edge count: optional, unused */
    if (*nv > (long long)(s->end - s->p) / 6 + 1) /* each vertex takes at least "0 0 0\n" */
        return api_fail(err, API_CODE_MALFORMED_OFF,
                        "line %ld: the header promises %lld vertices, more than the file holds",
                        counts_line, *nv);
    return true;
}

static bool read_vertices(struct scan *s, long long nv, struct api_mesh_builder *b,
                          struct api_error *err)
{
    if (!api_builder_reserve(b, (size_t)nv, 0))
        return api_builder_fail(b, err, API_CODE_MALFORMED_OFF, "the OFF header");
    for (long long i = 0; i < nv; i++) {
        double x[3];
        for (int k = 0; k < 3; k++) {
            if (!next_token(s))
                return api_fail(err, API_CODE_MALFORMED_OFF,
                                "line %ld: the file ends after %lld of %lld vertices", s->line, i,
                                nv);
            if (!api_scan_double(&s->p, s->end, &x[k]) || !token_ended(s))
                return api_fail(err, API_CODE_MALFORMED_OFF,
                                "line %ld: vertex %lld coordinate %d is not a number", s->line, i,
                                k + 1);
        }
        api_builder_vertex(b, x[0], x[1], x[2]); /* reserved: cannot fail */
        skip_line(s);
    }
    return true;
}

/* One face "n i_1 ... i_n" into poly (grown as needed). */
static bool read_face(struct scan *s, long long f, int **poly, size_t *cap, size_t *n,
                      struct api_error *err)
{
    long long count;
    if (!next_token(s))
        return api_fail(err, API_CODE_MALFORMED_OFF, "line %ld: the file ends after %lld faces",
                        s->line, f);
    if (!api_scan_llong(&s->p, s->end, &count) || !token_ended(s) || count < 3)
        return api_fail(err, API_CODE_MALFORMED_OFF,
                        "line %ld: face %lld does not start with a vertex count of 3 or more",
                        s->line, f);
    if (count > (long long)(s->end - s->p) / 2 + 1) /* each id takes at least " 0" */
        return api_fail(err, API_CODE_MALFORMED_OFF,
                        "line %ld: face %lld claims %lld vertices, more than the file holds",
                        s->line, f, count);
    if (!api_grow((void **)poly, cap, (size_t)count, sizeof **poly))
        return api_fail(err, API_CODE_OUT_OF_MEMORY, "line %ld: out of memory", s->line);
    for (long long k = 0; k < count; k++) {
        long long id;
        if (!read_llong(s, &id))
            return api_fail(err, API_CODE_MALFORMED_OFF,
                            "line %ld: face %lld corner %lld is not a vertex id", s->line, f,
                            k + 1);
        /* Range is the core's check; clamp so it still sees out of range. */
        (*poly)[k] = id < INT_MIN ? INT_MIN : id > INT_MAX ? INT_MAX : (int)id;
    }
    skip_line(s);
    *n = (size_t)count;
    return true;
}

static bool read_faces(struct scan *s, long long nf, struct api_mesh_builder *b,
                       struct api_error *err)
{
    int *poly = NULL;
    size_t cap = 0, n = 0;
    bool ok = true;
    for (long long f = 0; f < nf && ok; f++) {
        ok = read_face(s, f, &poly, &cap, &n, err);
        if (ok && !api_builder_polygon(b, poly, n)) {
            char where[32];
            snprintf(where, sizeof where, "line %ld", s->line);
            ok = api_builder_fail(b, err, API_CODE_MALFORMED_OFF, where);
        }
    }
    free(poly);
    return ok;
}

bool api_mesh_read_off(const char *text, size_t len, struct api_mesh *out, struct api_error *err)
{
    struct scan s = {api_skip_bom(text, text + len), text + len, 1};
    struct api_mesh_builder b;
    long long nv, nf;
    api_builder_init(&b);
    if (!read_header(&s, &nv, &nf, err) || !read_vertices(&s, nv, &b, err) ||
        !read_faces(&s, nf, &b, err)) {
        api_builder_free(&b);
        return false;
    }
    api_builder_finish(&b, out);
    return true;
}

/*
 * json_cut.c -- see json_cut.h. The scan follows the root object and its
 * "mesh" object member by member and skips every other value by matching
 * brackets and strings only: cJSON checks the syntax of what it skipped
 * when it parses the rest. The arrays it reads it checks itself, fully.
 */
#include "api/json_cut.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/text_scan.h"

#define NESTING_LIMIT 1000 /* cJSON's CJSON_NESTING_LIMIT */
#define NOT_A_MESH    API_CODE_MALFORMED_JSON_MESH

struct scan {
    const char *text, *p, *end;
    long max_vertices;
    struct api_json_cut *c;
    struct api_error *err;
    bool failed; /* err is set: the document is refused */
};

static bool is_digit(char ch)
{
    return ch >= '0' && ch <= '9';
}

static void ws(struct scan *s)
{
    while (s->p < s->end && (unsigned char)*s->p <= 32) /* as cJSON skips */
        s->p++;
}

static bool at(const struct scan *s, char ch)
{
    return s->p < s->end && *s->p == ch;
}

static bool skip_string(struct scan *s) /* at '"' */
{
    const char *p = s->p + 1;
    while (p < s->end && *p != '"')
        p += *p == '\\' ? 2 : 1;
    if (p >= s->end)
        return false;
    s->p = p + 1;
    return true;
}

/* Skips one value by its brackets and strings; false where the scan
 * cannot follow (cJSON will say why). */
static bool skip_value(struct scan *s)
{
    if (s->p >= s->end)
        return false;
    if (*s->p == '"')
        return skip_string(s);
    if (*s->p != '[' && *s->p != '{') {
        const char *p0 = s->p;
        while (s->p < s->end && (unsigned char)*s->p > 32 && !strchr(",]}:", *s->p))
            s->p++;
        return s->p > p0;
    }
    int depth = 0;
    do {
        if (s->p >= s->end)
            return false;
        char ch = *s->p;
        if (ch == '"') {
            if (!skip_string(s))
                return false;
            continue;
        }
        if (ch == '[' || ch == '{')
            depth++;
        else if (ch == ']' || ch == '}')
            depth--;
        s->p++;
    } while (depth > 0 && depth <= NESTING_LIMIT);
    return depth == 0;
}

/* Refuses the document; always false. */
#define FAIL(s, ...) ((s)->failed = true, api_fail((s)->err, __VA_ARGS__))

static bool syntax_error(struct scan *s)
{
    return FAIL(s, API_CODE_MALFORMED_JSON, "the mesh is not valid JSON (near byte %ld)",
                (long)(s->p - s->text));
}

/* Where an element of the wrong kind is: true if JSON of another shape
 * starts there (malformed_json_mesh), false if no JSON value does. */
static bool value_starts(const struct scan *s)
{
    static const char *const literals[] = {"true", "false", "null"};
    if (s->p >= s->end)
        return false;
    for (int k = 0; k < 3; k++)
        if (*s->p == literals[k][0]) {
            size_t n = strlen(literals[k]);
            return (size_t)(s->end - s->p) >= n && !memcmp(s->p, literals[k], n);
        }
    return *s->p != '\0' && strchr("\"{[-0123456789", *s->p) != NULL;
}

/* A JSON number (RFC 8259 §6) into *x, as strtod reads it. */
static bool read_number(struct scan *s, double *x)
{
    const char *p = s->p, *end = s->end;
    if (p < end && *p == '-')
        p++;
    if (p >= end || !is_digit(*p))
        return false;
    if (*p == '0')
        p++;
    else
        while (p < end && is_digit(*p))
            p++;
    if (p < end && *p == '.') {
        if (++p >= end || !is_digit(*p))
            return false;
        while (p < end && is_digit(*p))
            p++;
    }
    if (p < end && (*p == 'e' || *p == 'E')) {
        if (++p < end && (*p == '+' || *p == '-'))
            p++;
        if (p >= end || !is_digit(*p))
            return false;
        while (p < end && is_digit(*p))
            p++;
    }
    const char *q = s->p;
    if (p - q < 100) { /* api_scan_double's strtod copy holds 127 bytes */
        if (!api_scan_double(&q, p, x) || q != p)
            return false;
    } else {
        char *copy = strndup(s->p, (size_t)(p - s->p));
        if (!copy)
            return false;
        *x = strtod(copy, NULL);
        free(copy);
    }
    s->p = p;
    return true;
}

/* A number where one belongs: entry [i][k] of the vertices or faces. */
static bool element(struct scan *s, double *x, bool face, long i, long k)
{
    if (s->p < s->end && (*s->p == '-' || is_digit(*s->p)))
        return read_number(s, x) || syntax_error(s);
    if (!value_starts(s))
        return syntax_error(s);
    if (face)
        return FAIL(s, NOT_A_MESH, "mesh.faces[%ld][%ld] is not an integer", i, k);
    return FAIL(s, NOT_A_MESH, "mesh.vertices[%ld][%ld] is not a number", i, k);
}

#define NOT_3 "mesh.vertices[%ld] is not an array of 3 numbers"

static bool read_vertex(struct scan *s, long i, double x[3])
{
    if (!at(s, '['))
        return value_starts(s) ? FAIL(s, NOT_A_MESH, NOT_3, i) : syntax_error(s);
    s->p++;
    for (int k = 0; k < 3; k++) {
        ws(s);
        if (at(s, ']'))
            return FAIL(s, NOT_A_MESH, NOT_3, i);
        if (!element(s, &x[k], false, i, k))
            return false;
        ws(s);
        if (k == 2)
            break;
        if (!at(s, ','))
            return at(s, ']') ? FAIL(s, NOT_A_MESH, NOT_3, i) : syntax_error(s);
        s->p++;
    }
    if (at(s, ','))
        return FAIL(s, NOT_A_MESH, NOT_3, i);
    if (!at(s, ']'))
        return syntax_error(s);
    s->p++;
    return true;
}

static bool builder_error(struct scan *s, const struct api_mesh_builder *b, const char *array,
                          long i)
{
    char where[64];
    snprintf(where, sizeof where, "mesh.%s[%ld]", array, i);
    s->failed = true;
    return api_builder_fail(b, s->err, NOT_A_MESH, where);
}

static bool vertex_entry(struct scan *s, long i, struct api_mesh_builder *b)
{
    double x[3];
    if (s->max_vertices > 0 && (long)b->nv >= s->max_vertices)
        return FAIL(s, API_CODE_TOO_MANY_VERTICES,
                    "the mesh has more than %ld vertices, the limit is %ld", s->max_vertices,
                    s->max_vertices);
    if (!read_vertex(s, i, x))
        return false;
    return api_builder_vertex(b, x[0], x[1], x[2]) || builder_error(s, b, "vertices", i);
}

/* One face's ids into the scan's polygon buffer; *n of them. */
static bool read_face(struct scan *s, long i, int **poly, size_t *cap, size_t *n)
{
    if (!at(s, '['))
        return value_starts(s) ? FAIL(s, NOT_A_MESH, "mesh.faces[%ld] is not an array", i)
                               : syntax_error(s);
    s->p++;
    ws(s);
    for (*n = 0; !at(s, ']');) {
        double x;
        if (!element(s, &x, true, i, (long)*n))
            return false;
        if (!isfinite(x) || x != floor(x))
            return FAIL(s, NOT_A_MESH, "mesh.faces[%ld][%ld] is not an integer", i, (long)*n);
        if (!api_grow((void **)poly, cap, *n + 1, sizeof **poly))
            return FAIL(s, API_CODE_OUT_OF_MEMORY, "out of memory reading mesh.faces[%ld]", i);
        /* past an int: out of range either way, the core names it */
        (*poly)[(*n)++] = x > INT_MAX ? INT_MAX : x < INT_MIN ? INT_MIN : (int)x;
        ws(s);
        if (at(s, ',')) {
            s->p++;
            ws(s);
        } else if (!at(s, ']')) {
            return syntax_error(s);
        }
    }
    s->p++;
    return true;
}

struct face_buf {
    int *poly;
    size_t cap;
};

static bool face_entry(struct scan *s, long i, struct api_mesh_builder *b, struct face_buf *fb)
{
    size_t n = 0;
    if (!read_face(s, i, &fb->poly, &fb->cap, &n))
        return false;
    if (n < 3)
        return FAIL(s, NOT_A_MESH, "mesh.faces[%ld] has %ld vertices, needs at least 3", i,
                    (long)n);
    if (s->max_vertices > 0 && (long)(b->nf + n - 2) > 2 * s->max_vertices)
        return FAIL(s, API_CODE_TOO_MANY_VERTICES,
                    "the mesh has more than %ld triangles; a disk of at most %ld vertices (the "
                    "limit) has fewer",
                    2 * s->max_vertices, s->max_vertices);
    return api_builder_polygon(b, fb->poly, n) || builder_error(s, b, "faces", i);
}

#define NOT_DIR "directions[%ld] is neither [x, y, z] nor null"

static bool read_direction(struct scan *s, long i, double v[3])
{
    s->p++; /* '[' */
    for (int k = 0; k < 3; k++) {
        ws(s);
        if (s->p < s->end && (*s->p == '-' || is_digit(*s->p))) {
            if (!read_number(s, &v[k]))
                return syntax_error(s);
        } else {
            return value_starts(s) || at(s, ']')
                       ? FAIL(s, API_CODE_MALFORMED_DIRECTIONS, NOT_DIR, i)
                       : syntax_error(s);
        }
        ws(s);
        if (!at(s, k == 2 ? ']' : ','))
            return at(s, ',') || at(s, ']') ? FAIL(s, API_CODE_MALFORMED_DIRECTIONS, NOT_DIR, i)
                                            : syntax_error(s);
        s->p++;
    }
    return true;
}

static bool direction_entry(struct scan *s, long i)
{
    struct api_json_cut *c = s->c;
    if (s->max_vertices > 0 && i >= 2 * s->max_vertices)
        return FAIL(s, API_CODE_DIRECTIONS_COUNT,
                    "directions has more than %ld entries; a mesh of at most %ld vertices (the "
                    "limit) has fewer faces",
                    2 * s->max_vertices, s->max_vertices);
    if (!api_grow((void **)&c->dirs, &c->dirs_cap, (size_t)i + 1, 3 * sizeof *c->dirs) ||
        !api_grow((void **)&c->given, &c->given_cap, (size_t)i + 1, 1))
        return FAIL(s, API_CODE_OUT_OF_MEMORY, "out of memory reading directions[%ld]", i);
    double *v = c->dirs + 3 * i;
    v[0] = v[1] = v[2] = 0;
    c->given[i] = 0;
    c->ndirs = (size_t)i + 1;
    if (s->end - s->p >= 4 && !memcmp(s->p, "null", 4)) {
        s->p += 4;
        return true;
    }
    if (!at(s, '['))
        return value_starts(s) ? FAIL(s, API_CODE_MALFORMED_DIRECTIONS, NOT_DIR, i)
                               : syntax_error(s);
    c->given[i] = 1;
    return read_direction(s, i, v);
}

static bool entry(struct scan *s, unsigned what, long i, struct api_mesh_builder *b,
                  struct face_buf *fb)
{
    if (what == API_CUT_VERTICES)
        return vertex_entry(s, i, b);
    if (what == API_CUT_FACES)
        return face_entry(s, i, b, fb);
    return direction_entry(s, i);
}

/* The array at s->p ('[') of vertices, faces (appended to b) or
 * directions. False only with s->failed. */
static bool read_array(struct scan *s, unsigned what, struct api_mesh_builder *b)
{
    struct face_buf fb = {NULL, 0};
    bool ok = true;
    s->p++;
    ws(s);
    if (at(s, ']')) {
        s->p++;
        return true;
    }
    for (long i = 0; ok; i++) {
        ok = entry(s, what, i, b, &fb);
        ws(s);
        if (ok && at(s, ',')) {
            s->p++;
            ws(s);
        } else if (ok && at(s, ']')) {
            s->p++;
            break;
        } else if (ok) {
            ok = syntax_error(s);
        }
    }
    free(fb.poly);
    return ok;
}

static bool cut_array(struct scan *s, int place, unsigned what)
{
    struct api_json_cut *c = s->c;
    const char *start = s->p;
    if (c->cut[place] & what)
        return FAIL(s, API_CODE_MALFORMED_JSON, "member \"%s\" appears twice in an object",
                    what == API_CUT_VERTICES ? "vertices"
                    : what == API_CUT_FACES  ? "faces"
                                             : "directions");
    if (!read_array(s, what, &c->mesh[place]))
        return false;
    c->cut[place] |= what;
    c->rest_at[c->ncuts] = (size_t)(start - s->text); /* an offset in the text until build_rest */
    c->removed[c->ncuts] = (size_t)(s->p - start);
    c->ncuts++;
    return true;
}

#define MEMBER_MESH 8u

static unsigned member_kind(const char *key, size_t n, int place)
{
    if (n == 8 && !memcmp(key, "vertices", 8))
        return API_CUT_VERTICES;
    if (n == 5 && !memcmp(key, "faces", 5))
        return API_CUT_FACES;
    if (place == API_CUT_ROOT && n == 4 && !memcmp(key, "mesh", 4))
        return MEMBER_MESH;
    if (place == API_CUT_ROOT && n == 10 && !memcmp(key, "directions", 10))
        return API_CUT_DIRECTIONS;
    return 0;
}

/* Whether the array at s->p is the dense directions form: its first
 * entry [x, y, z] or null. */
static bool dense(const struct scan *s)
{
    const char *q = s->p + 1;
    while (q < s->end && (unsigned char)*q <= 32)
        q++;
    return q < s->end && (*q == '[' || *q == 'n');
}

/* The members of the object after s->p ('{' read). False when the
 * document is refused (s->failed) or the scan cannot follow it. */
static bool scan_object(struct scan *s, int place)
{
    ws(s);
    if (at(s, '}')) {
        s->p++;
        return true;
    }
    for (;;) {
        if (!at(s, '"'))
            return false;
        const char *key = s->p + 1;
        if (!skip_string(s))
            return false;
        unsigned kind = member_kind(key, (size_t)(s->p - 1 - key), place);
        ws(s);
        if (!at(s, ':'))
            return false;
        s->p++;
        ws(s);
        bool ok;
        if (kind == MEMBER_MESH && at(s, '{')) {
            s->p++;
            ok = scan_object(s, API_CUT_MESH);
        } else if ((kind == API_CUT_VERTICES || kind == API_CUT_FACES) && at(s, '[')) {
            ok = cut_array(s, place, kind);
        } else if (kind == API_CUT_DIRECTIONS && at(s, '[') && dense(s)) {
            ok = cut_array(s, place, kind);
        } else {
            ok = skip_value(s);
        }
        if (!ok)
            return false;
        ws(s);
        if (!at(s, ','))
            break;
        s->p++;
        ws(s);
    }
    if (!at(s, '}'))
        return false;
    s->p++;
    return true;
}

/* c->rest: the text with each cut array replaced by []. */
static bool build_rest(struct scan *s, size_t len)
{
    struct api_json_cut *c = s->c;
    if (c->ncuts == 0) {
        c->rest = s->text;
        c->rest_len = len;
        return true;
    }
    size_t total = len, from = 0, to = 0;
    for (int k = 0; k < c->ncuts; k++)
        total -= c->removed[k] - 2;
    char *r = malloc(total + 1);
    if (!r)
        return FAIL(s, API_CODE_OUT_OF_MEMORY, "out of memory reading the mesh");
    for (int k = 0; k < c->ncuts; k++) {
        size_t a = c->rest_at[k];
        memcpy(r + to, s->text + from, a - from);
        to += a - from;
        c->rest_at[k] = to;
        memcpy(r + to, "[]", 2);
        to += 2;
        from = a + c->removed[k];
        c->removed[k] -= 2;
    }
    memcpy(r + to, s->text + from, len - from);
    to += len - from;
    r[to] = '\0';
    c->owned = r;
    c->rest = r;
    c->rest_len = to;
    return true;
}

bool api_json_cut(const char *text, size_t len, long max_vertices, struct api_json_cut *c,
                  struct api_error *err)
{
    memset(c, 0, sizeof *c);
    api_builder_init(&c->mesh[0]);
    api_builder_init(&c->mesh[1]);
    struct scan s = {text, text, text + len, max_vertices, c, err, false};
    ws(&s);
    if (at(&s, '{')) {
        s.p++;
        scan_object(&s, API_CUT_ROOT); /* where it cannot follow, cJSON will tell */
    }
    if (s.failed || !build_rest(&s, len)) {
        api_json_cut_free(c);
        return false;
    }
    return true;
}

void api_json_cut_free(struct api_json_cut *c)
{
    free(c->owned);
    free(c->dirs);
    free(c->given);
    api_builder_free(&c->mesh[0]);
    api_builder_free(&c->mesh[1]);
    memset(c, 0, sizeof *c);
}

size_t api_json_cut_offset(const struct api_json_cut *c, size_t off)
{
    size_t o = off;
    for (int k = 0; k < c->ncuts; k++)
        if (off > c->rest_at[k])
            o += c->removed[k];
    return o;
}

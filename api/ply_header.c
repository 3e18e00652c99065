/*
 * ply_header.c -- the PLY header: "ply", "format ascii|binary_little_endian|
 * binary_big_endian 1.0", "element NAME COUNT", "property TYPE NAME",
 * "property list COUNT_TYPE ITEM_TYPE NAME", "comment ...", "obj_info ...",
 * "end_header" (G. Turk, "The PLY Polygon File Format", 1994; the type
 * names of both the original and the later int8..float64 spellings).
 *
 * Lines end in LF, CRLF or CR; the "ply" line decides which, so that the
 * first byte of binary data after "end_header" is never taken for part of a
 * line end. Before any data is read, the element counts are held against
 * the bytes after the header (each entry takes at least min_size bytes), so
 * a header that promises more than the file holds is refused before the
 * reader allocates for it.
 */
#include "api/ply_header.h"
#include "api/text_scan.h"

#include <limits.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define MAX_TOKENS 6

struct token {
    const char *s;
    size_t n;
};

static const struct {
    const char *name;
    enum ply_type type;
} type_names[] = {
    {"char", PLY_INT8},       {"int8", PLY_INT8},       {"uchar", PLY_UINT8},
    {"uint8", PLY_UINT8},     {"short", PLY_INT16},     {"int16", PLY_INT16},
    {"ushort", PLY_UINT16},   {"uint16", PLY_UINT16},   {"int", PLY_INT32},
    {"int32", PLY_INT32},     {"uint", PLY_UINT32},     {"uint32", PLY_UINT32},
    {"float", PLY_FLOAT32},   {"float32", PLY_FLOAT32}, {"double", PLY_FLOAT64},
    {"float64", PLY_FLOAT64},
};

bool ply_type_is_integer(enum ply_type t)
{
    return t >= PLY_INT8 && t <= PLY_UINT32;
}

const char *ply_printable(const char *s, size_t n, char out[40])
{
    size_t k = 0;
    for (; k < n && k < 32; k++)
        out[k] = s[k] >= 0x20 && s[k] < 0x7f ? s[k] : '?';
    if (n > 32)
        out[k++] = '.', out[k++] = '.', out[k++] = '.';
    out[k] = '\0';
    return out;
}

bool ply_has_magic(const char *text, size_t len)
{
    return len >= 4 && memcmp(text, "ply", 3) == 0 && (text[3] == '\n' || text[3] == '\r');
}

static bool is_word(const struct token *t, const char *word)
{
    size_t n = strlen(word);
    return t->n == n && memcmp(t->s, word, n) == 0;
}

/* Splits [s, e) on spaces and tabs; returns the number of words (only the
 * first MAX_TOKENS are stored). */
static int split(const char *s, const char *e, struct token *t)
{
    int n = 0;
    while (s < e) {
        while (s < e && (*s == ' ' || *s == '\t'))
            s++;
        if (s >= e)
            break;
        const char *b = s;
        while (s < e && *s != ' ' && *s != '\t')
            s++;
        if (n < MAX_TOKENS)
            t[n] = (struct token){b, (size_t)(s - b)};
        n++;
    }
    return n;
}

static bool parse_type(const struct token *t, enum ply_type *out)
{
    for (size_t i = 0; i < sizeof type_names / sizeof type_names[0]; i++)
        if (is_word(t, type_names[i].name)) {
            *out = type_names[i].type;
            return true;
        }
    return false;
}

static bool fail_type(struct api_error *err, long line, const struct token *t)
{
    char show[40];
    return api_fail(err, API_CODE_MALFORMED_PLY, "line %ld: unknown property type '%s'", line,
                    ply_printable(t->s, t->n, show));
}

static bool parse_format(struct ply_header *h, bool *seen, const struct token *t, int n, long line,
                         struct api_error *err)
{
    char show[40];
    if (*seen || h->nelems > 0)
        return api_fail(err, API_CODE_MALFORMED_PLY,
                        "line %ld: the format line must come once, before the elements", line);
    if (n != 3)
        return api_fail(err, API_CODE_MALFORMED_PLY,
                        "line %ld: expected 'format <ascii|binary_little_endian|"
                        "binary_big_endian> 1.0'",
                        line);
    if (is_word(&t[1], "ascii"))
        h->format = PLY_ASCII;
    else if (is_word(&t[1], "binary_little_endian"))
        h->format = PLY_BINARY_LE;
    else if (is_word(&t[1], "binary_big_endian"))
        h->format = PLY_BINARY_BE;
    else
        return api_fail(err, API_CODE_MALFORMED_PLY, "line %ld: unknown PLY format '%s'", line,
                        ply_printable(t[1].s, t[1].n, show));
    if (!is_word(&t[2], "1.0"))
        return api_fail(err, API_CODE_MALFORMED_PLY, "line %ld: unsupported PLY version '%s'", line,
                        ply_printable(t[2].s, t[2].n, show));
    *seen = true;
    return true;
}

static bool parse_element(struct ply_header *h, const struct token *t, int n, long line,
                          struct api_error *err)
{
    long long count;
    const char *p = t[n > 2 ? 2 : 0].s;
    if (n != 3 || !api_scan_llong(&p, t[2].s + t[2].n, &count) || p != t[2].s + t[2].n || count < 0)
        return api_fail(err, API_CODE_MALFORMED_PLY,
                        "line %ld: expected 'element <name> <count>' with a non-negative count",
                        line);
    if (!api_grow((void **)&h->elems, &h->elems_cap, h->nelems + 1, sizeof *h->elems))
        return api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory reading the PLY header");
    h->elems[h->nelems++] =
        (struct ply_element){t[1].s, t[1].n, count, line, h->nprops, 0, true, 0, 0};
    return true;
}

static bool parse_property(struct ply_header *h, const struct token *t, int n, long line,
                           struct api_error *err)
{
    struct ply_property pr = {PLY_NONE, PLY_NONE, PLY_ROLE_SKIP, NULL, 0};
    if (h->nelems == 0)
        return api_fail(err, API_CODE_MALFORMED_PLY, "line %ld: a property before any element",
                        line);
    if (n >= 2 && is_word(&t[1], "list")) {
        if (n != 5)
            return api_fail(err, API_CODE_MALFORMED_PLY,
                            "line %ld: expected 'property list <count type> <item type> <name>'",
                            line);
        if (!parse_type(&t[2], &pr.count_type))
            return fail_type(err, line, &t[2]);
        if (!parse_type(&t[3], &pr.type))
            return fail_type(err, line, &t[3]);
        if (!ply_type_is_integer(pr.count_type))
            return api_fail(err, API_CODE_MALFORMED_PLY,
                            "line %ld: a list's count type must be an integer type", line);
        pr.name = t[4].s, pr.name_len = t[4].n;
    } else {
        if (n != 3)
            return api_fail(err, API_CODE_MALFORMED_PLY,
                            "line %ld: expected 'property <type> <name>'", line);
        if (!parse_type(&t[1], &pr.type))
            return fail_type(err, line, &t[1]);
        pr.name = t[2].s, pr.name_len = t[2].n;
    }
    if (!api_grow((void **)&h->props, &h->props_cap, h->nprops + 1, sizeof *h->props))
        return api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory reading the PLY header");
    h->props[h->nprops++] = pr;
    h->elems[h->nelems - 1].nprops++;
    return true;
}

/* Finds the "vertex" and "face" elements (one of each). */
static bool find_elements(struct ply_header *h, struct api_error *err)
{
    h->vertex = h->face = -1;
    for (size_t i = 0; i < h->nelems; i++) {
        struct token name = {h->elems[i].name, h->elems[i].name_len};
        int *slot = is_word(&name, "vertex") ? &h->vertex
                    : is_word(&name, "face") ? &h->face
                                             : NULL;
        if (!slot)
            continue;
        if (*slot >= 0)
            return api_fail(err, API_CODE_MALFORMED_PLY, "line %ld: a second '%s' element",
                            h->elems[i].line, slot == &h->vertex ? "vertex" : "face");
        *slot = (int)i;
    }
    if (h->vertex < 0 || h->face < 0)
        return api_fail(err, API_CODE_MALFORMED_PLY, "the header declares no '%s' element",
                        h->vertex < 0 ? "vertex" : "face");
    return true;
}

/* Marks the vertex element's x, y, z: each once, scalar, of any type. */
static bool find_xyz(struct ply_header *h, struct api_error *err)
{
    static const char *const xyz[3] = {"x", "y", "z"};
    const struct ply_element *v = &h->elems[h->vertex];
    bool found[3] = {false, false, false};
    for (size_t i = v->first; i < v->first + v->nprops; i++) {
        struct token name = {h->props[i].name, h->props[i].name_len};
        for (int k = 0; k < 3; k++) {
            if (!is_word(&name, xyz[k]))
                continue;
            if (found[k] || h->props[i].count_type != PLY_NONE)
                return api_fail(err, API_CODE_MALFORMED_PLY,
                                "element 'vertex' (line %ld): property '%s' is repeated or a list",
                                v->line, xyz[k]);
            h->props[i].role = (enum ply_role)(PLY_ROLE_X + k);
            found[k] = true;
        }
    }
    for (int k = 0; k < 3; k++)
        if (!found[k])
            return api_fail(err, API_CODE_MALFORMED_PLY,
                            "element 'vertex' (line %ld) has no property '%s'", v->line, xyz[k]);
    return true;
}

/* Marks the face element's first vertex_indices (or vertex_index) list,
 * which must hold an integer type. */
static bool find_indices(struct ply_header *h, struct api_error *err)
{
    const struct ply_element *f = &h->elems[h->face];
    for (size_t i = f->first; i < f->first + f->nprops; i++) {
        struct ply_property *pr = &h->props[i];
        struct token name = {pr->name, pr->name_len};
        if (!is_word(&name, "vertex_indices") && !is_word(&name, "vertex_index"))
            continue;
        if (pr->count_type == PLY_NONE || !ply_type_is_integer(pr->type))
            return api_fail(err, API_CODE_MALFORMED_PLY,
                            "element 'face' (line %ld): vertex_indices must be a list of an "
                            "integer type",
                            f->line);
        pr->role = PLY_ROLE_INDICES;
        return true;
    }
    return api_fail(err, API_CODE_MALFORMED_PLY,
                    "element 'face' (line %ld) has no vertex_indices list", f->line);
}

/* Sizes each element's entries, then holds the counts against the bytes
 * after the header: ASCII values take at least 2 bytes ("0 "), binary ones
 * their size; an index list at least its count and 3 indices. */
static bool check_sizes(struct ply_header *h, size_t len, struct api_error *err)
{
    uint64_t avail = len - h->data_offset, total = 0;
    if (h->format == PLY_ASCII)
        avail++; /* the last value needs no separator */
    for (size_t i = 0; i < h->nelems; i++) {
        struct ply_element *e = &h->elems[i];
        for (size_t j = e->first; j < e->first + e->nprops; j++) {
            const struct ply_property *pr = &h->props[j];
            bool ascii = h->format == PLY_ASCII, list = pr->count_type != PLY_NONE;
            size_t least = ascii ? 2 : ply_type_size(list ? pr->count_type : pr->type);
            if (pr->role == PLY_ROLE_INDICES)
                least += 3 * (ascii ? 2 : ply_type_size(pr->type));
            e->min_size += least;
            e->fixed = e->fixed && !list;
            e->entry_size += list ? 0 : ply_type_size(pr->type);
        }
        uint64_t count = (uint64_t)e->count, need = e->min_size;
        char show[40];
        if (need > 0 && (count > (avail - total) / need))
            return api_fail(err, API_CODE_MALFORMED_PLY,
                            "line %ld: element '%s' promises %lld entries of at least %zu bytes, "
                            "more than the %llu bytes after the header hold",
                            e->line, ply_printable(e->name, e->name_len, show), e->count,
                            e->min_size, (unsigned long long)(len - h->data_offset));
        total += count * need;
    }
    if (h->elems[h->vertex].count > INT_MAX / 3)
        return api_fail(err, API_CODE_TOO_MANY_VERTICES, "the header declares %lld vertices",
                        h->elems[h->vertex].count);
    return true;
}

/* The end of the line starting at p (its terminator, or end), and where
 * the next line starts. */
static const char *line_end(const char *p, const char *end, char eol, const char **next)
{
    const char *nl = memchr(p, eol, (size_t)(end - p));
    *next = nl ? nl + 1 : end;
    if (!nl)
        nl = end;
    if (eol == '\n' && nl > p && nl[-1] == '\r')
        nl--;
    return nl;
}

/* One header line after "ply": dispatches on its keyword; *done at
 * end_header. */
static bool parse_line(struct ply_header *h, bool *format_seen, const char *s, const char *e,
                       long line, bool *done, struct api_error *err)
{
    struct token t[MAX_TOKENS];
    char show[40];
    int n = split(s, e, t);
    if (n == 0 || is_word(&t[0], "comment") || is_word(&t[0], "obj_info"))
        return true;
    if (is_word(&t[0], "format"))
        return parse_format(h, format_seen, t, n, line, err);
    if (is_word(&t[0], "element"))
        return parse_element(h, t, n, line, err);
    if (is_word(&t[0], "property"))
        return parse_property(h, t, n, line, err);
    if (is_word(&t[0], "end_header") && n == 1) {
        if (!*format_seen)
            return api_fail(err, API_CODE_MALFORMED_PLY, "line %ld: no format line", line);
        *done = true;
        return true;
    }
    return api_fail(err, API_CODE_MALFORMED_PLY, "line %ld: unknown header line '%s'", line,
                    ply_printable(t[0].s, t[0].n, show));
}

bool ply_header_parse(const char *text, size_t len, struct ply_header *out, struct api_error *err)
{
    struct ply_header h = {PLY_ASCII, '\n', 0, 0, NULL, 0, 0, NULL, 0, 0, -1, -1};
    if (!ply_has_magic(text, len))
        return api_fail(err, API_CODE_MALFORMED_PLY, "line 1: not a PLY file (no 'ply' line)");
    h.eol = text[3] == '\r' && !(len > 4 && text[4] == '\n') ? '\r' : '\n';
    const char *p = text, *end = text + len, *next;
    line_end(p, end, h.eol, &next);
    bool format_seen = false, done = false;
    long line = 1;
    while (!done) {
        p = next;
        line++;
        if (p >= end) {
            api_fail(err, API_CODE_MALFORMED_PLY,
                     "line %ld: the header ends without an end_header line", line);
            goto cleanup_header;
        }
        const char *e = line_end(p, end, h.eol, &next);
        if (!parse_line(&h, &format_seen, p, e, line, &done, err))
            goto cleanup_header;
    }
    h.data_offset = (size_t)(next - text);
    h.lines = line;
    if (!find_elements(&h, err) || !find_xyz(&h, err) || !find_indices(&h, err) ||
        !check_sizes(&h, len, err))
        goto cleanup_header;
    *out = h;
    return true;
cleanup_header:
    ply_header_free(&h);
    return false;
}

void ply_header_free(struct ply_header *h)
{
    free(h->elems);
    free(h->props);
    h->elems = NULL;
    h->props = NULL;
    h->nelems = h->nprops = h->elems_cap = h->props_cap = 0;
}

/*
 * ply_reader.c -- PLY meshes (G. Turk, "The PLY Polygon File Format",
 * 1994), ASCII and binary of either byte order, version 1.0.
 *
 * Read: the "vertex" element's x, y, z (scalars of any type) and the
 * "face" element's vertex_indices (or vertex_index) list (count and index
 * of any integer type); polygons become fans (a b c) (a c d) ... Every
 * other property, list or element is skipped. Ids are 0-based; whether
 * they lie in 0..nv-1 is the core's check (it names the face), so a
 * negative or too large id is passed on, clamped to int. ASCII data is read
 * as whitespace-separated words, as other readers do.
 *
 * Hostile input: ply_header_parse has held every element count against the
 * bytes after the header before anything is allocated here; a list length
 * is held against the bytes left before it is read; every read checks the
 * end. Errors name the line (ASCII) or the byte offset (binary), the
 * element, the entry and the property.
 */
#include "api/mesh_build.h"
#include "api/mesh_io.h"
#include "api/ply_header.h"
#include "api/text_scan.h"

#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct cursor {
    const unsigned char *p, *start, *end;
    bool ascii, big; /* big: binary_big_endian */
    char eol;
    long line; /* ASCII: the line p is on */
};

/* What is being read, for error details. */
struct entry_ctx {
    const struct ply_element *e;
    long long i;
    const struct ply_property *pr;
};

/* Where the mesh goes: the builder, the vertex being read (its x, y, z may
 * come in any order among other properties) and the ids of the face being
 * read. */
struct sink {
    struct api_mesh_builder b;
    double v[3];
    int *poly;
    size_t poly_cap;
};

static bool fail_entry(const struct cursor *c, const struct entry_ctx *x, const char *what,
                       struct api_error *err)
{
    char place[48], ename[40], pname[40];
    if (c->ascii)
        snprintf(place, sizeof place, "line %ld", c->line);
    else
        snprintf(place, sizeof place, "byte %zu", (size_t)(c->p - c->start));
    return api_fail(err, API_CODE_MALFORMED_PLY, "%s: %s %lld of %lld, property '%s': %s", place,
                    ply_printable(x->e->name, x->e->name_len, ename), x->i, x->e->count,
                    ply_printable(x->pr->name, x->pr->name_len, pname), what);
}

static bool is_space(unsigned char ch)
{
    return ch == ' ' || ch == '\n' || ch == '\t' || ch == '\r' || ch == '\v' || ch == '\f';
}

/* ASCII: moves to the next word, counting lines; false at the end. */
static bool next_word(struct cursor *c)
{
    while (c->p < c->end && is_space(*c->p)) {
        if (*c->p == (unsigned char)c->eol)
            c->line++;
        c->p++;
    }
    return c->p < c->end;
}

static bool word_ended(const struct cursor *c, const char *q)
{
    return (const unsigned char *)q >= c->end || is_space(*(const unsigned char *)q);
}

/* The n-byte (1, 2, 4, 8) unsigned value at p in the file's byte order. */
static inline uint64_t load_bits(const unsigned char *p, size_t n, bool big)
{
    uint64_t v = 0;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    if (!big) { /* the file's order is the host's: the low n bytes of v */
        memcpy(&v, p, n);
        return v;
    }
#endif
    for (size_t k = 0; k < n; k++)
        v = v << 8 | p[big ? k : n - 1 - k];
    return v;
}

/* A binary integer of type t at p (a switch, so each size is a constant). */
static inline long long decode_int(const unsigned char *p, enum ply_type t, bool big)
{
    uint64_t b;
    switch (t) {
    case PLY_INT8:
        return p[0] >= 0x80 ? (long long)p[0] - 0x100 : p[0];
    case PLY_UINT8:
        return p[0];
    case PLY_INT16:
        b = load_bits(p, 2, big);
        return b >= 0x8000 ? (long long)b - 0x10000 : (long long)b;
    case PLY_UINT16:
        return (long long)load_bits(p, 2, big);
    case PLY_INT32:
        b = load_bits(p, 4, big);
        return b >= 0x80000000u ? (long long)b - 0x100000000ll : (long long)b;
    default: /* PLY_UINT32; the header admits no other integer type */
        return (long long)load_bits(p, 4, big);
    }
}

/* A binary value of any type t at p, as a double. */
static inline double decode_double(const unsigned char *p, enum ply_type t, bool big)
{
    if (t == PLY_FLOAT32) {
        uint32_t u = (uint32_t)load_bits(p, 4, big);
        float f;
        memcpy(&f, &u, sizeof f);
        return f;
    }
    if (t == PLY_FLOAT64) {
        uint64_t u = load_bits(p, 8, big);
        double d;
        memcpy(&d, &u, sizeof d);
        return d;
    }
    return (double)decode_int(p, t, big);
}

/* Binary: false (truncated) when fewer than n bytes are left. */
static bool has_bytes(const struct cursor *c, size_t n)
{
    return (size_t)(c->end - c->p) >= n;
}

/* ASCII: the next word, which must be a number as a whole. */
static bool ascii_double(struct cursor *c, double *out)
{
    if (!next_word(c))
        return false;
    const char *q = (const char *)c->p;
    if (!api_scan_double(&q, (const char *)c->end, out) || !word_ended(c, q))
        return false;
    c->p = (const unsigned char *)q;
    return true;
}

static bool ascii_int(struct cursor *c, long long *out)
{
    if (!next_word(c))
        return false;
    const char *q = (const char *)c->p;
    if (!api_scan_llong(&q, (const char *)c->end, out) || !word_ended(c, q))
        return false;
    c->p = (const unsigned char *)q;
    return true;
}

static bool read_double(struct cursor *c, enum ply_type t, double *out)
{
    if (c->ascii)
        return ascii_double(c, out);
    size_t n = ply_type_size(t);
    if (!has_bytes(c, n))
        return false;
    *out = decode_double(c->p, t, c->big);
    c->p += n;
    return true;
}

static bool read_int(struct cursor *c, enum ply_type t, long long *out)
{
    if (c->ascii)
        return ascii_int(c, out);
    size_t n = ply_type_size(t);
    if (!has_bytes(c, n))
        return false;
    *out = decode_int(c->p, t, c->big);
    c->p += n;
    return true;
}

static bool skip_value(struct cursor *c, enum ply_type t)
{
    if (c->ascii) {
        if (!next_word(c))
            return false;
        while (c->p < c->end && !is_space(*c->p))
            c->p++;
        return true;
    }
    size_t n = ply_type_size(t);
    if (!has_bytes(c, n))
        return false;
    c->p += n;
    return true;
}

static bool fail_value(const struct cursor *c, const struct entry_ctx *x, const char *what,
                       struct api_error *err)
{
    bool truncated = !c->ascii || c->p >= c->end;
    return fail_entry(c, x, truncated ? "the file ends here" : what, err);
}

/* A list's length: non-negative, and its items can fit in the bytes left
 * (ASCII items take at least 2 bytes, binary ones their size). */
static bool read_length(struct cursor *c, const struct entry_ctx *x, long long *n,
                        struct api_error *err)
{
    char what[96];
    if (!read_int(c, x->pr->count_type, n))
        return fail_value(c, x, "the list length is not an integer", err);
    size_t left = (size_t)(c->end - c->p);
    size_t item = c->ascii ? 2 : ply_type_size(x->pr->type);
    if (*n < 0 || (unsigned long long)*n > (left + (c->ascii ? 1 : 0)) / item) {
        snprintf(what, sizeof what, "list length %lld, more than the file holds", *n);
        return fail_entry(c, x, what, err);
    }
    return true;
}

static bool skip_list(struct cursor *c, const struct entry_ctx *x, struct api_error *err)
{
    long long n;
    if (!read_length(c, x, &n, err))
        return false;
    if (!c->ascii) {
        c->p += (size_t)n * ply_type_size(x->pr->type); /* read_length checked it fits */
        return true;
    }
    for (long long k = 0; k < n; k++)
        if (!skip_value(c, x->pr->type))
            return fail_entry(c, x, "the file ends here", err);
    return true;
}

/* One face: its vertex ids, fanned into triangles. */
static bool read_face(struct cursor *c, const struct entry_ctx *x, struct sink *s,
                      struct api_error *err)
{
    long long n;
    char what[96];
    if (!read_length(c, x, &n, err))
        return false;
    if (n < 3) {
        snprintf(what, sizeof what, "%lld vertices, a face needs at least 3", n);
        return fail_entry(c, x, what, err);
    }
    if (!api_grow((void **)&s->poly, &s->poly_cap, (size_t)n, sizeof(int)))
        return api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory reading the PLY faces");
    size_t width = ply_type_size(x->pr->type);
    for (long long k = 0; k < n; k++) {
        long long id;
        if (!c->ascii) { /* read_length checked the n ids fit */
            id = decode_int(c->p, x->pr->type, c->big);
            c->p += width;
        } else if (!read_int(c, x->pr->type, &id)) {
            return fail_value(c, x, "a vertex id is not an integer", err);
        }
        /* Range is the core's check; clamp so it still sees out of range. */
        s->poly[k] = id < INT_MIN ? INT_MIN : id > INT_MAX ? INT_MAX : (int)id;
    }
    if (!api_builder_polygon(&s->b, s->poly, (size_t)n)) {
        char where[48];
        snprintf(where, sizeof where, c->ascii ? "line %ld" : "byte %ld",
                 c->ascii ? c->line : (long)(c->p - c->start));
        return api_builder_fail(&s->b, err, API_CODE_MALFORMED_PLY, where);
    }
    return true;
}

static bool read_property(struct cursor *c, const struct entry_ctx *x, struct sink *s,
                          struct api_error *err)
{
    const struct ply_property *pr = x->pr;
    switch (pr->role) {
    case PLY_ROLE_X:
    case PLY_ROLE_Y:
    case PLY_ROLE_Z:
        if (!read_double(c, pr->type, &s->v[pr->role - PLY_ROLE_X]))
            return fail_value(c, x, "not a number", err);
        return true;
    case PLY_ROLE_INDICES:
        return read_face(c, x, s, err);
    default:
        if (pr->count_type != PLY_NONE)
            return skip_list(c, x, err);
        if (!skip_value(c, pr->type))
            return fail_entry(c, x, "the file ends here", err);
        return true;
    }
}

/* Binary elements without lists: every entry has entry_size bytes, so the
 * whole element is checked once, then read at fixed offsets (the vertex
 * element) or skipped. */
static bool read_fixed(struct cursor *c, const struct ply_header *h, const struct ply_element *e,
                       struct sink *s, struct api_error *err)
{
    if ((uint64_t)e->count > (uint64_t)(c->end - c->p) / e->entry_size) {
        struct entry_ctx x = {e, (long long)((size_t)(c->end - c->p) / e->entry_size),
                              &h->props[e->first]};
        c->p += (size_t)x.i * e->entry_size;
        return fail_entry(c, &x, "the file ends here", err);
    }
    size_t n = (size_t)e->count;
    if (e == &h->elems[h->vertex]) {
        size_t off[3] = {0, 0, 0}, at = 0;
        enum ply_type type[3] = {PLY_NONE, PLY_NONE, PLY_NONE};
        for (size_t j = e->first; j < e->first + e->nprops; j++) {
            const struct ply_property *pr = &h->props[j];
            if (pr->role >= PLY_ROLE_X && pr->role <= PLY_ROLE_Z) {
                off[pr->role - PLY_ROLE_X] = at;
                type[pr->role - PLY_ROLE_X] = pr->type;
            }
            at += ply_type_size(pr->type);
        }
        for (size_t i = 0; i < n; i++) { /* reserved: api_builder_vertex cannot fail */
            const unsigned char *base = c->p + i * e->entry_size;
            api_builder_vertex(&s->b, decode_double(base + off[0], type[0], c->big),
                               decode_double(base + off[1], type[1], c->big),
                               decode_double(base + off[2], type[2], c->big));
        }
    }
    c->p += n * e->entry_size;
    return true;
}

static bool read_element(struct cursor *c, const struct ply_header *h, const struct ply_element *e,
                         struct sink *s, struct api_error *err)
{
    if (e->nprops == 0)
        return true; /* takes no bytes, however many entries it claims */
    if (!c->ascii && e->fixed)
        return read_fixed(c, h, e, s, err);
    bool vertex = e == &h->elems[h->vertex];
    for (long long i = 0; i < e->count; i++) {
        for (size_t j = e->first; j < e->first + e->nprops; j++) {
            struct entry_ctx x = {e, i, &h->props[j]};
            if (!read_property(c, &x, s, err))
                return false;
        }
        if (vertex) /* reserved: cannot fail */
            api_builder_vertex(&s->b, s->v[0], s->v[1], s->v[2]);
    }
    return true;
}

bool api_mesh_ply_counts(const char *text, size_t len, long long *nv, long long *nf,
                         struct api_error *err)
{
    struct ply_header h;
    if (!ply_header_parse(text, len, &h, err))
        return false;
    *nv = h.elems[h.vertex].count;
    *nf = h.elems[h.face].count;
    ply_header_free(&h);
    return true;
}

bool api_mesh_read_ply(const char *text, size_t len, struct api_mesh *out, struct api_error *err)
{
    struct ply_header h;
    if (!ply_header_parse(text, len, &h, err))
        return false;
    bool ok = false;
    struct sink s = {.poly = NULL, .poly_cap = 0};
    api_builder_init(&s.b);
    /* The header check bounds both counts by the file's size; one triangle
     * per face is the usual case. */
    if (!api_builder_reserve(&s.b, (size_t)h.elems[h.vertex].count,
                             (size_t)h.elems[h.face].count)) {
        api_builder_fail(&s.b, err, API_CODE_MALFORMED_PLY, "the PLY header");
        goto cleanup_sink;
    }
    const unsigned char *base = (const unsigned char *)text;
    struct cursor c = {base + h.data_offset,      base,  base + len, h.format == PLY_ASCII,
                       h.format == PLY_BINARY_BE, h.eol, h.lines + 1};
    for (size_t i = 0; i < h.nelems; i++)
        if (!read_element(&c, &h, &h.elems[i], &s, err))
            goto cleanup_sink;
    api_builder_finish(&s.b, out);
    ok = true;
cleanup_sink:
    api_builder_free(&s.b);
    free(s.poly);
    ply_header_free(&h);
    return ok;
}

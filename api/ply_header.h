/*
 * ply_header.h -- the parsed header of a PLY file (Turk 1994, "The PLY
 * Polygon File Format"): its format, its elements in file order and their
 * properties. Internal to api/ (ply_header.c parses, ply_reader.c reads the
 * data it describes).
 */
#ifndef API_PLY_HEADER_H
#define API_PLY_HEADER_H

#include <stdbool.h>
#include <stddef.h>

#include "api/error.h"

enum ply_type {
    PLY_NONE = 0, /* a scalar property's count type */
    PLY_INT8,     /* char */
    PLY_UINT8,    /* uchar */
    PLY_INT16,    /* short */
    PLY_UINT16,   /* ushort */
    PLY_INT32,    /* int */
    PLY_UINT32,   /* uint */
    PLY_FLOAT32,  /* float */
    PLY_FLOAT64,  /* double */
};

enum ply_format { PLY_ASCII, PLY_BINARY_LE, PLY_BINARY_BE };

/* What the reader does with a property. */
enum ply_role { PLY_ROLE_SKIP, PLY_ROLE_X, PLY_ROLE_Y, PLY_ROLE_Z, PLY_ROLE_INDICES };

struct ply_property {
    enum ply_type type;       /* the scalar's type, or a list's item type */
    enum ply_type count_type; /* a list's length type; PLY_NONE for a scalar */
    enum ply_role role;
    const char *name; /* into the text, name_len bytes, not terminated */
    size_t name_len;
};

struct ply_element {
    const char *name; /* into the text, not terminated */
    size_t name_len;
    long long count;
    long line;            /* the header line that declared it */
    size_t first, nprops; /* its properties: props[first .. first+nprops) */
    bool fixed;           /* no list property: every entry has the same size */
    size_t entry_size;    /* binary bytes per entry when fixed */
    size_t min_size;      /* least bytes an entry can take in this format */
};

struct ply_header {
    enum ply_format format;
    char eol;           /* '\n' (LF or CRLF lines) or '\r' (CR-only lines) */
    size_t data_offset; /* first byte after the end_header line */
    long lines;         /* header lines, so ASCII data errors can name a line */
    struct ply_element *elems;
    size_t nelems, elems_cap;
    struct ply_property *props;
    size_t nprops, props_cap;
    int vertex, face; /* index of the "vertex" and "face" elements */
};

/* True when text starts with the "ply" magic line. */
bool ply_has_magic(const char *text, size_t len);

/* Parses the header of text and checks it describes a mesh: a "vertex"
 * element with scalar x, y, z and a "face" element with a vertex_indices (or
 * vertex_index) list of an integer type, and that the element counts can fit
 * in the bytes after the header. On success h owns arrays freed by
 * ply_header_free; on failure err (API_CODE_MALFORMED_PLY) names the line and
 * nothing is allocated. */
bool ply_header_parse(const char *text, size_t len, struct ply_header *h, struct api_error *err);
void ply_header_free(struct ply_header *h);

/* Bytes of a binary value of type t (0 for PLY_NONE); inline, as the
 * reader asks for every value. */
static inline size_t ply_type_size(enum ply_type t)
{
    return t == PLY_NONE ? 0 : t <= PLY_UINT8 ? 1 : t <= PLY_UINT16 ? 2 : t <= PLY_FLOAT32 ? 4 : 8;
}
bool ply_type_is_integer(enum ply_type t);

/* A printable copy of a name from the file for an error detail: at most 32
 * bytes, other than printable ASCII shown as '?'; returns out. */
const char *ply_printable(const char *s, size_t n, char out[40]);

#endif

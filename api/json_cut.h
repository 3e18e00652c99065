/*
 * json_cut.h -- a JSON document with its big mesh arrays read straight into
 * mesh arrays. As a cJSON tree a mesh costs about 43 times its text (a
 * 64-byte node per number, and one per array); this reader scans the
 * document once, reads the arrays "vertices" and "faces" of the root object
 * and of its "mesh" object as it meets them (numbers with api_scan_double,
 * the counts held to the limit while they grow), and leaves the rest of the
 * document, each array it read replaced by [], to cJSON. A mesh then costs
 * its arrays (24 bytes a vertex, 12 a triangle: less than its text). The
 * root's "directions" array is read the same way when it is the dense form
 * (its first entry [x, y, z] or null; the {"face", "vector"} form and []
 * stay with cJSON), with the errors of api/directions_sparse.c; more
 * entries than 2 * max_vertices is directions_count at once.
 *
 * Only arrays whose member name is written plainly are read here; anything
 * else (an escaped name, a value that is not an array, a document the scan
 * cannot follow) stays in the rest, where cJSON reads or refuses it as
 * before. Errors in the arrays are found in document order, as cJSON would:
 * malformed_json for bad syntax, malformed_json_mesh (with the same
 * "mesh.vertices[3][1] is not a number" details as api/json_mesh.c) for
 * JSON that is not a mesh, too_many_vertices as soon as the count passes
 * max_vertices (or the triangles pass 2 * max_vertices: a disk of V
 * vertices has fewer than 2V), out_of_memory. Internal to api/.
 */
#ifndef API_JSON_CUT_H
#define API_JSON_CUT_H

#include <stdbool.h>
#include <stddef.h>

#include "api/error.h"
#include "api/mesh_build.h"

/* Where an array was read from: {"vertices": ...} or {"mesh": {"vertices": ...}}. */
enum api_cut_place { API_CUT_ROOT = 0, API_CUT_MESH = 1 };
#define API_CUT_VERTICES   1u
#define API_CUT_FACES      2u
#define API_CUT_DIRECTIONS 4u /* the root's "directions", [x, y, z] or null per face */
#define API_CUT_MAX        5  /* two arrays in two places, and the directions; no duplicate */

struct api_json_cut {
    const char *rest; /* the document for cJSON: the text, or owned below */
    size_t rest_len;
    char *owned;
    struct api_mesh_builder mesh[2]; /* what was read, per place */
    unsigned cut[2];                 /* API_CUT_* bits per place */
    double *dirs;                    /* API_CUT_DIRECTIONS: 3 per entry, 0 for null */
    unsigned char *given;            /* 1 per entry: 0 for null */
    size_t ndirs, dirs_cap, given_cap;
    int ncuts; /* to map offsets in rest back to the text */
    size_t rest_at[API_CUT_MAX], removed[API_CUT_MAX];
};

/* Scans text[0, len). On success c holds the rest and the arrays read
 * (api_json_cut_free); on failure err is set and c holds nothing. */
bool api_json_cut(const char *text, size_t len, long max_vertices, struct api_json_cut *c,
                  struct api_error *err);
void api_json_cut_free(struct api_json_cut *c); /* idempotent */
/* The offset in the text of the byte at offset off of c->rest. */
size_t api_json_cut_offset(const struct api_json_cut *c, size_t off);

/* The mesh of the cJSON object obj (parsed from c->rest), with the arrays
 * c read at place; c's arrays for place are taken either way
 * (api/json_mesh.c). */
struct cJSON;
bool api_mesh_from_cut(const struct cJSON *obj, const char *field, struct api_json_cut *c,
                       int place, struct api_mesh *out, struct api_error *err);

#endif

/*
 * mesh_io.h -- reading meshes (OBJ, OFF, PLY, JSON) and direction fields,
 * and writing OBJ and PLY outputs. Pure functions of bytes in memory.
 */
#ifndef API_MESH_IO_H
#define API_MESH_IO_H

#include <stddef.h>

#include "api/buf.h"
#include "api/error.h"
#include "core/ap.h"

/* A mesh that owns its arrays. */
struct api_mesh {
    int nv, nf;
    double *xyz; /* 3*nv */
    int *tri;    /* 3*nf, 0-based */
};

void api_mesh_free(struct api_mesh *m); /* NULL-safe, idempotent */
struct ap_mesh api_mesh_view(const struct api_mesh *m);

enum api_mesh_format {
    API_FORMAT_UNKNOWN = 0,
    API_FORMAT_OBJ,
    API_FORMAT_OFF,
    API_FORMAT_JSON,
    API_FORMAT_PLY
};

/* Recognises a mesh by content: PLY ("ply" as the first line), JSON ('{'
 * first), OFF ("OFF" header) or OBJ. */
enum api_mesh_format api_mesh_sniff(const char *text, size_t len);

/* Every reader below: on success *out owns new arrays (api_mesh_free); on
 * failure err names the line, field or element and *out is untouched, with
 * nothing to free. */

/* OBJ: "v x y z" and "f a b c" lines (a/b/c forms, negative relative ids and
 * polygons fan-triangulated accepted), comments and other records ignored.
 * Face ids are checked against the vertex count here only for syntax
 * (0 is malformed); range is the core's check. Errors name the line:
 * malformed_obj, malformed_off, malformed_json / malformed_json_mesh, and
 * out_of_memory. */
bool api_mesh_read_obj(const char *text, size_t len, struct api_mesh *out, struct api_error *err);
bool api_mesh_read_off(const char *text, size_t len, struct api_mesh *out, struct api_error *err);
/* PLY 1.0, ascii, binary_little_endian or binary_big_endian: the "vertex"
 * element's x, y, z (scalars of any type, in any order among other
 * properties) and the "face" element's vertex_indices or vertex_index list
 * (any integer count and index type), polygons fan-triangulated; all other
 * properties and elements skipped; LF, CRLF or CR header lines. text may
 * hold NUL bytes (binary data). Ids are passed on, clamped to int, for the
 * core's range check. Errors are API_CODE_MALFORMED_PLY naming the line
 * (header, ASCII data) or byte offset (binary data), the element, entry and
 * property; a header whose counts cannot fit in the file is refused before
 * anything is allocated for them; over INT_MAX/3 vertices is
 * API_CODE_TOO_MANY_VERTICES; out of memory is API_CODE_OUT_OF_MEMORY. */
bool api_mesh_read_ply(const char *text, size_t len, struct api_mesh *out, struct api_error *err);
/* The vertex and face counts a PLY header declares (after the same header
 * checks as api_mesh_read_ply, so they fit in len), without reading the
 * data: a caller can refuse too many vertices before anything is
 * allocated for them. The reader itself allocates at most about 12 bytes
 * per byte of input (a polygon of 1-byte ids fans into 12 bytes of
 * triangles per id; three 1-byte coordinates make 24 bytes of vertex). */
bool api_mesh_ply_counts(const char *text, size_t len, long long *nv, long long *nf,
                         struct api_error *err);
/* {"vertices": [[x,y,z],...], "faces": [[a,b,c],...]} given as text. */
bool api_mesh_read_json(const char *text, size_t len, struct api_mesh *out, struct api_error *err);
/* The same, refused (too_many_vertices) as soon as the vertex count passes
 * max_vertices (0: no limit) or the triangles pass twice that. The arrays
 * are read without a cJSON node per number (api/json_cut.h): the mesh costs
 * its arrays, less than its text. */
bool api_mesh_read_json_max(const char *text, size_t len, long max_vertices, struct api_mesh *out,
                            struct api_error *err);
struct cJSON;
/* Dispatches on api_mesh_sniff(). */
bool api_mesh_read_any(const char *text, size_t len, struct api_mesh *out, struct api_error *err);

/* Directions: one "x y z" line per face, or a JSON array of [x,y,z]. Must
 * hold exactly nf vectors (API_CODE_DIRECTIONS_COUNT otherwise). On success
 * *out is a new array of 3*nf doubles the caller frees; on failure nothing
 * is allocated. */
bool api_directions_read(const char *text, size_t len, int nf, double **out, struct api_error *err);

/* The same from a parsed cJSON array of [x,y,z]; field names it in errors. */
bool api_directions_from_cjson(const struct cJSON *arr, const char *field, int nf, double **out,
                               struct api_error *err);
/* Non-finite vectors (NaN, inf) are passed through: the core rejects them
 * with AP_EDIRECTIONS naming the face. */

/* The input mesh with its UVs: v lines, vt lines, f v/vt lines. */
void api_obj_write_uv(const struct ap_mesh *m, const double *uv, struct api_buf *out);
/* The input mesh with its UVs as PLY: vertex x y z u v (doubles), face
 * "list uchar int vertex_indices" (0-based); binary little endian unless
 * API_PLY_ASCII. Reads back with api_mesh_read_ply. The values are finite
 * for a solved mesh (ASCII would print a NaN as null). On allocation
 * failure out->failed is set. */
enum api_ply_encoding { API_PLY_BINARY_LE = 0, API_PLY_ASCII };
void api_ply_write_uv(const struct ap_mesh *m, const double *uv, enum api_ply_encoding enc,
                      struct api_buf *out);
/* The remeshed grid as an OBJ quad mesh (rows x cols vertices, quads). */
void api_obj_write_grid(const struct ap_grid *g, struct api_buf *out);

#endif

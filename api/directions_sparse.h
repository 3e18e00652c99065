/*
 * directions_sparse.h -- a direction field in which only some faces are
 * given (the constraints of field smoothing, core/field.h):
 *
 *   text    one line per face, "x y z" (blanks or commas between), or "-"
 *           for a face with no constraint; blank lines and '#' comments
 *           skipped. Exactly nf lines.
 *   JSON    an array of nf entries, each [x, y, z] or null; or an array of
 *           {"face": i, "vector": [x, y, z]} objects, any order, each face at
 *           most once ([] is this form with no face).
 *
 * On success *out is a new array of 3*nf doubles (0 where not given) and
 * *given a new array of nf flags (1 = given); the caller frees both. On
 * failure nothing is allocated. Errors: syntax is API_CODE_MALFORMED_DIRECTIONS
 * naming the line or entry; the wrong number of entries API_CODE_DIRECTIONS_COUNT;
 * a face out of range in the list form the core status AP_EFIELD_RANGE (422
 * field_face_out_of_range, element = that face); out of memory
 * API_CODE_OUT_OF_MEMORY (503). Non-finite numbers pass
 * through: the core rejects them with AP_EDIRECTIONS naming the face.
 */
#ifndef API_DIRECTIONS_SPARSE_H
#define API_DIRECTIONS_SPARSE_H

#include <stddef.h>

#include "api/error.h"

bool api_directions_read_sparse(const char *text, size_t len, int nf, double **out,
                                unsigned char **given, struct api_error *err);

/* The JSON forms from a parsed cJSON array; field names it in errors. */
struct cJSON;
bool api_directions_sparse_from_cjson(const struct cJSON *arr, const char *field, int nf,
                                      double **out, unsigned char **given, struct api_error *err);

#endif

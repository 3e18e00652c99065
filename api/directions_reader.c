/*
 * directions_reader.c -- a full direction field: every face given. The
 * forms and their parser are those of the sparse field
 * (api/directions_sparse.h: "x y z" lines or a JSON array, commas and '#'
 * comments allowed); here a face with no vector ('-' or null) is refused.
 *
 * Non-finite values ("nan", "inf", 1e999) are passed through unchanged: the
 * core rejects them with AP_EDIRECTIONS (422 bad_direction), naming the face.
 */
#include "api/directions_sparse.h"
#include "api/mesh_io.h"

#include <stdlib.h>

/* Keeps *out when every face is given; else frees both and fails. */
static bool require_every_face(double **out, unsigned char *given, int nf, struct api_error *err)
{
    int missing = -1;
    for (int f = 0; f < nf && missing < 0; f++)
        if (!given[f])
            missing = f;
    free(given);
    if (missing < 0)
        return true;
    free(*out);
    *out = NULL;
    return api_fail(err, API_CODE_MALFORMED_DIRECTIONS,
                    "face %d has no direction ('-' or null): a sparse field needs smooth", missing);
}

bool api_directions_from_cjson(const struct cJSON *arr, const char *field, int nf, double **out,
                               struct api_error *err)
{
    unsigned char *given = NULL;
    return api_directions_sparse_from_cjson(arr, field, nf, out, &given, err) &&
           require_every_face(out, given, nf, err);
}

bool api_directions_read(const char *text, size_t len, int nf, double **out, struct api_error *err)
{
    unsigned char *given = NULL;
    return api_directions_read_sparse(text, len, nf, out, &given, err) &&
           require_every_face(out, given, nf, err);
}

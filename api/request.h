/*
 * request.h -- a parameterization request, however it arrived (CLI options,
 * a JSON document, the query string, multipart fields): the mesh, the raw
 * data parameters and one value per row of the parameter table
 * (api/params.h), validated once here so every front end accepts and
 * refuses exactly the same things.
 */
#ifndef API_REQUEST_H
#define API_REQUEST_H

#include "api/error.h"
#include "api/mesh_io.h"
#include "api/params.h"
#include "core/ap.h"

/* Limits of the front end (the daemon's --max-* settings). */
struct api_limits {
    long max_vertices;                /* 0 = unlimited */
    int max_grid_rows, max_grid_cols; /* 0 = unlimited */
};

struct api_request {
    struct api_mesh mesh; /* owned */
    bool have_mesh;
    double *directions;                  /* owned, 3*nf once finished, or NULL */
    unsigned char *given;                /* owned, nf flags (sparse directions), or NULL: all */
    struct api_value value[API_P_COUNT]; /* per parameter row */
    struct ap_options opts;              /* built by api_request_finish() */
    long max_vertices; /* 0: none; JSON meshes are refused as soon as they pass it */
    long
        directions_count; /* entries of directions read before the mesh (0: none), checked at finish */
};

void api_request_init(struct api_request *r);
void api_request_free(struct api_request *r);

/* Sets the parameter named name from its text form, as interface `where`
 * (API_IN_CLI, API_IN_QUERY or API_IN_FORM) gives it. Unknown names and bad
 * values are API_CODE_BAD_PARAMETER naming the parameter. Data parameters
 * (mesh, directions) keep their text for api_request_finish(). */
bool api_request_set_param(struct api_request *r, const char *name, const char *value,
                           unsigned where, struct api_error *err);

/* Reads a mesh in any format (OBJ, OFF, JSON by content; obj_only: OBJ)
 * into r, replacing an earlier one. */
bool api_request_read_mesh(struct api_request *r, const char *text, size_t len, bool obj_only,
                           struct api_error *err);

/* Parses a JSON request document: {"mesh": {...}} or {"obj": "..."} and the
 * parameters of the rows that take JSON. Members not in the table are
 * refused; errors name the member. */
bool api_request_from_json(struct api_request *r, const char *body, size_t len,
                           struct api_error *err);

/* Final checks after every part is in: a mesh is present, the limits hold,
 * the directions parse and match the face count; then builds r->opts from
 * the values and checks them with ap_options_check(). */
bool api_request_finish(struct api_request *r, const struct api_limits *lim, struct api_error *err);

/* The value of a parameter, as the code that uses it reads it. */
static inline const struct api_value *api_request_value(const struct api_request *r, int id)
{
    return &r->value[id];
}

#endif

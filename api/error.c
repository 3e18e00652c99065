/*
 * error.c -- THE table from failures to HTTP: every core status (enum
 * ap_status) and every api code (enum api_code) has one HTTP status, one
 * stable machine-readable code and one title here, and nowhere else.
 *
 * Choices:
 * - Every mesh the core's validation refuses is 422 with the core's own
 *   ap_status_code() string (index_out_of_range, zero_area_face, ...).
 * - AP_ENOMEM is 503 "out_of_memory": running out of memory is a property of
 *   the moment (other jobs in flight), not of the request, so a retry later
 *   or elsewhere can succeed; 500 is kept for bugs.
 * - The problem document's type is "https://anisoparam.dev/problems/<code>",
 *   one stable URI per code.
 */
#include "api/error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

struct entry {
    int http;
    const char *code;  /* NULL: take ap_status_code() */
    const char *title; /* NULL: take ap_strerror() */
    bool cli_only;     /* never sent over HTTP */
};

static const struct entry core_table[AP_STATUS_COUNT] = {
    [AP_OK] = {500, "internal_error", "the core reported success as an error"},
    [AP_ENOMEM] = {503, "out_of_memory", "the service ran out of memory; retry later"},
    [AP_EINVAL] = {400, "bad_parameter", NULL},
    [AP_EEMPTY] = {422, NULL, NULL},
    [AP_EINDEX] = {422, NULL, NULL},
    [AP_ENONFINITE] = {422, NULL, NULL},
    [AP_EREPEATED] = {422, NULL, NULL},
    [AP_EZEROAREA] = {422, NULL, NULL},
    [AP_ENONMANIFOLD_EDGE] = {422, NULL, NULL},
    [AP_ENONMANIFOLD_VERTEX] = {422, NULL, NULL},
    [AP_EORIENTATION] = {422, NULL, NULL},
    [AP_EUNREFERENCED] = {422, NULL, NULL},
    [AP_ECOMPONENTS] = {422, NULL, NULL},
    [AP_ECLOSED] = {422, NULL, NULL},
    [AP_EBOUNDARIES] = {422, NULL, NULL},
    [AP_ECORNERS] = {422, NULL, NULL},
    [AP_EDIRECTIONS] = {422, NULL, NULL},
    [AP_EPOLAR] = {422, NULL, NULL},
    [AP_ESOLVE] = {422, "solver_failed", NULL},
    [AP_ELIMIT] = {413, NULL, NULL},
    [AP_EGENUS] = {422, NULL, NULL},
    [AP_EFIELD_EMPTY] = {422, NULL, NULL},
    [AP_EFIELD_ZERO] = {422, NULL, NULL},
    [AP_EFIELD_RANGE] = {422, NULL, NULL},
};

static const struct entry api_table[API_CODE_COUNT] = {
    [API_CODE_NONE] = {500, "internal_error", "an error was reported without a code"},
    [API_CODE_CORE] = {500, "internal_error", "core error"}, /* resolved via core_table */
    [API_CODE_MALFORMED_JSON] = {400, "malformed_json", "the JSON body cannot be parsed"},
    [API_CODE_MALFORMED_OBJ] = {400, "malformed_obj", "the OBJ mesh cannot be parsed"},
    [API_CODE_MALFORMED_MULTIPART] = {400, "malformed_multipart",
                                      "the multipart body cannot be parsed"},
    [API_CODE_MALFORMED_DIRECTIONS] = {400, "malformed_directions",
                                       "the direction field cannot be parsed"},
    [API_CODE_DIRECTIONS_COUNT] = {400, "directions_count",
                                   "the direction field does not have one vector per face"},
    [API_CODE_BAD_PARAMETER] = {400, "bad_parameter", "a parameter is missing or out of range"},
    [API_CODE_MISSING_MESH] = {400, "missing_mesh", "the request has no mesh"},
    [API_CODE_NOT_FOUND] = {404, "not_found", "no such resource"},
    [API_CODE_METHOD_NOT_ALLOWED] = {405, "method_not_allowed",
                                     "the method is not allowed on this resource"},
    [API_CODE_LENGTH_REQUIRED] = {411, "length_required", "the request needs a Content-Length"},
    [API_CODE_BODY_TOO_LARGE] = {413, "body_too_large", "the request body is over the limit"},
    [API_CODE_UNSUPPORTED_MEDIA] = {415, "unsupported_media_type",
                                    "the request's content type is not supported"},
    [API_CODE_TOO_MANY_VERTICES] = {413, "too_many_vertices",
                                    "the mesh has more vertices than the limit"},
    [API_CODE_GRID_TOO_LARGE] = {400, "grid_too_large", "the remeshed grid is over the limit"},
    [API_CODE_NOT_ACCEPTABLE] = {406, "not_acceptable",
                                 "no representation matches the Accept header"},
    [API_CODE_QUEUE_FULL] = {503, "queue_full", "the job queue is full; retry later"},
    [API_CODE_SHUTTING_DOWN] = {503, "shutting_down", "the service is shutting down"},
    [API_CODE_TIMEOUT] = {504, "timeout", "the job ran past its time limit"},
    [API_CODE_INTERNAL] = {500, "internal_error", "internal error"},
    [API_CODE_OUT_OF_MEMORY] = {503, "out_of_memory", "the service ran out of memory; retry later"},
    [API_CODE_MALFORMED_OFF] = {400, "malformed_off", "the OFF mesh cannot be parsed"},
    [API_CODE_MALFORMED_JSON_MESH] = {400, "malformed_json_mesh",
                                      "the JSON mesh does not have the expected structure"},
    /* The CLI's own: never sent over HTTP (the daemon reads and writes no files). */
    [API_CODE_FILE_UNREADABLE] = {500, "file_unreadable", "an input file cannot be read", true},
    [API_CODE_FILE_UNWRITABLE] = {500, "file_unwritable", "an output file cannot be written", true},
    [API_CODE_MALFORMED_PLY] = {400, "malformed_ply", "the PLY mesh cannot be parsed"},
    [API_CODE_MALFORMED_ENCODING] = {400, "malformed_encoding",
                                     "the compressed request body cannot be decoded"},
    [API_CODE_MALFORMED_REQUEST] = {400, "malformed_request",
                                    "the request's framing or URL is malformed or ambiguous"},
    [API_CODE_URI_TOO_LONG] = {414, "uri_too_long", "the URL or its query is over the limit"},
    [API_CODE_HEADERS_TOO_LARGE] = {431, "headers_too_large",
                                    "the request headers are over the limit"},
    [API_CODE_HTTP_VERSION] = {505, "http_version_not_supported",
                               "the HTTP version is not supported"},
    [API_CODE_JOB_TOO_LARGE] = {413, "job_too_large",
                                "the job needs more memory than the service may use"},
    [API_CODE_RESPONSE_TOO_LARGE] = {413, "response_too_large",
                                     "the answer would be larger than the limit"},
};

bool api_fail(struct api_error *err, enum api_code code, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        err->code = code;
        err->core = AP_OK;
        err->element = -1;
        va_start(ap, fmt);
        vsnprintf(err->detail, sizeof err->detail, fmt, ap);
        va_end(ap);
    }
    return false;
}

bool api_fail_core(struct api_error *err, const struct ap_error *core)
{
    if (err) {
        err->code = API_CODE_CORE;
        err->core = core->status;
        err->element = core->element;
        snprintf(err->detail, sizeof err->detail, "%s", core->detail);
    }
    return false;
}

/* The entry for err, and for core errors the core status it stands for. */
static const struct entry *lookup(const struct api_error *err, enum ap_status *st)
{
    static const struct entry unknown = {500, "internal_error", "unknown error", false};
    *st = AP_OK;
    if (!err || (int)err->code < 0 || err->code >= API_CODE_COUNT)
        return &unknown;
    if (err->code == API_CODE_CORE) {
        if ((int)err->core < 0 || err->core >= AP_STATUS_COUNT)
            return &unknown;
        *st = err->core;
        return &core_table[err->core];
    }
    return &api_table[err->code];
}

int api_error_http_status(const struct api_error *err)
{
    enum ap_status st;
    return lookup(err, &st)->http;
}

const char *api_error_code(const struct api_error *err)
{
    enum ap_status st;
    const struct entry *e = lookup(err, &st);
    return e->code ? e->code : ap_status_code(st);
}

const char *api_error_title(const struct api_error *err)
{
    enum ap_status st;
    const struct entry *e = lookup(err, &st);
    return e->title ? e->title : ap_strerror(st);
}

/* Row k of the two tables read as one list (api_table, then core_table),
 * resolved; *sent is false for the rows that are no code of their own
 * (API_CODE_NONE, API_CODE_CORE, AP_OK) and the CLI's. False past the end. */
static bool table_row(int k, struct api_code_info *out, bool *sent)
{
    const struct entry *e;
    enum ap_status st = AP_OK;
    if (k < 0 || k >= API_CODE_COUNT + AP_STATUS_COUNT)
        return false;
    if (k < API_CODE_COUNT) {
        e = &api_table[k];
        *sent = k != API_CODE_NONE && k != API_CODE_CORE && !e->cli_only;
    } else {
        st = (enum ap_status)(k - API_CODE_COUNT);
        e = &core_table[st];
        *sent = st != AP_OK;
    }
    out->code = e->code ? e->code : ap_status_code(st);
    out->title = e->title ? e->title : ap_strerror(st);
    out->http = e->http;
    return true;
}

bool api_error_code_info(int i, struct api_code_info *out)
{
    struct api_code_info row, earlier;
    bool sent, earlier_sent;
    for (int k = 0; i >= 0 && table_row(k, &row, &sent); k++) {
        bool repeated = false;
        for (int j = 0; j < k && !repeated; j++)
            repeated = table_row(j, &earlier, &earlier_sent) && earlier_sent &&
                       !strcmp(earlier.code, row.code);
        if (!sent || repeated || i-- > 0)
            continue;
        *out = row;
        return true;
    }
    return false;
}

void api_error_problem_json(const struct api_error *err, const char *instance, struct api_buf *out)
{
    const char *code = api_error_code(err);
    api_buf_puts(out, "{\"type\":\"https://anisoparam.dev/problems/");
    api_buf_puts(out, code); /* codes are [a-z_] only */
    api_buf_puts(out, "\",\"title\":");
    api_buf_json_string(out, api_error_title(err));
    api_buf_printf(out, ",\"status\":%d,\"detail\":", api_error_http_status(err));
    api_buf_json_string(out, err && err->detail[0] ? err->detail : api_error_title(err));
    api_buf_puts(out, ",\"code\":");
    api_buf_json_string(out, code);
    if (err && err->element >= 0)
        api_buf_printf(out, ",\"element\":%ld", err->element);
    if (instance) {
        api_buf_puts(out, ",\"instance\":");
        api_buf_json_string(out, instance);
    }
    api_buf_puts(out, "}");
}

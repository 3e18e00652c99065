/*
 * error.h -- the error model: every failure the service or the CLI reports,
 * as an HTTP status and a stable machine-readable code, with a detail line
 * that names the problem. The single table from core statuses to HTTP lives
 * in error.c.
 */
#ifndef API_ERROR_H
#define API_ERROR_H

#include "core/ap.h"
#include "api/buf.h"

/* Errors that arise above the core. Codes are part of the contract. */
enum api_code {
    API_CODE_NONE = 0,
    API_CODE_CORE,                 /* see api_error.core */
    API_CODE_MALFORMED_JSON,       /* 400 */
    API_CODE_MALFORMED_OBJ,        /* 400 (OBJ syntax) */
    API_CODE_MALFORMED_MULTIPART,  /* 400 */
    API_CODE_MALFORMED_DIRECTIONS, /* 400 */
    API_CODE_DIRECTIONS_COUNT,     /* 400: not one direction per face */
    API_CODE_BAD_PARAMETER,        /* 400 */
    API_CODE_MISSING_MESH,         /* 400 */
    API_CODE_NOT_FOUND,            /* 404 */
    API_CODE_METHOD_NOT_ALLOWED,   /* 405 */
    API_CODE_LENGTH_REQUIRED,      /* 411 */
    API_CODE_BODY_TOO_LARGE,       /* 413 */
    API_CODE_UNSUPPORTED_MEDIA,    /* 415 */
    API_CODE_TOO_MANY_VERTICES,    /* 413 */
    API_CODE_GRID_TOO_LARGE,       /* 400 */
    API_CODE_NOT_ACCEPTABLE,       /* 406 */
    API_CODE_QUEUE_FULL,           /* 503 */
    API_CODE_SHUTTING_DOWN,        /* 503 */
    API_CODE_TIMEOUT,              /* 504 */
    API_CODE_INTERNAL,             /* 500: a bug */
    API_CODE_OUT_OF_MEMORY,        /* 503: an allocation failed */
    API_CODE_MALFORMED_OFF,        /* 400 (OFF syntax) */
    API_CODE_MALFORMED_JSON_MESH,  /* 400: valid JSON, but not a mesh */
    API_CODE_FILE_UNREADABLE,      /* CLI only: an input file cannot be read */
    API_CODE_FILE_UNWRITABLE,      /* CLI only: an output file cannot be written */
    API_CODE_MALFORMED_PLY,        /* 400 (PLY header or data) */
    API_CODE_MALFORMED_ENCODING,   /* 400: a gzip/deflate body that does not decode */
    API_CODE_MALFORMED_REQUEST,    /* 400: ambiguous framing, no Host, a bad escape */
    API_CODE_URI_TOO_LONG,         /* 414: the URL or its query is over the limit */
    API_CODE_HEADERS_TOO_LARGE,    /* 431 */
    API_CODE_HTTP_VERSION,         /* 505 */
    API_CODE_JOB_TOO_LARGE,        /* 413: its estimated peak is over --max-memory */
    API_CODE_RESPONSE_TOO_LARGE,   /* 413: the answer would pass --max-response */
    API_CODE_COUNT
};

struct api_error {
    enum api_code code;
    enum ap_status core; /* when code == API_CODE_CORE */
    long element;        /* face/vertex id the detail names, or -1 */
    char detail[512];
};

/* Sets err and returns false, so parsers can `return api_fail(...)`. */
bool api_fail(struct api_error *err, enum api_code code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* Copies a core error into err; returns false. */
bool api_fail_core(struct api_error *err, const struct ap_error *core);

int api_error_http_status(const struct api_error *err);
const char *api_error_code(const struct api_error *err); /* "index_out_of_range" */
const char *api_error_title(const struct api_error *err);
/* One problem code the daemon can send. */
struct api_code_info {
    const char *code; /* "index_out_of_range" */
    int http;         /* its HTTP status (one per code) */
    const char *title;
};
/* The i-th (from 0) distinct code of the table the daemon can send, CLI-only
 * codes left out, in table order: api codes, then the core's statuses.
 * False when i is past the last. The OpenAPI document lists them. */
bool api_error_code_info(int i, struct api_code_info *out);

/* The RFC 9457 problem document: type, title, status, detail, code (and
 * element when known). */
void api_error_problem_json(const struct api_error *err, const char *instance, struct api_buf *out);

#endif

/*
 * pipeline.h -- the one request pipeline: parse (a body in any of its forms,
 * or the CLI's options and files) -> api_solve() (the core) -> api_render()
 * (a document in the format asked for). The CLI and the daemon both run it,
 * so their documents are the same bytes.
 */
#ifndef API_PIPELINE_H
#define API_PIPELINE_H

#include <stdbool.h>
#include <stddef.h>

#include "api/body_type.h"
#include "api/buf.h"
#include "api/error.h"
#include "api/field_stage.h"
#include "api/part.h"
#include "api/request.h"
#include "api/sweep.h"
#include "core/exec.h"
#include "core/approx.h"

/* The solved request: what every output format is rendered from. */
struct api_solution {
    struct ap_mesh mesh;         /* a view of the request's mesh */
    struct api_field_used field; /* the direction field used (api/field_stage.h) */
    struct ap_result res;
    bool has_approx;         /* with a grid: how well it approximates the mesh */
    struct ap_approx approx; /* core/approx.h, relative to the bbox diagonal */
    double approx_ms;
    struct api_sweep sweep; /* a β list or auto: every candidate (api/sweep.h) */
    double solve_seconds;   /* wall time of the core */
    bool ran;               /* the core was called */
};

/* Fills r from a body of the given kind, then the query parameters (later
 * ones override: body, multipart fields, query). The body and the parts'
 * data are freed (or moved into r) as soon as they are parsed. */
bool api_request_from_body(struct api_request *r, enum api_body_kind kind, char **body, size_t len,
                           struct api_part *parts, const struct api_part *query,
                           struct api_error *err);

/* api_request_finish(), the field stage, then the core, with exec (NULL:
 * serial) for the core's parallel steps. On success s owns the result
 * (api_solution_free); on failure s holds nothing to free. */
bool api_solve(struct api_request *r, const struct api_limits *lim, const struct ap_exec *exec,
               struct api_solution *s, struct api_error *err);
void api_solution_free(struct api_solution *s);

/* Everything the daemon's worker does with one request, bytes to bytes. */
struct api_job {
    enum api_body_kind kind;
    char *body; /* owned; freed as soon as it is parsed */
    size_t body_len;
    struct api_part *parts; /* owned multipart parts */
    struct api_part *query; /* owned query parameters */
    int format;             /* api_output_negotiate()'s choice */
    struct api_limits limits;
    size_t max_response;        /* bytes of the answer, 0 = unlimited */
    const struct ap_exec *exec; /* for the core's parallel steps, or NULL */
    const char *instance;       /* request path, for problem documents */
    /* Called once the request is read, before it is solved: the front
     * end's chance to refuse it (or wait) for memory; false with err.
     * NULL: none. */
    bool (*admit)(void *ctx, const struct api_request *r, struct api_error *err);
    void *admit_ctx;
};

struct api_answer {
    int status;
    const char *content_type; /* static string */
    struct api_buf body;      /* owned */
    long vertices;            /* -1 before a mesh was read */
    double solve_seconds;     /* wall time of the core, 0 if not run */
    bool solved;
};

void api_job_free(struct api_job *j); /* what is still owned; idempotent */
/* Runs j and fills a (a problem document on any failure; a->body is always
 * set, or marked failed when even that could not be allocated). */
void api_job_run(struct api_job *j, struct api_answer *a);
/* The answer's size as format would write it for r, estimated before
 * solving (bytes; 0 when it does not grow with the grid): the JSON
 * document takes about 120 bytes per grid point, the grid OBJ about 80. */
size_t api_answer_estimate(int format, const struct api_request *r);
/* a := the problem document of err. */
void api_answer_problem(struct api_answer *a, const struct api_error *err, const char *instance);

extern const char api_ctype_json[], api_ctype_problem[];

#endif

/*
 * pipeline.c -- see pipeline.h. The order of precedence for parameters:
 * the body (JSON document, or a multipart "params" part), then multipart
 * fields, then the query string, each later one overriding.
 */
#include "api/pipeline.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "api/mesh_io.h"
#include "api/output.h"
#include "api/sweep.h"

const char api_ctype_json[] = "application/json";
const char api_ctype_problem[] = "application/problem+json";

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static struct api_part *find_part(struct api_part *list, int id)
{
    for (; list; list = list->next)
        if (api_param_find(list->name, strlen(list->name), API_IN_FORM) == id)
            return list;
    return NULL;
}

/* The parts of a multipart body: "params" (a JSON document of parameters)
 * first, then in order the "mesh" parts (OBJ, OFF or JSON by content; the
 * part's bytes are freed once parsed), the "directions" part (parsed at
 * finish) and the fields. */
static bool read_multipart(struct api_request *r, struct api_part *parts, struct api_error *err)
{
    struct api_part *params = find_part(parts, API_P_PARAMS);
    if (params && !api_request_from_json(r, params->data, params->len, err))
        return false;
    for (struct api_part *p = parts; p; p = p->next) {
        if (p == params)
            continue;
        if (api_param_find(p->name, strlen(p->name), API_IN_FORM) != API_P_MESH) {
            if (!api_request_set_param(r, p->name, p->data, API_IN_FORM, err))
                return false;
            continue;
        }
        if (!api_request_read_mesh(r, p->data, p->len, false, err))
            return false;
        free(p->data);
        p->data = NULL;
        p->len = 0;
    }
    return true;
}

static bool read_body(struct api_request *r, enum api_body_kind kind, const char *body, size_t len,
                      struct api_part *parts, struct api_error *err)
{
    switch (kind) {
    case API_BODY_JSON:
        return api_request_from_json(r, body, len, err);
    case API_BODY_OBJ:
        return api_request_read_mesh(r, body, len, true, err);
    case API_BODY_MESH:
        return api_request_read_mesh(r, body, len, false, err);
    case API_BODY_SNIFF:
        if (api_mesh_sniff(body, len) == API_FORMAT_JSON)
            return api_request_from_json(r, body, len, err);
        return api_request_read_mesh(r, body, len, false, err);
    case API_BODY_MULTIPART:
        return read_multipart(r, parts, err);
    }
    return api_fail(err, API_CODE_INTERNAL, "unknown body kind %d", (int)kind);
}

bool api_request_from_body(struct api_request *r, enum api_body_kind kind, char **body, size_t len,
                           struct api_part *parts, const struct api_part *query,
                           struct api_error *err)
{
    bool ok = read_body(r, kind, *body ? *body : "", len, parts, err);
    free(*body); /* the largest buffer of the request: parsed, so freed */
    *body = NULL;
    for (; ok && query; query = query->next)
        ok = api_request_set_param(r, query->name, query->data, API_IN_QUERY, err);
    return ok;
}

bool api_solve(struct api_request *r, const struct api_limits *lim, const struct ap_exec *exec,
               struct api_solution *s, struct api_error *err)
{
    memset(s, 0, sizeof *s);
    if (!api_request_finish(r, lim, err))
        return false;
    r->opts.exec = exec; /* the field stage runs on it too */
    if (!api_field_prepare(r, &s->field, err))
        return false;
    s->mesh = api_mesh_view(&r->mesh);
    double t0 = now_seconds();
    s->ran = true;
    bool ok = api_sweep_solve(r, s, err);
    s->solve_seconds = now_seconds() - t0;
    if (!ok)
        api_solution_free(s);
    return ok;
}

void api_solution_free(struct api_solution *s)
{
    ap_result_free(&s->res);
    api_field_used_free(&s->field);
    memset(s, 0, sizeof *s);
}

/* ------------------------------------------------------------ jobs */

void api_job_free(struct api_job *j)
{
    free(j->body);
    j->body = NULL;
    api_parts_free(j->parts);
    j->parts = NULL;
    api_parts_free(j->query);
    j->query = NULL;
}

void api_answer_problem(struct api_answer *a, const struct api_error *err, const char *instance)
{
    api_buf_free(&a->body);
    a->status = api_error_http_status(err);
    a->content_type = api_ctype_problem;
    api_error_problem_json(err, instance, &a->body);
}

size_t api_answer_estimate(int format, const struct api_request *r)
{
    const struct api_value *g = &r->value[API_P_GRID];
    size_t points = g->set ? (size_t)g->ids[0] * (size_t)g->ids[1] : 0;
    const char *what = api_output_formats[format].what;
    if (!strcmp(what, "json")) /* measured: 120-122 bytes a point, 40 a vertex */
        return 120 * points + 40 * (size_t)r->mesh.nv;
    if (!strcmp(what, "grid"))
        return 80 * points;
    return 0;
}

static bool response_fits(size_t bytes, size_t max, bool estimated, struct api_error *err)
{
    if (max == 0 || bytes <= max)
        return true;
    return api_fail(err, API_CODE_RESPONSE_TOO_LARGE,
                    estimated ? "the answer would have about %zu bytes; the limit (--max-response) "
                                "is %zu"
                              : "the answer has %zu bytes; the limit (--max-response) is %zu",
                    bytes, max);
}

/* Parse, check the output, solve; false with err. */
static bool run_steps(struct api_job *j, struct api_request *r, struct api_solution *s,
                      struct api_answer *a, struct api_error *err)
{
    bool ok = api_request_from_body(r, j->kind, &j->body, j->body_len, j->parts, j->query, err);
    if (r->have_mesh)
        a->vertices = r->mesh.nv;
    /* The limits first (api_solve checks them again: it is idempotent),
     * then the size of the answer and the memory of the job. */
    if (!ok || !api_output_check(j->format, r, err) || !api_request_finish(r, &j->limits, err) ||
        !response_fits(api_answer_estimate(j->format, r), j->max_response, true, err) ||
        (j->admit && !j->admit(j->admit_ctx, r, err)))
        return false;
    ok = api_solve(r, &j->limits, j->exec, s, err);
    a->solved = s->ran;
    a->solve_seconds = s->solve_seconds;
    if (!ok)
        return false;
    api_buf_init(&a->body);
    if (!api_render(j->format, r, s, &a->body, err) ||
        !response_fits(a->body.len, j->max_response, false, err))
        return false;
    a->status = 200;
    a->content_type = api_output_formats[j->format].media_type;
    return true;
}

void api_job_run(struct api_job *j, struct api_answer *a)
{
    struct api_request r;
    struct api_solution s;
    struct api_error err;
    memset(&err, 0, sizeof err);
    memset(&s, 0, sizeof s);
    api_buf_init(&a->body);
    a->vertices = -1;
    a->solve_seconds = 0;
    a->solved = false;
    api_request_init(&r);
    r.max_vertices = j->limits.max_vertices;
    if (!run_steps(j, &r, &s, a, &err))
        api_answer_problem(a, &err, j->instance);
    api_solution_free(&s);
    api_request_free(&r);
    api_job_free(j);
}

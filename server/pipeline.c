/*
 * pipeline.c -- see pipeline.h. The order of precedence for parameters:
 * body (JSON document or multipart "params" part), then multipart fields,
 * then the query string, each later one overriding.
 */
#include "server/pipeline.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "api/mesh_io.h"
#include "core/ap.h"

const char srv_ctype_json[] = "application/json";
const char srv_ctype_problem[] = "application/problem+json";
const char srv_ctype_obj[] = "model/obj";

void srv_parts_free(struct srv_part *list)
{
    while (list) {
        struct srv_part *next = list->next;
        free(list->name);
        free(list->data);
        free(list);
        list = next;
    }
}

bool srv_parts_add(struct srv_part **list, const char *name, const char *value, size_t len)
{
    struct srv_part *p = calloc(1, sizeof *p);
    if (!p)
        return false;
    p->name = strdup(name);
    p->data = malloc(len + 1);
    if (!p->name || !p->data) {
        srv_parts_free(p);
        return false;
    }
    memcpy(p->data, value, len);
    p->data[len] = '\0';
    p->len = len;
    p->cap = len + 1;
    while (*list)
        list = &(*list)->next;
    *list = p;
    return true;
}

void srv_pipeline_in_free(struct srv_pipeline_in *in)
{
    free(in->body);
    in->body = NULL;
    srv_parts_free(in->parts);
    in->parts = NULL;
    srv_parts_free(in->query);
    in->query = NULL;
}

void srv_problem(struct srv_pipeline_out *out, const struct api_error *err, const char *instance)
{
    api_buf_free(&out->body);
    out->status = api_error_http_status(err);
    out->content_type = srv_ctype_problem;
    api_error_problem_json(err, instance, &out->body);
}

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static bool set_params(struct api_request *r, const struct srv_part *list, struct api_error *err)
{
    for (; list; list = list->next)
        if (!api_request_set_param(r, list->name, list->data, err))
            return false;
    return true;
}

static bool read_mesh(struct api_request *r, const char *text, size_t len, bool obj_only,
                      struct api_error *err)
{
    api_mesh_free(&r->mesh);
    bool ok = obj_only ? api_mesh_read_obj(text, len, &r->mesh, err)
                       : api_mesh_read_any(text, len, &r->mesh, err);
    r->have_mesh = ok;
    return ok;
}

/* The parts of a multipart body: "mesh" (OBJ, OFF or JSON by content),
 * "directions", "params" (a JSON document of parameters) and fields. */
static bool read_multipart(struct api_request *r, struct srv_pipeline_in *in, struct api_error *err)
{
    struct srv_part *mesh = NULL, *dirs = NULL, *params = NULL;
    for (struct srv_part *p = in->parts; p; p = p->next) {
        if (!strcmp(p->name, "mesh"))
            mesh = p;
        else if (!strcmp(p->name, "directions"))
            dirs = p;
        else if (!strcmp(p->name, "params"))
            params = p;
    }
    if (params && !api_request_from_json(r, params->data, params->len, err))
        return false;
    if (mesh) {
        /* OBJ, OFF or JSON by content; replaces a mesh the params part gave. */
        if (!read_mesh(r, mesh->data, mesh->len, false, err))
            return false;
        free(mesh->data); /* the mesh is parsed: give the memory back now */
        mesh->data = NULL;
        mesh->len = 0;
    }
    if (dirs) {
        free(r->directions);
        r->directions = NULL;
        free(r->directions_text);
        r->directions_text = dirs->data; /* moved, parsed in finish() */
        r->directions_len = dirs->len;
        dirs->data = NULL;
        dirs->len = 0;
    }
    for (struct srv_part *p = in->parts; p; p = p->next)
        if (p != mesh && p != dirs && p != params &&
            !api_request_set_param(r, p->name, p->data, err))
            return false;
    return true;
}

static bool parse(struct api_request *r, struct srv_pipeline_in *in, struct api_error *err)
{
    bool ok;
    switch (in->kind) {
    case SRV_BODY_JSON:
        ok = api_request_from_json(r, in->body, in->body_len, err);
        break;
    case SRV_BODY_OBJ:
        ok = read_mesh(r, in->body, in->body_len, true, err);
        break;
    case SRV_BODY_MESH:
        ok = read_mesh(r, in->body, in->body_len, false, err);
        break;
    case SRV_BODY_SNIFF:
        if (api_mesh_sniff(in->body, in->body_len) == API_FORMAT_JSON)
            ok = api_request_from_json(r, in->body, in->body_len, err);
        else
            ok = read_mesh(r, in->body, in->body_len, false, err);
        break;
    case SRV_BODY_MULTIPART:
        ok = read_multipart(r, in, err);
        break;
    default:
        ok = api_fail(err, API_CODE_INTERNAL, "unknown body kind %d", (int)in->kind);
        break;
    }
    free(in->body); /* the largest buffer of the request: parsed, so freed */
    in->body = NULL;
    return ok && set_params(r, in->query, err);
}

void srv_pipeline_run(struct srv_pipeline_in *in, struct srv_pipeline_out *out)
{
    struct api_request r;
    struct api_error err;
    struct ap_result res;
    struct ap_error aperr;
    memset(&err, 0, sizeof err);
    err.element = -1;
    memset(&res, 0, sizeof res);
    api_buf_init(&out->body);
    out->vertices = -1;
    out->solve_seconds = 0;
    out->solved = false;
    api_request_init(&r);

    if (!parse(&r, in, &err))
        goto fail_request;
    if (r.have_mesh)
        out->vertices = r.mesh.nv;
    if (!api_request_finish(&r, &in->limits, &err))
        goto fail_request;
    if (in->output == SRV_OUT_GRID && (r.opts.grid_rows <= 0 || r.opts.grid_cols <= 0)) {
        api_fail(&err, API_CODE_BAD_PARAMETER,
                 "output=grid needs a grid: give grid=RxC (rows x columns)");
        goto fail_request;
    }

    struct ap_mesh view = api_mesh_view(&r.mesh);
    double t0 = now_seconds();
    enum ap_status st = ap_parameterize(&view, &r.opts, &res, &aperr);
    out->solve_seconds = now_seconds() - t0;
    out->solved = true;
    if (st != AP_OK) {
        api_fail_core(&err, &aperr);
        goto fail_request;
    }

    switch (in->output) {
    case SRV_OUT_OBJ:
        api_obj_write_uv(&view, res.uv, &out->body);
        out->content_type = srv_ctype_obj;
        break;
    case SRV_OUT_GRID:
        api_obj_write_grid(&res.grid, &out->body);
        out->content_type = srv_ctype_obj;
        break;
    default:
        api_result_json(&res, r.per_vertex, &out->body);
        out->content_type = srv_ctype_json;
        break;
    }
    if (out->body.failed) {
        api_fail(&err, API_CODE_INTERNAL, "out of memory writing the response");
        goto fail_request;
    }
    out->status = 200;
    ap_result_free(&res);
    api_request_free(&r);
    srv_pipeline_in_free(in);
    return;

fail_request:
    ap_result_free(&res); /* zeroed or owned: safe either way */
    api_request_free(&r);
    srv_pipeline_in_free(in);
    srv_problem(out, &err, in->instance);
}

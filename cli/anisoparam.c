/*
 * anisoparam.c -- the command-line tool: one mesh in, the result document
 * (and any other output format asked for) out, through the same request
 * pipeline as the daemon (api/pipeline.h): the options are rows of the
 * parameter table, the files are read here, and api_solve() and
 * api_render() do the rest.
 *
 * Exit status: 0 success, 2 usage error (unknown option, missing or bad
 * option value), 1 bad input (unreadable file, malformed mesh, refused by
 * the core), each with one line on stderr: "anisoparam: <code>: <detail>".
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/output.h"
#include "api/pipeline.h"
#include "cli/args.h"
#include "cli/file_io.h"
#include "api/exec_pthreads.h"
#include "platform/blas_threads.h"
#include "platform/process_tuning.h"

static int fail_input(const struct api_error *err)
{
    /* One line: the detail must not carry a newline. */
    char detail[sizeof err->detail];
    snprintf(detail, sizeof detail, "%s", err->detail[0] ? err->detail : api_error_title(err));
    for (char *p = detail; *p; p++)
        if (*p == '\n' || *p == '\r')
            *p = ' ';
    fprintf(stderr, "anisoparam: %s: %s\n", api_error_code(err), detail);
    return 1;
}

/* The mesh file into r, and the directions file's text in place of its
 * path. */
static bool read_inputs(struct api_request *r, const char *mesh, struct api_error *err)
{
    char *text = NULL;
    size_t len = 0;
    if (!cli_read_file(mesh, &text, &len, err))
        return false;
    bool ok = api_request_read_mesh(r, text, len, false, err);
    free(text);
    struct api_value *d = &r->value[API_P_DIRECTIONS];
    if (!ok || !d->set)
        return ok;
    if (!cli_read_file(d->text, &text, &len, err))
        return false;
    free(d->text);
    d->text = text;
    d->len = len;
    return true;
}

/* Every format whose option was given, the document always (to standard
 * output without --out-json). */
static bool write_outputs(const struct api_request *r, const struct api_solution *s,
                          struct api_error *err)
{
    for (int f = 0; f < api_output_format_count; f++) {
        const struct api_value *path = api_request_value(r, api_output_formats[f].cli_param);
        if (!path->set && f != API_FORMAT_DOCUMENT)
            continue;
        struct api_buf out;
        api_buf_init(&out);
        bool ok = api_render(f, r, s, &out, err) &&
                  cli_write_file(path->set ? path->text : "-", &out, err);
        api_buf_free(&out);
        if (!ok)
            return false;
    }
    return true;
}

int main(int argc, char **argv)
{
    struct api_request req;
    struct api_solution sol;
    struct api_error err;
    const char *mesh = NULL;
    struct api_exec_pthreads exec;

    platform_tune_memory(argv);
    platform_blas_single_thread(); /* the solver's threads are the executor's (core/exec.h) */
    api_exec_pthreads_init(&exec, 0);
    memset(&sol, 0, sizeof sol);
    api_request_init(&req);
    int rc = cli_parse_args(argc, argv, &req, &mesh);
    if (rc < 0) {
        bool ok = read_inputs(&req, mesh, &err) && api_solve(&req, NULL, &exec.exec, &sol, &err) &&
                  write_outputs(&req, &sol, &err);
        rc = ok ? 0 : fail_input(&err);
    }
    api_solution_free(&sol);
    api_request_free(&req);
    return rc;
}

/*
 * anisoparam.c -- the command-line tool: one mesh in, the result document
 * (and optionally OBJ files) out. Parameters go through
 * api_request_set_param(), so the CLI and the daemon validate alike.
 *
 * Exit status: 0 success, 2 usage error (unknown option, missing or bad
 * option value), 1 bad input (unreadable file, malformed mesh, refused by
 * the core), each with one line on stderr: "anisoparam: <code>: <detail>".
 */
#include "api/buf.h"
#include "api/error.h"
#include "api/mesh_io.h"
#include "api/process_tuning.h"
#include "api/request.h"
#include "core/ap.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ANISOPARAM_VERSION "0.1.0"

static const char usage_text[] =
    "usage: anisoparam [options] MESH          MESH: .obj or .off, or - for OBJ on stdin\n"
    "  --scheme NAME       clamped (default) | anisotropic | conservative | floater |\n"
    "                      floater1997 | uniform\n"
    "  --beta B            beta >= 0 (default 0)\n"
    "  --clamp-factor K    kappa in (0,1] (default 0.9)\n"
    "  --directions FILE   one \"x y z\" line per face, in face order (default: no field)\n"
    "  --corners a,b,c,d   0-based boundary vertex ids, in boundary order\n"
    "  --grid RxC          remeshed grid of R rows and C columns (default: none)\n"
    "  --per-vertex        add per-vertex beta_max and beta_eff arrays to the JSON\n"
    "  --out-json FILE     the JSON document (default: standard output)\n"
    "  --out-obj FILE      the input mesh with its UVs (vt lines, f v/vt)\n"
    "  --out-grid-obj FILE the remeshed grid as an OBJ quad mesh (needs --grid)\n"
    "  --help              this text\n"
    "  --version           the version\n";

static int fail_usage(const char *what, const char *arg)
{
    fprintf(stderr, "anisoparam: usage: %s%s (see anisoparam --help)\n", what, arg);
    return 2;
}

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

/* Writes b to path ("-" = stdout). */
static bool write_out(const char *path, const struct api_buf *b, struct api_error *err)
{
    if (b->failed)
        return api_fail(err, API_CODE_INTERNAL, "out of memory writing %s", path);
    bool is_stdout = strcmp(path, "-") == 0;
    FILE *f = is_stdout ? stdout : fopen(path, "wb");
    if (!f)
        return api_fail(err, API_CODE_NOT_FOUND, "cannot write %s: %s", path, strerror(errno));
    bool ok = fwrite(b->data ? b->data : "", 1, b->len, f) == b->len;
    ok = (is_stdout ? fflush(f) == 0 : fclose(f) == 0) && ok;
    if (!ok)
        return api_fail(err, API_CODE_NOT_FOUND, "cannot write %s: %s", path, strerror(errno));
    return true;
}

struct cli {
    const char *mesh, *directions, *out_json, *out_obj, *out_grid_obj;
};

/* Option table: name, the request parameter it sets (NULL: a file option), takes a value. */
static const struct {
    const char *flag, *param;
    bool value;
} options[] = {
    {"--scheme", "scheme", true},
    {"--beta", "beta", true},
    {"--clamp-factor", "clamp_factor", true},
    {"--corners", "corners", true},
    {"--grid", "grid", true},
    {"--per-vertex", "per_vertex", false},
    {"--directions", NULL, true},
    {"--out-json", NULL, true},
    {"--out-obj", NULL, true},
    {"--out-grid-obj", NULL, true},
};

static int parse_args(int argc, char **argv, struct cli *c, struct api_request *req)
{
    bool only_operands = false;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (only_operands || a[0] != '-' || strcmp(a, "-") == 0) {
            if (c->mesh)
                return fail_usage("more than one MESH given: ", a);
            c->mesh = a;
            continue;
        }
        if (strcmp(a, "--") == 0) {
            only_operands = true;
            continue;
        }
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(usage_text, stdout);
            return 0;
        }
        if (strcmp(a, "--version") == 0) {
            puts("anisoparam " ANISOPARAM_VERSION);
            return 0;
        }
        const char *eq = strchr(a, '=');
        size_t nlen = eq ? (size_t)(eq - a) : strlen(a);
        size_t k, n = sizeof options / sizeof options[0];
        for (k = 0; k < n; k++)
            if (strlen(options[k].flag) == nlen && strncmp(a, options[k].flag, nlen) == 0)
                break;
        if (k == n)
            return fail_usage("unknown option ", a);
        const char *val = NULL;
        if (options[k].value) {
            if (eq)
                val = eq + 1;
            else if (i + 1 < argc)
                val = argv[++i];
            else
                return fail_usage("a value is needed after ", options[k].flag);
        } else if (eq) {
            val = eq + 1;
        }
        if (options[k].param) {
            struct api_error err;
            if (!api_request_set_param(req, options[k].param, val ? val : "true", &err)) {
                fprintf(stderr, "anisoparam: %s: %s (%s)\n", api_error_code(&err), err.detail,
                        options[k].flag);
                return 2;
            }
        } else if (strcmp(options[k].flag, "--directions") == 0) {
            c->directions = val;
        } else if (strcmp(options[k].flag, "--out-json") == 0) {
            c->out_json = val;
        } else if (strcmp(options[k].flag, "--out-obj") == 0) {
            c->out_obj = val;
        } else {
            c->out_grid_obj = val;
        }
    }
    if (!c->mesh)
        return fail_usage("no MESH given", "");
    if (c->out_grid_obj && req->opts.grid_rows == 0)
        return fail_usage("--out-grid-obj needs --grid RxC", "");
    return -1; /* go on */
}

int main(int argc, char **argv)
{
    struct cli c = {NULL, NULL, NULL, NULL, NULL};
    struct api_request req;
    struct api_error err;
    struct ap_result res;
    struct ap_error cerr;
    struct api_buf out;
    char *text = NULL;
    size_t len = 0;
    int rc;

    api_tune_process_memory(argv);
    memset(&res, 0, sizeof res);
    api_buf_init(&out);
    api_request_init(&req);
    rc = parse_args(argc, argv, &c, &req);
    if (rc >= 0)
        goto cleanup_request;
    rc = 1;
    if (!api_read_file(c.mesh, &text, &len, &err)) {
        fail_input(&err);
        goto cleanup_request;
    }
    if (!api_mesh_read_any(text, len, &req.mesh, &err)) {
        fail_input(&err);
        goto cleanup_text;
    }
    req.have_mesh = true;
    free(text);
    text = NULL;
    if (c.directions) {
        if (!api_read_file(c.directions, &text, &len, &err) ||
            !api_directions_read(text, len, req.mesh.nf, &req.directions, &err)) {
            fail_input(&err);
            goto cleanup_text;
        }
        free(text);
        text = NULL;
    }
    if (!api_request_finish(&req, NULL, &err)) {
        fail_input(&err);
        goto cleanup_request;
    }
    struct ap_mesh view = api_mesh_view(&req.mesh);
    memset(&cerr, 0, sizeof cerr);
    if (ap_parameterize(&view, &req.opts, &res, &cerr) != AP_OK) {
        api_fail_core(&err, &cerr);
        fail_input(&err);
        goto cleanup_request;
    }
    api_result_json(&res, req.per_vertex, &out);
    if (!write_out(c.out_json ? c.out_json : "-", &out, &err)) {
        fail_input(&err);
        goto cleanup_result;
    }
    if (c.out_obj) {
        out.len = 0;
        api_obj_write_uv(&view, res.uv, &out);
        if (!write_out(c.out_obj, &out, &err)) {
            fail_input(&err);
            goto cleanup_result;
        }
    }
    if (c.out_grid_obj) {
        out.len = 0;
        api_obj_write_grid(&res.grid, &out);
        if (!write_out(c.out_grid_obj, &out, &err)) {
            fail_input(&err);
            goto cleanup_result;
        }
    }
    rc = 0;
cleanup_result:
    ap_result_free(&res);
    goto cleanup_request;
cleanup_text:
    free(text);
cleanup_request:
    api_request_free(&req);
    api_buf_free(&out);
    return rc;
}

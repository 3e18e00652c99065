/*
 * args.c -- see args.h. Exit status 2 and one line "anisoparam: usage: ..."
 * or "anisoparam: bad_parameter: ..." for every usage error.
 */
#include "cli/args.h"

#include <stdio.h>
#include <string.h>

#include "api/output.h"

static int usage_error(const char *what, const char *arg)
{
    fprintf(stderr, "anisoparam: usage: %s%s (see anisoparam --help)\n", what, arg);
    return 2;
}

static void usage(void)
{
    struct api_buf b;
    api_buf_init(&b);
    api_params_cli_help(&b);
    printf("usage: anisoparam [options] MESH    MESH: a mesh file (OBJ, OFF or JSON, by "
           "content), or - for standard input\n%s"
           "  --help              this text\n"
           "  --version           the version\n",
           b.data ? b.data : "");
    api_buf_free(&b);
}

/* One option at argv[*i]: its row, and its value (the next argument, or
 * after '='). Returns -1 to go on, or an exit status. */
static int one_option(int argc, char **argv, int *i, struct api_request *r)
{
    const char *a = argv[*i], *eq = strchr(a, '=');
    size_t nlen = eq ? (size_t)(eq - a - 2) : strlen(a) - 2;
    int id = api_param_find(a + 2, nlen, API_IN_CLI);
    if (id < 0)
        return usage_error("unknown option ", a);
    const char *val = eq ? eq + 1 : NULL;
    if (!val && api_params[id].type != API_T_BOOL && api_params[id].type != API_T_SMOOTH) {
        if (*i + 1 >= argc)
            return usage_error("a value is needed after ", a);
        val = argv[++*i];
    }
    struct api_error err;
    if (!api_request_set_param(r, api_params[id].name, val ? val : "true", API_IN_CLI, &err)) {
        fprintf(stderr, "anisoparam: %s: %s (%.*s)\n", api_error_code(&err), err.detail,
                (int)(nlen + 2), a);
        return 2;
    }
    return -1;
}

int cli_parse_args(int argc, char **argv, struct api_request *r, const char **mesh)
{
    bool only_operands = false;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int rc = -1;
        if (only_operands || a[0] != '-' || strcmp(a, "-") == 0) {
            if (*mesh)
                return usage_error("more than one MESH given: ", a);
            *mesh = a;
        } else if (strcmp(a, "--") == 0) {
            only_operands = true;
        } else if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage();
            return 0;
        } else if (strcmp(a, "--version") == 0) {
            puts("anisoparam " AP_VERSION);
            return 0;
        } else if (strncmp(a, "--", 2) != 0) {
            return usage_error("unknown option ", a);
        } else if ((rc = one_option(argc, argv, &i, r)) >= 0) {
            return rc;
        }
    }
    if (!*mesh)
        return usage_error("no MESH given", "");
    for (int f = 0; f < api_output_format_count; f++) {
        struct api_error err;
        if (api_request_value(r, api_output_formats[f].cli_param)->set &&
            !api_output_check(f, r, &err))
            return usage_error(err.detail, "");
    }
    return -1;
}

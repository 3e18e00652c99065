/*
 * test_api_output.c -- the output-format table: content negotiation from
 * ?output= and Accept (api_output_negotiate), the grid requirement, and
 * every row rendering through api_render().
 */
#include "api/output.h"
#include "tests/support/testlib.h"

#include <string.h>

static void test_output_negotiation(void)
{
    static const struct {
        int output; /* index into api_output_names, -1 = none */
        const char *accept;
        const char *what; /* NULL: 406 */
    } t[] = {
        {-1, NULL, "json"},
        {-1, "*/*", "json"},
        {-1, "application/json", "json"},
        {-1, "application/problem+json", "json"},
        {-1, "model/obj", "mesh"},
        {-1, "application/json, model/obj;q=0.5", "mesh"},
        {-1, "text/html", NULL},
        {0, "model/obj", NULL},
        {1, "model/*", "mesh"},
        {2, NULL, "mesh"},
        {3, "model/obj", "grid"},
        {3, "application/json", NULL},
        {-1, "image/png", "picture"},
        {-1, "image/svg+xml, application/json", "picture"},
        {5, "image/*", "picture"},
        {5, "application/json", NULL},
        {4, NULL, "field"},
        {4, "image/*", NULL},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        struct api_error e;
        memset(&e, 0, sizeof e);
        int f = api_output_negotiate(t[i].output, -1, t[i].accept, &e);
        if (!t[i].what) {
            CHECK(f < 0 && e.code == API_CODE_NOT_ACCEPTABLE, "case %zu: got %d", i, f);
            continue;
        }
        CHECK(f >= 0 && strcmp(api_output_formats[f].what, t[i].what) == 0, "case %zu: %s", i,
              f >= 0 ? api_output_formats[f].what : e.detail);
    }
}

/* A row refuses, before the solve, what it cannot answer: the grid row and
 * picture=grid without a grid, picture=field without a field. */
static void test_checks(void)
{
    struct api_request r;
    struct api_error e;
    int grid = -1, svg = -1;
    for (int f = 0; f < api_output_format_count; f++) {
        if (!strcmp(api_output_formats[f].what, "grid"))
            grid = f;
        if (!strcmp(api_output_formats[f].media_type, "image/svg+xml"))
            svg = f;
    }
    CHECK(grid >= 0 && svg >= 0, "grid and svg rows");
    api_request_init(&r);
    CHECK(!api_output_check(grid, &r, &e) && e.code == API_CODE_BAD_PARAMETER, "grid, no grid");
    CHECK(api_output_check(svg, &r, &e), "picture=uv needs nothing");
    CHECK(api_request_set_param(&r, "picture", "grid", API_IN_QUERY, &e), "picture=grid");
    CHECK(!api_output_check(svg, &r, &e), "picture=grid, no grid");
    CHECK(api_request_set_param(&r, "grid", "4x4", API_IN_QUERY, &e), "grid");
    CHECK(api_output_check(grid, &r, &e) && api_output_check(svg, &r, &e), "with a grid");
    CHECK(api_request_set_param(&r, "picture", "field", API_IN_QUERY, &e), "picture=field");
    CHECK(!api_output_check(svg, &r, &e), "picture=field, no field");
    CHECK(api_request_set_param(&r, "directions", "1 0 0\n", API_IN_FORM, &e), "directions");
    CHECK(api_output_check(svg, &r, &e), "picture=field with directions");
    api_request_free(&r);
}

/* Every row renders a solved request; each has a CLI option and a media type. */
static void test_every_row_renders(void)
{
    static const char body[] = "{\"mesh\": {\"vertices\": [[0,0,0],[1,0,0],[1,1,0],[0,1,0],"
                               "[0.5,0.5,0.2]], \"faces\": [[0,1,4],[1,2,4],[2,3,4],[3,0,4]]},"
                               " \"grid\": [3, 3], \"picture_size\": 64,"
                               " \"directions\": [[1,0,0],[0,1,0],[1,0,0],[0,1,0]]}";
    struct api_request r;
    struct api_solution s;
    struct api_error e;
    api_request_init(&r);
    CHECK(api_request_from_json(&r, body, strlen(body), &e), "%s", e.detail);
    CHECK(api_solve(&r, NULL, NULL, &s, &e), "%s", e.detail);
    for (int f = 0; f < api_output_format_count; f++) {
        struct api_buf b;
        api_buf_init(&b);
        CHECK(api_render(f, &r, &s, &b, &e) && b.len > 0, "%s renders", api_output_formats[f].what);
        CHECK(api_output_formats[f].media_type && strchr(api_output_formats[f].media_type, '/'),
              "%s: media type", api_output_formats[f].what);
        CHECK(api_params[api_output_formats[f].cli_param].where == API_IN_CLI,
              "%s: its option is the CLI's", api_output_formats[f].what);
        api_buf_free(&b);
    }
    api_solution_free(&s);
    api_request_free(&r);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"output negotiation: ?output= and Accept", test_output_negotiation},
        {"rows refuse before the solve what they cannot answer", test_checks},
        {"every row renders, with a media type and a CLI option", test_every_row_renders},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

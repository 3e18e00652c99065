/*
 * test_api_params.c -- the parameter table and what is derived from it:
 * every default parses as its row's type, the CLI's help lists every CLI
 * row, the OpenAPI pieces are valid JSON naming every row of their
 * interface with the row's bounds, the text and JSON forms of a value agree,
 * the bounds of the engine's options are the core's (ap_options_check
 * accepts exactly what the rows accept), and the documented text forms are
 * what the parser takes: the generated patterns match exactly the texts
 * that parse, and a text number is a decimal number.
 */
#include "api/params.h"
#include "core/ap.h"
#include "tests/support/testlib.h"

#include <cjson/cJSON.h>
#include <limits.h>
#include <math.h>
#include <regex.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void test_defaults_parse(void)
{
    for (int id = 0; id < API_P_COUNT; id++) {
        const struct api_param *p = &api_params[id];
        CHECK(p->name && p->help && p->help[0], "row %d has a name and a help line", id);
        CHECK(p->where != 0, "%s: no interface takes it", p->name);
        if (!p->def)
            continue;
        struct api_value v;
        struct api_error e;
        memset(&v, 0, sizeof v);
        CHECK(api_param_parse_text(id, p->def, &v, &e), "%s: default %s: %s", p->name, p->def,
              e.detail);
        free(v.text);
    }
    /* Names are unique on every interface (CLI dashes included). */
    for (int a = 0; a < API_P_COUNT; a++)
        for (int b = a + 1; b < API_P_COUNT; b++)
            CHECK(strcmp(api_params[a].name, api_params[b].name) != 0, "%s twice",
                  api_params[a].name);
}

static void test_cli_help_lists_rows(void)
{
    struct api_buf b;
    api_buf_init(&b);
    api_params_cli_help(&b);
    CHECK(b.data && !b.failed, "help rendered");
    for (int id = 0; id < API_P_COUNT && b.data; id++) {
        char flag[64];
        size_t k = (size_t)snprintf(flag, sizeof flag, "--");
        for (const char *c = api_params[id].name; *c && k + 1 < sizeof flag; c++)
            flag[k++] = *c == '_' ? '-' : *c;
        flag[k++] = ' '; /* "--output " is not "--output-field" */
        flag[k] = '\0';
        bool listed = strstr(b.data, flag) != NULL;
        CHECK(listed == ((api_params[id].where & API_IN_CLI) != 0), "%s: listed %d", flag, listed);
    }
    for (const char *p = b.data; p && *p; p = strchr(p, '\n') ? strchr(p, '\n') + 1 : "")
        CHECK(strcspn(p, "\n") <= 100, "help line longer than 100 columns: %.40s", p);
    api_buf_free(&b);
}

static cJSON *parse_buf(struct api_buf *b)
{
    cJSON *j = b->data ? cJSON_Parse(b->data) : NULL;
    api_buf_free(b);
    return j;
}

static void test_openapi_pieces(void)
{
    struct api_buf b;
    api_buf_init(&b);
    api_params_query_parameters(&b);
    cJSON *q = parse_buf(&b);
    CHECK(cJSON_IsArray(q), "query parameters are a JSON array");
    int nquery = 0;
    for (int id = 0; id < API_P_COUNT; id++) /* a row, and its alias */
        if (api_params[id].where & API_IN_QUERY)
            nquery += api_params[id].alias ? 2 : 1;
    CHECK(cJSON_GetArraySize(q) == nquery, "%d query parameters, %d rows and aliases",
          cJSON_GetArraySize(q), nquery);
    const cJSON *p;
    cJSON_ArrayForEach(p, q)
    {
        const cJSON *name = cJSON_GetObjectItemCaseSensitive(p, "name");
        const cJSON *schema = cJSON_GetObjectItemCaseSensitive(p, "schema");
        CHECK(cJSON_IsString(name) && cJSON_IsObject(schema), "parameter object");
        if (cJSON_IsString(name) && !strcmp(name->valuestring, "grid"))
            CHECK(cJSON_GetObjectItemCaseSensitive(schema, "pattern") != NULL, "grid pattern");
    }
    cJSON_Delete(q);

    api_buf_init(&b);
    api_params_object_properties(API_IN_JSON, "#/components/schemas/Request/properties/", &b);
    cJSON *o = parse_buf(&b);
    CHECK(cJSON_IsObject(o), "JSON properties are an object");
    for (int id = 0; id < API_P_COUNT && o; id++)
        CHECK((cJSON_GetObjectItemCaseSensitive(o, api_params[id].name) != NULL) ==
                  ((api_params[id].where & API_IN_JSON) != 0),
              "%s in the JSON schema", api_params[id].name);
    const cJSON *k = cJSON_GetObjectItemCaseSensitive(o, "clamp_factor");
    CHECK(k && cJSON_GetObjectItemCaseSensitive(k, "exclusiveMinimum") &&
              cJSON_GetObjectItemCaseSensitive(k, "exclusiveMinimum")->valuedouble ==
                  AP_CLAMP_FACTOR_MIN &&
              cJSON_GetObjectItemCaseSensitive(k, "maximum")->valuedouble == AP_CLAMP_FACTOR_MAX,
          "clamp_factor's bounds are the core's");
    cJSON_Delete(o);
}

/* The JSON and the text forms of the same value give the same value. */
static void test_text_and_json_agree(void)
{
    static const struct {
        const char *name, *text, *json;
    } t[] = {
        {"beta", "2.5", "2.5"},
        {"scheme", "uniform", "\"uniform\""},
        {"grid", "7x9", "[7, 9]"},
        {"grid", "7x9", "\"7x9\""},
        {"corners", "0,3,5,9", "[0,3,5,9]"},
        {"per_vertex", "true", "true"},
        {"clamp_factor", "1", "1"},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        int id = api_param_find(t[i].name, strlen(t[i].name), API_IN_JSON);
        struct api_value a, b;
        struct api_error e;
        memset(&a, 0, sizeof a);
        memset(&b, 0, sizeof b);
        cJSON *j = cJSON_Parse(t[i].json);
        CHECK(id >= 0 && j, "%s", t[i].name);
        if (id < 0 || !j)
            continue;
        CHECK(api_param_parse_text(id, t[i].text, &a, &e), "text %s: %s", t[i].text, e.detail);
        CHECK(api_param_parse_json(id, j, &b, &e), "json %s: %s", t[i].json, e.detail);
        CHECK(a.set && b.set && a.num == b.num && a.index == b.index && a.flag == b.flag &&
                  memcmp(a.ids, b.ids, sizeof a.ids) == 0,
              "%s: %s and %s differ", t[i].name, t[i].text, t[i].json);
        cJSON_Delete(j);
    }
}

/* The table's bounds and ap_options_check() agree at and around the edges. */
static void test_bounds_are_the_cores(void)
{
    static const double samples[] = {-1, -1e-300, 0, 1e-300, 0.5, 1, 1 + 1e-15, 2, 1e300};
    static const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    static const int tri[] = {0, 1, 2};
    struct ap_mesh m = {3, 1, xyz, tri};
    for (size_t i = 0; i < sizeof samples / sizeof samples[0]; i++) {
        char text[64];
        snprintf(text, sizeof text, "%.17g", samples[i]);
        for (int which = 0; which < 2; which++) {
            int id = which ? API_P_CLAMP_FACTOR : API_P_BETA;
            struct api_value v;
            struct api_error e;
            struct ap_error ce;
            struct ap_options o;
            memset(&v, 0, sizeof v);
            bool table = api_param_parse_text(id, text, &v, &e);
            ap_options_init(&o);
            if (which)
                o.clamp_factor = samples[i];
            else
                o.beta = samples[i];
            bool core = ap_options_check(&m, &o, &ce) == AP_OK;
            CHECK(table == core, "%s = %s: table %d, core %d", api_params[id].name, text, table,
                  core);
        }
    }
}

/* Texts around every edge of the integer bounds, in each grammar. */
static const char *const int_texts[] = {
    "0",
    "1",
    "2",
    "9",
    "10",
    "19",
    "20",
    "99",
    "100",
    "007",
    "02",
    "00",
    "",
    "-1",
    "+2",
    " 2",
    "2 ",
    "1e1",
    "2.0",
    "x",
    "2147483646",
    "2147483647",
    "2147483648",
    "2147483650",
    "2147483700",
    "2147490000",
    "2148000000",
    "2200000000",
    "3000000000",
    "9999999999",
    "10000000000",
    "02147483647",
    "0002147483648",
    "1999999999",
    "2099999999",
    "2139999999",
    "2146999999",
    "2147399999",
    "2147479999",
    "2147482999",
    "2147483599",
    "2147483639",
};

/* The text matches pattern (POSIX ERE, the syntax api_param_pattern keeps to). */
static bool matches(const char *re, const char *text)
{
    regex_t rx;
    if (regcomp(&rx, re, REG_EXTENDED | REG_NOSUB) != 0)
        return false;
    bool m = regexec(&rx, text, 0, NULL, 0) == 0;
    regfree(&rx);
    return m;
}

static void check_pattern(int id, const char *text)
{
    struct api_buf re;
    struct api_value v;
    struct api_error e;
    api_buf_init(&re);
    api_param_pattern(id, &re);
    memset(&v, 0, sizeof v);
    bool parses = api_param_parse_text(id, text, &v, &e);
    CHECK(re.data && matches(re.data, text) == parses, "%s \"%s\": parses %d, pattern %.60s...",
          api_params[id].name, text, parses, re.data ? re.data : "(none)");
    api_buf_free(&re);
}

static void test_patterns_are_the_parsers(void)
{
    size_t n = sizeof int_texts / sizeof int_texts[0];
    char text[80];
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j += 3) {
            snprintf(text, sizeof text, "%sx%s", int_texts[i], int_texts[j]);
            check_pattern(API_P_GRID, text);
            snprintf(text, sizeof text, "%sX%s", int_texts[j], int_texts[i]);
            check_pattern(API_P_GRID, text);
            snprintf(text, sizeof text, "%s,%s,%s,%s", int_texts[i], int_texts[j], int_texts[i],
                     int_texts[n - 1 - j]);
            check_pattern(API_P_CORNERS, text);
        }
    static const char *const odd[] = {"2x2x2",     "x2",     "2x",    "2,3,4",
                                      "1,2,3,4,5", ",1,2,3", "1,2,3,"};
    for (size_t i = 0; i < sizeof odd / sizeof odd[0]; i++) {
        check_pattern(API_P_GRID, odd[i]);
        check_pattern(API_P_CORNERS, odd[i]);
    }
}

/* A text number is a decimal number (no blanks, hex, inf or nan): what the
 * document's "type: number" means for a query value or a field. */
static void test_text_numbers_are_decimal(void)
{
    static const struct {
        const char *text;
        bool ok;
    } t[] = {{"2", true},    {"2.", true},     {".5", true},    {"+1", true},   {"1e3", true},
             {"1E+3", true}, {"2.5e-1", true}, {"0", true},     {"-0", true},   {"", false},
             {".", false},   {"e3", false},    {"1e", false},   {"1e+", false}, {" 2", false},
             {"2 ", false},  {"0x10", false},  {"inf", false},  {"nan", false}, {"1.2.3", false},
             {"--1", false}, {"+", false},     {"1e400", false}};
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        struct api_value v;
        struct api_error e;
        memset(&v, 0, sizeof v);
        CHECK(api_param_parse_text(API_P_BETA, t[i].text, &v, &e) == t[i].ok, "beta \"%s\"",
              t[i].text);
    }
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"every row's default parses; names are unique", test_defaults_parse},
        {"the CLI help lists exactly the CLI rows, in 100 columns", test_cli_help_lists_rows},
        {"OpenAPI parameters and properties are generated from the rows", test_openapi_pieces},
        {"a value's text and JSON forms agree", test_text_and_json_agree},
        {"the table accepts exactly what ap_options_check() accepts", test_bounds_are_the_cores},
        {"the GRID and IDS4 patterns match exactly the texts that parse",
         test_patterns_are_the_parsers},
        {"a text number is a decimal number", test_text_numbers_are_decimal},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

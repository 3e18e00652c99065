/*
 * params_doc.c -- what the parameter table says to people and tools: the
 * CLI's option list and the JSON schemas of the OpenAPI document, both
 * generated from the rows of api/param_table.h.
 */
#include "api/params.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define HELP_INDENT 22
#define HELP_WIDTH  100

/* Appends text wrapped at HELP_WIDTH, continuation lines indented; col is
 * the current column. */
static void wrap(struct api_buf *b, const char *text, size_t col)
{
    const char *p = text;
    while (*p) {
        size_t w = strcspn(p, " ");
        if (col + w > HELP_WIDTH && col > HELP_INDENT) {
            if (b->len > 0 && b->data[b->len - 1] == ' ')
                b->len--; /* no trailing blank before the break */
            api_buf_printf(b, "\n%*s", HELP_INDENT, "");
            col = HELP_INDENT;
        }
        api_buf_append(b, p, w);
        col += w;
        p += w;
        if (*p == ' ') {
            api_buf_append(b, " ", 1);
            col++;
            p++;
        }
    }
}

static void cli_flag(struct api_buf *b, const struct api_param *p, size_t *col)
{
    size_t start = b->len;
    api_buf_puts(b, "  --");
    for (const char *c = p->name; *c; c++)
        api_buf_append(b, *c == '_' ? "-" : c, 1);
    if (p->type != API_T_BOOL && p->type != API_T_SMOOTH)
        api_buf_printf(b, " %s", p->metavar ? p->metavar : "VALUE");
    *col = b->len - start;
    if (*col + 1 < HELP_INDENT) {
        api_buf_printf(b, "%*s", (int)(HELP_INDENT - *col), "");
    } else {
        api_buf_printf(b, "\n%*s", HELP_INDENT, "");
    }
    *col = HELP_INDENT;
}

void api_params_cli_help(struct api_buf *out)
{
    for (int id = 0; id < API_P_COUNT; id++) {
        const struct api_param *p = &api_params[id];
        size_t col;
        if (!(p->where & API_IN_CLI))
            continue;
        cli_flag(out, p, &col);
        struct api_buf line;
        api_buf_init(&line);
        api_buf_puts(&line, p->help);
        if (p->type == API_T_NUMBER || p->type == API_T_INT || p->type == API_T_BETA) {
            api_buf_puts(&line, "; ");
            api_param_describe(id, &line);
        }
        if (p->def && p->type != API_T_BOOL && p->type != API_T_SMOOTH)
            api_buf_printf(&line, " (default %s)", p->def);
        wrap(out, line.data ? line.data : "", col);
        api_buf_free(&line);
        api_buf_puts(out, "\n");
    }
}

/* ------------------------------------------------------------ schemas */

static void number_bounds(struct api_buf *b, const struct api_param *p, const char *type)
{
    api_buf_printf(b, "\"type\":\"%s\"", type);
    if (isfinite(p->lo))
        api_buf_printf(b, ",\"%s\":%.17g", p->lo_open ? "exclusiveMinimum" : "minimum", p->lo);
    if (isfinite(p->hi))
        api_buf_printf(b, ",\"%s\":%.17g", p->hi_open ? "exclusiveMaximum" : "maximum", p->hi);
}

/* An integer >= 2 (up to ten digits) in a regular expression. */
#define INT2_RE "0*([2-9]|[1-9][0-9]{1,9})"

static void text_schema(struct api_buf *b, const struct api_param *p)
{
    switch (p->type) {
    case API_T_INT:
        api_buf_puts(b, "\"type\":\"string\",\"pattern\":\"^[0-9]+$\"");
        break;
    case API_T_BETA:
        api_buf_puts(b, "\"type\":\"string\",\"pattern\":\"^(auto|[-+0-9.eE]+(,[-+0-9.eE]+)*)$\"");
        break;
    case API_T_VEC3:
        api_buf_puts(b, "\"type\":\"string\",\"pattern\":\"^[^,]+,[^,]+,[^,]+$\"");
        break;
    case API_T_NUMBER:
        api_buf_puts(b, "\"type\":\"string\",\"pattern\":\"^[-+0-9.eE]+$\"");
        break;
    case API_T_BOOL:
    case API_T_SMOOTH:
        api_buf_puts(b, "\"type\":\"string\",\"enum\":[\"\",\"1\",\"true\",\"0\",\"false\"]");
        break;
    case API_T_GRID:
        api_buf_puts(b, "\"type\":\"string\",\"pattern\":\"^" INT2_RE "[xX]" INT2_RE "$\"");
        break;
    case API_T_IDS4:
        api_buf_puts(b, "\"type\":\"string\",\"pattern\":\"^\\\\d+,\\\\d+,\\\\d+,\\\\d+$\"");
        break;
    default:
        api_buf_puts(b, "\"type\":\"string\"");
        break;
    }
}

static void json_schema(struct api_buf *b, const struct api_param *p)
{
    switch (p->type) {
    case API_T_NUMBER:
        number_bounds(b, p, "number");
        break;
    case API_T_INT:
        number_bounds(b, p, "integer");
        break;
    case API_T_VEC3:
        api_buf_puts(b, "\"oneOf\":[{\"$ref\":\"#/components/schemas/Vec3\"},"
                        "{\"type\":\"string\",\"pattern\":\"^[^,]+,[^,]+,[^,]+$\"}]");
        break;
    case API_T_BOOL:
        api_buf_puts(b, "\"type\":\"boolean\"");
        break;
    case API_T_SMOOTH:
        api_buf_puts(b,
                     "\"oneOf\":[{\"type\":\"boolean\"},{\"type\":\"object\","
                     "\"required\":[\"weight\"],\"additionalProperties\":false,"
                     "\"properties\":{\"weight\":{\"type\":\"number\",\"exclusiveMinimum\":0}}}]");
        break;
    case API_T_FIELD:
        api_buf_puts(b, "\"oneOf\":[{\"type\":\"string\"},{\"type\":\"object\","
                        "\"required\":[\"generator\"],\"properties\":{"
                        "\"generator\":{\"type\":\"string\"},"
                        "\"point\":{\"$ref\":\"#/components/schemas/Vec3\"},"
                        "\"vertex\":{\"type\":\"integer\",\"minimum\":0},"
                        "\"quantile\":{\"type\":\"number\",\"exclusiveMinimum\":0,"
                        "\"exclusiveMaximum\":1}}}]");
        break;
    case API_T_GRID:
        api_buf_printf(b,
                       "\"oneOf\":[{\"type\":\"array\",\"minItems\":2,\"maxItems\":2,"
                       "\"items\":{\"type\":\"integer\",\"minimum\":%g,\"maximum\":%.0f}},"
                       "{\"type\":\"string\",\"pattern\":\"^" INT2_RE "[xX]" INT2_RE "$\"},"
                       "{\"type\":\"null\"}]",
                       p->lo, p->hi);
        break;
    case API_T_IDS4:
        api_buf_puts(b, "\"oneOf\":[{\"type\":\"array\",\"minItems\":4,\"maxItems\":4,"
                        "\"items\":{\"type\":\"integer\",\"minimum\":0,\"maximum\":2147483647}},"
                        "{\"type\":\"string\",\"pattern\":\"^\\\\d+,\\\\d+,\\\\d+,\\\\d+$\"}]");
        break;
    case API_T_MESH:
        api_buf_puts(b, "\"$ref\":\"#/components/schemas/Mesh\"");
        break;
    case API_T_VECTORS:
        api_buf_puts(b, "\"oneOf\":[{\"type\":\"array\","
                        "\"items\":{\"$ref\":\"#/components/schemas/Vec3\"}},"
                        "{\"type\":\"null\"}]");
        break;
    default:
        api_buf_puts(b, "\"type\":\"string\"");
        break;
    }
}

void api_param_schema_json(int id, unsigned where, struct api_buf *out)
{
    const struct api_param *p = &api_params[id];
    api_buf_puts(out, "{");
    if (p->type == API_T_ENUM) {
        api_buf_puts(out, "\"type\":\"string\",\"enum\":[");
        for (int i = 0; p->choices[i]; i++) {
            api_buf_puts(out, i ? "," : "");
            api_buf_json_string(out, p->choices[i]);
        }
        api_buf_puts(out, "]");
    } else if (where == API_IN_JSON) {
        json_schema(out, p);
    } else {
        text_schema(out, p);
    }
    if (p->def && (p->type == API_T_ENUM || where != API_IN_JSON)) {
        api_buf_puts(out, ",\"default\":");
        api_buf_json_string(out, p->def);
    } else if (p->def) {
        api_buf_printf(out, ",\"default\":%s", p->def);
    }
    api_buf_puts(out, ",\"description\":");
    api_buf_json_string(out, p->help);
    api_buf_puts(out, "}");
}

static void query_parameter(struct api_buf *out, int id, const char *name, bool first)
{
    api_buf_puts(out, first ? "{\"name\":" : ",{\"name\":");
    api_buf_json_string(out, name);
    api_buf_puts(out, ",\"in\":\"query\",\"required\":false,\"description\":");
    if (name == api_params[id].name) {
        api_buf_json_string(out, api_params[id].help);
    } else {
        char same[96];
        snprintf(same, sizeof same, "the same as %s", api_params[id].name);
        api_buf_json_string(out, same);
    }
    api_buf_puts(out, ",\"schema\":");
    api_param_schema_json(id, API_IN_QUERY, out);
    api_buf_puts(out, "}");
}

void api_params_query_parameters(struct api_buf *out)
{
    api_buf_puts(out, "[");
    for (int id = 0, k = 0; id < API_P_COUNT; id++) {
        if (!(api_params[id].where & API_IN_QUERY))
            continue;
        query_parameter(out, id, api_params[id].name, k++ == 0);
        if (api_params[id].alias)
            query_parameter(out, id, api_params[id].alias, false);
    }
    api_buf_puts(out, "]");
}

void api_params_object_properties(unsigned where, struct api_buf *out)
{
    api_buf_puts(out, "{");
    for (int id = 0, k = 0; id < API_P_COUNT; id++) {
        if (!(api_params[id].where & where))
            continue;
        api_buf_puts(out, k++ ? "," : "");
        api_buf_json_string(out, api_params[id].name);
        api_buf_puts(out, ":");
        api_param_schema_json(id, where, out);
    }
    api_buf_puts(out, "}");
}

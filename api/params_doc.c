/*
 * params_doc.c -- what the parameter table says to people and tools: the
 * CLI's option list and the JSON schemas of the OpenAPI document, both
 * generated from the rows of api/param_table.h.
 */
#include "api/params.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/field.h"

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
        if (p->type == API_T_NUMBER || p->type == API_T_INT) {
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

/* The regular expressions below are the common subset of ECMA-262 (what
 * JSON Schema's "pattern" means) and POSIX ERE (what the unit test checks
 * them with): groups, alternation, classes and {m,n} only. */

static void digit_class(struct api_buf *b, char lo, char hi)
{
    if (lo == hi)
        api_buf_append(b, &lo, 1);
    else
        api_buf_printf(b, "[%c-%c]", lo, hi);
}

static void any_digits(struct api_buf *b, size_t n)
{
    if (n == 1)
        api_buf_puts(b, "[0-9]");
    else if (n > 1)
        api_buf_printf(b, "[0-9]{%zu}", n);
}

static bool all_of(const char *s, size_t n, char c)
{
    for (size_t i = 0; i < n; i++)
        if (s[i] != c)
            return false;
    return true;
}

/* Every n-digit string from a to b (n digits each, a <= b): equal leading
 * digits, then a's digit with any larger tail, the digits strictly between
 * with any tail, b's digit with any smaller tail. */
static void digit_span(struct api_buf *b, const char *lo, const char *hi, size_t n)
{
    static const char nines[] = "9999999999999999999", zeros[] = "0000000000000000000";
    for (; n > 0 && *lo == *hi; lo++, hi++, n--)
        api_buf_append(b, lo, 1);
    if (n == 0)
        return;
    bool lo_full = all_of(lo + 1, n - 1, '0'), hi_full = all_of(hi + 1, n - 1, '9');
    char first = lo_full ? lo[0] : (char)(lo[0] + 1), last = hi_full ? hi[0] : (char)(hi[0] - 1);
    const char *sep = "";
    bool group = !lo_full + (first <= last) + !hi_full > 1;
    api_buf_puts(b, group ? "(" : "");
    if (!lo_full) {
        api_buf_append(b, lo, 1);
        digit_span(b, lo + 1, nines, n - 1);
        sep = "|";
    }
    if (first <= last) {
        api_buf_puts(b, sep);
        digit_class(b, first, last);
        any_digits(b, n - 1);
        sep = "|";
    }
    if (!hi_full) {
        api_buf_puts(b, sep);
        api_buf_append(b, hi, 1);
        digit_span(b, zeros, hi + 1, n - 1);
    }
    api_buf_puts(b, group ? ")" : "");
}

/* A regular expression (no anchors) for the decimal integers in [lo, hi],
 * 0 <= lo <= hi, leading zeros allowed: what parse_uint() and the bounds
 * check accept together. One alternative per digit count, the counts whose
 * every number is in range as one [1-9][0-9]{m,n}. */
static void uint_range_re(struct api_buf *b, long lo, long hi)
{
    static const char nines[] = "9999999999999999999";
    char a[24], z[24];
    int nlo = snprintf(a, sizeof a, "%ld", lo), nhi = snprintf(z, sizeof z, "%ld", hi);
    bool lo_full = lo <= 1, hi_full = all_of(z, (size_t)nhi, '9');
    int full_from = lo_full ? nlo : nlo + 1, full_to = hi_full ? nhi : nhi - 1;
    if (lo == 0 && nhi > 1)
        full_from = 2; /* 0-9 has its own class */
    api_buf_puts(b, "0*(");
    const char *sep = "";
    for (int n = nlo; n <= nhi; n++) {
        if (n >= full_from && n <= full_to) {
            api_buf_printf(b, "%s[1-9]", sep);
            if (full_to > n)
                api_buf_printf(b, "[0-9]{%d,%d}", n - 1, full_to - 1);
            else
                any_digits(b, (size_t)n - 1);
            n = full_to;
        } else {
            char from[24], to[24];
            if (n == nlo)
                memcpy(from, a, sizeof a);
            else
                snprintf(from, sizeof from, "1%0*d", n - 1, 0);
            snprintf(to, sizeof to, "%.*s", n, n == nhi ? z : nines);
            api_buf_puts(b, sep);
            digit_span(b, from, to, (size_t)n);
        }
        sep = "|";
    }
    api_buf_puts(b, ")");
}

/* The whole text of a GRID ("RxC") or IDS4 ("a,b,c,d") row, anchored. */
static void pattern_re(struct api_buf *b, const struct api_param *p)
{
    api_buf_puts(b, "^");
    if (p->type == API_T_GRID) {
        uint_range_re(b, (long)p->lo, (long)p->hi);
        api_buf_puts(b, "[xX]");
        uint_range_re(b, (long)p->lo, (long)p->hi);
    } else {
        for (int k = 0; k < 4; k++) {
            api_buf_puts(b, k ? "," : "");
            uint_range_re(b, 0, INT_MAX);
        }
    }
    api_buf_puts(b, "$");
}

/* The expressions need no JSON escapes: digits, classes and punctuation. */
static void pattern(struct api_buf *b, const struct api_param *p)
{
    api_buf_puts(b, "\"type\":\"string\",\"pattern\":\"");
    pattern_re(b, p);
    api_buf_puts(b, "\"");
}

void api_param_pattern(int id, struct api_buf *out)
{
    const struct api_param *p = &api_params[id];
    if (p->type == API_T_GRID || p->type == API_T_IDS4)
        pattern_re(out, p);
}

/* A decimal number (what decimal_syntax() in params.c takes), and one that
 * is zero: VEC3's "x,y,z" is three numbers, not all zero. */
#define DECIMAL_RE "[-+]?([0-9]+([.][0-9]*)?|[.][0-9]+)([eE][-+]?[0-9]+)?"
#define ZERO_RE    "[-+]?(0+([.]0*)?|[.]0+)([eE][-+]?[0-9]+)?"
/* A decimal >= 0 (the items of a list of betas): no minus sign but on a zero. */
#define UDECIMAL_RE                                                                                \
    "([+]?([0-9]+([.][0-9]*)?|[.][0-9]+)([eE][-+]?[0-9]+)?|-(0+([.]0*)?|[.]0+)([eE][-+]?[0-9]+)?)"

static void vec3_text(struct api_buf *b)
{
    api_buf_puts(b, "\"type\":\"string\",\"pattern\":\"^" DECIMAL_RE "," DECIMAL_RE "," DECIMAL_RE
                    "$\",\"not\":{\"type\":\"string\",\"pattern\":\"^" ZERO_RE "," ZERO_RE
                    "," ZERO_RE "$\"}");
}

static void number_bounds(struct api_buf *b, const struct api_param *p)
{
    if (isfinite(p->lo))
        api_buf_printf(b, ",\"%s\":%.17g", p->lo_open ? "exclusiveMinimum" : "minimum", p->lo);
    if (isfinite(p->hi))
        api_buf_printf(b, ",\"%s\":%.17g", p->hi_open ? "exclusiveMaximum" : "maximum", p->hi);
}

static void choices(struct api_buf *b, const struct api_param *p, bool nullable)
{
    api_buf_puts(b, nullable ? "\"type\":[\"string\",\"null\"],\"enum\":["
                             : "\"type\":\"string\","
                               "\"enum\":[");
    for (int i = 0; p->choices[i]; i++) {
        api_buf_puts(b, i ? "," : "");
        api_buf_json_string(b, p->choices[i]);
    }
    api_buf_puts(b, nullable ? ",null]" : "]");
}

/* ------------------------------------------------- field generators */

/* The arguments each generator takes (api/field_spec.c reads them). */
enum field_args { ARGS_NONE, ARGS_POINT, ARGS_VERTEX, ARGS_QUANTILE };

static enum field_args field_args(enum ap_field_kind k)
{
    switch (k) {
    case AP_FIELD_CONSTANT:
    case AP_FIELD_RADIAL_POINT:
        return ARGS_POINT;
    case AP_FIELD_RADIAL_VERTEX:
        return ARGS_VERTEX;
    case AP_FIELD_FEATURE:
        return ARGS_QUANTILE;
    default:
        return ARGS_NONE;
    }
}

/* Blanks as api_is_blank() takes them, around the arguments; in JSON. */
#define BLANKS "[ \\t\\r\\f\\u000b]*"
#define ARG    BLANKS DECIMAL_RE BLANKS

/* "NAME" or "NAME:ARGS", one alternative per generator. A quantile's (0, 1)
 * is beyond a regular expression: the description says it. */
static void field_text(struct api_buf *b)
{
    api_buf_puts(b, "\"type\":\"string\",\"pattern\":\"");
    for (int k = 0; k < AP_FIELD_KIND_COUNT; k++) {
        api_buf_printf(b, "%s^%s", k ? "|" : "", ap_field_kind_name((enum ap_field_kind)k));
        switch (field_args((enum ap_field_kind)k)) {
        case ARGS_POINT:
            api_buf_puts(b, ":" ARG "," ARG "," ARG);
            break;
        case ARGS_VERTEX: /* an id: what api_scan_llong takes, and is in [0, INT_MAX] */
            api_buf_puts(b, ":" BLANKS "([+]?");
            uint_range_re(b, 0, INT_MAX);
            api_buf_puts(b, "|-0+)" BLANKS);
            break;
        case ARGS_QUANTILE:
            api_buf_puts(b, "(:" ARG ")?");
            break;
        default:
            break;
        }
        api_buf_puts(b, "$");
    }
    api_buf_puts(b, "\"");
}

/* {"generator": NAME, ...} with the member NAME needs; other members are
 * ignored. */
static void field_object(struct api_buf *b)
{
    static const char *const args[] = {
        [ARGS_POINT] = "\"point\":{\"$ref\":\"#/components/schemas/Vec3\"}",
        [ARGS_VERTEX] = "\"vertex\":{\"type\":\"integer\",\"minimum\":0,\"maximum\":2147483647}",
        [ARGS_QUANTILE] = "\"quantile\":{\"type\":\"number\",\"exclusiveMinimum\":0,"
                          "\"exclusiveMaximum\":1}",
    };
    static const char *const needed[] = {[ARGS_POINT] = "point", [ARGS_VERTEX] = "vertex"};
    api_buf_puts(b, "\"type\":\"object\",\"required\":[\"generator\"],\"properties\":{"
                    "\"generator\":{\"enum\":[");
    for (int k = 0; k < AP_FIELD_KIND_COUNT; k++) {
        api_buf_puts(b, k ? "," : "");
        api_buf_json_string(b, ap_field_kind_name((enum ap_field_kind)k));
    }
    api_buf_puts(b, "]}},\"allOf\":[");
    for (int k = 0, n = 0; k < AP_FIELD_KIND_COUNT; k++) {
        enum field_args a = field_args((enum ap_field_kind)k);
        if (a == ARGS_NONE)
            continue;
        api_buf_printf(b,
                       "%s{\"if\":{\"properties\":{\"generator\":{\"const\":\"%s\"}}},"
                       "\"then\":{\"properties\":{%s}",
                       n++ ? "," : "", ap_field_kind_name((enum ap_field_kind)k), args[a]);
        if (a < (int)(sizeof needed / sizeof needed[0]) && needed[a])
            api_buf_printf(b, ",\"required\":[\"%s\"]", needed[a]);
        api_buf_puts(b, "}}");
    }
    api_buf_puts(b, "]");
}

/* A value as text: the query string, a multipart field. */
static void text_schema(struct api_buf *b, const struct api_param *p)
{
    switch (p->type) {
    case API_T_ENUM:
        choices(b, p, false);
        break;
    case API_T_NUMBER:
    case API_T_INT:
        api_buf_puts(b, p->type == API_T_INT ? "\"type\":\"integer\"" : "\"type\":\"number\"");
        number_bounds(b, p);
        break;
    case API_T_VEC3:
        vec3_text(b);
        break;
    case API_T_BOOL: /* an empty value is true: ?per_vertex */
    case API_T_SMOOTH:
        api_buf_puts(b, "\"anyOf\":[{\"type\":\"boolean\"},"
                        "{\"type\":\"string\",\"enum\":[\"1\",\"0\",\"\"]}]");
        break;
    case API_T_FIELD:
        field_text(b);
        break;
    case API_T_BETA: /* one number, "b1,b2,...", or auto */
        api_buf_puts(b, "\"anyOf\":[{\"type\":\"number\"");
        number_bounds(b, p);
        api_buf_puts(b, "},{\"type\":\"string\",\"pattern\":\"^(auto|" UDECIMAL_RE "(," UDECIMAL_RE
                        ")+)$\"}]");
        break;
    case API_T_GRID:
    case API_T_IDS4:
        pattern(b, p);
        break;
    default:
        api_buf_puts(b, "\"type\":\"string\"");
        break;
    }
}

/* A member of the JSON document; null is taken as absent, except for the
 * mesh members (null is not a mesh). */
static void json_schema(struct api_buf *b, const struct api_param *p)
{
    switch (p->type) {
    case API_T_ENUM:
        choices(b, p, true);
        break;
    case API_T_NUMBER:
        api_buf_puts(b, "\"type\":[\"number\",\"null\"]");
        number_bounds(b, p);
        break;
    case API_T_INT:
        api_buf_puts(b, "\"type\":[\"integer\",\"null\"]");
        number_bounds(b, p);
        break;
    case API_T_VEC3:
        api_buf_puts(b, "\"oneOf\":[{\"$ref\":\"#/components/schemas/Vec3\",\"not\":{\"type\":"
                        "\"array\",\"items\":{\"const\":0}}},{");
        vec3_text(b);
        api_buf_puts(b, "},{\"type\":\"null\"}]");
        break;
    case API_T_BOOL:
        api_buf_puts(b, "\"type\":[\"boolean\",\"null\"]");
        break;
    case API_T_SMOOTH: /* exactly {"weight": W}: no other member */
        api_buf_puts(b, "\"oneOf\":[{\"type\":\"boolean\"},{\"type\":\"object\","
                        "\"required\":[\"weight\"],\"additionalProperties\":false,"
                        "\"properties\":{\"weight\":{\"type\":\"number\",\"exclusiveMinimum\":0}}},"
                        "{\"type\":\"null\"}]");
        break;
    case API_T_FIELD:
        api_buf_puts(b, "\"oneOf\":[{");
        field_text(b);
        api_buf_puts(b, "},{");
        field_object(b);
        api_buf_puts(b, "},{\"type\":\"null\"}]");
        break;
    case API_T_GRID:
        api_buf_printf(b,
                       "\"oneOf\":[{\"type\":\"array\",\"minItems\":2,\"maxItems\":2,"
                       "\"items\":{\"type\":\"integer\",\"minimum\":%.0f,\"maximum\":%.0f}},{",
                       p->lo, p->hi);
        pattern(b, p);
        api_buf_puts(b, "},{\"type\":\"null\"}]");
        break;
    case API_T_IDS4:
        api_buf_printf(b,
                       "\"oneOf\":[{\"type\":\"array\",\"minItems\":4,\"maxItems\":4,"
                       "\"items\":{\"type\":\"integer\",\"minimum\":0,\"maximum\":%d}},{",
                       INT_MAX);
        pattern(b, p);
        api_buf_puts(b, "},{\"type\":\"null\"}]");
        break;
    case API_T_BETA:
        api_buf_puts(b, "\"oneOf\":[{\"type\":[\"number\",\"null\"]");
        number_bounds(b, p);
        api_buf_printf(b,
                       "},{\"type\":\"array\",\"minItems\":1,\"maxItems\":%d,"
                       "\"items\":{\"type\":\"number\"",
                       API_SWEEP_MAX);
        number_bounds(b, p);
        api_buf_puts(b, "}},{\"const\":\"auto\"}]");
        break;
    case API_T_MESH:
        api_buf_puts(b, "\"$ref\":\"#/components/schemas/Mesh\"");
        break;
    case API_T_VECTORS: /* one per face (null: none, with smooth), or a list of faces */
        api_buf_puts(b, "\"type\":[\"array\",\"null\"],\"items\":{\"oneOf\":["
                        "{\"$ref\":\"#/components/schemas/Vec3\"},{\"type\":\"null\"},"
                        "{\"type\":\"object\",\"required\":[\"face\",\"vector\"],"
                        "\"additionalProperties\":false,\"properties\":{"
                        "\"face\":{\"type\":\"integer\",\"minimum\":0},"
                        "\"vector\":{\"$ref\":\"#/components/schemas/Vec3\"}}}]}");
        break;
    case API_T_OBJ:
    default:
        api_buf_puts(b, "\"type\":\"string\"");
        break;
    }
}

/* The default in the value's own JSON type. */
static void default_value(struct api_buf *b, const struct api_param *p)
{
    if (!p->def)
        return;
    api_buf_puts(b, ",\"default\":");
    if (p->type == API_T_NUMBER || p->type == API_T_INT || p->type == API_T_BOOL ||
        p->type == API_T_BETA)
        api_buf_puts(b, p->def);
    else
        api_buf_json_string(b, p->def);
}

static void schema_described(int id, unsigned where, const char *description, struct api_buf *out)
{
    const struct api_param *p = &api_params[id];
    api_buf_puts(out, "{");
    if (where == API_IN_JSON)
        json_schema(out, p);
    else
        text_schema(out, p);
    default_value(out, p);
    api_buf_puts(out, ",\"description\":");
    api_buf_json_string(out, description);
    api_buf_puts(out, "}");
}

void api_param_schema_json(int id, unsigned where, struct api_buf *out)
{
    schema_described(id, where, api_params[id].help, out);
}

/* What an alias's description says: the row it stands for. */
static void alias_description(int id, char *out, size_t n)
{
    snprintf(out, n, "the same as %s", api_params[id].name);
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
        alias_description(id, same, sizeof same);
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

/* One member of an object schema: the row's schema under its name; under
 * its alias, a reference to that (self: the JSON pointer of the properties
 * object, so that tools see one parameter with two names). */
static void object_property(struct api_buf *out, int id, unsigned where, const char *self,
                            bool alias, bool first)
{
    const struct api_param *p = &api_params[id];
    api_buf_puts(out, first ? "" : ",");
    api_buf_json_string(out, alias ? p->alias : p->name);
    api_buf_puts(out, ":");
    if (!alias) {
        api_param_schema_json(id, where, out);
        return;
    }
    char same[96];
    alias_description(id, same, sizeof same);
    api_buf_puts(out, "{\"$ref\":\"");
    api_buf_puts(out, self);
    api_buf_puts(out, p->name); /* names are [a-z_]: no escapes */
    api_buf_puts(out, "\",\"description\":");
    api_buf_json_string(out, same);
    api_buf_puts(out, "}");
}

void api_params_object_properties(unsigned where, const char *self, struct api_buf *out)
{
    api_buf_puts(out, "{");
    for (int id = 0, k = 0; id < API_P_COUNT; id++) {
        if (!(api_params[id].where & where))
            continue;
        object_property(out, id, where, self, false, k++ == 0);
        if (api_params[id].alias && (where & API_IN_HTTP))
            object_property(out, id, where, self, true, false);
    }
    api_buf_puts(out, "}");
}

void api_params_one_name_each(struct api_buf *out)
{
    api_buf_puts(out, "[");
    for (int id = 0, k = 0; id < API_P_COUNT; id++) {
        if (!api_params[id].alias || !(api_params[id].where & API_IN_JSON))
            continue;
        api_buf_puts(out, k++ ? ",{\"not\":{\"required\":[" : "{\"not\":{\"required\":[");
        api_buf_json_string(out, api_params[id].name);
        api_buf_puts(out, ",");
        api_buf_json_string(out, api_params[id].alias);
        api_buf_puts(out, "]}}");
    }
    api_buf_puts(out, "]");
}

/*
 * params.c -- the parameter rows (api/param_table.h) and their parsing from
 * text and JSON. Every message is built from the row: its name, and what its
 * type and bounds expect (describe_expected), so the CLI, the query string,
 * multipart fields and the JSON document refuse alike and say the same.
 */
#include "api/params.h"

#include <assert.h>
#include <cjson/cJSON.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "api/field_spec.h"
#include "api/output.h"
#include "api/picture.h"
#include "core/ap.h"

const struct api_param api_params[API_P_COUNT] = {
#define API_PARAM(id, ...) [API_P_##id] = {__VA_ARGS__},
#include "api/param_table.h"
#undef API_PARAM
};

/* name == s[0, len) with '-' matching '_' when dashes are allowed. */
static bool name_is(const char *name, const char *s, size_t len, bool dashes)
{
    size_t i = 0;
    for (; i < len && name[i]; i++)
        if (s[i] != name[i] && !(dashes && s[i] == '-' && name[i] == '_'))
            return false;
    return i == len && name[i] == '\0';
}

int api_param_find(const char *name, size_t len, unsigned where)
{
    bool dashes = (where & API_IN_JSON) == 0; /* JSON members are spelled exactly */
    for (int id = 0; id < API_P_COUNT; id++) {
        const struct api_param *p = &api_params[id];
        if ((p->where & where) &&
            (name_is(p->name, name, len, dashes) ||
             (p->alias && (where & API_IN_HTTP) && name_is(p->alias, name, len, dashes))))
            return id;
    }
    return -1;
}

/* ------------------------------------------------------------ messages */

static void bound_text(struct api_buf *b, const struct api_param *p)
{
    if (p->type == API_T_GRID) {
        api_buf_printf(b, "RxC with R, C >= %g (rows x columns)", p->lo);
        return;
    }
    api_buf_puts(b, "a finite number");
    if (isfinite(p->lo) && isfinite(p->hi))
        api_buf_printf(b, " in %c%g, %g%c", p->lo_open ? '(' : '[', p->lo, p->hi,
                       p->hi_open ? ')' : ']');
    else if (isfinite(p->lo))
        api_buf_printf(b, " %s %g", p->lo_open ? ">" : ">=", p->lo);
    else if (isfinite(p->hi))
        api_buf_printf(b, " %s %g", p->hi_open ? "<" : "<=", p->hi);
}

void api_param_describe(int id, struct api_buf *b)
{
    const struct api_param *p = &api_params[id];
    switch (p->type) {
    case API_T_ENUM:
        api_buf_puts(b, "one of ");
        for (int i = 0; p->choices[i]; i++)
            api_buf_printf(b, "%s%s",
                           i == 0              ? ""
                           : p->choices[i + 1] ? ", "
                                               : " or ",
                           p->choices[i]);
        break;
    case API_T_NUMBER:
    case API_T_GRID:
        bound_text(b, p);
        break;
    case API_T_INT:
        api_buf_printf(b, "an integer in [%g, %g]", p->lo, p->hi);
        break;
    case API_T_VEC3:
        api_buf_puts(b, "three finite numbers \"x,y,z\", not all zero");
        break;
    case API_T_BOOL:
        api_buf_puts(b, "1, true, 0 or false");
        break;
    case API_T_IDS4:
        api_buf_puts(b, "four non-negative vertex ids \"a,b,c,d\"");
        break;
    case API_T_SMOOTH:
        api_buf_puts(b, "1, true, 0 or false (JSON: true, false or {\"weight\": W})");
        break;
    case API_T_FIELD:
        api_buf_puts(b, "one of " API_FIELD_SPEC_FORMS);
        break;
    case API_T_BETA:
        bound_text(b, p);
        api_buf_printf(b, ", a list of at most %d such numbers \"b1,b2,...\", or \"auto\"",
                       API_SWEEP_MAX);
        break;
    default:
        api_buf_puts(b, "text");
        break;
    }
}

/* Fails with "NAME: expected ..., got ..." (got omitted when NULL). */
static bool fail_expected(int id, const char *got, struct api_error *err)
{
    struct api_buf b;
    api_buf_init(&b);
    api_param_describe(id, &b);
    char shown[48];
    size_t n = 0;
    for (; got && got[n] && n < sizeof shown - 1; n++)
        shown[n] = got[n] >= 0x20 && got[n] < 0x7f ? got[n] : '?';
    shown[n] = '\0';
    api_fail(err, API_CODE_BAD_PARAMETER, "%s: expected %s%s%s%s", api_params[id].name,
             b.data ? b.data : "a valid value", got ? ", got \"" : "", shown,
             got ? (got[n] ? "...\"" : "\"") : "");
    api_buf_free(&b);
    return false;
}

bool api_param_unknown(const char *name, unsigned where, struct api_error *err)
{
    char shown[65];
    size_t n = 0;
    struct api_buf b;
    for (; name && name[n] && n < sizeof shown - 1; n++)
        shown[n] = name[n] >= 0x20 && name[n] < 0x7f ? name[n] : '?';
    shown[n] = '\0';
    api_buf_init(&b);
    for (int id = 0, k = 0; id < API_P_COUNT; id++)
        if (api_params[id].where & where)
            api_buf_printf(&b, "%s%s", k++ ? ", " : "", api_params[id].name);
    api_fail(err, API_CODE_BAD_PARAMETER, "unknown parameter \"%s\" (expected one of %s)", shown,
             b.data ? b.data : "none");
    api_buf_free(&b);
    return false;
}

/* ------------------------------------------------------------ parsing */

/* A non-negative decimal int, the whole of [s, s+n). */
static bool parse_uint(const char *s, size_t n, int *out)
{
    long v = 0;
    if (n == 0)
        return false;
    for (size_t i = 0; i < n; i++) {
        if (s[i] < '0' || s[i] > '9')
            return false;
        v = v * 10 + (s[i] - '0');
        if (v > INT_MAX)
            return false;
    }
    *out = (int)v;
    return true;
}

static bool in_bounds(const struct api_param *p, double x)
{
    return isfinite(x) && (p->lo_open ? x > p->lo : x >= p->lo) &&
           (p->hi_open ? x < p->hi : x <= p->hi);
}

static const char *digits(const char *s)
{
    while (*s >= '0' && *s <= '9')
        s++;
    return s;
}

/* The end of the decimal number at s, or NULL if none starts there: the
 * grammar of JSON's numbers with an optional '+' and either side of the
 * point optional, [+-](D+[.D*]|.D+)[(e|E)[+-]D+]. Of what strtod takes, this
 * leaves out blanks, hex, inf and nan, so the text forms accept what the
 * OpenAPI document's "type: number" says. */
static const char *decimal_end(const char *s)
{
    s += *s == '+' || *s == '-';
    const char *int_end = digits(s), *end = int_end;
    if (*end == '.')
        end = digits(end + 1);
    if (end - s < 1 + (*int_end == '.')) /* no digit at all */
        return NULL;
    if (*end == 'e' || *end == 'E') {
        const char *exp = end + 1 + (end[1] == '+' || end[1] == '-');
        end = digits(exp);
        if (end == exp)
            return NULL;
    }
    return end;
}

static bool decimal_syntax(const char *s)
{
    const char *end = decimal_end(s);
    return end && *end == '\0';
}

static bool parse_number(const struct api_param *p, const char *s, double *out)
{
    char *end;
    if (!decimal_syntax(s))
        return false;
    double x = strtod(s, &end);
    if (*end != '\0' || !in_bounds(p, x))
        return false;
    *out = x;
    return true;
}

static bool parse_int(const struct api_param *p, const char *s, double *out)
{
    double x;
    if (!parse_number(p, s, &x) || x != floor(x))
        return false;
    *out = x;
    return true;
}

/* "x,y,z": three finite decimal numbers, not all zero. */
static bool parse_vec3(const char *s, double v[3])
{
    for (int k = 0; k < 3; k++) {
        const char *end = decimal_end(s);
        if (!end || *end != (k < 2 ? ',' : '\0'))
            return false;
        v[k] = strtod(s, NULL); /* reads the same decimal, up to end */
        if (!isfinite(v[k]))
            return false;
        s = end + (k < 2);
    }
    return v[0] != 0 || v[1] != 0 || v[2] != 0;
}

/* "auto", a number, or "b1,b2,...": comma-separated numbers in bounds. */
static bool parse_beta(const struct api_param *p, const char *s, struct api_value *x)
{
    x->flag = !strcmp(s, "auto");
    x->list = NULL;
    x->nlist = 0;
    if (x->flag)
        return true;
    if (!strchr(s, ','))
        return parse_number(p, s, &x->num);
    double *list = malloc(API_SWEEP_MAX * sizeof *list);
    int n = 0;
    for (const char *q = s; list && *q; n++) {
        const char *end = decimal_end(q);
        double b = end ? strtod(q, NULL) : NAN; /* reads the same decimal, up to end */
        if (n == API_SWEEP_MAX || !end || (*end && *end != ',') || !in_bounds(p, b) ||
            (*end == ',' && !end[1]))
            break;
        list[n] = b;
        q = *end ? end + 1 : end;
        if (!*q) {
            x->list = list, x->nlist = n + 1, x->num = list[0];
            return true;
        }
    }
    free(list);
    return false;
}

static bool parse_enum(const struct api_param *p, const char *s, int *out)
{
    for (int i = 0; p->choices[i]; i++) {
        if (strcmp(s, p->choices[i]) == 0) {
            *out = i;
            return true;
        }
    }
    return false;
}

static bool parse_bool(const char *s, bool *out)
{
    if (!strcmp(s, "1") || !strcmp(s, "true") || !*s)
        *out = true;
    else if (!strcmp(s, "0") || !strcmp(s, "false"))
        *out = false;
    else
        return false;
    return true;
}

/* "RxC" (or "RXC") with both sides within the row's bounds. */
static bool parse_grid(const struct api_param *p, const char *s, int rc[2])
{
    const char *x = strpbrk(s, "xX");
    if (!x || !parse_uint(s, (size_t)(x - s), &rc[0]) || !parse_uint(x + 1, strlen(x + 1), &rc[1]))
        return false;
    return in_bounds(p, rc[0]) && in_bounds(p, rc[1]);
}

/* "a,b,c,d": four non-negative ints. */
static bool parse_ids4(const char *s, int ids[4])
{
    for (int k = 0; k < 4; k++) {
        const char *q = s;
        while (*q && *q != ',')
            q++;
        if (!parse_uint(s, (size_t)(q - s), &ids[k]) || (k < 3 ? *q != ',' : *q != '\0'))
            return false;
        s = *q ? q + 1 : q;
    }
    return true;
}

static bool set_text(struct api_value *v, const char *text, size_t len)
{
    char *t = malloc(len + 1);
    if (!t)
        return false;
    memcpy(t, text, len);
    t[len] = '\0';
    free(v->text);
    v->text = t;
    v->len = len;
    v->set = true;
    return true;
}

bool api_param_parse_text(int id, const char *text, struct api_value *v, struct api_error *err)
{
    const struct api_param *p = &api_params[id];
    struct api_value x = *v;
    bool ok;
    if (!text)
        text = "";
    switch (p->type) {
    case API_T_ENUM:
        ok = parse_enum(p, text, &x.index);
        break;
    case API_T_NUMBER:
        ok = parse_number(p, text, &x.num);
        break;
    case API_T_INT:
        ok = parse_int(p, text, &x.num);
        break;
    case API_T_VEC3:
        ok = parse_vec3(text, x.vec);
        break;
    case API_T_BOOL:
        ok = parse_bool(text, &x.flag);
        break;
    case API_T_GRID:
        ok = parse_grid(p, text, x.ids);
        break;
    case API_T_IDS4:
        ok = parse_ids4(text, x.ids);
        break;
    case API_T_SMOOTH:
        ok = parse_bool(text, &x.flag);
        x.num = NAN;
        break;
    case API_T_BETA:
        ok = parse_beta(p, text, &x);
        if (ok)
            free(v->list); /* the new value replaces the old list */
        break;
    default: /* text and data parameters keep their bytes; a generator is checked first */
        if (p->type == API_T_FIELD && !api_field_spec_parse(text, &(struct ap_field_spec){0}, err))
            return false;
        if (!set_text(v, text, strlen(text)))
            return api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory keeping %s", p->name);
        return true;
    }
    if (!ok)
        return fail_expected(id, text, err);
    x.set = true;
    *v = x;
    return true;
}

/* A JSON array of n non-negative integers (each < 2^31) into out. */
static bool json_ints(const cJSON *j, int n, int *out)
{
    if (!cJSON_IsArray(j) || cJSON_GetArraySize(j) != n)
        return false;
    const cJSON *e = j->child;
    for (int k = 0; k < n; k++, e = e->next) {
        if (!cJSON_IsNumber(e) || e->valuedouble != floor(e->valuedouble) || e->valuedouble < 0 ||
            e->valuedouble > INT_MAX)
            return false;
        out[k] = (int)e->valuedouble;
    }
    return true;
}

/* [x, y, z]: three finite numbers, not all zero. */
static bool json_vec3(const cJSON *j, double v[3])
{
    if (!cJSON_IsArray(j) || cJSON_GetArraySize(j) != 3)
        return false;
    const cJSON *e = j->child;
    for (int k = 0; k < 3; k++, e = e->next) {
        if (!cJSON_IsNumber(e) || !isfinite(e->valuedouble))
            return false;
        v[k] = e->valuedouble;
    }
    return v[0] != 0 || v[1] != 0 || v[2] != 0;
}

/* A number, "auto", or an array of 1..API_SWEEP_MAX numbers in bounds. */
static bool json_beta(const struct api_param *p, const cJSON *j, struct api_value *x)
{
    x->flag = cJSON_IsString(j) && !strcmp(j->valuestring, "auto");
    x->list = NULL;
    x->nlist = 0;
    if (x->flag || cJSON_IsNumber(j)) {
        x->num = cJSON_IsNumber(j) ? j->valuedouble : 0;
        return x->flag || in_bounds(p, x->num);
    }
    int n = cJSON_IsArray(j) ? cJSON_GetArraySize(j) : 0;
    if (n < 1 || n > API_SWEEP_MAX || !(x->list = malloc((size_t)n * sizeof *x->list)))
        return false;
    const cJSON *e = j->child;
    for (int k = 0; k < n; k++, e = e->next) {
        if (!cJSON_IsNumber(e) || !in_bounds(p, e->valuedouble)) {
            free(x->list);
            x->list = NULL;
            return false;
        }
        x->list[k] = e->valuedouble;
    }
    x->nlist = n;
    x->num = x->list[0];
    return true;
}

/* true / false, or {"weight": W} with W a finite number > 0 (soft). */
static bool json_smooth(const cJSON *j, struct api_value *x)
{
    const cJSON *w = cJSON_GetObjectItemCaseSensitive(j, "weight");
    x->flag = cJSON_IsTrue(j) || cJSON_IsObject(j);
    x->num = NAN;
    if (cJSON_IsBool(j))
        return true;
    if (!cJSON_IsObject(j) || !cJSON_IsNumber(w) || !isfinite(w->valuedouble) ||
        !(w->valuedouble > 0) || cJSON_GetArraySize(j) != 1)
        return false;
    x->num = w->valuedouble;
    return true;
}

/* The JSON forms of the typed rows: a string for ENUM, text forms accepted
 * for GRID and IDS4, native numbers, booleans and arrays otherwise. */
static bool parse_json_typed(const struct api_param *p, const cJSON *j, struct api_value *x)
{
    switch (p->type) {
    case API_T_ENUM:
        return cJSON_IsString(j) && parse_enum(p, j->valuestring, &x->index);
    case API_T_NUMBER:
        x->num = cJSON_IsNumber(j) ? j->valuedouble : NAN;
        return in_bounds(p, x->num);
    case API_T_INT:
        x->num = cJSON_IsNumber(j) ? j->valuedouble : NAN;
        return in_bounds(p, x->num) && x->num == floor(x->num);
    case API_T_VEC3:
        if (cJSON_IsString(j))
            return parse_vec3(j->valuestring, x->vec);
        return json_vec3(j, x->vec);
    case API_T_BOOL:
        x->flag = cJSON_IsTrue(j);
        return cJSON_IsBool(j);
    case API_T_GRID:
        if (cJSON_IsString(j))
            return parse_grid(p, j->valuestring, x->ids);
        return json_ints(j, 2, x->ids) && in_bounds(p, x->ids[0]) && in_bounds(p, x->ids[1]);
    case API_T_IDS4:
        return cJSON_IsString(j) ? parse_ids4(j->valuestring, x->ids) : json_ints(j, 4, x->ids);
    case API_T_SMOOTH:
        return json_smooth(j, x);
    case API_T_BETA:
        return json_beta(p, j, x);
    default:
        return false;
    }
}

bool api_param_parse_json(int id, const cJSON *j, struct api_value *v, struct api_error *err)
{
    const struct api_param *p = &api_params[id];
    struct api_value x = *v;
    if (cJSON_IsNull(j))
        return true; /* null: as if absent */
    if (p->type == API_T_FIELD && cJSON_IsObject(j)) {
        char text[256];
        return api_field_spec_text_from_cjson(j, text, sizeof text, err) &&
               api_param_parse_text(id, text, v, err);
    }
    if (p->type == API_T_TEXT || p->type == API_T_OBJ || p->type == API_T_FIELD) {
        if (!cJSON_IsString(j))
            return api_fail(err, API_CODE_BAD_PARAMETER, "%s: expected a string", p->name);
        return api_param_parse_text(id, j->valuestring, v, err);
    }
    if (!parse_json_typed(p, j, &x)) {
        char *shown = cJSON_PrintUnformatted(j);
        fail_expected(id, shown ? shown : "?", err);
        cJSON_free(shown);
        return false;
    }
    if (v->list != x.list)
        free(v->list); /* a BETA list replaced */
    x.set = true;
    *v = x;
    return true;
}

/* ------------------------------------------------------------ values */

void api_values_init(struct api_value v[API_P_COUNT])
{
    memset(v, 0, sizeof(struct api_value) * API_P_COUNT);
    for (int id = 0; id < API_P_COUNT; id++) {
        if (api_params[id].def && api_params[id].type != API_T_TEXT) {
            bool ok = api_param_parse_text(id, api_params[id].def, &v[id], NULL);
            assert(ok && "a row's default parses as its type");
            (void)ok;
            v[id].set = false; /* a default is not a value the caller gave */
        }
    }
}

void api_values_free(struct api_value v[API_P_COUNT])
{
    for (int id = 0; id < API_P_COUNT; id++) {
        free(v[id].text);
        v[id].text = NULL;
        free(v[id].list);
        v[id].list = NULL;
        v[id].nlist = 0;
        v[id].len = 0;
        v[id].set = false;
    }
}

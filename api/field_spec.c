/*
 * field_spec.c -- parsing a generator's text form into struct ap_field_spec
 * (core/field.h). "NAME" or "NAME:ARGS"; numbers as the other readers scan
 * them (api_scan_double, independent of the locale), separated by commas
 * (blanks around them allowed).
 */
#include "api/field_spec.h"

#include <cjson/cJSON.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/buf.h"
#include "api/text_scan.h"

static const char *skip_blanks(const char *p, const char *end)
{
    while (p < end && api_is_blank(*p))
        p++;
    return p;
}

/* n comma-separated finite numbers filling all of [args, end). */
static bool parse_numbers(const char *args, const char *end, double *out, int n)
{
    const char *p = args;
    for (int i = 0; i < n; i++) {
        p = skip_blanks(p, end);
        if (!api_scan_double(&p, end, &out[i]) || !isfinite(out[i]))
            return false;
        p = skip_blanks(p, end);
        if (i + 1 < n && (p >= end || *p++ != ','))
            return false;
    }
    return p == end;
}

static bool parse_vertex(const char *args, const char *end, int *out)
{
    const char *p = skip_blanks(args, end);
    long long v;
    if (!api_scan_llong(&p, end, &v) || v < 0 || v > INT_MAX || skip_blanks(p, end) != end)
        return false;
    *out = (int)v;
    return true;
}

static bool bad(struct api_error *err, const char *text, const char *expected)
{
    return api_fail(err, API_CODE_BAD_PARAMETER, "field \"%.64s\": expected %s", text, expected);
}

bool api_field_spec_parse(const char *text, struct ap_field_spec *out, struct api_error *err)
{
    char name[32];
    const char *colon = strchr(text, ':');
    size_t n = colon ? (size_t)(colon - text) : strlen(text);
    enum ap_field_kind kind;
    if (n >= sizeof name)
        return bad(err, text, "one of " API_FIELD_SPEC_FORMS);
    memcpy(name, text, n);
    name[n] = '\0';
    if (!ap_field_kind_from_name(name, &kind))
        return bad(err, text, "one of " API_FIELD_SPEC_FORMS);
    struct ap_field_spec s;
    ap_field_spec_init(&s, kind);
    const char *args = colon ? colon + 1 : NULL, *end = text + strlen(text);
    switch (kind) {
    case AP_FIELD_CONSTANT:
    case AP_FIELD_RADIAL_POINT:
        if (!args || !parse_numbers(args, end, s.point, 3))
            return bad(err, text,
                       kind == AP_FIELD_CONSTANT ? "constant:X,Y,Z (three finite numbers)"
                                                 : "radial:X,Y,Z (three finite numbers)");
        break;
    case AP_FIELD_RADIAL_VERTEX:
        if (!args || !parse_vertex(args, end, &s.vertex))
            return bad(err, text, "radial-vertex:ID (a vertex id, 0-based)");
        break;
    case AP_FIELD_FEATURE:
        if (args && (!parse_numbers(args, end, &s.quantile, 1) || !(s.quantile > 0.0) ||
                     !(s.quantile < 1.0)))
            return bad(err, text, "feature or feature:Q with Q strictly between 0 and 1");
        break;
    default:
        if (args)
            return bad(err, text, "curvature-min or curvature-max, without arguments");
        break;
    }
    *out = s;
    return true;
}

/* Appends ":" or "," and the numbers of member `name` of obj (count of
 * them, finite) to text; false when it is missing or not numbers. */
static bool append_numbers(const cJSON *obj, const char *name, int count, char *text, size_t n)
{
    const cJSON *m = cJSON_GetObjectItemCaseSensitive(obj, name);
    const cJSON *e = count == 1                                           ? m
                     : cJSON_IsArray(m) && cJSON_GetArraySize(m) == count ? m->child
                                                                          : NULL;
    struct api_buf b;
    int got = 0;
    api_buf_init(&b);
    api_buf_puts(&b, text);
    for (; got < count && cJSON_IsNumber(e) && isfinite(e->valuedouble); got++, e = e->next) {
        api_buf_append(&b, got ? "," : ":", 1);
        api_buf_number(&b, e->valuedouble); /* the shortest form: 0.8, not 0.80000000000000004 */
    }
    bool ok = got == count && b.data && !b.failed && b.len < n;
    if (ok)
        memcpy(text, b.data, b.len + 1);
    api_buf_free(&b);
    return ok;
}

bool api_field_spec_text_from_cjson(const cJSON *obj, char *text, size_t n, struct api_error *err)
{
    const cJSON *g = cJSON_GetObjectItemCaseSensitive(obj, "generator");
    enum ap_field_kind kind;
    if (!cJSON_IsObject(obj) || !cJSON_IsString(g) ||
        !ap_field_kind_from_name(g->valuestring, &kind))
        return api_fail(err, API_CODE_BAD_PARAMETER,
                        "field: expected a generator text or {\"generator\": one of %s, ...}",
                        API_FIELD_SPEC_FORMS);
    snprintf(text, n, "%s", g->valuestring);
    bool ok = true;
    if (kind == AP_FIELD_CONSTANT || kind == AP_FIELD_RADIAL_POINT)
        ok = append_numbers(obj, "point", 3, text, n);
    else if (kind == AP_FIELD_RADIAL_VERTEX)
        ok = append_numbers(obj, "vertex", 1, text, n);
    else if (kind == AP_FIELD_FEATURE && cJSON_GetObjectItemCaseSensitive(obj, "quantile"))
        ok = append_numbers(obj, "quantile", 1, text, n);
    if (!ok)
        return api_fail(err, API_CODE_BAD_PARAMETER, "field: {\"generator\": \"%s\"} needs %s",
                        g->valuestring,
                        kind == AP_FIELD_RADIAL_VERTEX ? "\"vertex\": ID"
                        : kind == AP_FIELD_FEATURE     ? "\"quantile\": Q, a number"
                                                       : "\"point\": [x, y, z]");
    return true;
}

/*
 * field_spec.c -- parsing a generator's text form into struct ap_field_spec
 * (core/field.h). "NAME" or "NAME:ARGS"; numbers as the other readers scan
 * them (api_scan_double, independent of the locale), separated by commas
 * (blanks around them allowed).
 */
#include "api/field_spec.h"

#include <limits.h>
#include <math.h>
#include <string.h>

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

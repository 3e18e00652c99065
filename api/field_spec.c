/*
 * field_spec.c -- parsing a generator's text form into struct ap_field_spec
 * (core/field.h). "NAME" or "NAME:ARGS"; numbers as strtod reads them,
 * separated by commas (blanks around them allowed).
 */
#include "api/field_spec.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *skip_blanks(const char *p)
{
    while (*p == ' ' || *p == '\t')
        p++;
    return p;
}

/* n comma-separated finite numbers filling all of args. */
static bool parse_numbers(const char *args, double *out, int n)
{
    const char *p = args;
    for (int i = 0; i < n; i++) {
        char *end;
        p = skip_blanks(p);
        errno = 0;
        out[i] = strtod(p, &end);
        if (end == p || errno == ERANGE || !isfinite(out[i]))
            return false;
        p = skip_blanks(end);
        if (i + 1 < n && *p++ != ',')
            return false;
    }
    return *p == '\0';
}

static bool parse_vertex(const char *args, int *out)
{
    const char *p = skip_blanks(args);
    char *end;
    errno = 0;
    long v = strtol(p, &end, 10);
    if (end == p || errno == ERANGE || v < 0 || v > INT_MAX || *skip_blanks(end) != '\0')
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
    const char *args = colon ? colon + 1 : NULL;
    switch (kind) {
    case AP_FIELD_CONSTANT:
    case AP_FIELD_RADIAL_POINT:
        if (!args || !parse_numbers(args, s.point, 3))
            return bad(err, text,
                       kind == AP_FIELD_CONSTANT ? "constant:X,Y,Z (three finite numbers)"
                                                 : "radial:X,Y,Z (three finite numbers)");
        break;
    case AP_FIELD_RADIAL_VERTEX:
        if (!args || !parse_vertex(args, &s.vertex))
            return bad(err, text, "radial-vertex:ID (a vertex id, 0-based)");
        break;
    case AP_FIELD_FEATURE:
        if (args &&
            (!parse_numbers(args, &s.quantile, 1) || !(s.quantile > 0.0) || !(s.quantile < 1.0)))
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

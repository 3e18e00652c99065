/*
 * status.c -- names of statuses, schemes and field generators, the error
 * setter, the field spec's defaults.
 */
#include "core/ap.h"
#include "core/field.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static const struct {
    const char *code, *title;
} status_names[AP_STATUS_COUNT] = {
    [AP_OK] = {"ok", "success"},
    [AP_ENOMEM] = {"out_of_memory", "out of memory"},
    [AP_EINVAL] = {"bad_parameter", "a parameter is out of range"},
    [AP_EEMPTY] = {"empty_mesh", "the mesh has no vertices or no faces"},
    [AP_EINDEX] = {"index_out_of_range", "a face refers to a vertex that does not exist"},
    [AP_ENONFINITE] = {"non_finite_coordinate", "a vertex coordinate is not a finite number"},
    [AP_EREPEATED] = {"repeated_vertex", "a face uses the same vertex twice"},
    [AP_EZEROAREA] = {"zero_area_face", "a face has zero area"},
    [AP_ENONMANIFOLD_EDGE] = {"non_manifold_edge", "an edge is shared by more than two faces"},
    [AP_ENONMANIFOLD_VERTEX] = {"non_manifold_vertex",
                                "a vertex joins separate fans of faces (bow-tie)"},
    [AP_EORIENTATION] = {"inconsistent_orientation",
                         "neighbouring faces are oriented inconsistently"},
    [AP_EUNREFERENCED] = {"unreferenced_vertex", "a vertex belongs to no face"},
    [AP_ECOMPONENTS] = {"multiple_components", "the mesh has more than one connected piece"},
    [AP_ECLOSED] = {"closed_surface", "the mesh has no boundary"},
    [AP_EBOUNDARIES] = {"multiple_boundaries", "the mesh has more than one boundary loop"},
    [AP_ECORNERS] = {"bad_corners", "the square's corners cannot be placed"},
    [AP_EDIRECTIONS] = {"bad_direction", "a direction vector is not finite"},
    [AP_EPOLAR] = {"degenerate_ring", "a vertex's one-ring cannot be flattened star-shaped"},
    [AP_ESOLVE] = {"solver_failed", "the sparse linear solve failed"},
    [AP_ELIMIT] = {"limit_exceeded", "the input is over a configured limit"},
    [AP_EGENUS] = {"not_a_disk", "the patch has handles: it is not a topological disk"},
    [AP_EFIELD_EMPTY] = {"field_no_constraint", "the direction field to smooth constrains no face"},
    [AP_EFIELD_ZERO] = {"field_all_zero",
                        "every constraint of the direction field is the zero vector"},
    [AP_EFIELD_RANGE] = {"field_face_out_of_range",
                         "a direction constraint names a face that does not exist"},
};

const char *ap_status_code(enum ap_status st)
{
    if ((int)st < 0 || st >= AP_STATUS_COUNT || !status_names[st].code)
        return "unknown";
    return status_names[st].code;
}

const char *ap_strerror(enum ap_status st)
{
    if ((int)st < 0 || st >= AP_STATUS_COUNT || !status_names[st].title)
        return "unknown error";
    return status_names[st].title;
}

enum ap_status ap_error_set(struct ap_error *err, enum ap_status st, long element, const char *fmt,
                            ...)
{
    if (err) {
        va_list ap;
        err->status = st;
        err->element = element;
        va_start(ap, fmt);
        vsnprintf(err->detail, sizeof err->detail, fmt, ap);
        va_end(ap);
    }
    return st;
}

const char *const ap_scheme_names[AP_SCHEME_COUNT + 1] = {
    [AP_SCHEME_CLAMPED] = "clamped",           [AP_SCHEME_ANISOTROPIC] = "anisotropic",
    [AP_SCHEME_CONSERVATIVE] = "conservative", [AP_SCHEME_FLOATER] = "floater",
    [AP_SCHEME_FLOATER1997] = "floater1997",   [AP_SCHEME_UNIFORM] = "uniform",
};

const char *ap_scheme_name(enum ap_scheme s)
{
    return (int)s >= 0 && s < AP_SCHEME_COUNT ? ap_scheme_names[s] : "unknown";
}

bool ap_scheme_from_name(const char *name, enum ap_scheme *out)
{
    for (int s = 0; s < AP_SCHEME_COUNT; s++) {
        if (name && strcmp(name, ap_scheme_names[s]) == 0) {
            *out = (enum ap_scheme)s;
            return true;
        }
    }
    return false;
}

bool ap_scheme_is_anisotropic(enum ap_scheme s)
{
    return s == AP_SCHEME_CLAMPED || s == AP_SCHEME_ANISOTROPIC || s == AP_SCHEME_CONSERVATIVE;
}

static const char *const kind_names[AP_FIELD_KIND_COUNT] = {
    [AP_FIELD_CONSTANT] = "constant",           [AP_FIELD_RADIAL_POINT] = "radial",
    [AP_FIELD_RADIAL_VERTEX] = "radial-vertex", [AP_FIELD_CURVATURE_MIN] = "curvature-min",
    [AP_FIELD_CURVATURE_MAX] = "curvature-max", [AP_FIELD_FEATURE] = "feature",
};

const char *ap_field_kind_name(enum ap_field_kind k)
{
    return (int)k >= 0 && k < AP_FIELD_KIND_COUNT ? kind_names[k] : "unknown";
}

bool ap_field_kind_from_name(const char *name, enum ap_field_kind *out)
{
    for (int k = 0; k < AP_FIELD_KIND_COUNT; k++) {
        if (name && strcmp(name, kind_names[k]) == 0) {
            *out = (enum ap_field_kind)k;
            return true;
        }
    }
    return false;
}

void ap_field_spec_init(struct ap_field_spec *s, enum ap_field_kind kind)
{
    memset(s, 0, sizeof *s);
    s->kind = kind;
    s->quantile = AP_FIELD_FEATURE_QUANTILE;
}

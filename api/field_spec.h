/*
 * field_spec.h -- the text forms of the field generators ("--field GEN",
 * "field": "GEN", ?field=GEN): constant:X,Y,Z, radial:X,Y,Z,
 * radial-vertex:ID, curvature-min, curvature-max, feature, feature:Q.
 */
#ifndef API_FIELD_SPEC_H
#define API_FIELD_SPEC_H

#include "api/error.h"
#include "core/field.h"

/* Parses text into *out. A name that is not a generator, a missing, extra or
 * malformed argument is API_CODE_BAD_PARAMETER, the detail naming what was
 * expected; *out is untouched on failure. Ranges that need the mesh (the
 * vertex id) are the core's check; the quantile's (0, 1) is checked here. */
bool api_field_spec_parse(const char *text, struct ap_field_spec *out, struct api_error *err);

/* The object form of the JSON document, {"generator": NAME, "point": [x,
 * y, z], "vertex": ID, "quantile": Q} (members as the generator takes
 * them), into the text form text[0, n). */
struct cJSON;
bool api_field_spec_text_from_cjson(const struct cJSON *obj, char *text, size_t n,
                                    struct api_error *err);

/* The accepted forms, for help texts and error details. */
#define API_FIELD_SPEC_FORMS                                                                       \
    "constant:X,Y,Z, radial:X,Y,Z, radial-vertex:ID, curvature-min, curvature-max, feature[:Q]"

#endif

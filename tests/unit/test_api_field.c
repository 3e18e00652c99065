/*
 * test_api_field.c -- the field inputs of api/: generator specs
 * (api/field_spec.c) and sparse direction fields (api/directions_sparse.c).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "api/directions_sparse.h"
#include "api/field_spec.h"
#include "tests/support/testlib.h"

static void test_every_generator_form_parses(void)
{
    struct ap_field_spec s;
    struct api_error e;
    CHECK(api_field_spec_parse("constant:1,0,-2.5", &s, &e) && s.kind == AP_FIELD_CONSTANT &&
              s.point[0] == 1 && s.point[1] == 0 && s.point[2] == -2.5,
          "constant");
    CHECK(api_field_spec_parse("radial: 0.5 , 1e-3,2", &s, &e) && s.kind == AP_FIELD_RADIAL_POINT &&
              s.point[1] == 1e-3,
          "radial");
    CHECK(api_field_spec_parse("radial-vertex:12", &s, &e) && s.kind == AP_FIELD_RADIAL_VERTEX &&
              s.vertex == 12,
          "radial-vertex");
    CHECK(api_field_spec_parse("curvature-min", &s, &e) && s.kind == AP_FIELD_CURVATURE_MIN, "min");
    CHECK(api_field_spec_parse("curvature-max", &s, &e) && s.kind == AP_FIELD_CURVATURE_MAX, "max");
    CHECK(api_field_spec_parse("feature", &s, &e) && s.kind == AP_FIELD_FEATURE &&
              s.quantile == AP_FIELD_FEATURE_QUANTILE,
          "feature");
    CHECK(api_field_spec_parse("feature:0.9", &s, &e) && s.quantile == 0.9, "feature:0.9");
}

static void test_bad_generator_text_is_a_bad_parameter(void)
{
    const char *bad[] = {"",
                         "radial-point:1,2,3",
                         "constant",
                         "constant:1,2",
                         "constant:1,2,3,4",
                         "constant:1,nan,3",
                         "radial:1,2,x",
                         "radial-vertex:-1",
                         "radial-vertex:1.5",
                         "radial-vertex:99999999999",
                         "radial-vertex",
                         "curvature-max:1",
                         "feature:1",
                         "feature:0",
                         "feature:abc",
                         "feature:",
                         "averyveryveryveryverylonggeneratorname:1"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        struct ap_field_spec s;
        memset(&s, 0x5a, sizeof s);
        struct ap_field_spec before = s;
        struct api_error e;
        CHECK(!api_field_spec_parse(bad[i], &s, &e) && e.code == API_CODE_BAD_PARAMETER,
              "\"%s\" accepted", bad[i]);
        CHECK(memcmp(&s, &before, sizeof s) == 0, "\"%s\": output written", bad[i]);
        CHECK(strstr(e.detail, "expected") != NULL, "\"%s\": %s", bad[i], e.detail);
    }
}

static bool read(const char *text, int nf, double **d, unsigned char **g, struct api_error *e)
{
    return api_directions_read_sparse(text, strlen(text), nf, d, g, e);
}

/* Every form of the same sparse field: face 1 (1, 2, 3), face 3 (0, 0, -1). */
static void test_the_three_sparse_forms_read_alike(void)
{
    const char *forms[] = {
        "-\n1 2 3\n# comment\n\n-\n0,0,-1\n",
        "[null, [1, 2, 3], null, [0, 0, -1]]",
        "[{\"face\": 3, \"vector\": [0, 0, -1]}, {\"face\": 1, \"vector\": [1, 2, 3]}]",
    };
    for (int i = 0; i < 3; i++) {
        double *d = NULL;
        unsigned char *g = NULL;
        struct api_error e;
        CHECK(read(forms[i], 4, &d, &g, &e), "form %d: %s", i, e.detail);
        if (!d)
            continue;
        CHECK(!g[0] && g[1] && !g[2] && g[3], "form %d: flags", i);
        CHECK(d[3] == 1 && d[4] == 2 && d[5] == 3 && d[11] == -1 && d[0] == 0, "form %d: values",
              i);
        free(d);
        free(g);
    }
    double *d = NULL;
    unsigned char *g = NULL;
    struct api_error e;
    CHECK(read("[]", 5, &d, &g, &e) && g[0] + g[1] + g[2] + g[3] + g[4] == 0, "[]: no face");
    free(d);
    free(g);
    CHECK(read("nan 0 0\n-\n", 2, &d, &g, &e) && isnan(d[0]) && g[0], "nan passes through");
    free(d);
    free(g);
}

static void test_bad_sparse_fields_have_their_own_code(void)
{
    struct {
        const char *text;
        int nf;
        enum api_code code;
        enum ap_status core;
    } t[] = {
        {"-\n1 2 3\n", 3, API_CODE_DIRECTIONS_COUNT, AP_OK},
        {"[null, [1, 2, 3]]", 3, API_CODE_DIRECTIONS_COUNT, AP_OK},
        {"- 1\n1 2 3\n", 2, API_CODE_MALFORMED_DIRECTIONS, AP_OK},
        {"1 2\n", 1, API_CODE_MALFORMED_DIRECTIONS, AP_OK},
        {"1 2 3 4\n", 1, API_CODE_MALFORMED_DIRECTIONS, AP_OK},
        {"[null, [1, 2]]", 2, API_CODE_MALFORMED_DIRECTIONS, AP_OK},
        {"[{\"face\": 1.5, \"vector\": [1, 2, 3]}]", 3, API_CODE_MALFORMED_DIRECTIONS, AP_OK},
        {"[{\"face\": 1, \"vector\": [1, 2, 3]}, {\"face\": 1, \"vector\": [1, 2, 3]}]", 3,
         API_CODE_MALFORMED_DIRECTIONS, AP_OK},
        {"[{\"face\": 0}]", 3, API_CODE_MALFORMED_DIRECTIONS, AP_OK},
        {"[{\"face\": 3, \"vector\": [1, 2, 3]}]", 3, API_CODE_CORE, AP_EFIELD_RANGE},
        {"[{\"face\": -1, \"vector\": [1, 2, 3]}]", 3, API_CODE_CORE, AP_EFIELD_RANGE},
        {"[{\"face\": 1e12, \"vector\": [1, 2, 3]}]", 3, API_CODE_CORE, AP_EFIELD_RANGE},
        {"[1, 2", 3, API_CODE_MALFORMED_DIRECTIONS, AP_OK},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        double *d = NULL;
        unsigned char *g = NULL;
        struct api_error e;
        bool ok = read(t[i].text, t[i].nf, &d, &g, &e);
        CHECK(!ok && e.code == t[i].code && (t[i].code != API_CODE_CORE || e.core == t[i].core),
              "\"%s\": code %d core %d (%s)", t[i].text, (int)e.code, (int)e.core, e.detail);
        CHECK(d == NULL && g == NULL, "\"%s\": allocated on failure", t[i].text);
    }
    double *d = NULL;
    unsigned char *g = NULL;
    struct api_error e;
    CHECK(!read("[{\"face\": 7, \"vector\": [1, 2, 3]}]", 3, &d, &g, &e) && e.element == 7 &&
              api_error_http_status(&e) == 422 &&
              strcmp(api_error_code(&e), "field_face_out_of_range") == 0,
          "face 7: element %ld, %d %s", e.element, api_error_http_status(&e), api_error_code(&e));
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"every generator form parses", test_every_generator_form_parses},
        {"bad generator text is a bad_parameter naming what was expected",
         test_bad_generator_text_is_a_bad_parameter},
        {"the three sparse forms read alike", test_the_three_sparse_forms_read_alike},
        {"bad sparse fields have their own code", test_bad_sparse_fields_have_their_own_code},
    };
    return test_main(argc, argv, cases, sizeof cases / sizeof cases[0]);
}

/*
 * test_api_error.c -- the one table from failures to HTTP: mesh-validation
 * statuses are 422 with the core's code, the others as documented; every
 * code string is distinct; the problem document is valid RFC 9457 JSON; the
 * listing of codes (the OpenAPI document's enum) holds every code the daemon
 * can send, once, with the status it is sent with, and no CLI-only code.
 */
#include "api/error.h"
#include "tests/support/testlib.h"

#include <cjson/cJSON.h>
#include <string.h>

static struct api_error core_err(enum ap_status st)
{
    struct api_error e;
    struct ap_error ce;
    ap_error_set(&ce, st, 7, "face 7: something about \"it\"");
    api_fail_core(&e, &ce);
    return e;
}

static void test_core_statuses(void)
{
    for (int st = AP_EEMPTY; st <= AP_EPOLAR; st++) {
        struct api_error e = core_err((enum ap_status)st);
        CHECK(api_error_http_status(&e) == 422, "%s -> %d", ap_status_code(st),
              api_error_http_status(&e));
        CHECK(strcmp(api_error_code(&e), ap_status_code(st)) == 0, "code %s vs %s",
              api_error_code(&e), ap_status_code(st));
        CHECK(e.element == 7, "element kept");
    }
    struct {
        enum ap_status st;
        int http;
        const char *code;
    } fixed[] = {{AP_EINVAL, 400, "bad_parameter"},      {AP_ELIMIT, 413, NULL},
                 {AP_ESOLVE, 422, "solver_failed"},      {AP_ENOMEM, 503, "out_of_memory"},
                 {AP_EINDEX, 422, "index_out_of_range"}, {AP_EZEROAREA, 422, "zero_area_face"}};
    for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++) {
        struct api_error e = core_err(fixed[i].st);
        CHECK(api_error_http_status(&e) == fixed[i].http, "%s -> %d", ap_status_code(fixed[i].st),
              api_error_http_status(&e));
        if (fixed[i].code)
            CHECK(strcmp(api_error_code(&e), fixed[i].code) == 0, "%s", api_error_code(&e));
    }
}

static void test_api_codes(void)
{
    struct {
        enum api_code c;
        int http;
        const char *code;
    } t[] = {
        {API_CODE_MALFORMED_JSON, 400, "malformed_json"},
        {API_CODE_MALFORMED_OBJ, 400, "malformed_obj"},
        {API_CODE_MALFORMED_MULTIPART, 400, "malformed_multipart"},
        {API_CODE_MALFORMED_DIRECTIONS, 400, "malformed_directions"},
        {API_CODE_DIRECTIONS_COUNT, 400, "directions_count"},
        {API_CODE_BAD_PARAMETER, 400, "bad_parameter"},
        {API_CODE_MISSING_MESH, 400, "missing_mesh"},
        {API_CODE_NOT_FOUND, 404, "not_found"},
        {API_CODE_METHOD_NOT_ALLOWED, 405, "method_not_allowed"},
        {API_CODE_LENGTH_REQUIRED, 411, "length_required"},
        {API_CODE_BODY_TOO_LARGE, 413, "body_too_large"},
        {API_CODE_UNSUPPORTED_MEDIA, 415, "unsupported_media_type"},
        {API_CODE_TOO_MANY_VERTICES, 413, "too_many_vertices"},
        {API_CODE_GRID_TOO_LARGE, 400, "grid_too_large"},
        {API_CODE_NOT_ACCEPTABLE, 406, "not_acceptable"},
        {API_CODE_QUEUE_FULL, 503, "queue_full"},
        {API_CODE_SHUTTING_DOWN, 503, "shutting_down"},
        {API_CODE_TIMEOUT, 504, "timeout"},
        {API_CODE_INTERNAL, 500, "internal_error"},
        {API_CODE_OUT_OF_MEMORY, 503, "out_of_memory"}, /* as the core's AP_ENOMEM */
        {API_CODE_MALFORMED_OFF, 400, "malformed_off"},
        {API_CODE_MALFORMED_JSON_MESH, 400, "malformed_json_mesh"},
        {API_CODE_FILE_UNREADABLE, 500, "file_unreadable"},
        {API_CODE_FILE_UNWRITABLE, 500, "file_unwritable"},
        {API_CODE_MALFORMED_PLY, 400, "malformed_ply"},
        {API_CODE_MALFORMED_ENCODING, 400, "malformed_encoding"},
        {API_CODE_MALFORMED_REQUEST, 400, "malformed_request"},
        {API_CODE_URI_TOO_LONG, 414, "uri_too_long"},
        {API_CODE_HEADERS_TOO_LARGE, 431, "headers_too_large"},
        {API_CODE_HTTP_VERSION, 505, "http_version_not_supported"},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        struct api_error e;
        api_fail(&e, t[i].c, "x");
        CHECK(api_error_http_status(&e) == t[i].http, "%s -> %d", t[i].code,
              api_error_http_status(&e));
        CHECK(strcmp(api_error_code(&e), t[i].code) == 0, "%s vs %s", api_error_code(&e),
              t[i].code);
        CHECK(api_error_title(&e)[0] != '\0', "title of %s", t[i].code);
    }
}

static void test_codes_distinct(void)
{
    const char *seen[API_CODE_COUNT + AP_STATUS_COUNT];
    int n = 0;
    for (int c = API_CODE_MALFORMED_JSON; c < API_CODE_COUNT; c++) {
        struct api_error e;
        api_fail(&e, (enum api_code)c, "x");
        seen[n++] = api_error_code(&e);
    }
    for (int st = AP_ENOMEM; st < AP_STATUS_COUNT; st++) {
        struct api_error e = core_err((enum ap_status)st);
        const char *c = api_error_code(&e);
        /* AP_EINVAL and AP_ENOMEM share the api codes of the same meaning on purpose. */
        if (strcmp(c, "bad_parameter") != 0 && strcmp(c, "out_of_memory") != 0)
            seen[n++] = c;
    }
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++)
            CHECK(strcmp(seen[i], seen[j]) != 0, "code %s used twice", seen[i]);
}

static void test_problem_json(void)
{
    struct api_error e = core_err(AP_EINDEX);
    struct api_buf b;
    api_buf_init(&b);
    api_error_problem_json(&e, "/v1/parameterize", &b);
    cJSON *j = cJSON_Parse(b.data);
    CHECK(j != NULL, "not JSON: %s", b.data);
    if (j) {
        const cJSON *type = cJSON_GetObjectItem(j, "type"),
                    *title = cJSON_GetObjectItem(j, "title"),
                    *status = cJSON_GetObjectItem(j, "status"),
                    *detail = cJSON_GetObjectItem(j, "detail"),
                    *code = cJSON_GetObjectItem(j, "code"),
                    *element = cJSON_GetObjectItem(j, "element"),
                    *inst = cJSON_GetObjectItem(j, "instance");
        CHECK(cJSON_IsString(type) &&
                  strcmp(type->valuestring, "https://anisoparam.dev/problems/index_out_of_range") ==
                      0,
              "type");
        CHECK(cJSON_IsString(title), "title");
        CHECK(cJSON_IsNumber(status) && status->valueint == 422, "status");
        CHECK(cJSON_IsString(detail) && strcmp(detail->valuestring, e.detail) == 0,
              "detail (escaped quotes survive)");
        CHECK(cJSON_IsString(code) && strcmp(code->valuestring, "index_out_of_range") == 0, "code");
        CHECK(cJSON_IsNumber(element) && element->valueint == 7, "element");
        CHECK(cJSON_IsString(inst) && strcmp(inst->valuestring, "/v1/parameterize") == 0,
              "instance");
    }
    cJSON_Delete(j);
    api_buf_free(&b);

    struct api_error q;
    api_fail(&q, API_CODE_QUEUE_FULL, "queue of %d is full\n\"retry\"", 64);
    api_buf_init(&b);
    api_error_problem_json(&q, NULL, &b);
    j = cJSON_Parse(b.data);
    CHECK(j != NULL, "not JSON: %s", b.data);
    if (j) {
        CHECK(!cJSON_GetObjectItem(j, "element"), "no element when -1");
        CHECK(!cJSON_GetObjectItem(j, "instance"), "no instance when NULL");
        CHECK(cJSON_GetObjectItem(j, "status")->valueint == 503, "503");
    }
    cJSON_Delete(j);
    api_buf_free(&b);
}

/* Whether the listing has code, with status http; counts how often. */
static int listed(const char *code, int http, bool *status_ok)
{
    struct api_code_info info;
    int times = 0;
    for (int i = 0; api_error_code_info(i, &info); i++) {
        if (strcmp(info.code, code) != 0)
            continue;
        times++;
        *status_ok = info.http == http && info.title && info.title[0];
    }
    return times;
}

static void check_listed(const struct api_error *e)
{
    bool status_ok = false;
    int times = listed(api_error_code(e), api_error_http_status(e), &status_ok);
    CHECK(times == 1 && status_ok, "%s (%d): listed %d times, status ok %d", api_error_code(e),
          api_error_http_status(e), times, status_ok);
}

static void test_code_listing(void)
{
    for (int c = API_CODE_MALFORMED_JSON; c < API_CODE_COUNT; c++) {
        struct api_error e;
        api_fail(&e, (enum api_code)c, "x");
        if (c == API_CODE_FILE_UNREADABLE || c == API_CODE_FILE_UNWRITABLE) {
            bool ok;
            CHECK(listed(api_error_code(&e), 500, &ok) == 0, "CLI-only %s is listed",
                  api_error_code(&e));
        } else {
            check_listed(&e);
        }
    }
    for (int st = AP_ENOMEM; st < AP_STATUS_COUNT; st++) {
        struct api_error e = core_err((enum ap_status)st);
        check_listed(&e);
    }
    struct api_code_info info;
    int n = 0;
    while (api_error_code_info(n, &info))
        n++;
    CHECK(n > 20 && !api_error_code_info(n + 1, &info) && !api_error_code_info(-1, &info),
          "%d codes, and nothing past the end", n);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"core statuses: validation 422 with the core's code, others as documented",
         test_core_statuses},
        {"api codes: HTTP status and stable code of each", test_api_codes},
        {"every code string is distinct", test_codes_distinct},
        {"problem+json parses back with every field", test_problem_json},
        {"the code listing: every code sent over HTTP once, with its status", test_code_listing},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

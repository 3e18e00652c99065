/*
 * openapi.c -- see openapi.h. The template is embedded with the assembler's
 * .incbin, so the document kept in the repository is what the binary
 * holds, with no generated file and no read at run time. The path is
 * relative to the directory the compiler runs in (the repository root, as
 * make does). A NUL follows the bytes so the template is a C string. The
 * two symbols are hidden: nothing outside the binary sees them.
 *
 * What the code owns is generated here from its table, so the document
 * cannot drift from it: the parameters (api/param_table.h), the request
 * Content-Types (api/body_type.c), the answers' media types
 * (api/output.c), the problem codes with their HTTP statuses
 * (api/error.c), the schemes (core's ap_scheme_names), the viewer's files
 * (server/static_files.h) and the version.
 */
#include "server/openapi.h"

#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>

#include "api/body_type.h"
#include "api/buf.h"
#include "api/error.h"
#include "api/output.h"
#include "api/params.h"
#include "core/ap.h"
#include "core/field.h"
#include "server/static_files.h"

__asm__(".pushsection .rodata\n"
        ".balign 16\n"
        ".globl srv_openapi_start_\n"
        ".hidden srv_openapi_start_\n"
        ".globl srv_openapi_end_\n"
        ".hidden srv_openapi_end_\n"
        "srv_openapi_start_:\n"
        ".incbin \"server/openapi.json\"\n"
        "srv_openapi_end_:\n"
        ".byte 0\n"
        ".popsection\n");

extern const char srv_openapi_start_[], srv_openapi_end_[];

#define MARK "$generated:"

const char *srv_openapi_template(size_t *len)
{
    *len = (size_t)(srv_openapi_end_ - srv_openapi_start_);
    return srv_openapi_start_;
}

/* The schema (in the template's components) of each kind of request body. */
static const char *const body_schemas[] = {
    [API_BODY_JSON] = "#/components/schemas/Request",
    [API_BODY_OBJ] = "#/components/schemas/ObjText",
    [API_BODY_MESH] = "#/components/schemas/MeshText",
    [API_BODY_SNIFF] = "#/components/schemas/MeshText",
    [API_BODY_MULTIPART] = "#/components/schemas/Form",
};

/* requestBody.content: one media type object per accepted Content-Type. */
static void request_content(struct api_buf *b)
{
    api_buf_puts(b, "{");
    for (int i = 0; i < api_body_type_count; i++) {
        api_buf_puts(b, i ? "," : "");
        api_buf_json_string(b, api_body_types[i].media_type);
        api_buf_puts(b, ":{\"schema\":{\"$ref\":");
        api_buf_json_string(b, body_schemas[api_body_types[i].kind]);
        api_buf_puts(b, "}}");
    }
    api_buf_puts(b, "}");
}

/* POST's parameters: the query's, then the content-coding headers. */
static void post_parameters(struct api_buf *b)
{
    api_params_query_parameters(b);
    if (b->failed || b->len < 2 || b->data[b->len - 1] != ']')
        return;
    b->data[--b->len] = '\0';
    api_buf_puts(b,
                 ",{\"name\":\"Content-Encoding\",\"in\":\"header\",\"description\":"
                 "\"The body's coding: gzip (or x-gzip), deflate (zlib) or identity; one coding. "
                 "Another is 415; a body that does not decode 400 malformed_encoding; a decoded "
                 "size over max_body 413.\",\"schema\":{\"type\":\"string\"}},"
                 "{\"name\":\"Accept-Encoding\",\"in\":\"header\",\"description\":"
                 "\"gzip (or *) with q > 0: the answer may come gzip-compressed.\","
                 "\"schema\":{\"type\":\"string\"}}]");
}

/* Whether a media type is text (else its answers are bytes: format binary). */
static bool textual(const char *mt)
{
    size_t n = strlen(mt);
    return !strncmp(mt, "text/", 5) || !strcmp(mt, "model/obj") ||
           (n > 4 && (!strcmp(mt + n - 4, "+xml") || !strcmp(mt + n - 5, "+json")));
}

/* The 200 answer's content: each media type of the output table once. The
 * document is the Result schema; the other formats are strings (text, or
 * bytes: format binary), described by the output= values that choose them. */
static void result_content(struct api_buf *b)
{
    api_buf_puts(b, "{");
    for (int f = 0; f < api_output_format_count; f++) {
        const char *mt = api_output_formats[f].media_type;
        bool first = true;
        for (int g = 0; g < f && first; g++)
            first = strcmp(api_output_formats[g].media_type, mt) != 0;
        if (!first)
            continue;
        api_buf_puts(b, f ? "," : "");
        api_buf_json_string(b, mt);
        if (f == API_FORMAT_DOCUMENT) {
            api_buf_puts(b, ":{\"schema\":{\"$ref\":\"#/components/schemas/Result\"}}");
            continue;
        }
        api_buf_puts(b, textual(mt) ? ":{\"schema\":{\"type\":\"string\",\"description\":\"With"
                                    : ":{\"schema\":{\"type\":\"string\",\"format\":\"binary\","
                                      "\"description\":\"With");
        for (int g = f, k = 0; g < api_output_format_count; g++)
            if (!strcmp(api_output_formats[g].media_type, mt))
                api_buf_printf(b, "%s output=%s", k++ ? " or" : "", api_output_formats[g].what);
        api_buf_puts(b, " (or, without output=, an Accept header naming this type).\"}}");
    }
    api_buf_puts(b, "}");
}

static void string_list(struct api_buf *b, const char *const *names)
{
    api_buf_puts(b, "[");
    for (int i = 0; names[i]; i++) {
        api_buf_puts(b, i ? "," : "");
        api_buf_json_string(b, names[i]);
    }
    api_buf_puts(b, "]");
}

/* The names of enum ap_field_source, in order (the core names them up to
 * the first value it calls "unknown"). */
static void field_sources(struct api_buf *b)
{
    api_buf_puts(b, "[");
    for (int s = 0; s < 16 && strcmp(ap_field_source_name((enum ap_field_source)s), "unknown");
         s++) {
        api_buf_puts(b, s ? "," : "");
        api_buf_json_string(b, ap_field_source_name((enum ap_field_source)s));
    }
    api_buf_puts(b, "]");
}

/* The codes sent with status http (0: every code), as a JSON array. */
static int code_enum(struct api_buf *b, int http)
{
    struct api_code_info c;
    int n = 0;
    api_buf_puts(b, "[");
    for (int i = 0; api_error_code_info(i, &c); i++) {
        if (http && c.http != http)
            continue;
        api_buf_puts(b, n++ ? "," : "");
        api_buf_json_string(b, c.code);
    }
    api_buf_puts(b, "]");
    return n;
}

/* Problem.code: every code, described with its status and title. */
static void problem_code(struct api_buf *b)
{
    struct api_code_info c;
    struct api_buf text;
    api_buf_init(&text);
    api_buf_puts(&text, "The stable machine-readable code of the failure (the last segment of "
                        "`type`). Each code is sent with one HTTP status:\n");
    for (int i = 0; api_error_code_info(i, &c); i++)
        api_buf_printf(&text, "\n- `%s` (%d): %s", c.code, c.http, c.title);
    api_buf_puts(b, "{\"type\":\"string\",\"enum\":");
    code_enum(b, 0);
    api_buf_puts(b, ",\"description\":");
    api_buf_json_string(b, text.data ? text.data : "");
    api_buf_puts(b, "}");
    b->failed |= text.failed;
    api_buf_free(&text);
}

/* ProblemNNN: a Problem whose status is NNN and whose code is one of those
 * sent with NNN; false when no code has that status (a bad marker). */
static bool problem_for_status(struct api_buf *b, const char *arg)
{
    char *end;
    long http = strtol(arg, &end, 10);
    if (*end || http < 100 || http > 599)
        return false;
    api_buf_printf(b,
                   "{\"description\":\"A problem document with status %ld and one of the codes "
                   "sent with it.\",\"type\":\"object\",\"allOf\":[{\"$ref\":\"#/components/"
                   "schemas/Problem\"}],\"properties\":{\"status\":{\"const\":%ld},\"code\":{"
                   "\"enum\":",
                   http, http);
    int n = code_enum(b, (int)http);
    api_buf_puts(b, "}}}");
    return n > 0;
}

/* The files under /static/ (the viewer's page "/" is a path of its own). */
static const struct {
    const char *path, *ctype;
} assets[] = {
#define SRV_ASSET_ROW_(sym, path, file, ctype, cache) {path, ctype},
    SRV_STATIC_ASSETS(SRV_ASSET_ROW_)
#undef SRV_ASSET_ROW_
};
#define N_ASSETS   (sizeof assets / sizeof assets[0])
#define STATIC_DIR "/static/"

/* The asset path parameter's enum: the paths below /static/. */
static void static_assets(struct api_buf *b)
{
    api_buf_puts(b, "[");
    for (size_t i = 0, n = 0; i < N_ASSETS; i++) {
        if (strncmp(assets[i].path, STATIC_DIR, strlen(STATIC_DIR)) != 0)
            continue;
        api_buf_puts(b, n++ ? "," : "");
        api_buf_json_string(b, assets[i].path + strlen(STATIC_DIR));
    }
    api_buf_puts(b, "]");
}

/* The 200 answer's content under /static/: each media type once, without
 * its parameters (charset). */
static void static_content(struct api_buf *b)
{
    api_buf_puts(b, "{");
    for (size_t i = 0, n = 0; i < N_ASSETS; i++) {
        size_t len = strcspn(assets[i].ctype, ";");
        bool first = strncmp(assets[i].path, STATIC_DIR, strlen(STATIC_DIR)) == 0;
        for (size_t j = 0; j < i && first; j++)
            first = !(strncmp(assets[j].path, STATIC_DIR, strlen(STATIC_DIR)) == 0 &&
                      strcspn(assets[j].ctype, ";") == len &&
                      !strncmp(assets[j].ctype, assets[i].ctype, len));
        if (!first)
            continue;
        api_buf_printf(b, "%s\"%.*s\":{\"schema\":{\"type\":\"string\"}}", n++ ? "," : "", (int)len,
                       assets[i].ctype);
    }
    api_buf_puts(b, "}");
}

/* The JSON the marker `name` stands for, or NULL for an unknown or bad
 * name (or no memory). */
static cJSON *generate(const char *name)
{
    struct api_buf b;
    bool ok = true;
    api_buf_init(&b);
    if (!strcmp(name, "query-parameters"))
        api_params_query_parameters(&b);
    else if (!strcmp(name, "post-parameters"))
        post_parameters(&b);
    else if (!strcmp(name, "json-properties"))
        api_params_object_properties(API_IN_JSON, "#/components/schemas/Request/properties/", &b);
    else if (!strcmp(name, "form-properties"))
        api_params_object_properties(API_IN_FORM, "#/components/schemas/Form/properties/", &b);
    else if (!strcmp(name, "json-one-name-each"))
        api_params_one_name_each(&b);
    else if (!strcmp(name, "request-content"))
        request_content(&b);
    else if (!strcmp(name, "result-content"))
        result_content(&b);
    else if (!strcmp(name, "static-assets"))
        static_assets(&b);
    else if (!strcmp(name, "static-content"))
        static_content(&b);
    else if (!strcmp(name, "schemes"))
        string_list(&b, ap_scheme_names);
    else if (!strcmp(name, "field-sources"))
        field_sources(&b);
    else if (!strcmp(name, "problem-code"))
        problem_code(&b);
    else if (!strncmp(name, "problem:", strlen("problem:")))
        ok = problem_for_status(&b, name + strlen("problem:"));
    else if (!strcmp(name, "version"))
        api_buf_json_string(&b, AP_VERSION);
    cJSON *j = ok && b.data && !b.failed ? cJSON_Parse(b.data) : NULL;
    api_buf_free(&b);
    return j;
}

/* Replaces every marker below node; false on no memory or a bad marker. */
static bool splice(cJSON *node)
{
    for (cJSON *c = node->child; c; c = c->next) {
        if (cJSON_IsString(c) && !strncmp(c->valuestring, MARK, strlen(MARK))) {
            cJSON *g = generate(c->valuestring + strlen(MARK));
            bool ok = g && (c->string ? cJSON_ReplaceItemInObjectCaseSensitive(node, c->string, g)
                                      : cJSON_ReplaceItemViaPointer(node, c, g));
            if (!ok) {
                cJSON_Delete(g);
                return false;
            }
            c = g;
        } else if ((cJSON_IsObject(c) || cJSON_IsArray(c)) && !splice(c)) {
            return false;
        }
    }
    return true;
}

char *srv_openapi_build(size_t *len)
{
    size_t n;
    const char *t = srv_openapi_template(&n);
    cJSON *doc = cJSON_ParseWithLength(t, n);
    char *out = doc && splice(doc) ? cJSON_Print(doc) : NULL;
    cJSON_Delete(doc);
    *len = out ? strlen(out) : 0;
    return out;
}

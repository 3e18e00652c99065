/*
 * openapi.c -- see openapi.h. The template is embedded with the assembler's
 * .incbin, so the document kept in the repository is what the binary
 * holds, with no generated file and no read at run time. The path is
 * relative to the directory the compiler runs in (the repository root, as
 * make does). A NUL follows the bytes so the template is a C string. The
 * two symbols are hidden: nothing outside the binary sees them.
 */
#include "server/openapi.h"

#include <cjson/cJSON.h>
#include <string.h>

#include "api/buf.h"
#include "api/params.h"
#include "core/ap.h"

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

/* The JSON the marker `name` stands for, or NULL for an unknown name. */
static cJSON *generate(const char *name)
{
    struct api_buf b;
    api_buf_init(&b);
    if (!strcmp(name, "query-parameters"))
        api_params_query_parameters(&b);
    else if (!strcmp(name, "json-properties"))
        api_params_object_properties(API_IN_JSON, &b);
    else if (!strcmp(name, "form-properties"))
        api_params_object_properties(API_IN_FORM, &b);
    else if (!strcmp(name, "version"))
        api_buf_json_string(&b, AP_VERSION);
    cJSON *j = b.data && !b.failed ? cJSON_Parse(b.data) : NULL;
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

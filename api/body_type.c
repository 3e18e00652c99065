/*
 * body_type.c -- see body_type.h. The OBJ aliases are the types clients
 * and file-type databases send for .obj (text/x-obj; application/x-tgif is
 * what /etc/mime.types says); text/plain and octet-stream are what curl and
 * browsers send for a file of unknown type, so those are recognised by
 * content.
 */
#include "api/body_type.h"

#include <ctype.h>
#include <stdio.h>
#include <string.h>

const struct api_body_type api_body_types[] = {
    {"application/json", API_BODY_JSON}, {"model/obj", API_BODY_OBJ},
    {"text/x-obj", API_BODY_OBJ},        {"application/x-tgif", API_BODY_OBJ},
    {"text/plain", API_BODY_MESH},       {"application/octet-stream", API_BODY_MESH},
    {"model/off", API_BODY_MESH},        {"text/x-off", API_BODY_MESH},
    {"model/x-ply", API_BODY_MESH},      {"model/ply", API_BODY_MESH},
    {"application/ply", API_BODY_MESH},  {"multipart/form-data", API_BODY_MULTIPART},
};
const int api_body_type_count = (int)(sizeof api_body_types / sizeof api_body_types[0]);

void api_media_type(const char *v, char *out, size_t n)
{
    size_t k = 0;
    while (*v == ' ' || *v == '\t')
        v++;
    for (; *v && *v != ';' && *v != ',' && k + 1 < n; v++)
        if (*v != ' ' && *v != '\t')
            out[k++] = (char)tolower((unsigned char)*v);
    out[k] = '\0';
}

bool api_body_kind_of(const char *content_type, enum api_body_kind *kind, struct api_error *err)
{
    char mt[96] = "";
    if (content_type)
        api_media_type(content_type, mt, sizeof mt);
    if (!mt[0]) {
        *kind = API_BODY_SNIFF;
        return true;
    }
    for (int i = 0; i < api_body_type_count; i++) {
        if (!strcmp(mt, api_body_types[i].media_type)) {
            *kind = api_body_types[i].kind;
            return true;
        }
    }
    char list[512] = "";
    for (int i = 0, n = 0; i < api_body_type_count && n < (int)sizeof list; i++)
        n += snprintf(list + n, sizeof list - (size_t)n, "%s%s", i ? ", " : "",
                      api_body_types[i].media_type);
    return api_fail(err, API_CODE_UNSUPPORTED_MEDIA,
                    "Content-Type '%s' is not one of %s (for curl --data-binary, add -H "
                    "'Content-Type: model/obj')",
                    mt, list);
}

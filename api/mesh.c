/*
 * mesh.c -- the owned mesh, format sniffing and the reader dispatch.
 */
#include "api/mesh_io.h"
#include "api/text_scan.h"

#include <stdlib.h>
#include <string.h>

void api_mesh_free(struct api_mesh *m)
{
    if (!m)
        return;
    free(m->xyz);
    free(m->tri);
    m->xyz = NULL;
    m->tri = NULL;
    m->nv = m->nf = 0;
}

struct ap_mesh api_mesh_view(const struct api_mesh *m)
{
    struct ap_mesh v = {m->nv, m->nf, m->xyz, m->tri};
    return v;
}

enum api_mesh_format api_mesh_sniff(const char *text, size_t len)
{
    if (len >= 4 && memcmp(text, "ply", 3) == 0 && (text[3] == '\n' || text[3] == '\r'))
        return API_FORMAT_PLY; /* the magic line must come first: binary data follows */
    size_t i = (size_t)(api_skip_bom(text, text + len) - text);
    for (;;) {
        while (i < len && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r' || text[i] == '\n'))
            i++;
        if (i < len && text[i] == '#') { /* OBJ and OFF comments */
            while (i < len && text[i] != '\n')
                i++;
            continue;
        }
        break;
    }
    if (i >= len)
        return API_FORMAT_OBJ; /* empty: the OBJ reader says what is missing */
    if (text[i] == '{')
        return API_FORMAT_JSON;
    /* OFF headers: OFF, COFF, NOFF, CNOFF, STOFF, ... (letters then "OFF"). */
    size_t j = i;
    while (j < len && j - i < 6 &&
           (text[j] == 'S' || text[j] == 'T' || text[j] == 'C' || text[j] == 'N'))
        j++;
    if (j + 3 <= len && memcmp(text + j, "OFF", 3) == 0 &&
        (j + 3 == len || text[j + 3] == ' ' || text[j + 3] == '\t' || text[j + 3] == '\r' ||
         text[j + 3] == '\n'))
        return API_FORMAT_OFF;
    return API_FORMAT_OBJ;
}

bool api_mesh_read_any(const char *text, size_t len, struct api_mesh *out, struct api_error *err)
{
    switch (api_mesh_sniff(text, len)) {
    case API_FORMAT_JSON:
        return api_mesh_read_json(text, len, out, err);
    case API_FORMAT_OFF:
        return api_mesh_read_off(text, len, out, err);
    case API_FORMAT_PLY:
        return api_mesh_read_ply(text, len, out, err);
    default:
        return api_mesh_read_obj(text, len, out, err);
    }
}

/*
 * json_get.c -- prints fields of a JSON document for the bench scripts (jq is
 * not on every machine, python3 is not in CI).
 *
 *   json_get FILE PATH...
 *
 * PATH is dot-separated object keys, e.g. timing_ms.solve or beta_max.median.
 * One line per PATH: the number (%.9g), the string, true/false, or NA when
 * the path is missing or is an object/array/null. Exit 1 if FILE does not
 * parse.
 */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char *slurp(const char *path, size_t *len)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        size_t got = fread(buf + n, 1, cap - n - 1, fp);
        n += got;
        if (n + 1 < cap)
            break;
        cap *= 2;
        char *nb = realloc(buf, cap);
        if (!nb) {
            free(buf);
            buf = NULL;
        } else {
            buf = nb;
        }
    }
    fclose(fp);
    if (buf) {
        buf[n] = '\0';
        *len = n;
    }
    return buf;
}

static const cJSON *walk(const cJSON *node, const char *path)
{
    char key[256];
    while (node && *path) {
        const char *dot = strchr(path, '.');
        size_t n = dot ? (size_t)(dot - path) : strlen(path);
        if (n >= sizeof key)
            return NULL;
        memcpy(key, path, n);
        key[n] = '\0';
        node = cJSON_GetObjectItemCaseSensitive(node, key);
        path += n + (dot ? 1 : 0);
    }
    return node;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: json_get FILE PATH...\n");
        return 2;
    }
    size_t len = 0;
    char *text = slurp(argv[1], &len);
    if (!text) {
        fprintf(stderr, "json_get: cannot read %s\n", argv[1]);
        return 1;
    }
    cJSON *doc = cJSON_ParseWithLength(text, len);
    free(text);
    if (!doc) {
        fprintf(stderr, "json_get: %s does not parse as JSON\n", argv[1]);
        return 1;
    }
    for (int i = 2; i < argc; i++) {
        const cJSON *v = walk(doc, argv[i]);
        if (cJSON_IsNumber(v))
            printf("%.9g\n", v->valuedouble);
        else if (cJSON_IsString(v))
            printf("%s\n", v->valuestring);
        else if (cJSON_IsBool(v))
            printf("%s\n", cJSON_IsTrue(v) ? "true" : "false");
        else
            printf("NA\n");
    }
    cJSON_Delete(doc);
    return 0;
}

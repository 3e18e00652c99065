/*
 * http_docs.c -- see http_docs.h.
 */
#include "tests/support/http_docs.h"

#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "tests/support/testlib.h"

bool http_example_setup(struct http_daemon *d, char **obj, size_t *obj_len)
{
    static bool done, ok;
    if (done)
        return ok;
    done = true;
    *obj = http_read_file("examples/patch.obj", obj_len);
    ok = *obj && http_daemon_start(d, NULL);
    return ok;
}

char *http_doc_without_timing(const char *json)
{
    cJSON *j = json ? cJSON_Parse(json) : NULL;
    if (!j)
        return NULL;
    cJSON_DeleteItemFromObjectCaseSensitive(j, "timing_ms");
    char *s = cJSON_PrintUnformatted(j);
    cJSON_Delete(j);
    return s;
}

char *http_cli_document(const char *args, const char *mesh)
{
    char cmd[1024], path[64];
    snprintf(path, sizeof path, "/tmp/anisoparam-doc-%d.json", (int)getpid());
    snprintf(cmd, sizeof cmd, "%s/anisoparam %s --out-json %s %s", test_build_dir(), args, path,
             mesh);
    int st = system(cmd);
    char *text = st == 0 ? http_read_file(path, NULL) : NULL;
    remove(path);
    char *doc = http_doc_without_timing(text);
    free(text);
    return doc;
}

/*
 * json.c -- see json.h.
 */
#include "api/json.h"

#include <cjson/cJSON.h>
#include <pthread.h>
#include <stdlib.h>

static _Thread_local bool allocation_failed;
static pthread_once_t hooks_once = PTHREAD_ONCE_INIT;

static void *noting_malloc(size_t n)
{
    void *p = malloc(n);
    if (!p)
        allocation_failed = true;
    return p;
}

static void install_hooks(void)
{
    cJSON_Hooks hooks = {noting_malloc, free};
    cJSON_InitHooks(&hooks);
}

struct cJSON *api_json_parse(const char *text, size_t len, enum api_code bad_json_code,
                             const char *what, struct api_error *err)
{
    const char *at = NULL; /* not cJSON_GetErrorPtr(): that is a global */
    pthread_once(&hooks_once, install_hooks);
    allocation_failed = false;
    cJSON *root = cJSON_ParseWithLengthOpts(text, len, &at, 0);
    if (root)
        return root;
    if (allocation_failed)
        api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory parsing %s", what);
    else
        api_fail(err, bad_json_code, "%s is not valid JSON (near byte %ld)", what,
                 at && at >= text && at <= text + len ? (long)(at - text) : -1L);
    return NULL;
}

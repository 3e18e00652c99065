/*
 * json.c -- see json.h.
 */
#include "api/json.h"

#include <cjson/cJSON.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "api/json_cut.h"

#define FEW_MEMBERS 16 /* compared pairwise; more are sorted */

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

static int by_name(const void *a, const void *b)
{
    return strcmp((*(const cJSON *const *)a)->string, (*(const cJSON *const *)b)->string);
}

/* A member name that appears twice in the object obj, or NULL. */
static const char *duplicate_in(const cJSON *obj, bool *nomem)
{
    size_t n = 0, k = 0;
    for (const cJSON *c = obj->child; c; c = c->next)
        n++;
    if (n <= FEW_MEMBERS) {
        for (const cJSON *a = obj->child; a; a = a->next)
            for (const cJSON *b = a->next; b; b = b->next)
                if (!strcmp(a->string, b->string))
                    return a->string;
        return NULL;
    }
    const cJSON **sorted = malloc(n * sizeof *sorted);
    const char *dup = NULL;
    if (!sorted) {
        *nomem = true;
        return NULL;
    }
    for (const cJSON *c = obj->child; c; c = c->next)
        sorted[k++] = c;
    qsort(sorted, n, sizeof *sorted, by_name);
    for (k = 1; k < n && !dup; k++)
        if (!strcmp(sorted[k - 1]->string, sorted[k]->string))
            dup = sorted[k]->string;
    free(sorted);
    return dup;
}

/* A member name that appears twice in some object of j, or NULL. */
static const char *find_duplicate(const cJSON *j, bool *nomem)
{
    const char *dup = cJSON_IsObject(j) ? duplicate_in(j, nomem) : NULL;
    for (const cJSON *c = j->child; c && !dup && !*nomem; c = c->next)
        if (c->child)
            dup = find_duplicate(c, nomem);
    return dup;
}

/* The checks cJSON leaves out: nothing but blanks after the value, no
 * member twice in an object (RFC 8259 leaves duplicates to the reader:
 * refuse rather than guess). */
static bool strict(const cJSON *root, const char *end_of_value, const char *text, size_t len,
                   const struct api_json_cut *cut, enum api_code code, const char *what,
                   struct api_error *err)
{
    const char *p = end_of_value;
    while (p < text + len && (unsigned char)*p <= 32 && *p != '\0')
        p++;
    if (p < text + len) {
        size_t off = (size_t)(p - text);
        return api_fail(err, code, "%s has content after its JSON value (at byte %zu)", what,
                        cut ? api_json_cut_offset(cut, off) : off);
    }
    bool nomem = false;
    const char *dup = find_duplicate(root, &nomem);
    if (nomem)
        return api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory checking %s", what);
    if (dup)
        return api_fail(err, code, "%s: member \"%s\" appears twice in an object", what, dup);
    return true;
}

struct cJSON *api_json_parse(const char *text, size_t len, const struct api_json_cut *cut,
                             enum api_code bad_json_code, const char *what, struct api_error *err)
{
    const char *at = NULL; /* not cJSON_GetErrorPtr(): that is a global */
    pthread_once(&hooks_once, install_hooks);
    allocation_failed = false;
    cJSON *root = cJSON_ParseWithLengthOpts(text, len, &at, 0);
    if (root) {
        if (strict(root, at, text, len, cut, bad_json_code, what, err))
            return root;
        cJSON_Delete(root);
        return NULL;
    }
    if (allocation_failed) {
        api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory parsing %s", what);
    } else {
        long off = at && at >= text && at <= text + len ? (long)(at - text) : -1L;
        if (off >= 0 && cut)
            off = (long)api_json_cut_offset(cut, (size_t)off);
        api_fail(err, bad_json_code, "%s is not valid JSON (near byte %ld)", what, off);
    }
    return NULL;
}

/*
 * part.c -- see part.h.
 */
#include "api/part.h"

#include <stdlib.h>
#include <string.h>

void api_parts_free(struct api_part *list)
{
    while (list) {
        struct api_part *next = list->next;
        free(list->name);
        free(list->data);
        free(list);
        list = next;
    }
}

bool api_parts_add(struct api_part **list, const char *name, const char *value, size_t len)
{
    struct api_part *p = calloc(1, sizeof *p);
    if (!p)
        return false;
    p->name = strdup(name);
    p->data = malloc(len + 1);
    if (!p->name || !p->data) {
        api_parts_free(p);
        return false;
    }
    memcpy(p->data, value, len);
    p->data[len] = '\0';
    p->len = len;
    p->cap = len + 1;
    while (*list)
        list = &(*list)->next;
    *list = p;
    return true;
}

/*
 * part.h -- a named byte string: a query parameter, a multipart part or a
 * CLI option, as the request parsers receive them.
 */
#ifndef API_PART_H
#define API_PART_H

#include <stdbool.h>
#include <stddef.h>

struct api_part {
    struct api_part *next;
    char *name;
    char *data; /* malloc'd, NUL-terminated (NULL once moved out) */
    size_t len, cap;
};

void api_parts_free(struct api_part *list); /* the whole list; NULL-safe */
/* Appends a copy of (name, value[0, len)) after *tail's last part; false
 * when out of memory (nothing appended). */
bool api_parts_add(struct api_part **list, const char *name, const char *value, size_t len);

#endif

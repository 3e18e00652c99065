/*
 * text_scan.h -- number scanning shared by the text readers (OBJ, OFF,
 * directions). Internal to api/.
 */
#ifndef API_TEXT_SCAN_H
#define API_TEXT_SCAN_H

#include <stdbool.h>
#include <stddef.h>

/* Parses a decimal floating-point number (sign, digits, '.', exponent; also
 * "nan"/"inf" forms, which strtod reads) starting at *p, not reading at or past
 * end. The result is exactly strtod's. On success advances *p past it. */
bool api_scan_double(const char **p, const char *end, double *out);

/* Parses an optionally signed decimal integer into *out (range of long long);
 * on success advances *p. */
bool api_scan_llong(const char **p, const char *end, long long *out);

static inline bool api_is_blank(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/* p past a UTF-8 byte order mark at p, if there is one. */
static inline const char *api_skip_bom(const char *p, const char *end)
{
    return end - p >= 3 && (unsigned char)p[0] == 0xEF && (unsigned char)p[1] == 0xBB &&
                   (unsigned char)p[2] == 0xBF
               ? p + 3
               : p;
}

/* A growable array of T; returns false when out of memory or over max. */
bool api_grow(void **arr, size_t *cap, size_t need, size_t elem);

#endif

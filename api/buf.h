/*
 * buf.h -- a growable byte buffer the codecs write into.
 */
#ifndef API_BUF_H
#define API_BUF_H

#include <stdbool.h>
#include <stddef.h>

struct api_buf {
    char *data; /* always NUL-terminated when non-NULL */
    size_t len, cap;
    bool failed; /* an allocation failed; contents are partial */
};

void api_buf_init(struct api_buf *b);
void api_buf_free(struct api_buf *b);
/* Makes room for n more bytes at once (a hint for big outputs); false if the
 * allocation failed (b->failed is then set). */
bool api_buf_reserve(struct api_buf *b, size_t n);
void api_buf_append(struct api_buf *b, const char *s, size_t n);
/* Appends n bytes for the caller to fill and returns where they start (NUL
 * after them), or NULL if the allocation failed (b->failed is then set).
 * For binary writers. */
char *api_buf_extend(struct api_buf *b, size_t n);
void api_buf_puts(struct api_buf *b, const char *s);
void api_buf_printf(struct api_buf *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Appends s (NULL as "") as a JSON string literal, quotes included;
 * control characters, '"' and '\\' escaped; other bytes copied as they are. */
void api_buf_json_string(struct api_buf *b, const char *s);
/* Appends v in decimal. */
void api_buf_int(struct api_buf *b, long long v);
/* Appends x in the shortest form that reads back as the same double
 * ("%.17g" trimmed); NaN and infinities as JSON null. */
void api_buf_number(struct api_buf *b, double x);

#endif

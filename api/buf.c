/*
 * buf.c -- the growable output buffer the codecs write into (numbers:
 * number.c).
 */
#include "api/buf.h"

#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void api_buf_init(struct api_buf *b)
{
    b->data = NULL;
    b->len = b->cap = 0;
    b->failed = false;
}

void api_buf_free(struct api_buf *b)
{
    free(b->data);
    api_buf_init(b);
}

/* Makes room for n more bytes plus the NUL; false (and b->failed) if not. */
static bool reserve(struct api_buf *b, size_t n)
{
    if (b->failed)
        return false;
    if (n > SIZE_MAX / 2 - b->len) { /* len + n + 1 would overflow or cannot double */
        b->failed = true;
        return false;
    }
    if (b->len + n + 1 <= b->cap)
        return true;
    size_t cap = b->cap ? b->cap : 256;
    while (cap < b->len + n + 1) {
        if (cap > SIZE_MAX / 2) {
            b->failed = true;
            return false;
        }
        cap *= 2;
    }
    char *p = realloc(b->data, cap);
    if (!p) {
        b->failed = true;
        return false;
    }
    b->data = p;
    b->cap = cap;
    return true;
}

bool api_buf_reserve(struct api_buf *b, size_t n)
{
    return reserve(b, n);
}

void api_buf_append(struct api_buf *b, const char *s, size_t n)
{
    if (!reserve(b, n))
        return;
    memcpy(b->data + b->len, s, n);
    b->len += n;
    b->data[b->len] = '\0';
}

char *api_buf_extend(struct api_buf *b, size_t n)
{
    if (!reserve(b, n))
        return NULL;
    char *p = b->data + b->len;
    b->len += n;
    b->data[b->len] = '\0';
    return p;
}

void api_buf_puts(struct api_buf *b, const char *s)
{
    api_buf_append(b, s, strlen(s));
}

void api_buf_printf(struct api_buf *b, const char *fmt, ...)
{
    va_list ap;
    char small[256];
    va_start(ap, fmt);
    int n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n < 0) {
        b->failed = true;
        return;
    }
    if ((size_t)n < sizeof small) {
        api_buf_append(b, small, (size_t)n);
        return;
    }
    if (!reserve(b, (size_t)n))
        return;
    va_start(ap, fmt);
    vsnprintf(b->data + b->len, (size_t)n + 1, fmt, ap);
    va_end(ap);
    b->len += (size_t)n;
}

void api_buf_int(struct api_buf *b, long long v)
{
    char tmp[24];
    int n = 0;
    unsigned long long u = v < 0 ? 0ull - (unsigned long long)v : (unsigned long long)v;
    do {
        tmp[sizeof tmp - 1 - n++] = (char)('0' + u % 10);
        u /= 10;
    } while (u);
    if (v < 0)
        tmp[sizeof tmp - 1 - n++] = '-';
    api_buf_append(b, tmp + sizeof tmp - n, (size_t)n);
}

void api_buf_json_string(struct api_buf *out, const char *s)
{
    static const char hex[] = "0123456789abcdef";
    const unsigned char *p = (const unsigned char *)(s ? s : "");
    api_buf_append(out, "\"", 1);
    const unsigned char *run = p;
    for (; *p; p++) {
        if (*p >= 0x20 && *p != '"' && *p != '\\')
            continue;
        api_buf_append(out, (const char *)run, (size_t)(p - run));
        char esc[6] = {'\\', 'u', '0', '0', hex[*p >> 4], hex[*p & 15]};
        switch (*p) {
        case '"':
            api_buf_append(out, "\\\"", 2);
            break;
        case '\\':
            api_buf_append(out, "\\\\", 2);
            break;
        case '\n':
            api_buf_append(out, "\\n", 2);
            break;
        case '\r':
            api_buf_append(out, "\\r", 2);
            break;
        case '\t':
            api_buf_append(out, "\\t", 2);
            break;
        default:
            api_buf_append(out, esc, 6);
            break;
        }
        run = p + 1;
    }
    api_buf_append(out, (const char *)run, (size_t)(p - run));
    api_buf_append(out, "\"", 1);
}

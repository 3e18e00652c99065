/*
 * text_scan.c -- fast number scanning for the text readers.
 *
 * api_scan_double takes a fast path for the usual OBJ forms ("-0.125",
 * "1.5e-3"): when the decimal significand m has at most 19 digits, m < 2^53
 * and the decimal exponent e has |e| <= 22, m and 10^|e| are both exact
 * doubles, so one IEEE multiplication or division gives the correctly
 * rounded result (Clinger 1990), i.e. exactly what strtod returns. Every
 * other form (long significands, big exponents, nan, inf, hex) is copied
 * to a small buffer and handed to strtod.
 */
#include "api/text_scan.h"

#include <limits.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static const double pow10_d[23] = {
    1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
};

static bool is_digit(char c)
{
    return c >= '0' && c <= '9';
}

/* The strtod fallback: copies the token (up to whitespace, '/', ',' or a
 * bracket) into a NUL-terminated buffer. */
static bool slow_double(const char **pp, const char *end, double *out)
{
    char tmp[128];
    const char *p = *pp;
    size_t n = 0;
    while (p + n < end && n < sizeof tmp - 1) {
        char c = p[n];
        if (api_is_blank(c) || c == '\n' || c == '/' || c == ',' || c == ']' || c == '#')
            break;
        tmp[n] = c;
        n++;
    }
    tmp[n] = '\0';
    if (n == 0)
        return false;
    char *stop;
    double x = strtod(tmp, &stop);
    if (stop == tmp)
        return false;
    *pp = p + (stop - tmp);
    *out = x;
    return true;
}

bool api_scan_double(const char **pp, const char *end, double *out)
{
    const char *p = *pp;
    bool neg = false;
    if (p < end && (*p == '-' || *p == '+')) {
        neg = *p == '-';
        p++;
    }
    uint64_t m = 0;
    int nd = 0, e = 0;
    bool any = false;
    while (p < end && *p == '0') { /* leading zeros do not count as digits */
        p++;
        any = true;
    }
    while (p < end && is_digit(*p)) {
        if (nd < 19)
            m = m * 10 + (uint64_t)(*p - '0');
        else
            e++;
        nd++;
        p++;
        any = true;
    }
    if (p < end && *p == '.') {
        p++;
        if (nd == 0)
            while (p < end && *p == '0') {
                e--;
                p++;
                any = true;
            }
        while (p < end && is_digit(*p)) {
            if (nd < 19) {
                m = m * 10 + (uint64_t)(*p - '0');
                e--;
            }
            nd++;
            p++;
            any = true;
        }
    }
    if (!any)
        return slow_double(pp, end, out); /* "nan", "inf", ".e", garbage */
    if (p < end && (*p == 'e' || *p == 'E')) {
        const char *q = p + 1;
        bool eneg = false;
        if (q < end && (*q == '-' || *q == '+')) {
            eneg = *q == '-';
            q++;
        }
        if (q < end && is_digit(*q)) {
            int x = 0;
            while (q < end && is_digit(*q)) {
                if (x < 100000)
                    x = x * 10 + (*q - '0');
                q++;
            }
            e += eneg ? -x : x;
            p = q;
        }
    }
    if (p < end && (is_digit(*p) || *p == '.' || *p == 'x' || *p == 'X'))
        return slow_double(pp, end, out);
    if (nd > 19 || m > (1ull << 53) || e < -22 || e > 22)
        return slow_double(pp, end, out);
    double x = (double)m;
    x = e < 0 ? x / pow10_d[-e] : x * pow10_d[e];
    *out = neg ? -x : x;
    *pp = p;
    return true;
}

bool api_scan_llong(const char **pp, const char *end, long long *out)
{
    const char *p = *pp;
    bool neg = false;
    if (p < end && (*p == '-' || *p == '+')) {
        neg = *p == '-';
        p++;
    }
    if (p >= end || !is_digit(*p))
        return false;
    unsigned long long v = 0;
    while (p < end && is_digit(*p)) {
        if (v > (ULLONG_MAX - 9) / 10)
            return false;
        v = v * 10 + (unsigned long long)(*p - '0');
        p++;
    }
    if (v > (unsigned long long)LLONG_MAX)
        return false;
    *out = neg ? -(long long)v : (long long)v;
    *pp = p;
    return true;
}

bool api_grow(void **arr, size_t *cap, size_t need, size_t elem)
{
    if (need <= *cap)
        return true;
    size_t c = *cap ? *cap : 1024;
    while (c < need) {
        if (c > SIZE_MAX / 2 / elem)
            return false;
        c *= 2;
    }
    void *p = realloc(*arr, c * elem);
    if (!p)
        return false;
    *arr = p;
    *cap = c;
    return true;
}

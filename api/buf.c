/*
 * buf.c -- the growable output buffer, and the number printer every codec
 * uses.
 *
 * api_buf_number prints the shortest decimal that reads back (strtod) as the
 * same double, without calling printf on the hot path: a 1M-vertex result
 * holds several million numbers. Method: scale |x| by a power of ten in
 * 80-bit long double arithmetic (64-bit significand, so the scaled value is
 * known to a few units of 2^-64 relative), then for d = 15, 16 digits round
 * the scaled value to an integer and accept it only when it provably lies
 * inside the double's rounding interval (distance below half an ulp, minus a
 * bound on the long double error); otherwise 17 digits, which always round
 * trip (the spacing of 17-digit decimals is below the double's half ulp by a
 * margin much wider than the long double error). If x has a 1..14-digit
 * representation that round trips, its 15-digit rounding is that one padded
 * with zeros, so trimming trailing zeros gives the shortest form. Subnormals,
 * and platforms whose long double is not 80-bit, take the "%.17g" path.
 */
#include "api/buf.h"

#include <float.h>
#include <math.h>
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

#if LDBL_MANT_DIG >= 64 && LDBL_MAX_EXP > 1024
#define FAST_NUMBER 1
/* 10^0 .. 10^27 are exact in a 64-bit significand (5^27 < 2^64). */
static const long double pow10_exact[28] = {
    1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,  1e7L,  1e8L,  1e9L,
    1e10L, 1e11L, 1e12L, 1e13L, 1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L,
    1e20L, 1e21L, 1e22L, 1e23L, 1e24L, 1e25L, 1e26L, 1e27L,
};

/* s = ax * 10^k; *rel_err bounds the relative error of s (in units of 2^-64). */
static long double scale10(double ax, int k, int *err_units)
{
    int ak = k < 0 ? -k : k;
    long double p;
    if (ak <= 27) {
        p = pow10_exact[ak];
        *err_units = 1;
    } else {
        p = powl(10.0L, (long double)ak);
        *err_units = 4;
    }
    return k >= 0 ? (long double)ax * p : (long double)ax / p;
}
#endif

/* Writes the decimal digits of m (no leading zeros) into out; returns count. */
static int utoa_digits(uint64_t m, char *out)
{
    static const char pairs[201] = "00010203040506070809101112131415161718192021222324"
                                   "25262728293031323334353637383940414243444546474849"
                                   "50515253545556575859606162636465666768697071727374"
                                   "75767778798081828384858687888990919293949596979899";
    char tmp[24];
    int n = 24;
    while (m >= 100) {
        unsigned r = (unsigned)(m % 100);
        m /= 100;
        tmp[--n] = pairs[2 * r + 1];
        tmp[--n] = pairs[2 * r];
    }
    if (m >= 10) {
        tmp[--n] = pairs[2 * m + 1];
        tmp[--n] = pairs[2 * m];
    } else {
        tmp[--n] = (char)('0' + m);
    }
    memcpy(out, tmp + n, (size_t)(24 - n));
    return 24 - n;
}

/* Formats digits dig[0..nd) with value 0.d1d2... * 10^(e10+1), like %g. */
static int format_decimal(char *out, bool neg, const char *dig, int nd, int e10)
{
    int n = 0;
    while (nd > 1 && dig[nd - 1] == '0')
        nd--;
    if (neg)
        out[n++] = '-';
    if (e10 >= -5 && e10 < 17) {
        if (e10 < 0) {
            out[n++] = '0';
            out[n++] = '.';
            for (int i = 0; i < -e10 - 1; i++)
                out[n++] = '0';
            memcpy(out + n, dig, (size_t)nd);
            n += nd;
        } else {
            for (int i = 0; i <= e10; i++)
                out[n++] = i < nd ? dig[i] : '0';
            if (nd > e10 + 1) {
                out[n++] = '.';
                memcpy(out + n, dig + e10 + 1, (size_t)(nd - e10 - 1));
                n += nd - e10 - 1;
            }
        }
    } else {
        out[n++] = dig[0];
        if (nd > 1) {
            out[n++] = '.';
            memcpy(out + n, dig + 1, (size_t)(nd - 1));
            n += nd - 1;
        }
        out[n++] = 'e';
        n += snprintf(out + n, 8, "%d", e10);
    }
    return n;
}

void api_buf_number(struct api_buf *b, double x)
{
    char out[40];
    int n;
    if (!isfinite(x)) {
        api_buf_append(b, "null", 4);
        return;
    }
    if (x == 0.0) {
        api_buf_append(b, signbit(x) ? "-0" : "0", signbit(x) ? 2 : 1);
        return;
    }
    double ax = fabs(x);
#ifdef FAST_NUMBER
    if (ax >= 1e-290) {
        int ex;
        double f = frexp(ax, &ex);                            /* ax = f 2^ex, f in [0.5, 1) */
        int e10 = (int)floor((ex - 1) * 0.30102999566398120); /* within 1 of log10 */
        int k = 16 - e10, eu;
        long double s = scale10(ax, k, &eu);
        while (s >= 1e17L) {
            e10++, k--;
            s = scale10(ax, k, &eu);
        }
        while (s < 1e16L) {
            e10--, k++;
            s = scale10(ax, k, &eu);
        }
        /* Half an ulp of x, in units of s; at a power of two the rounding
         * interval below is half as wide, so use that one. */
        long double half_ulp = (long double)ldexp(1.0, ex - (f == 0.5 ? 55 : 54)) * (s / ax);
        long double slack = s * 0x1p-64L * (long double)(eu + 3);
        char dig[24];
        for (int d = 15; d <= 17; d++) {
            long double p = pow10_exact[17 - d];
            long double sd = s / p;
            uint64_t m = (uint64_t)(sd + 0.5L);
            if (d < 17 && !(fabsl((long double)m - sd) < (half_ulp - slack) / p))
                continue;
            int e = e10;
            if (m >= (uint64_t)pow10_exact[d]) { /* rounding carried: 9.99.. -> 10 */
                m /= 10;
                e++;
            }
            int nd = utoa_digits(m, dig);
            n = format_decimal(out, x < 0, dig, nd, e);
            api_buf_append(b, out, (size_t)n);
            return;
        }
    }
#endif
    n = snprintf(out, sizeof out, "%.17g", x);
    api_buf_append(b, out, (size_t)n);
}

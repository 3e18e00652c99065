/*
 * number.c -- api_buf_number: a double as the shortest decimal that reads
 * back (strtod, round to nearest even) as the same double.
 *
 * [R] U. Adams, "Ryū: fast float-to-string conversion", PLDI 2018, §3
 *     (the algorithm) and §5 (the 128-bit multiplier tables, written by
 *     scripts/gen_ryu_tables.py into api/ryu_tables.h).
 *
 * x = m2 * 2^e2 with the rounding interval (u, w) = ((4 m2 - 1 - mm_shift) *
 * 2^(e2-2), (4 m2 + 2) * 2^(e2-2)): every real in it (its ends too when m2
 * is even, round-half-even) reads back as x. Ryu scales the interval's
 * ends and x by 10^-e10 with one 64x128-bit multiplication each, exactly
 * up to a known bound (Lemma 3.3 of [R]), then drops decimal digits while
 * the scaled ends still differ: what is left is the shortest decimal in the
 * interval, rounded correctly where several are as short.
 *
 * Code names -> [R]:  m2, e2 (m₂, e₂); mv, mp, mm (u, v, w before scaling;
 * here 4 m2, 4 m2 + 2, 4 m2 - 1 - mm_shift); vr, vp, vm (a, b, c scaled);
 * e10 (e₁₀); q (q); vm_tz, vr_tz (the "is trailing zeros" flags: the
 * scaled value is exact, so a removed 5 is a tie, §3.4); accept (the bounds
 * belong to the interval).
 *
 * Printed like %.17g with trailing zeros trimmed -- plain for decimal
 * exponents -4..16, d.ddde<exp> otherwise, exponent without '+' or leading
 * zeros -- so never longer than "%.17g" trimmed. Platforms without a
 * 128-bit integer type use snprintf("%.17g"). Speed: docs/codecs.md.
 */
#include "api/buf.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#if defined(__SIZEOF_INT128__)
#include "api/ryu_tables.h"

__extension__ typedef unsigned __int128 u128;

static int32_t pow5_bits(int32_t e) /* bit length of 5^e, 0 <= e <= 3528 */
{
    return (int32_t)(((uint32_t)e * 1217359u) >> 19) + 1;
}

static uint32_t log10_pow2(int32_t e) /* floor(e log10 2), 0 <= e <= 1650 */
{
    return ((uint32_t)e * 78913u) >> 18;
}

static uint32_t log10_pow5(int32_t e) /* floor(e log10 5), 0 <= e <= 2620 */
{
    return ((uint32_t)e * 732923u) >> 20;
}

static bool multiple_of_pow5(uint64_t v, uint32_t p)
{
    uint32_t n = 0;
    while (v % 5 == 0 && n < p) {
        v /= 5;
        n++;
    }
    return n >= p;
}

static bool multiple_of_pow2(uint64_t v, uint32_t p) /* p < 64 */
{
    return (v & ((1ull << p) - 1)) == 0;
}

/* (m * mul) >> j for the 128-bit mul = {low, high}, j >= 64 [R §3.3]. */
static uint64_t mul_shift(uint64_t m, const uint64_t mul[2], int32_t j)
{
    u128 lo = (u128)m * mul[0], hi = (u128)m * mul[1];
    return (uint64_t)(((lo >> 64) + hi) >> (j - 64));
}

struct interval {
    uint64_t vr, vp, vm; /* x and the interval's ends, scaled by 10^-e10 */
    int32_t e10;
    bool vr_tz, vm_tz; /* vr (vm) is exact: all dropped digits are zeros */
};

/* Step 3 of [R]: the scaled interval of m2 * 2^e2 (e2 including the 2 of
 * the 4x). */
static void scale_interval(uint64_t m2, int32_t e2, uint32_t mm_shift, bool accept,
                           struct interval *s)
{
    uint64_t mv = 4 * m2;
    s->vr_tz = s->vm_tz = false;
    if (e2 >= 0) {
        uint32_t q = log10_pow2(e2) - (e2 > 3);
        int32_t j = -e2 + (int32_t)q + RYU_POW5_INV_BITS + pow5_bits((int32_t)q) - 1;
        s->e10 = (int32_t)q;
        s->vr = mul_shift(mv, ryu_pow5_inv[q], j);
        s->vp = mul_shift(mv + 2, ryu_pow5_inv[q], j);
        s->vm = mul_shift(mv - 1 - mm_shift, ryu_pow5_inv[q], j);
        if (q <= 21) { /* only then can 5^q divide a 55-bit value */
            if (mv % 5 == 0)
                s->vr_tz = multiple_of_pow5(mv, q);
            else if (accept)
                s->vm_tz = multiple_of_pow5(mv - 1 - mm_shift, q);
            else
                s->vp -= multiple_of_pow5(mv + 2, q);
        }
    } else {
        uint32_t q = log10_pow5(-e2) - (-e2 > 1);
        int32_t i = -e2 - (int32_t)q;
        int32_t j = (int32_t)q - (pow5_bits(i) - RYU_POW5_BITS);
        s->e10 = (int32_t)q + e2;
        s->vr = mul_shift(mv, ryu_pow5[i], j);
        s->vp = mul_shift(mv + 2, ryu_pow5[i], j);
        s->vm = mul_shift(mv - 1 - mm_shift, ryu_pow5[i], j);
        if (q <= 1) { /* mv has at least q trailing zero bits */
            s->vr_tz = true;
            if (accept)
                s->vm_tz = mm_shift == 1;
            else
                s->vp--;
        } else if (q < 63) {
            s->vr_tz = multiple_of_pow2(mv, q);
        }
    }
}

/* Step 4 of [R], the rare case where vr or vm is exact: drop digits while
 * vp/10 > vm/10, then (vm exact) zeros of vm while they are in the
 * interval; round half to even when vr is exact. */
static uint64_t drop_digits_exact(struct interval *s, int32_t *removed, bool accept)
{
    uint32_t last = 0;
    while (s->vp / 10 > s->vm / 10) {
        s->vm_tz &= s->vm % 10 == 0;
        s->vr_tz &= last == 0;
        last = (uint32_t)(s->vr % 10);
        s->vr /= 10, s->vp /= 10, s->vm /= 10;
        ++*removed;
    }
    if (s->vm_tz)
        while (s->vm % 10 == 0) {
            s->vr_tz &= last == 0;
            last = (uint32_t)(s->vr % 10);
            s->vr /= 10, s->vp /= 10, s->vm /= 10;
            ++*removed;
        }
    if (s->vr_tz && last == 5 && s->vr % 2 == 0)
        last = 4; /* exactly half way: round to even */
    return s->vr + ((s->vr == s->vm && (!accept || !s->vm_tz)) || last >= 5);
}

/* Step 4 of [R], the common case: nothing is exact, so only the last
 * dropped digit decides the rounding. */
static uint64_t drop_digits(struct interval *s, int32_t *removed)
{
    bool round_up = false;
    if (s->vp / 100 > s->vm / 100) { /* two at a time first: most doubles drop several */
        round_up = s->vr % 100 >= 50;
        s->vr /= 100, s->vp /= 100, s->vm /= 100;
        *removed += 2;
    }
    while (s->vp / 10 > s->vm / 10) {
        round_up = s->vr % 10 >= 5;
        s->vr /= 10, s->vp /= 10, s->vm /= 10;
        ++*removed;
    }
    return s->vr + (s->vr == s->vm || round_up);
}

/* The shortest digits of the finite, non-zero |x|: |x| ~ *digits * 10^*exp10. */
static void shortest_digits(double x, uint64_t *digits, int32_t *exp10)
{
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    uint64_t mant = bits & ((1ull << 52) - 1);
    uint32_t biased = (uint32_t)(bits >> 52) & 0x7ff;
    uint64_t m2 = biased ? (1ull << 52) | mant : mant;
    int32_t e2 = (biased ? (int32_t)biased : 1) - 1023 - 52 - 2;
    int32_t point = 1075 - (int32_t)biased; /* x = m2 / 2^point */
    if (biased && point >= 0 && point <= 52 && (m2 & ((1ull << point) - 1)) == 0) {
        /* An integer below 2^53: its rounding interval holds no other
         * integer, so its digits (trailing zeros dropped by the caller) are
         * the shortest. */
        *digits = m2 >> point;
        *exp10 = 0;
        return;
    }
    bool accept = (m2 & 1) == 0;
    /* The interval is narrower below a power of two (the next double down is
     * closer), except at the smallest normal exponent. */
    uint32_t mm_shift = mant != 0 || biased <= 1;
    struct interval s;
    scale_interval(m2, e2, mm_shift, accept, &s);
    int32_t removed = 0;
    *digits =
        s.vr_tz || s.vm_tz ? drop_digits_exact(&s, &removed, accept) : drop_digits(&s, &removed);
    *exp10 = s.e10 + removed;
}
#endif

static int bit_length(uint64_t v)
{
#if defined(__GNUC__)
    return 64 - __builtin_clzll(v | 1);
#else
    int n = 1;
    while (v >>= 1)
        n++;
    return n;
#endif
}

/* The number of decimal digits of v >= 1: floor(bits log10 2) (1233/4096
 * is log10 2 closely enough for 64 bits) or one more. */
static int decimal_length(uint64_t v)
{
    static const uint64_t p10[20] = {1u,
                                     10u,
                                     100u,
                                     1000u,
                                     10000u,
                                     100000u,
                                     1000000u,
                                     10000000u,
                                     100000000u,
                                     1000000000u,
                                     10000000000u,
                                     100000000000u,
                                     1000000000000u,
                                     10000000000000u,
                                     100000000000000u,
                                     1000000000000000u,
                                     10000000000000000u,
                                     100000000000000000u,
                                     1000000000000000000u,
                                     10000000000000000000u};
    int t = (bit_length(v) * 1233) >> 12;
    return t + (v >= p10[t]);
}

/* Writes the nd decimal digits of v at out[0..nd), two at a time. */
static void put_digits(char *out, uint64_t v, int nd)
{
    static const char pairs[201] = "00010203040506070809101112131415161718192021222324"
                                   "25262728293031323334353637383940414243444546474849"
                                   "50515253545556575859606162636465666768697071727374"
                                   "75767778798081828384858687888990919293949596979899";
    char *p = out + nd;
    while (v >= 100) {
        unsigned r = (unsigned)(v % 100);
        v /= 100;
        *--p = pairs[2 * r + 1];
        *--p = pairs[2 * r];
    }
    if (v >= 10) {
        *--p = pairs[2 * v + 1];
        *--p = pairs[2 * v];
    } else {
        *--p = (char)('0' + v);
    }
}

/* digits (nd of them, no trailing zero) times 10^(e10 - nd + 1), like %g:
 * plain for -4 <= e10 < 17, exponential otherwise. Writes at most 25 bytes
 * to out; returns the count. */
static int format_decimal(char *out, bool neg, uint64_t digits, int nd, int e10)
{
    int n = 0;
    if (neg)
        out[n++] = '-';
    if (e10 < -4 || e10 >= 17) { /* d.ddde-x: the digits one to the right, then the point */
        put_digits(out + n + 1, digits, nd);
        out[n] = out[n + 1];
        if (nd > 1)
            out[n + 1] = '.';
        n += nd > 1 ? nd + 1 : 1;
        out[n++] = 'e';
        if (e10 < 0)
            out[n++] = '-';
        unsigned ue = (unsigned)(e10 < 0 ? -e10 : e10);
        int ne = decimal_length(ue);
        put_digits(out + n, ue, ne);
        return n + ne;
    }
    if (e10 < 0) { /* 0.000ddd */
        out[n++] = '0';
        out[n++] = '.';
        for (int i = 0; i < -e10 - 1; i++)
            out[n++] = '0';
        put_digits(out + n, digits, nd);
        return n + nd;
    }
    put_digits(out + n, digits, nd);
    if (nd <= e10 + 1) { /* an integer: ddd000 */
        for (int i = nd; i <= e10; i++)
            out[n + i] = '0';
        return n + e10 + 1;
    }
    for (int i = nd; i > e10 + 1; i--) /* ddd.ddd: open a gap for the point */
        out[n + i] = out[n + i - 1];
    out[n + e10 + 1] = '.';
    return n + nd + 1;
}

void api_buf_number(struct api_buf *b, double x)
{
    if (!isfinite(x)) {
        api_buf_append(b, "null", 4);
        return;
    }
    if (x == 0.0) {
        api_buf_append(b, signbit(x) ? "-0" : "0", signbit(x) ? 2 : 1);
        return;
    }
    char *out = api_buf_extend(b, 32); /* written in place, then trimmed to size */
    if (!out)
        return;
#if defined(__SIZEOF_INT128__)
    uint64_t digits;
    int32_t exp10;
    shortest_digits(x, &digits, &exp10);
    while (digits % 10 == 0) /* possible after a round-up: 9.99 -> 10.0 */
        digits /= 10, exp10++;
    int nd = decimal_length(digits);
    int n = format_decimal(out, signbit(x), digits, nd, exp10 + nd - 1);
#else
    char tmp[40];
    int n = snprintf(tmp, sizeof tmp, "%.17g", x);
    memcpy(out, tmp, (size_t)n);
#endif
    b->len -= 32 - (size_t)n;
    b->data[b->len] = '\0';
}

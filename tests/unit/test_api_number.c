/*
 * test_api_number.c -- api_buf_number (Ryu, api/number.c) against glibc's
 * exactly rounded printf and strtod, over millions of doubles of every
 * kind (random bits over all exponents, subnormals, integers, short
 * decimals, values next to powers of two and ten, exact ties):
 *   - the text reads back (strtod) as the identical double;
 *   - it has the fewest significant digits of any decimal that does: the
 *     two decimals of one digit fewer around x both read back as other
 *     doubles;
 *   - it is the closest such decimal: equal to printf's correct rounding to
 *     that many digits whenever that rounding reads back;
 *   - it is never longer than the "%.17g" form trimmed to its shortest
 *     round-tripping precision.
 */
#include "api/buf.h"
#include "tests/support/mesh_gen.h"
#include "tests/support/testlib.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static struct test_rng rng = {0x243F6A8885A308D3ull};

static uint64_t next_u64(void)
{
    return test_rng_next(&rng);
}

static double from_bits(uint64_t u)
{
    double x;
    memcpy(&x, &u, sizeof x);
    return x;
}

static bool same(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

/* A printed number's significant digits (no leading or trailing zeros) into
 * d, and the decimal exponent of the first; returns the digit count
 * ("1200" has 2, "0.0012" has 2). */
static int normalize(const char *s, char d[64], int *e10)
{
    int n = 0, all = 0, point = -1, first = -1;
    for (; *s && *s != 'e'; s++) {
        if (*s == '.')
            point = all;
        if (*s < '0' || *s > '9')
            continue;
        if (first < 0 && *s != '0')
            first = all;
        if (first >= 0 && n < 63)
            d[n++] = *s;
        all++;
    }
    while (n > 0 && d[n - 1] == '0')
        n--;
    d[n] = '\0';
    *e10 = (point < 0 ? all : point) - first - 1 + (*s == 'e' ? atoi(s + 1) : 0);
    return n;
}

static int sig_digits(const char *s)
{
    char d[64];
    int e;
    return normalize(s, d, &e);
}

static unsigned long long bits_of(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return (unsigned long long)u;
}

/* "%.17g" trimmed: the digits of the least precision p that reads back,
 * laid out as %.17g lays out (plain for decimal exponents -4..16), trailing
 * zeros of the fraction removed. Returns its length. */
static int printf_shortest(double x, char *out, size_t cap)
{
    for (int p = 1; p <= 17; p++) {
        snprintf(out, cap, "%.*e", p - 1, x);
        if (!same(strtod(out, NULL), x))
            continue;
        int X = atoi(strchr(out, 'e') + 1);
        if (X >= -4 && X < 17) {
            snprintf(out, cap, "%.*f", p - 1 - X > 0 ? p - 1 - X : 0, x);
            if (strchr(out, '.')) {
                size_t n = strlen(out);
                while (out[n - 1] == '0')
                    out[--n] = '\0';
                if (out[n - 1] == '.')
                    out[--n] = '\0';
            }
        }
        return (int)strlen(out);
    }
    return -1;
}

static long failures;

static void check_one(double x, bool exact_checks)
{
    struct api_buf b;
    char buf[64];
    if (!isfinite(x))
        return; /* 1 past DBL_MAX and "9e308" overflow; null is test_forms' */
    api_buf_init(&b);
    api_buf_number(&b, x);
    char *end;
    double y = strtod(b.data, &end);
    if (*end != '\0' || !same(x, y)) {
        if (failures++ < 10)
            CHECK(false, "%.17g (bits %016llx) printed as %s", x, bits_of(x), b.data);
        api_buf_free(&b);
        return;
    }
    if (!exact_checks) {
        api_buf_free(&b);
        return;
    }
    int nd = sig_digits(b.data);
    int plen = printf_shortest(x, buf, sizeof buf);
    bool ok = plen >= 0 && (int)b.len <= plen && nd <= sig_digits(buf);
    /* The nd-digit correct rounding: if it reads back, it is the answer. */
    snprintf(buf, sizeof buf, "%.*e", nd - 1, x);
    if (same(strtod(buf, NULL), x)) {
        char d1[64], d2[64];
        int e1, e2;
        normalize(b.data, d1, &e1);
        normalize(buf, d2, &e2);
        ok = ok && strcmp(d1, d2) == 0 && e1 == e2;
    }
    /* No (nd-1)-digit decimal reads back: neither the one printf rounds to
     * nor its neighbour on the other side of x. */
    if (nd > 1) {
        snprintf(buf, sizeof buf, "%.*e", nd - 2, fabs(x));
        char *e = strchr(buf, 'e');
        long long mant = 0;
        for (char *p = buf; p < e; p++)
            if (*p != '.')
                mant = mant * 10 + (*p - '0');
        int ex = atoi(e + 1) - (nd - 2);
        double near = strtod(buf, NULL);
        long long other = near > fabs(x) ? mant - 1 : mant + 1;
        char alt[64];
        snprintf(alt, sizeof alt, "%llde%d", other, ex);
        ok = ok && !same(near, fabs(x)) && !same(strtod(alt, NULL), fabs(x));
    }
    if (!ok && failures++ < 10)
        CHECK(false, "%.17g printed as %s (%d digits), printf shortest %d chars", x, b.data, nd,
              plen);
    api_buf_free(&b);
}

static void test_random_bits(void)
{
    failures = 0;
    for (int i = 0; i < 2000000; i++) {
        double x = from_bits(next_u64());
        if (isfinite(x))
            check_one(x, i < 300000);
    }
}

static void test_subnormals_and_extremes(void)
{
    failures = 0;
    for (int i = 0; i < 200000; i++) {
        uint64_t m = next_u64() & ((1ull << 52) - 1);
        check_one(from_bits(m >> (next_u64() % 52)), i < 50000); /* subnormals, all widths */
        check_one(-from_bits(m | 1ull << 52), i < 50000);        /* the smallest normals */
    }
    const double xs[] = {DBL_MIN,
                         DBL_MAX,
                         DBL_TRUE_MIN,
                         -DBL_MAX,
                         nextafter(DBL_MIN, 0),
                         nextafter(DBL_MAX, 0),
                         2 * DBL_TRUE_MIN,
                         DBL_EPSILON};
    for (size_t i = 0; i < sizeof xs / sizeof xs[0]; i++)
        check_one(xs[i], true);
}

static void test_uniform_and_short_decimals(void)
{
    failures = 0;
    static const double p10[] = {1, 10, 100, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
    for (int i = 0; i < 1000000; i++) {
        check_one((double)(next_u64() >> 11) / 9007199254740992.0, i < 200000); /* uv-like */
        /* "0.123456"-like coordinates, as parsed from text files */
        double d = (double)(int64_t)(next_u64() % 20000001 - 10000000) / p10[next_u64() % 10];
        check_one(d, i < 200000);
    }
}

static void test_integers(void)
{
    failures = 0;
    for (int i = 0; i < 500000; i++) {
        check_one((double)(next_u64() >> (next_u64() % 64)), i < 100000);
        /* Exact integers past 2^53 scaled by powers of two: exact ties in
         * the dropped digits, the round-half-even path of Ryu. */
        check_one(ldexp((double)(next_u64() >> 11), (int)(next_u64() % 40)), i < 100000);
    }
    for (int64_t k = -100000; k <= 100000; k++)
        check_one((double)k, false);
}

static void test_powers_and_neighbours(void)
{
    failures = 0;
    for (int e = -1074; e <= 1023; e++) {
        double x = ldexp(1.0, e);
        check_one(x, true);
        check_one(nextafter(x, 0), true);
        check_one(nextafter(x, INFINITY), true);
    }
    for (int e = -323; e <= 308; e++) {
        char s[16];
        snprintf(s, sizeof s, "1e%d", e);
        double x = strtod(s, NULL);
        check_one(x, true);
        check_one(nextafter(x, 0), true);
        check_one(nextafter(x, INFINITY), true);
        for (int k = 2; k <= 9; k++) {
            snprintf(s, sizeof s, "%de%d", k, e);
            check_one(strtod(s, NULL), true);
        }
    }
}

static void expect(double x, const char *want)
{
    struct api_buf b;
    api_buf_init(&b);
    api_buf_number(&b, x);
    CHECK(strcmp(b.data, want) == 0, "%.17g printed as %s, expected %s", x, b.data, want);
    api_buf_free(&b);
}

static void test_forms(void)
{
    /* The %g layout: plain for decimal exponents -4..16, else exponential;
     * the shortest digits (0.3 is 0.3, 0.1 + 0.2 is not). */
    expect(0.3, "0.3");
    expect(0.1 + 0.2, "0.30000000000000004");
    expect(1e-4, "0.0001");
    expect(1.5e-5, "1.5e-5");
    expect(1e16, "10000000000000000");
    expect(1e17, "1e17");
    expect(-123.456, "-123.456");
    expect(5e-324, "5e-324");
    expect(1.7976931348623157e308, "1.7976931348623157e308");
    expect(9007199254740992.0, "9007199254740992");
    expect(2.0 / 3, "0.6666666666666666");
    expect(-0.0, "-0");
    expect(NAN, "null");
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"random bits over every exponent: round trip, shortest, closest", test_random_bits},
        {"subnormals, smallest normals, extremes", test_subnormals_and_extremes},
        {"uv-like uniform values and short decimals", test_uniform_and_short_decimals},
        {"integers, and exact ties past 2^53", test_integers},
        {"powers of two and ten and their neighbours", test_powers_and_neighbours},
        {"the printed layout", test_forms},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

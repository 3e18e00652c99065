/*
 * test_api_buf.c -- the output buffer and the number printer: every finite
 * double prints in a form strtod reads back as the same double, non-finite
 * values print as JSON null, strings escape to valid JSON.
 */
#include "api/buf.h"
#include "tests/support/testlib.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static uint64_t rng = 0x9E3779B97F4A7C15ull;
static uint64_t next_u64(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}

static void check_roundtrip(double x)
{
    struct api_buf b;
    api_buf_init(&b);
    api_buf_number(&b, x);
    char *end;
    double y = strtod(b.data, &end);
    CHECK(*end == '\0' && (y == x && signbit(y) == signbit(x)), "%.17g printed as %s", x, b.data);
    api_buf_free(&b);
}

static void test_number_roundtrip_random_bits(void)
{
    for (int i = 0; i < 300000; i++) {
        uint64_t u = next_u64();
        double x;
        memcpy(&x, &u, sizeof x);
        if (isfinite(x))
            check_roundtrip(x);
    }
}

static void test_number_roundtrip_unit_interval(void)
{
    for (int i = 0; i < 300000; i++) {
        check_roundtrip((double)(next_u64() >> 11) / 9007199254740992.0);
        check_roundtrip((double)(next_u64() % 2000001) / 1000.0 - 1000.0);
    }
}

static void test_number_roundtrip_edges(void)
{
    const double xs[] = {0.0,
                         -0.0,
                         1.0,
                         -1.0,
                         0.1,
                         0.2,
                         0.3,
                         1.0 / 3,
                         2.0 / 3,
                         1e-300,
                         5e-324,
                         2.2250738585072014e-308,
                         1.7976931348623157e308,
                         9007199254740993.0,
                         123456789012345678.0,
                         1e22,
                         1e23,
                         0.30000000000000004,
                         1e-5,
                         1e-7,
                         1e16,
                         1e17,
                         0.5,
                         0.25,
                         1024.0,
                         9.999999999999999e22};
    for (size_t i = 0; i < sizeof xs / sizeof xs[0]; i++)
        check_roundtrip(xs[i]);
    for (int e = -320; e <= 308; e++) {
        check_roundtrip(pow(10.0, e));
        check_roundtrip(ldexp(1.0, e > 300 ? 300 : e));
    }
}

static void test_number_short_forms(void)
{
    /* Short decimals come out short (shortest form where the printer can tell). */
    const struct {
        double x;
        const char *s;
    } cases[] = {{0.5, "0.5"},     {1.0, "1"},     {0.1, "0.1"},
                 {-2.25, "-2.25"}, {100.0, "100"}, {1e-7, "1e-7"}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        struct api_buf b;
        api_buf_init(&b);
        api_buf_number(&b, cases[i].x);
        CHECK(strcmp(b.data, cases[i].s) == 0, "%.17g printed as %s, expected %s", cases[i].x,
              b.data, cases[i].s);
        api_buf_free(&b);
    }
}

static void test_non_finite_is_null(void)
{
    struct api_buf b;
    api_buf_init(&b);
    api_buf_number(&b, NAN);
    api_buf_puts(&b, ",");
    api_buf_number(&b, INFINITY);
    api_buf_puts(&b, ",");
    api_buf_number(&b, -INFINITY);
    CHECK(strcmp(b.data, "null,null,null") == 0, "got %s", b.data);
    api_buf_free(&b);
}

static void test_printf_and_growth(void)
{
    struct api_buf b;
    api_buf_init(&b);
    for (int i = 0; i < 10000; i++)
        api_buf_printf(&b, "%d,", i);
    char big[1000];
    memset(big, 'x', sizeof big - 1);
    big[sizeof big - 1] = '\0';
    api_buf_printf(&b, "%s", big);
    CHECK(!b.failed, "buffer failed");
    CHECK(b.len == strlen(b.data), "len %zu vs strlen %zu", b.len, strlen(b.data));
    CHECK(strncmp(b.data, "0,1,2,", 6) == 0 && b.data[b.len - 1] == 'x', "content");
    api_buf_free(&b);
    CHECK(b.data == NULL && b.len == 0, "free resets");
}

static void test_json_string_escapes(void)
{
    const char *s = "quote\" backslash\\ newline\n tab\t bell\a del\x7f utf8 \xc3\xa9";
    struct api_buf b;
    api_buf_init(&b);
    api_buf_puts(&b, "[");
    api_buf_json_string(&b, s);
    api_buf_puts(&b, "]");
    cJSON *j = cJSON_Parse(b.data);
    CHECK(j && cJSON_IsString(cJSON_GetArrayItem(j, 0)), "not valid JSON: %s", b.data);
    if (j && cJSON_IsString(cJSON_GetArrayItem(j, 0)))
        CHECK(strcmp(cJSON_GetArrayItem(j, 0)->valuestring, s) == 0, "string changed");
    cJSON_Delete(j);
    api_buf_free(&b);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"number: random bit patterns round-trip through strtod",
         test_number_roundtrip_random_bits},
        {"number: values in [0,1] and decimals round-trip", test_number_roundtrip_unit_interval},
        {"number: powers, extremes and subnormals round-trip", test_number_roundtrip_edges},
        {"number: short decimals print short", test_number_short_forms},
        {"number: NaN and infinities are null", test_non_finite_is_null},
        {"buf: printf appends and grows", test_printf_and_growth},
        {"buf: JSON strings escape to valid JSON", test_json_string_escapes},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

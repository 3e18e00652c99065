/*
 * test_api_gzip.c -- the content codings: what api_gzip_compress writes,
 * gzip(1)'s files and zlib streams decode to the original bytes however
 * the body is split into pieces; concatenated gzip members decode as one
 * body; a zip bomb stops one byte past the limit with body_too_large and
 * without growing the output past it; corrupt, truncated, empty and
 * trailing-garbage bodies are malformed_encoding naming the byte offset;
 * the Content-Encoding and Accept-Encoding headers are read as RFC 9110
 * says.
 */
#include "api/gzip.h"
#include "tests/support/testlib.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

/* Decodes body[0..n) fed in pieces of `step` bytes (0: one piece). */
static bool decode(enum api_encoding enc, const void *body, size_t n, size_t step, size_t limit,
                   struct api_buf *out, struct api_error *err)
{
    api_buf_init(out);
    struct api_gunzip *z = api_gunzip_new(enc, limit, err);
    if (!z)
        return false;
    bool ok = true;
    const unsigned char *p = body;
    for (size_t at = 0; ok && at < n; at += step ? step : n)
        ok = api_gunzip_feed(z, p + at, step && n - at > step ? step : n - at, out, err);
    ok = ok && api_gunzip_finish(z, err);
    api_gunzip_free(z);
    return ok;
}

static bool read_all(const char *path, char **text, size_t *len)
{
    *text = test_read_file(path, len);
    CHECK(*text != NULL, "%s: cannot read", path);
    return *text != NULL;
}

/* Some text that compresses like a result document: numbers and commas. */
static void make_text(struct api_buf *b, size_t n, uint64_t seed)
{
    api_buf_init(b);
    while (b->len < n) {
        seed = seed * 6364136223846793005ull + 1442695040888963407ull;
        api_buf_number(b, (double)(seed >> 11) / 9007199254740992.0);
        api_buf_append(b, ",", 1);
    }
}

static void test_round_trip_every_level_and_split(void)
{
    struct api_buf text;
    make_text(&text, 300000, 1);
    static const size_t steps[] = {0, 1, 7, 4096, 65536};
    for (int level = API_GZIP_HUFFMAN; level <= 9; level += level ? 4 : 1) {
        struct api_buf gz;
        struct api_error e;
        api_buf_init(&gz);
        CHECK(api_gzip_compress(text.data, text.len, level, &gz, &e), "level %d: %s", level,
              e.detail);
        CHECK(gz.len > 18 && (unsigned char)gz.data[0] == 0x1f &&
                  (unsigned char)gz.data[1] == 0x8b && gz.len < text.len / 2,
              "level %d: a gzip member, smaller (%zu of %zu)", level, gz.len, text.len);
        for (size_t i = 0; i < sizeof steps / sizeof steps[0]; i++) {
            struct api_buf out;
            if (level > 0 && steps[i] == 1)
                continue; /* one-byte pieces once is enough */
            bool ok = decode(API_ENCODING_GZIP, gz.data, gz.len, steps[i], text.len, &out, &e);
            CHECK(ok && out.len == text.len && memcmp(out.data, text.data, text.len) == 0 &&
                      out.data[out.len] == '\0',
                  "level %d pieces %zu: %s", level, steps[i], ok ? "content differs" : e.detail);
            api_buf_free(&out);
        }
        api_buf_free(&gz);
    }
    api_buf_free(&text);
}

static void test_gzip_tool_files(void)
{
    /* gzip -9n of api_polygons.obj; and gzip -1n of api_square.off followed by
     * that file: two members, one body. */
    char *gz, *obj, *off;
    size_t gz_len, obj_len, off_len;
    if (!read_all("tests/data/gzip_square_obj.gz", &gz, &gz_len))
        return;
    read_all("tests/data/api_polygons.obj", &obj, &obj_len);
    read_all("tests/data/api_square.off", &off, &off_len);
    struct api_buf out;
    struct api_error e;
    bool ok = decode(API_ENCODING_GZIP, gz, gz_len, 0, 1 << 20, &out, &e);
    CHECK(ok && out.len == obj_len && memcmp(out.data, obj, obj_len) == 0, "one member: %s",
          ok ? "differs" : e.detail);
    api_buf_free(&out);
    free(gz);
    if (read_all("tests/data/gzip_two_members.gz", &gz, &gz_len)) {
        for (size_t step = 0; step <= 64; step += step < 4 ? 1 : 30) {
            ok = decode(API_ENCODING_GZIP, gz, gz_len, step, 1 << 20, &out, &e);
            CHECK(ok && out.len == off_len + obj_len && memcmp(out.data, off, off_len) == 0 &&
                      memcmp(out.data + off_len, obj, obj_len) == 0,
                  "two members, pieces %zu: %s", step, ok ? "differs" : e.detail);
            api_buf_free(&out);
        }
        free(gz);
    }
    free(obj);
    free(off);
}

static void test_deflate_is_zlib_format(void)
{
    const char msg[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    unsigned char z[256];
    uLongf zlen = sizeof z;
    CHECK(compress2(z, &zlen, (const Bytef *)msg, sizeof msg - 1, 6) == Z_OK, "compress2");
    struct api_buf out;
    struct api_error e;
    bool ok = decode(API_ENCODING_DEFLATE, z, zlen, 3, 1000, &out, &e);
    CHECK(ok && out.len == sizeof msg - 1 && memcmp(out.data, msg, out.len) == 0, "zlib: %s",
          ok ? "differs" : e.detail);
    api_buf_free(&out);
    /* A gzip member is not a zlib stream, and the other way round. */
    struct api_buf gz;
    api_buf_init(&gz);
    api_gzip_compress(msg, sizeof msg - 1, 1, &gz, &e);
    CHECK(!decode(API_ENCODING_DEFLATE, gz.data, gz.len, 0, 1000, &out, &e) &&
              e.code == API_CODE_MALFORMED_ENCODING,
          "gzip as deflate: %s", e.detail);
    api_buf_free(&out);
    CHECK(!decode(API_ENCODING_GZIP, z, zlen, 0, 1000, &out, &e) &&
              e.code == API_CODE_MALFORMED_ENCODING,
          "zlib as gzip: %s", e.detail);
    api_buf_free(&out);
    /* Nothing may follow the zlib stream. */
    z[zlen] = 0;
    CHECK(!decode(API_ENCODING_DEFLATE, z, zlen + 1, 0, 1000, &out, &e) &&
              e.code == API_CODE_MALFORMED_ENCODING && strstr(e.detail, "trailing") != NULL,
          "trailing byte after zlib: %s", e.detail);
    api_buf_free(&out);
    api_buf_free(&gz);
}

/* n zero bytes gzip-compressed at level 9 (deflate reaches about 1000:1). */
static bool zero_bomb(size_t n, struct api_buf *gz)
{
    z_stream s;
    memset(&s, 0, sizeof s);
    static unsigned char zeros[1 << 20];
    api_buf_init(gz);
    if (deflateInit2(&s, 9, Z_DEFLATED, 31, 9, Z_DEFAULT_STRATEGY) != Z_OK)
        return false;
    int rc = Z_OK;
    while (rc != Z_STREAM_END) {
        size_t piece = n < sizeof zeros ? n : sizeof zeros;
        s.next_in = zeros;
        s.avail_in = (uInt)piece;
        n -= piece;
        do {
            api_buf_reserve(gz, 1 << 16);
            s.next_out = (Bytef *)gz->data + gz->len;
            s.avail_out = 1 << 16;
            rc = deflate(&s, n == 0 ? Z_FINISH : Z_NO_FLUSH);
            gz->len += (1 << 16) - s.avail_out;
        } while (s.avail_out == 0 || (n == 0 && rc != Z_STREAM_END));
    }
    deflateEnd(&s);
    return !gz->failed;
}

static void test_zip_bomb_stops_at_the_limit(void)
{
    struct api_buf gz, out;
    struct api_error e;
    size_t claimed = (size_t)256 << 20, limit = (size_t)1 << 20;
    if (!zero_bomb(claimed, &gz)) {
        CHECK(false, "bomb");
        return;
    }
    CHECK(gz.len < claimed / 500, "a %zu-byte bomb for %zu bytes", gz.len, claimed);
    for (size_t step = 0; step <= 1000; step += 1000) {
        api_buf_init(&out);
        struct api_gunzip *z = api_gunzip_new(API_ENCODING_GZIP, limit, &e);
        bool ok = true;
        for (size_t at = 0; ok && z && at < gz.len; at += step ? step : gz.len)
            ok = api_gunzip_feed(z, gz.data + at, step && gz.len - at > step ? step : gz.len - at,
                                 &out, &e);
        CHECK(!ok && e.code == API_CODE_BODY_TOO_LARGE && api_error_http_status(&e) == 413,
              "pieces %zu: %s", step, ok ? "accepted" : e.detail);
        CHECK(z && api_gunzip_decoded(z) == limit + 1 && out.len == limit + 1,
              "stopped one byte past the limit: %zu", out.len);
        CHECK(out.cap <= 2 * (limit + (256u << 10)), "output capacity %zu", out.cap);
        CHECK(z && !api_gunzip_feed(z, "x", 1, &out, &e), "refuses input after failing");
        api_gunzip_free(z);
        api_buf_free(&out);
    }
    api_buf_free(&gz);
    /* Exactly at the limit is fine; one byte over is not. */
    if (!zero_bomb(5000, &gz))
        return;
    CHECK(decode(API_ENCODING_GZIP, gz.data, gz.len, 0, 5000, &out, &e) && out.len == 5000,
          "exactly the limit: %s", e.detail);
    api_buf_free(&out);
    CHECK(!decode(API_ENCODING_GZIP, gz.data, gz.len, 0, 4999, &out, &e) &&
              e.code == API_CODE_BODY_TOO_LARGE,
          "one over the limit");
    api_buf_free(&out);
    api_buf_free(&gz);
}

static void test_corrupt_truncated_trailing(void)
{
    char *gz;
    size_t n;
    if (!read_all("tests/data/gzip_square_obj.gz", &gz, &n))
        return;
    struct api_buf out;
    struct api_error e;
    /* Every proper prefix, whole and in 1-byte pieces: malformed_encoding. */
    int wrong = 0;
    for (size_t k = 0; k < n; k++)
        for (size_t step = 0; step <= 1; step++) {
            if (decode(API_ENCODING_GZIP, gz, k, step, 1 << 20, &out, &e) ||
                e.code != API_CODE_MALFORMED_ENCODING)
                wrong++;
            api_buf_free(&out);
        }
    CHECK(wrong == 0, "%d truncations accepted or misreported", wrong);
    CHECK(!decode(API_ENCODING_GZIP, gz, 0, 0, 100, &out, &e) && strstr(e.detail, "empty"),
          "empty: %s", e.detail);
    api_buf_free(&out);
    /* A damaged CRC (the trailer's first byte) and a damaged block. */
    char *bad = malloc(n + 8);
    memcpy(bad, gz, n);
    bad[n - 8] ^= 1;
    CHECK(!decode(API_ENCODING_GZIP, bad, n, 0, 1 << 20, &out, &e) &&
              e.code == API_CODE_MALFORMED_ENCODING && strstr(e.detail, "byte ") != NULL,
          "crc: %s", e.detail);
    api_buf_free(&out);
    memcpy(bad, gz, n);
    bad[12] = (char)0xff; /* the first block header: an invalid block type */
    CHECK(!decode(API_ENCODING_GZIP, bad, n, 0, 1 << 20, &out, &e) &&
              e.code == API_CODE_MALFORMED_ENCODING,
          "block: %s", e.detail);
    api_buf_free(&out);
    /* Trailing garbage, and trailing zeros, after a whole member. */
    static const char *tails[] = {"xyz", "\0\0\0\0"};
    for (int t = 0; t < 2; t++) {
        memcpy(bad, gz, n);
        memcpy(bad + n, tails[t], 4);
        char want[64];
        snprintf(want, sizeof want, "member that ended at byte %zu", n);
        CHECK(!decode(API_ENCODING_GZIP, bad, n + 3, t ? 1 : 0, 1 << 20, &out, &e) &&
                  e.code == API_CODE_MALFORMED_ENCODING && strstr(e.detail, want) != NULL,
              "tail %d: %s", t, e.detail);
        api_buf_free(&out);
    }
    free(bad);
    free(gz);
}

static void test_content_encoding_header(void)
{
    static const struct {
        const char *value;
        bool ok;
        enum api_encoding enc;
    } cases[] = {
        {NULL, true, API_ENCODING_IDENTITY},
        {"", true, API_ENCODING_IDENTITY},
        {" identity ", true, API_ENCODING_IDENTITY},
        {"gzip", true, API_ENCODING_GZIP},
        {"GZip", true, API_ENCODING_GZIP},
        {"x-gzip", true, API_ENCODING_GZIP},
        {"deflate", true, API_ENCODING_DEFLATE},
        {"br", false, API_ENCODING_IDENTITY},
        {"gzip, gzip", false, API_ENCODING_IDENTITY},
        {"gzip;q=1", false, API_ENCODING_IDENTITY},
        {"compress", false, API_ENCODING_IDENTITY},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        enum api_encoding enc = API_ENCODING_IDENTITY;
        struct api_error e;
        bool ok = api_encoding_parse(cases[i].value, &enc, &e);
        CHECK(ok == cases[i].ok, "'%s'", cases[i].value ? cases[i].value : "(null)");
        if (ok && cases[i].ok)
            CHECK(enc == cases[i].enc, "'%s' -> %d", cases[i].value, enc);
        if (!ok)
            CHECK(api_error_http_status(&e) == 415, "'%s' -> %d", cases[i].value,
                  api_error_http_status(&e));
    }
}

static void test_accept_encoding_header(void)
{
    static const struct {
        const char *value;
        bool gzip;
    } cases[] = {
        {NULL, false},
        {"", false},
        {"gzip", true},
        {"GZIP", true},
        {"deflate, gzip;q=0.5", true},
        {"gzip;q=0", false},
        {"gzip; q=0.000", false},
        {"gzip;q=0.001", true},
        {"br, deflate", false},
        {"*", true},
        {"*;q=0", false},
        {"*, gzip;q=0", false},
        {"identity, *;q=0.1", true},
        {"x-gzip", true},
        {"gzipx", false},
        {"br;q=1.0, gzip;q=0.8, *;q=0.1", true},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
        CHECK(api_accepts_gzip(cases[i].value) == cases[i].gzip, "'%s'",
              cases[i].value ? cases[i].value : "(null)");
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"compressed Huffman-only and at levels 1, 5, 9: decodes to the input in any pieces",
         test_round_trip_every_level_and_split},
        {"gzip(1) files, and two concatenated members as one body", test_gzip_tool_files},
        {"deflate is the zlib format, nothing after it", test_deflate_is_zlib_format},
        {"a zip bomb stops one byte past the limit with body_too_large (413)",
         test_zip_bomb_stops_at_the_limit},
        {"truncated, empty, corrupt and trailing bytes: malformed_encoding with the offset",
         test_corrupt_truncated_trailing},
        {"Content-Encoding: one of gzip, x-gzip, deflate, identity; else 415",
         test_content_encoding_header},
        {"Accept-Encoding: gzip accepted unless q=0", test_accept_encoding_header},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

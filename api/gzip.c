/*
 * gzip.c -- content codings with zlib (RFC 1950 zlib, RFC 1952 gzip,
 * RFC 9110 §8.4 and §12.5.3 for the header fields). See gzip.h for what is
 * accepted.
 *
 * The decoder inflates each arriving piece straight into the caller's
 * buffer, in chunks no larger than the room left under the limit plus one
 * byte: a zip bomb (deflate reaches about 1000:1) is stopped after
 * limit + 1 output bytes, whatever its claimed or real size, and the
 * compressed bytes are never accumulated. Offsets in errors count the
 * compressed body from 0 across every piece and member.
 *
 * Responses: see API_GZIP_RESPONSE_LEVEL in gzip.h (measured by
 * tests/bench/gzip_bench.c; the table is in docs/codecs.md).
 */
#include "api/gzip.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <zlib.h>

#define CHUNK (256u * 1024u) /* output bytes per inflate call */
#define PIECE (1u << 30)     /* zlib counts in uInt */

struct api_gunzip {
    z_stream s;
    enum api_encoding enc;
    size_t limit, decoded;
    size_t member_start; /* compressed offset where the current member began */
    int members;         /* members completed */
    bool member_done;    /* the current member (or the zlib stream) has ended */
    bool failed;
};

/* [s, s+n) equals word, ignoring case. */
static bool is_word(const char *s, size_t n, const char *word)
{
    return strlen(word) == n && strncasecmp(s, word, n) == 0;
}

static bool is_blank(char c)
{
    return c == ' ' || c == '\t';
}

bool api_encoding_parse(const char *value, enum api_encoding *out, struct api_error *err)
{
    const char *s = value ? value : "";
    while (is_blank(*s))
        s++;
    size_t n = strlen(s);
    while (n > 0 && is_blank(s[n - 1]))
        n--;
    if (n == 0 || is_word(s, n, "identity"))
        *out = API_ENCODING_IDENTITY;
    else if (is_word(s, n, "gzip") || is_word(s, n, "x-gzip"))
        *out = API_ENCODING_GZIP;
    else if (is_word(s, n, "deflate"))
        *out = API_ENCODING_DEFLATE;
    else
        return api_fail(err, API_CODE_UNSUPPORTED_MEDIA,
                        "Content-Encoding '%.40s' is not supported (gzip, deflate or identity, "
                        "one coding)",
                        s);
    return true;
}

/* One Accept-Encoding element "name[;q=v][;...]" at *pp: its name, and
 * whether its q is above 0 (q is zero when all its digits are zeros). */
static void next_coding(const char **pp, const char **name, size_t *len, bool *positive)
{
    const char *p = *pp;
    while (is_blank(*p) || *p == ',')
        p++;
    *name = p;
    while (*p && *p != ',' && *p != ';' && !is_blank(*p))
        p++;
    *len = (size_t)(p - *name);
    *positive = true;
    while (*p && *p != ',') {
        if ((*p == 'q' || *p == 'Q') && (p[-1] == ';' || is_blank(p[-1]))) {
            const char *v = p + 1;
            while (is_blank(*v))
                v++;
            if (*v == '=') {
                bool nonzero = false;
                for (v++; *v && *v != ',' && *v != ';'; v++)
                    nonzero = nonzero || (*v >= '1' && *v <= '9');
                *positive = nonzero;
                p = v;
                continue;
            }
        }
        p++;
    }
    *pp = p;
}

bool api_accepts_gzip(const char *accept_encoding)
{
    int gzip = -1, star = -1; /* -1 not named, 0 refused, 1 accepted */
    const char *p = accept_encoding ? accept_encoding : "";
    while (*p) {
        const char *name;
        size_t len;
        bool positive;
        next_coding(&p, &name, &len, &positive);
        if (is_word(name, len, "gzip") || is_word(name, len, "x-gzip"))
            gzip = gzip == 1 ? 1 : positive;
        else if (is_word(name, len, "*"))
            star = positive;
    }
    return gzip >= 0 ? gzip == 1 : star == 1;
}

struct api_gunzip *api_gunzip_new(enum api_encoding enc, size_t limit, struct api_error *err)
{
    struct api_gunzip *z = calloc(1, sizeof *z);
    if (!z) {
        api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory starting the body decoder");
        return NULL;
    }
    z->enc = enc;
    z->limit = limit;
    /* 15: a 32 KiB window; +16: gzip wrapper only (not zlib's auto-detect). */
    int rc = inflateInit2(&z->s, enc == API_ENCODING_DEFLATE ? 15 : 15 + 16);
    if (rc != Z_OK) {
        free(z);
        if (rc == Z_MEM_ERROR)
            api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory starting the body decoder");
        else
            api_fail(err, API_CODE_INTERNAL, "inflateInit2 failed (%d)", rc);
        return NULL;
    }
    return z;
}

size_t api_gunzip_decoded(const struct api_gunzip *z)
{
    return z->decoded;
}

size_t api_gunzip_consumed(const struct api_gunzip *z)
{
    return z->member_start + (size_t)z->s.total_in;
}

static bool fail_corrupt(struct api_gunzip *z, int rc, struct api_error *err)
{
    const char *why = z->s.msg            ? z->s.msg
                      : rc == Z_NEED_DICT ? "needs a preset dictionary"
                                          : "corrupt stream";
    if (z->members > 0 && z->s.total_out == 0)
        return api_fail(err, API_CODE_MALFORMED_ENCODING,
                        "byte %zu: trailing bytes after the gzip member that ended at byte %zu "
                        "(%s)",
                        api_gunzip_consumed(z), z->member_start, why);
    return api_fail(err, API_CODE_MALFORMED_ENCODING, "byte %zu of the %s body: %s",
                    api_gunzip_consumed(z), z->enc == API_ENCODING_GZIP ? "gzip" : "deflate", why);
}

/* Inflates z->s's pending input into out until it is used up or the member
 * ends. */
static bool inflate_input(struct api_gunzip *z, struct api_buf *out, struct api_error *err)
{
    for (;;) {
        size_t room = z->limit - z->decoded;            /* decoded <= limit here */
        size_t chunk = room < CHUNK ? room + 1 : CHUNK; /* one byte past the limit tells */
        if (!api_buf_reserve(out, chunk))
            return api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory decoding the request body");
        z->s.next_out = (Bytef *)(out->data + out->len);
        z->s.avail_out = (uInt)chunk;
        int rc = inflate(&z->s, Z_NO_FLUSH);
        size_t made = chunk - z->s.avail_out;
        out->len += made;
        out->data[out->len] = '\0';
        z->decoded += made;
        if (z->decoded > z->limit)
            return api_fail(err, API_CODE_BODY_TOO_LARGE,
                            "the decoded body passes the %zu-byte limit (at byte %zu of the "
                            "compressed body)",
                            z->limit, api_gunzip_consumed(z));
        if (rc == Z_STREAM_END) {
            z->member_done = true;
            z->members++;
            return true;
        }
        if (rc == Z_MEM_ERROR)
            return api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory decoding the request body");
        if (rc == Z_BUF_ERROR || (rc == Z_OK && z->s.avail_in == 0 && z->s.avail_out > 0))
            return true; /* wants more input */
        if (rc != Z_OK)
            return fail_corrupt(z, rc, err);
    }
}

bool api_gunzip_feed(struct api_gunzip *z, const void *data, size_t n, struct api_buf *out,
                     struct api_error *err)
{
    const unsigned char *p = data;
    if (z->failed)
        return api_fail(err, API_CODE_MALFORMED_ENCODING,
                        "byte %zu: the body's decoding has already failed", api_gunzip_consumed(z));
    while (n > 0) {
        if (z->member_done) {
            if (z->enc != API_ENCODING_GZIP) {
                z->failed = true;
                return api_fail(err, API_CODE_MALFORMED_ENCODING,
                                "byte %zu: trailing bytes after the deflate stream",
                                api_gunzip_consumed(z));
            }
            z->member_start += (size_t)z->s.total_in; /* another member follows */
            inflateReset(&z->s);
            z->member_done = false;
        }
        uInt piece = n < PIECE ? (uInt)n : PIECE;
        z->s.next_in = (Bytef *)p;
        z->s.avail_in = piece;
        if (!inflate_input(z, out, err)) {
            z->failed = true;
            return false;
        }
        p += piece - z->s.avail_in;
        n -= piece - z->s.avail_in;
    }
    z->s.next_in = NULL;
    z->s.avail_in = 0;
    return true;
}

bool api_gunzip_finish(struct api_gunzip *z, struct api_error *err)
{
    if (z->failed)
        return api_fail(err, API_CODE_MALFORMED_ENCODING,
                        "byte %zu: the body's decoding has already failed", api_gunzip_consumed(z));
    if (!z->member_done && api_gunzip_consumed(z) == 0)
        return api_fail(err, API_CODE_MALFORMED_ENCODING, "the compressed body is empty");
    if (!z->member_done)
        return api_fail(err, API_CODE_MALFORMED_ENCODING,
                        "byte %zu: the compressed body ends early", api_gunzip_consumed(z));
    return true;
}

void api_gunzip_free(struct api_gunzip *z)
{
    if (!z)
        return;
    inflateEnd(&z->s);
    free(z);
}

bool api_gzip_compress(const void *data, size_t n, int level, struct api_buf *out,
                       struct api_error *err)
{
    z_stream s;
    memset(&s, 0, sizeof s);
    bool huffman = level == API_GZIP_HUFFMAN;
    int rc = deflateInit2(&s, huffman ? 1 : level, Z_DEFLATED, 15 + 16, 8,
                          huffman ? Z_HUFFMAN_ONLY : Z_DEFAULT_STRATEGY);
    if (rc == Z_MEM_ERROR)
        return api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory starting the gzip compressor");
    if (rc != Z_OK)
        return api_fail(err, API_CODE_INTERNAL, "deflateInit2 failed (level %d)", level);
    bool ok = false;
    const unsigned char *p = data;
    size_t left = n;
    /* deflateBound: one pass, one allocation, for any input. */
    if (!api_buf_reserve(out, (size_t)deflateBound(&s, (uLong)n) + 64)) {
        api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory compressing the response");
        goto cleanup_stream;
    }
    for (rc = Z_OK; rc != Z_STREAM_END;) {
        if (s.avail_in == 0 && left > 0) {
            s.next_in = (Bytef *)p;
            s.avail_in = left < PIECE ? (uInt)left : PIECE;
            p += s.avail_in;
            left -= s.avail_in;
        }
        if (!api_buf_reserve(out, CHUNK)) {
            api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory compressing the response");
            goto cleanup_stream;
        }
        size_t room = out->cap - out->len - 1;
        uInt avail = room < PIECE ? (uInt)room : PIECE;
        s.next_out = (Bytef *)(out->data + out->len);
        s.avail_out = avail;
        rc = deflate(&s, left == 0 ? Z_FINISH : Z_NO_FLUSH);
        out->len += avail - s.avail_out;
        out->data[out->len] = '\0';
        if (rc == Z_STREAM_ERROR) {
            api_fail(err, API_CODE_INTERNAL, "deflate failed");
            goto cleanup_stream;
        }
    }
    ok = true;
cleanup_stream:
    deflateEnd(&s);
    return ok;
}

bool api_gzip_compressible(const char *ctype)
{
    return ctype && strncasecmp(ctype, "image/png", 9) != 0;
}

bool api_gzip_worthwhile(const char *ctype, size_t len)
{
    return api_gzip_compressible(ctype) && len >= API_GZIP_MIN_ANSWER;
}

bool api_gzip_body(struct api_buf *body)
{
    struct api_buf gz;
    struct api_error err;
    api_buf_init(&gz);
    /* A document of digits compresses to about 40%: room for half at once. */
    if (!api_buf_reserve(&gz, body->len / 2 + 64) ||
        !api_gzip_compress(body->data, body->len, API_GZIP_RESPONSE_LEVEL, &gz, &err)) {
        api_buf_free(&gz);
        return false;
    }
    api_buf_free(body);
    *body = gz;
    return true;
}

/*
 * gzip.h -- HTTP content codings (RFC 9110 §8.4.1) for request and response
 * bodies, with zlib: a streaming decoder that holds the decompressed size
 * to a limit, and gzip compression of a response buffer.
 *
 * Accepted request codings: "gzip" (and its alias "x-gzip"), RFC 1952,
 * one member or several concatenated (as `cat a.gz b.gz` makes; RFC 1952
 * §2.2, gunzip reads them as one stream); "deflate", the zlib format of
 * RFC 1950 as RFC 9110 §8.4.1.2 defines it (not raw RFC 1951 deflate);
 * "identity". Anything after the last gzip member that is not a member,
 * trailing zeros included, is an error; so is anything after the zlib
 * stream. Stacked codings ("gzip, gzip") are refused.
 */
#ifndef API_GZIP_H
#define API_GZIP_H

#include <stdbool.h>
#include <stddef.h>

#include "api/buf.h"
#include "api/error.h"

enum api_encoding { API_ENCODING_IDENTITY = 0, API_ENCODING_GZIP, API_ENCODING_DEFLATE };

/* Reads a Content-Encoding header value (NULL or blank: identity; names
 * case-insensitive, surrounding blanks ignored). Unknown or stacked
 * codings: false with API_CODE_UNSUPPORTED_MEDIA (415, RFC 9110 §15.5.16). */
bool api_encoding_parse(const char *value, enum api_encoding *out, struct api_error *err);

/* True when an Accept-Encoding header value (NULL: none) accepts gzip:
 * "gzip" or "x-gzip" or "*" with q > 0, and gzip not refused by q=0. */
bool api_accepts_gzip(const char *accept_encoding);

/* A streaming decoder: fed the body piece by piece as it arrives, appends
 * the decoded bytes to out, never more than limit of them in all. It keeps
 * no compressed bytes between calls (zlib's 32 KiB window and state, about
 * 45 KiB, are all it holds). */
struct api_gunzip;

/* A decoder for enc (gzip or deflate) whose output may not pass limit
 * bytes. NULL when out of memory (err: API_CODE_OUT_OF_MEMORY, 503). */
struct api_gunzip *api_gunzip_new(enum api_encoding enc, size_t limit, struct api_error *err);

/* Decodes the next n bytes of the body, appending to out (the same buffer
 * at every call; it stays NUL-terminated). False on:
 *   API_CODE_BODY_TOO_LARGE   the output would pass the limit (a zip bomb:
 *                             decoding stops at limit + 1 bytes; answer 413)
 *   API_CODE_MALFORMED_ENCODING  a corrupt stream, or trailing bytes that
 *                             are not a gzip member; the detail names the
 *                             byte offset in the compressed body
 *   API_CODE_OUT_OF_MEMORY    out of memory (503)
 * After a false return the decoder refuses further input. */
bool api_gunzip_feed(struct api_gunzip *z, const void *data, size_t n, struct api_buf *out,
                     struct api_error *err);

/* At the end of the body: false (API_CODE_MALFORMED_ENCODING, naming the
 * offset) if the stream is incomplete or empty. */
bool api_gunzip_finish(struct api_gunzip *z, struct api_error *err);

/* Bytes decoded so far, and compressed bytes consumed so far. */
size_t api_gunzip_decoded(const struct api_gunzip *z);
size_t api_gunzip_consumed(const struct api_gunzip *z);

void api_gunzip_free(struct api_gunzip *z); /* NULL-safe */

/* Compression levels: 1..9 are zlib's; API_GZIP_HUFFMAN (0, not zlib's
 * "stored") is Huffman coding without string matching (Z_HUFFMAN_ONLY).
 * A result document is mostly the digits of doubles, where string matches
 * are rare: Huffman-only compresses it as well as level 1 in 60-75% of the
 * time (docs/codecs.md), so it is the level for responses. */
#define API_GZIP_HUFFMAN        0
#define API_GZIP_RESPONSE_LEVEL API_GZIP_HUFFMAN

/* Whether an answer of media type ctype and len bytes is worth
 * compressing: not PNG (compressed already) and at least
 * API_GZIP_MIN_ANSWER bytes (a smaller one would gain a few bytes, or lose). */
#define API_GZIP_MIN_ANSWER 512
bool api_gzip_worthwhile(const char *ctype, size_t len);
/* Whether the Content-Encoding of an answer of media type ctype depends
 * on Accept-Encoding (the answer then carries Vary: Accept-Encoding). */
bool api_gzip_compressible(const char *ctype);

/* Replaces body by its gzip compression at API_GZIP_RESPONSE_LEVEL; false
 * (body unchanged) when out of memory. */
bool api_gzip_body(struct api_buf *body);

/* Appends data[0..n) gzip-compressed (one RFC 1952 member) at level to out.
 * False when out of memory (API_CODE_OUT_OF_MEMORY; out is then partial). */
bool api_gzip_compress(const void *data, size_t n, int level, struct api_buf *out,
                       struct api_error *err);

#endif

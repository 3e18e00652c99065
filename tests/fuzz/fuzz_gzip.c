/*
 * fuzz_gzip.c -- libFuzzer entry point for the streaming body decoder
 * (api/gzip.c). The first byte picks the coding (bit 0: gzip or deflate)
 * and the piece size (the rest: 1..128 bytes, as an HTTP body may arrive);
 * the limit is 64 KiB (small, so that bombs cost little time per run).
 * Whatever decodes must compress and decode back to the same bytes. Not
 * built by default.
 *
 * Build and run (from the repository root):
 *   clang -std=c11 -D_POSIX_C_SOURCE=200809L -g -O1 -I. -I/usr/include/suitesparse \
 *       -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
 *       tests/fuzz/fuzz_gzip.c api/[a-z]*.c core/[a-z]*.c \
 *       -lcjson -lcairo -lz -lcholmod -lumfpack -lklu -lbtf -lamd -lcolamd -lsuitesparseconfig \
 *       -lm -lpthread \
 *       -o /tmp/fuzz_gzip
 *   mkdir -p /tmp/gzip_corpus && for f in tests/data/gzip_*.gz; do \
 *       (printf '\040'; cat "$f") > /tmp/gzip_corpus/$(basename "$f"); done
 *   /tmp/fuzz_gzip -max_len=65536 /tmp/gzip_corpus
 */
#include "api/gzip.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define LIMIT (1u << 16)

static bool decode(enum api_encoding enc, const uint8_t *p, size_t n, size_t step,
                   struct api_buf *out, struct api_error *err)
{
    struct api_gunzip *z = api_gunzip_new(enc, LIMIT, err);
    if (!z)
        return false;
    bool ok = true;
    for (size_t at = 0; ok && at < n; at += step)
        ok = api_gunzip_feed(z, p + at, n - at < step ? n - at : step, out, err);
    ok = ok && api_gunzip_finish(z, err);
    if (api_gunzip_decoded(z) > LIMIT + 1 || out->len != api_gunzip_decoded(z))
        __builtin_trap(); /* never past the limit, and every decoded byte in out */
    api_gunzip_free(z);
    return ok;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    enum api_encoding enc = data[0] & 1 ? API_ENCODING_DEFLATE : API_ENCODING_GZIP;
    size_t step = (size_t)(data[0] >> 1) + 1;
    struct api_buf out, gz, again;
    struct api_error err;
    api_buf_init(&out);
    api_buf_init(&gz);
    api_buf_init(&again);
    if (decode(enc, data + 1, size - 1, step, &out, &err)) {
        if (api_gzip_compress(out.data ? out.data : "", out.len, 1, &gz, &err) &&
            (!decode(API_ENCODING_GZIP, (const uint8_t *)gz.data, gz.len, 4096, &again, &err) ||
             again.len != out.len || (out.len && memcmp(again.data, out.data, out.len) != 0)))
            __builtin_trap(); /* compress then decode gives the bytes back */
    } else if (err.detail[0] == '\0') {
        __builtin_trap();
    }
    api_buf_free(&out);
    api_buf_free(&gz);
    api_buf_free(&again);
    return 0;
}

/*
 * gzip_bench.c -- gzip of a result document: time and ratio per zlib level,
 * and the streaming decoder's time.
 *
 *   gzip_bench [FILE] [RUNS]
 *
 * Without FILE, the document is api_result_json of a synthetic 1M-vertex
 * result with a 256x256 grid (tests/support/result_gen.h); with FILE, its
 * bytes (e.g. a real --out-json document). For Huffman-only and levels 1,
 * 2, 3, 6 and 9 it
 * prints the median CPU time of api_gzip_compress, the MB/s, the compressed
 * size and the ratio; then the median time of api_gunzip_feed over the
 * response level's output in 64 KiB pieces (as an HTTP body arrives).
 */
#include "api/gzip.h"
#include "api/result_json.h"
#include "tests/support/bench_clock.h"
#include "tests/support/result_gen.h"
#include "tests/support/testlib.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static bool load_document(const char *path, struct api_buf *doc)
{
    api_buf_init(doc);
    if (path) {
        size_t len;
        char *text = test_read_file(path, &len);
        if (!text) {
            fprintf(stderr, "gzip_bench: cannot read %s\n", path);
            return false;
        }
        api_buf_append(doc, text, len);
        free(text);
    } else {
        struct ap_result r;
        if (test_result_synthetic(1000000, 256, 256, 3, &r) != 0)
            return false;
        api_result_json(&(struct api_document){.res = &r}, doc);
        test_result_synthetic_free(&r);
    }
    return !doc->failed;
}

static double time_gunzip(const struct api_buf *gz, size_t expect, int runs)
{
    double t[32];
    for (int k = 0; k < runs; k++) {
        struct api_buf out;
        struct api_error e;
        api_buf_init(&out);
        double t0 = bench_cpu_ms();
        struct api_gunzip *z = api_gunzip_new(API_ENCODING_GZIP, expect, &e);
        bool ok = z != NULL;
        for (size_t at = 0; ok && at < gz->len; at += 65536)
            ok = api_gunzip_feed(z, gz->data + at, gz->len - at < 65536 ? gz->len - at : 65536,
                                 &out, &e);
        ok = ok && api_gunzip_finish(z, &e);
        t[k] = bench_cpu_ms() - t0;
        if (!ok || out.len != expect)
            fprintf(stderr, "gzip_bench: decode failed: %s\n", ok ? "length" : e.detail);
        api_gunzip_free(z);
        api_buf_free(&out);
    }
    return bench_median(t, runs);
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 && strcmp(argv[1], "-") != 0 ? argv[1] : NULL;
    int runs = argc > 2 ? atoi(argv[2]) : 5;
    if (runs < 1 || runs > 32)
        runs = 5;
    struct api_buf doc, response_gz;
    if (!load_document(path, &doc))
        return 1;
    api_buf_init(&response_gz);
    printf("document: %s, %.1f MB; median CPU time of %d runs\n",
           path ? path : "synthetic 1M vertices + 256x256 grid", (double)doc.len / 1e6, runs);
    printf("%-7s %10s %10s %12s %8s\n", "level", "ms", "MB/s", "gzip MB", "ratio");
    static const int levels[] = {API_GZIP_HUFFMAN, 1, 2, 3, 6, 9};
    for (size_t i = 0; i < sizeof levels / sizeof levels[0]; i++) {
        double t[32];
        size_t size = 0;
        for (int k = 0; k < runs; k++) {
            struct api_buf gz;
            struct api_error e;
            api_buf_init(&gz);
            double t0 = bench_cpu_ms();
            if (!api_gzip_compress(doc.data, doc.len, levels[i], &gz, &e))
                fprintf(stderr, "gzip_bench: %s\n", e.detail);
            t[k] = bench_cpu_ms() - t0;
            size = gz.len;
            if (levels[i] == API_GZIP_RESPONSE_LEVEL && k == 0)
                response_gz = gz;
            else
                api_buf_free(&gz);
        }
        double ms = bench_median(t, runs);
        char name[16];
        if (levels[i] == API_GZIP_HUFFMAN)
            snprintf(name, sizeof name, "huffman");
        else
            snprintf(name, sizeof name, "%d", levels[i]);
        printf("%-7s %10.1f %10.1f %12.2f %8.2f\n", name, ms, (double)doc.len / 1e3 / ms,
               (double)size / 1e6, (double)doc.len / (double)size);
    }
    double ms = time_gunzip(&response_gz, doc.len, runs);
    printf("gunzip of the response level in 64 KiB pieces: %.1f ms (%.1f MB/s of output)\n", ms,
           (double)doc.len / 1e3 / ms);
    api_buf_free(&response_gz);
    api_buf_free(&doc);
    return 0;
}

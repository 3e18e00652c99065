/*
 * fuzz_ply.c -- libFuzzer entry point for the PLY reader, and its writer's
 * round trip: whatever the reader accepts, written as binary PLY, reads
 * back bit for bit. Not built by default.
 *
 * Build and run (from the repository root):
 *   clang -std=c11 -D_POSIX_C_SOURCE=200809L -g -O1 -I. -I/usr/include/suitesparse \
 *       -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
 *       tests/fuzz/fuzz_ply.c api/[a-z]*.c core/[a-z]*.c \
 *       -lcjson -lcairo -lz -lcholmod -lumfpack -lklu -lbtf -lamd -lcolamd -lsuitesparseconfig \
 *       -lm -lpthread \
 *       -o /tmp/fuzz_ply
 *   mkdir -p /tmp/ply_corpus && cp tests/data/ply_*.ply /tmp/ply_corpus/
 *   /tmp/fuzz_ply -max_len=65536 -dict=tests/fuzz/ply.dict /tmp/ply_corpus
 */
#include "api/mesh_io.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check_round_trip(const struct api_mesh *m)
{
    double *uv = calloc(2 * (size_t)m->nv + 1, sizeof(double));
    if (!uv)
        return;
    struct ap_mesh view = api_mesh_view(m);
    struct api_buf b;
    struct api_mesh back = {0, 0, NULL, NULL};
    struct api_error err;
    api_buf_init(&b);
    api_ply_write_uv(&view, uv, API_PLY_BINARY_LE, &b);
    if (!b.failed) {
        /* (An empty array may be NULL: memcmp only on non-empty ones.) */
        if (!api_mesh_read_ply(b.data, b.len, &back, &err) || back.nv != m->nv ||
            back.nf != m->nf ||
            (m->nv && memcmp(back.xyz, m->xyz, sizeof(double) * 3 * (size_t)m->nv) != 0) ||
            (m->nf && memcmp(back.tri, m->tri, sizeof(int) * 3 * (size_t)m->nf) != 0))
            __builtin_trap(); /* the writer's output must read back unchanged */
        api_mesh_free(&back);
    }
    api_buf_free(&b);
    free(uv);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* An exact-size copy with no terminator, so overreads are caught. */
    char *text = malloc(size ? size : 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    struct api_mesh m = {0, 0, NULL, NULL};
    struct api_error err;
    if (api_mesh_read_ply(text, size, &m, &err)) {
        if (m.nv < 100000)
            check_round_trip(&m);
        api_mesh_free(&m);
    } else if (err.detail[0] == '\0') {
        __builtin_trap(); /* every failure says why */
    }
    free(text);
    return 0;
}

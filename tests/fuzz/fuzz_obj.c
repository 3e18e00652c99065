/*
 * fuzz_obj.c -- libFuzzer entry point for the mesh readers (OBJ, OFF, JSON,
 * dispatched by content) and the direction reader. Not built by default.
 *
 * Build and run (from the repository root):
 *   clang -std=c11 -D_POSIX_C_SOURCE=200809L -g -O1 -I. -I/usr/include/suitesparse \
 *       -fsanitize=fuzzer,address,undefined tests/fuzz/fuzz_obj.c api/[a-z]*.c core/[a-z]*.c \
 *       -lcjson -lcairo -lz -lcholmod -lumfpack -lklu -lbtf -lamd -lcolamd -lsuitesparseconfig \
 *       -lm -lpthread \
 *       -o /tmp/fuzz_obj
 *   /tmp/fuzz_obj -max_len=65536 tests/data
 */
#include "api/mesh_io.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* The readers take (text, len) and must not read past len: give them an
     * exact-size copy with no terminator so the sanitizer sees overreads. */
    char *text = malloc(size ? size : 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    struct api_mesh m = {0, 0, NULL, NULL};
    struct api_error err;
    if (api_mesh_read_any(text, size, &m, &err)) {
        double *d = NULL;
        if (api_directions_read(text, size, m.nf, &d, &err))
            free(d);
        api_mesh_free(&m);
    }
    api_mesh_read_obj(text, size, &m, &err) ? api_mesh_free(&m) : (void)0;
    api_mesh_read_off(text, size, &m, &err) ? api_mesh_free(&m) : (void)0;
    free(text);
    return 0;
}

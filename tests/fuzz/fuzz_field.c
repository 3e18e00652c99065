/*
 * fuzz_field.c -- libFuzzer entry point for the field inputs: the generator
 * spec parser and the sparse direction reader. Not built by default.
 *
 * Build and run (from the repository root):
 *   clang -std=c11 -D_POSIX_C_SOURCE=200809L -g -O1 -I. \
 *       -fsanitize=fuzzer,address,undefined tests/fuzz/fuzz_field.c api/field_spec.c \
 *       api/directions_sparse.c api/text_scan.c api/json.c api/error.c api/buf.c core/status.c \
 *       -lcjson -lm -o /tmp/fuzz_field
 *   /tmp/fuzz_field -max_len=4096
 */
#include "api/directions_sparse.h"
#include "api/field_spec.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1); /* the spec is a C string; the reader gets (text, len) */
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    struct ap_field_spec spec;
    struct api_error err;
    api_field_spec_parse(text, &spec, &err);
    double *d = NULL;
    unsigned char *g = NULL;
    int nf = size > 0 ? data[0] % 16 : 0;
    if (api_directions_read_sparse(text, size, nf, &d, &g, &err)) {
        free(d);
        free(g);
    }
    free(text);
    return 0;
}

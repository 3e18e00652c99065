/*
 * fuzz_request.c -- libFuzzer entry point for request parsing: the JSON body
 * (api_request_from_json + api_request_finish with limits) and the text
 * parameter parser (the input split at the first '=' into name and value).
 * Not built by default.
 *
 * Build and run (from the repository root):
 *   clang -std=c11 -D_POSIX_C_SOURCE=200809L -g -O1 -I. -I/usr/include/suitesparse \
 *       -fsanitize=fuzzer,address,undefined tests/fuzz/fuzz_request.c api/[a-z]*.c core/[a-z]*.c \
 *       -lcjson -lcairo -lz -lcholmod -lumfpack -lklu -lbtf -lamd -lcolamd -lsuitesparseconfig \
 *       -lm -lpthread \
 *       -o /tmp/fuzz_request
 *   /tmp/fuzz_request -max_len=65536
 */
#include "api/request.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    struct api_request r;
    struct api_error err;
    struct api_limits lim = {100000, 1024, 1024};
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';

    api_request_init(&r);
    if (api_request_from_json(&r, text, size, &err))
        api_request_finish(&r, &lim, &err);
    api_request_free(&r);

    char *eq = memchr(text, '=', size);
    if (eq) {
        *eq = '\0';
        api_request_init(&r);
        api_request_set_param(&r, text, eq + 1, API_IN_QUERY, &err);
        api_request_free(&r);
    }
    free(text);
    return 0;
}

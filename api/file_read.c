/*
 * file_read.c -- the one I/O helper of api/: a whole file, or stdin for
 * "-", into a NUL-terminated buffer. Used by the CLI only.
 */
#include "api/mesh_io.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

bool api_read_file(const char *path, char **data, size_t *len, struct api_error *err)
{
    bool is_stdin = strcmp(path, "-") == 0;
    FILE *f = is_stdin ? stdin : fopen(path, "rb");
    if (!f)
        return api_fail(err, API_CODE_NOT_FOUND, "cannot open %s: %s", path, strerror(errno));
    size_t cap = 1 << 16, n = 0;
    if (!is_stdin && fseek(f, 0, SEEK_END) == 0) {
        long size = ftell(f);
        if (size >= 0)
            cap = (size_t)size + 1;
        rewind(f);
    }
    char *buf = malloc(cap);
    if (!buf) {
        api_fail(err, API_CODE_INTERNAL, "out of memory reading %s", path);
        goto cleanup_file;
    }
    for (;;) {
        if (n + 1 >= cap) {
            char *p = realloc(buf, cap * 2);
            if (!p) {
                api_fail(err, API_CODE_INTERNAL, "out of memory reading %s", path);
                goto cleanup_buf;
            }
            buf = p;
            cap *= 2;
        }
        size_t got = fread(buf + n, 1, cap - 1 - n, f);
        n += got;
        if (got == 0)
            break;
    }
    if (ferror(f)) {
        api_fail(err, API_CODE_NOT_FOUND, "cannot read %s: %s", path, strerror(errno));
        goto cleanup_buf;
    }
    buf[n] = '\0';
    if (!is_stdin)
        fclose(f);
    *data = buf;
    *len = n;
    return true;
cleanup_buf:
    free(buf);
cleanup_file:
    if (!is_stdin)
        fclose(f);
    return false;
}

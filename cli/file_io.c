/*
 * file_io.c -- see file_io.h.
 */
#include "cli/file_io.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The size to start with: the file's, when it can be told. */
static size_t initial_capacity(FILE *f, bool is_stdin)
{
    size_t cap = 1 << 16;
    if (!is_stdin && fseek(f, 0, SEEK_END) == 0) {
        long size = ftell(f);
        if (size >= 0)
            cap = (size_t)size + 1;
        rewind(f);
    }
    return cap;
}

static bool read_all(FILE *f, char **buf, size_t cap, size_t *n, const char *path,
                     struct api_error *err)
{
    for (;;) {
        if (*n + 1 >= cap) {
            char *p = cap < ((size_t)-1) / 2 ? realloc(*buf, cap * 2) : NULL;
            if (!p)
                return api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory reading %s", path);
            *buf = p;
            cap *= 2;
        }
        size_t got = fread(*buf + *n, 1, cap - 1 - *n, f);
        *n += got;
        if (got == 0)
            break;
    }
    if (ferror(f))
        return api_fail(err, API_CODE_FILE_UNREADABLE, "cannot read %s: %s", path, strerror(errno));
    (*buf)[*n] = '\0';
    return true;
}

bool cli_read_file(const char *path, char **data, size_t *len, struct api_error *err)
{
    bool is_stdin = strcmp(path, "-") == 0;
    FILE *f = is_stdin ? stdin : fopen(path, "rb");
    if (!f)
        return api_fail(err, API_CODE_FILE_UNREADABLE, "cannot open %s: %s", path, strerror(errno));
    size_t cap = initial_capacity(f, is_stdin), n = 0;
    char *buf = malloc(cap);
    bool ok = buf ? read_all(f, &buf, cap, &n, path, err)
                  : api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory reading %s", path);
    if (!is_stdin)
        fclose(f);
    if (!ok) {
        free(buf);
        return false;
    }
    *data = buf;
    *len = n;
    return true;
}

bool cli_write_file(const char *path, const struct api_buf *b, struct api_error *err)
{
    if (b->failed)
        return api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory writing %s", path);
    bool is_stdout = strcmp(path, "-") == 0;
    FILE *f = is_stdout ? stdout : fopen(path, "wb");
    if (!f)
        return api_fail(err, API_CODE_FILE_UNWRITABLE, "cannot write %s: %s", path,
                        strerror(errno));
    bool ok = fwrite(b->data ? b->data : "", 1, b->len, f) == b->len;
    ok = (is_stdout ? fflush(f) == 0 : fclose(f) == 0) && ok;
    if (!ok)
        return api_fail(err, API_CODE_FILE_UNWRITABLE, "cannot write %s: %s", path,
                        strerror(errno));
    return true;
}

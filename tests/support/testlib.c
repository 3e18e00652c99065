/*
 * testlib.c -- see testlib.h.
 */
#include "tests/support/testlib.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int current_failures;

void test_fail_at(const char *file, int line, const char *cond, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "#   %s:%d: check failed: %s: ", file, line, cond);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    current_failures++;
}

int test_main(int argc, char **argv, const struct test_case *cases, int ncases)
{
    int passed = 0, failed = 0, n = 0;
    setvbuf(stdout, NULL, _IOLBF, 0);
    for (int i = 0; i < ncases; i++) {
        if (argc > 1 && !strstr(cases[i].name, argv[1]))
            continue;
        current_failures = 0;
        cases[i].fn();
        fflush(stderr);
        n++;
        if (current_failures == 0) {
            printf("ok %d - %s\n", n, cases[i].name);
            passed++;
        } else {
            printf("not ok %d - %s\n", n, cases[i].name);
            failed++;
        }
    }
    printf("%d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}

const char *test_meshes_dir(void)
{
    const char *d = getenv("AP_MESHES");
    return d && *d ? d : "../shared/meshes";
}

const char *test_build_dir(void)
{
    const char *d = getenv("BUILD");
    return d && *d ? d : "build";
}

char *test_read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        n += fread(buf + n, 1, cap - 1 - n, f);
        if (n + 1 < cap)
            break;
        char *p = realloc(buf, cap *= 2);
        if (!p)
            free(buf);
        buf = p;
    }
    fclose(f);
    if (buf) {
        buf[n] = '\0';
        if (len)
            *len = n;
    }
    return buf;
}

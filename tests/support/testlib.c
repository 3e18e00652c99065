/*
 * testlib.c -- see testlib.h.
 */
#include "tests/support/testlib.h"

#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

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

#define MESHES_SUBDIR "tests/data/meshes"

static bool is_dir(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 && S_ISDIR(sb.st_mode);
}

/* Walks up from the directory of the running binary (build/tests/test_x,
 * build/check/tests/test_x, ...) to the first ancestor holding the meshes. */
static bool meshes_above_binary(char *out, size_t size)
{
    char exe[PATH_MAX], dir[PATH_MAX + sizeof MESHES_SUBDIR];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0)
        return false;
    exe[n] = '\0';
    for (char *slash = strrchr(exe, '/'); slash; slash = strrchr(exe, '/')) {
        *slash = '\0';
        snprintf(dir, sizeof dir, "%s/%s", exe, MESHES_SUBDIR);
        if (is_dir(dir) && strlen(dir) < size) {
            memcpy(out, dir, strlen(dir) + 1);
            return true;
        }
    }
    return false;
}

const char *test_meshes_dir(void)
{
    static char found[PATH_MAX];
    const char *d = getenv("AP_MESHES");

    if (d && *d)
        return d;
    if (is_dir(MESHES_SUBDIR)) /* tests/run.sh runs from the repository root */
        return MESHES_SUBDIR;
    if (found[0] || meshes_above_binary(found, sizeof found))
        return found;
#ifdef AP_SOURCE_DIR
    if (is_dir(AP_SOURCE_DIR "/" MESHES_SUBDIR))
        return AP_SOURCE_DIR "/" MESHES_SUBDIR;
#endif
    return MESHES_SUBDIR; /* missing: the callers' messages name this path */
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

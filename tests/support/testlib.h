/*
 * testlib.h -- the tiny harness every test program uses: a table of
 * {name, fn}, 'ok N - name' / 'not ok N - name' lines, and a final
 * 'N passed, M failed' line (tests/run.sh sums those).
 */
#ifndef TESTLIB_H
#define TESTLIB_H

#include <stdbool.h>
#include <stddef.h>

struct test_case {
    const char *name; /* the property checked */
    void (*fn)(void);
};

/* Inside a test: records a failed check (with file:line and message) and
 * keeps going; the test fails if any check failed. */
#define CHECK(cond, ...)                                                                           \
    do {                                                                                           \
        if (!(cond))                                                                               \
            test_fail_at(__FILE__, __LINE__, #cond, __VA_ARGS__);                                  \
    } while (0)

void test_fail_at(const char *file, int line, const char *cond, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* Runs the table; returns the process exit status. argv[1], if given, runs
 * only tests whose name contains it. */
int test_main(int argc, char **argv, const struct test_case *cases, int ncases);

/* The real test meshes: $AP_MESHES if set, else the repository's
 * tests/data/meshes, found from the working directory, then upwards from the
 * test binary, then at the source path compiled in (AP_SOURCE_DIR). */
const char *test_meshes_dir(void);
/* A whole file as a new NUL-terminated buffer (free it), or NULL. */
char *test_read_file(const char *path, size_t *len);
/* The repository root's build directory ($BUILD or "build"). */
const char *test_build_dir(void);

#endif

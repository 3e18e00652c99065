/*
 * test_cli.c -- build/anisoparam end to end: a shared mesh round trip
 * through --out-json and --out-obj (the OBJ's vt lines are the JSON's uv,
 * every uv in the unit square), stdin input, and the exit statuses: 2 for a
 * usage error, 1 for bad input, each with exactly one line on stderr.
 */
#include "api/mesh_io.h"
#include "tests/support/testlib.h"

#include <cjson/cJSON.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

static char tmpdir[256];
static char exe[512];

static void setup(void)
{
    if (tmpdir[0])
        return;
    snprintf(tmpdir, sizeof tmpdir, "/tmp/anisoparam-cli-XXXXXX");
    if (!mkdtemp(tmpdir))
        tmpdir[0] = '\0';
    snprintf(exe, sizeof exe, "%s/anisoparam", test_build_dir());
}

static const char *tmp(const char *name)
{
    static char paths[8][320];
    static int k;
    char *p = paths[k++ % 8];
    snprintf(p, 320, "%s/%s", tmpdir, name);
    return p;
}

/* Runs the CLI with args (NULL-terminated), stdin from in (or /dev/null),
 * stdout and stderr into files; returns the exit status or -1. */
static int run(const char *const *args, const char *in, const char *out, const char *err)
{
    const char *argv[32];
    int n = 0;
    argv[n++] = exe;
    for (; args[n - 1] && n < 31; n++)
        argv[n] = args[n - 1];
    argv[n] = NULL;
    pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        int fi = open(in ? in : "/dev/null", O_RDONLY);
        int fo = open(out, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int fe = open(err, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fi < 0 || fo < 0 || fe < 0)
            _exit(127);
        dup2(fi, 0);
        dup2(fo, 1);
        dup2(fe, 2);
        execv(exe, (char *const *)argv);
        _exit(127);
    }
    int status;
    if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status))
        return -1;
    return WEXITSTATUS(status);
}

static char *slurp(const char *path, size_t *len)
{
    return test_read_file(path, len);
}

static int count_lines(const char *path)
{
    char *t = slurp(path, NULL);
    int n = 0;
    for (const char *p = t; p && *p; p++)
        n += *p == '\n';
    free(t);
    return n;
}

static const char *nefertiti(void)
{
    static char p[512];
    snprintf(p, sizeof p, "%s/nefertiti.obj", test_meshes_dir());
    return p;
}

static void test_round_trip(void)
{
    setup();
    const char *json = tmp("out.json"), *obj = tmp("out.obj");
    const char *args[] = {"--out-json", json, "--out-obj", obj, nefertiti(), NULL};
    int rc = run(args, NULL, tmp("stdout"), tmp("stderr"));
    CHECK(rc == 0, "exit %d", rc);
    CHECK(count_lines(tmp("stderr")) == 0, "quiet on success");
    if (rc != 0)
        return;
    /* The input's size, from the input itself. */
    size_t ilen;
    char *itext = slurp(nefertiti(), &ilen);
    struct api_mesh in = {0, 0, NULL, NULL};
    struct api_error e;
    CHECK(itext && api_mesh_read_obj(itext, ilen, &in, &e), "read input");
    free(itext);

    char *jt = slurp(json, NULL);
    cJSON *j = jt ? cJSON_Parse(jt) : NULL;
    free(jt);
    CHECK(j != NULL, "JSON parses");
    const cJSON *uv = j ? cJSON_GetObjectItem(j, "uv") : NULL;
    CHECK(cJSON_IsArray(uv) && cJSON_GetArraySize(uv) == in.nv, "uv has V = %d entries", in.nv);
    double *u = calloc((size_t)in.nv * 2 + 2, sizeof(double));
    int i = 0;
    for (const cJSON *p = uv ? uv->child : NULL; p && i < in.nv; p = p->next, i++) {
        u[2 * i] = cJSON_GetArrayItem(p, 0)->valuedouble;
        u[2 * i + 1] = cJSON_GetArrayItem(p, 1)->valuedouble;
        CHECK(u[2 * i] >= 0 && u[2 * i] <= 1 && u[2 * i + 1] >= 0 && u[2 * i + 1] <= 1,
              "uv[%d] = (%g, %g) in the unit square", i, u[2 * i], u[2 * i + 1]);
    }
    /* The OBJ: V vt lines equal to the JSON's uv, F faces. */
    char *ot = slurp(obj, NULL);
    int nvt = 0, nfl = 0, nvl = 0;
    for (char *line = ot; line && *line;) {
        char *nl = strchr(line, '\n');
        if (strncmp(line, "vt ", 3) == 0) {
            char *end;
            double a = strtod(line + 3, &end), b = strtod(end, NULL);
            if (nvt < in.nv)
                CHECK(fabs(a - u[2 * nvt]) <= 1e-12 && fabs(b - u[2 * nvt + 1]) <= 1e-12,
                      "vt %d = JSON uv", nvt);
            nvt++;
        } else if (strncmp(line, "v ", 2) == 0) {
            nvl++;
        } else if (strncmp(line, "f ", 2) == 0) {
            nfl++;
        }
        line = nl ? nl + 1 : NULL;
    }
    CHECK(nvt == in.nv && nvl == in.nv, "%d vt and %d v lines for V = %d", nvt, nvl, in.nv);
    CHECK(nfl == in.nf, "%d f lines for F = %d", nfl, in.nf);
    free(ot);
    free(u);
    cJSON_Delete(j);
    api_mesh_free(&in);
}

static void test_stdin_and_grid(void)
{
    setup();
    const char *args[] = {"--grid", "8x9", "--out-grid-obj", tmp("grid.obj"), "--per-vertex",
                          "-",      NULL};
    int rc = run(args, nefertiti(), tmp("stdin.json"), tmp("stderr"));
    CHECK(rc == 0, "exit %d reading stdin", rc);
    char *jt = slurp(tmp("stdin.json"), NULL);
    cJSON *j = jt ? cJSON_Parse(jt) : NULL;
    CHECK(j != NULL, "JSON on stdout");
    const cJSON *g = j ? cJSON_GetObjectItem(j, "grid") : NULL;
    CHECK(g && cJSON_GetObjectItem(g, "rows") && cJSON_GetObjectItem(g, "rows")->valueint == 8,
          "grid in the document");
    CHECK(j && cJSON_GetObjectItem(cJSON_GetObjectItem(j, "beta_max"), "per_vertex"),
          "--per-vertex arrays");
    char *gt = slurp(tmp("grid.obj"), NULL);
    int nv = 0, nf = 0;
    for (const char *p = gt; p && *p; p = strchr(p, '\n') ? strchr(p, '\n') + 1 : "") {
        nv += strncmp(p, "v ", 2) == 0;
        nf += strncmp(p, "f ", 2) == 0;
    }
    CHECK(nv == 72 && nf == 7 * 8, "grid OBJ: %d vertices, %d quads", nv, nf);
    free(gt);
    free(jt);
    cJSON_Delete(j);
}

struct fail_case {
    const char *args[8];
    int rc;
    const char *code; /* must appear in the stderr line, or NULL */
};

static void test_failures(void)
{
    setup();
    static char dirs[320];
    snprintf(dirs, sizeof dirs, "%s", tmp("dirs.txt"));
    FILE *f = fopen(dirs, "w");
    if (f) {
        fputs("1 0 0\n0 1 0\n", f);
        fclose(f);
    }
    const char *mesh = nefertiti();
    const struct fail_case cases[] = {
        {{"--bogus", mesh, NULL}, 2, "usage"},
        {{mesh, "--beta", NULL}, 2, "usage"},
        {{"--beta", "-1", mesh, NULL}, 2, "bad_parameter"},
        {{"--scheme", "nope", mesh, NULL}, 2, "bad_parameter"},
        {{"--grid", "1x4", mesh, NULL}, 2, "bad_parameter"},
        {{"--out-grid-obj", "/dev/null", mesh, NULL}, 2, "usage"},
        {{NULL}, 2, "usage"},
        {{mesh, mesh, NULL}, 2, "usage"},
        {{"tests/data/no-such-mesh.obj", NULL}, 1, NULL},
        {{"tests/data/api_index_out_of_range.obj", NULL}, 1, "index_out_of_range"},
        {{"tests/data/api_bad_face.obj", NULL}, 1, "malformed_obj"},
        {{"--directions", dirs, mesh, NULL}, 1, "directions_count"},
        {{"--directions", "tests/data/no-such-dirs.txt", mesh, NULL}, 1, NULL},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int rc = run(cases[i].args, NULL, tmp("fail.out"), tmp("fail.err"));
        CHECK(rc == cases[i].rc, "case %zu: exit %d, expected %d", i, rc, cases[i].rc);
        CHECK(count_lines(tmp("fail.err")) == 1, "case %zu: %d stderr lines", i,
              count_lines(tmp("fail.err")));
        char *et = slurp(tmp("fail.err"), NULL);
        CHECK(et && strncmp(et, "anisoparam: ", 12) == 0, "case %zu: stderr \"%s\"", i,
              et ? et : "");
        if (cases[i].code)
            CHECK(et && strstr(et, cases[i].code), "case %zu: stderr lacks %s: %s", i,
                  cases[i].code, et ? et : "");
        free(et);
    }
    const char *help[] = {"--help", NULL};
    CHECK(run(help, NULL, tmp("help.out"), tmp("help.err")) == 0 &&
              count_lines(tmp("help.out")) > 5,
          "--help exits 0 with the usage");
}

static void cleanup_tmp(void)
{
    if (!tmpdir[0])
        return;
    const char *names[] = {"out.json", "out.obj",  "stdout",   "stderr",   "stdin.json", "grid.obj",
                           "dirs.txt", "fail.out", "fail.err", "help.out", "help.err"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        unlink(tmp(names[i]));
    rmdir(tmpdir);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"CLI: shared mesh round trip through --out-json and --out-obj", test_round_trip},
        {"CLI: OBJ on stdin, --grid with --out-grid-obj, --per-vertex", test_stdin_and_grid},
        {"CLI: usage errors exit 2, bad input exits 1, one stderr line", test_failures},
    };
    int rc = test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
    cleanup_tmp();
    return rc;
}

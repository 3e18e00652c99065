/*
 * test_api_ply.c -- the PLY reader and writer: ASCII, binary little- and
 * big-endian files of the same mesh read alike (and alike the OFF file),
 * every property type reads as the value written, skipped properties and
 * elements do not disturb the mesh, what the writer writes reads back bit
 * for bit, and hostile or truncated input is refused with malformed_ply
 * (never a crash, never an allocation a header's counts ask for but the
 * bytes cannot back).
 */
#include "api/mesh_io.h"
#include "tests/support/mesh_gen.h"
#include "tests/support/testlib.h"

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum fmt { FMT_ASCII, FMT_LE, FMT_BE };
static const char *const fmt_name[] = {"ascii", "binary_little_endian", "binary_big_endian"};

struct ptype {
    const char *name, *alias;
    int size;
    char kind; /* 'i' signed, 'u' unsigned, 'f' floating */
};
static const struct ptype types[8] = {
    {"char", "int8", 1, 'i'},     {"uchar", "uint8", 1, 'u'},    {"short", "int16", 2, 'i'},
    {"ushort", "uint16", 2, 'u'}, {"int", "int32", 4, 'i'},      {"uint", "uint32", 4, 'u'},
    {"float", "float32", 4, 'f'}, {"double", "float64", 8, 'f'},
};

/* ply: api_mesh_read_ply itself, else api_mesh_read_any (the sniffer). */
static bool read_as(bool ply, const char *s, size_t len, struct api_mesh *m, struct api_error *e)
{
    /* An exact-size copy, so reads past len would be outside the block. */
    char *copy = malloc(len ? len : 1);
    if (!copy)
        return false;
    memcpy(copy, s, len);
    memset(m, 0, sizeof *m);
    bool ok = ply ? api_mesh_read_ply(copy, len, m, e) : api_mesh_read_any(copy, len, m, e);
    free(copy);
    return ok;
}

static bool read_text(const char *s, size_t len, struct api_mesh *m, struct api_error *e)
{
    return read_as(false, s, len, m, e);
}

/* ---------------------------------------------------------------- fixtures */

static void check_same_mesh(const struct api_mesh *a, const struct api_mesh *b, const char *what)
{
    CHECK(a->nv == b->nv && a->nf == b->nf, "%s: nv %d/%d nf %d/%d", what, a->nv, b->nv, a->nf,
          b->nf);
    if (a->nv != b->nv || a->nf != b->nf)
        return;
    CHECK(memcmp(a->xyz, b->xyz, sizeof(double) * 3 * (size_t)a->nv) == 0, "%s: vertices differ",
          what);
    CHECK(memcmp(a->tri, b->tri, sizeof(int) * 3 * (size_t)a->nf) == 0, "%s: faces differ", what);
}

static bool load(const char *path, struct api_mesh *m, char **text, size_t *len)
{
    struct api_error e;
    *text = NULL;
    memset(m, 0, sizeof *m);
    if (!(*text = test_read_file(path, len))) {
        CHECK(false, "%s: cannot read", path);
        return false;
    }
    bool ok = api_mesh_read_any(*text, *len, m, &e);
    CHECK(ok, "%s: %s: %s", path, api_error_code(&e), e.detail);
    return ok;
}

static const char *const fixtures[] = {
    "tests/data/ply_square_ascii_extras.ply",
    "tests/data/ply_square_crlf.ply",
    "tests/data/ply_square_binary_le.ply",
    "tests/data/ply_square_binary_be.ply",
};

static void test_fixtures_match_off(void)
{
    struct api_mesh off, ply;
    char *text;
    size_t len;
    if (!load("tests/data/api_square.off", &off, &text, &len))
        return;
    free(text);
    for (size_t i = 0; i < sizeof fixtures / sizeof fixtures[0]; i++) {
        if (load(fixtures[i], &ply, &text, &len)) {
            CHECK(api_mesh_sniff(text, len) == API_FORMAT_PLY, "%s sniffed as %d", fixtures[i],
                  api_mesh_sniff(text, len));
            check_same_mesh(&off, &ply, fixtures[i]);
        }
        api_mesh_free(&ply);
        free(text);
    }
    api_mesh_free(&off);
}

/* ------------------------------------------------------- generated files */

static void put_value(struct api_buf *b, enum fmt f, const struct ptype *t, double v)
{
    if (f == FMT_ASCII) {
        if (t->kind == 'f')
            api_buf_printf(b, "%.17g ", v);
        else
            api_buf_printf(b, "%lld ", (long long)v);
        return;
    }
    uint64_t bits;
    if (t->kind == 'f' && t->size == 4) {
        float x = (float)v;
        uint32_t u;
        memcpy(&u, &x, 4);
        bits = u;
    } else if (t->kind == 'f') {
        memcpy(&bits, &v, 8);
    } else {
        bits = (uint64_t)(long long)v;
    }
    unsigned char bytes[8];
    for (int k = 0; k < t->size; k++)
        bytes[f == FMT_BE ? t->size - 1 - k : k] = (unsigned char)(bits >> (8 * k));
    api_buf_append(b, (const char *)bytes, (size_t)t->size);
}

/* What a value becomes once stored as type t. */
static double as_type(const struct ptype *t, double v)
{
    return t->kind == 'f' && t->size == 4 ? (double)(float)v : v;
}

/* A 4x4 grid (16 vertices, 18 faces) with coordinates 0..3 (+0.1 in z for
 * floating types), x/y/z of type tx among skipped properties of every type,
 * the index list of types (tc, ti) and a skipped list after it. */
static void build(struct api_buf *b, enum fmt f, const struct ptype *tx, const struct ptype *tc,
                  const struct ptype *ti, bool alias, const struct test_mesh *g, double *xyz)
{
    const char *nx = alias ? tx->alias : tx->name;
    api_buf_printf(b, "ply\nformat %s 1.0\nelement vertex %d\nproperty %s x\n", fmt_name[f], g->nv,
                   nx);
    for (int k = 0; k < 8; k++)
        api_buf_printf(b, "property %s skip%d\n", alias ? types[k].alias : types[k].name, k);
    api_buf_printf(b, "property list uchar %s extra\nproperty %s y\nproperty %s z\n", nx, nx, nx);
    api_buf_printf(b, "element face %d\nproperty list %s %s vertex_indices\n", g->nf,
                   alias ? tc->alias : tc->name, alias ? ti->alias : ti->name);
    api_buf_printf(b, "property list %s double more\nend_header\n", tc->name);
    for (int i = 0; i < g->nv; i++) {
        for (int k = 0; k < 3; k++)
            xyz[3 * i + k] =
                as_type(tx, round(3 * g->xyz[3 * i + k]) + (tx->kind == 'f' && k == 2 ? 0.1 : 0));
        put_value(b, f, tx, xyz[3 * i]);
        for (int k = 0; k < 8; k++)
            put_value(b, f, &types[k], k + 1);
        put_value(b, f, &types[1], 2);
        put_value(b, f, tx, 1);
        put_value(b, f, tx, 2);
        put_value(b, f, tx, xyz[3 * i + 1]);
        put_value(b, f, tx, xyz[3 * i + 2]);
        if (f == FMT_ASCII)
            api_buf_append(b, "\n", 1);
    }
    for (int t = 0; t < g->nf; t++) {
        put_value(b, f, tc, 3);
        for (int k = 0; k < 3; k++)
            put_value(b, f, ti, g->tri[3 * t + k]);
        put_value(b, f, tc, 1);
        put_value(b, f, &types[7], -0.5);
        if (f == FMT_ASCII)
            api_buf_append(b, "\n", 1);
    }
}

static void test_every_property_type(void)
{
    struct test_mesh g;
    if (test_mesh_grid(4, 4, TEST_DIAG_RANDOM, 7, &g) != 0) {
        CHECK(false, "grid");
        return;
    }
    double xyz[3 * 16];
    int cases = 0;
    for (int f = FMT_ASCII; f <= FMT_BE; f++)
        for (int x = 0; x < 8; x++)
            for (int c = 0; c < 6; c++)
                for (int i = 0; i < 6; i++) {
                    struct api_buf b;
                    struct api_mesh m;
                    struct api_error e;
                    api_buf_init(&b);
                    build(&b, (enum fmt)f, &types[x], &types[c], &types[i], (x + c + i) % 2, &g,
                          xyz);
                    bool ok = read_text(b.data, b.len, &m, &e);
                    CHECK(ok, "%s x %s list %s %s: %s", fmt_name[f], types[x].name, types[c].name,
                          types[i].name, e.detail);
                    if (ok) {
                        CHECK(m.nv == 16 && m.nf == 18, "counts %d %d", m.nv, m.nf);
                        CHECK(m.nv == 16 && memcmp(m.xyz, xyz, sizeof xyz) == 0,
                              "%s x %s: coordinates differ", fmt_name[f], types[x].name);
                        CHECK(m.nf == 18 && memcmp(m.tri, g.tri, sizeof(int) * 54) == 0,
                              "%s list %s %s: faces differ", fmt_name[f], types[c].name,
                              types[i].name);
                        cases++;
                    }
                    api_mesh_free(&m);
                    api_buf_free(&b);
                }
    CHECK(cases == 3 * 8 * 36, "%d cases read", cases);
    test_mesh_free(&g);
}

static void test_polygons_fan(void)
{
    const char *s = "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float "
                    "y\nproperty float z\nelement face 1\nproperty list uchar int vertex_index\n"
                    "end_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n-1 0.5 0\n5 0 1 2 3 4\n";
    struct api_mesh m;
    struct api_error e;
    bool ok = read_text(s, strlen(s), &m, &e);
    CHECK(ok, "%s", e.detail);
    const int want[] = {0, 1, 2, 0, 2, 3, 0, 3, 4};
    CHECK(ok && m.nf == 3 && memcmp(m.tri, want, sizeof want) == 0, "pentagon fan");
    api_mesh_free(&m);
}

/* ------------------------------------------------------------- the writer */

static double le_double(const char *p)
{
    uint64_t bits = 0;
    for (int k = 7; k >= 0; k--)
        bits = bits << 8 | (unsigned char)p[k];
    double x;
    memcpy(&x, &bits, sizeof x);
    return x;
}

static void test_writer_round_trip(void)
{
    struct test_mesh g;
    if (test_mesh_bumpy_patch(2000, 11, &g) != 0) {
        CHECK(false, "patch");
        return;
    }
    struct test_rng r;
    test_rng_seed(&r, 5);
    double *uv = malloc(sizeof(double) * 2 * (size_t)g.nv);
    for (int i = 0; uv && i < 2 * g.nv; i++)
        uv[i] = test_rng_uniform(&r);
    struct ap_mesh view = test_mesh_view(&g);
    for (int enc = API_PLY_BINARY_LE; uv && enc <= API_PLY_ASCII; enc++) {
        struct api_buf b;
        struct api_mesh m;
        struct api_error e;
        api_buf_init(&b);
        api_ply_write_uv(&view, uv, (enum api_ply_encoding)enc, &b);
        CHECK(!b.failed, "write");
        CHECK(api_mesh_sniff(b.data, b.len) == API_FORMAT_PLY, "sniff");
        CHECK(strstr(b.data, "property double u\nproperty double v\n") != NULL, "u v declared");
        bool ok = read_text(b.data, b.len, &m, &e);
        CHECK(ok, "encoding %d: %s", enc, e.detail);
        struct api_mesh want = {g.nv, g.nf, g.xyz, g.tri};
        if (ok)
            check_same_mesh(&want, &m, enc ? "ascii" : "binary");
        /* The u, v of vertex i: binary at 40 i + 24, ASCII words 4 and 5 of line i. */
        const char *data = strstr(b.data, "end_header\n") + 11;
        int bad = 0;
        for (int i = 0; i < g.nv; i++) {
            double u, v;
            if (enc == API_PLY_BINARY_LE) {
                u = le_double(data + 40 * (size_t)i + 24);
                v = le_double(data + 40 * (size_t)i + 32);
            } else {
                char *p = (char *)data;
                for (int k = 0; k < 3; k++)
                    strtod(p, &p);
                u = strtod(p, &p);
                v = strtod(p, &p);
                data = strchr(p, '\n') + 1;
            }
            bad += u != uv[2 * i] || v != uv[2 * i + 1];
        }
        CHECK(bad == 0, "encoding %d: %d vertices' u, v differ", enc, bad);
        api_mesh_free(&m);
        api_buf_free(&b);
    }
    free(uv);
    test_mesh_free(&g);
}

/* --------------------------------------------------------------- hostile */

/* VmPeak, the process's peak virtual size in kB: a malloc of a claimed
 * count would raise it even if the pages were never touched. */
static long vm_peak_kb(void)
{
    FILE *f = fopen("/proc/self/status", "r");
    char line[256];
    long kb = -1;
    while (f && fgets(line, sizeof line, f))
        if (sscanf(line, "VmPeak: %ld", &kb) == 1)
            break;
    if (f)
        fclose(f);
    return kb;
}

struct bad_case {
    const char *text;
    const char *detail; /* must appear in the detail */
};

#define V3        "property float x\nproperty float y\nproperty float z\n"
#define FACE      "element face 1\nproperty list uchar int vertex_indices\n"
#define HEAD(fmt) "ply\nformat " fmt " 1.0\nelement vertex 3\n" V3 FACE "end_header\n"

static const struct bad_case bad_headers[] = {
    {"", "line 1"},
    {"ply", "line 1"},
    {"plyx\n", "line 1"},
    {"ply\n", "end_header"},
    {"ply\nformat ascii 1.0\n", "line 3: the header ends"},
    {"ply\nformat ascii 2.0\n" V3 "end_header\n", "line 2: unsupported PLY version '2.0'"},
    {"ply\nformat binary_middle_endian 1.0\nend_header\n", "line 2: unknown PLY format"},
    {"ply\nformat ascii\nend_header\n", "line 2"},
    {"ply\nelement vertex 3\n" V3 "end_header\n", "line 6: no format line"},
    {"ply\nformat ascii 1.0\nelement vertex 3\nformat ascii 1.0\n", "line 4: the format line"},
    {"ply\nformat ascii 1.0\nformat ascii 1.0\n", "line 3"},
    {"ply\nformat ascii 1.0\nend_header\n", "no 'vertex'"},
    {"ply\nformat ascii 1.0\nproperty float x\n", "line 3: a property before any element"},
    {"ply\nformat ascii 1.0\nelement vertex -1\n", "line 3"},
    {"ply\nformat ascii 1.0\nelement vertex 12abc\n", "line 3"},
    {"ply\nformat ascii 1.0\nelement vertex 99999999999999999999\n", "line 3"},
    {"ply\nformat ascii 1.0\nelement vertex\n", "line 3"},
    {"ply\nformat ascii 1.0\nelement vertex 3\nproperty int64 x\n",
     "line 4: unknown property type"},
    {"ply\nformat ascii 1.0\nelement vertex 3\nproperty list float int x\n", "line 4"},
    {"ply\nformat ascii 1.0\nelement vertex 3\nproperty list uchar int\n", "line 4"},
    {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x y\n", "line 4"},
    {"ply\nformat ascii 1.0\nelement vertex 0\nend_header\n", "no 'face'"},
    {"ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n" FACE
     "end_header\n",
     "no property 'z'"},
    {"ply\nformat ascii 1.0\nelement vertex 0\n" V3 "property float x\n" FACE "end_header\n",
     "'x' is repeated"},
    {"ply\nformat ascii 1.0\nelement vertex 0\n" V3 "element face 0\nproperty int flags\n"
     "end_header\n",
     "no vertex_indices"},
    {"ply\nformat ascii 1.0\nelement vertex 0\n" V3
     "element face 0\nproperty list uchar float vertex_indices\nend_header\n",
     "integer type"},
    {"ply\nformat ascii 1.0\nelement vertex 0\n" V3
     "element face 0\nproperty int vertex_indices\nend_header\n",
     "integer type"},
    {"ply\nformat ascii 1.0\nelement vertex 0\n" V3 FACE "element vertex 0\nend_header\n",
     "a second 'vertex'"},
    {"ply\nformat ascii 1.0\nbogus line\n", "line 3: unknown header line 'bogus'"},
    {"ply\nformat ascii 1.0\nelement vertex 0\n" V3 FACE "end_header extra\n", "line"},
    /* Counts the bytes cannot back: refused before allocating. */
    {"ply\nformat binary_little_endian 1.0\nelement vertex 2147483648\n" V3 FACE "end_header\n"
     "0123456789012345678901234567890123456789012345678901234567890123456789012345678901234",
     "line 3: element 'vertex' promises 2147483648 entries"},
    {"ply\nformat ascii 1.0\nelement vertex 4611686018427387904\n" V3 FACE "end_header\n0 0 0\n",
     "line 3: element 'vertex' promises"},
    {"ply\nformat binary_big_endian 1.0\nelement vertex 0\n" V3
     "element face 9223372036854775807\nproperty list uchar int vertex_indices\nend_header\n",
     "line 7: element 'face' promises"},
    {"ply\nformat binary_little_endian 1.0\nelement junk 1000\nproperty double a\n"
     "element vertex 1\n" V3 FACE "end_header\n0123456789",
     "line 3: element 'junk' promises"},
    {"ply\nformat binary_little_endian 1.0\nelement vertex 3\n" V3
     "element face 200000000\nproperty list uchar int vertex_indices\nend_header\n"
     "0123456789012345678901234567890123456789",
     "element 'face' promises 200000000"},
};

static void check_bad(const char *text, size_t len, const char *want, const char *label)
{
    struct api_mesh m;
    struct api_error e;
    bool ok = read_as(true, text, len, &m, &e);
    CHECK(!ok, "%s: accepted", label);
    if (ok) {
        api_mesh_free(&m);
        return;
    }
    CHECK(e.code == API_CODE_MALFORMED_PLY && api_error_http_status(&e) == 400, "%s: code %s (%s)",
          label, api_error_code(&e), e.detail);
    CHECK(strstr(e.detail, want) != NULL, "%s: detail '%s' lacks '%s'", label, e.detail, want);
}

static void test_hostile_headers(void)
{
    long before = vm_peak_kb();
    for (size_t i = 0; i < sizeof bad_headers / sizeof bad_headers[0]; i++) {
        char label[32];
        snprintf(label, sizeof label, "header case %zu", i);
        check_bad(bad_headers[i].text, strlen(bad_headers[i].text), bad_headers[i].detail, label);
    }
    long after = vm_peak_kb();
    CHECK(before > 0 && after - before < 64 * 1024, "VmPeak grew %ld kB on hostile headers",
          after - before);
}

#define PAD "                    " /* bytes enough for the header's size check */

static const struct bad_case bad_data[] = {
    {HEAD("ascii") "0 0 0\n1 0 0\n0 1 0\n3 0 1" PAD,
     "line 13: face 0 of 1, property 'vertex_indices': the file ends here"},
    {HEAD("ascii") "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n",
     "line 11: vertex 1 of 3, property 'y': not a number"},
    {HEAD("ascii") "0 0 0\n1 0 0\n0 1 0\n3 0 1 2.5\n", "line 13: face 0 of 1"},
    {HEAD("ascii") "0 0 0\n1 0 0\n0 1 0\n2 0 1" PAD, "2 vertices, a face needs at least 3"},
    {HEAD("ascii") "0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n", "list length -3"},
    {HEAD("ascii") "0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n",
     "list length 1000000000, more than the file holds"},
    {HEAD("ascii") "0 0 0\n1 0 0\n0 1 0\n3 0 1 99999999999999999999\n", "not an integer"},
    {"ply\nformat ascii 1.0\nelement vertex 3\nproperty list uchar float junk\n" V3 FACE
     "end_header\n9 0 0 0" PAD PAD,
     "line 11: vertex 0 of 3, property 'junk': the file ends here"},
};

static void test_hostile_data(void)
{
    for (size_t i = 0; i < sizeof bad_data / sizeof bad_data[0]; i++) {
        char label[32];
        snprintf(label, sizeof label, "data case %zu", i);
        check_bad(bad_data[i].text, strlen(bad_data[i].text), bad_data[i].detail, label);
    }
    /* Binary: a list length (255) longer than the bytes left, a uchar count
     * of 2 (too few), and a vertex cut short after a long skipped list. */
    static const char le[] = HEAD("binary_little_endian");
    struct api_buf b;
    api_buf_init(&b);
    api_buf_append(&b, le, sizeof le - 1);
    float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    api_buf_append(&b, (const char *)xyz, sizeof xyz);
    size_t at = b.len;
    api_buf_append(&b, "\xff\0\0\0\0\1\0\0\0\2\0\0\0", 13);
    check_bad(b.data, b.len, "list length 255, more than the file holds", "binary long list");
    b.data[at] = 2;
    check_bad(b.data, b.len, "2 vertices", "binary short face");
    api_buf_free(&b);

    static const char junk[] = "ply\nformat binary_big_endian 1.0\nelement vertex 3\n"
                               "property list uchar float junk\n" V3 FACE "end_header\n";
    api_buf_init(&b);
    api_buf_append(&b, junk, sizeof junk - 1);
    api_buf_append(&b, "\4", 1); /* vertex 0: 4 junk floats (16 bytes) + x y z */
    api_buf_append(&b, "0123456789abcdef0123456789ab", 28);
    api_buf_append(&b, "\0", 1); /* vertex 1 */
    api_buf_append(&b, "0123456789ab", 12);
    api_buf_append(&b, "\0", 1);          /* vertex 2 at byte 42 of the data, 52 bytes in all */
    api_buf_append(&b, "0123456789", 10); /* x, y, and 2 bytes of z (at 51) */
    char want[80];
    snprintf(want, sizeof want, "byte %zu: vertex 2 of 3, property 'z': the file ends here",
             sizeof junk - 1 + 51);
    check_bad(b.data, b.len, want, "binary truncated vertex, named by byte offset");
    api_buf_free(&b);
}

static void test_ids_are_the_cores_check(void)
{
    /* Negative and >= 2^31 ids read, then the core names the face. */
    const char *texts[] = {
        HEAD("ascii") "0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n",
        "ply\nformat ascii 1.0\nelement vertex 3\n" V3
        "element face 1\nproperty list uchar uint vertex_indices\nend_header\n"
        "0 0 0\n1 0 0\n0 1 0\n3 0 4294967295 1\n",
    };
    for (int i = 0; i < 2; i++) {
        struct api_mesh m;
        struct api_error e;
        bool ok = read_text(texts[i], strlen(texts[i]), &m, &e);
        CHECK(ok, "case %d: %s", i, e.detail);
        if (!ok)
            continue;
        struct ap_options o;
        struct ap_result res;
        struct ap_error ce;
        ap_options_init(&o);
        struct ap_mesh view = api_mesh_view(&m);
        enum ap_status st = ap_parameterize(&view, &o, &res, &ce);
        CHECK(st == AP_EINDEX && ce.element == 0, "case %d: status %d element %ld", i, st,
              ce.element);
        if (st == AP_OK)
            ap_result_free(&res);
        api_mesh_free(&m);
    }
}

static void test_empty_elements_cost_nothing(void)
{
    /* Elements without properties take no bytes, whatever they claim. */
    const char *s = "ply\nformat binary_little_endian 1.0\nelement nothing 9223372036854775807\n"
                    "element vertex 0\n" V3 "element face 0\n"
                    "property list uchar int vertex_indices\nend_header\n";
    struct api_mesh m;
    struct api_error e;
    bool ok = read_text(s, strlen(s), &m, &e);
    CHECK(ok && m.nv == 0 && m.nf == 0, "%s", ok ? "counts" : e.detail);
    api_mesh_free(&m);
}

static void test_truncations(void)
{
    /* Every proper prefix of a binary file fails; of an ASCII file, every
     * prefix before its last word (a one-digit id) fails. */
    for (size_t i = 0; i < sizeof fixtures / sizeof fixtures[0]; i++) {
        char *text = NULL;
        size_t len = 0;
        struct api_error e;
        if (!(text = test_read_file(fixtures[i], &len))) {
            CHECK(false, "%s", fixtures[i]);
            continue;
        }
        bool ascii = strstr(text, "format ascii") != NULL;
        size_t must_fail = ascii ? len - (text[len - 2] == '\r' ? 3 : 2) : len;
        int wrong = 0, wrong_code = 0;
        for (size_t n = 0; n < must_fail; n++) {
            struct api_mesh m;
            if (read_as(true, text, n, &m, &e)) {
                wrong++;
                api_mesh_free(&m);
            } else if (e.code != API_CODE_MALFORMED_PLY) {
                wrong_code++;
            }
        }
        CHECK(wrong == 0 && wrong_code == 0, "%s: %d prefixes accepted, %d with another code",
              fixtures[i], wrong, wrong_code);
        free(text);
    }
}

static void test_counts_before_reading(void)
{
    char *text;
    size_t len;
    struct api_error e;
    long long nv = -1, nf = -1;
    if (!(text = test_read_file("tests/data/ply_square_binary_be.ply", &len))) {
        CHECK(false, "cannot read the fixture");
        return;
    }
    CHECK(api_mesh_ply_counts(text, len, &nv, &nf, &e) && nv == 6 && nf == 3, "%lld %lld", nv, nf);
    free(text);
    const char *hostile = bad_headers[sizeof bad_headers / sizeof bad_headers[0] - 1].text;
    CHECK(!api_mesh_ply_counts(hostile, strlen(hostile), &nv, &nf, &e) &&
              e.code == API_CODE_MALFORMED_PLY,
          "counts the file cannot hold are refused here too");
}

static void test_sniff(void)
{
    CHECK(api_mesh_sniff("ply\n", 4) == API_FORMAT_PLY, "LF");
    CHECK(api_mesh_sniff("ply\r\n", 5) == API_FORMAT_PLY, "CRLF");
    CHECK(api_mesh_sniff("ply\rformat", 10) == API_FORMAT_PLY, "CR");
    CHECK(api_mesh_sniff("plyx\n", 5) == API_FORMAT_OBJ, "not the magic");
    CHECK(api_mesh_sniff(" ply\n", 5) == API_FORMAT_OBJ, "not first");
    /* A CR-only header reads too. */
    const char *cr = "ply\rformat ascii 1.0\relement vertex 3\rproperty float x\rproperty float "
                     "y\rproperty float z\relement face 1\rproperty list uchar int "
                     "vertex_indices\rend_header\r0 0 0\r1 0 0\r0 1 0\r3 0 1 x\r";
    struct api_mesh m;
    struct api_error e;
    CHECK(!read_text(cr, strlen(cr), &m, &e) && strstr(e.detail, "line 13") != NULL,
          "CR lines counted: %s", e.detail);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"ASCII, CRLF, binary LE and BE fixtures read as the OFF square", test_fixtures_match_off},
        {"every property type, both spellings, every list type pair, three formats",
         test_every_property_type},
        {"polygons become fans", test_polygons_fan},
        {"writer: binary and ASCII read back bit for bit, u v stored", test_writer_round_trip},
        {"hostile headers: malformed_ply naming the line, no allocation for claimed counts",
         test_hostile_headers},
        {"hostile data: malformed_ply naming the line or byte, element and property",
         test_hostile_data},
        {"negative and huge ids are the core's index_out_of_range", test_ids_are_the_cores_check},
        {"elements without properties cost nothing", test_empty_elements_cost_nothing},
        {"truncation at every byte offset is an error", test_truncations},
        {"the declared counts, before reading", test_counts_before_reading},
        {"sniffed by the first line; CR-only headers", test_sniff},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

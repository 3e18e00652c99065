/*
 * test_api_mesh_io.c -- the mesh and direction readers and the OBJ writers:
 * the three formats read the same mesh alike, polygons are fanned, negative
 * OBJ ids count back, syntax errors carry the right code and name the line,
 * numbers parse exactly as strtod, directions must match the face count,
 * and what the writers write reads back unchanged.
 */
#include "api/mesh_io.h"
#include "api/text_scan.h"
#include "tests/support/testlib.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The square of tests/data/api_square.*: a quad and two triangles. */
static const int square_tri[] = {0, 1, 4, 0, 4, 5, 1, 2, 3, 1, 3, 4};
static const double square_xyz[] = {0, 0, 0, 1, 0, 0, 2, 0, 0, 2, 1, 0, 1, 1, 0, 0, 1, 0};

static bool read_str(const char *s, struct api_mesh *m, struct api_error *e)
{
    memset(m, 0, sizeof *m);
    return api_mesh_read_any(s, strlen(s), m, e);
}

static void check_square_file(const char *path, enum api_mesh_format fmt)
{
    char *text = NULL;
    size_t len = 0;
    struct api_error e;
    struct api_mesh m = {0, 0, NULL, NULL};
    CHECK((text = test_read_file(path, &len)) != NULL, "%s: cannot read", path);
    if (!text)
        return;
    CHECK(api_mesh_sniff(text, len) == fmt, "%s sniffed as %d", path, api_mesh_sniff(text, len));
    bool ok = api_mesh_read_any(text, len, &m, &e);
    CHECK(ok, "%s: %s: %s", path, api_error_code(&e), e.detail);
    if (ok) {
        CHECK(m.nv == 6 && m.nf == 4, "%s: nv %d nf %d", path, m.nv, m.nf);
        if (m.nv == 6 && m.nf == 4) {
            CHECK(memcmp(m.tri, square_tri, sizeof square_tri) == 0, "%s: faces differ", path);
            CHECK(memcmp(m.xyz, square_xyz, sizeof square_xyz) == 0, "%s: vertices differ", path);
        }
    }
    api_mesh_free(&m);
    api_mesh_free(&m); /* idempotent */
    free(text);
}

static void test_formats_agree(void)
{
    check_square_file("tests/data/api_polygons.obj", API_FORMAT_OBJ);
    check_square_file("tests/data/api_square.off", API_FORMAT_OFF);
    check_square_file("tests/data/api_square.json", API_FORMAT_JSON);
}

static void test_fan_and_negative_ids(void)
{
    struct api_mesh m;
    struct api_error e;
    bool ok =
        read_str("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv -1 0.5 0\nf -5 -4 -3 -2 -1\n", &m, &e);
    CHECK(ok, "%s", e.detail);
    const int want[] = {0, 1, 2, 0, 2, 3, 0, 3, 4};
    CHECK(ok && m.nf == 3 && memcmp(m.tri, want, sizeof want) == 0, "pentagon fan");
    api_mesh_free(&m);
}

struct bad_case {
    const char *text;
    enum api_code code;
    const char *line; /* "line N" must appear in the detail */
};

static void test_obj_errors(void)
{
    static const struct bad_case cases[] = {
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2\n", API_CODE_MALFORMED_OBJ, "line 5"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", API_CODE_MALFORMED_OBJ, "line 4"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", API_CODE_MALFORMED_OBJ, "line 4"},
        {"v 0 0\n", API_CODE_MALFORMED_OBJ, "line 1"},
        {"# c\nv 0 zero 0\n", API_CODE_MALFORMED_OBJ, "line 2"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", API_CODE_MALFORMED_OBJ, "line 4"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3.5\n", API_CODE_MALFORMED_OBJ, "line 4"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n", API_CODE_MALFORMED_OBJ,
         "line 4"},
        {"OFF\n3 1 0\n0 0 0\n1 0 0\n", API_CODE_MALFORMED_OFF, "line"},
        {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", API_CODE_MALFORMED_OFF, "line 6"},
        {"OFF\nthree 1 0\n", API_CODE_MALFORMED_OFF, "line 2"},
        {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n99999999 0 1 2\n", API_CODE_MALFORMED_OFF, "line 6"},
        {"OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n", API_CODE_MALFORMED_OFF, "line 4"},
        {"OFF\n900000000 1 0\n", API_CODE_MALFORMED_OFF, "line 2"},
        {"{\"vertices\": [[0,0,0]], \"faces\": [[0,0", API_CODE_MALFORMED_JSON, ""},
        {"{\"vertices\": [[0,0,0],[1,0,0],[0,1,0]], \"faces\": [[0,1,2],[0,1.5,2]]}",
         API_CODE_MALFORMED_JSON_MESH, "mesh.faces[1][1]"},
        {"{\"vertices\": [[0,0,0],[1,0],[0,1,0]], \"faces\": [[0,1,2]]}",
         API_CODE_MALFORMED_JSON_MESH, "mesh.vertices[1]"},
        {"{\"vertices\": [[0,0,0],[1,0,0],[0,1,0]], \"faces\": [[0,1]]}",
         API_CODE_MALFORMED_JSON_MESH, "mesh.faces[0]"},
        {"{\"vertices\": [[0,0,0],[1,0,0],[0,1,0]]}", API_CODE_MALFORMED_JSON_MESH, "mesh.faces"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        struct api_mesh m;
        struct api_error e;
        memset(&e, 0, sizeof e);
        bool ok = read_str(cases[i].text, &m, &e);
        CHECK(!ok, "case %zu accepted", i);
        if (!ok) {
            CHECK(e.code == cases[i].code, "case %zu: code %s", i, api_error_code(&e));
            CHECK(strstr(e.detail, cases[i].line) != NULL, "case %zu: detail \"%s\" lacks %s", i,
                  e.detail, cases[i].line);
            CHECK(api_error_http_status(&e) == 400, "case %zu: HTTP %d", i,
                  api_error_http_status(&e));
        } else {
            api_mesh_free(&m);
        }
    }
}

static void test_range_is_core_check(void)
{
    /* Syntax is fine: the reader passes id 3 (of 3 vertices) through. */
    char *text = NULL;
    size_t len;
    struct api_error e;
    struct api_mesh m = {0, 0, NULL, NULL};
    CHECK((text = test_read_file("tests/data/api_index_out_of_range.obj", &len)) != NULL, "read");
    bool ok = text && api_mesh_read_obj(text, len, &m, &e);
    CHECK(ok && m.nf == 1 && m.tri[2] == 3, "reader kept the out-of-range id");
    api_mesh_free(&m);
    free(text);
}

/* Ids at or past 2^31 (and below -2^31) are syntax, not "not an integer":
 * every reader passes them on and the core answers index_out_of_range. */
static void test_huge_ids_reach_the_core(void)
{
    const char *texts[] = {
        "{\"vertices\": [[0,0,0],[1,0,0],[0,1,0]], \"faces\": [[0,1,2147483648]]}",
        "{\"vertices\": [[0,0,0],[1,0,0],[0,1,0]], \"faces\": [[0,-3e9,2]]}",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2147483649\n",
        "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2147483648\n",
    };
    for (int i = 0; i < 4; i++) {
        struct api_mesh m;
        struct api_error e;
        bool ok = read_str(texts[i], &m, &e);
        CHECK(ok, "case %d read: %s", i, ok ? "" : e.detail);
        if (!ok)
            continue;
        struct ap_options o;
        struct ap_result res;
        struct ap_error ce;
        ap_options_init(&o);
        struct ap_mesh view = api_mesh_view(&m);
        enum ap_status st = ap_parameterize(&view, &o, &res, &ce);
        CHECK(st == AP_EINDEX && ce.element == 0, "case %d: status %d", i, st);
        if (st == AP_OK)
            ap_result_free(&res);
        api_mesh_free(&m);
    }
}

static void test_cr_only_lines(void)
{
    struct api_mesh m;
    struct api_error e;
    bool ok = read_str("v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 3\r", &m, &e);
    CHECK(ok && m.nv == 3 && m.nf == 1, "CR-only OBJ: %s", ok ? "" : e.detail);
    if (ok)
        api_mesh_free(&m);
    CHECK(!read_str("v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2\r", &m, &e) && strstr(e.detail, "line 4"),
          "CR-only lines counted");
}

static void test_ignored_records(void)
{
    struct api_mesh m;
    struct api_error e;
    bool ok = read_str("# comment\r\nmtllib x.mtl\r\nv 0 0 0 1\r\nv 1 0 0\r\nvt 0 0\r\n"
                       "vn 0 0 1\r\nv 0 1 0 # tail\r\ng g1\r\nl 1 2\r\nf 1/1/1 2//1 3/1 # t\r\n",
                       &m, &e);
    CHECK(ok && m.nv == 3 && m.nf == 1, "CRLF, comments and other records: %s", ok ? "" : e.detail);
    api_mesh_free(&m);
}

static uint64_t rng = 12345;
static uint64_t next_u64(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}

static void test_numbers_parse_as_strtod(void)
{
    char s[64];
    int bad = 0;
    for (int i = 0; i < 200000 && bad < 10; i++) {
        uint64_t u = next_u64();
        switch (i % 5) {
        case 0:
            snprintf(s, sizeof s, "%.6f", (double)(u >> 11) / 9007199254740992.0 * 200 - 100);
            break;
        case 1:
            snprintf(s, sizeof s, "%.17g", (double)(u >> 11) / 9007199254740992.0);
            break;
        case 2:
            snprintf(s, sizeof s, "%de%d", (int)(u % 100000) - 50000, (int)((u >> 40) % 60) - 30);
            break;
        case 3:
            snprintf(s, sizeof s, "-%d.%04dE+%d", (int)(u % 1000), (int)((u >> 20) % 10000),
                     (int)((u >> 50) % 5));
            break;
        default: {
            double x;
            memcpy(&x, &u, sizeof x);
            snprintf(s, sizeof s, "%.*g", (int)(u >> 60) + 1, x);
        }
        }
        const char *p = s;
        double got = 0, want = strtod(s, NULL);
        bool ok = api_scan_double(&p, s + strlen(s), &got);
        CHECK(ok && *p == '\0', "%s not fully parsed", s);
        CHECK(ok && (got == want || (isnan(got) && isnan(want))), "%s: %.17g vs strtod %.17g", s,
              got, want);
        bad += !(ok && *p == '\0' && (got == want || (isnan(got) && isnan(want))));
    }
}

static void test_directions(void)
{
    double *d = NULL;
    struct api_error e;
    const char *txt = "# field\n1 0 0\n\n0, 1, 0\n0.5 0.5 1e-3\n";
    CHECK(api_directions_read(txt, strlen(txt), 3, &d, &e), "text: %s", e.detail);
    CHECK(d && d[3] == 0 && d[4] == 1 && d[8] == 1e-3, "text values");
    free(d);
    d = NULL;
    const char *js = " [[1,0,0],[0,1,0],[0.5,0.5,0.001]]";
    CHECK(api_directions_read(js, strlen(js), 3, &d, &e), "json: %s", e.detail);
    CHECK(d && d[8] == 1e-3, "json values");
    free(d);
    d = NULL;
    CHECK(!api_directions_read(txt, strlen(txt), 4, &d, &e) && e.code == API_CODE_DIRECTIONS_COUNT,
          "3 vectors for 4 faces is a count error");
    CHECK(strstr(e.detail, "3") && strstr(e.detail, "4"), "count detail names both: %s", e.detail);
    CHECK(api_error_http_status(&e) == 400, "count is 400");
    CHECK(!api_directions_read(js, strlen(js), 2, &d, &e) && e.code == API_CODE_DIRECTIONS_COUNT,
          "json count");
    const char *bad[] = {"1 0\n", "1 0 0 0\n", "1 zero 0\n", "[[1,0,0],[0,1]]", "[[1,0,0"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        d = NULL;
        bool ok = api_directions_read(bad[i], strlen(bad[i]), i < 3 ? 1 : 2, &d, &e);
        CHECK(!ok && e.code == API_CODE_MALFORMED_DIRECTIONS, "bad[%zu] %s", i,
              ok ? "accepted" : api_error_code(&e));
        if (ok)
            free(d);
    }
    /* Non-finite values pass through to the core, which names the face. */
    const char *nf = "nan 0 0\ninf 1 0\n";
    d = NULL;
    CHECK(api_directions_read(nf, strlen(nf), 2, &d, &e) && d && isnan(d[0]) && isinf(d[3]),
          "nan/inf passed through");
    free(d);
}

static void test_obj_writer_roundtrip(void)
{
    const struct ap_mesh m = {6, 4, square_xyz, square_tri};
    double uv[12];
    for (int i = 0; i < 12; i++)
        uv[i] = sin(i + 0.1) * 0.5 + 0.5;
    struct api_buf b;
    api_buf_init(&b);
    api_obj_write_uv(&m, uv, &b);
    struct api_mesh back;
    struct api_error e;
    bool ok = api_mesh_read_obj(b.data, b.len, &back, &e);
    CHECK(ok && back.nv == 6 && back.nf == 4, "read back");
    if (ok) {
        CHECK(memcmp(back.tri, square_tri, sizeof square_tri) == 0, "faces");
        CHECK(memcmp(back.xyz, square_xyz, sizeof square_xyz) == 0, "vertices");
    }
    api_mesh_free(&back);
    /* vt lines hold the UVs exactly. */
    int nvt = 0;
    for (const char *p = b.data; (p = strstr(p, "\nvt ")); p++) {
        double u, v;
        if (sscanf(p + 4, "%lf %lf", &u, &v) == 2 && nvt < 6)
            CHECK(u == uv[2 * nvt] && v == uv[2 * nvt + 1], "vt %d", nvt);
        nvt++;
    }
    CHECK(nvt == 6, "%d vt lines", nvt);
    CHECK(strstr(b.data, "\nf 1/1 2/2 5/5\n") != NULL, "f v/vt form");
    api_buf_free(&b);
}

static void test_grid_writer(void)
{
    enum { R = 3, C = 4 };
    double pts[3 * R * C];
    for (int j = 0; j < R; j++)
        for (int i = 0; i < C; i++) {
            pts[3 * (j * C + i)] = i;
            pts[3 * (j * C + i) + 1] = j;
            pts[3 * (j * C + i) + 2] = 0.25 * i * j;
        }
    struct ap_grid g = {R, C, pts, NULL, NULL};
    struct api_buf b;
    api_buf_init(&b);
    api_obj_write_grid(&g, &b);
    struct api_mesh back;
    struct api_error e;
    bool ok = api_mesh_read_obj(b.data, b.len, &back, &e);
    CHECK(ok && back.nv == R * C && back.nf == 2 * (R - 1) * (C - 1), "grid: %d v %d tri",
          ok ? back.nv : -1, ok ? back.nf : -1);
    if (ok)
        CHECK(memcmp(back.xyz, pts, sizeof pts) == 0, "grid points");
    /* Quads are counter-clockwise in the (x, y) = (i, j) plane. */
    for (int f = 0; ok && f < back.nf; f++) {
        const double *a = pts + 3 * back.tri[3 * f], *p = pts + 3 * back.tri[3 * f + 1],
                     *q = pts + 3 * back.tri[3 * f + 2];
        double s = (p[0] - a[0]) * (q[1] - a[1]) - (p[1] - a[1]) * (q[0] - a[0]);
        CHECK(s > 0, "grid triangle %d not counter-clockwise", f);
    }
    const char *vt = strstr(b.data, "\nvt ");
    double u, v;
    int count = 0;
    for (const char *p = vt; p && (p = strstr(p, "\nvt ")); p++, count++)
        if (sscanf(p + 4, "%lf %lf", &u, &v) == 2)
            CHECK(u == (double)(count % C) / (C - 1) && v == (double)(count / C) / (R - 1),
                  "vt %d = (%g, %g)", count, u, v);
    CHECK(count == R * C, "%d vt lines", count);
    api_mesh_free(&back);
    api_buf_free(&b);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"OBJ, OFF and JSON read the same mesh (polygons fanned)", test_formats_agree},
        {"OBJ negative ids count back; polygons fan from the first corner",
         test_fan_and_negative_ids},
        {"syntax errors: code, HTTP 400 and the line or field named", test_obj_errors},
        {"OBJ range is left to the core", test_range_is_core_check},
        {"ids past 2^31 in JSON, OBJ and OFF are the core's index_out_of_range",
         test_huge_ids_reach_the_core},
        {"OBJ: CR-only line ends", test_cr_only_lines},
        {"OBJ: CRLF, comments, w and other records ignored", test_ignored_records},
        {"numbers parse exactly as strtod", test_numbers_parse_as_strtod},
        {"directions: text and JSON, count must match, bad forms refused", test_directions},
        {"OBJ writer: read back unchanged, vt exact", test_obj_writer_roundtrip},
        {"grid writer: rows x cols vertices, CCW quads, vt on the lattice", test_grid_writer},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

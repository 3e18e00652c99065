/*
 * test_api_json_cut.c -- JSON meshes read without a cJSON tree
 * (api/json_cut.c): the arrays it reads give the same mesh as cJSON's
 * reading of the same document (forced by an escaped member name, which
 * the cut leaves to cJSON); every malformed array is refused with the code
 * cJSON's path gives; the limit stops the reading; what is not a mesh
 * array (strings holding brackets, nested "vertices", other members) is
 * left alone; and a request document reads the same whole or in pieces.
 */
#include "api/mesh_io.h"
#include "api/request.h"
#include "tests/support/testlib.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static bool read_json(const char *s, long max, struct api_mesh *m, struct api_error *e)
{
    memset(m, 0, sizeof *m);
    memset(e, 0, sizeof *e);
    return api_mesh_read_json_max(s, strlen(s), max, m, e);
}

static bool same_mesh(const struct api_mesh *a, const struct api_mesh *b)
{
    return a->nv == b->nv && a->nf == b->nf &&
           !memcmp(a->xyz, b->xyz, sizeof(double) * 3 * (size_t)a->nv) &&
           !memcmp(a->tri, b->tri, sizeof(int) * 3 * (size_t)a->nf);
}

static void test_cut_reads_as_cjson_does(void)
{
    static const char *const docs[][2] = {
        {"{\"vertices\":[[0,0,0],[1,0,0],[1,1,0],[0,1,0.5e-3]],\"faces\":[[0,1,2,3]]}",
         "{\"vertic\\u0065s\":[[0,0,0],[1,0,0],[1,1,0],[0,1,0.5e-3]],\"f\\u0061ces\":[[0,1,2,3]]}"},
        {" { \"mesh\" : { \"faces\" : [ [ 2 , 1.0 , 0 ] ] , \"vertices\" : [ [ -1E2 , 0.125 , "
         "3 ] , [1,2,3] , [4,5,6] ] } } ",
         "{\"mesh\":{\"f\\u0061ces\":[[2,1.0,0]],\"vertic\\u0065s\":[[-1E2,0.125,3],[1,2,3],[4,5,"
         "6]]}}"},
        {"{\"vertices\":[[1.7976931348623157e308,4.9e-324,-0.0],[1,2,3],[0.1,0.2,"
         "0.30000000000000004]],\"faces\":[[0,1,2]],\"x\":\"[\\\"]\"}",
         "{\"vertic\\u0065s\":[[1.7976931348623157e308,4.9e-324,-0.0],[1,2,3],[0.1,0.2,"
         "0.30000000000000004]],\"faces\":[[0,1,2]],\"x\":\"[\\\"]\"}"},
    };
    for (size_t i = 0; i < sizeof docs / sizeof docs[0]; i++) {
        struct api_mesh a, b;
        struct api_error e;
        bool ok = read_json(docs[i][0], 0, &a, &e);
        CHECK(ok, "doc %zu: %s: %s", i, api_error_code(&e), e.detail);
        bool ok2 = read_json(docs[i][1], 0, &b, &e);
        CHECK(ok2, "doc %zu (cJSON): %s: %s", i, api_error_code(&e), e.detail);
        if (ok && ok2)
            CHECK(same_mesh(&a, &b), "doc %zu: the cut and cJSON read different meshes", i);
        api_mesh_free(&a);
        api_mesh_free(&b);
    }
}

static void test_malformed_arrays_are_refused(void)
{
    static const struct {
        const char *doc;
        const char *code;
    } t[] = {
        {"{\"vertices\":[[0,0,0],[1,0]],\"faces\":[]}", "malformed_json_mesh"},
        {"{\"vertices\":[[0,0,0,0]],\"faces\":[]}", "malformed_json_mesh"},
        {"{\"vertices\":[[0,\"1\",0]],\"faces\":[]}", "malformed_json_mesh"},
        {"{\"vertices\":[5],\"faces\":[]}", "malformed_json_mesh"},
        {"{\"vertices\":[[0,0,0]],\"faces\":[[0,1]]}", "malformed_json_mesh"},
        {"{\"vertices\":[[0,0,0]],\"faces\":[[0,1,2.5]]}", "malformed_json_mesh"},
        {"{\"vertices\":[[0,0,0]],\"faces\":[[0,1,-0.5]]}", "malformed_json_mesh"},
        {"{\"vertices\":[[0,0,0]],\"faces\":[{}]}", "malformed_json_mesh"},
        {"{\"vertices\":[[0,0,0]],\"faces\":[[0,1,null]]}", "malformed_json_mesh"},
        {"{\"vertices\":[[0,0,01]],\"faces\":[]}", "malformed_json"},
        {"{\"vertices\":[[0,0,.5]],\"faces\":[]}", "malformed_json"},
        {"{\"vertices\":[[0,0,1.]],\"faces\":[]}", "malformed_json"},
        {"{\"vertices\":[[0,0,+1]],\"faces\":[]}", "malformed_json"},
        {"{\"vertices\":[[0,0,NaN]],\"faces\":[]}", "malformed_json"},
        {"{\"vertices\":[[0,0,0],],\"faces\":[]}", "malformed_json"},
        {"{\"vertices\":[[0,0,0]] \"faces\":[]}", "malformed_json"},
        {"{\"vertices\":[[0,0,0]],\"faces\":[[0,1,2]]", "malformed_json"},
        {"{\"vertices\":[[0,0,0]],\"faces\":[[0,1,2]]} x", "malformed_json"},
        {"{\"vertices\":[],\"vertices\":[],\"faces\":[]}", "malformed_json"},
        {"{\"vertices\":[[0,0,0]],\"faces\":[],\"a\":{\"b\":1,\"b\":1}}", "malformed_json"},
        {"{\"vertices\":[[0,0,0]],\"faces\":[[0,1,2]],\"x\":[}", "malformed_json"},
        {"{\"vertices\":[[0,0,0]],\"faces\":[[0,1,2]],\"x\":\"abc}", "malformed_json"},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        struct api_mesh m;
        struct api_error e;
        bool ok = read_json(t[i].doc, 0, &m, &e);
        CHECK(!ok && !strcmp(api_error_code(&e), t[i].code), "%s: %s (%s), expected %s", t[i].doc,
              ok ? "accepted" : api_error_code(&e), ok ? "" : e.detail, t[i].code);
        if (ok)
            api_mesh_free(&m);
    }
}

static void test_limit_stops_the_reading(void)
{
    struct api_mesh m;
    struct api_error e;
    const char *four = "{\"vertices\":[[0,0,0],[1,0,0],[1,1,0],[0,1,0]],\"faces\":[[0,1,2,3]]}";
    CHECK(read_json(four, 4, &m, &e), "4 vertices, limit 4: %s", e.detail);
    api_mesh_free(&m);
    CHECK(!read_json(four, 3, &m, &e) && !strcmp(api_error_code(&e), "too_many_vertices"),
          "4 vertices, limit 3: %s", api_error_code(&e));
    /* The limit is found before the rest is read: what follows is garbage. */
    const char *early = "{\"vertices\":[[0,0,0],[1,0,0],[1,1,0],[0,1,0] !!!";
    CHECK(!read_json(early, 2, &m, &e) && !strcmp(api_error_code(&e), "too_many_vertices"),
          "early: %s", api_error_code(&e));
    /* Triangles past twice the limit (a disk of V vertices has fewer). */
    const char *tris = "{\"faces\":[[0,1,2],[0,2,3],[0,3,4],[0,4,5],[0,5,6]],\"vertices\":[]}";
    CHECK(!read_json(tris, 2, &m, &e) && !strcmp(api_error_code(&e), "too_many_vertices"),
          "triangles: %s", api_error_code(&e));
}

static void test_request_document_reads_alike(void)
{
    const char *doc = "{\"beta\":2,\"mesh\":{\"vertices\":[[0,0,0],[1,0,0],[1,1,0],[0,1,0],"
                      "[0.5,0.5,0.2]],\"faces\":[[0,1,4],[1,2,4],[2,3,4],[3,0,4]]},"
                      "\"grid\":[3,3],\"corners\":[0,1,2,3]}";
    struct api_request r;
    struct api_error e;
    api_request_init(&r);
    bool ok = api_request_from_json(&r, doc, strlen(doc), &e);
    CHECK(ok, "%s: %s", api_error_code(&e), e.detail);
    CHECK(ok && r.have_mesh && r.mesh.nv == 5 && r.mesh.nf == 4, "mesh %d/%d", r.mesh.nv,
          r.mesh.nf);
    CHECK(ok && r.value[API_P_BETA].num == 2 && r.value[API_P_GRID].ids[0] == 3,
          "the members around the mesh were lost");
    api_request_free(&r);
    api_request_init(&r);
    r.max_vertices = 4;
    CHECK(!api_request_from_json(&r, doc, strlen(doc), &e) &&
              !strcmp(api_error_code(&e), "too_many_vertices"),
          "limit 4: %s", api_error_code(&e));
    api_request_free(&r);
}

static void test_dense_directions_are_cut(void)
{
    const char *mesh = "\"mesh\":{\"vertices\":[[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0.5,0.5,0.2]],"
                       "\"faces\":[[0,1,4],[1,2,4],[2,3,4],[3,0,4]]}";
    char doc[1024];
    struct api_request r;
    struct api_error e;
    snprintf(doc, sizeof doc, "{\"directions\":[[1,0,0],null,[0,1,0.5],[1,1,0]],%s}", mesh);
    api_request_init(&r);
    bool ok = api_request_from_json(&r, doc, strlen(doc), &e);
    CHECK(ok, "%s: %s", api_error_code(&e), e.detail);
    CHECK(ok && r.directions && r.given && r.given[0] && !r.given[1] && r.given[3] &&
              r.directions[6] == 0 && r.directions[8] == 0.5 && r.directions[3] == 0,
          "the directions were not read as given");
    api_request_free(&r);
    static const struct {
        const char *dirs, *code;
    } bad[] = {
        {"[[1,0,0],null,[0,1,0]]", "directions_count"},
        {"[[1,0,0],null,[0,1],[1,1,0]]", "malformed_directions"},
        {"[[1,0,0],null,[0,1,0,1],[1,1,0]]", "malformed_directions"},
        {"[[1,0,0],null,\"x\",[1,1,0]]", "malformed_directions"},
        {"[[1,0,0],null,[0,\"1\",0],[1,1,0]]", "malformed_directions"},
        {"[[1,0,0],nul,[0,1,0],[1,1,0]]", "malformed_json"},
        {"[[1,0,0],null,[0,1,0] [1,1,0]]", "malformed_json"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        snprintf(doc, sizeof doc, "{%s,\"directions\":%s}", mesh, bad[i].dirs);
        api_request_init(&r);
        ok = api_request_from_json(&r, doc, strlen(doc), &e);
        CHECK(!ok && !strcmp(api_error_code(&e), bad[i].code), "%s: %s, expected %s", bad[i].dirs,
              ok ? "accepted" : api_error_code(&e), bad[i].code);
        api_request_free(&r);
    }
    /* Before the mesh (a multipart params part): the count is checked at finish. */
    api_request_init(&r);
    snprintf(doc, sizeof doc, "{\"directions\":[[1,0,0],[0,1,0]]}");
    CHECK(api_request_from_json(&r, doc, strlen(doc), &e), "params: %s", e.detail);
    snprintf(doc, sizeof doc, "{%s}", mesh);
    struct api_mesh m;
    CHECK(api_mesh_read_json(doc, strlen(doc), &m, &e), "mesh: %s", e.detail);
    api_mesh_free(&r.mesh);
    r.mesh = m;
    r.have_mesh = true;
    CHECK(!api_request_finish(&r, NULL, &e) && !strcmp(api_error_code(&e), "directions_count"),
          "finish: %s", api_error_code(&e));
    api_request_free(&r);
}

static const struct test_case cases[] = {
    {"dense directions are read without cJSON, with the same errors",
     test_dense_directions_are_cut},
    {"the cut reads the mesh cJSON reads", test_cut_reads_as_cjson_does},
    {"malformed arrays: malformed_json or malformed_json_mesh", test_malformed_arrays_are_refused},
    {"--max-vertices stops the reading of vertices and faces", test_limit_stops_the_reading},
    {"a request document reads alike around the cut arrays", test_request_document_reads_alike},
};

int main(int argc, char **argv)
{
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

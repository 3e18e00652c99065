/*
 * test_topology.c -- mesh validation, one-rings, the boundary loop and its
 * placement on the unit square (core/topology.c, core/boundary.c).
 *
 * [N] docs/conventions.md, "Orientation", "Boundary loop", "Corners".
 *
 * Every validation error is read from a fixture in tests/data (with the
 * tests' own OBJ reader, tests/support/mesh_load: the api/ reader is not used
 * so that this tests core/ alone)
 * and checked by status and element. The properties of rings and loops are
 * checked against facts recomputed here from the face list.
 */
#include "core/boundary.h"
#include "core/topology.h"
#include "tests/support/mesh_gen.h"
#include "tests/support/mesh_load.h"
#include "tests/support/testlib.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static bool load_fixture(const char *name, struct test_mesh *m)
{
    char path[512];
    snprintf(path, sizeof path, "tests/data/%s", name);
    bool ok = test_mesh_load_obj(path, m) == 0;
    CHECK(ok, "cannot read %s (tests run from the repository root)", path);
    return ok;
}

static bool load_shared(const char *name, struct test_mesh *m)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", test_meshes_dir(), name);
    bool ok = test_mesh_load_obj(path, m) == 0;
    CHECK(ok, "cannot read %s", path);
    return ok;
}

static const char *const shared_meshes[] = {"nefertiti.obj", "patch-01.obj", "bunny_patch_2k.obj",
                                            "mushroom.obj"};
#define N_SHARED ((int)(sizeof shared_meshes / sizeof shared_meshes[0]))

#define PI 3.14159265358979323846

/* An n x m grid wrapped into a torus (closed, V-E+F = 0). */
static void make_torus(int n, int mm, struct test_mesh *m)
{
    m->nv = n * mm;
    m->nf = 2 * n * mm;
    m->xyz = malloc((size_t)m->nv * 3 * sizeof *m->xyz);
    m->tri = malloc((size_t)m->nf * 3 * sizeof *m->tri);
    for (int j = 0; j < mm; j++)
        for (int i = 0; i < n; i++) {
            double u = 2 * PI * i / n, w = 2 * PI * j / mm, r = 3 + cos(w);
            double *p = m->xyz + 3 * (j * n + i);
            p[0] = r * cos(u);
            p[1] = r * sin(u);
            p[2] = sin(w);
        }
    int *t = m->tri;
    for (int j = 0; j < mm; j++)
        for (int i = 0; i < n; i++) {
            int a = j * n + i, b = j * n + (i + 1) % n, c = ((j + 1) % mm) * n + (i + 1) % n,
                d = ((j + 1) % mm) * n + i;
            int f[6] = {a, b, c, a, c, d};
            memcpy(t, f, sizeof f);
            t += 6;
        }
}

static void expect_error(const char *fixture, enum ap_status want, long element)
{
    struct test_mesh m;
    struct ap_topology t;
    struct ap_error err = {AP_OK, -2, ""};
    if (!load_fixture(fixture, &m))
        return;
    struct ap_mesh am = test_mesh_view(&m);
    enum ap_status st = ap_topology_build(&am, &t, &err);
    CHECK(st == want, "%s: status %s, want %s (%s)", fixture, ap_status_code(st),
          ap_status_code(want), err.detail);
    CHECK(err.status == want, "%s: err.status %d", fixture, (int)err.status);
    CHECK(err.element == element, "%s: element %ld, want %ld (%s)", fixture, err.element, element,
          err.detail);
    CHECK(err.detail[0] != '\0', "%s: empty detail", fixture);
    CHECK(t.ring_start == NULL && t.loop == NULL, "%s: failure left arrays in *t", fixture);
    ap_topology_free(&t);
    test_mesh_free(&m);
}

static void test_index_out_of_range(void)
{
    expect_error("index_out_of_range.obj", AP_EINDEX, 1);
}

static void test_nan_coordinate(void)
{
    expect_error("nan_coordinate.obj", AP_ENONFINITE, 2);
}

static void test_repeated_vertex(void)
{
    expect_error("repeated_vertex.obj", AP_EREPEATED, 1);
}

static void test_zero_area(void)
{
    expect_error("zero_area.obj", AP_EZEROAREA, 1);
}

static void test_nonmanifold_edge(void)
{
    expect_error("nonmanifold_edge.obj", AP_ENONMANIFOLD_EDGE, 2);
}

static void test_flipped_face(void)
{
    expect_error("flipped_face.obj", AP_EORIENTATION, 7);
}

static void test_unreferenced_vertex(void)
{
    expect_error("unreferenced_vertex.obj", AP_EUNREFERENCED, 2);
}

static void test_bowtie(void)
{
    expect_error("bowtie.obj", AP_ENONMANIFOLD_VERTEX, 2);
}

static void test_bowtie_closed_fans(void)
{
    expect_error("bowtie_closed_fans.obj", AP_ENONMANIFOLD_VERTEX, 4);
}

static void test_two_components(void)
{
    expect_error("two_components.obj", AP_ECOMPONENTS, 3);
}

static void test_closed_tetra(void)
{
    expect_error("closed_tetra.obj", AP_ECLOSED, -1);
}

static void test_annulus(void)
{
    expect_error("annulus.obj", AP_EBOUNDARIES, 4);
}

static enum ap_status build_inline(int nv, const double *xyz, int nf, const int *tri,
                                   struct ap_error *err)
{
    struct ap_mesh am = {nv, nf, xyz, tri};
    struct ap_topology t;
    enum ap_status st = ap_topology_build(&am, &t, err);
    ap_topology_free(&t);
    return st;
}

static void test_empty_and_infinite(void)
{
    static const double xyz[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    static const int tri[6] = {0, 1, 2, 0, 2, 3};
    struct ap_error err;
    CHECK(build_inline(0, xyz, 2, tri, &err) == AP_EEMPTY, "no vertices");
    CHECK(build_inline(4, xyz, 0, tri, &err) == AP_EEMPTY, "no faces");
    double bad[12];
    memcpy(bad, xyz, sizeof bad);
    bad[11] = -INFINITY;
    CHECK(build_inline(4, bad, 2, tri, &err) == AP_ENONFINITE && err.element == 3,
          "-inf z of vertex 3: %s", err.detail);
    CHECK(build_inline(4, xyz, 2, tri, &err) == AP_OK, "the square itself: %s", err.detail);
}

/* Zero area is relative to the mesh's scale: twice-area <= 1e-14 * scale^2,
 * here scale^2 = L^2 + (L + h)^2 ~ 2 L^2, so a sliver of height h over a
 * base L is zero when h <= 2e-14 L. */
static void test_zero_area_is_relative(void)
{
    const double L = 1e3;
    double xyz[12] = {0, 0, 0, L, 0, 0, L / 2, 0, 0, L / 2, -L, 0};
    static const int tri[6] = {0, 1, 2, 0, 3, 1};
    struct ap_error err;
    xyz[7] = 1e-11; /* h = 1e-14 L: below */
    CHECK(build_inline(4, xyz, 2, tri, &err) == AP_EZEROAREA && err.element == 0, "%s", err.detail);
    xyz[7] = 1e-10; /* h = 1e-13 L: above */
    CHECK(build_inline(4, xyz, 2, tri, &err) == AP_OK, "%s", err.detail);
    for (int i = 0; i < 12; i++)
        xyz[i] *= 1e-9; /* the same shape at any size */
    CHECK(build_inline(4, xyz, 2, tri, &err) == AP_OK, "scaled down: %s", err.detail);
}

/* topology.h lists the checks in order: a mesh with two faults reports the
 * earlier kind even when its face comes later. */
static void test_check_order(void)
{
    static const double xyz[15] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 1};
    struct ap_error err;
    /* face 0 repeats a vertex, face 1 is out of range: index first */
    static const int t1[6] = {0, 0, 1, 0, 2, 7};
    CHECK(build_inline(4, xyz, 2, t1, &err) == AP_EINDEX && err.element == 1, "%s", err.detail);
    /* face 0 is flipped against face 1, and edge 0-2 has four faces */
    static const int t2[12] = {0, 2, 1, 0, 2, 3, 2, 0, 4, 0, 2, 4};
    CHECK(build_inline(5, xyz, 4, t2, &err) == AP_ENONMANIFOLD_EDGE, "%s", err.detail);
    /* flipped face 0 and unreferenced vertex 4: orientation first */
    static const int t3[6] = {0, 2, 1, 0, 2, 3};
    CHECK(build_inline(5, xyz, 2, t3, &err) == AP_EORIENTATION && err.element == 1, "%s",
          err.detail);
}

/* Faults on an edge are found whichever way its faces run: here the faces
 * at fault traverse the edge from its larger vertex to its smaller one. */
static void test_edge_faults_either_direction(void)
{
    static const double xyz[15] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 1};
    struct ap_error err;
    /* faces 0 and 1 both traverse 2 -> 0 */
    static const int t1[6] = {0, 1, 2, 0, 3, 2};
    CHECK(build_inline(4, xyz, 2, t1, &err) == AP_EORIENTATION && err.element == 1, "%s",
          err.detail);
    /* edge 0-1 has faces 0, 1, 2; faces 0 and 1 traverse 1 -> 0 */
    static const int t2[9] = {1, 0, 2, 1, 0, 3, 0, 1, 4};
    CHECK(build_inline(5, xyz, 3, t2, &err) == AP_ENONMANIFOLD_EDGE && err.element == 2, "%s",
          err.detail);
}

/* A torus is closed (V-E+F = 0); with one face removed it has one boundary
 * loop but a handle: not a disk, V-E+F = -1. */
static void test_torus(void)
{
    struct test_mesh m;
    struct ap_error err;
    make_torus(8, 6, &m);
    CHECK(build_inline(m.nv, m.xyz, m.nf, m.tri, &err) == AP_ECLOSED, "%s", err.detail);
    CHECK(build_inline(m.nv, m.xyz, m.nf - 1, m.tri, &err) == AP_EGENUS, "%s", err.detail);
    test_mesh_free(&m);
}

/* --- facts recomputed from the face list ------------------------------- */

struct edge {
    int lo, hi, faces;
};

static int edge_cmp(const void *a, const void *b)
{
    const struct edge *x = a, *y = b;
    if (x->lo != y->lo)
        return x->lo < y->lo ? -1 : 1;
    return (x->hi > y->hi) - (x->hi < y->hi);
}

/* The distinct undirected edges with their face counts, sorted. */
static struct edge *edge_list(const struct test_mesh *m, int *ne)
{
    struct edge *e = malloc((size_t)m->nf * 3 * sizeof *e);
    int n = 0;
    for (int c = 0; c < 3 * m->nf; c++) {
        int a = m->tri[c], b = m->tri[c % 3 == 2 ? c - 2 : c + 1];
        e[c].lo = a < b ? a : b;
        e[c].hi = a < b ? b : a;
        e[c].faces = 1;
    }
    qsort(e, (size_t)m->nf * 3, sizeof *e, edge_cmp);
    for (int i = 0; i < 3 * m->nf; i++) {
        if (n > 0 && edge_cmp(&e[n - 1], &e[i]) == 0)
            e[n - 1].faces++;
        else
            e[n++] = e[i];
    }
    *ne = n;
    return e;
}

static int edge_faces(const struct edge *e, int ne, int a, int b)
{
    struct edge key = {a < b ? a : b, a < b ? b : a, 0};
    const struct edge *hit = bsearch(&key, e, (size_t)ne, sizeof *e, edge_cmp);
    return hit ? hit->faces : 0;
}

static bool is_rotation(const int *f, int a, int b, int c)
{
    return (f[0] == a && f[1] == b && f[2] == c) || (f[1] == a && f[2] == b && f[0] == c) ||
           (f[2] == a && f[0] == b && f[1] == c);
}

/* The ring of every vertex against [N] "Orientation" and topology.h. */
static void check_rings(const char *name, const struct test_mesh *m, const struct ap_topology *t,
                        const struct edge *e, int ne)
{
    int *deg = calloc((size_t)m->nv, sizeof *deg), *seen = calloc((size_t)m->nf, sizeof *seen);
    int bad = 0;
    for (int c = 0; c < 3 * m->nf; c++)
        deg[m->tri[c]]++;
    for (int v = 0; v < m->nv && bad < 5; v++) {
        int s = t->ring_start[v], n = t->ring_start[v + 1] - s;
        bool boundary = t->is_boundary[v];
        int nt = boundary ? n - 1 : n; /* ring triangles */
        if (n != deg[v] + (boundary ? 1 : 0)) {
            CHECK(0, "%s: vertex %d ring has %d entries for %d faces", name, v, n, deg[v]);
            bad++;
            continue;
        }
        for (int k = 0; k < nt; k++) {
            int f = t->ring_face[s + k], a = t->ring_vert[s + k], b = t->ring_vert[s + (k + 1) % n];
            if (f < 0 || f >= m->nf || !is_rotation(m->tri + 3 * f, v, a, b) || seen[f] == v + 1) {
                CHECK(0, "%s: vertex %d, ring triangle %d (face %d) is not (v, v_k, v_k+1)", name,
                      v, k, f);
                bad++;
                break;
            }
            seen[f] = v + 1;
        }
        if (boundary) {
            int first = t->ring_vert[s], last = t->ring_vert[s + n - 1];
            CHECK(t->ring_face[s + n - 1] == -1, "%s: boundary vertex %d last ring face %d", name,
                  v, t->ring_face[s + n - 1]);
            CHECK(edge_faces(e, ne, v, first) == 1 && edge_faces(e, ne, v, last) == 1,
                  "%s: boundary vertex %d ring does not run from boundary edge to boundary edge",
                  name, v);
        }
    }
    free(deg);
    free(seen);
}

/* The loop: starts at the smallest boundary vertex, visits every boundary
 * vertex once, and each step loop[i] -> loop[i+1] is a boundary edge that a
 * face traverses in that direction (the face, hence the interior, on the
 * left). is_boundary is the set of vertices on one-face edges. */
static void check_loop(const char *name, const struct test_mesh *m, const struct ap_topology *t,
                       const struct edge *e, int ne)
{
    bool *on = calloc((size_t)m->nv, sizeof *on), *visited = calloc((size_t)m->nv, 1);
    int nb = 0, first = -1;
    for (int i = 0; i < ne; i++)
        if (e[i].faces == 1)
            on[e[i].lo] = on[e[i].hi] = true;
    for (int v = 0; v < m->nv; v++) {
        CHECK(on[v] == t->is_boundary[v], "%s: is_boundary[%d]", name, v);
        nb += on[v];
        if (on[v] && first < 0)
            first = v;
    }
    CHECK(t->n_boundary == nb && t->n_interior == m->nv - nb, "%s: %d boundary, %d interior", name,
          t->n_boundary, t->n_interior);
    CHECK(t->loop[0] == first, "%s: loop starts at %d, smallest boundary vertex is %d", name,
          t->loop[0], first);
    for (int i = 0; i < t->n_boundary && i < nb; i++) {
        int a = t->loop[i], b = t->loop[(i + 1) % nb];
        bool directed = false;
        CHECK(on[a] && !visited[a], "%s: loop[%d] = %d repeats or is not boundary", name, i, a);
        visited[a] = true;
        for (int f = 0; f < m->nf && !directed; f++)
            for (int j = 0; j < 3; j++)
                if (m->tri[3 * f + j] == a && m->tri[3 * f + (j + 1) % 3] == b)
                    directed = true;
        CHECK(directed && edge_faces(e, ne, a, b) == 1,
              "%s: loop step %d -> %d is not a boundary edge in face orientation", name, a, b);
    }
    for (int v = 0, n = 0; v < m->nv; v++) {
        if (on[v]) {
            CHECK(t->interior_index[v] == -1, "%s: boundary %d has a row", name, v);
        } else {
            CHECK(t->interior_index[v] == n && t->interior_vertex[n] == v,
                  "%s: interior vertex %d numbered %d, want %d", name, v, t->interior_index[v], n);
            n++;
        }
    }
    free(on);
    free(visited);
}

static void test_shared_meshes_are_disks(void)
{
    for (int i = 0; i < N_SHARED; i++) {
        struct test_mesh m;
        struct ap_topology t;
        struct ap_error err;
        int ne;
        if (!load_shared(shared_meshes[i], &m))
            continue;
        struct ap_mesh am = test_mesh_view(&m);
        enum ap_status st = ap_topology_build(&am, &t, &err);
        CHECK(st == AP_OK, "%s: %s", shared_meshes[i], err.detail);
        if (st == AP_OK) {
            struct edge *e = edge_list(&m, &ne);
            CHECK(m.nv - ne + m.nf == 1, "%s: V-E+F = %d", shared_meshes[i], m.nv - ne + m.nf);
            CHECK(t.nv == m.nv && t.nf == m.nf, "%s: sizes", shared_meshes[i]);
            CHECK(t.scale > 0, "%s: scale %g", shared_meshes[i], t.scale);
            check_rings(shared_meshes[i], &m, &t, e, ne);
            check_loop(shared_meshes[i], &m, &t, e, ne);
            free(e);
        }
        ap_topology_free(&t);
        ap_topology_free(&t); /* idempotent */
        test_mesh_free(&m);
    }
}

/* The same input gives the same arrays (the ring start is deterministic). */
static void test_deterministic(void)
{
    struct test_mesh m;
    if (!load_shared("patch-01.obj", &m))
        return;
    struct ap_mesh am = test_mesh_view(&m);
    struct ap_topology a, b;
    struct ap_error err;
    CHECK(ap_topology_build(&am, &a, &err) == AP_OK, "%s", err.detail);
    CHECK(ap_topology_build(&am, &b, &err) == AP_OK, "%s", err.detail);
    if (a.ring_start && b.ring_start) {
        size_t n = (size_t)a.ring_start[m.nv];
        CHECK(memcmp(a.ring_start, b.ring_start, (size_t)(m.nv + 1) * sizeof(int)) == 0 &&
                  memcmp(a.ring_vert, b.ring_vert, n * sizeof(int)) == 0 &&
                  memcmp(a.ring_face, b.ring_face, n * sizeof(int)) == 0 &&
                  memcmp(a.loop, b.loop, (size_t)a.n_boundary * sizeof(int)) == 0,
              "two builds differ");
    }
    ap_topology_free(&a);
    ap_topology_free(&b);
    test_mesh_free(&m);
}

/* The flat grid: the loop runs counter-clockwise in the plane, every loop
 * edge's face lies to its left, and the grid's own rings are closed. */
static void test_flat_grid_loop(void)
{
    struct test_mesh m;
    struct ap_topology t;
    struct ap_error err;
    int ne;
    CHECK(test_mesh_square(21, 0.0, 7, &m) == 0, "out of memory");
    struct ap_mesh am = test_mesh_view(&m);
    CHECK(ap_topology_build(&am, &t, &err) == AP_OK, "%s", err.detail);
    if (!t.loop) {
        test_mesh_free(&m);
        return;
    }
    struct edge *e = edge_list(&m, &ne);
    check_rings("grid", &m, &t, e, ne);
    check_loop("grid", &m, &t, e, ne);
    CHECK(t.n_boundary == 80 && t.n_interior == 361, "grid: %d boundary", t.n_boundary);
    double area = 0;
    for (int i = 0; i < t.n_boundary; i++) {
        const double *p = m.xyz + 3 * t.loop[i], *q = m.xyz + 3 * t.loop[(i + 1) % t.n_boundary];
        area += p[0] * q[1] - q[0] * p[1];
    }
    CHECK(fabs(area / 2 - 1.0) < 1e-12, "grid: loop's signed area %g, want +1", area / 2);
    /* the interior on the left: the face's third vertex left of each loop edge */
    for (int i = 0; i < t.n_boundary; i++) {
        int a = t.loop[i], b = t.loop[(i + 1) % t.n_boundary], s = t.ring_start[a];
        int f = t.ring_face[s], c = -1;
        CHECK(t.ring_vert[s] == b, "grid: ring of %d does not start at the next loop vertex", a);
        for (int j = 0; j < 3; j++)
            if (m.tri[3 * f + j] != a && m.tri[3 * f + j] != b)
                c = m.tri[3 * f + j];
        const double *pa = m.xyz + 3 * a, *pb = m.xyz + 3 * b, *pc = m.xyz + 3 * c;
        double cross = (pb[0] - pa[0]) * (pc[1] - pa[1]) - (pb[1] - pa[1]) * (pc[0] - pa[0]);
        CHECK(cross > 0, "grid: interior is not left of loop edge %d -> %d", a, b);
    }
    free(e);
    ap_topology_free(&t);
    test_mesh_free(&m);
}

/* --- the boundary on the square ----------------------------------------- */

static double dist3(const double *xyz, int a, int b)
{
    const double *p = xyz + 3 * a, *q = xyz + 3 * b;
    return sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                (p[2] - q[2]) * (p[2] - q[2]));
}

static int loop_pos(const struct ap_topology *t, int v)
{
    for (int i = 0; i < t->n_boundary; i++)
        if (t->loop[i] == v)
            return i;
    return -1;
}

/* Corners exact, side vertices with their fixed coordinate exactly 0 or 1,
 * strictly monotone along each side and at the 3D arc-length fraction, the
 * loop's UV signed area +1 (counter-clockwise), side_mask bits right. */
static void check_square(const char *name, const struct test_mesh *m, const struct ap_topology *t,
                         const double *uv, const unsigned char *mask, const int c[4])
{
    static const double cu[4] = {0, 1, 1, 0}, cv[4] = {0, 0, 1, 1};
    static const unsigned char bit[4] = {AP_SIDE_BOTTOM, AP_SIDE_RIGHT, AP_SIDE_TOP, AP_SIDE_LEFT};
    int nb = t->n_boundary, base = loop_pos(t, c[0]), pos[5];
    CHECK(base >= 0, "%s: corner 0 not on the loop", name);
    if (base < 0)
        return;
    for (int i = 0; i < 4; i++) {
        int p = loop_pos(t, c[i]);
        pos[i] = (p - base + nb) % nb;
        CHECK(p >= 0, "%s: corner %d not on loop", name, i);
        CHECK(uv[2 * c[i]] == cu[i] && uv[2 * c[i] + 1] == cv[i], "%s: corner %d at (%g, %g)", name,
              i, uv[2 * c[i]], uv[2 * c[i] + 1]);
        CHECK(mask[c[i]] == (bit[i] | bit[(i + 3) % 4]), "%s: corner %d mask %d", name, i,
              mask[c[i]]);
    }
    pos[4] = nb;
    CHECK(pos[0] == 0 && pos[0] < pos[1] && pos[1] < pos[2] && pos[2] < pos[3],
          "%s: corners out of loop order (%d %d %d %d)", name, pos[0], pos[1], pos[2], pos[3]);
    for (int i = 0; i < 4; i++) {
        double len = 0, s = 0, prev = -1;
        for (int p = pos[i]; p < pos[i + 1]; p++)
            len += dist3(m->xyz, t->loop[(base + p) % nb], t->loop[(base + p + 1) % nb]);
        for (int p = pos[i] + 1; p < pos[i + 1]; p++) {
            int v = t->loop[(base + p) % nb];
            double u = uv[2 * v], w = uv[2 * v + 1], along;
            s += dist3(m->xyz, t->loop[(base + p - 1) % nb], v);
            bool fixed = i == 0 ? w == 0.0 : i == 1 ? u == 1.0 : i == 2 ? w == 1.0 : u == 0.0;
            along = i == 0 ? u : i == 1 ? w : i == 2 ? 1 - u : 1 - w;
            CHECK(fixed, "%s: side %d vertex %d at (%.17g, %.17g)", name, i, v, u, w);
            CHECK(along > prev && along > 0 && along < 1, "%s: side %d not monotone at %d", name, i,
                  v);
            CHECK(fabs(along - s / len) < 1e-12, "%s: side %d vertex %d at %g, arc length says %g",
                  name, i, v, along, s / len);
            CHECK(mask[v] == bit[i], "%s: vertex %d mask %d", name, v, mask[v]);
            prev = along;
        }
    }
    double area = 0;
    for (int i = 0; i < nb; i++) {
        int a = t->loop[i], b = t->loop[(i + 1) % nb];
        area += uv[2 * a] * uv[2 * b + 1] - uv[2 * b] * uv[2 * a + 1];
    }
    CHECK(fabs(area / 2 - 1.0) < 1e-12, "%s: loop's UV signed area %.15g, want +1", name, area / 2);
    for (int v = 0; v < m->nv; v++)
        if (!t->is_boundary[v])
            CHECK(mask[v] == 0, "%s: interior vertex %d has mask %d", name, v, mask[v]);
}

/* [N] "Corners": each default corner k is, among the loop positions it may
 * take (after corner k-1, leaving room for the rest), one nearest to k/4 of
 * the loop's arc length from loop[0]; corner 0 is loop[0]. */
static void check_default_corners(const char *name, const struct test_mesh *m,
                                  const struct ap_topology *t, const int c[4])
{
    int nb = t->n_boundary, prev = 0;
    double *s = malloc((size_t)(nb + 1) * sizeof *s);
    s[0] = 0;
    for (int i = 0; i < nb; i++)
        s[i + 1] = s[i] + dist3(m->xyz, t->loop[i], t->loop[(i + 1) % nb]);
    CHECK(c[0] == t->loop[0], "%s: corner 0 is %d, loop starts at %d", name, c[0], t->loop[0]);
    for (int k = 1; k < 4; k++) {
        int p = loop_pos(t, c[k]);
        double target = s[nb] * k / 4;
        CHECK(p > prev && p <= nb - (4 - k), "%s: corner %d at loop position %d after %d", name, k,
              p, prev);
        for (int q = prev + 1; q <= nb - (4 - k) && p > prev; q++)
            CHECK(fabs(s[p] - target) <= fabs(s[q] - target), "%s: corner %d at %d, %d is nearer",
                  name, k, p, q);
        prev = p > prev ? p : prev;
    }
    free(s);
}

static void test_default_corners_shared(void)
{
    for (int i = 0; i < N_SHARED; i++) {
        struct test_mesh m;
        struct ap_topology t;
        struct ap_error err;
        int c[4];
        if (!load_shared(shared_meshes[i], &m))
            continue;
        struct ap_mesh am = test_mesh_view(&m);
        if (ap_topology_build(&am, &t, &err) != AP_OK) {
            CHECK(0, "%s: %s", shared_meshes[i], err.detail);
            test_mesh_free(&m);
            continue;
        }
        double *uv = malloc((size_t)m.nv * 2 * sizeof *uv);
        unsigned char *mask = malloc((size_t)m.nv);
        memset(mask, 0xff, (size_t)m.nv);
        enum ap_status st = ap_boundary_to_square(&am, &t, NULL, uv, mask, c, &err);
        CHECK(st == AP_OK, "%s: %s", shared_meshes[i], err.detail);
        if (st == AP_OK) {
            check_default_corners(shared_meshes[i], &m, &t, c);
            check_square(shared_meshes[i], &m, &t, uv, mask, c);
        }
        free(uv);
        free(mask);
        ap_topology_free(&t);
        test_mesh_free(&m);
    }
}

/* On the flat 21x21 grid all four sides have 20 equal edges, so the default
 * corners are the grid's corners and every boundary vertex lands on its own
 * (x, y). */
static void test_grid_square_is_identity(void)
{
    struct test_mesh m;
    struct ap_topology t;
    struct ap_error err;
    int c[4];
    CHECK(test_mesh_square(21, 0.0, 11, &m) == 0, "out of memory");
    struct ap_mesh am = test_mesh_view(&m);
    CHECK(ap_topology_build(&am, &t, &err) == AP_OK, "%s", err.detail);
    double *uv = calloc((size_t)m.nv * 2, sizeof *uv);
    unsigned char *mask = calloc((size_t)m.nv, 1);
    if (t.loop && ap_boundary_to_square(&am, &t, NULL, uv, mask, c, &err) == AP_OK) {
        CHECK(c[0] == 0 && c[1] == 20 && c[2] == 440 && c[3] == 420, "corners %d %d %d %d", c[0],
              c[1], c[2], c[3]);
        for (int i = 0; i < t.n_boundary; i++) {
            int v = t.loop[i];
            CHECK(fabs(uv[2 * v] - m.xyz[3 * v]) < 1e-12 &&
                      fabs(uv[2 * v + 1] - m.xyz[3 * v + 1]) < 1e-12,
                  "vertex %d at (%g, %g), not at its position", v, uv[2 * v], uv[2 * v + 1]);
        }
        check_square("grid", &m, &t, uv, mask, c);
    } else {
        CHECK(0, "grid: %s", err.detail);
    }
    free(uv);
    free(mask);
    ap_topology_free(&t);
    test_mesh_free(&m);
}

static enum ap_status place(const struct test_mesh *m, const struct ap_topology *t,
                            const int *corners, int used[4], struct ap_error *err)
{
    struct ap_mesh am = test_mesh_view(m);
    double *uv = malloc((size_t)m->nv * 2 * sizeof *uv);
    unsigned char *mask = malloc((size_t)m->nv);
    enum ap_status st = ap_boundary_to_square(&am, t, corners, uv, mask, used, err);
    if (st == AP_OK)
        check_square("explicit", m, t, uv, mask, used);
    free(uv);
    free(mask);
    return st;
}

static void test_explicit_corners(void)
{
    struct test_mesh m;
    struct ap_topology t;
    struct ap_error err;
    int d[4], used[4];
    if (!load_shared("nefertiti.obj", &m))
        return;
    struct ap_mesh am = test_mesh_view(&m);
    if (ap_topology_build(&am, &t, &err) != AP_OK) {
        CHECK(0, "%s", err.detail);
        test_mesh_free(&m);
        return;
    }
    CHECK(place(&m, &t, NULL, d, &err) == AP_OK, "%s", err.detail);

    /* in loop order, starting anywhere: accepted and reported as given */
    int rot[4] = {d[2], d[3], d[0], d[1]};
    CHECK(place(&m, &t, rot, used, &err) == AP_OK, "rotated: %s", err.detail);
    CHECK(memcmp(used, rot, sizeof used) == 0, "corners used differ from those given");
    int other[4] = {t.loop[3], t.loop[10], t.loop[11], t.loop[t.n_boundary - 1]};
    CHECK(place(&m, &t, other, used, &err) == AP_OK, "%s", err.detail);

    int swapped[4] = {d[0], d[2], d[1], d[3]};
    CHECK(place(&m, &t, swapped, used, &err) == AP_ECORNERS && err.element == 2, "out of order: %s",
          err.detail);
    int reversed[4] = {d[3], d[2], d[1], d[0]};
    CHECK(place(&m, &t, reversed, used, &err) == AP_ECORNERS && err.element == 2, "clockwise: %s",
          err.detail);

    int inner = t.interior_vertex[0];
    int interior[4] = {d[0], inner, d[2], d[3]};
    CHECK(place(&m, &t, interior, used, &err) == AP_ECORNERS && err.element == 1,
          "interior vertex: %s", err.detail);
    int repeat[4] = {d[0], d[1], d[1], d[3]};
    CHECK(place(&m, &t, repeat, used, &err) == AP_ECORNERS && err.element == 2, "repeat: %s",
          err.detail);
    int range[4] = {d[0], d[1], d[2], m.nv};
    CHECK(place(&m, &t, range, used, &err) == AP_ECORNERS && err.element == 3, "range: %s",
          err.detail);
    int negative[4] = {-1, d[1], d[2], d[3]};
    CHECK(place(&m, &t, negative, used, &err) == AP_ECORNERS && err.element == 0, "negative: %s",
          err.detail);
    ap_topology_free(&t);
    test_mesh_free(&m);
}

/* Three boundary vertices cannot hold four corners. */
static void test_short_loop(void)
{
    static const double xyz[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.3, 0.3, 0.1};
    static const int tri[9] = {0, 1, 3, 1, 2, 3, 2, 0, 3};
    struct test_mesh m = {4, 3, (double *)xyz, (int *)tri};
    struct ap_mesh am = test_mesh_view(&m);
    struct ap_topology t;
    struct ap_error err;
    int used[4];
    CHECK(ap_topology_build(&am, &t, &err) == AP_OK, "%s", err.detail);
    CHECK(t.n_boundary == 3 && t.n_interior == 1, "%d boundary", t.n_boundary);
    CHECK(place(&m, &t, NULL, used, &err) == AP_ECORNERS && err.element == -1, "%s", err.detail);
    ap_topology_free(&t);
}

/* A boundary of exactly four vertices: each is a corner. */
static void test_four_vertex_loop(void)
{
    static const double xyz[15] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 0.2};
    static const int tri[12] = {0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
    struct test_mesh m = {5, 4, (double *)xyz, (int *)tri};
    struct ap_mesh am = test_mesh_view(&m);
    struct ap_topology t;
    struct ap_error err;
    int used[4];
    CHECK(ap_topology_build(&am, &t, &err) == AP_OK, "%s", err.detail);
    CHECK(place(&m, &t, NULL, used, &err) == AP_OK, "%s", err.detail);
    CHECK(used[0] == 0 && used[1] == 1 && used[2] == 2 && used[3] == 3, "corners %d %d %d %d",
          used[0], used[1], used[2], used[3]);
    ap_topology_free(&t);
}

/* Default corners: a tie between two loop vertices goes to the earlier one.
 * A 2x1 rectangle of unit edges: the loop 0..5 has arc lengths 0..5 of 6,
 * so the quarter marks 1.5 and 4.5 fall midway between vertices and the
 * half mark 3 on vertex 3. */
static void test_default_corner_ties(void)
{
    static const double xyz[18] = {0, 0, 0, 1, 0, 0, 2, 0, 0, 2, 1, 0, 1, 1, 0, 0, 1, 0};
    static const int tri[12] = {0, 1, 4, 0, 4, 5, 1, 2, 3, 1, 3, 4};
    struct test_mesh m = {6, 4, (double *)xyz, (int *)tri};
    struct ap_mesh am = test_mesh_view(&m);
    struct ap_topology t;
    struct ap_error err;
    int used[4];
    CHECK(ap_topology_build(&am, &t, &err) == AP_OK, "%s", err.detail);
    CHECK(place(&m, &t, NULL, used, &err) == AP_OK, "%s", err.detail);
    CHECK(used[0] == 0 && used[1] == 1 && used[2] == 3 && used[3] == 4, "corners %d %d %d %d",
          used[0], used[1], used[2], used[3]);
    ap_topology_free(&t);
}

/* Default corners leave room for the corners still to come: on this
 * pentagon the closing edge 4 -> 0 is nearly half the loop, so vertex 4 is
 * the one nearest the half mark, but corner 2 must stop at vertex 3 for
 * corner 3 to exist. */
static void test_default_corners_leave_room(void)
{
    static const double xyz[18] = {0, 0, 0, 2, -1, 0, 5, -1.2, 0, 9, -0.5, 0, 10, 0, 0, 5, -0.4, 0};
    static const int tri[15] = {0, 1, 5, 1, 2, 5, 2, 3, 5, 3, 4, 5, 4, 0, 5};
    struct test_mesh m = {6, 5, (double *)xyz, (int *)tri};
    struct ap_mesh am = test_mesh_view(&m);
    struct ap_topology t;
    struct ap_error err;
    int used[4];
    CHECK(ap_topology_build(&am, &t, &err) == AP_OK, "%s", err.detail);
    CHECK(t.n_boundary == 5, "%d boundary vertices", t.n_boundary);
    CHECK(place(&m, &t, NULL, used, &err) == AP_OK, "%s", err.detail);
    CHECK(used[0] == 0 && used[1] == 2 && used[2] == 3 && used[3] == 4, "corners %d %d %d %d",
          used[0], used[1], used[2], used[3]);
    ap_topology_free(&t);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"index out of range names the face (fixture)", test_index_out_of_range},
        {"non-finite coordinate names the vertex (fixture)", test_nan_coordinate},
        {"repeated vertex names the face (fixture)", test_repeated_vertex},
        {"zero-area face names the face (fixture)", test_zero_area},
        {"edge with three faces names the third (fixture)", test_nonmanifold_edge},
        {"flipped face is inconsistent orientation (fixture)", test_flipped_face},
        {"unreferenced vertex names the vertex (fixture)", test_unreferenced_vertex},
        {"bow-tie vertex is non-manifold (fixture)", test_bowtie},
        {"apex of two closed fans is non-manifold (fixture)", test_bowtie_closed_fans},
        {"two components name a vertex apart from vertex 0 (fixture)", test_two_components},
        {"closed tetrahedron has no boundary (fixture)", test_closed_tetra},
        {"annulus has two boundary loops (fixture)", test_annulus},
        {"empty mesh and infinite coordinate", test_empty_and_infinite},
        {"zero area is relative to the bounding-box diagonal", test_zero_area_is_relative},
        {"checks run in the order topology.h lists", test_check_order},
        {"edge faults are found whichever way the faces run", test_edge_faults_either_direction},
        {"torus is closed; torus minus a face is not a disk", test_torus},
        {"shared meshes: V-E+F = 1, rings are faces in order, loop ccw",
         test_shared_meshes_are_disks},
        {"topology is deterministic", test_deterministic},
        {"flat grid: loop counter-clockwise, interior on the left", test_flat_grid_loop},
        {"default corners: nearest arc-length quarters, in order; sides by arc length",
         test_default_corners_shared},
        {"flat grid boundary maps onto itself", test_grid_square_is_identity},
        {"explicit corners: loop order from any start; bad ones named", test_explicit_corners},
        {"a loop of 3 vertices cannot take 4 corners", test_short_loop},
        {"a loop of 4 vertices: all are corners", test_four_vertex_loop},
        {"default corners: ties go to the earlier vertex", test_default_corner_ties},
        {"default corners leave room for the corners to come", test_default_corners_leave_room},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

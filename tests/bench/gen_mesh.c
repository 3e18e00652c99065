/*
 * gen_mesh.c -- benchmark inputs: a bumpy height-field disk patch of about N
 * vertices, and a radial direction field (one "x y z" line per face) for it or
 * for any OBJ mesh.
 *
 *   gen_mesh disk N MESH.obj DIRS.txt    write the patch and its radial field
 *   gen_mesh radial MESH.obj DIRS.txt    write a radial field for an OBJ mesh
 *
 * The patch: concentric rings k = 0..n of 6k vertices (1 + 3n(n+1) in all) on
 * the unit disk, neighbouring rings stitched by angle into counter-clockwise
 * triangles (seen from +z), interior vertices jittered by 0.15 of the ring
 * spacing, lifted to z = a bumpy sum of sines. A height field over a disk is a
 * topological disk whatever the bumps. The field: per face, the unit vector
 * from the mesh's vertex centroid to the face's centroid ((1,0,0) if they
 * coincide); the core projects it onto each face plane.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double PI = 3.14159265358979323846;

struct gmesh {
    int nv, nf;
    double *xyz;
    int *tri;
};

static void gmesh_free(struct gmesh *m)
{
    free(m->xyz);
    free(m->tri);
    m->xyz = NULL;
    m->tri = NULL;
}

/* Deterministic xorshift64*: the same N gives the same file everywhere. */
static double rnd(unsigned long long *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return (double)((*s * 2685821657736338717ULL) >> 11) / 9007199254740992.0;
}

static double height(double x, double y)
{
    return 0.08 * sin(7.0 * x + 0.3) * cos(5.0 * y - 0.2) + 0.03 * sin(19.0 * x * y + 1.0) +
           0.02 * cos(23.0 * x - 17.0 * y);
}

/* First vertex id of ring k (ring 0 is the centre). */
static int ring_start(int k)
{
    return k == 0 ? 0 : 1 + 3 * (k - 1) * k;
}

static int make_disk(long target, struct gmesh *m)
{
    int n = (int)lround((-3.0 + sqrt(9.0 + 12.0 * (double)(target - 1))) / 6.0);
    if (n < 2)
        n = 2;
    m->nv = 1 + 3 * n * (n + 1);
    m->nf = 6 * n * n; /* V - E + F = 1 with 6(2k-1) triangles per ring */
    m->xyz = malloc(sizeof(double) * 3 * (size_t)m->nv);
    m->tri = malloc(sizeof(int) * 3 * (size_t)m->nf);
    if (!m->xyz || !m->tri)
        goto fail_alloc;

    unsigned long long seed = 0x9E3779B97F4A7C15ULL ^ (unsigned long long)target;
    const double h = 1.0 / n;
    m->xyz[0] = m->xyz[1] = 0.0;
    m->xyz[2] = height(0.0, 0.0);
    for (int k = 1; k <= n; k++) {
        int cnt = 6 * k, s = ring_start(k);
        for (int j = 0; j < cnt; j++) {
            double r = k * h, a = 2.0 * PI * j / cnt;
            if (k < n) { /* keep the boundary a clean circle */
                r += 0.15 * h * (2.0 * rnd(&seed) - 1.0);
                a += 0.15 * h / r * (2.0 * rnd(&seed) - 1.0);
            }
            double x = r * cos(a), y = r * sin(a);
            double *p = m->xyz + 3 * (size_t)(s + j);
            p[0] = x;
            p[1] = y;
            p[2] = height(x, y);
        }
    }

    int f = 0;
    for (int j = 0; j < 6; j++) {
        int *t = m->tri + 3 * f++;
        t[0] = 0;
        t[1] = 1 + j;
        t[2] = 1 + (j + 1) % 6;
    }
    for (int k = 2; k <= n; k++) {
        /* Stitch ring k-1 (inner, ci vertices) to ring k (outer, co) by the
         * nominal angles: advance whichever ring's next vertex comes first. */
        int ci = 6 * (k - 1), co = 6 * k, si = ring_start(k - 1), so = ring_start(k);
        int i = 0, j = 0;
        while (i < ci || j < co) {
            double ai = (double)(i + 1) / ci, ao = (double)(j + 1) / co;
            int *t = m->tri + 3 * f++;
            t[0] = si + i % ci;
            t[1] = so + j % co;
            if (j < co && (i >= ci || ao <= ai)) {
                t[2] = so + (j + 1) % co;
                j++;
            } else {
                t[2] = si + (i + 1) % ci;
                i++;
            }
        }
    }
    if (f != m->nf) {
        fprintf(stderr, "gen_mesh: made %d faces, expected %d\n", f, m->nf);
        goto fail_alloc;
    }
    return 0;

fail_alloc:
    gmesh_free(m);
    return -1;
}

/* Reads "v x y z" and "f a b c" lines (1-based; "a/b/c" corners and negative
 * ids accepted; polygons fanned). */
static int read_obj(const char *path, struct gmesh *m)
{
    FILE *fp = fopen(path, "r");
    if (!fp) {
        perror(path);
        return -1;
    }
    size_t capv = 1024, capf = 1024;
    char line[4096];
    m->nv = m->nf = 0;
    m->xyz = malloc(sizeof(double) * 3 * capv);
    m->tri = malloc(sizeof(int) * 3 * capf);
    if (!m->xyz || !m->tri)
        goto fail_read;
    while (fgets(line, sizeof line, fp)) {
        if (line[0] == 'v' && line[1] == ' ') {
            if ((size_t)m->nv == capv) {
                capv *= 2;
                double *nx = realloc(m->xyz, sizeof(double) * 3 * capv);
                if (!nx)
                    goto fail_read;
                m->xyz = nx;
            }
            double *p = m->xyz + 3 * (size_t)m->nv;
            if (sscanf(line + 2, "%lf %lf %lf", &p[0], &p[1], &p[2]) != 3)
                goto fail_read;
            m->nv++;
        } else if (line[0] == 'f' && line[1] == ' ') {
            int ids[64], c = 0;
            char *s = line + 2, *end;
            while (c < 64) {
                long id = strtol(s, &end, 10);
                if (end == s)
                    break;
                ids[c++] = id < 0 ? m->nv + (int)id : (int)id - 1;
                s = end;
                while (*s && *s != ' ' && *s != '\t' && *s != '\n' && *s != '\r')
                    s++;
            }
            for (int q = 1; q + 1 < c; q++) {
                if ((size_t)m->nf == capf) {
                    capf *= 2;
                    int *nt = realloc(m->tri, sizeof(int) * 3 * capf);
                    if (!nt)
                        goto fail_read;
                    m->tri = nt;
                }
                int *t = m->tri + 3 * (size_t)m->nf++;
                t[0] = ids[0];
                t[1] = ids[q];
                t[2] = ids[q + 1];
            }
        }
    }
    fclose(fp);
    return 0;

fail_read:
    fprintf(stderr, "gen_mesh: cannot read %s\n", path);
    fclose(fp);
    gmesh_free(m);
    return -1;
}

static int write_obj(const char *path, const struct gmesh *m)
{
    FILE *fp = fopen(path, "w");
    if (!fp) {
        perror(path);
        return -1;
    }
    fprintf(fp, "# bumpy height-field disk patch, %d vertices, %d faces (tests/bench/gen_mesh)\n",
            m->nv, m->nf);
    for (int i = 0; i < m->nv; i++) {
        const double *p = m->xyz + 3 * (size_t)i;
        fprintf(fp, "v %.9g %.9g %.9g\n", p[0], p[1], p[2]);
    }
    for (int f = 0; f < m->nf; f++) {
        const int *t = m->tri + 3 * (size_t)f;
        fprintf(fp, "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    return fclose(fp) == 0 ? 0 : -1;
}

static int write_radial(const char *path, const struct gmesh *m)
{
    double c[3] = {0, 0, 0};
    for (int i = 0; i < m->nv; i++)
        for (int d = 0; d < 3; d++)
            c[d] += m->xyz[3 * (size_t)i + d] / m->nv;
    FILE *fp = fopen(path, "w");
    if (!fp) {
        perror(path);
        return -1;
    }
    for (int f = 0; f < m->nf; f++) {
        double v[3] = {0, 0, 0};
        for (int q = 0; q < 3; q++) {
            int id = m->tri[3 * (size_t)f + q];
            if (id < 0 || id >= m->nv) {
                fprintf(stderr, "gen_mesh: face %d refers to vertex %d\n", f, id);
                fclose(fp);
                return -1;
            }
            for (int d = 0; d < 3; d++)
                v[d] += m->xyz[3 * (size_t)id + d] / 3.0;
        }
        for (int d = 0; d < 3; d++)
            v[d] -= c[d];
        double len = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        if (len > 0)
            fprintf(fp, "%.9g %.9g %.9g\n", v[0] / len, v[1] / len, v[2] / len);
        else
            fprintf(fp, "1 0 0\n");
    }
    return fclose(fp) == 0 ? 0 : -1;
}

int main(int argc, char **argv)
{
    struct gmesh m = {0, 0, NULL, NULL};
    int rc = 1;
    if (argc == 5 && strcmp(argv[1], "disk") == 0) {
        long n = strtol(argv[2], NULL, 10);
        if (n < 7 || n > 100000000L) {
            fprintf(stderr, "gen_mesh: N out of range\n");
            return 2;
        }
        if (make_disk(n, &m) == 0 && write_obj(argv[3], &m) == 0 && write_radial(argv[4], &m) == 0)
            rc = 0;
    } else if (argc == 4 && strcmp(argv[1], "radial") == 0) {
        if (read_obj(argv[2], &m) == 0 && write_radial(argv[3], &m) == 0)
            rc = 0;
    } else {
        fprintf(stderr, "usage: gen_mesh disk N MESH.obj DIRS.txt\n"
                        "       gen_mesh radial MESH.obj DIRS.txt\n");
        return 2;
    }
    gmesh_free(&m);
    return rc;
}

/*
 * mesh_load.c -- see mesh_load.h.
 */
#include "tests/support/mesh_load.h"

#include <dirent.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>

struct grow {
    void *p;
    size_t n, cap, elem;
};

static int grow_push(struct grow *g, const void *x)
{
    if (g->n == g->cap) {
        size_t cap = g->cap ? 2 * g->cap : 1024;
        void *p = realloc(g->p, cap * g->elem);
        if (!p)
            return -1;
        g->p = p;
        g->cap = cap;
    }
    memcpy((char *)g->p + g->n * g->elem, x, g->elem);
    g->n++;
    return 0;
}

/* Parses one face index token ("7", "7/1", "7//3", "-1") into a 0-based id. */
static int face_index(const char *tok, long nv, int *out)
{
    char *end;
    errno = 0;
    long k = strtol(tok, &end, 10);
    if (end == tok || errno || (*end && *end != '/'))
        return -1;
    if (k < 0)
        k = nv + k; /* -1 is the last vertex read so far */
    else
        k = k - 1;
    if (k < 0 || k > 2147483646L)
        return -1;
    *out = (int)k;
    return 0;
}

static int parse_line(char *line, struct grow *xyz, struct grow *tri)
{
    char *save = NULL, *tok = strtok_r(line, " \t\r\n", &save);
    if (!tok || tok[0] == '#')
        return 0;
    if (strcmp(tok, "v") == 0) {
        for (int d = 0; d < 3; d++) {
            char *s = strtok_r(NULL, " \t\r\n", &save), *end;
            if (!s)
                return -1;
            double x = strtod(s, &end);
            if (end == s || *end)
                return -1;
            if (grow_push(xyz, &x))
                return -1;
        }
        return 0;
    }
    if (strcmp(tok, "f") == 0) {
        int ids[3], k = 0;
        long nv = (long)(xyz->n / 3);
        char *s;
        while ((s = strtok_r(NULL, " \t\r\n", &save)) != NULL) {
            int id;
            if (face_index(s, nv, &id))
                return -1;
            if (k < 2) {
                ids[k++] = id;
                continue;
            }
            if (k == 3) /* fan: (first, previous, this) */
                ids[1] = ids[2];
            ids[2] = id;
            k = 3;
            for (int q = 0; q < 3; q++)
                if (grow_push(tri, &ids[q]))
                    return -1;
        }
        return k == 3 ? 0 : -1;
    }
    return 0; /* vt, vn, o, g, s, usemtl, ...: ignored */
}

int test_mesh_load_obj(const char *path, struct test_mesh *m)
{
    memset(m, 0, sizeof *m);
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    struct grow xyz = {NULL, 0, 0, sizeof(double)}, tri = {NULL, 0, 0, sizeof(int)};
    char line[4096];
    int rc = 0;
    while (rc == 0 && fgets(line, sizeof line, f))
        rc = parse_line(line, &xyz, &tri);
    if (ferror(f))
        rc = -1;
    fclose(f);
    if (rc != 0 || xyz.n == 0 || tri.n == 0) {
        free(xyz.p);
        free(tri.p);
        return -1;
    }
    m->xyz = xyz.p;
    m->tri = tri.p;
    m->nv = (int)(xyz.n / 3);
    m->nf = (int)(tri.n / 3);
    return 0;
}

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

void test_mesh_set_free(struct test_mesh_set *s)
{
    if (!s)
        return;
    for (int i = 0; i < s->count; i++) {
        if (s->names)
            free(s->names[i]);
        if (s->meshes)
            test_mesh_free(&s->meshes[i]);
    }
    free(s->names);
    free(s->meshes);
    memset(s, 0, sizeof *s);
}

int test_mesh_set_load(const char *dir, struct test_mesh_set *s)
{
    memset(s, 0, sizeof *s);
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    struct grow names = {NULL, 0, 0, sizeof(char *)};
    struct dirent *e;
    int rc = 0;
    while (rc == 0 && (e = readdir(d)) != NULL) {
        size_t len = strlen(e->d_name);
        if (len < 5 || strcmp(e->d_name + len - 4, ".obj") != 0)
            continue;
        char *copy = malloc(len + 1);
        if (!copy || grow_push(&names, &copy)) {
            free(copy);
            rc = -1;
            break;
        }
        memcpy(copy, e->d_name, len + 1);
    }
    closedir(d);
    s->names = names.p;
    s->count = (int)names.n;
    if (rc == 0 && s->count > 0) {
        qsort(s->names, (size_t)s->count, sizeof *s->names, by_name);
        s->meshes = calloc((size_t)s->count, sizeof *s->meshes);
        if (!s->meshes)
            rc = -1;
        for (int i = 0; rc == 0 && i < s->count; i++) {
            size_t need = strlen(dir) + strlen(s->names[i]) + 2;
            char *path = malloc(need);
            if (!path) {
                rc = -1;
                break;
            }
            snprintf(path, need, "%s/%s", dir, s->names[i]);
            rc = test_mesh_load_obj(path, &s->meshes[i]);
            free(path);
        }
    }
    if (rc != 0) {
        test_mesh_set_free(s);
        return -1;
    }
    return s->count;
}

/*
 * obj_writer.c -- OBJ outputs: the input mesh with its UVs (v, vt,
 * f a/a b/b c/c, 1-based), and the remeshed grid as a quad mesh over
 * rows x cols vertices with vt = (i/(cols-1), j/(rows-1)) at row j,
 * column i, quads counter-clockwise in UV.
 */
#include "api/mesh_io.h"

#include <stdint.h>

static void put_uint(struct api_buf *b, uint64_t v)
{
    char tmp[24];
    int n = 0;
    do {
        tmp[sizeof tmp - 1 - n++] = (char)('0' + v % 10);
        v /= 10;
    } while (v);
    api_buf_append(b, tmp + sizeof tmp - n, (size_t)n);
}

static void put_corner(struct api_buf *b, uint64_t id) /* " id/id" */
{
    api_buf_append(b, " ", 1);
    put_uint(b, id);
    api_buf_append(b, "/", 1);
    put_uint(b, id);
}

static void put_record(struct api_buf *b, const char *tag, const double *x, int n)
{
    api_buf_puts(b, tag);
    for (int k = 0; k < n; k++) {
        api_buf_append(b, " ", 1);
        api_buf_number(b, x[k]);
    }
    api_buf_append(b, "\n", 1);
}

void api_obj_write_uv(const struct ap_mesh *m, const double *uv, struct api_buf *out)
{
    /* About 60 bytes per vertex (v and vt) and 30 per face: one allocation. */
    api_buf_reserve(out, (size_t)m->nv * 64 + (size_t)m->nf * 32 + 64);
    api_buf_puts(out, "# anisoparam: input mesh with its parameterization\n");
    for (int i = 0; i < m->nv; i++)
        put_record(out, "v", m->xyz + 3 * (size_t)i, 3);
    for (int i = 0; i < m->nv; i++)
        put_record(out, "vt", uv + 2 * (size_t)i, 2);
    for (int f = 0; f < m->nf; f++) {
        api_buf_append(out, "f", 1);
        for (int k = 0; k < 3; k++)
            put_corner(out, (uint64_t)m->tri[3 * (size_t)f + k] + 1);
        api_buf_append(out, "\n", 1);
    }
}

void api_obj_write_grid(const struct ap_grid *g, struct api_buf *out)
{
    api_buf_printf(out, "# anisoparam: remeshed grid, %d rows x %d columns\n", g->rows, g->cols);
    if (g->rows < 2 || g->cols < 2)
        return;
    size_t n = (size_t)g->rows * (size_t)g->cols;
    api_buf_reserve(out, n * 110);
    for (size_t s = 0; s < n; s++)
        put_record(out, "v", g->points + 3 * s, 3);
    for (int j = 0; j < g->rows; j++)
        for (int i = 0; i < g->cols; i++) {
            double t[2] = {(double)i / (g->cols - 1), (double)j / (g->rows - 1)};
            put_record(out, "vt", t, 2);
        }
    for (int j = 0; j + 1 < g->rows; j++)
        for (int i = 0; i + 1 < g->cols; i++) {
            uint64_t a = (uint64_t)j * (uint64_t)g->cols + (uint64_t)i + 1;
            api_buf_append(out, "f", 1);
            put_corner(out, a);
            put_corner(out, a + 1);
            put_corner(out, a + 1 + (uint64_t)g->cols);
            put_corner(out, a + (uint64_t)g->cols);
            api_buf_append(out, "\n", 1);
        }
}

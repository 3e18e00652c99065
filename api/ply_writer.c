/*
 * ply_writer.c -- the input mesh with its UVs as PLY 1.0 (G. Turk, "The PLY
 * Polygon File Format", 1994):
 *
 *   element vertex NV: double x, y, z, u, v
 *   element face NF:   list uchar int vertex_indices (0-based, 3 each)
 *
 * x, y, z are doubles, not floats: the input's coordinates come back bit
 * for bit, and PLY readers take the double type; u, v are doubles for the
 * same reason (docs/codecs.md).
 * Binary is little endian (what x86 and ARM tools write), copied as is on
 * little-endian hosts and written byte by byte on others; ASCII prints numbers with
 * api_buf_number (shortest form that reads back as the same double).
 */
#include "api/mesh_io.h"

#include <stdint.h>
#include <string.h>

static void put_header(const struct ap_mesh *m, enum api_ply_encoding enc, struct api_buf *out)
{
    api_buf_printf(out,
                   "ply\n"
                   "format %s 1.0\n"
                   "comment anisoparam: input mesh with its parameterization (u, v)\n"
                   "element vertex %d\n"
                   "property double x\n"
                   "property double y\n"
                   "property double z\n"
                   "property double u\n"
                   "property double v\n"
                   "element face %d\n"
                   "property list uchar int vertex_indices\n"
                   "end_header\n",
                   enc == API_PLY_ASCII ? "ascii" : "binary_little_endian", m->nv, m->nf);
}

static inline unsigned char *put_le(unsigned char *p, uint64_t v, int n)
{
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    memcpy(p, &v, (size_t)n); /* the host's order is the file's: v's low n bytes */
    return p + n;
#endif
    for (int k = 0; k < n; k++, v >>= 8)
        *p++ = (unsigned char)(v & 0xff);
    return p;
}

static unsigned char *put_double(unsigned char *p, double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return put_le(p, u, 8);
}

static void put_binary(const struct ap_mesh *m, const double *uv, struct api_buf *out)
{
    size_t nv = (size_t)m->nv, nf = (size_t)m->nf;
    unsigned char *p = (unsigned char *)api_buf_extend(out, nv * 40 + nf * 13);
    if (!p)
        return;
    for (size_t i = 0; i < nv; i++) {
        for (int k = 0; k < 3; k++)
            p = put_double(p, m->xyz[3 * i + k]);
        p = put_double(p, uv[2 * i]);
        p = put_double(p, uv[2 * i + 1]);
    }
    for (size_t f = 0; f < nf; f++) {
        *p++ = 3;
        for (int k = 0; k < 3; k++)
            p = put_le(p, (uint32_t)m->tri[3 * f + k], 4);
    }
}

static void put_ascii(const struct ap_mesh *m, const double *uv, struct api_buf *out)
{
    api_buf_reserve(out, (size_t)m->nv * 100 + (size_t)m->nf * 24);
    for (int i = 0; i < m->nv; i++) {
        const double x[5] = {m->xyz[3 * i], m->xyz[3 * i + 1], m->xyz[3 * i + 2], uv[2 * i],
                             uv[2 * i + 1]};
        for (int k = 0; k < 5; k++) {
            if (k)
                api_buf_append(out, " ", 1);
            api_buf_number(out, x[k]);
        }
        api_buf_append(out, "\n", 1);
    }
    for (int f = 0; f < m->nf; f++) {
        api_buf_append(out, "3", 1);
        for (int k = 0; k < 3; k++) {
            api_buf_append(out, " ", 1);
            api_buf_int(out, m->tri[3 * f + k]);
        }
        api_buf_append(out, "\n", 1);
    }
}

void api_ply_write_uv(const struct ap_mesh *m, const double *uv, enum api_ply_encoding enc,
                      struct api_buf *out)
{
    put_header(m, enc, out);
    if (enc == API_PLY_ASCII)
        put_ascii(m, uv, out);
    else
        put_binary(m, uv, out);
}

/*
 * remesh.c -- the regularly remeshed grid [N] "Remeshed grid".
 *
 * rows x cols samples at (i/(cols-1), j/(rows-1)), row-major (row j, column
 * i). A sample takes the 3D position interpolated barycentrically in the UV
 * triangle that contains it (every barycentric >= -1e-12; among several, the
 * lowest face id); when none contains it, the closest point of the nearest
 * UV triangle (ties: lowest face id), with the barycentrics of that closest
 * point, which lie in [0,1] by construction.
 *
 * First pass: the faces in ascending order each test the lattice samples in
 * their bounding box that no lower face took (O(faces + samples) on a map
 * whose faces do not overlap). Samples it leaves (none on a bijective map
 * but rounding at the boundary), or all of them when the boxes overlap too
 * much (folded UVs), go through the spatial index:
 * a uniform grid of gx x gy buckets over the UV bounding box,
 * about one bucket per triangle; each triangle is listed in every bucket its
 * (slightly enlarged) bounding box overlaps (CSR: bucket_start/bucket_face).
 * Containment looks only at the sample's bucket. The closest-point search
 * visits square rings of buckets around the sample's bucket, outward, and
 * stops when every unvisited bucket is farther than the best distance found,
 * so the result is the exact nearest triangle, not an approximation.
 *
 * Degenerate (zero-area) UV triangles never enter the containment test (no
 * division by their zero determinant); they are reached by the closest-point
 * search, which works on the three edges and needs no determinant.
 */
#include "core/remesh.h"

#include <assert.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>

#include "core/uv_area.h"

#define BARY_TOL 1e-12

struct index {
    double x0, y0, inv_w, inv_h, cw, ch; /* origin, 1/bucket size, bucket size */
    int gx, gy;
    int *start; /* gx*gy + 1 */
    int *face;  /* start[gx*gy] */
};

static int clampi(int v, int lo, int hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

/* Bucket index of coordinate x along one axis (origin x0, inverse bucket
 * size inv, n buckets), clamped to the grid; the same monotone expression is
 * used for triangles and samples so that a triangle's buckets cover every
 * sample inside its bounding box. */
static int bucket_of(double x, double x0, double inv, int n)
{
    double f = (x - x0) * inv;
    if (!(f > 0.0))
        return 0;
    if (f >= n)
        return n - 1;
    return (int)f;
}

static int col_of(const struct index *ix, double x)
{
    return bucket_of(x, ix->x0, ix->inv_w, ix->gx);
}

static int row_of(const struct index *ix, double y)
{
    return bucket_of(y, ix->y0, ix->inv_h, ix->gy);
}

static void tri_bbox(const double *uv, const int *t, double *lo, double *hi)
{
    for (int c = 0; c < 2; c++) {
        double a = uv[2 * (size_t)t[0] + c], b = uv[2 * (size_t)t[1] + c],
               d = uv[2 * (size_t)t[2] + c];
        lo[c] = fmin(a, fmin(b, d));
        hi[c] = fmax(a, fmax(b, d));
        double pad = 1e-9 * (hi[c] - lo[c]); /* covers the -1e-12 barycentric slack */
        lo[c] -= pad;
        hi[c] += pad;
    }
}

static enum ap_status index_build(const struct ap_mesh *m, const double *uv, struct index *ix,
                                  struct ap_error *err)
{
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (int v = 0; v < m->nv; v++) {
        for (int c = 0; c < 2; c++) {
            double x = uv[2 * (size_t)v + c];
            if (!isfinite(x))
                return ap_error_set(err, AP_EINVAL, v, "UV of vertex %d is not finite", v);
            lo[c] = fmin(lo[c], x);
            hi[c] = fmax(hi[c], x);
        }
    }
    double w = hi[0] - lo[0], h = hi[1] - lo[1];
    double ext = fmax(w, h);
    if (!(ext > 0.0))
        ext = 1.0;
    /* a degenerate (flat) box gets a thin but nonzero side */
    w = fmax(w, 1e-6 * ext);
    h = fmax(h, 1e-6 * ext);
    double nb = m->nf > 0 ? (double)m->nf : 1.0;
    int gx = (int)ceil(sqrt(nb * w / h));
    gx = clampi(gx, 1, 1 << 14);
    int gy = clampi((int)ceil(nb / gx), 1, 1 << 14);
    ix->x0 = lo[0];
    ix->y0 = lo[1];
    ix->gx = gx;
    ix->gy = gy;
    ix->cw = w / gx;
    ix->ch = h / gy;
    ix->inv_w = gx / w;
    ix->inv_h = gy / h;

    size_t nbk = (size_t)gx * (size_t)gy;
    ix->start = calloc(nbk + 1, sizeof *ix->start);
    if (!ix->start)
        return ap_error_set(err, AP_ENOMEM, -1, "no memory for the %d x %d bucket grid", gx, gy);
    long total = 0;
    for (int f = 0; f < m->nf; f++) {
        double a[2], b[2];
        tri_bbox(uv, m->tri + 3 * (size_t)f, a, b);
        int c0 = col_of(ix, a[0]), c1 = col_of(ix, b[0]);
        int r0 = row_of(ix, a[1]), r1 = row_of(ix, b[1]);
        total += (long)(r1 - r0 + 1) * (c1 - c0 + 1);
        if (total > INT_MAX) /* before the work: folded UVs can cover every bucket */
            return ap_error_set(err, AP_ELIMIT, -1,
                                "bucket index too large (over %d entries by face %d)", INT_MAX, f);
        for (int r = r0; r <= r1; r++)
            for (int c = c0; c <= c1; c++)
                ix->start[(size_t)r * gx + c + 1]++;
    }
    for (size_t k = 0; k < nbk; k++)
        ix->start[k + 1] += ix->start[k];
    ix->face = malloc((size_t)(total > 0 ? total : 1) * sizeof *ix->face);
    int *fill = malloc(nbk * sizeof *fill);
    if (!ix->face || !fill) {
        free(fill);
        return ap_error_set(err, AP_ENOMEM, -1, "no memory for the bucket index");
    }
    for (size_t k = 0; k < nbk; k++)
        fill[k] = ix->start[k];
    /* faces ascending within each bucket: the first containing face wins */
    for (int f = 0; f < m->nf; f++) {
        double a[2], b[2];
        tri_bbox(uv, m->tri + 3 * (size_t)f, a, b);
        int c0 = col_of(ix, a[0]), c1 = col_of(ix, b[0]);
        int r0 = row_of(ix, a[1]), r1 = row_of(ix, b[1]);
        for (int r = r0; r <= r1; r++)
            for (int c = c0; c <= c1; c++)
                ix->face[fill[(size_t)r * gx + c]++] = f;
    }
    free(fill);
    return AP_OK;
}

/* Barycentrics of (x, y) in face t; false when the face is degenerate or
 * the point is outside (any coordinate < -BARY_TOL). Each coordinate is the
 * ratio of its own sub-triangle's area, every area based at its best corner
 * (ap_uv_area2): one common base corner, and l0 = 1 - l1 - l2, would lose
 * log10(aspect) digits on the thin UV triangles a large β makes, right where
 * BARY_TOL decides between neighbours. */
static bool contains(const double *uv, const int *t, double x, double y, double *bary)
{
    const double *a = uv + 2 * (size_t)t[0], *b = uv + 2 * (size_t)t[1], *c = uv + 2 * (size_t)t[2];
    const double p[2] = {x, y};
    double det = ap_uv_area2(a, b, c);
    if (det == 0.0)
        return false;
    double l0 = ap_uv_area2(p, b, c) / det;
    double l1 = ap_uv_area2(a, p, c) / det;
    double l2 = ap_uv_area2(a, b, p) / det;
    if (!(l0 >= -BARY_TOL && l1 >= -BARY_TOL && l2 >= -BARY_TOL))
        return false;
    bary[0] = l0;
    bary[1] = l1;
    bary[2] = l2;
    return true;
}

/* Squared distance from (x, y) to face t and the barycentrics of the closest
 * point, clamped to the triangle. */
static double closest(const double *uv, const int *t, double x, double y, double *bary)
{
    double in[3];
    if (contains(uv, t, x, y, in)) {
        double s = 0.0;
        for (int k = 0; k < 3; k++) {
            bary[k] = fmin(1.0, fmax(0.0, in[k]));
            s += bary[k];
        }
        for (int k = 0; k < 3; k++)
            bary[k] /= s;
        return 0.0;
    }
    double best = INFINITY;
    for (int k = 0; k < 3; k++) {
        const double *p = uv + 2 * (size_t)t[k], *q = uv + 2 * (size_t)t[(k + 1) % 3];
        double ex = q[0] - p[0], ey = q[1] - p[1];
        double ee = ex * ex + ey * ey;
        double s = ee > 0.0 ? ((x - p[0]) * ex + (y - p[1]) * ey) / ee : 0.0;
        s = fmin(1.0, fmax(0.0, s));
        double dx = p[0] + s * ex - x, dy = p[1] + s * ey - y;
        double d2 = dx * dx + dy * dy;
        if (d2 < best) {
            best = d2;
            bary[k] = 1.0 - s;
            bary[(k + 1) % 3] = s;
            bary[(k + 2) % 3] = 0.0;
        }
    }
    return best;
}

/* Distance from (x, y) to the rectangle [ax, bx] x [ay, by]. */
static double rect_dist(double x, double y, double ax, double bx, double ay, double by)
{
    double dx = x < ax ? ax - x : x > bx ? x - bx : 0.0;
    double dy = y < ay ? ay - y : y > by ? y - by : 0.0;
    return sqrt(dx * dx + dy * dy); /* UV distances: hypot's overflow care costs, buys nothing */
}

/* Lower bound on the distance from (x, y) to any bucket outside the block of
 * rings 0..r around bucket (c, rr): the unvisited buckets lie in four strips
 * (columns left of / right of the block, rows below / above it), each a
 * rectangle clipped to the grid; INFINITY when the block covers the grid. */
static double ring_bound(const struct index *ix, double x, double y, int c, int rr, int r)
{
    double X0 = ix->x0, X1 = ix->x0 + ix->gx * ix->cw;
    double Y0 = ix->y0, Y1 = ix->y0 + ix->gy * ix->ch;
    double lb = INFINITY;
    if (c - r > 0)
        lb = fmin(lb, rect_dist(x, y, X0, X0 + (c - r) * ix->cw, Y0, Y1));
    if (c + r < ix->gx - 1)
        lb = fmin(lb, rect_dist(x, y, X0 + (c + r + 1) * ix->cw, X1, Y0, Y1));
    if (rr - r > 0)
        lb = fmin(lb, rect_dist(x, y, X0, X1, Y0, Y0 + (rr - r) * ix->ch));
    if (rr + r < ix->gy - 1)
        lb = fmin(lb, rect_dist(x, y, X0, X1, Y0 + (rr + r + 1) * ix->ch, Y1));
    return lb;
}

static void visit_bucket(const struct ap_mesh *m, const double *uv, const struct index *ix, int c,
                         int r, double x, double y, int *stamp, int sample, double *best,
                         int *best_face, double *best_bary)
{
    size_t k = (size_t)r * ix->gx + c;
    for (int e = ix->start[k]; e < ix->start[k + 1]; e++) {
        int f = ix->face[e];
        if (stamp[f] == sample)
            continue;
        stamp[f] = sample;
        double b[3];
        double d2 = closest(uv, m->tri + 3 * (size_t)f, x, y, b);
        if (d2 < *best || (d2 == *best && f < *best_face)) {
            *best = d2;
            *best_face = f;
            best_bary[0] = b[0];
            best_bary[1] = b[1];
            best_bary[2] = b[2];
        }
    }
}

/* The exact nearest triangle by rings of buckets. */
static int nearest(const struct ap_mesh *m, const double *uv, const struct index *ix, double x,
                   double y, int *stamp, int sample, double *bary)
{
    int c = col_of(ix, x), rr = row_of(ix, y);
    double best = INFINITY;
    int best_face = -1;
    int rmax = ix->gx > ix->gy ? ix->gx : ix->gy;
    for (int r = 0; r <= rmax; r++) {
        for (int j = rr - r; j <= rr + r; j++) {
            if (j < 0 || j >= ix->gy)
                continue;
            bool edge_row = j == rr - r || j == rr + r;
            for (int i = c - r; i <= c + r; i += edge_row ? 1 : 2 * r) {
                if (i >= 0 && i < ix->gx)
                    visit_bucket(m, uv, ix, i, j, x, y, stamp, sample, &best, &best_face, bary);
                if (r == 0)
                    break;
            }
        }
        double lb = ring_bound(ix, x, y, c, rr, r);
        if (best_face >= 0 && lb * lb > best)
            break;
        if (lb == INFINITY)
            break;
    }
    return best_face;
}

/* The lattice indices k in [0, n) with lo <= k/(n-1) <= hi, the sample
 * coordinate computed exactly as ap_remesh_grid() does: k0 > k1 when none. */
static void lattice_range(double lo, double hi, int n, int *k0, int *k1)
{
    double s = n - 1;
    int a = clampi((int)fmax(-1.0, fmin(ceil(lo * s), n)) - 1, 0, n - 1);
    int b = clampi((int)fmax(-1.0, fmin(floor(hi * s), n)) + 1, 0, n - 1);
    while (a <= b && (double)a / s < lo)
        a++;
    while (b >= a && (double)b / s > hi)
        b--;
    *k0 = a;
    *k1 = b;
}

/* Every sample inside some face: the faces in ascending order, each testing
 * the lattice samples of its bounding box that no lower face took. Returns
 * the samples left (g->face -1) or -1 when the boxes hold more than budget
 * candidates (folded UVs: the bucket index does it in bounded work). */
static long scan_faces(const struct ap_mesh *m, const double *uv, int rows, int cols, long budget,
                       struct ap_grid *g)
{
    long candidates = 0, taken = 0;
    for (int f = 0; f < m->nf; f++) {
        const int *t = m->tri + 3 * (size_t)f;
        double lo[2], hi[2];
        int i0, i1, j0, j1;
        tri_bbox(uv, t, lo, hi);
        lattice_range(lo[0], hi[0], cols, &i0, &i1);
        lattice_range(lo[1], hi[1], rows, &j0, &j1);
        if (i0 > i1 || j0 > j1)
            continue;
        if ((candidates += (long)(i1 - i0 + 1) * (j1 - j0 + 1)) > budget)
            return -1;
        for (int j = j0; j <= j1; j++)
            for (int i = i0; i <= i1; i++) {
                size_t k = (size_t)j * cols + i;
                if (g->face[k] < 0 && contains(uv, t, (double)i / (cols - 1),
                                               (double)j / (rows - 1), g->bary + 3 * k)) {
                    g->face[k] = f;
                    taken++;
                }
            }
    }
    return (long)rows * cols - taken;
}

/* The samples scan_faces() left, or all of them (scanned false), through the
 * bucket index: containment in the sample's bucket, else the nearest face. */
static enum ap_status index_samples(const struct ap_mesh *m, const double *uv, bool scanned,
                                    struct ap_grid *g, struct ap_error *err)
{
    struct index ix = {0};
    enum ap_status st = index_build(m, uv, &ix, err);
    int *stamp = st == AP_OK ? malloc(((size_t)m->nf + 1) * sizeof *stamp) : NULL;
    if (st == AP_OK && !stamp)
        st = ap_error_set(err, AP_ENOMEM, -1, "no memory for the nearest-face search");
    for (int f = 0; stamp && f < m->nf; f++)
        stamp[f] = -1;
    for (int s = 0; stamp && s < g->rows * g->cols; s++) {
        if (scanned && g->face[s] >= 0)
            continue;
        double x = (double)(s % g->cols) / (g->cols - 1), y = (double)(s / g->cols) / (g->rows - 1);
        double *b = g->bary + 3 * (size_t)s;
        size_t k = (size_t)row_of(&ix, y) * ix.gx + col_of(&ix, x);
        g->face[s] = -1;
        for (int e = ix.start[k]; !scanned && e < ix.start[k + 1]; e++)
            if (contains(uv, m->tri + 3 * (size_t)ix.face[e], x, y, b)) {
                g->face[s] = ix.face[e]; /* ascending: the first hit is the lowest id */
                break;
            }
        if (g->face[s] < 0)
            g->face[s] = nearest(m, uv, &ix, x, y, stamp, s, b);
        assert(g->face[s] >= 0 && g->face[s] < m->nf); /* some face is always nearest */
    }
    free(stamp);
    free(ix.start);
    free(ix.face);
    return st;
}

static enum ap_status check_uv(const struct ap_mesh *m, const double *uv, struct ap_error *err)
{
    for (int v = 0; v < m->nv; v++)
        if (!isfinite(uv[2 * (size_t)v]) || !isfinite(uv[2 * (size_t)v + 1]))
            return ap_error_set(err, AP_EINVAL, v, "UV of vertex %d is not finite", v);
    return AP_OK;
}

/* Each sample's 3D point from its face and barycentrics. */
static void interpolate(const struct ap_mesh *m, struct ap_grid *g)
{
    for (size_t s = 0; s < (size_t)g->rows * g->cols; s++) {
        const int *t = m->tri + 3 * (size_t)g->face[s];
        const double *b = g->bary + 3 * s;
        for (int c = 0; c < 3; c++)
            g->points[3 * s + c] = b[0] * m->xyz[3 * (size_t)t[0] + c] +
                                   b[1] * m->xyz[3 * (size_t)t[1] + c] +
                                   b[2] * m->xyz[3 * (size_t)t[2] + c];
    }
}

/* A face's box holds about one sample on a sane map; past this many per face
 * and sample the boxes overlap (folded UVs) and the index is cheaper. */
#define SCAN_BUDGET_PER_ITEM 8

enum ap_status ap_remesh_grid(const struct ap_mesh *m, const double *uv, int rows, int cols,
                              struct ap_grid *g, struct ap_error *err)
{
    g->rows = g->cols = 0;
    g->points = g->bary = NULL;
    g->face = NULL;
    if (rows < 2 || cols < 2)
        return ap_error_set(err, AP_EINVAL, -1, "grid must be at least 2 x 2, got %d x %d", rows,
                            cols);
    if (m->nf <= 0)
        return ap_error_set(err, AP_EEMPTY, -1, "no faces to remesh");
    /* Sample ids are ints (g->face, the visit stamps). */
    if ((long long)rows * cols > INT_MAX)
        return ap_error_set(err, AP_ELIMIT, -1, "grid %d x %d has more than %d samples", rows, cols,
                            INT_MAX);
    enum ap_status st = check_uv(m, uv, err);
    if (st != AP_OK)
        return st;
    size_t ns = (size_t)rows * (size_t)cols;
    g->points = malloc(3 * ns * sizeof *g->points);
    g->bary = malloc(3 * ns * sizeof *g->bary);
    g->face = malloc(ns * sizeof *g->face);
    if (!g->points || !g->bary || !g->face) {
        st = ap_error_set(err, AP_ENOMEM, -1, "no memory for a %d x %d grid", rows, cols);
    } else {
        g->rows = rows;
        g->cols = cols;
        for (size_t s = 0; s < ns; s++)
            g->face[s] = -1;
        long left =
            scan_faces(m, uv, rows, cols, SCAN_BUDGET_PER_ITEM * ((long)m->nf + (long)ns), g);
        if (left != 0)
            st = index_samples(m, uv, left > 0, g, err);
    }
    if (st != AP_OK) {
        free(g->points);
        free(g->bary);
        free(g->face);
        g->points = g->bary = NULL;
        g->face = NULL;
        g->rows = g->cols = 0;
        return st;
    }
    interpolate(m, g);
    return AP_OK;
}

/*
 * approx.c -- the approximation error of a remeshed grid against the original
 * surface: one-sided RMS and maximum distances, both ways.
 *
 * [ASP02] N. Aspert, D. Santa-Cruz, T. Ebrahimi, "MESH: measuring errors
 *         between surfaces using the Hausdorff distance", ICME 2002: the
 *         one-sided distance d(p, S') = min over S' of |p - p'|, its RMS over
 *         S's area (sqrt(∫_S d² dA / |S|)) and its maximum, estimated from
 *         points sampled on S; symmetric figures are the two one-sided ones.
 * [C77]   W. G. Cochran, "Sampling Techniques", 3rd ed. (1977): stratified
 *         and importance-weighted samples (approx_sample.c).
 * [E05]   C. Ericson, "Real-Time Collision Detection", §5.1.5 (closest point
 *         on a triangle: point_triangle.c) and §6.3 (the BVH: bvh.c).
 *
 * M, G          original mesh, grid surface (approx_grid.c)
 * rms, max      forward, from M to G            [ASP02] d_rms(M, G), d_max
 * rms_back ...  back, from G to M
 * scale         M's bounding-box diagonal; every figure is divided by it
 * e(p)          |M(uv) - G(uv)| at the UV point uv of p: an upper bound of
 *               both distances there (G(uv) is on G, M(uv) on M)
 * J_M, J_G      area of a triangle over its UV area: dA = J duv
 *
 * Every distance is the exact distance to the nearest triangle of the other
 * surface (ap_bvh_nearest_from). What makes it cheap is the first candidate:
 * for a point of M, the triangle of G over the same UV point; for a point of
 * G, the face of M over it. Both are near the answer, so the search climbs
 * from the candidate's leaf and prunes almost everything, and a candidate at
 * distance zero (to round-off) is the answer at once.
 *
 * With M's UV (a map onto the unit square that is one to one: no face
 * flipped), one set of points on M serves both passes: the forward distance
 * at M(uv) and the back distance at G(uv), weighted J_G / J_M (the change of
 * variables from G's area to M's through the common UV). The points are
 * drawn with importance: groups of M's faces are weighted by area times
 * (e² at a probe + a floor), e being cheap and close to both distances, so
 * the points go where the error is (it is concentrated: on the shared
 * meshes 5% of the vertices carry 35-80% of Σ d²). Without UV: area-uniform
 * points on M to G, and on G's active triangles to M.
 * docs/approximation.md has the figures.
 */
#include "core/approx.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/approx_grid.h"
#include "core/approx_sample.h"
#include "core/bvh.h"

#define ZERO_REL 1e-12 /* a candidate this close (relative to scale) is the answer */

struct ap_approx_ref {
    const struct ap_mesh *m;
    struct ap_bvh bvh; /* M's faces */
    int *slot_of_face; /* inverse of bvh.id */
    double *cum;       /* per slot: M's area up to and including it */
    double area, scale;
    uint64_t seed;
    int samples, coarse_samples;
};

static void corner_point(const double *p0, const double *p1, const double *p2, double x, double y,
                         double *p)
{
    for (int c = 0; c < 3; c++)
        p[c] = p0[c] + x * (p1[c] - p0[c]) + y * (p2[c] - p0[c]);
}

static enum ap_status check_mesh(const struct ap_mesh *m, struct ap_error *err)
{
    if (!m || m->nv < 3 || m->nf < 1 || !m->xyz || !m->tri)
        return ap_error_set(err, AP_EINVAL, -1, "approximation: no mesh, or an empty one");
    for (size_t i = 0; i < 3 * (size_t)m->nf; i++)
        if (m->tri[i] < 0 || m->tri[i] >= m->nv)
            return ap_error_set(err, AP_EINDEX, (long)(i / 3),
                                "approximation: face %ld refers to vertex %d of %d", (long)(i / 3),
                                m->tri[i], m->nv);
    for (size_t i = 0; i < 3 * (size_t)m->nv; i++)
        if (!isfinite(m->xyz[i]))
            return ap_error_set(err, AP_ENONFINITE, (long)(i / 3),
                                "approximation: vertex %ld is not finite", (long)(i / 3));
    return AP_OK;
}

double ap_bbox_diagonal(const double *xyz, size_t n)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < 3 * n; i++) {
        lo[i % 3] = fmin(lo[i % 3], xyz[i]);
        hi[i % 3] = fmax(hi[i % 3], xyz[i]);
    }
    return sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

/* The slots' cumulative area, the inverse slot map; r->area, r->scale. */
static void ref_areas(struct ap_approx_ref *r)
{
    const struct ap_bvh *b = &r->bvh;
    double sum = 0.0;
    for (int s = 0; s < b->ntri; s++) {
        const int *t = b->tri + 3 * (size_t)s;
        sum += ap_triangle_area(b->xyz + 3 * (size_t)t[0], b->xyz + 3 * (size_t)t[1],
                                b->xyz + 3 * (size_t)t[2]);
        r->cum[s] = sum;
        r->slot_of_face[b->id[s]] = s;
    }
    r->area = sum;
    r->scale = ap_bbox_diagonal(r->m->xyz, (size_t)r->m->nv);
}

enum ap_status ap_approx_ref_build(const struct ap_mesh *m, int samples, int coarse_samples,
                                   uint64_t seed, struct ap_approx_ref **out, struct ap_error *err)
{
    enum ap_status st = check_mesh(m, err);
    if (st != AP_OK)
        return st;
    if (samples < 1 || coarse_samples < 1)
        return ap_error_set(err, AP_EINVAL, -1, "approximation: %d samples, %d coarse: need >= 1",
                            samples, coarse_samples);
    struct ap_approx_ref *r = calloc(1, sizeof *r);
    if (!r)
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory for the approximation reference");
    r->m = m;
    r->seed = ap_mix64(seed);
    r->samples = samples;
    r->coarse_samples = coarse_samples;
    st = ap_bvh_build(m->xyz, m->tri, m->nf, &r->bvh, err);
    if (st != AP_OK)
        goto fail;
    r->slot_of_face = malloc((size_t)m->nf * sizeof *r->slot_of_face);
    r->cum = malloc((size_t)m->nf * sizeof *r->cum);
    if (!r->slot_of_face || !r->cum) {
        st = ap_error_set(err, AP_ENOMEM, -1, "out of memory for the approximation reference");
        goto fail;
    }
    ref_areas(r);
    if (!(r->area > 0.0) || !(r->scale > 0.0)) {
        st = ap_error_set(err, AP_EZEROAREA, -1, "approximation: the mesh has no area");
        goto fail;
    }
    *out = r;
    return AP_OK;
fail:
    ap_approx_ref_free(r);
    return st;
}

void ap_approx_ref_free(struct ap_approx_ref *ref)
{
    if (!ref)
        return;
    ap_bvh_free(&ref->bvh);
    free(ref->slot_of_face);
    free(ref->cum);
    free(ref);
}

double ap_approx_ref_scale(const struct ap_approx_ref *ref)
{
    return ref->scale;
}

static enum ap_status check_grid(const struct ap_grid *g, struct ap_error *err)
{
    if (!g || g->rows < 2 || g->cols < 2 || !g->points)
        return ap_error_set(err, AP_EINVAL, -1, "approximation: a grid needs >= 2x2 samples");
    if ((double)(g->rows - 1) * (g->cols - 1) * 2.0 > 2147483647.0)
        return ap_error_set(err, AP_ELIMIT, -1, "approximation: grid %dx%d has too many cells",
                            g->rows, g->cols);
    for (size_t i = 0; i < 3 * (size_t)g->rows * (size_t)g->cols; i++)
        if (!isfinite(g->points[i]))
            return ap_error_set(err, AP_EINVAL, (long)(i / 3),
                                "approximation: grid sample %ld is not finite", (long)(i / 3));
    return AP_OK;
}

/* One pass's running figures: Σ w d² and the largest d². */
struct tally {
    double sum, max;
};

static void tally_add(struct tally *t, double w, double d2)
{
    t->sum += w * d2;
    t->max = d2 > t->max ? d2 : t->max;
}

/* The exact nearest from candidate h, unless h is already at zero. */
static void nearest(const struct ap_bvh *b, const double *p, double zero2, struct ap_bvh_hit *h)
{
    if (h->d2 > zero2)
        ap_bvh_nearest_from(b, p, h);
}

/* What a measurement reads. */
struct pass {
    const struct ap_approx_ref *ref;
    const struct ap_grid_surface *gs;
    const double *uv; /* M's, or NULL */
    double zero2;     /* (ZERO_REL scale)² */
    double cell_uv;   /* UV area of one of G's triangles */
};

/* Sample (slot s, x, y) of M: the point p, its UV point uv. */
static void point_on_m(const struct pass *ps, int s, double x, double y, double *p, double *uv)
{
    const struct ap_bvh *mb = &ps->ref->bvh;
    const int *c = mb->tri + 3 * (size_t)s;
    corner_point(mb->xyz + 3 * (size_t)c[0], mb->xyz + 3 * (size_t)c[1], mb->xyz + 3 * (size_t)c[2],
                 x, y, p);
    if (uv)
        for (int k = 0; k < 2; k++) {
            const double *a = ps->uv + 2 * (size_t)c[0] + k, *b = ps->uv + 2 * (size_t)c[1] + k,
                         *d = ps->uv + 2 * (size_t)c[2] + k;
            uv[k] = *a + x * (*b - *a) + y * (*d - *a);
        }
}

/* M's slot s: its UV area (signed). */
static double uv_area(const struct pass *ps, int s)
{
    const int *c = ps->ref->bvh.tri + 3 * (size_t)s;
    const double *a = ps->uv + 2 * (size_t)c[0], *b = ps->uv + 2 * (size_t)c[1],
                 *d = ps->uv + 2 * (size_t)c[2];
    return 0.5 * ((b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]));
}

static double slot_area(const double *cum, int s)
{
    return s > 0 ? cum[s] - cum[s - 1] : cum[0];
}

/* Does the UV map M one to one (every face the same way round, none flat)?
 * Then ∫ over G's area can be taken through M's points. */
static bool uv_one_to_one(const struct pass *ps)
{
    double sign = 0.0;
    for (int s = 0; s < ps->ref->bvh.ntri; s++) {
        double a = uv_area(ps, s);
        if (sign == 0.0)
            sign = a > 0.0 ? 1.0 : -1.0;
        if (!(a * sign > 0.0))
            return false;
    }
    return true;
}

/* e² at p (on M's slot s at UV point uv): the proxy of both distances. */
static double proxy(const struct pass *ps, int s, double x, double y)
{
    double p[3], uv[2], q[3];
    point_on_m(ps, s, x, y, p, uv);
    ap_grid_point_at(ps->gs->g, uv[0], uv[1], q);
    return (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
           (p[2] - q[2]) * (p[2] - q[2]);
}

/* Importance of M's groups: area times (mean e² at the middle slot's edge
 * midpoints, where G's edges cross it + PILOT_FLOOR times the mean). The
 * floor keeps every group drawn, so the estimate stays unbiased. */
#define PILOT_FLOOR 0.25
#define PILOT_EVERY 2 /* one group per this many samples, at most */
static enum ap_status importance_build(const struct pass *ps, int n, struct ap_importance *imp,
                                       struct ap_error *err)
{
    int ns = ps->ref->bvh.ntri, most = n / PILOT_EVERY > 1 ? n / PILOT_EVERY : 1,
        per = (ns + most - 1) / most;
    imp->group = per;
    imp->ngroups = (ns + per - 1) / per;
    imp->cum = malloc((size_t)imp->ngroups * sizeof *imp->cum);
    if (!imp->cum)
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory for %d sample groups", imp->ngroups);
    const double *cum = ps->ref->cum;
    double sum = 0.0;
    for (int k = 0; k < imp->ngroups; k++) { /* per group: its area, then its e² */
        int s0 = k * per, s1 = s0 + per < ns ? s0 + per : ns, m = (s0 + s1 - 1) / 2;
        double e2 = (proxy(ps, m, 0.5, 0.0) + proxy(ps, m, 0.5, 0.5) + proxy(ps, m, 0.0, 0.5)) / 3;
        e2 = isfinite(e2) ? e2 : 0.0; /* a UV that is not finite: the floor alone */
        double a = cum[s1 - 1] - (s0 > 0 ? cum[s0 - 1] : 0.0);
        imp->cum[k] = e2;
        sum += a * e2;
    }
    double floor = PILOT_FLOOR * sum / ps->ref->area, run = 0.0;
    if (!(floor > 0.0))
        floor = 1.0; /* no error seen: area-uniform */
    for (int k = 0; k < imp->ngroups; k++) {
        int s0 = k * per, s1 = s0 + per < ns ? s0 + per : ns;
        run += (cum[s1 - 1] - (s0 > 0 ? cum[s0 - 1] : 0.0)) * (imp->cum[k] + floor);
        imp->cum[k] = run;
    }
    return AP_OK;
}

/* The triangle of G over the UV point, as a candidate for p. */
static struct ap_bvh_hit uv_candidate(const struct pass *ps, int tri, const double *p)
{
    int slot = ps->gs->slot_of_tri[tri];
    return (struct ap_bvh_hit){slot, ap_bvh_slot_d2(&ps->gs->bvh, slot, p)};
}

/* Both passes on the points of M drawn by sp: forward d(M(uv), G), back
 * d(G(uv), M) weighted J_G / J_M (b NULL: forward only). */
static void paired(const struct pass *ps, struct ap_sampler *sp, struct tally *f, struct tally *b)
{
    const struct ap_bvh *mb = &ps->ref->bvh, *gb = &ps->gs->bvh;
    for (int k = 0; k < sp->n; k++) {
        double x, y, w, p[3], uv[2], q[3];
        int s = ap_sampler_next(sp, k, &x, &y, &w);
        point_on_m(ps, s, x, y, p, uv);
        int tri = ap_grid_point_at(ps->gs->g, uv[0], uv[1], q);
        struct ap_bvh_hit h = uv_candidate(ps, tri, p);
        nearest(gb, p, ps->zero2, &h);
        tally_add(f, w, h.d2);
        if (!b)
            continue;
        double jac = ps->gs->tri_area[ps->gs->slot_of_tri[tri]] / ps->cell_uv *
                     fabs(uv_area(ps, s)) / slot_area(ps->ref->cum, s);
        h = (struct ap_bvh_hit){s, ap_bvh_slot_d2(mb, s, q)};
        nearest(mb, q, ps->zero2, &h);
        tally_add(b, w * jac, h.d2);
    }
}

/* Forward alone, without UV: points of M to G, each search from the
 * previous answer (the points run through space coherently). */
static void forward_plain(const struct pass *ps, struct ap_sampler *sp, struct tally *f)
{
    const struct ap_bvh *gb = &ps->gs->bvh;
    struct ap_bvh_hit prev = {-1, INFINITY};
    for (int k = 0; k < sp->n; k++) {
        double x, y, w, p[3];
        int s = ap_sampler_next(sp, k, &x, &y, &w);
        point_on_m(ps, s, x, y, p, NULL);
        struct ap_bvh_hit h = prev;
        if (h.slot >= 0)
            h.d2 = ap_bvh_slot_d2(gb, h.slot, p);
        nearest(gb, p, ps->zero2, &h);
        tally_add(f, w, h.d2);
        prev = h;
    }
}

/* The face of M under the corner of G's slot s nearest to (x, y), as a
 * candidate for p, if it beats *h. */
static void corner_candidate(const struct pass *ps, int s, double x, double y, const double *p,
                             struct ap_bvh_hit *h)
{
    const struct ap_grid *g = ps->gs->g;
    if (!g->face)
        return;
    const int *c = ps->gs->bvh.tri + 3 * (size_t)s;
    int k = 1 - x - y >= (x > y ? x : y) ? 0 : x >= y ? 1 : 2, f = g->face[c[k]];
    if (f < 0 || f >= ps->ref->m->nf)
        return;
    int slot = ps->ref->slot_of_face[f];
    if (slot == h->slot)
        return;
    double d2 = ap_bvh_slot_d2(&ps->ref->bvh, slot, p);
    if (d2 < h->d2)
        *h = (struct ap_bvh_hit){slot, d2};
}

/* Back alone: n points on G's active triangles, each to M. */
static void back_plain(const struct pass *ps, int n, struct tally *t)
{
    const struct ap_bvh *gb = &ps->gs->bvh, *mb = &ps->ref->bvh;
    struct ap_importance uniform = {1, gb->ntri, ps->gs->cum_active};
    struct ap_sampler sp;
    ap_sampler_init(&sp, &uniform, ps->gs->cum_active, gb->ntri, n,
                    ap_mix64(ps->ref->seed ^ 0xbac4ULL));
    struct ap_bvh_hit prev = {-1, INFINITY};
    for (int k = 0; k < n; k++) {
        double x, y, w, p[3];
        int s = ap_sampler_next(&sp, k, &x, &y, &w);
        const int *c = gb->tri + 3 * (size_t)s;
        corner_point(gb->xyz + 3 * (size_t)c[0], gb->xyz + 3 * (size_t)c[1],
                     gb->xyz + 3 * (size_t)c[2], x, y, p);
        struct ap_bvh_hit h = prev;
        if (h.slot >= 0)
            h.d2 = ap_bvh_slot_d2(mb, h.slot, p);
        corner_candidate(ps, s, x, y, p, &h);
        nearest(mb, p, ps->zero2, &h);
        tally_add(t, w, h.d2);
        prev = h;
    }
}

/* Back when G has no area (every sample at one point or on one line): its
 * samples count alike (weight 1; the caller divides by their number). */
static void back_corners(const struct pass *ps, struct tally *t)
{
    const struct ap_grid *g = ps->gs->g;
    int n = g->rows * g->cols, hint = -1;
    for (int k = 0; k < n; k++) {
        double d2;
        hint = ap_bvh_nearest(&ps->ref->bvh, g->points + 3 * (size_t)k, hint, &d2);
        tally_add(t, 1.0, d2);
    }
}

/* Each vertex of M to G, relative to the diagonal. */
static void vertex_distances(const struct pass *ps, double *d)
{
    const struct ap_mesh *m = ps->ref->m;
    const struct ap_bvh *gb = &ps->gs->bvh;
    struct ap_bvh_hit h = {-1, INFINITY};
    for (int v = 0; v < m->nv; v++) {
        const double *p = m->xyz + 3 * (size_t)v;
        if (ps->uv)
            h = uv_candidate(
                ps,
                ap_grid_point_at(ps->gs->g, ps->uv[2 * (size_t)v], ps->uv[2 * (size_t)v + 1], NULL),
                p);
        else if (h.slot >= 0)
            h.d2 = ap_bvh_slot_d2(gb, h.slot, p);
        nearest(gb, p, ps->zero2, &h);
        d[v] = sqrt(h.d2) / ps->ref->scale;
    }
}

/* Points on M for a grid of side n (max(rows, cols)): base for n <= 32,
 * base min(n / 32, tris / faces) above (tris: G's triangles, faces: M's),
 * at most COUNT_GROWTH base. A grid finer than M puts its error in more,
 * smaller spots (strips along M's edges), so at a fixed count the spread
 * of the estimate grows; on a mesh finer than the grid it does not. This
 * keeps the relative standard deviation of the RMS under 1% on the shared
 * and generated meshes at AP_APPROX_SAMPLES (docs/approximation.md).
 * sample_count then adds enough that about that many land off G's inactive
 * part (on it both distances are zero and cost next to nothing), at most
 * FORWARD_CAP times as many. */
#define COUNT_GROWTH 4
#define FORWARD_CAP  16
static int base_count(const struct pass *ps, int base)
{
    const struct ap_grid *g = ps->gs->g;
    double side = g->rows > g->cols ? g->rows : g->cols, f = side / 32.0,
           finer = (double)ps->gs->bvh.ntri / ps->ref->bvh.ntri;
    f = f < finer ? f : finer;
    f = f < 1.0 ? 1.0 : f > COUNT_GROWTH ? COUNT_GROWTH : f;
    double n = ceil(base * f);
    return n > 1e9 ? 1000000000 : (int)n;
}

static int sample_count(const struct pass *ps, int want)
{
    double zero = ps->gs->area - ps->gs->active; /* M's area covered by inactive triangles */
    double share = (ps->ref->area - zero) / ps->ref->area;
    double n = share > 1.0 / FORWARD_CAP ? want / share : want * FORWARD_CAP;
    return n > 1e9 ? 1000000000 : (int)ceil(n);
}

/* Forward (and, full, back) figures of grid surface ps->gs. */
static enum ap_status measure(const struct pass *ps, bool full, int want, struct ap_approx *a,
                              struct ap_error *err)
{
    const struct ap_approx_ref *ref = ps->ref;
    struct ap_importance imp = {1, ref->bvh.ntri, NULL};
    struct tally f = {0, 0}, b = {0, 0};
    struct ap_sampler sp;
    /* coarse: the same points of M for every grid, so that a search compares
     * its candidates on common points; full: where the error is */
    int n = full ? sample_count(ps, want) : want;
    bool pair = full && ps->uv && uv_one_to_one(ps);
    if (full && ps->uv) {
        enum ap_status st = importance_build(ps, n, &imp, err);
        if (st != AP_OK)
            return st;
    }
    ap_sampler_init(&sp, &imp, ref->cum, ref->bvh.ntri, n, ref->seed);
    if (ps->uv)
        paired(ps, &sp, &f, pair ? &b : NULL);
    else
        forward_plain(ps, &sp, &f);
    free(imp.cum);
    a->rms = sqrt(f.sum / ref->area) / ref->scale;
    a->max = sqrt(f.max) / ref->scale;
    if (!full)
        return AP_OK;
    double area = ps->gs->area;
    if (pair && area > 0.0) {
        a->rms_back = sqrt(b.sum / area);
    } else if (ps->gs->active > 0.0) {
        back_plain(ps, want, &b);
        a->rms_back = sqrt(b.sum / area);
    } else if (!(area > 0.0)) {
        back_corners(ps, &b);
        a->rms_back = sqrt(b.sum / ((double)ps->gs->g->rows * ps->gs->g->cols));
    } else {
        a->rms_back = 0.0; /* every triangle lies on M */
    }
    a->rms_back /= ref->scale;
    a->max_back = sqrt(b.max) / ref->scale;
    return AP_OK;
}

enum ap_status ap_approx_measure(const struct ap_approx_ref *ref, const struct ap_grid *g,
                                 const double *uv, enum ap_approx_mode mode, struct ap_approx *out,
                                 double *vertex_dist, struct ap_error *err)
{
    if (!ref || !out)
        return ap_error_set(err, AP_EINVAL, -1, "approximation: no reference or no output");
    enum ap_status st = check_grid(g, err);
    if (st != AP_OK)
        return st;
    struct ap_grid_surface gs;
    st = ap_grid_surface_build(g, ref->m, &gs, err);
    if (st != AP_OK)
        return st;
    struct pass ps = {ref, &gs, uv, ZERO_REL * ZERO_REL * ref->scale * ref->scale,
                      0.5 / ((double)(g->rows - 1) * (g->cols - 1))};
    struct ap_approx a = {NAN, NAN, NAN, NAN};
    bool full = mode == AP_APPROX_FULL;
    st = measure(&ps, full, base_count(&ps, full ? ref->samples : ref->coarse_samples), &a, err);
    if (st == AP_OK && vertex_dist)
        vertex_distances(&ps, vertex_dist);
    ap_grid_surface_free(&gs);
    if (st == AP_OK)
        *out = a;
    return st;
}

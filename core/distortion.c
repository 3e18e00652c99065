/*
 * distortion.c -- distortion figures of a UV map.
 *
 * [S01] P. Sander, J. Snyder, S. Gortler, H. Hoppe, "Texture mapping
 *       progressive meshes", SIGGRAPH 2001, §3 (L2 and L∞ stretch).
 * [N]   docs/conventions.md, "Validity" (tau), "Numerics on slivers".
 *
 * Per face, with p_k its 3D corners, (s_k, t_k) its UV corners and A its
 * signed UV area (true area, half the cross product):
 *   S_s = (p0 (t1 - t2) + p1 (t2 - t0) + p2 (t0 - t1)) / (2A)    [S01]
 *   S_t = (p0 (s2 - s1) + p1 (s0 - s2) + p2 (s1 - s0)) / (2A)
 * the columns of the UV -> 3D Jacobian; a = S_s.S_s, b = S_s.S_t, c = S_t.S_t;
 *   L2(T) = sqrt((a + c) / 2),  L∞(T) = sqrt((a + c + sqrt((a - c)^2 + 4b^2)) / 2)
 * (L∞ is the largest singular value).
 *
 * Only faces with |A| > tau = 1e-10/F are used ("counted" faces below); the
 * sums ΣA_uv = Σ|A| and ΣA_3d run over the counted faces, and
 * sigma = sqrt(ΣA_uv / ΣA_3d) is the map's overall scale.
 *
 * stretch_l2   sqrt(Σ L2(T)^2 A_3d(T) / Σ A_3d) * sigma
 * stretch_linf max_T L∞(T) * sigma
 *              (multiplied by sigma so that an isometry up to scale gives 1)
 * angle_mean   mean over the corners of counted faces of |UV angle - 3D angle|,
 *              degrees; each angle by atan2(|e1 x e2|, e1.e2), so a flipped
 *              face is measured by the shape of its mirror image
 * angle_max    the largest such difference
 * area_max     max over counted faces of max(r, 1/r),
 *              r = (|A| / ΣA_uv) / (A_3d / ΣA_3d)
 * along_field  for counted faces with a nonzero direction d: h = d projected
 *              on the face plane (skipped if that is zero), ĥ = h/|h|, J the
 *              3D -> UV differential of the face (J (p_k - p_0) = q_k - q_0);
 *              Σ |J ĥ| A_3d / Σ A_3d over those faces, divided by sigma (an
 *              isometry up to scale gives 1). NaN without directions, or when
 *              no face has a usable direction.
 * Every figure is NaN when no face is counted.
 */
#include "core/distortion.h"

#include <assert.h>
#include <math.h>

#include "core/uv_area.h"
#include "core/vec3.h"

/* Sums and extremes over the counted faces. */
struct tally {
    double l2_sum, linf, ang_sum, ang_max, area_max, along_sum, along_area;
    long corners;
};

static double angle2(const double *a, const double *b)
{
    return atan2(fabs(a[0] * b[1] - a[1] * b[0]), a[0] * b[0] + a[1] * b[1]);
}

static double uv_area(const double *q0, const double *q1, const double *q2)
{
    return 0.5 * ap_uv_area2(q0, q1, q2);
}

static double area3(const double *p0, const double *p1, const double *p2)
{
    double e1[3], e2[3], n[3];
    sub3(p1, p0, e1);
    sub3(p2, p0, e2);
    cross3(e1, e2, n);
    return 0.5 * norm3(n);
}

/* |J ĥ| for direction d on the face, or -1 when d has no component in the
 * face plane (or the face has no plane). */
static double along(const double *p0, const double *p1, const double *p2, const double *q0,
                    const double *q1, const double *q2, const double *d)
{
    double e1[3], e2[3], n[3], h[3], xy[2];
    sub3(p1, p0, e1);
    sub3(p2, p0, e2);
    cross3(e1, e2, n);
    double nn = dot3(n, n);
    if (!(nn > 0.0))
        return -1.0;
    double dn = dot3(d, n) / nn;
    for (int k = 0; k < 3; k++)
        h[k] = d[k] - dn * n[k];
    double hh = norm3(h);
    if (!(hh > 0.0))
        return -1.0;
    for (int k = 0; k < 3; k++)
        h[k] /= hh;
    /* ĥ = x e1 + y e2 (exact: ĥ is in the plane); the Gram determinant as
     * |e1×e2|², which keeps its digits on a sliver face */
    plane_coordinates(e1, e2, h, xy);
    double ju = xy[0] * (q1[0] - q0[0]) + xy[1] * (q2[0] - q0[0]);
    double jv = xy[0] * (q1[1] - q0[1]) + xy[1] * (q2[1] - q0[1]);
    return sqrt(ju * ju + jv * jv); /* UV-scale numbers: hypot's care is not needed, its cost is */
}

/* ΣA_uv and ΣA_3d over the counted faces; false when either is zero. */
static bool counted_sums(const struct ap_mesh *m, const double *uv, double tau, double *sum_uv,
                         double *sum_3d)
{
    *sum_uv = *sum_3d = 0.0;
    for (int f = 0; f < m->nf; f++) {
        const int *t = m->tri + 3 * (size_t)f;
        const double *q0 = uv + 2 * (size_t)t[0], *q1 = uv + 2 * (size_t)t[1],
                     *q2 = uv + 2 * (size_t)t[2];
        double A = uv_area(q0, q1, q2);
        if (!(fabs(A) > tau))
            continue;
        *sum_uv += fabs(A);
        *sum_3d +=
            area3(m->xyz + 3 * (size_t)t[0], m->xyz + 3 * (size_t)t[1], m->xyz + 3 * (size_t)t[2]);
    }
    return *sum_uv > 0.0 && *sum_3d > 0.0;
}

/* The L2 and L∞ stretch of one face [S01]. The sums of p_k (t_{k+1} - t_{k+2})
 * are translation invariant, so they run on p_k - p_0: with absolute
 * coordinates (a scan far from the origin) the terms would be |p|/|edge|
 * times larger than the result and cancel that many digits. */
static void add_stretch(const double *p[3], const double *q[3], double A, double A3,
                        struct tally *t)
{
    double e1[3], e2[3], Ss[3], St[3];
    sub3(p[1], p[0], e1);
    sub3(p[2], p[0], e2);
    for (int k = 0; k < 3; k++) {
        Ss[k] = (e1[k] * (q[2][1] - q[0][1]) + e2[k] * (q[0][1] - q[1][1])) / (2.0 * A);
        St[k] = (e1[k] * (q[0][0] - q[2][0]) + e2[k] * (q[1][0] - q[0][0])) / (2.0 * A);
    }
    double a = dot3(Ss, Ss), b = dot3(Ss, St), c = dot3(St, St);
    t->l2_sum += 0.5 * (a + c) * A3;
    t->linf = fmax(t->linf, sqrt(0.5 * (a + c + sqrt((a - c) * (a - c) + 4.0 * b * b))));
}

/* |UV angle - 3D angle| at the three corners of one face, in degrees. */
static void add_angles(const double *p[3], const double *q[3], struct tally *t)
{
    for (int k = 0; k < 3; k++) {
        const double *p0 = p[k], *p1 = p[(k + 1) % 3], *p2 = p[(k + 2) % 3];
        const double *q0 = q[k], *q1 = q[(k + 1) % 3], *q2 = q[(k + 2) % 3];
        double e1[3], e2[3], u1[2] = {q1[0] - q0[0], q1[1] - q0[1]},
                             u2[2] = {q2[0] - q0[0], q2[1] - q0[1]};
        sub3(p1, p0, e1);
        sub3(p2, p0, e2);
        double diff = fabs(angle2(u1, u2) - angle3(e1, e2)) * (180.0 / AP_PI);
        t->ang_sum += diff;
        t->ang_max = fmax(t->ang_max, diff);
        t->corners++;
    }
}

void ap_distortion_measure(const struct ap_mesh *m, const double *uv, const double *directions,
                           struct ap_distortion *d)
{
    double tau = ap_area_tolerance(m->nf), sum_uv, sum_3d;
    struct tally t = {0};

    d->stretch_l2 = d->stretch_linf = d->angle_mean = d->angle_max = NAN;
    d->area_max = d->along_field = NAN;
    if (!counted_sums(m, uv, tau, &sum_uv, &sum_3d))
        return;
    double sigma = sqrt(sum_uv / sum_3d);

    for (int f = 0; f < m->nf; f++) {
        const int *tri = m->tri + 3 * (size_t)f;
        const double *p[3], *q[3];
        for (int k = 0; k < 3; k++) {
            p[k] = m->xyz + 3 * (size_t)tri[k];
            q[k] = uv + 2 * (size_t)tri[k];
        }
        double A = uv_area(q[0], q[1], q[2]);
        if (!(fabs(A) > tau))
            continue;
        double A3 = area3(p[0], p[1], p[2]);
        add_stretch(p, q, A, A3, &t);
        add_angles(p, q, &t);

        double r = (fabs(A) / sum_uv) / (A3 / sum_3d);
        t.area_max = r > 0.0 ? fmax(t.area_max, fmax(r, 1.0 / r)) : INFINITY;

        const double *dir = directions ? directions + 3 * (size_t)f : NULL;
        if (dir && (dir[0] != 0.0 || dir[1] != 0.0 || dir[2] != 0.0)) {
            double g = along(p[0], p[1], p[2], q[0], q[1], q[2], dir);
            if (g >= 0.0) {
                t.along_sum += g * A3;
                t.along_area += A3;
            }
        }
    }
    assert(t.corners > 0); /* counted_sums() found a counted face */
    d->stretch_l2 = sqrt(t.l2_sum / sum_3d) * sigma;
    d->stretch_linf = t.linf * sigma;
    d->angle_mean = t.ang_sum / (double)t.corners;
    d->angle_max = t.ang_max;
    d->area_max = t.area_max;
    if (t.along_area > 0.0)
        d->along_field = t.along_sum / t.along_area / sigma;
}

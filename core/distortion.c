/*
 * distortion.c -- distortion figures of a UV map.
 *
 * [S01] P. Sander, J. Snyder, S. Gortler, H. Hoppe, "Texture mapping
 *       progressive meshes", SIGGRAPH 2001, §3 (L2 and L∞ stretch).
 * [N]   docs/conventions.md, "Validity" (tau).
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

#include <math.h>

#define PI 3.14159265358979323846

static void sub3(const double *a, const double *b, double *o)
{
    o[0] = a[0] - b[0];
    o[1] = a[1] - b[1];
    o[2] = a[2] - b[2];
}

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double *a, const double *b, double *o)
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

static double angle3(const double *a, const double *b)
{
    double c[3];
    cross3(a, b, c);
    return atan2(sqrt(dot3(c, c)), dot3(a, b));
}

static double angle2(const double *a, const double *b)
{
    return atan2(fabs(a[0] * b[1] - a[1] * b[0]), a[0] * b[0] + a[1] * b[1]);
}

static double uv_area(const double *q0, const double *q1, const double *q2)
{
    return 0.5 * ((q1[0] - q0[0]) * (q2[1] - q0[1]) - (q1[1] - q0[1]) * (q2[0] - q0[0]));
}

static double area3(const double *p0, const double *p1, const double *p2)
{
    double e1[3], e2[3], n[3];
    sub3(p1, p0, e1);
    sub3(p2, p0, e2);
    cross3(e1, e2, n);
    return 0.5 * sqrt(dot3(n, n));
}

/* |J ĥ| for direction d on the face, or -1 when d has no component in the
 * face plane (or the face has no plane). */
static double along(const double *p0, const double *p1, const double *p2, const double *q0,
                    const double *q1, const double *q2, const double *d)
{
    double e1[3], e2[3], n[3], h[3];
    sub3(p1, p0, e1);
    sub3(p2, p0, e2);
    cross3(e1, e2, n);
    double nn = dot3(n, n);
    if (!(nn > 0.0))
        return -1.0;
    double dn = dot3(d, n) / nn;
    for (int k = 0; k < 3; k++)
        h[k] = d[k] - dn * n[k];
    double hh = sqrt(dot3(h, h));
    if (!(hh > 0.0))
        return -1.0;
    for (int k = 0; k < 3; k++)
        h[k] /= hh;
    /* ĥ = x e1 + y e2 (exact: ĥ is in the plane), by the 2x2 normal equations */
    double g11 = dot3(e1, e1), g12 = dot3(e1, e2), g22 = dot3(e2, e2);
    double r1 = dot3(h, e1), r2 = dot3(h, e2);
    double det = g11 * g22 - g12 * g12;
    double x = (g22 * r1 - g12 * r2) / det, y = (g11 * r2 - g12 * r1) / det;
    double ju = x * (q1[0] - q0[0]) + y * (q2[0] - q0[0]);
    double jv = x * (q1[1] - q0[1]) + y * (q2[1] - q0[1]);
    return hypot(ju, jv);
}

void ap_distortion_measure(const struct ap_mesh *m, const double *uv, const double *directions,
                           struct ap_distortion *d)
{
    double tau = 1e-10 / (m->nf > 0 ? m->nf : 1);
    double sum_uv = 0.0, sum_3d = 0.0;
    double l2_sum = 0.0, linf = 0.0, ang_sum = 0.0, ang_max = 0.0;
    double along_sum = 0.0, along_area = 0.0;
    long corners = 0;

    d->stretch_l2 = d->stretch_linf = d->angle_mean = d->angle_max = NAN;
    d->area_max = d->along_field = NAN;

    /* pass 1: the sums that normalize everything */
    for (int f = 0; f < m->nf; f++) {
        const int *t = m->tri + 3 * (size_t)f;
        const double *q0 = uv + 2 * (size_t)t[0], *q1 = uv + 2 * (size_t)t[1],
                     *q2 = uv + 2 * (size_t)t[2];
        double A = uv_area(q0, q1, q2);
        if (!(fabs(A) > tau))
            continue;
        sum_uv += fabs(A);
        sum_3d +=
            area3(m->xyz + 3 * (size_t)t[0], m->xyz + 3 * (size_t)t[1], m->xyz + 3 * (size_t)t[2]);
    }
    if (!(sum_uv > 0.0 && sum_3d > 0.0))
        return;
    double sigma = sqrt(sum_uv / sum_3d);
    double area_max = 0.0;

    for (int f = 0; f < m->nf; f++) {
        const int *t = m->tri + 3 * (size_t)f;
        const double *p[3], *q[3];
        for (int k = 0; k < 3; k++) {
            p[k] = m->xyz + 3 * (size_t)t[k];
            q[k] = uv + 2 * (size_t)t[k];
        }
        double A = uv_area(q[0], q[1], q[2]);
        if (!(fabs(A) > tau))
            continue;
        double A3 = area3(p[0], p[1], p[2]);

        double Ss[3], St[3];
        for (int k = 0; k < 3; k++) {
            Ss[k] = (p[0][k] * (q[1][1] - q[2][1]) + p[1][k] * (q[2][1] - q[0][1]) +
                     p[2][k] * (q[0][1] - q[1][1])) /
                    (2.0 * A);
            St[k] = (p[0][k] * (q[2][0] - q[1][0]) + p[1][k] * (q[0][0] - q[2][0]) +
                     p[2][k] * (q[1][0] - q[0][0])) /
                    (2.0 * A);
        }
        double a = dot3(Ss, Ss), b = dot3(Ss, St), c = dot3(St, St);
        l2_sum += 0.5 * (a + c) * A3;
        linf = fmax(linf, sqrt(0.5 * (a + c + sqrt((a - c) * (a - c) + 4.0 * b * b))));

        for (int k = 0; k < 3; k++) {
            const double *p0 = p[k], *p1 = p[(k + 1) % 3], *p2 = p[(k + 2) % 3];
            const double *q0 = q[k], *q1 = q[(k + 1) % 3], *q2 = q[(k + 2) % 3];
            double e1[3], e2[3], u1[2] = {q1[0] - q0[0], q1[1] - q0[1]},
                                 u2[2] = {q2[0] - q0[0], q2[1] - q0[1]};
            sub3(p1, p0, e1);
            sub3(p2, p0, e2);
            double diff = fabs(angle2(u1, u2) - angle3(e1, e2)) * (180.0 / PI);
            ang_sum += diff;
            ang_max = fmax(ang_max, diff);
            corners++;
        }

        double r = (fabs(A) / sum_uv) / (A3 / sum_3d);
        if (r > 0.0)
            area_max = fmax(area_max, fmax(r, 1.0 / r));
        else
            area_max = INFINITY;

        if (directions) {
            const double *dir = directions + 3 * (size_t)f;
            if (dir[0] != 0.0 || dir[1] != 0.0 || dir[2] != 0.0) {
                double g = along(p[0], p[1], p[2], q[0], q[1], q[2], dir);
                if (g >= 0.0) {
                    along_sum += g * A3;
                    along_area += A3;
                }
            }
        }
    }
    d->stretch_l2 = sqrt(l2_sum / sum_3d) * sigma;
    d->stretch_linf = linf * sigma;
    d->angle_mean = ang_sum / (double)corners;
    d->angle_max = ang_max;
    d->area_max = area_max;
    if (along_area > 0.0)
        d->along_field = along_sum / along_area / sigma;
}

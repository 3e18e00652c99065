/*
 * picture_quantity.c -- what each UV face is (flipped, degenerate, ear) and
 * the per-face quantities the uv picture colours it by.
 *
 * [S01] P. Sander, J. Snyder, S. Gortler, H. Hoppe, "Texture mapping
 *       progressive meshes", SIGGRAPH 2001, §3.
 * [N]   docs/conventions.md, "Validity", "Ears".
 *
 * A        the face's signed UV area (true area), positive counter-clockwise
 * tau      1e-10 / F; flipped A < -tau, degenerate |A| <= tau, ears apart:
 *          exactly core/validity.c's rule, so the picture's counts are the
 *          result's counts
 * A3       the face's 3D area
 * sigma    sqrt(sum |A| / sum A3) over faces with |A| > tau (the map's scale)
 * stretch  L2(T) * sigma, L2(T) = sqrt((a + c) / 2) with a = S_s.S_s,
 *          c = S_t.S_t the UV -> 3D Jacobian's columns [S01]: the per-face
 *          term of core/distortion.c's stretch_l2 (1 for an isometry up to
 *          scale); NaN where |A| <= tau
 * area     (|A| / sum |A|) / (A3 / sum A3): the face's share of the square
 *          over its share of the surface (core/distortion.c's r); NaN where
 *          |A| <= tau or A3 = 0
 * beta     the mean of beta_eff / beta over the face's vertices where it is
 *          finite (interior vertices); NaN when none is
 */
#include <math.h>
#include <string.h>

#include "api/picture_internal.h"

static double uv_area(const double *uv, const int *t)
{
    const double *a = uv + 2 * (size_t)t[0], *b = uv + 2 * (size_t)t[1], *c = uv + 2 * (size_t)t[2];
    return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}

static double area3(const struct ap_mesh *m, int f)
{
    double n[3];
    pic_face_cross(m, f, n);
    return 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

void pic_classify_faces(const struct api_picture_input *in, unsigned char *cls, int *flipped,
                        int *degenerate)
{
    const struct ap_mesh *m = in->mesh;
    double tau = 1e-10 / m->nf;
    memset(cls, PIC_FACE_OK, (size_t)m->nf);
    for (int k = 0; k < in->n_ears; k++)
        if (in->ear_faces[k] >= 0 && in->ear_faces[k] < m->nf)
            cls[in->ear_faces[k]] = PIC_FACE_EAR;
    *flipped = *degenerate = 0;
    for (int f = 0; f < m->nf; f++) {
        if (cls[f] == PIC_FACE_EAR)
            continue;
        double A = uv_area(in->uv, m->tri + 3 * (size_t)f);
        if (A < -tau) {
            cls[f] = PIC_FACE_FLIPPED;
            ++*flipped;
        } else if (fabs(A) <= tau) {
            cls[f] = PIC_FACE_DEGENERATE;
            ++*degenerate;
        }
    }
}

/* L2(T)^2 = (a + c) / 2 of [S01] for face t with signed UV area A != 0. */
static double l2_squared(const double *xyz, const double *uv, const int *t, double A)
{
    const double *p[3], *q[3];
    for (int k = 0; k < 3; k++) {
        p[k] = xyz + 3 * (size_t)t[k];
        q[k] = uv + 2 * (size_t)t[k];
    }
    double a = 0, c = 0;
    for (int k = 0; k < 3; k++) {
        double Ss = (p[0][k] * (q[1][1] - q[2][1]) + p[1][k] * (q[2][1] - q[0][1]) +
                     p[2][k] * (q[0][1] - q[1][1])) /
                    (2.0 * A);
        double St = (p[0][k] * (q[2][0] - q[1][0]) + p[1][k] * (q[0][0] - q[2][0]) +
                     p[2][k] * (q[1][0] - q[0][0])) /
                    (2.0 * A);
        a += Ss * Ss;
        c += St * St;
    }
    return 0.5 * (a + c);
}

static void beta_values(const struct api_picture_input *in, double *val)
{
    const struct ap_mesh *m = in->mesh;
    for (int f = 0; f < m->nf; f++) {
        const int *t = m->tri + 3 * (size_t)f;
        double sum = 0;
        int n = 0;
        for (int k = 0; k < 3; k++) {
            double r = in->beta_eff[t[k]] / in->beta;
            if (isfinite(r)) {
                sum += r;
                n++;
            }
        }
        val[f] = n ? sum / n : NAN;
    }
}

static void metric_values(const struct api_picture_input *in, bool stretch, double *val)
{
    const struct ap_mesh *m = in->mesh;
    double tau = 1e-10 / m->nf, sum_uv = 0, sum_3d = 0;
    for (int f = 0; f < m->nf; f++) {
        const int *t = m->tri + 3 * (size_t)f;
        double A = uv_area(in->uv, t);
        if (fabs(A) > tau) {
            sum_uv += fabs(A);
            sum_3d += area3(m, f);
        }
    }
    double sigma = sqrt(sum_uv / sum_3d);
    for (int f = 0; f < m->nf; f++) {
        const int *t = m->tri + 3 * (size_t)f;
        double A = uv_area(in->uv, t), A3 = area3(m, f);
        val[f] = NAN;
        if (!(fabs(A) > tau) || !(sum_uv > 0 && sum_3d > 0))
            continue;
        if (stretch)
            val[f] = sqrt(l2_squared(m->xyz, in->uv, t, A)) * sigma;
        else if (A3 > 0)
            val[f] = (fabs(A) / sum_uv) / (A3 / sum_3d);
    }
}

void pic_face_values(const struct api_picture_input *in, enum api_picture_color c, double *val)
{
    const struct ap_mesh *m = in->mesh;
    switch (c) {
    case API_PICTURE_COLOR_BETA:
        beta_values(in, val);
        break;
    case API_PICTURE_COLOR_STRETCH:
    case API_PICTURE_COLOR_AREA:
        metric_values(in, c == API_PICTURE_COLOR_STRETCH, val);
        break;
    default:
        for (int f = 0; f < m->nf; f++)
            val[f] = NAN;
        break;
    }
}

bool pic_color_is_log(enum api_picture_color c)
{
    return c == API_PICTURE_COLOR_STRETCH || c == API_PICTURE_COLOR_AREA;
}

const char *pic_color_title(enum api_picture_color c)
{
    switch (c) {
    case API_PICTURE_COLOR_BETA:
        return "\xce\xb2_eff / \xce\xb2"; /* β_eff / β */
    case API_PICTURE_COLOR_STRETCH:
        return "L2 stretch";
    case API_PICTURE_COLOR_AREA:
        return "area ratio";
    default:
        return "";
    }
}

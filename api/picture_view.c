/*
 * picture_view.c -- the orthographic view of the 3D pictures: its default
 * direction, the camera frame and the fit into the picture.
 *
 * Default direction: the unit d maximising the projected area
 *     P(d) = sum_f |a_f . d|,   a_f = A_f n_f = (p1 - p0) x (p2 - p0) / 2,
 * i.e. the direction of least area foreshortening. P is the support function
 * of the zonotope Z = sum_f [-a_f, a_f], so max_{|d|=1} P(d) is the largest
 * |z| over Z, reached at a vertex z = sum_f s_f a_f with s_f = sign(a_f . d).
 * The iteration d <- z(d) / |z(d)| never decreases P (P(d') >= z.d' = |z| >=
 * z.d = P(d)) and stops when the signs repeat: a local maximum, found from
 * a few starts (the vector area sum_f a_f, which is right for a patch close to
 * a disk but cancels on a curved cap; the top eigenvector of
 * sum_f a_f a_f^T / |a_f|, the best fit of (n . d)^2; the best coordinate
 * axis). The sign of d is then chosen so that sum_f a_f . d >= 0: the eye sees
 * the side the faces' normals point to.
 *
 * Frame: up is world +z projected onto the view plane (world +y when the view
 * is within ~18 degrees of z), right = up x eye, so right x up = eye: x to the
 * right, y up on screen, the eye looking down -eye.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "api/picture_internal.h"

static void cross(const double *a, const double *b, double *o)
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

static double dot(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static bool normalize(double *v)
{
    double n = sqrt(dot(v, v));
    if (!(n > 0) || !isfinite(n))
        return false;
    v[0] /= n;
    v[1] /= n;
    v[2] /= n;
    return true;
}

/* The area vectors as floats (a third of the doubles' memory: the climb
 * below is bandwidth-bound on big meshes), and in the same pass the starts'
 * data: the vector area sum_f a_f, sum_f |a_f,k| per axis k (P at the
 * axes), and M = sum_f a_f a_f^T / |a_f|. */
struct areas {
    float *a;
    double sum[3], axis[3], M[3][3];
};

static bool area_vectors(const struct ap_mesh *m, struct areas *A)
{
    memset(A, 0, sizeof *A);
    A->a = malloc(3 * (size_t)m->nf * sizeof *A->a);
    if (!A->a)
        return false;
    for (int f = 0; f < m->nf; f++) {
        double n[3];
        pic_face_cross(m, f, n);
        double len = 0.5 * sqrt(dot(n, n));
        for (int k = 0; k < 3; k++) {
            double v = 0.5 * n[k];
            A->a[3 * (size_t)f + k] = (float)v;
            A->sum[k] += v;
            A->axis[k] += fabs(v);
            for (int j = 0; len > 0 && j < 3; j++)
                A->M[k][j] += v * 0.5 * n[j] / len;
        }
    }
    return true;
}

/* One step: P(d) and z(d) = sum_f sign(a_f . d) a_f. */
static double projected_area(const float *a, int nf, const double *d, double *z)
{
    double p = 0, zz[3] = {0, 0, 0};
    for (size_t f = 0; f < (size_t)nf; f++) {
        const float *v = a + 3 * f;
        double s = v[0] * d[0] + v[1] * d[1] + v[2] * d[2];
        double sg = s < 0 ? -1.0 : 1.0;
        p += fabs(s);
        zz[0] += sg * v[0];
        zz[1] += sg * v[1];
        zz[2] += sg * v[2];
    }
    if (z) {
        z[0] = zz[0];
        z[1] = zz[1];
        z[2] = zz[2];
    }
    return p;
}

/* Climbs from d (unit) to a local maximum of P; returns P there. The signs
 * repeating gives the same z to the bit (same terms, same order): the end. */
static double climb(const float *a, int nf, double *d)
{
    double last[3] = {NAN, NAN, NAN};
    for (int it = 0; it < 50; it++) {
        double z[3];
        double p = projected_area(a, nf, d, z);
        if (z[0] == last[0] && z[1] == last[1] && z[2] == last[2])
            return p;
        memcpy(last, z, sizeof last);
        if (!normalize(z))
            return p;
        memcpy(d, z, sizeof z);
    }
    return projected_area(a, nf, d, NULL);
}

/* Top eigenvector of M by power iteration from d. */
static void top_axis(double M[3][3], double *d)
{
    for (int it = 0; it < 200; it++) {
        double w[3];
        for (int i = 0; i < 3; i++)
            w[i] = M[i][0] * d[0] + M[i][1] * d[1] + M[i][2] * d[2];
        if (!normalize(w))
            return;
        memcpy(d, w, sizeof w);
    }
}

static double try_start(const float *a, int nf, const double *start, double *best_d, double best)
{
    double d[3] = {start[0], start[1], start[2]};
    if (!normalize(d))
        return best;
    double p = climb(a, nf, d);
    if (p > best) {
        memcpy(best_d, d, sizeof d);
        return p;
    }
    return best;
}

int pic_default_view(const struct ap_mesh *m, double d[3])
{
    if (!m || m->nf <= 0 || !m->xyz || !m->tri)
        return -2;
    struct areas A;
    if (!area_vectors(m, &A))
        return -1;
    double best = 0, bd[3] = {0, 0, 1};
    best = try_start(A.a, m->nf, A.sum, bd, best);
    double e[3] = {A.sum[0], A.sum[1], A.sum[2]};
    if (!normalize(e))
        e[0] = 1, e[1] = 0.5, e[2] = 0.25;
    top_axis(A.M, e);
    best = try_start(A.a, m->nf, e, bd, best);
    int k = A.axis[0] >= A.axis[1] && A.axis[0] >= A.axis[2] ? 0 : A.axis[1] >= A.axis[2] ? 1 : 2;
    best = try_start(A.a, m->nf, (double[3]){k == 0, k == 1, k == 2}, bd, best);
    double side = dot(bd, A.sum);
    free(A.a);
    if (!(best > 0) || !isfinite(best))
        return -2;
    double sg = side < 0 ? -1.0 : 1.0;
    for (k = 0; k < 3; k++)
        d[k] = sg * bd[k];
    return 0;
}

bool api_picture_default_view(const struct ap_mesh *m, double d[3])
{
    return pic_default_view(m, d) == 0;
}

void pic_view_project(const struct pic_view *v, const double p[3], float *x, float *y)
{
    *x = (float)(v->x0 + v->scale * dot(v->right, p));
    *y = (float)(v->y0 - v->scale * dot(v->up, p));
}

static void frame(const double eye[3], struct pic_view *v)
{
    double w[3] = {0, 0, 1};
    if (fabs(eye[2]) > 0.95)
        w[0] = 0, w[1] = 1, w[2] = 0;
    double k = dot(w, eye);
    for (int i = 0; i < 3; i++) {
        v->eye[i] = eye[i];
        v->up[i] = w[i] - k * eye[i];
    }
    normalize(v->up);
    cross(v->up, v->eye, v->right);
}

bool pic_view_fit(const struct ap_mesh *m, const double eye[3], int size, struct pic_view *v,
                  struct api_error *err)
{
    frame(eye, v);
    double r0 = INFINITY, r1 = -INFINITY, u0 = INFINITY, u1 = -INFINITY;
    for (int i = 0; i < m->nv; i++) {
        const double *p = m->xyz + 3 * (size_t)i;
        double r = dot(v->right, p), u = dot(v->up, p);
        r0 = fmin(r0, r), r1 = fmax(r1, r);
        u0 = fmin(u0, u), u1 = fmax(u1, u);
    }
    double extent = fmax(r1 - r0, u1 - u0);
    if (!(extent > 0) || !isfinite(extent))
        return api_fail(err, API_CODE_BAD_PARAMETER,
                        "the mesh projects to a point seen from view=%g,%g,%g: nothing to draw",
                        eye[0], eye[1], eye[2]);
    int margin = size / 32 > 6 ? size / 32 : 6;
    v->scale = (size - 2.0 * margin) / extent;
    v->width = (int)ceil((r1 - r0) * v->scale) + 2 * margin;
    v->height = (int)ceil((u1 - u0) * v->scale) + 2 * margin;
    if (v->width > size)
        v->width = size;
    if (v->height > size)
        v->height = size;
    v->x0 = margin - v->scale * r0;
    v->y0 = margin + v->scale * u1;
    return true;
}

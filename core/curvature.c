/*
 * curvature.c -- per-face second fundamental form from normal differences
 * [R04 §3], and principal curvatures and directions.
 *
 * [R04] S. Rusinkiewicz, "Estimating curvatures and their derivatives on
 *       triangle meshes", 3DPVT 2004: on a face with edges e_i and vertex
 *       normals n_i, II (e_i · u, e_i · v) = (Δn_i · u, Δn_i · v) for the
 *       three edges (Δn_i the difference of the normals at e_i's ends, in
 *       the same order), solved for the symmetric II in least squares; then
 *       the per-face tensors are averaged onto the vertices [R04 §3-4] (here
 *       with face-area weights and by projection instead of R04's rotation
 *       of coordinate frames, the same to first order in the normals'
 *       angle), and each face takes the mean of its three vertices' tensors.
 * [TW98] G. Thürmer, C. Wüthrich, "Computing vertex normals from polygonal
 *        facets", JGT 3(1) 1998: vertex normals weighted by corner angles
 *        (our choice of weights).
 *
 * u, v      the face frame e1, e2 (face_graph.h)
 * a, b, c   II = [[a, b], [b, c]] in (u, v)
 * H, d      (a + c)/2 and sqrt(((a - c)/2)² + b²): κ1,2 = H ± d
 * zmax      e^{2iθ} of the eigenvector of the larger |κ|: ((a - c) + 2ib)/2d
 *           for κ1 = H + d when H >= 0, its negative (the perpendicular)
 *           otherwise. Chosen by |κ| so that flipping every normal (which
 *           negates II) does not swap min and max.
 */
#include "core/curvature.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static double corner_angle(const double *p, const double *q, const double *r, double *n)
{
    double a[3], b[3];
    for (int k = 0; k < 3; k++) {
        a[k] = q[k] - p[k];
        b[k] = r[k] - p[k];
    }
    n[0] = a[1] * b[2] - a[2] * b[1];
    n[1] = a[2] * b[0] - a[0] * b[2];
    n[2] = a[0] * b[1] - a[1] * b[0];
    double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int k = 0; k < 3; k++)
        n[k] /= len;
    return atan2(len, a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
}

/* Unit angle-weighted vertex normals [TW98]. */
static void vertex_normals(const struct ap_mesh *m, double *vn)
{
    memset(vn, 0, sizeof(double) * 3 * (size_t)m->nv);
    for (int f = 0; f < m->nf; f++) {
        const int *t = m->tri + 3 * f;
        for (int k = 0; k < 3; k++) {
            double n[3];
            double w = corner_angle(m->xyz + 3 * t[k], m->xyz + 3 * t[(k + 1) % 3],
                                    m->xyz + 3 * t[(k + 2) % 3], n);
            for (int i = 0; i < 3; i++)
                vn[3 * t[k] + i] += w * n[i];
        }
    }
    for (int v = 0; v < m->nv; v++) { /* a fan folded onto itself can cancel: leave 0 */
        double *n = vn + 3 * v, len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (int i = 0; i < 3 && len > 0.0; i++)
            n[i] /= len;
    }
}

/* Least squares for (a, b, c) from the three edges of face f [R04 §3]. */
static void face_tensor(const struct ap_mesh *m, const struct ap_face_graph *g, const double *vn,
                        int f, double *II)
{
    const int *t = m->tri + 3 * f;
    const double *u = g->frame + 6 * f, *v = u + 3;
    double A[3][3] = {{0}}, r[3] = {0};
    for (int k = 0; k < 3; k++) {
        int i = t[(k + 1) % 3], j = t[(k + 2) % 3]; /* edge i -> j, opposite corner k */
        double e[3], dn[3];
        for (int q = 0; q < 3; q++) {
            e[q] = m->xyz[3 * j + q] - m->xyz[3 * i + q];
            dn[q] = vn[3 * j + q] - vn[3 * i + q];
        }
        double eu = e[0] * u[0] + e[1] * u[1] + e[2] * u[2];
        double ev = e[0] * v[0] + e[1] * v[1] + e[2] * v[2];
        double nu = dn[0] * u[0] + dn[1] * u[1] + dn[2] * u[2];
        double nv = dn[0] * v[0] + dn[1] * v[1] + dn[2] * v[2];
        /* rows (eu, ev, 0) -> nu and (0, eu, ev) -> nv, normal equations */
        A[0][0] += eu * eu;
        A[0][1] += eu * ev;
        A[1][1] += ev * ev + eu * eu;
        A[1][2] += eu * ev;
        A[2][2] += ev * ev;
        r[0] += eu * nu;
        r[1] += ev * nu + eu * nv;
        r[2] += ev * nv;
    }
    A[1][0] = A[0][1];
    A[2][1] = A[1][2];
    /* A = [[p, q, 0], [q, s, w], [0, w, y]]: tridiagonal, solved directly */
    double p = A[0][0], q = A[0][1], s = A[1][1], w = A[1][2], y = A[2][2];
    double det = p * (s * y - w * w) - q * q * y;
    II[0] = (r[0] * (s * y - w * w) - q * (r[1] * y - w * r[2])) / det;
    II[1] = (p * (r[1] * y - w * r[2]) - q * r[0] * y) / det;
    II[2] = (p * (s * r[2] - w * r[1]) - q * q * r[2] + r[0] * q * w) / det;
}

/* Adds w × the face tensor (a, b, c) in the frame (u, v) to the 3D tangent
 * tensor S (row-major 3x3): a uu' + b (uv' + vu') + c vv'. */
static void add_3d(const double *u, const double *v, const double *abc, double w, double *S)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            S[3 * i + j] += w * (abc[0] * u[i] * u[j] + abc[1] * (u[i] * v[j] + v[i] * u[j]) +
                                 abc[2] * v[i] * v[j]);
}

static double face_area(const struct ap_mesh *m, int f)
{
    const double *p = m->xyz + 3 * m->tri[3 * f], *q = m->xyz + 3 * m->tri[3 * f + 1],
                 *r = m->xyz + 3 * m->tri[3 * f + 2];
    double a[3], b[3];
    for (int k = 0; k < 3; k++) {
        a[k] = q[k] - p[k];
        b[k] = r[k] - p[k];
    }
    double c0 = a[1] * b[2] - a[2] * b[1], c1 = a[2] * b[0] - a[0] * b[2],
           c2 = a[0] * b[1] - a[1] * b[0];
    return 0.5 * sqrt(c0 * c0 + c1 * c1 + c2 * c2);
}

/* [R04 §3]: the per-face tensors averaged to the vertices (weighted by face
 * area), and each face's tensor the mean of its three vertices', projected
 * back onto the face plane. This is what makes the estimate stable on
 * irregular meshes; a single face's three normal differences are noisy. */
static void average_tensors(const struct ap_mesh *m, const struct ap_face_graph *g, double *II,
                            double *S, double *wsum)
{
    memset(S, 0, sizeof(double) * 9 * (size_t)m->nv);
    memset(wsum, 0, sizeof(double) * (size_t)m->nv);
    for (int f = 0; f < m->nf; f++) {
        const double *u = g->frame + 6 * f, *v = u + 3;
        double w = face_area(m, f);
        for (int k = 0; k < 3; k++) {
            int x = m->tri[3 * f + k];
            add_3d(u, v, II + 3 * f, w, S + 9 * x);
            wsum[x] += w;
        }
    }
    for (int f = 0; f < m->nf; f++) {
        const double *u = g->frame + 6 * f, *v = u + 3;
        double Su[3] = {0, 0, 0}, Sv[3] = {0, 0, 0};
        for (int k = 0; k < 3; k++) {
            int x = m->tri[3 * f + k];
            const double *T = S + 9 * x;
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) {
                    Su[i] += T[3 * i + j] * u[j] / (3.0 * wsum[x]);
                    Sv[i] += T[3 * i + j] * v[j] / (3.0 * wsum[x]);
                }
        }
        II[3 * f] = u[0] * Su[0] + u[1] * Su[1] + u[2] * Su[2];
        II[3 * f + 1] = u[0] * Sv[0] + u[1] * Sv[1] + u[2] * Sv[2];
        II[3 * f + 2] = v[0] * Sv[0] + v[1] * Sv[1] + v[2] * Sv[2];
    }
}

enum ap_status ap_curvature_faces(const struct ap_mesh *m, const struct ap_face_graph *g,
                                  double *II, struct ap_error *err)
{
    double *vn = malloc(sizeof(double) * 3 * ((size_t)m->nv + 1));
    double *S = malloc(sizeof(double) * 9 * ((size_t)m->nv + 1));
    double *wsum = malloc(sizeof(double) * ((size_t)m->nv + 1));
    if (!vn || !S || !wsum) {
        free(vn);
        free(S);
        free(wsum);
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory estimating curvature");
    }
    vertex_normals(m, vn);
    for (int f = 0; f < m->nf; f++)
        face_tensor(m, g, vn, f, II + 3 * f);
    average_tensors(m, g, II, S, wsum);
    free(vn);
    free(S);
    free(wsum);
    return AP_OK;
}

void ap_curvature_principal(const double II[3], double *magnitude, double complex *zmax,
                            double *anisotropy)
{
    double a = II[0], b = II[1], c = II[2];
    double H = 0.5 * (a + c), d = hypot(0.5 * (a - c), b);
    *magnitude = sqrt(2.0 * (H * H + d * d)); /* κ1² + κ2² = 2(H² + d²) */
    *anisotropy = 2.0 * fmin(d, fabs(H));
    if (d == 0.0) {
        *zmax = 0.0;
        return;
    }
    double complex w = ((a - c) + 2.0 * I * b) / (2.0 * d);
    *zmax = H >= 0.0 ? w : -w;
}

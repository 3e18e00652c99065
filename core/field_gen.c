/*
 * field_gen.c -- direction fields made from the surface: constant, radial
 * (from a point or a vertex), principal curvature directions, and the
 * feature-focusing field of [G] Figure 6. docs/fields.md is the user's view.
 *
 * [G]      I. Guskov, §3 Fig. 6: "The direction field vectors point away from
 *          the feature and are null on the feature itself."
 * [R04]    S. Rusinkiewicz (2004): the curvature tensor (curvature.c).
 * [KCPS13] F. Knöppel et al. (2013) §"curvature alignment": smoothing the
 *          principal directions with data weighted by how anisotropic the
 *          curvature is, so umbilic regions follow their neighbours.
 * [N]      PAPER-NOTES "Direction field": projected onto the face, never
 *          normalised by the core (the generators choose the lengths below).
 *
 * Lengths: constant = the projection of the given vector; radial = the
 * projection of a unit vector (|h| <= 1, 1 where the face contains the radial
 * direction); curvature = 1; feature = min(1, d / ramp) with d the distance
 * from the region and ramp = FEATURE_RAMP_EDGES mean edge lengths, 0 on the
 * region. The caller scales (field_scale) for the β it wants ([N] "The scale
 * of β": the paper's figures use lengths of about 0.02-0.1).
 *
 * kappa     sqrt(κ1² + κ2²) per face                    [R04]
 * aniso     | |κ1| - |κ2| |: the data weight of curvature smoothing
 * tau       the Q-quantile of kappa; region R = {f : kappa_f > tau}
 * d         edge-path distance from R's vertices (mesh_distance.c); the
 *           feature direction is ∇d of its linear interpolant on each face
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/curvature.h"
#include "core/face_graph.h"
#include "core/field.h"
#include "core/line_field.h"
#include "core/mesh_distance.h"

/* Curvature smoothing: soft weight (field.h's scale) of a face of mean
 * anisotropy; about sqrt(1/0.1) = 3 faces of smoothing. */
#define CURVATURE_SOFT_WEIGHT 0.1
/* Below this anisotropy × bounding-box diagonal, the surface is flat or
 * umbilic everywhere: no principal direction to follow. */
#define CURVATURE_FLAT 1e-9
/* Width of the feature field's length ramp, in mean edge lengths. */
#define FEATURE_RAMP_EDGES 2.0

static void face_centroid(const struct ap_mesh *m, int f, double c[3])
{
    for (int k = 0; k < 3; k++)
        c[k] = (m->xyz[3 * m->tri[3 * f] + k] + m->xyz[3 * m->tri[3 * f + 1] + k] +
                m->xyz[3 * m->tri[3 * f + 2] + k]) /
               3.0;
}

/* constant and radial: every face's vector projected onto its plane. */
static void simple_field(const struct ap_mesh *m, const struct ap_face_graph *g,
                         const struct ap_field_spec *spec, const double *point, double *h)
{
    for (int f = 0; f < m->nf; f++) {
        double v[3];
        if (spec->kind == AP_FIELD_CONSTANT) {
            memcpy(v, spec->point, sizeof v);
        } else {
            face_centroid(m, f, v);
            double len = 0.0;
            for (int k = 0; k < 3; k++) {
                v[k] -= point[k];
                len += v[k] * v[k];
            }
            len = sqrt(len);
            for (int k = 0; k < 3; k++)
                v[k] = len > 0.0 ? v[k] / len : 0.0;
        }
        ap_face_vector(g, f, ap_face_tangent(g, f, v), h + 3 * f);
    }
}

struct gen_work {
    double *II, *kappa, *aniso, *mu, *dist;
    double complex *z, *x, *dir;
    unsigned char *mark;
};

static void gen_free(struct gen_work *w)
{
    free(w->II);
    free(w->kappa);
    free(w->aniso);
    free(w->mu);
    free(w->dist);
    free(w->z);
    free(w->x);
    free(w->dir);
    free(w->mark);
}

/* II, kappa, aniso and the max-|κ| 2-powers z of every face. */
static enum ap_status curvature(const struct ap_mesh *m, const struct ap_face_graph *g,
                                struct gen_work *w, struct ap_error *err)
{
    size_t nf = (size_t)m->nf + 1;
    w->II = malloc(sizeof(double) * 3 * nf);
    w->kappa = malloc(sizeof(double) * nf);
    w->aniso = malloc(sizeof(double) * nf);
    w->z = malloc(sizeof(double complex) * nf);
    if (!w->II || !w->kappa || !w->aniso || !w->z)
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory estimating curvature");
    enum ap_status st = ap_curvature_faces(m, g, w->II, err);
    for (int f = 0; st == AP_OK && f < m->nf; f++)
        ap_curvature_principal(w->II + 3 * f, &w->kappa[f], &w->z[f], &w->aniso[f]);
    return st;
}

/* [KCPS13]-style alignment: soft data z (negated for min), weight ∝ aniso. */
static enum ap_status principal_field(const struct ap_mesh *m, const struct ap_topology *t,
                                      const struct ap_face_graph *g, bool max, struct gen_work *w,
                                      double *h, struct ap_error *err)
{
    double sum = 0.0, top = 0.0;
    for (int f = 0; f < m->nf; f++) {
        sum += w->aniso[f];
        top = fmax(top, w->aniso[f]);
    }
    if (!(top * t->scale > CURVATURE_FLAT))
        return ap_error_set(err, AP_EFIELD_ZERO, -1,
                            "the surface is flat or umbilic everywhere (largest | |k1| - |k2| | "
                            "= %g): it has no principal direction to follow",
                            top);
    size_t nf = (size_t)m->nf + 1;
    w->mu = malloc(sizeof(double) * nf);
    w->x = malloc(sizeof(double complex) * nf);
    w->dir = malloc(sizeof(double complex) * nf);
    if (!w->mu || !w->x || !w->dir)
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory smoothing curvature directions");
    double lambda = CURVATURE_SOFT_WEIGHT * g->mean_weight * m->nf / sum;
    for (int f = 0; f < m->nf; f++) {
        w->mu[f] = lambda * w->aniso[f];
        if (!max)
            w->z[f] = -w->z[f];
    }
    struct ap_section_problem p = {.g = g, .transport = true, .mu = w->mu, .d = w->z};
    enum ap_status st = ap_section_minimize(&p, w->x, err);
    if (st == AP_OK)
        st = ap_line_directions(g, w->x, NULL, NULL, w->dir, err);
    for (int f = 0; st == AP_OK && f < m->nf; f++)
        ap_face_vector(g, f, w->dir[f], h + 3 * f);
    return st;
}

static int compare_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The region R of faces above the q-quantile of kappa, its vertices marked
 * in w->mark (nv) and its faces flagged by kappa > *tau. */
static enum ap_status feature_region(const struct ap_mesh *m, double q, struct gen_work *w,
                                     double *tau, struct ap_error *err)
{
    double *sorted = malloc(sizeof(double) * ((size_t)m->nf + 1));
    w->mark = calloc((size_t)m->nv + 1, 1);
    if (!sorted || !w->mark) {
        free(sorted);
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory finding the feature region");
    }
    memcpy(sorted, w->kappa, sizeof(double) * (size_t)m->nf);
    qsort(sorted, (size_t)m->nf, sizeof(double), compare_double);
    *tau = sorted[(size_t)floor(q * (m->nf - 1))];
    double top = sorted[m->nf - 1];
    free(sorted);
    int in = 0;
    for (int f = 0; f < m->nf; f++) {
        if (w->kappa[f] > *tau) {
            in++;
            for (int k = 0; k < 3; k++)
                w->mark[m->tri[3 * f + k]] = 1;
        }
    }
    if (in == 0)
        return ap_error_set(err, AP_EFIELD_ZERO, -1,
                            "no face's curvature is above its %g quantile (%g, largest %g): "
                            "the surface has no feature to focus on",
                            q, *tau, top);
    return AP_OK;
}

static double mean_edge_length(const struct ap_mesh *m)
{
    double sum = 0.0;
    for (int i = 0; i < 3 * m->nf; i++) {
        const double *p = m->xyz + 3 * m->tri[i],
                     *q = m->xyz + 3 * m->tri[i % 3 == 2 ? i - 2 : i + 1];
        sum += sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                    (p[2] - q[2]) * (p[2] - q[2]));
    }
    return sum / (3.0 * m->nf);
}

/* ∇ of the linear interpolant of d on face f: Σ d_i (n × e_i) / 2A, e_i the
 * edge opposite corner i, counter-clockwise. */
static void face_gradient(const struct ap_mesh *m, int f, const double *d, double out[3])
{
    const int *t = m->tri + 3 * f;
    const double *p[3] = {m->xyz + 3 * t[0], m->xyz + 3 * t[1], m->xyz + 3 * t[2]};
    double a[3], b[3], n[3];
    for (int k = 0; k < 3; k++) {
        a[k] = p[1][k] - p[0][k];
        b[k] = p[2][k] - p[0][k];
    }
    n[0] = a[1] * b[2] - a[2] * b[1];
    n[1] = a[2] * b[0] - a[0] * b[2];
    n[2] = a[0] * b[1] - a[1] * b[0];
    double twice_area2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2]; /* |2A n̂|² */
    out[0] = out[1] = out[2] = 0.0;
    for (int i = 0; i < 3; i++) {
        const double *s = p[(i + 1) % 3], *e = p[(i + 2) % 3];
        double edge[3] = {e[0] - s[0], e[1] - s[1], e[2] - s[2]}, c[3];
        c[0] = n[1] * edge[2] - n[2] * edge[1];
        c[1] = n[2] * edge[0] - n[0] * edge[2];
        c[2] = n[0] * edge[1] - n[1] * edge[0];
        for (int k = 0; k < 3; k++)
            out[k] += d[t[i]] * c[k] / twice_area2;
    }
}

/* [G] Fig. 6: unit ∇d times the ramp outside R, null on R. */
static enum ap_status feature_field(const struct ap_mesh *m, const struct ap_topology *t, double q,
                                    struct gen_work *w, double *h, struct ap_error *err)
{
    double tau = 0.0;
    enum ap_status st = feature_region(m, q, w, &tau, err);
    if (st != AP_OK)
        return st;
    if (!(w->dist = malloc(sizeof(double) * ((size_t)m->nv + 1))))
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory computing feature distances");
    if ((st = ap_mesh_distance(m, t, w->mark, w->dist, err)) != AP_OK)
        return st;
    double ramp = FEATURE_RAMP_EDGES * mean_edge_length(m);
    for (int f = 0; f < m->nf; f++) {
        double *v = h + 3 * f, g[3];
        v[0] = v[1] = v[2] = 0.0;
        if (w->kappa[f] > tau)
            continue;
        face_gradient(m, f, w->dist, g);
        double len = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
        const int *c = m->tri + 3 * f;
        double d = (w->dist[c[0]] + w->dist[c[1]] + w->dist[c[2]]) / 3.0;
        double scale = len > 0.0 ? fmin(1.0, d / ramp) / len : 0.0;
        for (int k = 0; k < 3; k++)
            v[k] = scale * g[k];
    }
    return AP_OK;
}

static enum ap_status check_spec(const struct ap_mesh *m, const struct ap_field_spec *s,
                                 struct ap_error *err)
{
    if ((int)s->kind < 0 || s->kind >= AP_FIELD_KIND_COUNT)
        return ap_error_set(err, AP_EINVAL, -1, "unknown field generator %d", (int)s->kind);
    bool uses_point = s->kind == AP_FIELD_CONSTANT || s->kind == AP_FIELD_RADIAL_POINT;
    if (uses_point && !(isfinite(s->point[0]) && isfinite(s->point[1]) && isfinite(s->point[2])))
        return ap_error_set(err, AP_EINVAL, -1, "%s: the point (%g, %g, %g) is not finite",
                            ap_field_kind_name(s->kind), s->point[0], s->point[1], s->point[2]);
    if (s->kind == AP_FIELD_CONSTANT && s->point[0] == 0.0 && s->point[1] == 0.0 &&
        s->point[2] == 0.0)
        return ap_error_set(err, AP_EINVAL, -1, "constant: the vector is zero");
    if (s->kind == AP_FIELD_RADIAL_VERTEX && (s->vertex < 0 || s->vertex >= m->nv))
        return ap_error_set(err, AP_EINVAL, s->vertex,
                            "radial-vertex: vertex %d does not exist (the mesh has %d)", s->vertex,
                            m->nv);
    if (s->kind == AP_FIELD_FEATURE && !(s->quantile > 0.0 && s->quantile < 1.0))
        return ap_error_set(err, AP_EINVAL, -1,
                            "feature: the quantile %g is not strictly between 0 and 1",
                            s->quantile);
    return AP_OK;
}

static enum ap_status generate(const struct ap_mesh *m, const struct ap_topology *t,
                               const struct ap_face_graph *g, const struct ap_field_spec *spec,
                               double *h, double *magnitude, struct ap_error *err)
{
    struct gen_work w = {0};
    enum ap_status st = AP_OK;
    enum ap_field_kind k = spec->kind;
    bool curved =
        k == AP_FIELD_CURVATURE_MIN || k == AP_FIELD_CURVATURE_MAX || k == AP_FIELD_FEATURE;
    if ((curved || magnitude) && (st = curvature(m, g, &w, err)) != AP_OK)
        goto cleanup_work;
    if (k == AP_FIELD_CONSTANT || k == AP_FIELD_RADIAL_POINT)
        simple_field(m, g, spec, spec->point, h);
    else if (k == AP_FIELD_RADIAL_VERTEX)
        simple_field(m, g, spec, m->xyz + 3 * spec->vertex, h);
    else if (k == AP_FIELD_FEATURE)
        st = feature_field(m, t, spec->quantile, &w, h, err);
    else
        st = principal_field(m, t, g, k == AP_FIELD_CURVATURE_MAX, &w, h, err);
    if (st == AP_OK && magnitude)
        memcpy(magnitude, w.kappa, sizeof(double) * (size_t)m->nf);
cleanup_work:
    gen_free(&w);
    return st;
}

enum ap_status ap_field_generate(const struct ap_mesh *m, const struct ap_field_spec *spec,
                                 double *h_out, double *magnitude_out, struct ap_error *err)
{
    struct ap_topology t;
    struct ap_face_graph g;
    enum ap_status st = ap_topology_build(m, &t, err);
    if (st != AP_OK)
        return st;
    if ((st = check_spec(m, spec, err)) != AP_OK)
        goto cleanup_topology;
    if ((st = ap_face_graph_build(m, &t, &g, err)) != AP_OK)
        goto cleanup_topology;
    double *h = malloc(sizeof(double) * 3 * ((size_t)m->nf + 1));
    if (!h)
        st = ap_error_set(err, AP_ENOMEM, -1, "out of memory generating a field");
    else if ((st = generate(m, &t, &g, spec, h, magnitude_out, err)) == AP_OK)
        memcpy(h_out, h, sizeof(double) * 3 * (size_t)m->nf);
    free(h);
    ap_face_graph_free(&g);
cleanup_topology:
    ap_topology_free(&t);
    return st;
}

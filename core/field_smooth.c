/*
 * field_smooth.c -- the smoothest line field through the given faces, with a
 * harmonic length, and the public energy and singularity measures.
 *
 * [KCPS13] F. Knöppel, K. Crane, U. Pinkall, P. Schröder, "Globally optimal
 *          direction fields", SIGGRAPH 2013 (line_field.c has the map).
 * [G]      I. Guskov §3: "user specifies a desired rough direction field,
 *          which is then smoothed"; the sign of h does not matter (§3.1).
 *
 * Direction: z^given = (u/|u|)² on every given non-null face; hard: those are
 * fixed and E(z) is minimised over the rest; soft: E(z) + λ Σ |z - z^given|²
 * over all faces, λ = soft_weight · mean w. The output direction is a square
 * root of z/|z| (the line field), its sign picked to match the input where
 * there was one and the neighbours elsewhere (breadth-first from the given
 * faces, comparing with the transported neighbour).
 * Length: s^given = |tangent part of h| on every given face (0 on null ones);
 * the same problem with the trivial connection (a face-graph Laplacian with
 * the same weights), hard or soft alike. Harmonic functions obey the maximum
 * principle, so s stays within the given lengths (clamped at 0 for rounding).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/exec.h"
#include "core/face_graph.h"
#include "core/field.h"
#include "core/field_index.h"
#include "core/line_field.h"

const char *ap_field_source_name(enum ap_field_source s)
{
    switch (s) {
    case AP_FIELD_SOURCE_GIVEN:
        return "given";
    case AP_FIELD_SOURCE_GENERATED:
        return "generated";
    case AP_FIELD_SOURCE_SMOOTHED:
        return "smoothed";
    }
    return "unknown";
}

void ap_field_report_free(struct ap_field_report *rep)
{
    if (rep)
        ap_field_singularities_free(&rep->singular);
}

/* Validates m and builds its topology and face graph. */
static enum ap_status build_graph(const struct ap_mesh *m, const struct ap_exec *ex,
                                  struct ap_topology *t, struct ap_face_graph *g,
                                  struct ap_error *err)
{
    enum ap_status st = ap_topology_build(m, t, err);
    if (st != AP_OK)
        return st;
    st = ap_face_graph_build_on(m, t, ex, g, err);
    if (st != AP_OK)
        ap_topology_free(t);
    return st;
}

/* z and the tangent length of every face of h with use[f] (NULL: all); a
 * face not used, or null, gets has[f] = 0. */
static enum ap_status read_field(const struct ap_face_graph *g, const double *h,
                                 const unsigned char *use, double complex *z, double *len,
                                 unsigned char *has, struct ap_error *err)
{
    for (int f = 0; f < g->nf; f++) {
        const double *v = h + 3 * f;
        has[f] = 0;
        z[f] = 0.0;
        len[f] = 0.0;
        if (use && !use[f])
            continue;
        if (!isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2]))
            return ap_error_set(err, AP_EDIRECTIONS, f,
                                "face %d: direction (%g, %g, %g) is not finite", f, v[0], v[1],
                                v[2]);
        z[f] = ap_line_power(g, f, v, &len[f]);
        has[f] = len[f] > 0.0;
    }
    return AP_OK;
}

struct smooth_work {
    double complex *z, *x, *d, *s, *dir;
    double *len, *mu, *mu_len;
    unsigned char *has, *fixed;
};

static void work_free(struct smooth_work *w)
{
    free(w->z);
    free(w->x);
    free(w->d);
    free(w->s);
    free(w->dir);
    free(w->len);
    free(w->mu);
    free(w->mu_len);
    free(w->has);
    free(w->fixed);
}

static bool work_alloc(struct smooth_work *w, size_t nf)
{
    w->z = malloc(sizeof(double complex) * nf);
    w->x = malloc(sizeof(double complex) * nf);
    w->d = malloc(sizeof(double complex) * nf);
    w->s = malloc(sizeof(double complex) * nf);
    w->dir = malloc(sizeof(double complex) * nf);
    w->len = malloc(sizeof(double) * nf);
    w->mu = malloc(sizeof(double) * nf);
    w->mu_len = malloc(sizeof(double) * nf);
    w->has = malloc(nf);
    w->fixed = malloc(nf);
    return w->z && w->x && w->d && w->s && w->dir && w->len && w->mu && w->mu_len && w->has &&
           w->fixed;
}

/* The direction and the length problems are independent (the length's data
 * are the given lengths, not the smoothed direction): two tasks. */
struct smooth_tasks {
    struct ap_section_problem p[2];
    double complex *out[2];
    enum ap_status st[2];
    struct ap_error err[2];
};

static void smooth_task(void *arg, int i)
{
    struct smooth_tasks *t = arg;
    t->st[i] = ap_section_minimize(&t->p[i], t->out[i], &t->err[i]);
}

/* True when the given lengths are one constant (*value): its harmonic
 * interpolant is that constant, no solve needed. */
static bool constant_length(const struct ap_face_graph *g, const struct smooth_work *w,
                            double *value)
{
    double lo = INFINITY, hi = 0.0;
    for (int f = 0; f < g->nf; f++)
        if (w->fixed[f]) {
            lo = fmin(lo, w->len[f]);
            hi = fmax(hi, w->len[f]);
        }
    *value = hi;
    return hi - lo <= 1e-14 * hi;
}

/* Solves the direction (into w->x, unit 2-powers) and the length (into
 * w->len), at the same time on ex when it has two workers. */
static enum ap_status solve_both(const struct ap_face_graph *g, const unsigned char *given,
                                 bool hard, double lambda, const struct ap_exec *ex,
                                 struct smooth_work *w, struct ap_error *err)
{
    for (int f = 0; f < g->nf; f++) {
        bool c = given ? given[f] != 0 : true;
        w->fixed[f] = c;
        w->mu[f] = w->has[f] ? lambda : 0.0;
        w->mu_len[f] = c ? lambda : 0.0;
        w->d[f] = w->len[f];
    }
    struct smooth_tasks t = {.p = {{.g = g,
                                    .transport = true,
                                    .fixed = hard ? w->has : NULL,
                                    .mu = hard ? NULL : w->mu,
                                    .d = w->z},
                                   {.g = g,
                                    .transport = false,
                                    .fixed = hard ? w->fixed : NULL,
                                    .mu = hard ? NULL : w->mu_len,
                                    .d = w->d}},
                             .out = {w->x, w->s}};
    double constant_value;
    bool constant = constant_length(g, w, &constant_value);
    ap_exec_for(ex, constant ? 1 : 2, smooth_task, &t);
    for (int i = 0; i < (constant ? 1 : 2); i++)
        if (t.st[i] != AP_OK) {
            *err = t.err[i];
            return t.st[i];
        }
    for (int f = 0; f < g->nf; f++) {
        double a = cabs(w->x[f]);
        if (a > 0.0)
            w->x[f] /= a;
        w->len[f] = constant ? constant_value : fmax(creal(w->s[f]), 0.0);
    }
    return AP_OK;
}

static enum ap_status check_constraints(const struct ap_face_graph *g, const unsigned char *given,
                                        const unsigned char *has, int *constrained,
                                        int *constrained_null, struct ap_error *err)
{
    int n = 0, nonnull = 0;
    for (int f = 0; f < g->nf; f++) {
        n += given ? given[f] != 0 : 1;
        nonnull += has[f];
    }
    if (n == 0)
        return ap_error_set(err, AP_EFIELD_EMPTY, -1,
                            "no face of the %d carries a direction to smooth", g->nf);
    if (nonnull == 0)
        return ap_error_set(err, AP_EFIELD_ZERO, -1,
                            "all %d given directions are zero (or normal to their face): "
                            "nothing to follow",
                            n);
    *constrained = n;
    *constrained_null = n - nonnull;
    return AP_OK;
}

static void write_output(const struct ap_face_graph *g, const double *h_in,
                         const unsigned char *given, bool hard, const struct smooth_work *w,
                         double *h_out)
{
    for (int f = 0; f < g->nf; f++) {
        if (hard && (given ? given[f] != 0 : true))
            memcpy(h_out + 3 * f, h_in + 3 * f, sizeof(double) * 3);
        else
            ap_face_vector(g, f, w->len[f] * w->dir[f], h_out + 3 * f);
    }
}

enum ap_status ap_field_smooth(const struct ap_mesh *m, const double *h_in,
                               const unsigned char *given, double soft_weight,
                               const struct ap_exec *ex, double *h_out, struct ap_field_report *rep,
                               struct ap_error *err)
{
    if (soft_weight == 0.0)
        return ap_error_set(err, AP_EINVAL, -1,
                            "soft_weight 0 ignores the given field: use a positive weight, "
                            "or a negative one for hard constraints");
    bool hard = isnan(soft_weight) || soft_weight < 0.0 || isinf(soft_weight);
    struct ap_topology t;
    struct ap_face_graph g;
    enum ap_status st = build_graph(m, ex, &t, &g, err);
    if (st != AP_OK)
        return st;
    struct smooth_work w = {0};
    struct ap_field_report r = {
        .source = AP_FIELD_SOURCE_SMOOTHED, .hard = hard, .soft_weight = hard ? NAN : soft_weight};
    if (!work_alloc(&w, (size_t)m->nf + 1)) {
        st = ap_error_set(err, AP_ENOMEM, -1, "out of memory smoothing %d faces", m->nf);
        goto cleanup_graph;
    }
    if ((st = read_field(&g, h_in, given, w.z, w.len, w.has, err)) != AP_OK ||
        (st = check_constraints(&g, given, w.has, &r.constrained, &r.constrained_null, err)) !=
            AP_OK)
        goto cleanup_graph;
    r.energy_before = ap_line_energy(&g, w.z, w.has);
    double lambda = hard ? 0.0 : soft_weight * g.mean_weight;
    if ((st = solve_both(&g, given, hard, lambda, ex, &w, err)) != AP_OK)
        goto cleanup_graph;
    r.energy_after = ap_line_energy(&g, w.x, NULL);
    if ((st = ap_line_directions(&g, w.x, h_in, w.has, w.dir, err)) != AP_OK)
        goto cleanup_graph;
    for (int f = 0; f < m->nf; f++) /* the faces h_out gives a direction */
        w.fixed[f] = w.len[f] > 0.0;
    if (rep &&
        (st = ap_field_index_compute_on(m, &t, &g, w.x, w.fixed, ex, &r.singular, err)) != AP_OK)
        goto cleanup_graph;
    write_output(&g, h_in, given, hard, &w, h_out);
    if (rep)
        *rep = r;
cleanup_graph:
    work_free(&w);
    ap_face_graph_free(&g);
    ap_topology_free(&t);
    return st;
}

enum ap_status ap_field_measure(const struct ap_mesh *m, const double *h, double *energy,
                                struct ap_field_singularities *sing, struct ap_error *err)
{
    return ap_field_measure_on(m, h, NULL, energy, sing, err);
}

enum ap_status ap_field_measure_on(const struct ap_mesh *m, const double *h,
                                   const struct ap_exec *ex, double *energy,
                                   struct ap_field_singularities *sing, struct ap_error *err)
{
    struct ap_topology t;
    struct ap_face_graph g;
    enum ap_status st = build_graph(m, ex, &t, &g, err);
    if (st != AP_OK)
        return st;
    if (st != AP_OK)
        return st;
    size_t nf = (size_t)m->nf + 1;
    double complex *z = malloc(sizeof(double complex) * nf);
    double *len = malloc(sizeof(double) * nf);
    unsigned char *has = malloc(nf);
    if (!z || !len || !has)
        st = ap_error_set(err, AP_ENOMEM, -1, "out of memory measuring the field");
    else
        st = read_field(&g, h, NULL, z, len, has, err);
    if (st == AP_OK && energy)
        *energy = ap_line_energy(&g, z, has);
    if (st == AP_OK && sing)
        st = ap_field_index_compute_on(m, &t, &g, z, has, ex, sing, err);
    free(z);
    free(len);
    free(has);
    ap_face_graph_free(&g);
    ap_topology_free(&t);
    return st;
}

enum ap_status ap_field_energy(const struct ap_mesh *m, const double *h, double *energy,
                               struct ap_error *err)
{
    return ap_field_measure(m, h, energy, NULL, err);
}

enum ap_status ap_field_singularities(const struct ap_mesh *m, const double *h,
                                      struct ap_field_singularities *out, struct ap_error *err)
{
    return ap_field_measure(m, h, NULL, out, err);
}

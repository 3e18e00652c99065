/*
 * line_field.c -- power-field representation, smoothness energy and the
 * constrained quadratic minimiser of the face-based line field.
 *
 * [KCPS13] F. Knöppel, K. Crane, U. Pinkall, P. Schröder, "Globally optimal
 *          direction fields", SIGGRAPH 2013: a unit n-direction field as its
 *          n-th power ψ = u^n (here n = 2), the smoothness energy
 *          E(ψ) = Σ_ij w_ij |ψ_i - r_ij ψ_j|² (the quadratic form of the
 *          connection Laplacian), and alignment to given data as one linear
 *          system instead of an eigenproblem. Their discretisation lives on
 *          vertices with cotangent weights; this is the face-based (dual)
 *          variant: unknowns on faces, transport across interior edges
 *          (face_graph.c), two-point flux weights.
 *
 * z, x       ψ: the 2-power per face, complex in the face's frame
 * r_e        r_ij: transport of 2-powers across edge e = (a, b), x_a ≈ r_e x_b
 * w_e        w_ij (face_graph.c)
 * mu_f, d_f  the data term of soft constraints (weight, target)
 * H          the Hermitian matrix of the normal equations ∂/∂x̄_f = 0
 */
#include "core/line_field.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/hermitian_solve.h"

double complex ap_line_power(const struct ap_face_graph *g, int f, const double h[3], double *len)
{
    double complex c = ap_face_tangent(g, f, h);
    /* sqrt, not cabs (hypot): full squares the same numbers already */
    double t = sqrt(creal(c) * creal(c) + cimag(c) * cimag(c)),
           full = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    if (t == 0.0 || t <= AP_LINE_NULL_RELATIVE * full) {
        *len = 0.0;
        return 0.0;
    }
    *len = t;
    c /= t;
    return c * c;
}

double ap_line_energy(const struct ap_face_graph *g, const double complex *z,
                      const unsigned char *has)
{
    double sum = 0.0, wsum = 0.0;
    for (int e = 0; e < g->ne; e++) {
        int a = g->edge_face[2 * e], b = g->edge_face[2 * e + 1];
        if (has && (!has[a] || !has[b]))
            continue;
        double complex r = g->rot[e] * g->rot[e];
        double complex jump = z[a] - r * z[b];
        sum += g->weight[e] * (creal(jump) * creal(jump) + cimag(jump) * cimag(jump));
        wsum += g->weight[e];
    }
    return wsum > 0.0 ? sum / wsum : NAN;
}

/* d_f, or its real part for a real scalar problem. */
static double complex value(const struct ap_section_problem *p, int f)
{
    return p->transport ? p->d[f] : creal(p->d[f]);
}

struct system {
    int *ptr, *col;
    double complex *val, *rhs, *sol;
};

/* H (compressed rows, diagonal first) and its right-hand side over the free
 * faces, numbered by idx. */
static void assemble(const struct ap_section_problem *p, const int *idx, struct system *s)
{
    const struct ap_face_graph *g = p->g;
    int k = 0;
    s->ptr[0] = 0;
    for (int f = 0; f < g->nf; f++) {
        if (idx[f] < 0)
            continue;
        double diag = p->mu ? p->mu[f] : 0.0;
        double complex b = diag * value(p, f);
        int at = k++;
        for (int j = g->adj_start[f]; j < g->adj_start[f + 1]; j++) {
            int e = g->adj_edge[j], o = ap_face_graph_other(g, e, f);
            double complex r = p->transport ? ap_line_transport(g, e, f) : 1.0;
            diag += g->weight[e];
            if (idx[o] < 0) {
                b += g->weight[e] * r * value(p, o);
            } else {
                s->col[k] = idx[o];
                s->val[k++] = -g->weight[e] * r;
            }
        }
        s->col[at] = idx[f];
        s->val[at] = diag;
        s->rhs[idx[f]] = b;
        s->ptr[idx[f] + 1] = k;
    }
}

enum ap_status ap_section_minimize(const struct ap_section_problem *p, double complex *x,
                                   struct ap_error *err)
{
    const struct ap_face_graph *g = p->g;
    enum ap_status st = AP_OK;
    int *idx = malloc(sizeof(int) * ((size_t)g->nf + 1));
    if (!idx)
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory smoothing the field");
    int n = 0;
    for (int f = 0; f < g->nf; f++)
        idx[f] = p->fixed && p->fixed[f] ? -1 : n++;
    size_t cap = (size_t)n + 2 * (size_t)g->ne + 1;
    struct system s = {0};
    s.ptr = malloc(sizeof(int) * ((size_t)n + 1));
    s.col = malloc(sizeof(int) * cap);
    s.val = malloc(sizeof(double complex) * cap);
    s.rhs = malloc(sizeof(double complex) * ((size_t)n + 1));
    s.sol = malloc(sizeof(double complex) * ((size_t)n + 1));
    if (!s.ptr || !s.col || !s.val || !s.rhs || !s.sol) {
        st = ap_error_set(err, AP_ENOMEM, -1, "out of memory smoothing the field");
        goto cleanup_system;
    }
    assemble(p, idx, &s);
    /* CG starts from 0: the soft targets are no better a guess when λ is
     * small (their residual ||L d|| exceeds ||b|| = λ||d||). */
    memset(s.sol, 0, sizeof(double complex) * ((size_t)n + 1));
    struct ap_hermitian H = {n, s.ptr, s.col, s.val};
    int direct_max = p->direct_max > 0 ? p->direct_max : AP_HERMITIAN_DIRECT_MAX;
    st = ap_hermitian_solve(&H, !p->transport, s.rhs, s.sol, direct_max, NULL, err);
    if (st != AP_OK)
        goto cleanup_system;
    for (int f = 0; f < g->nf; f++)
        x[f] = idx[f] < 0 ? value(p, f) : s.sol[idx[f]];
cleanup_system:
    free(s.sol);
    free(s.rhs);
    free(s.val);
    free(s.col);
    free(s.ptr);
    free(idx);
    return st;
}

enum ap_status ap_line_directions(const struct ap_face_graph *g, const double complex *z,
                                  const double *ref, const unsigned char *seed, double complex *dir,
                                  struct ap_error *err)
{
    int *queue = malloc(sizeof(int) * ((size_t)g->nf + 1));
    unsigned char *done = calloc((size_t)g->nf + 1, 1);
    if (!queue || !done) {
        free(queue);
        free(done);
        return ap_error_set(err, AP_ENOMEM, -1, "out of memory orienting the field");
    }
    int head = 0, tail = 0;
    for (int f = 0; f < g->nf; f++) {
        double a = cabs(z[f]);
        dir[f] = a > 0.0 ? csqrt(z[f] / a) : 1.0; /* an exact zero: any direction */
        if (seed ? seed[f] : f == 0) {
            if (ref && creal(conj(dir[f]) * ap_face_tangent(g, f, ref + 3 * f)) < 0.0)
                dir[f] = -dir[f];
            done[f] = 1;
            queue[tail++] = f;
        }
    }
    while (head < tail) {
        int f = queue[head++];
        for (int j = g->adj_start[f]; j < g->adj_start[f + 1]; j++) {
            int e = g->adj_edge[j], o = ap_face_graph_other(g, e, f);
            if (done[o])
                continue;
            double complex carried = ap_face_graph_rot(g, e, o) * dir[f];
            if (creal(conj(carried) * dir[o]) < 0.0)
                dir[o] = -dir[o];
            done[o] = 1;
            queue[tail++] = o;
        }
    }
    free(queue);
    free(done);
    return AP_OK;
}

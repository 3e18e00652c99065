/*
 * bicgstab.c -- right-preconditioned BiCGStab [V92].
 *
 * r̂_0       the shadow residual, the residual at each (re)start
 * ρ, α, ω   the scalars of [V92]; p̂ = M^-1 p, ŝ = M^-1 s
 * The recursive residual drifts from b - A x near round-off, so convergence
 * is declared only on the recomputed residual; a drift or a breakdown
 * (ρ = 0 or ω = 0) restarts from the current x.
 */
#include "core/bicgstab.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define VECTORS 8

static double dot(const double *a, const double *b, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; i++)
        s += a[i] * b[i];
    return s;
}

/* One run from x until the recursive residual reaches target or a
 * breakdown; returns the iterations used. v[] holds the work vectors. */
static int bicgstab_run(const struct ap_csr *A, const double *b, double *x, ap_precondition_fn M,
                        void *ctx, double target, int maxit, double **v)
{
    int n = A->rows;
    double *r = v[0], *r0 = v[1], *p = v[2], *vv = v[3], *s = v[4], *t = v[5], *ph = v[6],
           *sh = v[7];
    double rho = 1.0, alpha = 1.0, omega = 1.0;
    int it = 0;

    double rn = ap_csr_residual(A, x, b, r);
    memcpy(r0, r, (size_t)n * sizeof *r);
    memset(p, 0, (size_t)n * sizeof *p);
    memset(vv, 0, (size_t)n * sizeof *vv);
    while (rn > target && it < maxit) {
        double rho1 = dot(r0, r, n);
        if (rho1 == 0.0 || omega == 0.0)
            break; /* breakdown: the caller restarts */
        double beta = (rho1 / rho) * (alpha / omega);
        rho = rho1;
        for (int i = 0; i < n; i++)
            p[i] = r[i] + beta * (p[i] - omega * vv[i]);
        M(ctx, p, ph);
        ap_csr_multiply(A, ph, vv);
        double r0v = dot(r0, vv, n);
        if (r0v == 0.0)
            break;
        alpha = rho / r0v;
        for (int i = 0; i < n; i++)
            s[i] = r[i] - alpha * vv[i];
        it++;
        double sn = sqrt(dot(s, s, n));
        if (sn <= target) {
            for (int i = 0; i < n; i++)
                x[i] += alpha * ph[i];
            rn = sn;
            break;
        }
        M(ctx, s, sh);
        ap_csr_multiply(A, sh, t);
        double tt = dot(t, t, n);
        omega = tt > 0.0 ? dot(t, s, n) / tt : 0.0;
        for (int i = 0; i < n; i++) {
            x[i] += alpha * ph[i] + omega * sh[i];
            r[i] = s[i] - omega * t[i];
        }
        rn = sqrt(dot(r, r, n));
    }
    return it;
}

enum ap_status ap_bicgstab(const struct ap_csr *A, const double *b, double *x, ap_precondition_fn M,
                           void *ctx, double rtol, int maxit, struct ap_krylov_result *out)
{
    int n = A->rows;
    double *v[VECTORS] = {NULL};
    double *mem = malloc((size_t)VECTORS * ((size_t)n + 1) * sizeof *mem);

    out->iterations = 0;
    out->converged = false;
    out->relres = INFINITY;
    if (!mem)
        return AP_ENOMEM;
    for (int k = 0; k < VECTORS; k++)
        v[k] = mem + (size_t)k * ((size_t)n + 1);
    double bn = sqrt(dot(b, b, n));
    double scale = bn > 0.0 ? bn : 1.0, target = rtol * scale;
    for (int restart = 0; restart < 10 && out->iterations < maxit; restart++) {
        out->iterations += bicgstab_run(A, b, x, M, ctx, target, maxit - out->iterations, v);
        double rn = ap_csr_residual(A, x, b, v[0]);
        out->relres = rn / scale;
        if (rn <= target) {
            out->converged = true;
            break;
        }
    }
    free(mem);
    return AP_OK;
}

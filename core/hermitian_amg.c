/*
 * hermitian_amg.c -- CG with a smoothed-aggregation multigrid V-cycle as the
 * preconditioner, in complex arithmetic for Hermitian systems and in real
 * arithmetic for real ones: one implementation (hermitian_amg_impl.h)
 * instantiated twice below.
 *
 * [VMB96] P. Vaněk, J. Mandel, M. Brezina, "Algebraic multigrid by smoothed
 *         aggregation for second and fourth order elliptic problems",
 *         Computing 56 (1996): strength of connection, aggregation (their
 *         steps 1-3), prolongator smoothing P = (I - ω D⁻¹ A) P_tent,
 *         Galerkin coarse operators A_c = P^H A P.
 * [S03]   Y. Saad, "Iterative methods for sparse linear systems", 2nd ed.,
 *         Alg. 9.1 (preconditioned CG).
 *
 * Complex twist (our choice): the near-kernel of a connection Laplacian is a
 * parallel field, x_i = r_ij x_j with a_ij = -w_ij r_ij, so a tentative
 * prolongator column is not constant but carries the phases
 * q_i = (-a_ij/|a_ij|) q_j, grown from each aggregate's root. With real
 * matrices of negative off-diagonals every q is 1: plain aggregation.
 *
 * theta     strength: |a_ij|² >= theta² a_ii a_jj            [VMB96]
 * omega     4 / (3 ρ), ρ the Gershgorin bound of D⁻¹A          [VMB96]
 * smoother  one forward Gauss-Seidel sweep before the coarse correction and
 *           one backward after: a symmetric V-cycle, so CG stays valid
 * coarsest  dense Cholesky at COARSE_MAX unknowns or fewer; when coarsening
 *           stalls (strongly diagonally dominant rows), four symmetric
 *           Gauss-Seidel sweeps instead
 *
 * Hot loops multiply complex numbers by hand (cmul): C11's `*` on complex
 * operands calls the IEEE-exact __muldc3, several times slower, and the
 * NaN/inf cases it guards do not occur here.
 */
#include "core/hermitian_amg.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define THETA      0.08
#define COARSE_MAX 120
#define MAX_LEVELS 20

/* re + i im. Not CMPLX: glibc defines it for GCC only. A complex number is
 * laid out as double[2] (C11 6.2.5p13). */
static inline double complex make_complex(double re, double im)
{
    double complex z;
    ((double *)&z)[0] = re;
    ((double *)&z)[1] = im;
    return z;
}

static inline double complex cmul(double complex a, double complex b)
{
    return make_complex(creal(a) * creal(b) - cimag(a) * cimag(b),
                        creal(a) * cimag(b) + cimag(a) * creal(b));
}

/* |a| without hypot's overflow care: entries here are O(edge weights). */
static inline double magnitude(double complex a)
{
    return sqrt(creal(a) * creal(a) + cimag(a) * cimag(a));
}

static inline double complex cdiv_real(double complex a, double d)
{
    return make_complex(creal(a) / d, cimag(a) / d);
}

/* The two instances of hermitian_amg_impl.h: complex, then real. */
#define SCALAR      double complex
#define NAME(x)     x##_complex
#define MUL(a, b)   cmul(a, b)
#define CONJ(a)     conj(a)
#define RE(a)       creal(a)
#define ABS(a)      magnitude(a)
#define ABS2(a)     (creal(a) * creal(a) + cimag(a) * cimag(a))
#define DIVR(a, d)  cdiv_real(a, d)
#define DOTRE(a, b) (creal(a) * creal(b) + cimag(a) * cimag(b))
#include "core/hermitian_amg_impl.h"
#undef SCALAR
#undef NAME
#undef MUL
#undef CONJ
#undef RE
#undef ABS
#undef ABS2
#undef DIVR
#undef DOTRE

#define SCALAR      double
#define NAME(x)     x##_real
#define MUL(a, b)   ((a) * (b))
#define CONJ(a)     (a)
#define RE(a)       (a)
#define ABS(a)      fabs(a)
#define ABS2(a)     ((a) * (a))
#define DIVR(a, d)  ((a) / (d))
#define DOTRE(a, b) ((a) * (b))
#include "core/hermitian_amg_impl.h"

enum ap_status ap_hermitian_amg_solve(const struct ap_hermitian *H, bool real,
                                      const double complex *b, double complex *x, int *iterations,
                                      struct ap_error *err)
{
    if (!real)
        return amg_solve_complex(H->n, H->ptr, H->col, H->val, b, x, iterations, err);
    size_t n = (size_t)H->n + 1, nnz = (size_t)H->ptr[H->n] + 1;
    double *val = malloc(sizeof(double) * nnz), *rb = malloc(sizeof(double) * n),
           *rx = malloc(sizeof(double) * n);
    enum ap_status st;
    if (!val || !rb || !rx) {
        st = ap_error_set(err, AP_ENOMEM, -1, "out of memory in the multigrid solver (n = %d)",
                          H->n);
    } else {
        for (size_t k = 0; k + 1 < nnz; k++)
            val[k] = creal(H->val[k]);
        for (int i = 0; i < H->n; i++) {
            rb[i] = creal(b[i]);
            rx[i] = creal(x[i]);
        }
        st = amg_solve_real(H->n, H->ptr, H->col, val, rb, rx, iterations, err);
        for (int i = 0; st == AP_OK && i < H->n; i++)
            x[i] = rx[i];
    }
    free(val);
    free(rb);
    free(rx);
    return st;
}

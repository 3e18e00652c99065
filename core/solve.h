/*
 * solve.h -- the global sparse solve for the interior UVs.
 *
 * For interior vertex i with ring weights α_ij:
 *     u_i - Σ_{j interior} α_ij u_j = Σ_{j boundary} α_ij u_j     (and v)
 * The pattern of A depends only on the topology, so a solver is made once
 * per mesh and run for every set of weights (a β sweep): the ordering and
 * symbolic analysis of a direct solver are kept, the last solution is the
 * next iterative run's initial guess.
 */
#ifndef AP_SOLVE_H
#define AP_SOLVE_H

#include "ap.h"
#include "exec.h"
#include "topology.h"

struct ap_solver;

struct ap_solve_report {
    const char *name; /* static: the solver that ran */
    double residual;  /* max over u, v of ||A x - b||_2 / ||b||_2 */
    int iterations;   /* Krylov iterations, max over u, v; 0 when direct */
};

/* Assembles the pattern of A from t (borrowed: it must outlive the solver)
 * and chooses the method (AP_SOLVER_AUTO: by the number of unknowns). On
 * failure *out is NULL: AP_ENOMEM. */
enum ap_status ap_solver_create(const struct ap_topology *t, enum ap_solver_choice choice,
                                struct ap_solver **out, struct ap_error *err);

/* Solves with the weights alpha (aligned with t->ring_vert). uv holds the
 * boundary UVs; on success the interior UVs are written, on failure uv is
 * untouched. warm: start an iterative method from the previous successful
 * run's solution (ignored by direct methods and on the first run). ex runs
 * u and v side by side; NULL is serial. Failures as ap_solve_interior(). */
enum ap_status ap_solver_run(struct ap_solver *s, const double *alpha, double *uv, bool warm,
                             const struct ap_exec *ex, struct ap_solve_report *rep,
                             struct ap_error *err);

/* The relative residual the iterative path stops at (0: the default, which
 * keeps the UVs within about 1e-9 of a direct solve). The direct solvers
 * are exact whatever it says. */
void ap_solver_set_tolerance(struct ap_solver *s, double rtol);

void ap_solver_free(struct ap_solver *s); /* NULL-safe */

/* One solve with the automatic choice: create, run, free. Failures are
 * AP_ESOLVE (the solver's status number and meaning, a non-finite weight or
 * solution naming the vertex, a residual above 1e-6), AP_ENOMEM. */
enum ap_status ap_solve_interior(const struct ap_topology *t, const double *alpha, double *uv,
                                 double *residual, struct ap_error *err);

/* The name of the solver AP_SOLVER_AUTO picks for n_interior unknowns (the
 * AMG path reports a direct solver's name when it falls back to one). */
const char *ap_solver_name(int n_interior);

#endif

/*
 * solve.h -- the one global sparse solve for the interior UVs.
 *
 * For interior vertex i with ring weights α_ij:
 *     u_i - Σ_{j interior} α_ij u_j = Σ_{j boundary} α_ij u_j     (and v)
 * assembled over interior vertices only, factorized once (KLU for small
 * systems, UMFPACK for large ones) and solved for both coordinates.
 */
#ifndef AP_SOLVE_H
#define AP_SOLVE_H

#include "topology.h"

/* Reads alpha (aligned with t->ring_vert) and the boundary UVs already in
 * uv, writes the interior UVs into uv. *residual gets the worse relative
 * residual ||Ax - b|| / ||b|| of the two coordinates. A singular or failed
 * factorization, or a non-finite solution, is AP_ESOLVE with detail. */
enum ap_status ap_solve_interior(const struct ap_topology *t, const double *alpha, double *uv,
                                 double *residual, struct ap_error *err);

/* The name of the solver ap_solve_interior() uses for a system of
 * n_interior unknowns (KLU for small systems, UMFPACK above), e.g.
 * "UMFPACK 5.7.9 (AMD ordering)". Static string. */
const char *ap_solver_name(int n_interior);

#endif

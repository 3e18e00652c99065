/*
 * options.h -- the pieces of ap_options_check() that the staged API
 * (core/plan.c) checks on their own: a new beta, a new field.
 */
#ifndef AP_OPTIONS_H
#define AP_OPTIONS_H

#include "ap.h"

/* beta finite and >= AP_BETA_MIN: AP_OK, else AP_EINVAL naming it. */
enum ap_status ap_beta_check(double beta, struct ap_error *err);
/* Every vector of h (3 * m->nf doubles, or NULL) finite: AP_OK, else
 * AP_EDIRECTIONS naming the face. */
enum ap_status ap_directions_check(const struct ap_mesh *m, const double *h, struct ap_error *err);

#endif

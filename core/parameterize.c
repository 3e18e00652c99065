/*
 * parameterize.c -- ap_parameterize(): one plan (plan.c), one run at o->beta.
 * The stage map and references are in plan.c.
 */
#include "core/ap.h"

#include <stdlib.h>
#include <string.h>

#include "core/plan.h"

enum ap_status ap_parameterize(const struct ap_mesh *m, const struct ap_options *o,
                               struct ap_result *res, struct ap_error *err)
{
    struct ap_plan *plan = NULL;
    double validate_ms, terms_ms;
    enum ap_status st;

    if (!res)
        return ap_error_set(err, AP_EINVAL, -1, "no result to fill");
    memset(res, 0, sizeof *res);
    st = ap_plan_create(m, o, &plan, err);
    if (st != AP_OK)
        return st;
    st = ap_plan_run(plan, o->beta, res, err);
    ap_plan_setup_ms(plan, &validate_ms, &terms_ms);
    ap_plan_free(plan);
    if (st != AP_OK)
        return st;
    /* The document's stages, as before plans: terms count as weights. */
    res->ms.validate = validate_ms;
    res->ms.weights += terms_ms;
    res->ms.total += validate_ms + terms_ms;
    return AP_OK;
}

void ap_result_free(struct ap_result *res)
{
    if (!res)
        return;
    free(res->uv);
    free(res->beta_max);
    free(res->beta_eff);
    free(res->validity.ear_faces);
    free(res->grid.points);
    free(res->grid.face);
    free(res->grid.bary);
    memset(res, 0, sizeof *res);
}

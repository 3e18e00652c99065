/*
 * field_stage.c -- see field_stage.h. The order: read or generate, smooth,
 * scale. A generated field is defined on every face, so smoothing it with
 * hard constraints would change nothing: without smooth_weight it is
 * smoothed softly at weight 1 (docs/fields.md).
 */
#include "api/field_stage.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "api/field_spec.h"

#define GENERATED_SMOOTH_WEIGHT 1.0

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

void api_field_used_free(struct api_field_used *f)
{
    free(f->h_owned);
    ap_field_report_free(&f->rep);
    memset(f, 0, sizeof *f);
}

static double *new_field(int nf, struct api_error *err)
{
    double *h = malloc(3 * (size_t)(nf > 0 ? nf : 1) * sizeof *h);
    if (!h)
        api_fail(err, API_CODE_OUT_OF_MEMORY, "out of memory for a field of %d faces", nf);
    return h;
}

static bool generate(struct api_request *r, const struct ap_mesh *m, struct api_field_used *f,
                     struct api_error *err)
{
    struct ap_field_spec spec;
    struct ap_error core;
    if (!api_field_spec_parse(r->value[API_P_FIELD].text, &spec, err))
        return false;
    if (!(f->h_owned = new_field(m->nf, err)))
        return false;
    if (ap_field_generate(m, &spec, f->h_owned, NULL, &core) != AP_OK)
        return api_fail_core(err, &core);
    f->generator = r->value[API_P_FIELD].text;
    f->h = f->h_owned;
    return true;
}

static bool smooth(struct api_request *r, const struct ap_mesh *m, struct api_field_used *f,
                   struct api_error *err)
{
    const struct api_value *sw = &r->value[API_P_SMOOTH_WEIGHT], *sm = &r->value[API_P_SMOOTH];
    struct ap_error core;
    double *out = new_field(m->nf, err);
    if (!out)
        return false;
    f->weight = sw->set ? sw->num : !isnan(sm->num) ? sm->num : NAN;
    if (isnan(f->weight) && f->generator)
        f->weight = GENERATED_SMOOTH_WEIGHT;
    f->hard = isnan(f->weight);
    const unsigned char *given = f->generator ? NULL : r->given;
    if (ap_field_smooth(m, f->h, given, f->weight, r->opts.exec, out, &f->rep, &core) != AP_OK) {
        free(out);
        return api_fail_core(err, &core);
    }
    free(f->h_owned);
    f->h = f->h_owned = out;
    f->smoothed = true;
    return true;
}

/* The report of a field used as it is: its energy and singularities, every
 * face a constraint. */
static bool describe(const struct ap_mesh *m, const struct ap_exec *ex, struct api_field_used *f,
                     struct api_error *err)
{
    struct ap_error core;
    f->rep.source = f->generator ? AP_FIELD_SOURCE_GENERATED : AP_FIELD_SOURCE_GIVEN;
    f->rep.hard = true;
    f->rep.soft_weight = NAN;
    for (int i = 0; i < m->nf; i++) {
        const double *v = f->h + 3 * (size_t)i;
        f->rep.constrained++;
        f->rep.constrained_null += v[0] == 0 && v[1] == 0 && v[2] == 0;
    }
    if (ap_field_measure_on(m, f->h, ex, &f->rep.energy_before, &f->rep.singular, &core) != AP_OK)
        return api_fail_core(err, &core);
    f->rep.energy_after = f->rep.energy_before;
    return true;
}

static bool scale(const struct ap_mesh *m, struct api_field_used *f, struct api_error *err)
{
    if (f->scale == 1.0)
        return true;
    if (!f->h_owned) {
        if (!(f->h_owned = new_field(m->nf, err)))
            return false;
        memcpy(f->h_owned, f->h, 3 * (size_t)m->nf * sizeof *f->h);
        f->h = f->h_owned;
    }
    for (size_t k = 0; k < 3 * (size_t)m->nf; k++)
        f->h_owned[k] *= f->scale;
    return true;
}

static bool build(struct api_request *r, struct api_field_used *f, struct api_error *err)
{
    struct ap_mesh m = api_mesh_view(&r->mesh);
    bool want_smooth = r->value[API_P_SMOOTH].flag || r->value[API_P_SMOOTH_WEIGHT].set;
    if (!r->value[API_P_FIELD].set && !r->directions)
        return !want_smooth ||
               api_fail(err, API_CODE_BAD_PARAMETER, "smooth needs a field: directions or field");
    f->present = true;
    f->h = r->directions;
    if (r->value[API_P_FIELD].set && !generate(r, &m, f, err))
        return false;
    if (want_smooth ? !smooth(r, &m, f, err) : !describe(&m, r->opts.exec, f, err))
        return false;
    return scale(&m, f, err);
}

bool api_field_adopt(struct api_field_used *f, const struct ap_mesh *m, const double *h,
                     const char *generator, struct api_error *err)
{
    api_field_used_free(f);
    f->scale = 1.0;
    f->weight = NAN;
    if (!(f->h_owned = new_field(m->nf, err)))
        return false;
    memcpy(f->h_owned, h, 3 * (size_t)m->nf * sizeof *h);
    f->h = f->h_owned;
    f->generator = generator;
    f->present = true;
    if (!describe(m, NULL, f, err)) {
        api_field_used_free(f);
        return false;
    }
    return true;
}

bool api_field_prepare(struct api_request *r, struct api_field_used *f, struct api_error *err)
{
    double t0 = now_ms();
    memset(f, 0, sizeof *f);
    f->weight = NAN;
    f->scale = r->value[API_P_FIELD_SCALE].num;
    if (!build(r, f, err)) {
        api_field_used_free(f);
        return false;
    }
    r->opts.directions = f->h;
    f->ms = now_ms() - t0;
    return true;
}

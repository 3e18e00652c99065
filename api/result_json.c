/*
 * result_json.c -- the result document (README "The result document"),
 * identical for the CLI and the daemon: one function per section, in the
 * document's order.
 *
 * Written by hand, streaming into an api_buf: a cJSON tree of a 1M-vertex
 * result would hold millions of nodes (~64 bytes each plus a printed copy),
 * several times the size and time of writing the numbers straight out.
 *
 * Symbols: beta_max = β_max(v̄), beta_eff = β_eff(v̄) = min(β, κ β_max)
 * [G §3.2]; ids are 0-based; non-finite numbers print as null.
 */
#include "api/result_json.h"

#include <limits.h>
#include <stdint.h>

static void key(struct api_buf *b, const char *k) /* ,"k": */
{
    api_buf_puts(b, k);
}

static void num(struct api_buf *b, const char *k, double x)
{
    key(b, k);
    api_buf_number(b, x);
}

static void integer(struct api_buf *b, const char *k, long v)
{
    key(b, k);
    api_buf_printf(b, "%ld", v);
}

static void put_int(struct api_buf *b, long v)
{
    char tmp[24];
    int n = 0;
    bool neg = v < 0;
    unsigned long u = neg ? 0ul - (unsigned long)v : (unsigned long)v;
    do {
        tmp[sizeof tmp - 1 - n++] = (char)('0' + u % 10);
        u /= 10;
    } while (u);
    if (neg)
        tmp[sizeof tmp - 1 - n++] = '-';
    api_buf_append(b, tmp + sizeof tmp - n, (size_t)n);
}

/* [[a,b],[c,d],...] from n tuples of width w. */
static void tuples(struct api_buf *b, const double *x, size_t n, int w)
{
    api_buf_append(b, "[", 1);
    for (size_t i = 0; i < n; i++) {
        api_buf_append(b, i ? ",[" : "[", i ? 2 : 1);
        for (int k = 0; k < w; k++) {
            if (k)
                api_buf_append(b, ",", 1);
            api_buf_number(b, x[(size_t)w * i + (size_t)k]);
        }
        api_buf_append(b, "]", 1);
    }
    api_buf_append(b, "]", 1);
}

static void numbers(struct api_buf *b, const double *x, size_t n)
{
    api_buf_append(b, "[", 1);
    for (size_t i = 0; i < n; i++) {
        if (i)
            api_buf_append(b, ",", 1);
        api_buf_number(b, x[i]); /* NaN (boundary) and +inf (unbounded) -> null */
    }
    api_buf_append(b, "]", 1);
}

static void ints(struct api_buf *b, const int *x, size_t n)
{
    api_buf_append(b, "[", 1);
    for (size_t i = 0; i < n; i++) {
        if (i)
            api_buf_append(b, ",", 1);
        put_int(b, x[i]);
    }
    api_buf_append(b, "]", 1);
}

static void histogram(struct api_buf *b, const struct ap_stats *s)
{
    api_buf_puts(b, ",\"histogram\":[");
    for (int i = 0; i < s->nbins && i < AP_HIST_BINS_MAX; i++) {
        api_buf_puts(b, i ? ",{\"upper\":" : "{\"upper\":");
        api_buf_number(b, s->bin_upper[i]);
        integer(b, ",\"count\":", s->bin_count[i]);
        api_buf_append(b, "}", 1);
    }
    api_buf_append(b, "]", 1);
}

static void header(struct api_buf *out, const struct ap_result *res, size_t nv)
{
    api_buf_puts(out, "{\"scheme\":");
    api_buf_json_string(out, ap_scheme_name(res->scheme));
    num(out, ",\"beta\":", res->beta);
    num(out, ",\"clamp_factor\":", res->clamp_factor);
    integer(out, ",\"mesh\":{\"vertices\":", res->nv);
    integer(out, ",\"faces\":", res->nf);
    integer(out, ",\"interior\":", res->n_interior);
    integer(out, ",\"boundary\":", res->n_boundary);
    key(out, "},\"corners\":");
    ints(out, res->corners, 4);
    key(out, ",\"uv\":");
    tuples(out, res->uv, res->uv ? nv : 0, 2);
}

/* β_max and β_eff: statistics, then the per-vertex arrays when asked. */
static void betas(struct api_buf *out, const struct ap_result *res, size_t nv, bool per_vertex)
{
    const struct ap_stats *bm = &res->beta_max_stats;
    num(out, ",\"beta_max\":{\"min\":", bm->min);
    num(out, ",\"median\":", bm->median);
    num(out, ",\"mean\":", bm->mean);
    num(out, ",\"max\":", bm->max);
    integer(out, ",\"unbounded\":", bm->unbounded);
    integer(out, ",\"clamped\":", bm->clamped);
    histogram(out, bm);
    if (per_vertex) {
        key(out, ",\"per_vertex\":");
        numbers(out, res->beta_max, res->beta_max ? nv : 0);
    }
    integer(out, ",\"count\":", bm->count);

    const struct ap_stats *be = &res->beta_eff_stats;
    num(out, "},\"beta_eff\":{\"min\":", be->min);
    num(out, ",\"median\":", be->median);
    num(out, ",\"max\":", be->max);
    if (per_vertex) {
        key(out, ",\"per_vertex\":");
        numbers(out, res->beta_eff, res->beta_eff ? nv : 0);
    }
    num(out, ",\"mean\":", be->mean);
    integer(out, ",\"count\":", be->count);
    integer(out, ",\"clamped\":", be->clamped);
}

static void validity_and_distortion(struct api_buf *out, const struct ap_result *res)
{
    const struct ap_validity *va = &res->validity;
    integer(out, "},\"validity\":{\"flipped\":", va->flipped);
    integer(out, ",\"degenerate\":", va->degenerate);
    integer(out, ",\"ears\":", va->ears);
    key(out, ",\"ear_faces\":");
    ints(out, va->ear_faces, va->ear_faces && va->ears > 0 ? (size_t)va->ears : 0);
    num(out, ",\"min_signed_area\":", va->min_signed_area);
    integer(out, ",\"outside\":", va->outside);
    integer(out, ",\"negative_weights\":", res->negative_weights);

    const struct ap_distortion *di = &res->distortion;
    num(out, "},\"distortion\":{\"stretch_l2\":", di->stretch_l2);
    num(out, ",\"stretch_linf\":", di->stretch_linf);
    num(out, ",\"angle_mean\":", di->angle_mean);
    num(out, ",\"angle_max\":", di->angle_max);
    num(out, ",\"area_max\":", di->area_max);
    num(out, ",\"along_field\":", di->along_field); /* NaN without a field -> null */
}

/* The grid's approximation of the surface (api_solve): relative to the
 * bounding-box diagonal of the input mesh; null without a grid. */
static void approximation(struct api_buf *out, const struct ap_approx *a)
{
    if (!a) {
        key(out, ",\"approximation\":null");
        return;
    }
    num(out, ",\"approximation\":{\"rms\":", a->rms);
    num(out, ",\"max\":", a->max);
    num(out, ",\"rms_back\":", a->rms_back);
    num(out, ",\"max_back\":", a->max_back);
    key(out, ",\"relative_to\":\"bbox_diagonal\"}");
}

/* Singular vertices listed in the document at most: a noisy field has one
 * at nearly every vertex; the counts are always complete. */
#define SINGULARITIES_LISTED 1000

static void singularities(struct api_buf *out, const struct ap_field_singularities *sg)
{
    integer(out, ",\"singularities\":{\"count\":", sg->count);
    num(out, ",\"index_sum\":", sg->index_sum_x2 / 2.0);
    if (sg->boundary_sum_x2 == INT_MIN)
        key(out, ",\"boundary_sum\":null");
    else
        num(out, ",\"boundary_sum\":", sg->boundary_sum_x2 / 2.0);
    integer(out, ",\"skipped\":", sg->skipped);
    key(out, ",\"vertices\":[");
    for (int i = 0; i < sg->count && i < SINGULARITIES_LISTED; i++) {
        integer(out, i ? ",{\"vertex\":" : "{\"vertex\":", sg->vertex[i]);
        num(out, ",\"index\":", sg->index_x2[i] / 2.0);
        key(out, "}");
    }
    key(out, "]}");
}

/* The direction field the core used (api/field_stage.h), or null. */
static void field(struct api_buf *out, const struct api_document *d, size_t nf)
{
    const struct api_field_used *f = d->field;
    if (!f || !f->present) {
        key(out, "},\"field\":null");
        return;
    }
    key(out, "},\"field\":{\"source\":");
    api_buf_json_string(out, ap_field_source_name(f->rep.source));
    key(out, ",\"generator\":");
    if (f->generator)
        api_buf_json_string(out, f->generator);
    else
        key(out, "null");
    if (f->smoothed) {
        key(out, f->hard ? ",\"smooth\":{\"hard\":true" : ",\"smooth\":{\"hard\":false");
        num(out, ",\"weight\":", f->weight);
        key(out, "}");
    } else {
        key(out, ",\"smooth\":null");
    }
    num(out, ",\"scale\":", f->scale);
    num(out, ",\"energy_before\":", f->rep.energy_before);
    num(out, ",\"energy_after\":", f->rep.energy_after);
    integer(out, ",\"constrained\":", f->rep.constrained);
    integer(out, ",\"constrained_null\":", f->rep.constrained_null);
    singularities(out, &f->rep.singular);
    if (d->field_vectors) {
        key(out, ",\"vectors\":");
        tuples(out, f->h, nf, 3);
    }
    key(out, "}");
}

static void solver_grid(struct api_buf *out, const struct ap_result *res, size_t ns)
{
    key(out, ",\"solver\":{\"name\":");
    api_buf_json_string(out, res->solver_name ? res->solver_name : "");
    num(out, ",\"residual\":", res->residual);

    const struct ap_grid *g = &res->grid;
    if (g->rows > 0 && g->cols > 0) {
        integer(out, "},\"grid\":{\"rows\":", g->rows);
        integer(out, ",\"cols\":", g->cols);
        key(out, ",\"points\":");
        tuples(out, g->points, g->points ? ns : 0, 3);
        key(out, ",\"faces\":");
        ints(out, g->face, g->face ? ns : 0);
        key(out, ",\"bary\":");
        tuples(out, g->bary, g->bary ? ns : 0, 3);
        key(out, "}");
    } else {
        key(out, "},\"grid\":null");
    }
}

static void timing(struct api_buf *out, const struct api_document *d)
{
    const struct ap_timing *t = &d->res->ms;
    num(out, ",\"timing_ms\":{\"validate\":", t->validate);
    num(out, ",\"weights\":", t->weights);
    num(out, ",\"solve\":", t->solve);
    num(out, ",\"remesh\":", t->remesh);
    double field_ms = d->field && d->field->present ? d->field->ms : 0.0;
    num(out, ",\"field\":", field_ms);
    num(out, ",\"approximation\":", d->approx ? d->approx_ms : 0.0);
    num(out, ",\"total\":", t->total + field_ms + (d->approx ? d->approx_ms : 0.0));
}

void api_result_json(const struct api_document *d, struct api_buf *out)
{
    const struct ap_result *res = d->res;
    size_t nv = res->nv > 0 ? (size_t)res->nv : 0;
    size_t ns = res->grid.rows > 0 ? (size_t)res->grid.rows * (size_t)res->grid.cols : 0;
    api_buf_reserve(out, nv * (d->per_vertex ? 82 : 42) + ns * 120 + 4096);
    header(out, res, nv);
    betas(out, res, nv, d->per_vertex);
    validity_and_distortion(out, res);
    field(out, d, res->nf > 0 ? (size_t)res->nf : 0);
    solver_grid(out, res, ns);
    approximation(out, d->approx);
    timing(out, d);
    api_buf_puts(out, "}}\n");
}

/*
 * test_field_smooth.c -- line-field smoothing [KCPS13] and length
 * interpolation (core/field_smooth.c): the facts of issue 9 §4.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "api/exec_pthreads.h"
#include "core/exec.h"
#include "core/field.h"
#include "tests/support/mesh_gen.h"
#include "tests/support/mesh_load.h"
#include "tests/support/surface_gen.h"
#include "tests/support/testlib.h"

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static double norm3(const double *a)
{
    return sqrt(dot3(a, a));
}

static double *constant_field(int nf, double x, double y, double z)
{
    double *h = malloc(sizeof(double) * 3 * (size_t)nf);
    for (int f = 0; f < nf; f++) {
        h[3 * f] = x;
        h[3 * f + 1] = y;
        h[3 * f + 2] = z;
    }
    return h;
}

/* Replaces a fraction of the faces' vectors by random unit vectors in the
 * xy plane; marks them in noisy (may be NULL). */
static void add_noise(double *h, int nf, double fraction, uint64_t seed, unsigned char *noisy)
{
    struct test_rng r;
    test_rng_seed(&r, seed);
    for (int f = 0; f < nf; f++) {
        bool hit = test_rng_uniform(&r) < fraction;
        double a = test_rng_range(&r, 0.0, 6.283185307179586);
        if (noisy)
            noisy[f] = hit;
        if (hit) {
            h[3 * f] = cos(a);
            h[3 * f + 1] = sin(a);
            h[3 * f + 2] = 0.0;
        }
    }
}

static void test_constant_field_on_flat_patch_is_unchanged(void)
{
    struct test_mesh m;
    CHECK(test_mesh_square(25, 0.15, 3, &m) == 0, "mesh");
    struct ap_mesh v = test_mesh_view(&m);
    double *h = constant_field(m.nf, 0.6, -0.8, 0.0), *out = malloc(sizeof(double) * 3 * m.nf);
    double weights[] = {NAN, 1e-3, 1.0, 1e3};
    for (int w = 0; w < 4; w++) {
        struct ap_error err;
        struct ap_field_report rep;
        CHECK(ap_field_smooth(&v, h, NULL, weights[w], NULL, out, &rep, &err) == AP_OK, "%s",
              err.detail);
        double worst = 0.0, worst_len = 0.0;
        for (int f = 0; f < m.nf; f++) {
            worst = fmax(worst, test_line_angle(out + 3 * f, h + 3 * f));
            worst_len = fmax(worst_len, fabs(norm3(out + 3 * f) - 1.0));
        }
        CHECK(worst < 1e-6 && worst_len < 1e-9, "weight %g: angle %g deg, length %g", weights[w],
              worst, worst_len);
        CHECK(rep.energy_after < 1e-12 && rep.energy_before < 1e-12, "energy %g %g",
              rep.energy_before, rep.energy_after);
        CHECK(rep.singular.count == 0, "%d singularities", rep.singular.count);
        CHECK(rep.constrained == m.nf && rep.hard == isnan(weights[w]), "report");
        ap_field_report_free(&rep);
    }
    free(h);
    free(out);
    test_mesh_free(&m);
}

static void test_soft_smoothing_removes_noise_on_30_percent(void)
{
    struct test_mesh m;
    CHECK(test_mesh_square(60, 0.15, 5, &m) == 0, "mesh");
    struct ap_mesh v = test_mesh_view(&m);
    double c[3] = {0.8, 0.6, 0.0};
    double *h = constant_field(m.nf, c[0], c[1], c[2]), *out = malloc(sizeof(double) * 3 * m.nf);
    add_noise(h, m.nf, 0.30, 11, NULL);
    struct ap_error err;
    struct ap_field_report rep;
    CHECK(ap_field_smooth(&v, h, NULL, 0.01, NULL, out, &rep, &err) == AP_OK, "%s", err.detail);
    int close = 0;
    for (int f = 0; f < m.nf; f++)
        close += test_line_angle(out + 3 * f, c) <= 5.0;
    CHECK(close >= 0.95 * m.nf, "%d of %d faces within 5 degrees", close, m.nf);
    CHECK(rep.energy_after <= rep.energy_before, "energy %g -> %g", rep.energy_before,
          rep.energy_after);
    ap_field_report_free(&rep);
    free(h);
    free(out);
    test_mesh_free(&m);
}

/* A sparse field: every 7th face given a direction from a rough radial field. */
static unsigned char *sparse_flags(int nf, int every)
{
    unsigned char *g = calloc((size_t)nf, 1);
    for (int f = 0; f < nf; f += every)
        g[f] = 1;
    return g;
}

static void test_hard_constraints_are_met_exactly(void)
{
    struct test_mesh m;
    CHECK(test_mesh_bumpy_patch(900, 7, &m) == 0, "mesh");
    struct ap_mesh v = test_mesh_view(&m);
    double *h = test_field_radial(&m, NULL, 0.3), *out = malloc(sizeof(double) * 3 * m.nf);
    add_noise(h, m.nf, 0.2, 2, NULL);
    unsigned char *given = sparse_flags(m.nf, 7);
    struct ap_error err;
    CHECK(ap_field_smooth(&v, h, given, NAN, NULL, out, NULL, &err) == AP_OK, "%s", err.detail);
    int differ = 0;
    for (int f = 0; f < m.nf; f++)
        differ += given[f] && memcmp(out + 3 * f, h + 3 * f, sizeof(double) * 3) != 0;
    CHECK(differ == 0, "%d given faces changed", differ);
    free(given);
    free(h);
    free(out);
    test_mesh_free(&m);
}

static void test_energy_after_is_at_most_before(void)
{
    struct test_mesh_set s;
    int n = test_mesh_set_load(test_meshes_dir(), &s);
    CHECK(n > 0, "no shared meshes in %s", test_meshes_dir());
    for (int i = 0; i < n; i++) {
        struct ap_mesh v = test_mesh_view(&s.meshes[i]);
        int nf = v.nf;
        double *h = test_field_radial(&s.meshes[i], NULL, 1.0),
               *out = malloc(sizeof(double) * 3 * nf);
        add_noise(h, nf, 0.3, 17 + i, NULL);
        double weights[] = {0.01, 1.0, 100.0};
        for (int w = 0; w < 3; w++) {
            struct ap_error err;
            struct ap_field_report rep;
            double before, after;
            CHECK(ap_field_smooth(&v, h, NULL, weights[w], NULL, out, &rep, &err) == AP_OK,
                  "%s: %s", s.names[i], err.detail);
            CHECK(ap_field_energy(&v, h, &before, &err) == AP_OK, "%s", err.detail);
            CHECK(ap_field_energy(&v, out, &after, &err) == AP_OK, "%s", err.detail);
            CHECK(after <= before && rep.energy_after <= rep.energy_before &&
                      fabs(before - rep.energy_before) < 1e-12,
                  "%s weight %g: %g -> %g", s.names[i], weights[w], before, after);
            CHECK(rep.singular.index_sum_x2 == rep.singular.boundary_sum_x2 ||
                      rep.singular.skipped > 0,
                  "%s: Poincaré–Hopf %d vs %d", s.names[i], rep.singular.index_sum_x2,
                  rep.singular.boundary_sum_x2);
            ap_field_report_free(&rep);
        }
        free(h);
        free(out);
    }
    test_mesh_set_free(&s);
}

/* out_a and out_b agree face by face up to sign. */
static double worst_signless_difference(const double *a, const double *b, int nf)
{
    double worst = 0.0;
    for (int f = 0; f < nf; f++) {
        double d = 0.0, s = 0.0;
        for (int k = 0; k < 3; k++) {
            d = fmax(d, fabs(a[3 * f + k] - b[3 * f + k]));
            s = fmax(s, fabs(a[3 * f + k] + b[3 * f + k]));
        }
        worst = fmax(worst, fmin(d, s));
    }
    return worst;
}

static void test_flipping_input_signs_changes_nothing(void)
{
    struct test_mesh m;
    CHECK(test_mesh_bumpy_patch(900, 9, &m) == 0, "mesh");
    struct ap_mesh v = test_mesh_view(&m);
    int nf = m.nf;
    double *h = test_field_radial(&m, NULL, 0.5), *flip = malloc(sizeof(double) * 3 * nf);
    double *a = malloc(sizeof(double) * 3 * nf), *b = malloc(sizeof(double) * 3 * nf);
    add_noise(h, nf, 0.3, 4, NULL);
    struct test_rng r;
    test_rng_seed(&r, 99);
    for (int f = 0; f < nf; f++) {
        double sign = f % 2 || test_rng_uniform(&r) < 0.5 ? -1.0 : 1.0;
        for (int k = 0; k < 3; k++)
            flip[3 * f + k] = sign * h[3 * f + k];
    }
    unsigned char *given = sparse_flags(nf, 5);
    for (int mode = 0; mode < 2; mode++) {
        struct ap_error err;
        const unsigned char *gv = mode ? given : NULL;
        double w = mode ? NAN : 0.1;
        CHECK(ap_field_smooth(&v, h, gv, w, NULL, a, NULL, &err) == AP_OK, "%s", err.detail);
        CHECK(ap_field_smooth(&v, flip, gv, w, NULL, b, NULL, &err) == AP_OK, "%s", err.detail);
        double d = worst_signless_difference(a, b, nf);
        CHECK(d < 1e-9, "%s: flipped inputs differ by %g", mode ? "hard" : "soft", d);
    }
    free(given);
    free(h);
    free(flip);
    free(a);
    free(b);
    test_mesh_free(&m);
}

static void rotate(const double R[3][3], const double *in, double *out)
{
    double t[3];
    for (int i = 0; i < 3; i++)
        t[i] = R[i][0] * in[0] + R[i][1] * in[1] + R[i][2] * in[2];
    memcpy(out, t, sizeof t);
}

static void test_rotating_mesh_and_field_rotates_the_result(void)
{
    struct test_mesh m, mr;
    CHECK(test_mesh_bumpy_patch(900, 13, &m) == 0 && test_mesh_bumpy_patch(900, 13, &mr) == 0,
          "mesh");
    int nf = m.nf;
    double c = cos(0.7), s = sin(0.7), c2 = cos(-1.1), s2 = sin(-1.1);
    /* R = Rz(0.7) Rx(-1.1) */
    const double R[3][3] = {{c, -s * c2, s * s2}, {s, c * c2, -c * s2}, {0.0, s2, c2}};
    for (int i = 0; i < m.nv; i++)
        rotate(R, m.xyz + 3 * i, mr.xyz + 3 * i);
    double *h = test_field_radial(&m, NULL, 0.5), *hr = malloc(sizeof(double) * 3 * nf);
    add_noise(h, nf, 0.3, 8, NULL);
    for (int f = 0; f < nf; f++)
        rotate(R, h + 3 * f, hr + 3 * f);
    double *a = malloc(sizeof(double) * 3 * nf), *b = malloc(sizeof(double) * 3 * nf);
    unsigned char *given = sparse_flags(nf, 4);
    struct ap_mesh v = test_mesh_view(&m), vr = test_mesh_view(&mr);
    for (int mode = 0; mode < 2; mode++) {
        struct ap_error err;
        const unsigned char *gv = mode ? given : NULL;
        double w = mode ? NAN : 0.05;
        CHECK(ap_field_smooth(&v, h, gv, w, NULL, a, NULL, &err) == AP_OK, "%s", err.detail);
        CHECK(ap_field_smooth(&vr, hr, gv, w, NULL, b, NULL, &err) == AP_OK, "%s", err.detail);
        for (int f = 0; f < nf; f++)
            rotate(R, a + 3 * f, a + 3 * f);
        double d = worst_signless_difference(a, b, nf);
        CHECK(d < 1e-8, "%s: rotated result differs by %g", mode ? "hard" : "soft", d);
    }
    free(given);
    free(h);
    free(hr);
    free(a);
    free(b);
    test_mesh_free(&m);
    test_mesh_free(&mr);
}

static void test_length_is_harmonic_between_the_given_lengths(void)
{
    struct test_mesh m;
    CHECK(test_mesh_square(30, 0.1, 21, &m) == 0, "mesh");
    struct ap_mesh v = test_mesh_view(&m);
    int nf = m.nf;
    double *h = constant_field(nf, 1.0, 0.0, 0.0), *out = malloc(sizeof(double) * 3 * nf);
    unsigned char *given = sparse_flags(nf, 9);
    struct test_rng r;
    test_rng_seed(&r, 5);
    double lo = INFINITY, hi = 0.0;
    for (int f = 0; f < nf; f++) {
        if (!given[f])
            continue;
        double len = f % 4 == 0 ? 0.0 : test_rng_range(&r, 0.02, 0.1);
        h[3 * f] = len;
        lo = fmin(lo, len);
        hi = fmax(hi, len);
    }
    struct ap_error err;
    struct ap_field_report rep;
    CHECK(ap_field_smooth(&v, h, given, NAN, NULL, out, &rep, &err) == AP_OK, "%s", err.detail);
    int outside = 0, wrong_null = 0;
    for (int f = 0; f < nf; f++) {
        double len = norm3(out + 3 * f);
        outside += len < lo - 1e-12 || len > hi + 1e-12;
        wrong_null += given[f] && (h[3 * f] == 0.0) != (len == 0.0);
    }
    CHECK(outside == 0, "%d faces outside the given lengths [%g, %g]", outside, lo, hi);
    CHECK(wrong_null == 0, "%d null constraints not kept null", wrong_null);
    CHECK(rep.constrained_null > 0 && rep.constrained_null < rep.constrained, "null count %d",
          rep.constrained_null);
    /* the direction is constant, so it stays constant wherever h is not null */
    double worst = 0.0;
    for (int f = 0; f < nf; f++)
        if (norm3(out + 3 * f) > 0.0)
            worst = fmax(worst, test_line_angle(out + 3 * f, (double[3]){1.0, 0.0, 0.0}));
    CHECK(worst < 1e-6, "direction moved by %g degrees", worst);
    ap_field_report_free(&rep);
    free(given);
    free(h);
    free(out);
    test_mesh_free(&m);
}

static void test_bad_input_has_its_own_status(void)
{
    struct test_mesh m;
    CHECK(test_mesh_square(8, 0.1, 1, &m) == 0, "mesh");
    struct ap_mesh v = test_mesh_view(&m);
    int nf = m.nf;
    double *h = constant_field(nf, 1.0, 0.0, 0.0), *out = constant_field(nf, 7.0, 7.0, 7.0);
    unsigned char *none = calloc((size_t)nf, 1);
    struct ap_error err;
    h[3 * 5 + 1] = NAN;
    CHECK(ap_field_smooth(&v, h, NULL, NAN, NULL, out, NULL, &err) == AP_EDIRECTIONS &&
              err.element == 5,
          "NaN: %s (element %ld)", ap_status_code(err.status), err.element);
    h[3 * 5 + 1] = INFINITY;
    CHECK(ap_field_smooth(&v, h, NULL, 1.0, NULL, out, NULL, &err) == AP_EDIRECTIONS, "inf");
    none[5] = 0; /* an unconstrained face is never read */
    none[6] = 1;
    CHECK(ap_field_smooth(&v, h, none, NAN, NULL, out, NULL, &err) == AP_OK, "%s", err.detail);
    for (int i = 0; i < 3 * nf; i++)
        out[i] = 7.0;
    memset(none, 0, (size_t)nf);
    CHECK(ap_field_smooth(&v, h, none, NAN, NULL, out, NULL, &err) == AP_EFIELD_EMPTY, "empty: %s",
          ap_status_code(err.status));
    double *zero = constant_field(nf, 0.0, 0.0, 0.0);
    zero[3 * 2 + 2] = 1.0; /* normal to a flat patch: null too */
    CHECK(ap_field_smooth(&v, zero, NULL, 0.5, NULL, out, NULL, &err) == AP_EFIELD_ZERO, "zero: %s",
          ap_status_code(err.status));
    CHECK(ap_field_smooth(&v, zero, NULL, 0.0, NULL, out, NULL, &err) == AP_EINVAL, "weight 0");
    int written = 0;
    for (int i = 0; i < 3 * nf; i++)
        written += out[i] != 7.0;
    CHECK(written == 0, "%d output values written on failure", written);
    struct ap_mesh closed = {4, 4, (double[]){0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1},
                             (int[]){0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3}};
    CHECK(ap_field_smooth(&closed, h, NULL, NAN, NULL, out, NULL, &err) == AP_ECLOSED, "closed: %s",
          ap_status_code(err.status));
    free(zero);
    free(none);
    free(h);
    free(out);
    test_mesh_free(&m);
}

/* An executor that runs the tasks last to first, in the calling thread. */
static void reversed_for(void *ctx, int ntasks, void (*task)(void *arg, int i), void *arg)
{
    (void)ctx;
    for (int i = ntasks - 1; i >= 0; i--)
        task(arg, i);
}

/* Enough vertices for several chunks, and noise for many singularities. */
static void test_measure_does_not_depend_on_the_executor(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_bumpy_patch(40000, 5, &tm) == 0, "out of memory");
    double *h = test_field_radial(&tm, NULL, 1.0);
    add_noise(h, tm.nf, 0.3, 11, NULL);
    struct ap_mesh m = test_mesh_view(&tm);
    struct ap_exec reversed = {NULL, 3, reversed_for};
    struct api_exec_pthreads threads;
    api_exec_pthreads_init(&threads, 2);
    const struct ap_exec *execs[] = {&reversed, &threads.exec};
    struct ap_field_singularities ref, s;
    struct ap_error err;
    double e_ref, e;
    CHECK(ap_field_measure(&m, h, &e_ref, &ref, &err) == AP_OK, "%s", err.detail);
    CHECK(ref.count > 100, "only %d singularities: the noise did not make any", ref.count);
    for (int k = 0; k < 2; k++) {
        CHECK(ap_field_measure_on(&m, h, execs[k], &e, &s, &err) == AP_OK, "%s", err.detail);
        CHECK(memcmp(&e, &e_ref, sizeof e) == 0, "executor %d: energy %.17g vs %.17g", k, e, e_ref);
        CHECK(s.count == ref.count && s.index_sum_x2 == ref.index_sum_x2 &&
                  s.boundary_sum_x2 == ref.boundary_sum_x2 && s.skipped == ref.skipped,
              "executor %d: counts differ", k);
        CHECK(s.count == ref.count &&
                  memcmp(s.vertex, ref.vertex, sizeof(int) * (size_t)s.count) == 0 &&
                  memcmp(s.index_x2, ref.index_x2, sizeof(int) * (size_t)s.count) == 0,
              "executor %d: singular vertices differ", k);
        ap_field_singularities_free(&s);
    }
    CHECK(ref.index_sum_x2 == ref.boundary_sum_x2, "Poincare-Hopf: %d vs %d", ref.index_sum_x2,
          ref.boundary_sum_x2);
    ap_field_singularities_free(&ref);
    free(h);
    test_mesh_free(&tm);
}

/* The direction and length solves run as two tasks: on two threads the
 * result is the serial one, bit for bit. */
static void test_two_threads_give_the_serial_result(void)
{
    struct test_mesh m;
    CHECK(test_mesh_bumpy_patch(900, 9, &m) == 0, "mesh");
    struct ap_mesh v = test_mesh_view(&m);
    int nf = m.nf;
    double *h = test_field_radial(&m, NULL, 0.5);
    double *a = malloc(sizeof(double) * 3 * nf), *b = malloc(sizeof(double) * 3 * nf);
    add_noise(h, nf, 0.3, 4, NULL);
    for (int f = 0; f < nf; f += 7) /* lengths that vary: the length solve runs */
        for (int k = 0; k < 3; k++)
            h[3 * f + k] *= 2.0;
    unsigned char *given = sparse_flags(nf, 5);
    struct api_exec_pthreads ex;
    api_exec_pthreads_init(&ex, 2);
    for (int mode = 0; mode < 2; mode++) {
        struct ap_error err;
        const unsigned char *gv = mode ? given : NULL;
        double w = mode ? NAN : 0.1;
        CHECK(ap_field_smooth(&v, h, gv, w, NULL, a, NULL, &err) == AP_OK, "%s", err.detail);
        CHECK(ap_field_smooth(&v, h, gv, w, &ex.exec, b, NULL, &err) == AP_OK, "%s", err.detail);
        CHECK(memcmp(a, b, sizeof(double) * 3 * nf) == 0, "%s: threads change the result",
              mode ? "hard" : "soft");
    }
    free(given);
    free(h);
    free(a);
    free(b);
    test_mesh_free(&m);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"a constant field on a flat patch is unchanged",
         test_constant_field_on_flat_patch_is_unchanged},
        {"soft smoothing brings 95% of faces within 5 deg after 30% noise",
         test_soft_smoothing_removes_noise_on_30_percent},
        {"hard constraints are met exactly", test_hard_constraints_are_met_exactly},
        {"the energy after smoothing is at most the energy before",
         test_energy_after_is_at_most_before},
        {"flipping input signs changes nothing (a line field)",
         test_flipping_input_signs_changes_nothing},
        {"rotating mesh and field rotates the result",
         test_rotating_mesh_and_field_rotates_the_result},
        {"the length is harmonic: within the given lengths, null kept null",
         test_length_is_harmonic_between_the_given_lengths},
        {"bad input has its own status, outputs untouched", test_bad_input_has_its_own_status},
        {"two threads give the serial result", test_two_threads_give_the_serial_result},
        {"the field's measures do not depend on the executor, bit for bit",
         test_measure_does_not_depend_on_the_executor},
    };
    return test_main(argc, argv, cases, sizeof cases / sizeof cases[0]);
}

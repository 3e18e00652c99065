/*
 * test_alloc_fail.c -- the allocation-failure loop (STYLE "Tests"): fail the
 * 1st, 2nd, ... allocation of a call until a run needs no more allocations
 * than the countdown; every run that saw a failure reports out of memory
 * (AP_ENOMEM from the core; 503 out_of_memory from the readers and the
 * request pipeline) or recovers with the same answer, and none leaks. The
 * calls: ap_parameterize(), each mesh reader, the directions reader, and
 * the daemon's whole job (api_job_run: parse, solve, render) for a JSON and
 * a multipart body.
 *
 * How: this program defines malloc, calloc, realloc and free itself, so the
 * dynamic linker binds every call in the process to them (the core, libc,
 * KLU and UMFPACK through SuiteSparse_config, OpenBLAS); they forward to glibc's
 * exported __libc_malloc family. While armed they count the main thread's
 * allocations, fail the chosen one (or, in "persistent" mode, every one from
 * it on) and keep the set of blocks still live, so a leak is a block
 * allocated during the call and not freed when it returns. No LD_PRELOAD,
 * no Makefile change; glibc only.
 */
#include <math.h>
#include <pthread.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/mesh_io.h"
#include "api/pipeline.h"
#include "core/ap.h"
#include "core/approx.h"
#include "core/field.h"
#include "core/field_error.h"
#include "core/line_field.h"
#include "tests/support/mesh_gen.h"
#include "tests/support/testlib.h"

#if defined(__SANITIZE_ADDRESS__)
#define AP_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define AP_TEST_ASAN 1
#endif
#endif

#ifndef AP_TEST_ASAN

void *__libc_malloc(size_t n);
void *__libc_calloc(size_t n, size_t size);
void *__libc_realloc(void *p, size_t n);
void __libc_free(void *p);

/* ------------------------------------------------------- the interposer */

#define LIVE_CAP (1u << 18)  /* open addressing, power of two */
static void *live[LIVE_CAP]; /* NULL empty, TOMB deleted */
static char tomb_;
#define TOMB ((void *)&tomb_)
static long live_count;

static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
static pthread_t main_thread;
static bool armed, persistent, injected;
static long countdown; /* the allocation number to fail, 1-based */
static long seen;      /* allocations counted while armed */

static size_t slot_of(const void *p)
{
    uintptr_t x = (uintptr_t)p;
    x ^= x >> 17;
    x *= 0xed5ad4bbU;
    x ^= x >> 11;
    return (size_t)x & (LIVE_CAP - 1);
}

static void live_add(void *p)
{
    size_t i = slot_of(p);
    while (live[i] != NULL && live[i] != TOMB)
        i = (i + 1) & (LIVE_CAP - 1);
    live[i] = p;
    live_count++;
}

static bool live_remove(void *p)
{
    size_t i = slot_of(p);
    for (size_t probes = 0; live[i] != NULL && probes < LIVE_CAP; probes++) {
        if (live[i] == p) {
            live[i] = TOMB;
            live_count--;
            return true;
        }
        i = (i + 1) & (LIVE_CAP - 1);
    }
    return false;
}

static void live_clear(void)
{
    memset(live, 0, sizeof live);
    live_count = 0;
}

/* Called with lock held: should this allocation fail? */
static bool should_fail(void)
{
    if (!armed || !pthread_equal(pthread_self(), main_thread))
        return false;
    seen++;
    if (seen == countdown || (persistent && seen > countdown)) {
        injected = true;
        return true;
    }
    return false;
}

static bool tracking(void)
{
    return armed && pthread_equal(pthread_self(), main_thread);
}

void *malloc(size_t n)
{
    pthread_mutex_lock(&lock);
    void *p = should_fail() ? NULL : __libc_malloc(n);
    if (p && tracking())
        live_add(p);
    pthread_mutex_unlock(&lock);
    return p;
}

void *calloc(size_t n, size_t size)
{
    pthread_mutex_lock(&lock);
    void *p = should_fail() ? NULL : __libc_calloc(n, size);
    if (p && tracking())
        live_add(p);
    pthread_mutex_unlock(&lock);
    return p;
}

void *realloc(void *p, size_t n)
{
    if (p && n == 0) {
        free(p);
        return NULL;
    }
    pthread_mutex_lock(&lock);
    void *q = NULL;
    if (!should_fail()) {
        q = __libc_realloc(p, n);
        if (q) {
            bool was = p ? live_remove(p) : tracking();
            if (was)
                live_add(q);
        }
    }
    pthread_mutex_unlock(&lock);
    return q;
}

void free(void *p)
{
    if (!p)
        return;
    pthread_mutex_lock(&lock);
    live_remove(p);
    __libc_free(p);
    pthread_mutex_unlock(&lock);
}

static void arm(long k, bool persist)
{
    pthread_mutex_lock(&lock);
    live_clear();
    countdown = k;
    persistent = persist;
    injected = false;
    seen = 0;
    armed = true;
    pthread_mutex_unlock(&lock);
}

static void disarm(void)
{
    pthread_mutex_lock(&lock);
    armed = false;
    pthread_mutex_unlock(&lock);
}

static long live_now(void)
{
    pthread_mutex_lock(&lock);
    long n = live_count;
    pthread_mutex_unlock(&lock);
    return n;
}

/* -------------------------------------------------------------- the loop */

struct setup {
    const char *name;
    enum ap_scheme scheme;
    double beta;
    int grid;
    bool corners;
};

static void failure_loop(const struct setup *su, bool persist)
{
    struct test_mesh tm;
    CHECK(test_mesh_square(7, 0.15, 77, &tm) == 0, "out of memory");
    double *h = test_field_radial(&tm, NULL, 1.0);
    struct ap_mesh m = test_mesh_view(&tm);
    struct ap_options o;
    ap_options_init(&o);
    o.scheme = su->scheme;
    o.beta = su->beta;
    o.directions = h;
    o.grid_rows = o.grid_cols = su->grid;
    if (su->corners) {
        o.has_corners = true;
        test_square_corners(7, o.corners);
    }
    struct ap_result ref, res;
    struct ap_error err;
    /* Warm-up outside the window: one-time allocations of the libraries
     * (OpenBLAS buffers, locale) happen here. */
    enum ap_status st = ap_parameterize(&m, &o, &ref, &err);
    CHECK(st == AP_OK, "%s: reference run: %s", su->name, ap_status_code(st));
    if (st != AP_OK) {
        free(h);
        test_mesh_free(&tm);
        return;
    }
    int enomem = 0, recovered = 0;
    long k;
    for (k = 1; k < 100000; k++) {
        memset(&res, 0, sizeof res);
        memset(&err, 0, sizeof err);
        arm(k, persist);
        st = ap_parameterize(&m, &o, &res, &err);
        long leaked = live_now();
        bool hit = injected;
        long total = seen;
        disarm();
        if (!hit) {
            CHECK(st == AP_OK, "%s: clean run (%ld allocations): %s", su->name, total,
                  ap_status_code(st));
            ap_result_free(&res);
            CHECK(live_now() == 0, "%s: clean run leaks %ld blocks", su->name, live_now());
            printf("# %s (%s): %ld allocations; %d runs returned AP_ENOMEM, %d recovered\n",
                   su->name, persist ? "persistent" : "one-shot", total, enomem, recovered);
            break;
        }
        if (st == AP_ENOMEM) {
            enomem++;
            CHECK(leaked == 0, "%s: failing allocation %ld: AP_ENOMEM but %ld blocks leaked",
                  su->name, k, leaked);
            CHECK(err.status == AP_ENOMEM, "%s: allocation %ld: err.status %d", su->name, k,
                  (int)err.status);
            CHECK(res.uv == NULL && res.beta_max == NULL && res.grid.points == NULL,
                  "%s: allocation %ld: failed call left arrays in res", su->name, k);
        } else if (st == AP_OK) {
            /* A library that recovers from a failed allocation is fine if
             * the answer is the same and nothing leaks. */
            recovered++;
            double worst = 0;
            for (int i = 0; i < 2 * tm.nv; i++)
                worst = fmax(worst, fabs(res.uv[i] - ref.uv[i]));
            CHECK(worst <= 1e-12, "%s: allocation %ld failed, run recovered, UVs differ by %.3g",
                  su->name, k, worst);
            ap_result_free(&res);
            CHECK(live_now() == 0 && leaked >= 0, "%s: allocation %ld: recovered run leaks",
                  su->name, k);
        } else {
            CHECK(false, "%s: failing allocation %ld returned %s (%s), want AP_ENOMEM", su->name, k,
                  ap_status_code(st), err.detail);
            CHECK(leaked == 0, "%s: allocation %ld: %ld blocks leaked", su->name, k, leaked);
        }
    }
    CHECK(enomem > 0, "%s: no run returned AP_ENOMEM (interposition not working?)", su->name);
    ap_result_free(&ref);
    free(h);
    test_mesh_free(&tm);
}

static const struct setup SETUPS[] = {
    {"clamped, β=10, 9x9 grid, explicit corners", AP_SCHEME_CLAMPED, 10, 9, true},
    {"conservative, β=100, no grid", AP_SCHEME_CONSERVATIVE, 100, 0, false},
    {"floater1997, 5x5 grid", AP_SCHEME_FLOATER1997, 0, 5, false},
};

static void test_one_shot(void)
{
    for (size_t i = 0; i < sizeof SETUPS / sizeof *SETUPS; i++)
        failure_loop(&SETUPS[i], false);
}

static void test_persistent(void)
{
    for (size_t i = 0; i < sizeof SETUPS / sizeof *SETUPS; i++)
        failure_loop(&SETUPS[i], true);
}

/* ------------------------------------------------- the field functions */

enum field_call { FIELD_SMOOTH_SOFT, FIELD_SMOOTH_HARD, FIELD_FEATURE, FIELD_CURVATURE, FIELD_AMG };

static const char *const FIELD_CALL_NAMES[] = {
    "ap_field_smooth soft", "ap_field_smooth hard", "ap_field_generate feature",
    "ap_field_generate curvature-max", "ap_hermitian_solve multigrid"};

/* One call of the field functions on a bumpy patch, output into out (3 nf). */
static enum ap_status field_call(enum field_call c, const struct test_mesh *tm, const double *h,
                                 const unsigned char *given, double *out, struct ap_error *err)
{
    struct ap_mesh m = test_mesh_view(tm);
    struct ap_field_report rep;
    struct ap_field_spec spec;
    enum ap_status st;
    switch (c) {
    case FIELD_SMOOTH_SOFT:
    case FIELD_SMOOTH_HARD:
        st = ap_field_smooth(&m, h, c == FIELD_SMOOTH_HARD ? given : NULL,
                             c == FIELD_SMOOTH_HARD ? NAN : 0.1, NULL, out, &rep, err);
        if (st == AP_OK)
            ap_field_report_free(&rep);
        return st;
    case FIELD_FEATURE:
    case FIELD_CURVATURE:
        ap_field_spec_init(&spec, c == FIELD_FEATURE ? AP_FIELD_FEATURE : AP_FIELD_CURVATURE_MAX);
        return ap_field_generate(&m, &spec, out, NULL, err);
    case FIELD_AMG: {
        /* the multigrid path (direct_max 1) on the face Laplacian of tm */
        struct ap_topology t;
        struct ap_face_graph g;
        if ((st = ap_topology_build(&m, &t, err)) != AP_OK)
            return st;
        if ((st = ap_face_graph_build(&m, &t, &g, err)) == AP_OK) {
            double complex *x = malloc(sizeof(double complex) * (size_t)tm->nf);
            double complex *s = malloc(sizeof(double complex) * (size_t)tm->nf);
            double complex *d = malloc(sizeof(double complex) * (size_t)tm->nf);
            if (!x || !s || !d) {
                st = ap_error_set(err, AP_ENOMEM, -1, "test");
            } else {
                for (int f = 0; f < tm->nf; f++)
                    d[f] = h[3 * f] + I * h[3 * f + 1];
                struct ap_section_problem q = {
                    .g = &g, .transport = true, .fixed = given, .d = d, .direct_max = 1};
                struct ap_section_problem qr = q; /* and the real multigrid, as for lengths */
                qr.transport = false;
                if ((st = ap_section_minimize(&q, x, err)) == AP_OK &&
                    (st = ap_section_minimize(&qr, s, err)) == AP_OK)
                    for (int f = 0; f < tm->nf; f++) {
                        out[3 * f] = creal(x[f]);
                        out[3 * f + 1] = cimag(x[f]);
                        out[3 * f + 2] = creal(s[f]);
                    }
            }
            free(s);
            free(x);
            free(d);
            ap_face_graph_free(&g);
        }
        ap_topology_free(&t);
        return st;
    }
    }
    return AP_EINVAL;
}

static void field_failure_loop(enum field_call c, bool persist)
{
    struct test_mesh tm;
    CHECK(test_mesh_bumpy_patch(300, 5, &tm) == 0, "out of memory");
    int nf = tm.nf;
    double *h = test_field_radial(&tm, NULL, 1.0), *ref = malloc(sizeof(double) * 3 * nf),
           *out = malloc(sizeof(double) * 3 * nf);
    unsigned char *given = calloc((size_t)nf, 1);
    for (int f = 0; f < nf; f += 6)
        given[f] = 1;
    const char *name = FIELD_CALL_NAMES[c];
    struct ap_error err;
    enum ap_status st = field_call(c, &tm, h, given, ref, &err); /* warm-up, reference */
    CHECK(st == AP_OK, "%s: reference run: %s", name, err.detail);
    int enomem = 0, recovered = 0;
    for (long k = 1; st == AP_OK && k < 100000; k++) {
        for (int i = 0; i < 3 * nf; i++)
            out[i] = -7.0;
        arm(k, persist);
        enum ap_status r = field_call(c, &tm, h, given, out, &err);
        long leaked = live_now();
        bool hit = injected;
        long total = seen;
        disarm();
        double worst = 0.0;
        for (int i = 0; i < 3 * nf; i++)
            worst = fmax(worst, fabs(out[i] - (r == AP_OK ? ref[i] : -7.0)));
        if (!hit) {
            CHECK(r == AP_OK && worst <= 1e-12, "%s: clean run: %s", name, ap_status_code(r));
            printf("# %s (%s): %ld allocations; %d runs returned AP_ENOMEM, %d recovered\n", name,
                   persist ? "persistent" : "one-shot", total, enomem, recovered);
            break;
        }
        enomem += r == AP_ENOMEM;
        recovered += r == AP_OK;
        CHECK(r == AP_ENOMEM || r == AP_OK, "%s: failing allocation %ld returned %s (%s)", name, k,
              ap_status_code(r), err.detail);
        CHECK(leaked == 0, "%s: failing allocation %ld: %ld blocks leaked", name, k, leaked);
        CHECK(worst <= 1e-12, "%s: allocation %ld: output %s (off by %g)", name, k,
              r == AP_OK ? "differs after recovering" : "written on failure", worst);
    }
    CHECK(enomem > 0, "%s: no run returned AP_ENOMEM", name);
    free(h);
    free(ref);
    free(out);
    free(given);
    test_mesh_free(&tm);
}

static void test_field_functions(void)
{
    for (int c = FIELD_SMOOTH_SOFT; c <= FIELD_AMG; c++) {
        field_failure_loop((enum field_call)c, false);
        field_failure_loop((enum field_call)c, true);
    }
}

/* ------------------------------------------------- the api/ operations */

/* One call under test: run() does it (true on success, err set on
 * failure), release() frees what a successful run produced. */
struct op {
    const char *name;
    bool (*run)(void *ctx, struct api_error *err);
    void (*release)(void *ctx);
    void *ctx;
};

static void api_loop(const struct op *op, bool persist)
{
    struct api_error err;
    int oom = 0;
    bool ok = op->run(op->ctx, &err); /* warm-up outside the window */
    CHECK(ok, "%s: reference run: %s", op->name, err.detail);
    if (ok)
        op->release(op->ctx);
    for (long k = 1; ok && k < 200000; k++) {
        memset(&err, 0, sizeof err);
        arm(k, persist);
        bool done = op->run(op->ctx, &err);
        bool hit = injected;
        long total = seen;
        disarm();
        if (done)
            op->release(op->ctx);
        long leaked = live_now();
        if (!hit) {
            CHECK(done, "%s: clean run (%ld allocations) failed: %s", op->name, total, err.detail);
            CHECK(leaked == 0, "%s: clean run leaks %ld blocks", op->name, leaked);
            printf("# %s (%s): %ld allocations; %d runs reported out of memory\n", op->name,
                   persist ? "persistent" : "one-shot", total, oom);
            break;
        }
        CHECK(leaked == 0, "%s: failing allocation %ld: %ld blocks leaked", op->name, k, leaked);
        if (!done) {
            oom++;
            CHECK(api_error_http_status(&err) == 503 &&
                      !strcmp(api_error_code(&err), "out_of_memory"),
                  "%s: failing allocation %ld gave %d %s (%s), want 503 out_of_memory", op->name, k,
                  api_error_http_status(&err), api_error_code(&err), err.detail);
        }
    }
    CHECK(oom > 0, "%s: no run reported out of memory", op->name);
}

struct reader_ctx {
    const char *text;
    bool (*read)(const char *, size_t, struct api_mesh *, struct api_error *);
    struct api_mesh m;
};

static bool run_reader(void *ctx, struct api_error *err)
{
    struct reader_ctx *c = ctx;
    return c->read(c->text, strlen(c->text), &c->m, err);
}

static void release_reader(void *ctx)
{
    api_mesh_free(&((struct reader_ctx *)ctx)->m);
}

static bool run_directions(void *ctx, struct api_error *err)
{
    double **out = ctx;
    static const char text[] = "1 0 0\n0 1 0\n# c\n0 0 1\n";
    return api_directions_read(text, strlen(text), 3, out, err);
}

static void release_directions(void *ctx)
{
    free(*(double **)ctx);
}

/* A job the way the daemon builds it: owned body or parts. */
struct job_ctx {
    bool multipart;
    struct api_answer a;
};

static const char job_json[] =
    "{\"mesh\": {\"vertices\": [[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0.5,0.4,0.1],[0.4,0.6,0]],"
    "\"faces\": [[0,1,4],[1,2,4],[2,5,4],[2,3,5],[3,0,5],[0,4,5]]},"
    "\"directions\": [[1,0,0],[1,0,0],[0,1,0],[1,1,0],[0,1,0],[1,0,0]],"
    "\"beta\": 3, \"grid\": [5, 4], \"per_vertex\": true}";

static bool build_job(struct job_ctx *c, struct api_job *j)
{
    memset(j, 0, sizeof *j);
    j->instance = "/v1/parameterize";
    if (!c->multipart) {
        j->kind = API_BODY_JSON;
        j->body = strdup(job_json);
        j->body_len = strlen(job_json);
        return j->body != NULL;
    }
    static const char obj[] = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 0.2\n"
                              "f 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\n";
    static const char dirs[] = "1 0 0\n0 1 0\n1 1 0\n1 0 0\n";
    j->kind = API_BODY_MULTIPART;
    return api_parts_add(&j->parts, "mesh", obj, strlen(obj)) &&
           api_parts_add(&j->parts, "directions", dirs, strlen(dirs)) &&
           api_parts_add(&j->parts, "beta", "2", 1) && api_parts_add(&j->query, "grid", "3x3", 3);
}

static bool run_job(void *ctx, struct api_error *err)
{
    struct job_ctx *c = ctx;
    struct api_job j;
    bool built;
    /* The job's own bytes are the daemon's, made before the call: not counted. */
    pthread_mutex_lock(&lock);
    bool was = armed;
    armed = false;
    pthread_mutex_unlock(&lock);
    built = build_job(c, &j);
    pthread_mutex_lock(&lock);
    armed = was;
    if (was)
        for (struct api_part *p = j.parts; p; p = p->next)
            live_remove(p), live_remove(p->name), live_remove(p->data);
    pthread_mutex_unlock(&lock);
    if (!built) {
        api_job_free(&j);
        return api_fail(err, API_CODE_INTERNAL, "could not build the job");
    }
    api_job_run(&j, &c->a);
    if (c->a.status == 200)
        return true;
    static const char want[] = "\"code\":\"out_of_memory\"";
    bool oom = c->a.status == 503 &&
               (c->a.body.failed || (c->a.body.data && strstr(c->a.body.data, want)));
    api_fail(err, oom ? API_CODE_OUT_OF_MEMORY : API_CODE_INTERNAL, "answer %d: %s", c->a.status,
             c->a.body.data ? c->a.body.data : "(no body)");
    api_buf_free(&c->a.body);
    return false;
}

static void release_job(void *ctx)
{
    api_buf_free(&((struct job_ctx *)ctx)->a.body);
}

static void run_api_ops(bool persist)
{
    static const char obj[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3 \n";
    static const char off[] = "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
    static const char json[] = "{\"vertices\": [[0,0,0],[1,0,0],[0,1,0]], \"faces\": [[0,1,2]]}";
    struct reader_ctx r_obj = {obj, api_mesh_read_obj, {0, 0, NULL, NULL}};
    struct reader_ctx r_off = {off, api_mesh_read_off, {0, 0, NULL, NULL}};
    struct reader_ctx r_json = {json, api_mesh_read_json, {0, 0, NULL, NULL}};
    double *dirs = NULL;
    struct job_ctx j_json = {false, {0}}, j_multi = {true, {0}};
    const struct op ops[] = {
        {"OBJ reader", run_reader, release_reader, &r_obj},
        {"OFF reader", run_reader, release_reader, &r_off},
        {"JSON mesh reader", run_reader, release_reader, &r_json},
        {"directions reader", run_directions, release_directions, &dirs},
        {"job: JSON body, parse + solve + render", run_job, release_job, &j_json},
        {"job: multipart body and query", run_job, release_job, &j_multi},
    };
    for (size_t i = 0; i < sizeof ops / sizeof ops[0]; i++)
        api_loop(&ops[i], persist);
}

static void test_api_one_shot(void)
{
    run_api_ops(false);
}

static void test_api_persistent(void)
{
    run_api_ops(true);
}

/* The approximation figures and the error field (issue 10): the reference,
 * one full measurement with vertex distances, and the field, each failing
 * allocation k in turn; AP_ENOMEM, outputs untouched, nothing leaks. */
static enum ap_status approx_chain(const struct ap_mesh *m, const struct ap_result *res, double *vd,
                                   double *dens, double *h, struct ap_approx *a,
                                   struct ap_error *err)
{
    struct ap_approx_ref *r = NULL;
    enum ap_status st = ap_approx_ref_build(m, 500, 100, 1, &r, err);
    if (st != AP_OK)
        return st;
    st = ap_approx_measure(r, &res->grid, res->uv, AP_APPROX_FULL, a, vd, err);
    ap_approx_ref_free(r);
    if (st != AP_OK)
        return st;
    ap_face_error_density(m, vd, dens);
    struct ap_error_field_params fp = {0.8, 0.05};
    return ap_field_from_error(m, dens, &fp, h, err);
}

static void test_approx_chain(void)
{
    struct test_mesh tm;
    CHECK(test_mesh_bumpy_patch(64, 5, &tm) == 0, "out of memory");
    struct ap_mesh m = test_mesh_view(&tm);
    struct ap_options o;
    struct ap_result res;
    struct ap_error err;
    ap_options_init(&o);
    o.grid_rows = o.grid_cols = 6;
    CHECK(ap_parameterize(&m, &o, &res, &err) == AP_OK, "%s", err.detail);
    double *vd = malloc(sizeof(double) * tm.nv), *dens = malloc(sizeof(double) * tm.nf),
           *h = malloc(sizeof(double) * 3 * tm.nf);
    struct ap_approx a;
    CHECK(approx_chain(&m, &res, vd, dens, h, &a, &err) == AP_OK, "%s", err.detail);
    int enomem = 0;
    for (long k = 1; k < 100000; k++) {
        struct ap_approx b = {-1, -1, -1, -1};
        arm(k, false);
        enum ap_status st = approx_chain(&m, &res, vd, dens, h, &b, &err);
        long leaked = live_now();
        bool hit = injected;
        disarm();
        if (!hit) {
            CHECK(st == AP_OK, "clean run: %s", ap_status_code(st));
            break;
        }
        /* glibc's qsort recovers from a failed buffer: same answer then */
        CHECK(st == AP_ENOMEM || (st == AP_OK && b.rms == a.rms && b.rms_back == a.rms_back),
              "allocation %ld: %s", k, ap_status_code(st));
        CHECK(leaked == 0, "allocation %ld: %ld blocks leaked", k, leaked);
        enomem += st == AP_ENOMEM;
    }
    CHECK(enomem > 0, "no run returned AP_ENOMEM");
    free(vd);
    free(dens);
    free(h);
    ap_result_free(&res);
    test_mesh_free(&tm);
}

#endif /* AP_TEST_ASAN */

#ifdef AP_TEST_ASAN
/* AddressSanitizer owns malloc and cannot be interposed again; it checks
 * leaks itself. The loop runs in the normal build (make test). */
static void test_skipped(void)
{
    printf("# SKIP: the allocation-failure loop needs its own malloc; not under ASan\n");
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"allocation-failure loop skipped under AddressSanitizer", test_skipped},
    };
    return test_main(argc, argv, cases, 1);
}
#else
int main(int argc, char **argv)
{
    main_thread = pthread_self();
    static const struct test_case cases[] = {
        {"allocation failure (one at a time): AP_ENOMEM, nothing leaks", test_one_shot},
        {"allocation failure (all from the Nth on): AP_ENOMEM, nothing leaks", test_persistent},
        {"field smoothing, generators, multigrid: AP_ENOMEM, nothing leaks, outputs untouched",
         test_field_functions},
        {"api/ readers and the job: 503 out_of_memory, nothing leaks (one at a time)",
         test_api_one_shot},
        {"api/ readers and the job: 503 out_of_memory, nothing leaks (all from the Nth on)",
         test_api_persistent},
        {"allocation failure in approximation and error field: AP_ENOMEM, nothing leaks",
         test_approx_chain},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof *cases));
}
#endif

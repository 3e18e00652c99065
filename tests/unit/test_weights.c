/*
 * test_weights.c -- the convex-combination conditions of [G §2] on the
 * weights of every scheme, on the shared real meshes with a radial field.
 *
 * [G] I. Guskov, "An anisotropic mesh parameterization scheme".
 * [N] docs/conventions.md.
 *
 * affineness   Σ_s α_s = 1 at every interior vertex       [G §2], eq. (3)
 * positivity   α_s > 0 for every scheme but anisotropic   [G §2.2, §3.2]
 * anisotropic  loses positivity at large β                [G §3.1]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/ap.h"
#include "core/topology.h"
#include "core/weights.h"
#include "tests/support/mesh_gen.h"
#include "tests/support/mesh_load.h"
#include "tests/support/testlib.h"

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static const double BETAS[] = {0, 1, 100, 1e4};
#define NBETAS ((int)(sizeof BETAS / sizeof *BETAS))

/* Checks every scheme at every β on one mesh; returns whether anisotropic had
 * a negative weight at the largest β. */
static bool check_mesh(const char *name, const struct test_mesh *tm, bool print)
{
    struct ap_mesh m = test_mesh_view(tm);
    struct ap_topology t;
    struct ap_error err;
    memset(&err, 0, sizeof err);
    enum ap_status st = ap_topology_build(&m, &t, &err);
    CHECK(st == AP_OK, "%s: topology: %s (%s)", name, ap_status_code(st), err.detail);
    if (st != AP_OK)
        return false;
    /* Radial field, scaled to the mesh size: lengths up to about 1/2. */
    double *h = test_field_radial(tm, NULL, 1.0 / test_mesh_bbox_diagonal(tm));
    size_t nring = (size_t)t.ring_start[t.nv];
    double *alpha = malloc(nring * sizeof *alpha);
    double *bmax = malloc((size_t)t.nv * sizeof *bmax);
    double *beff = malloc((size_t)t.nv * sizeof *beff);
    bool anis_negative = false;
    CHECK(h && alpha && bmax && beff, "out of memory");
    for (int s = 0; h && alpha && bmax && beff && s < AP_SCHEME_COUNT; s++) {
        for (int b = 0; b < NBETAS; b++) {
            int negative = -1;
            st = ap_mesh_weights(&m, &t, h, (enum ap_scheme)s, BETAS[b], AP_DEFAULT_CLAMP_FACTOR,
                                 alpha, bmax, beff, &negative, &err);
            const char *sn = ap_scheme_name((enum ap_scheme)s);
            CHECK(st == AP_OK, "%s %s β=%g: %s (%s)", name, sn, BETAS[b], ap_status_code(st),
                  err.detail);
            if (st != AP_OK)
                continue;
            int bad_sum = 0, nonpos = 0, first_sum = -1, first_nonpos = -1;
            double worst_sum = 0, min_alpha = INFINITY;
            for (int v = 0; v < t.nv; v++) {
                if (t.is_boundary[v]) {
                    CHECK(isnan(bmax[v]) && isnan(beff[v]), "%s: boundary vertex %d: β_max %g",
                          name, v, bmax[v]);
                    continue;
                }
                double sum = 0, mn = INFINITY;
                for (int j = t.ring_start[v]; j < t.ring_start[v + 1]; j++) {
                    sum += alpha[j];
                    mn = fmin(mn, alpha[j]);
                }
                if (!(fabs(sum - 1) <= 1e-12)) {
                    if (first_sum < 0)
                        first_sum = v;
                    bad_sum++;
                }
                worst_sum = fmax(worst_sum, fabs(sum - 1));
                if (!(mn > 0)) {
                    if (first_nonpos < 0)
                        first_nonpos = v;
                    nonpos++;
                }
                min_alpha = fmin(min_alpha, mn);
                CHECK(!(bmax[v] < 0) && !isnan(bmax[v]), "%s: vertex %d: β_max = %g", name, v,
                      bmax[v]);
                if (s == AP_SCHEME_CLAMPED)
                    CHECK(beff[v] <= BETAS[b] &&
                              beff[v] == fmin(BETAS[b], AP_DEFAULT_CLAMP_FACTOR * bmax[v]),
                          "%s: vertex %d: β_eff %.17g, β %g, β_max %.17g", name, v, beff[v],
                          BETAS[b], bmax[v]);
            }
            CHECK(bad_sum == 0, "%s %s β=%g: Σα != 1 at %d vertices (first %d), worst |Σα-1| %.3g",
                  name, sn, BETAS[b], bad_sum, first_sum, worst_sum);
            CHECK(negative == nonpos, "%s %s β=%g: *negative = %d, counted %d", name, sn, BETAS[b],
                  negative, nonpos);
            if (s != AP_SCHEME_ANISOTROPIC)
                CHECK(nonpos == 0, "%s %s β=%g: α <= 0 at %d vertices (first %d), min α %.3g", name,
                      sn, BETAS[b], nonpos, first_nonpos, min_alpha);
            else if (nonpos > 0)
                anis_negative = true;
            if (print && (s == AP_SCHEME_CLAMPED || s == AP_SCHEME_ANISOTROPIC))
                printf("# %-20s %-12s β=%-6g min α %-10.3g vertices with α<=0: %d\n", name, sn,
                       BETAS[b], min_alpha, nonpos);
        }
    }
    if (print && bmax) {
        /* β_max for this field, and rescaled to unit-length directions
         * ([N] "The scale of β": β_max ∝ 1/|h|²). */
        int neg, fin = 0, inf = 0;
        ap_mesh_weights(&m, &t, h, AP_SCHEME_CLAMPED, 1, 0.9, alpha, bmax, beff, &neg, &err);
        double mn = INFINITY, mx = 0;
        for (int v = 0; v < t.nv; v++) {
            if (t.is_boundary[v])
                continue;
            if (isinf(bmax[v])) {
                inf++;
                continue;
            }
            fin++;
            mn = fmin(mn, bmax[v]);
            mx = fmax(mx, bmax[v]);
        }
        printf("# %-20s β_max: %d finite in [%.3g, %.3g], %d unbounded\n", name, fin, mn, mx, inf);
        /* For scale ([N] "The scale of β"): the median β_max of the same
         * field normalised to unit length on every face (the test
         * normalises; the core never does). */
        for (int f = 0; f < m.nf; f++) {
            double len = sqrt(h[3 * f] * h[3 * f] + h[3 * f + 1] * h[3 * f + 1] +
                              h[3 * f + 2] * h[3 * f + 2]);
            for (int d = 0; d < 3 && len > 0; d++)
                h[3 * f + d] /= len;
        }
        ap_mesh_weights(&m, &t, h, AP_SCHEME_CLAMPED, 1, 0.9, alpha, bmax, beff, &neg, &err);
        fin = 0;
        for (int v = 0; v < t.nv; v++)
            if (!t.is_boundary[v] && isfinite(bmax[v]))
                bmax[fin++] = bmax[v];
        qsort(bmax, (size_t)fin, sizeof *bmax, cmp_double);
        if (fin)
            printf("# %-20s β_max median for the unit-length radial field: %.3g\n", name,
                   fin % 2 ? bmax[fin / 2] : 0.5 * (bmax[fin / 2 - 1] + bmax[fin / 2]));
    }
    free(h);
    free(alpha);
    free(bmax);
    free(beff);
    ap_topology_free(&t);
    return anis_negative;
}

static void test_affine_and_positive_shared(void)
{
    struct test_mesh_set set;
    int n = test_mesh_set_load(test_meshes_dir(), &set);
    CHECK(n > 0, "no shared meshes under %s", test_meshes_dir());
    int negative = 0;
    for (int i = 0; i < n; i++)
        negative += check_mesh(set.names[i], &set.meshes[i], true);
    CHECK(negative > 0, "anisotropic kept every weight positive on all %d shared meshes", n);
    printf("# anisotropic had negative weights on %d of %d shared meshes\n", negative, n);
    test_mesh_set_free(&set);
}

static void test_affine_and_positive_generated(void)
{
    struct test_mesh m;
    CHECK(test_mesh_bumpy_patch(2500, 42, &m) == 0, "out of memory");
    check_mesh("bumpy patch 2500", &m, false);
    test_mesh_free(&m);
    CHECK(test_mesh_square(15, 0.15, 43, &m) == 0, "out of memory");
    check_mesh("jittered square 15", &m, false);
    test_mesh_free(&m);
    CHECK(test_mesh_square(12, 0, 44, &m) == 0, "out of memory");
    check_mesh("regular square 12", &m, false);
    test_mesh_free(&m);
}

/* The generators give valid disks (the core's validation accepts them) and
 * survive an OBJ round trip through test_mesh_write_obj / test_mesh_load_obj. */
static void test_generators(void)
{
    struct test_mesh g[3];
    CHECK(test_mesh_bumpy_patch(10000, 5, &g[0]) == 0, "out of memory");
    CHECK(test_mesh_square(21, 0, 6, &g[1]) == 0, "out of memory");
    CHECK(test_mesh_square(9, 0.15, 7, &g[2]) == 0, "out of memory");
    CHECK(g[0].nv == 10000 && g[0].nf == 2 * 99 * 99, "bumpy patch: %d vertices, %d faces", g[0].nv,
          g[0].nf);
    for (int i = 0; i < 3; i++) {
        struct ap_mesh m = test_mesh_view(&g[i]);
        struct ap_topology t;
        struct ap_error err;
        enum ap_status st = ap_topology_build(&m, &t, &err);
        CHECK(st == AP_OK, "generated mesh %d: %s (%s)", i, ap_status_code(st), err.detail);
        if (st == AP_OK) {
            int n = (int)lround(sqrt((double)g[i].nv));
            CHECK(t.n_boundary == 4 * (n - 1), "mesh %d: %d boundary vertices", i, t.n_boundary);
            ap_topology_free(&t);
        }
        char path[] = "/tmp/ap-mesh-gen-XXXXXX";
        int fd = mkstemp(path);
        FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;
        CHECK(f != NULL, "cannot create a temporary file");
        if (!f)
            continue;
        CHECK(test_mesh_write_obj(f, &g[i]) == 0, "write failed");
        fclose(f);
        struct test_mesh back;
        CHECK(test_mesh_load_obj(path, &back) == 0, "reload failed");
        remove(path);
        CHECK(back.nv == g[i].nv && back.nf == g[i].nf, "round trip changed the counts");
        if (back.nv == g[i].nv && back.nf == g[i].nf) {
            CHECK(memcmp(back.xyz, g[i].xyz, 3 * sizeof(double) * (size_t)g[i].nv) == 0,
                  "round trip changed coordinates (%%.17g must be exact)");
            CHECK(memcmp(back.tri, g[i].tri, 3 * sizeof(int) * (size_t)g[i].nf) == 0,
                  "round trip changed faces");
        }
        test_mesh_free(&back);
        test_mesh_free(&g[i]);
    }
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"shared meshes: Σα = 1, α > 0 (all but anisotropic), anisotropic loses positivity",
         test_affine_and_positive_shared},
        {"generated meshes: Σα = 1 and α > 0 (all but anisotropic)",
         test_affine_and_positive_generated},
        {"generators give valid disks that round-trip through OBJ", test_generators},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof *cases));
}

/*
 * test_validity.c -- [N] "Validity" and "Ears" on hand-made UV maps, and the
 * distortion figures (Sander et al. 2001 stretch and friends) on maps whose
 * values follow from their construction.
 */
#include "core/distortion.h"
#include "core/validity.h"
#include "tests/support/testlib.h"

#include <math.h>
#include <stdlib.h>

/* A 3x3-vertex flat grid on [0,1]^2, 8 CCW faces, side masks as the boundary
 * code writes them (bottom 1, right 2, top 4, left 8). */
static const double grid_xyz[9 * 3] = {
    0, 0, 0, 0.5, 0, 0, 1, 0, 0, 0, 0.5, 0, 0.5, 0.5, 0, 1, 0.5, 0, 0, 1, 0, 0.5, 1, 0, 1, 1, 0,
};
static const int grid_tri[8 * 3] = {
    0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4, 3, 4, 7, 3, 7, 6, 4, 5, 8, 4, 8, 7,
};
static const unsigned char grid_mask[9] = {1 | 8, 1, 1 | 2, 8, 0, 2, 4 | 8, 4, 4 | 2};

static void identity_uv(double *uv)
{
    for (int v = 0; v < 9; v++) {
        uv[2 * v] = grid_xyz[3 * v];
        uv[2 * v + 1] = grid_xyz[3 * v + 1];
    }
}

static void test_identity_is_valid(void)
{
    struct ap_mesh m = {9, 8, grid_xyz, grid_tri};
    double uv[18];
    identity_uv(uv);
    struct ap_validity v;
    CHECK(ap_validity_check(&m, uv, grid_mask, &v) == AP_OK, "status");
    CHECK(v.flipped == 0 && v.degenerate == 0 && v.ears == 0 && v.outside == 0,
          "flipped %d degenerate %d ears %d outside %d", v.flipped, v.degenerate, v.ears,
          v.outside);
    CHECK(v.ear_faces == NULL, "ear list without ears");
    CHECK(fabs(v.min_signed_area - 0.125) < 1e-15, "min area %g, each face is 1/8",
          v.min_signed_area);
    free(v.ear_faces);
}

/* Moving the centre vertex to (0.9, 0.05), beyond the edge 1-5, flips face
 * (1,5,4) and only that one (the test recomputes the areas to be sure). */
static void test_one_flipped(void)
{
    struct ap_mesh m = {9, 8, grid_xyz, grid_tri};
    double uv[18];
    identity_uv(uv);
    uv[8] = 0.9;
    uv[9] = 0.05;
    struct ap_validity v;
    CHECK(ap_validity_check(&m, uv, grid_mask, &v) == AP_OK, "status");
    int expect = 0;
    double amin = INFINITY;
    for (int f = 0; f < 8; f++) {
        const int *t = grid_tri + 3 * f;
        double a = 0.5 * ((uv[2 * t[1]] - uv[2 * t[0]]) * (uv[2 * t[2] + 1] - uv[2 * t[0] + 1]) -
                          (uv[2 * t[1] + 1] - uv[2 * t[0] + 1]) * (uv[2 * t[2]] - uv[2 * t[0]]));
        expect += a < 0;
        amin = fmin(amin, a);
    }
    CHECK(expect == 1, "fixture should flip exactly one face, flips %d", expect);
    CHECK(v.flipped == 1, "flipped %d", v.flipped);
    CHECK(v.degenerate == 0, "degenerate %d", v.degenerate);
    CHECK(v.min_signed_area == amin && amin < 0, "min %g vs %g", v.min_signed_area, amin);
    CHECK(v.outside == 0, "outside %d", v.outside);
    free(v.ear_faces);
}

/* The centre exactly on the segment 1-5 gives face (1,5,4) zero area:
 * degenerate, not flipped. */
static void test_one_degenerate(void)
{
    struct ap_mesh m = {9, 8, grid_xyz, grid_tri};
    double uv[18];
    identity_uv(uv);
    uv[8] = 0.75; /* midpoint of (0.5,0) and (1,0.5) */
    uv[9] = 0.25;
    struct ap_validity v;
    CHECK(ap_validity_check(&m, uv, grid_mask, &v) == AP_OK, "status");
    CHECK(v.degenerate == 1, "degenerate %d", v.degenerate);
    CHECK(v.flipped == 0, "flipped %d", v.flipped);
    CHECK(fabs(v.min_signed_area) <= 1e-10 / 8, "min %g", v.min_signed_area);
    free(v.ear_faces);
}

/* An ear: a face whose three vertices lie on the bottom side. Add vertex 9
 * at (0.25, 0) and the face (0, 9, 1): zero UV area, counted as an ear only. */
static void test_one_ear(void)
{
    double xyz[10 * 3];
    int tri[9 * 3];
    unsigned char mask[10];
    for (int i = 0; i < 27; i++)
        xyz[i] = grid_xyz[i];
    xyz[27] = 0.25;
    xyz[28] = -0.1; /* in 3D the ear has area */
    xyz[29] = 0.0;
    for (int i = 0; i < 24; i++)
        tri[i] = grid_tri[i];
    tri[24] = 0;
    tri[25] = 9;
    tri[26] = 1;
    for (int i = 0; i < 9; i++)
        mask[i] = grid_mask[i];
    mask[9] = 1;
    struct ap_mesh m = {10, 9, xyz, tri};
    double uv[20];
    identity_uv(uv);
    uv[18] = 0.25;
    uv[19] = 0.0;
    struct ap_validity v;
    CHECK(ap_validity_check(&m, uv, mask, &v) == AP_OK, "status");
    CHECK(v.ears == 1 && v.ear_faces && v.ear_faces[0] == 8, "ears %d", v.ears);
    CHECK(v.degenerate == 0 && v.flipped == 0, "degenerate %d flipped %d", v.degenerate, v.flipped);
    CHECK(fabs(v.min_signed_area - 0.125) < 1e-15, "min over non-ears %g", v.min_signed_area);
    free(v.ear_faces);
}

static void test_outside(void)
{
    struct ap_mesh m = {9, 8, grid_xyz, grid_tri};
    double uv[18];
    identity_uv(uv);
    uv[4] = 1.0 + 1e-10; /* within tolerance */
    uv[17] = 1.0 + 1e-8; /* beyond */
    uv[0] = -1e-8;       /* beyond */
    struct ap_validity v;
    CHECK(ap_validity_check(&m, uv, grid_mask, &v) == AP_OK, "status");
    CHECK(v.outside == 2, "outside %d", v.outside);
    free(v.ear_faces);
}

static void test_distortion_isometry(void)
{
    /* UV = 0.5 * xy: an isometry up to scale: stretch 1, no angle or area
     * distortion; a field along x gives |J h| / scale = 1 */
    struct ap_mesh m = {9, 8, grid_xyz, grid_tri};
    double uv[18], dir[8 * 3];
    for (int v = 0; v < 9; v++) {
        uv[2 * v] = 0.25 + 0.5 * grid_xyz[3 * v];
        uv[2 * v + 1] = 0.5 * grid_xyz[3 * v + 1];
    }
    for (int f = 0; f < 8; f++) {
        dir[3 * f] = 0.03;
        dir[3 * f + 1] = 0.0;
        dir[3 * f + 2] = f % 2 ? 0.7 : 0.0; /* normal component is projected out */
    }
    struct ap_distortion d;
    ap_distortion_measure(&m, uv, dir, &d);
    CHECK(fabs(d.stretch_l2 - 1) < 1e-12, "L2 %g", d.stretch_l2);
    CHECK(fabs(d.stretch_linf - 1) < 1e-12, "Linf %g", d.stretch_linf);
    CHECK(d.angle_mean < 1e-9 && d.angle_max < 1e-9, "angles %g %g", d.angle_mean, d.angle_max);
    CHECK(fabs(d.area_max - 1) < 1e-12, "area %g", d.area_max);
    CHECK(fabs(d.along_field - 1) < 1e-12, "along %g", d.along_field);
    ap_distortion_measure(&m, uv, NULL, &d);
    CHECK(isnan(d.along_field), "no field must give NaN");
}

static void test_distortion_anisotropic_scale(void)
{
    /* UV = (x, y/2): singular values of UV->3D are 1 and 2, sigma = sqrt(1/2).
     * L2 per face = sqrt((1+4)/2), Linf = 2, both times sigma; along x the
     * map has |J h| = 1, along y 1/2; divided by sigma. */
    struct ap_mesh m = {9, 8, grid_xyz, grid_tri};
    double uv[18], dir[24];
    for (int v = 0; v < 9; v++) {
        uv[2 * v] = grid_xyz[3 * v];
        uv[2 * v + 1] = 0.5 * grid_xyz[3 * v + 1];
    }
    double sigma = sqrt(0.5);
    for (int f = 0; f < 8; f++) {
        dir[3 * f] = 0;
        dir[3 * f + 1] = 2.0;
        dir[3 * f + 2] = 0;
    }
    struct ap_distortion d;
    ap_distortion_measure(&m, uv, dir, &d);
    CHECK(fabs(d.stretch_l2 - sqrt(2.5) * sigma) < 1e-12, "L2 %g", d.stretch_l2);
    CHECK(fabs(d.stretch_linf - 2 * sigma) < 1e-12, "Linf %g", d.stretch_linf);
    CHECK(fabs(d.area_max - 1) < 1e-12, "uniform scaling: area %g", d.area_max);
    CHECK(fabs(d.along_field - 0.5 / sigma) < 1e-12, "along %g", d.along_field);
    CHECK(d.angle_max > 1.0, "angles must change: %g", d.angle_max);
}

int main(int argc, char **argv)
{
    static const struct test_case cases[] = {
        {"identity map: nothing flipped, degenerate, ear or outside", test_identity_is_valid},
        {"one face with negative UV area is flipped", test_one_flipped},
        {"one face with zero UV area is degenerate, not flipped", test_one_degenerate},
        {"a face on one side of the square is an ear, counted apart", test_one_ear},
        {"vertices outside [0,1]^2 by more than 1e-9 are counted", test_outside},
        {"distortion of an isometry up to scale is 1 / 0", test_distortion_isometry},
        {"distortion of (x, y/2) matches its singular values", test_distortion_anisotropic_scale},
    };
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}

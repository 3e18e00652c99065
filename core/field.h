/*
 * field.h -- direction fields on a patch: smoothing a rough or sparse field as
 * a line field, generating a field from the surface, and measuring a field
 * (smoothness energy, singularities). docs/fields.md describes the user's view.
 *
 * [KCPS13] F. Knöppel, K. Crane, U. Pinkall, P. Schröder, "Globally optimal
 *          direction fields", ACM Trans. Graph. 32(4), SIGGRAPH 2013.
 * [R04]    S. Rusinkiewicz, "Estimating curvatures and their derivatives on
 *          triangle meshes", 3DPVT 2004.
 * [G]      I. Guskov, "An anisotropic mesh parameterization scheme", §3, Fig. 6.
 * [N]      docs/conventions.md "Direction field".
 *
 * A field h is 3*nf doubles, one 3D vector per face in the mesh's coordinates
 * ([N]: projected onto the face plane by whoever reads it). Its sign does not
 * matter to the parameterization [G §3.1], so everything here treats it as a
 * LINE field: h and -h are the same field. Its length does matter (0 = no
 * stretch on that face; β_max ∝ 1/|h|²): smoothing treats direction and length
 * separately. A "null" face is one whose projected vector is zero.
 *
 * Every function validates the mesh first (ap_topology_build: a disk patch) and
 * reports its failures as ap_topology_build does. Outputs are written only on
 * success; on failure nothing leaks.
 */
#ifndef AP_FIELD_H
#define AP_FIELD_H

#include "ap.h"

/* ------------------------------------------------------------ measuring */

/* Interior vertices where a line field is singular. index_x2 is twice the
 * index (a line field's indices are multiples of 1/2: +2 is the +1 of a radial
 * field, +1 a "wedge", -1 a "trisector"). A vertex whose ring touches a null
 * face has no index: it is counted in skipped and never listed. */
struct ap_field_singularities {
    int count;
    int *vertex;   /* count vertex ids, ascending (owned) */
    int *index_x2; /* count non-zero values, aligned with vertex (owned) */
    int index_sum_x2;
    /* Poincaré–Hopf on the disk: what index_sum_x2 must be, computed from the
     * field and the angles along the boundary alone (2 for a field that turns
     * once with the boundary, like a radial one; 0 for a constant one). Equal
     * to index_sum_x2 whenever skipped == 0; INT_MIN when skipped > 0. */
    int boundary_sum_x2;
    int skipped;
};

/* Finds the singularities of h. On success *out owns its arrays
 * (ap_field_singularities_free); on failure *out is untouched. A non-finite
 * vector is AP_EDIRECTIONS naming the face. */
enum ap_status ap_field_singularities(const struct ap_mesh *m, const double *h,
                                      struct ap_field_singularities *out, struct ap_error *err);
void ap_field_singularities_free(struct ap_field_singularities *s); /* NULL-safe, idempotent */

/* The smoothness energy of h as a line field [KCPS13]: with z_f = (u_f/|u_f|)²
 * the unit 2-power of its direction in face f's frame and r_ij the transport of
 * 2-powers across the interior edge shared by faces i, j,
 *     energy = Σ w_ij |z_i - r_ij z_j|² / Σ w_ij
 * over the interior edges whose two faces are both non-null (w_ij in
 * core/face_graph.h). 0 for a parallel field, at most 4; NaN when no edge
 * counts. Independent of the sign and length of every vector. */
enum ap_status ap_field_energy(const struct ap_mesh *m, const double *h, double *energy,
                               struct ap_error *err);

/* Both of the above in one pass over the mesh (either pointer may be NULL):
 * the energy into *energy and the singularities into *sing, which then owns
 * its arrays. On failure neither is written. */
enum ap_status ap_field_measure(const struct ap_mesh *m, const double *h, double *energy,
                                struct ap_field_singularities *sing, struct ap_error *err);
/* The same, the face graph and the indices in chunks on ex (NULL: serial);
 * the result does not depend on ex. */
struct ap_exec;
enum ap_status ap_field_measure_on(const struct ap_mesh *m, const double *h,
                                   const struct ap_exec *ex, double *energy,
                                   struct ap_field_singularities *sing, struct ap_error *err);

/* ------------------------------------------------------------ smoothing */

enum ap_field_source { AP_FIELD_SOURCE_GIVEN, AP_FIELD_SOURCE_GENERATED, AP_FIELD_SOURCE_SMOOTHED };
const char *ap_field_source_name(enum ap_field_source s); /* "given", ... */

struct ap_field_report {
    enum ap_field_source source;
    double energy_before;                   /* ap_field_energy of h_in on the given faces only */
    double energy_after;                    /* of the smoothed directions, every face counted */
    int constrained;                        /* given faces */
    int constrained_null;                   /* of which null: they constrain the length to 0 only */
    bool hard;                              /* true: given faces kept exactly */
    double soft_weight;                     /* as passed when !hard, else NaN */
    struct ap_field_singularities singular; /* of h_out */
};
void ap_field_report_free(struct ap_field_report *rep); /* NULL-safe, idempotent */

/* The smoothest line field that honours the given faces [KCPS13], with its
 * length interpolated separately as a harmonic function on the faces.
 *
 * h_in      3*nf doubles; only the given faces are read.
 * given     nf flags (non-zero = this face is a constraint), or NULL = every face.
 * soft_weight  NaN, negative or +inf: hard constraints (given faces copied to
 *           h_out unchanged, the rest solved). Positive: soft constraints,
 *           minimising  E + λ Σ_given |z_i - z_i^given|²  with λ = soft_weight ×
 *           the mean edge weight, so soft_weight = 1 makes a face's data count
 *           like one average neighbour, and smoothing reaches over about
 *           1/sqrt(soft_weight) faces (1e-2: about 10 faces; 1e2: almost hard).
 *           The length uses the same weight. 0 is AP_EINVAL.
 * h_out     3*nf doubles, written on success (may not alias h_in). Each face's
 *           vector lies in its plane; its sign follows the input where one was
 *           given and its neighbours elsewhere (any sign is valid).
 * ex        runs the direction and the length solves at once; NULL: serial.
 * rep       filled on success (owns the singularity arrays); may be NULL.
 *
 * Null given faces carry no direction but constrain the length to 0.
 * Failures: a non-finite given vector is AP_EDIRECTIONS naming the face; no
 * given face is AP_EFIELD_EMPTY; every given vector null is AP_EFIELD_ZERO; the
 * solver failing is AP_ESOLVE; AP_ENOMEM. */
enum ap_status ap_field_smooth(const struct ap_mesh *m, const double *h_in,
                               const unsigned char *given, double soft_weight,
                               const struct ap_exec *ex, double *h_out, struct ap_field_report *rep,
                               struct ap_error *err);

/* ------------------------------------------------------------ generators */

enum ap_field_kind {
    AP_FIELD_CONSTANT = 0,  /* "constant:X,Y,Z": point[] projected onto each face */
    AP_FIELD_RADIAL_POINT,  /* "radial:X,Y,Z": unit vector from point[] to each face's
                              centroid, projected */
    AP_FIELD_RADIAL_VERTEX, /* "radial-vertex:ID": the same from vertex ID */
    AP_FIELD_CURVATURE_MIN, /* "curvature-min": direction of least |normal curvature|, unit */
    AP_FIELD_CURVATURE_MAX, /* "curvature-max": direction of most |normal curvature|, unit */
    AP_FIELD_FEATURE,       /* "feature[:Q]": [G] Fig. 6, away from the faces above the
                               curvature quantile Q, null on them (docs/fields.md) */
    AP_FIELD_KIND_COUNT
};

#define AP_FIELD_FEATURE_QUANTILE 0.85

struct ap_field_spec {
    enum ap_field_kind kind;
    double point[3]; /* CONSTANT: the vector; RADIAL_POINT: the point */
    int vertex;      /* RADIAL_VERTEX */
    double quantile; /* FEATURE, in (0, 1) */
};

/* kind with the defaults: point 0, vertex 0, quantile AP_FIELD_FEATURE_QUANTILE. */
void ap_field_spec_init(struct ap_field_spec *s, enum ap_field_kind kind);
const char *ap_field_kind_name(enum ap_field_kind k); /* "radial-vertex", ... */
/* Returns true and sets *out when name is one of the names above. */
bool ap_field_kind_from_name(const char *name, enum ap_field_kind *out);

/* Writes the field spec describes into h_out (3*nf doubles) and, when
 * magnitude_out is non-NULL, each face's curvature magnitude
 * sqrt(κ1² + κ2²) [R04] (in 1/mesh units) into magnitude_out (nf doubles).
 * Curvature fields are smoothed as line fields (soft, weighted by how
 * anisotropic the curvature is, docs/fields.md). Failures: a non-finite point
 * or a quantile outside (0, 1), a vertex out of range: AP_EINVAL naming it; a
 * surface with no curvature to follow (planar or umbilic everywhere) for the
 * curvature and feature kinds: AP_EFIELD_ZERO; AP_ESOLVE; AP_ENOMEM. */
enum ap_status ap_field_generate(const struct ap_mesh *m, const struct ap_field_spec *spec,
                                 double *h_out, double *magnitude_out, struct ap_error *err);

#endif

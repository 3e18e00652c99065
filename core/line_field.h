/*
 * line_field.h -- a line field as a power field on the face graph [KCPS13]
 * (n = 2): on face f, a tangent direction u_f at angle φ in f's frame is the
 * unit complex number z_f = e^{2iφ} (so u and -u give the same z), and the
 * 2-powers cross an edge with the square of the vector rotation. Also the one
 * quadratic problem behind smoothing and length interpolation.
 */
#ifndef AP_LINE_FIELD_H
#define AP_LINE_FIELD_H

#include "face_graph.h"

/* Projected length below this fraction of |h|: a null face (h normal to it). */
#define AP_LINE_NULL_RELATIVE 1e-12

/* The unit 2-power of h on face f (0 for a null face); *len gets the length
 * of h's tangent part (0 for a null face). h is finite. */
double complex ap_line_power(const struct ap_face_graph *g, int f, const double h[3], double *len);

/* The transport of 2-powers from face `from` to face `to` across edge e. */
static inline double complex ap_line_transport(const struct ap_face_graph *g, int e, int to)
{
    double complex r = ap_face_graph_rot(g, e, to);
    return r * r;
}

/* The energy of field.h for the unit power field z: Σ w |z_a - r z_b|² / Σ w
 * over the edges whose two faces have has[] set (has NULL: all). NaN if none. */
double ap_line_energy(const struct ap_face_graph *g, const double complex *z,
                      const unsigned char *has);

/* Minimise  Σ_e w_e |x_a - r_e x_b|² + Σ_f mu_f |x_f - d_f|²  over the faces
 * not fixed, with x_f = d_f on the fixed ones; r_e the transport of 2-powers
 * (transport) or 1 (a real scalar: only the real parts are used). The normal
 * equations are one sparse Hermitian positive-definite system over the free
 * faces: H_ff = Σ_e w_e + mu_f, H_fj = -w_e r_{f<-j}. Every free region must
 * touch a fixed face or a face with mu > 0 (or the transport must have
 * holonomy), else AP_ESOLVE. */
struct ap_section_problem {
    const struct ap_face_graph *g;
    bool transport;
    const unsigned char *fixed; /* nf flags, or NULL: none fixed */
    const double *mu;           /* nf weights >= 0, or NULL: all 0 */
    const double complex *d;    /* nf values: fixed values and soft targets */
    int direct_max;             /* Cholesky up to this many unknowns; 0: the default */
};
enum ap_status ap_section_minimize(const struct ap_section_problem *p, double complex *x,
                                   struct ap_error *err);

/* The line field z as unit tangent directions dir (complex, in each face's
 * frame): a square root of z/|z| per face, with a sign picked breadth-first
 * from the seed faces (seed NULL: face 0), each seed matching ref's vector
 * on it (ref NULL: any sign) and every other face its transported parent. */
enum ap_status ap_line_directions(const struct ap_face_graph *g, const double complex *z,
                                  const double *ref, const unsigned char *seed, double complex *dir,
                                  struct ap_error *err);

#endif

/*
 * ap.h -- the public API of anisoparam's core: Floater's shape-preserving
 * parameterization of a disk-topology triangle patch onto the unit square and
 * its anisotropic ("clamped") extension.
 *
 * [G]   I. Guskov, "An anisotropic mesh parameterization scheme".
 * [F97] M. S. Floater, "Parametrization and smooth approximation of surface
 *       triangulations", CAGD 14 (1997).
 * [N]   docs/conventions.md, the conventions this code follows.
 *
 * The core is pure C11 numerics: no I/O, no threads, no globals; every entry
 * point is reentrant. Vertex and face ids are 0-based ints.
 */
#ifndef AP_H
#define AP_H

#include <stdbool.h>
#include <stddef.h>

/* The product's version: the CLI, the daemon and the OpenAPI document say it. */
#define AP_VERSION "0.2.0"

/* Every way a call can fail. Values are part of the contract (the api layer
 * maps them to HTTP statuses and stable string codes): never reuse one. */
enum ap_status {
    AP_OK = 0,
    AP_ENOMEM = 1,              /* out of memory */
    AP_EINVAL = 2,              /* a bad parameter (beta, kappa, grid, scheme) */
    AP_EEMPTY = 3,              /* no vertices or no faces */
    AP_EINDEX = 4,              /* a face refers to a vertex id out of range */
    AP_ENONFINITE = 5,          /* a coordinate is NaN or infinite */
    AP_EREPEATED = 6,           /* a face repeats a vertex */
    AP_EZEROAREA = 7,           /* a face has zero area (relative to mesh scale) */
    AP_ENONMANIFOLD_EDGE = 8,   /* an edge has more than two faces */
    AP_ENONMANIFOLD_VERTEX = 9, /* a vertex's faces form more than one fan */
    AP_EORIENTATION = 10,       /* two faces traverse an edge the same way */
    AP_EUNREFERENCED = 11,      /* a vertex no face uses */
    AP_ECOMPONENTS = 12,        /* more than one connected component */
    AP_ECLOSED = 13,            /* no boundary: a closed surface */
    AP_EBOUNDARIES = 14,        /* more than one boundary loop */
    AP_ECORNERS = 15,           /* bad explicit corners / too few boundary vertices */
    AP_EDIRECTIONS = 16,        /* a direction vector is NaN or infinite */
    AP_EPOLAR = 17,             /* a one-ring's polar map is not star-shaped */
    AP_ESOLVE = 18,             /* the sparse solver failed or the system is singular */
    AP_ELIMIT = 19,             /* over a configured size limit */
    AP_EGENUS = 20,             /* one boundary loop, but handles: not a disk */
    AP_EFIELD_EMPTY = 21,       /* field smoothing: no face carries a constraint */
    AP_EFIELD_ZERO = 22,        /* field: every constraint (or guidance) is zero */
    AP_EFIELD_RANGE = 23,       /* field: a constraint names a face out of range */
    AP_STATUS_COUNT
};

/* Stable machine-readable name of a status, e.g. "index_out_of_range". */
const char *ap_status_code(enum ap_status st);
/* A short human title, e.g. "face refers to a vertex out of range". */
const char *ap_strerror(enum ap_status st);

/* What went wrong, with the offending element. detail is one line of plain
 * words naming the element (which face, which edge, what was expected). */
struct ap_error {
    enum ap_status status;
    long element; /* face, vertex or corner id; -1 if none */
    char detail[256];
};

/* Sets err (if non-NULL) and returns st. printf-style detail. */
enum ap_status ap_error_set(struct ap_error *err, enum ap_status st, long element, const char *fmt,
                            ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* A triangle mesh, borrowed: xyz holds 3*nv doubles, tri 3*nf vertex ids,
 * faces counter-clockwise as seen from the side the normal points to. */
struct ap_mesh {
    int nv, nf;
    const double *xyz;
    const int *tri;
};

enum ap_scheme {
    AP_SCHEME_CLAMPED = 0,  /* [G §3.2], the default */
    AP_SCHEME_ANISOTROPIC,  /* [G §3.1], unclamped: may lose positivity */
    AP_SCHEME_CONSERVATIVE, /* [G §3.2], split-corner stretch terms only */
    AP_SCHEME_FLOATER,      /* [G eq. 3], the paper's weighted Floater */
    AP_SCHEME_FLOATER1997,  /* [F97], average of barycentric coordinates */
    AP_SCHEME_UNIFORM,      /* [G §2.3] example, the umbrella */
    AP_SCHEME_COUNT
};

/* The scheme names in enum order, NULL-terminated. */
extern const char *const ap_scheme_names[AP_SCHEME_COUNT + 1];
const char *ap_scheme_name(enum ap_scheme s);
/* Returns true and sets *out when name is one of the names above. */
bool ap_scheme_from_name(const char *name, enum ap_scheme *out);
/* True for the schemes that use beta and the direction field. */
bool ap_scheme_is_anisotropic(enum ap_scheme s);

/* Bounds of the options. ap_options_check() enforces them and every front
 * end derives its checks and messages from them. */
#define AP_DEFAULT_CLAMP_FACTOR 0.9
#define AP_BETA_MIN             0.0 /* beta >= 0, finite */
#define AP_CLAMP_FACTOR_MIN     0.0 /* kappa in (0, 1] */
#define AP_CLAMP_FACTOR_MAX     1.0
#define AP_GRID_MIN             2 /* rows and columns of a grid, or 0 for none */

/* Which linear solver runs. AUTO picks by size (docs/PERF.md); the others
 * force one path, for tests and benchmarks. */
enum ap_solver_choice {
    AP_SOLVER_AUTO = 0,
    AP_SOLVER_KLU,     /* sparse LU, AMD ordering */
    AP_SOLVER_UMFPACK, /* multifrontal LU, AMD ordering */
    AP_SOLVER_AMG,     /* BiCGStab with a classical AMG V-cycle */
    AP_SOLVER_CHOICE_COUNT
};

struct ap_exec; /* core/exec.h: threads the caller lends the core */

struct ap_options {
    enum ap_scheme scheme;
    double beta;              /* >= 0 */
    double clamp_factor;      /* kappa in (0, 1] */
    const double *directions; /* 3*nf doubles, one vector per face, or NULL */
    bool has_corners;
    int corners[4];           /* boundary vertex ids in loop order */
    int grid_rows, grid_cols; /* remeshed grid size; 0 = no grid */
    enum ap_solver_choice solver;
    const struct ap_exec *exec; /* borrowed; NULL = serial */
};

/* Fills o with the defaults: clamped, beta 0, kappa 0.9, no field, default
 * corners, no grid, automatic solver, serial. */
void ap_options_init(struct ap_options *o);

/* The one range check of the options (scheme, beta, kappa, grid, finite
 * directions against m's faces): AP_OK, or AP_EINVAL / AP_ELIMIT /
 * AP_EDIRECTIONS with err naming the option. ap_parameterize() runs it. */
enum ap_status ap_options_check(const struct ap_mesh *m, const struct ap_options *o,
                                struct ap_error *err);

/* Summary of a set of per-vertex values over the finite ones. */
#define AP_HIST_BINS_MAX 32
struct ap_stats {
    int count;                     /* finite values summarized */
    double min, median, mean, max; /* NaN when count == 0 */
    int unbounded;                 /* +inf values */
    int clamped;                   /* vertices whose beta_eff < beta (clamped scheme) */
    int nbins;                     /* log-spaced histogram of the finite values */
    double bin_upper[AP_HIST_BINS_MAX];
    int bin_count[AP_HIST_BINS_MAX];
};

struct ap_validity {
    int flipped;            /* UV signed area < -tau, tau = 1e-10/F */
    int degenerate;         /* |UV area| <= tau, ears excluded */
    int ears;               /* faces whose 3 vertices lie on one side */
    int *ear_faces;         /* ears ids, ascending */
    double min_signed_area; /* over non-ear faces (true area, not 2x) */
    int outside;            /* vertices outside [0,1]^2 by > 1e-9 */
};

struct ap_distortion {
    double stretch_l2; /* Sander et al. 2001, area-normalized */
    double stretch_linf;
    double angle_mean; /* |UV angle - 3D angle| per corner, degrees */
    double angle_max;
    double area_max;    /* max over faces of max(r, 1/r), r = area ratio */
    double along_field; /* mean |dU/dh| for unit h, scale-normalized;
                                   NaN when there is no field */
};

struct ap_grid {
    int rows, cols;
    double *points; /* 3*rows*cols, row-major (row j, column i) */
    int *face;      /* rows*cols, the UV face each sample fell in */
    double *bary;   /* 3*rows*cols, barycentric coordinates in face */
};

struct ap_timing {
    double validate, weights, solve, remesh, total; /* milliseconds */
};

struct ap_result {
    enum ap_scheme scheme;
    double beta, clamp_factor;
    int nv, nf, n_interior, n_boundary;
    int corners[4];
    double *uv;       /* 2*nv, in input vertex order */
    double *beta_max; /* nv; NaN for boundary vertices, +inf unbounded */
    double *beta_eff; /* nv; NaN for boundary vertices */
    struct ap_stats beta_max_stats, beta_eff_stats;
    int negative_weights; /* interior vertices with some alpha <= 0 */
    struct ap_validity validity;
    struct ap_distortion distortion;
    const char *solver_name; /* static string: the solver that ran */
    double residual;         /* relative residual ||Ax-b||/||b||, worst of u, v */
    int solver_iterations;   /* Krylov iterations, worst of u, v; 0 for a direct solve */
    struct ap_grid grid;     /* rows == 0 when no grid was asked for */
    struct ap_timing ms;
};

/* Validates m, computes the parameterization o asks for and fills *res.
 * On success res owns its arrays (free with ap_result_free()); on failure
 * err names the problem, res holds nothing to free and nothing leaks. */
enum ap_status ap_parameterize(const struct ap_mesh *m, const struct ap_options *o,
                               struct ap_result *res, struct ap_error *err);

void ap_result_free(struct ap_result *res); /* NULL-safe, idempotent */

#endif

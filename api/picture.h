/*
 * picture.h -- pictures of a parameterization, as SVG or PNG: the UV layout
 * coloured by a quantity, the remeshed grid over it, the surface with a
 * checkerboard through the UVs, and the direction field on the surface.
 * An output codec like result_json.c: it reads a finished ap_result and the
 * mesh it came from, and writes bytes. Drawn with cairo (PNG); the SVG is
 * written as text from the same scene (see picture_svg.c for why).
 *
 * Kinds:
 *   uv       the UV triangles in the unit square, filled by a colour map of a
 *            quantity (viridis), flipped faces red, degenerate faces marked by
 *            a ring, the boundary, the four corners, a colour bar with its
 *            range and a legend with the counts
 *   grid     the remeshed grid's lattice (u = i/(cols-1), v = j/(rows-1))
 *            over the UV layout
 *   texture  the surface in orthographic projection from the view direction,
 *            an 8x8 checkerboard per unit of UV mapped through each face,
 *            Lambert flat shading, faces painted back to front
 *   field    the direction field as short segments centred on the faces,
 *            over the shaded surface, in the same view
 *
 * Decimation: a face whose screen bounding box is under
 * API_PICTURE_SUBPIXEL pixels in both width and height is not drawn as a
 * polygon; its exact pixel coverage and colour go into one raster layer
 * (an embedded PNG <image> in the SVG). So a 1M-face mesh in a 512-pixel
 * picture costs O(F) arithmetic, not a million polygons.
 *
 * What the SVG contains (tests count these): a <g id="faces"> whose children
 * are exactly report.faces_vector <path> elements, one per face drawn as a
 * polygon, in drawing order (uv, grid: every non-ear face whose screen
 * bounding box is at least API_PICTURE_SUBPIXEL px wide or tall, unflipped
 * first; texture, field: every such face, back to front); a <g id="raster">
 * with one <image> (an embedded PNG) when report.faces_raster > 0, absent
 * otherwise; <g id="colorbar"> with exactly three <text> elements, the range
 * printed "%.4g" (hi at the top, the middle value, lo at the bottom); the
 * groups "edges", "grid", "boundary", "corners", "flipped", "degenerate",
 * "field", "legend" when they have something to draw; <defs> with the
 * checker patterns and the colour ramp. Text is text (<text>), not outlines.
 */
#ifndef API_PICTURE_H
#define API_PICTURE_H

#include <stdbool.h>

#include "api/buf.h"
#include "api/error.h"
#include "core/ap.h"

#define API_PICTURE_SIZE_MIN     64
#define API_PICTURE_SIZE_MAX     4096
#define API_PICTURE_SIZE_DEFAULT 512
#define API_PICTURE_SUBPIXEL     2.0 /* pixels: smaller faces go to the raster layer */
#define API_PICTURE_CHECKER      8   /* checkerboard squares per unit of u and of v */

enum api_picture_kind {
    API_PICTURE_UV = 0,
    API_PICTURE_GRID,
    API_PICTURE_TEXTURE,
    API_PICTURE_FIELD,
    API_PICTURE_KIND_COUNT
};

enum api_picture_format { API_PICTURE_SVG = 0, API_PICTURE_PNG, API_PICTURE_FORMAT_COUNT };

/* The quantity the uv and grid pictures colour faces by. */
enum api_picture_color {
    API_PICTURE_COLOR_AUTO = 0, /* uv: beta for the clamped scheme with beta > 0
                                   (the only one with beta_eff < beta), else
                                   stretch; grid: none */
    API_PICTURE_COLOR_BETA,     /* mean over the face's interior vertices of
                                   beta_eff / beta (linear scale) */
    API_PICTURE_COLOR_STRETCH,  /* per-face L2 stretch [S01], area-normalized
                                   as core/distortion.c (log scale) */
    API_PICTURE_COLOR_AREA,     /* per-face area ratio (UV share / 3D share),
                                   as core/distortion.c (log scale) */
    API_PICTURE_COLOR_NONE,     /* one neutral fill */
    API_PICTURE_COLOR_COUNT
};

/* Everything borrowed; nothing is kept after the call. */
struct api_picture_input {
    const struct ap_mesh *mesh;
    const double *uv;           /* 2*nv */
    const double *beta_eff;     /* nv (NaN on the boundary), or NULL */
    const struct ap_grid *grid; /* NULL or rows == 0: no grid */
    const double *directions;   /* 3*nf, one vector per face, or NULL */
    const int *ear_faces;       /* n_ears ids, ascending (ap_validity), or NULL */
    int n_ears;
    const int *corners; /* the 4 corner vertex ids, or NULL */
    enum ap_scheme scheme;
    double beta;
};

struct api_picture_options {
    enum api_picture_kind kind;
    enum api_picture_format format;
    int size; /* pixels of the longer side, SIZE_MIN..SIZE_MAX */
    enum api_picture_color color;
    bool has_view;  /* texture, field: view[] given, else the default view */
    double view[3]; /* direction from the surface towards the eye */
};

/* What was drawn, and where: the tests and the logs read it. Pixel (i, j)
 * covers [i, i+1) x [j, j+1), y down. */
struct api_picture_report {
    int width, height;
    int faces_vector;             /* faces drawn as polygons (<path> in <g id="faces">) */
    int faces_raster;             /* faces drawn into the raster layer */
    int flipped, degenerate;      /* uv, grid: UV faces by core/validity.c's rule */
    int segments;                 /* field: segments drawn */
    int grid_step;                /* grid: every grid_step-th lattice line is drawn */
    enum api_picture_color color; /* the quantity used (AUTO resolved) */
    double color_lo, color_hi;    /* the colour map's range (the bar's, when drawn); NaN if none */
    /* uv, grid: pixel = (uv_x0 + uv_scale * u, uv_y0 - uv_scale * v) */
    double uv_x0, uv_y0, uv_scale;
    /* texture, field: pixel = (x0 + scale * right.p, y0 - scale * up.p) */
    double view[3], right[3], up[3];
    double x0, y0, scale;
};

/* Sets o to: uv, svg, API_PICTURE_SIZE_DEFAULT, auto colour, default view. */
void api_picture_options_init(struct api_picture_options *o);

/* Borrows the result's arrays (and directions, 3*nf or NULL) into in. */
void api_picture_input_from_result(struct api_picture_input *in, const struct ap_mesh *m,
                                   const struct ap_result *res, const double *directions);

/* Names as the CLI and the query string spell them: "uv", "grid", "texture",
 * "field"; "svg", "png"; "auto", "beta", "stretch", "area", "none". The two
 * tables, NULL-terminated, in enum order (the parameter table's choices). */
extern const char *const api_picture_kind_names[API_PICTURE_KIND_COUNT + 1];
extern const char *const api_picture_color_names[API_PICTURE_COLOR_COUNT + 1];
const char *api_picture_kind_name(enum api_picture_kind k);
bool api_picture_kind_from_name(const char *name, enum api_picture_kind *out);
const char *api_picture_color_name(enum api_picture_color c);
bool api_picture_color_from_name(const char *name, enum api_picture_color *out);
const char *api_picture_format_mime(enum api_picture_format f); /* "image/svg+xml" */
/* "x,y,z" (three finite numbers, not all zero) into v. */
bool api_picture_view_parse(const char *text, double v[3]);

/* The default view of the texture and field pictures: the unit d maximising
 * the projected area sum_f A_f |n_f . d| (the least area foreshortening),
 * signed so that sum_f A_f n_f . d >= 0. False when the mesh has no area. */
bool api_picture_default_view(const struct ap_mesh *m, double d[3]);

/* Draws the picture opt asks for into out (appended; on failure out may hold
 * a partial picture the caller discards). rep (may be NULL) says what was
 * drawn. Errors: API_CODE_BAD_PARAMETER for an option out of range or a
 * picture the input cannot give (grid without a grid, field without
 * directions, color=beta without an anisotropic scheme and beta > 0);
 * API_CODE_CORE with AP_EEMPTY, AP_EINDEX or AP_ENONFINITE for an input that
 * has nothing to draw or is malformed, AP_ENOMEM when memory runs out. */
bool api_picture_render(const struct api_picture_input *in, const struct api_picture_options *opt,
                        struct api_buf *out, struct api_picture_report *rep, struct api_error *err);

#endif

/*
 * picture_internal.h -- the parts the picture files share (not a public API).
 *
 * A picture is built in two steps: a kind (picture_uv.c, picture_grid.c,
 * picture_surface.c with picture_texture.c / picture_field.c) fills a scene,
 * a display list of primitives in pixel coordinates, y down; then an emitter
 * writes the scene as PNG (picture_png.c, cairo) or SVG (picture_svg.c).
 * Faces under API_PICTURE_SUBPIXEL pixels go to a coverage raster instead
 * (picture_coverage.c), drawn as one image primitive.
 */
#ifndef API_PICTURE_INTERNAL_H
#define API_PICTURE_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "api/picture.h"

/* ------------------------------------------------------------ colours */

struct pic_rgb {
    unsigned char r, g, b;
};

#define PIC_VIRIDIS_STOPS 11
extern const struct pic_rgb pic_viridis_stops[PIC_VIRIDIS_STOPS];
/* The colour map at t in [0, 1] (clamped), piecewise linear between stops. */
struct pic_rgb pic_viridis(double t);

extern const struct pic_rgb PIC_FLIPPED; /* red: no viridis colour is near it */
extern const struct pic_rgb PIC_NODATA;  /* grey: a face without a value */
extern const struct pic_rgb PIC_NEUTRAL; /* color=none */
extern const struct pic_rgb PIC_INK;     /* text, boundary */
extern const struct pic_rgb PIC_WHITE;
extern const struct pic_rgb PIC_LATTICE; /* the grid's lines */

/* How values map to [0, 1]: linear, or linear in log10. */
struct pic_scale {
    double lo, hi;
    bool log;
};
/* Fits lo, hi to the finite (and, for log, positive) values among val[i]
 * with use[i] true (use may be NULL). False when there is none. */
bool pic_scale_fit(const double *val, const unsigned char *use, size_t n, bool log,
                   struct pic_scale *s);
double pic_scale_t(const struct pic_scale *s, double x);     /* NaN x -> NaN */
double pic_scale_value(const struct pic_scale *s, double t); /* the inverse */

/* The checkerboard's two colours, shaded (shade in [0, 1]). */
struct pic_rgb pic_checker_rgb(bool dark, double shade);
struct pic_rgb pic_shaded(struct pic_rgb c, double shade);

/* -------------------------------------------------------------- scene */

enum pic_op {
    PIC_OP_GROUP,    /* begin a named group (SVG <g id=...>) */
    PIC_OP_END,      /* end it */
    PIC_OP_FACE,     /* solid triangle x[3], y[3], fill */
    PIC_OP_TEXFACE,  /* triangle with the checkerboard through u[3], v[3], shade level */
    PIC_OP_SEGMENTS, /* count segments (x0 y0 x1 y1 in pts[first..]), line, alpha, width */
    PIC_OP_DOT,      /* circle at x[0], y[0], radius width; filled or not; outline */
    PIC_OP_RECT,     /* x[0], y[0], w x[1], h y[1], fill */
    PIC_OP_RAMP,     /* the colour map in a rect: t = 0 at the bottom, 1 at the top */
    PIC_OP_TEXT,     /* baseline x[0], y[0], size width, anchor, fill, halo */
    PIC_OP_IMAGE     /* the scene's raster layer, at (0, 0) */
};

enum pic_anchor { PIC_ANCHOR_START, PIC_ANCHOR_MIDDLE, PIC_ANCHOR_END };

#define PIC_SHADE_LEVELS 64

struct pic_prim {
    unsigned char op;
    unsigned char level;  /* TEXFACE: shade level, 0..PIC_SHADE_LEVELS-1 */
    unsigned char anchor; /* TEXT */
    unsigned char flag;   /* TEXT: white halo; DOT: filled */
    struct pic_rgb fill, line;
    float width, alpha;
    float x[3], y[3];
    double u[3], v[3];   /* double: a squeezed face's UV triangle can be 1e-6 wide */
    size_t first, count; /* SEGMENTS: into pts (4 floats each); TEXT, GROUP: into str */
};

struct pic_scene {
    int width, height;
    struct pic_prim *prim;
    size_t n, cap;
    float *pts;
    size_t npts, cap_pts;
    char *str;
    size_t nstr, cap_str;
    size_t seg_mark;          /* pic_scene_segments_begin() */
    uint32_t *raster;         /* width*height premultiplied ARGB32, or NULL */
    double texels_per_square; /* PNG checker texture resolution */
    bool failed;              /* an allocation failed: the scene is partial */
};

void pic_scene_init(struct pic_scene *s, int width, int height);
void pic_scene_free(struct pic_scene *s);
void pic_scene_group(struct pic_scene *s, const char *id);
void pic_scene_end(struct pic_scene *s);
void pic_scene_face(struct pic_scene *s, const float x[3], const float y[3], struct pic_rgb c);
void pic_scene_texface(struct pic_scene *s, const float x[3], const float y[3], const double u[3],
                       const double v[3], int level);
/* The affine map of a TEXFACE from UV to pixels, x = m0 u + m2 v + m4,
 * y = m1 u + m3 v + m5 (SVG's matrix(), cairo's xx yx xy yy x0 y0). False
 * when the UV or the screen triangle is degenerate: then draw it plain, in
 * pic_texface_plain(), the colour of the square at its UV centroid. */
bool pic_texface_matrix(const struct pic_prim *p, double m[6]);
struct pic_rgb pic_texface_plain(const struct pic_prim *p);
void pic_scene_segments_begin(struct pic_scene *s);
void pic_scene_segment(struct pic_scene *s, double x0, double y0, double x1, double y1);
/* Ends the batch begun last; returns the number of segments in it. */
size_t pic_scene_segments_end(struct pic_scene *s, struct pic_rgb c, double alpha, double width);
void pic_scene_dot(struct pic_scene *s, double x, double y, double r, bool filled,
                   struct pic_rgb fill, struct pic_rgb line, double line_width);
void pic_scene_rect(struct pic_scene *s, double x, double y, double w, double h, struct pic_rgb c);
void pic_scene_ramp(struct pic_scene *s, double x, double y, double w, double h);
void pic_scene_text(struct pic_scene *s, double x, double y, double size, enum pic_anchor a,
                    struct pic_rgb c, bool halo, const char *text);
void pic_scene_image(struct pic_scene *s);
const char *pic_scene_string(const struct pic_scene *s, const struct pic_prim *p);

/* Emitters: append the scene to out. */
bool pic_emit_png(const struct pic_scene *s, struct api_buf *out, struct api_error *err);
bool pic_emit_svg(const struct pic_scene *s, struct api_buf *out, struct api_error *err);
/* PNG bytes of a premultiplied ARGB32 image (the SVG embeds the raster so). */
bool pic_png_encode_argb(const uint32_t *px, int w, int h, struct api_buf *out,
                         struct api_error *err);

/* ------------------------------------------------------ coverage raster */

/* Exact-area accumulation of small triangles into pixels: each pixel keeps
 * the area-weighted sum of the colours that cover it and the covered area.
 * With depth, only faces within band of the nearest face over a pixel count
 * (two passes: pic_coverage_depth over every face, then pic_coverage_add). */
struct pic_coverage {
    int w, h;
    float *acc;  /* 4 per pixel: r, g, b sums (0..1 colour x area), area */
    float *zmax; /* per pixel, or NULL without depth */
    float band;
};

int pic_coverage_init(struct pic_coverage *c, int w, int h, bool depth, double band);
void pic_coverage_free(struct pic_coverage *c);
void pic_coverage_depth(struct pic_coverage *c, const float x[3], const float y[3], float z);
void pic_coverage_add(struct pic_coverage *c, const float x[3], const float y[3], float z,
                      struct pic_rgb col);
/* A new premultiplied ARGB32 image (alpha = min(1, area)), or NULL. */
uint32_t *pic_coverage_resolve(const struct pic_coverage *c);

/* --------------------------------------------------------- mesh helpers */

/* Min and max of a face's three screen coordinates (ternaries: fmin and
 * fmax are calls, and these run for every face). */
static inline float pic_min3(const float v[3])
{
    float m = v[0] < v[1] ? v[0] : v[1];
    return m < v[2] ? m : v[2];
}

static inline float pic_max3(const float v[3])
{
    float m = v[0] > v[1] ? v[0] : v[1];
    return m > v[2] ? m : v[2];
}

/* n = (p1 - p0) x (p2 - p0) for face f: twice its area along its normal. */
void pic_face_cross(const struct ap_mesh *m, int f, double n[3]);

enum pic_face_class { PIC_FACE_OK = 0, PIC_FACE_FLIPPED, PIC_FACE_DEGENERATE, PIC_FACE_EAR };

/* cls[f] for every face, by core/validity.c's rule (tau = 1e-10/F); counts. */
void pic_classify_faces(const struct api_picture_input *in, unsigned char *cls, int *flipped,
                        int *degenerate);
/* val[f]: the quantity c on face f, NaN where it is undefined. */
void pic_face_values(const struct api_picture_input *in, enum api_picture_color c, double *val);
/* Whether c is drawn on a log scale, and its colour bar title. */
bool pic_color_is_log(enum api_picture_color c);
const char *pic_color_title(enum api_picture_color c);

/* Boundary edges (used by one face) and, when want_all, all edges once, as
 * vertex pairs. Returns 0, or -1 when out of memory (e then holds nothing). */
struct pic_edges {
    int n_boundary, n_all;
    int *boundary; /* 2 * n_boundary */
    int *all;      /* 2 * n_all, or NULL */
};
int pic_edges_find(const struct ap_mesh *m, bool want_all, struct pic_edges *e);
void pic_edges_free(struct pic_edges *e);

/* Mean 3D length of the faces' edges (each face's three; on big meshes over
 * an even sample of faces). */
double pic_mean_edge_length(const struct ap_mesh *m);

/* ------------------------------------------------------------- 3D view */

/* api_picture_default_view() with the reason of a failure: 0, -1 out of
 * memory, -2 the mesh has no area. */
int pic_default_view(const struct ap_mesh *m, double d[3]);

struct pic_view {
    double eye[3], right[3], up[3]; /* orthonormal, right x up = eye */
    double scale, x0, y0;           /* pixel = (x0 + scale r.p, y0 - scale u.p) */
    int width, height;
};

/* Frames the mesh seen from eye (unit) in a picture of size pixels along
 * its longer side. False (err set) when it projects to a point. */
bool pic_view_fit(const struct ap_mesh *m, const double eye[3], int size, struct pic_view *v,
                  struct api_error *err);
void pic_view_project(const struct pic_view *v, const double p[3], float *x, float *y);

/* Point-sampled nearest-face buffer: per pixel the largest depth (towards
 * the eye) and its face, -1 where no face is. */
struct pic_zbuffer {
    int w, h;
    float *depth;
    int *face;
};
int pic_zbuffer_init(struct pic_zbuffer *z, int w, int h);
void pic_zbuffer_free(struct pic_zbuffer *z);
/* Depths z[3] at the corners, interpolated; a face that covers no pixel
 * centre is written at its centroid's pixel. */
void pic_zbuffer_face(struct pic_zbuffer *z, const float x[3], const float y[3], const float d[3],
                      int face);

/* ------------------------------------------------------------ pictures */

/* Shared by every kind: validated input and options, the report, the scene
 * (allocated by the kind once it knows the picture's size). */
struct pic_job {
    const struct api_picture_input *in;
    const struct api_picture_options *opt;
    struct api_picture_report *rep;
    struct pic_scene *scene;
};

bool pic_draw_uv(struct pic_job *job, struct api_error *err);
bool pic_draw_grid(struct pic_job *job, struct api_error *err);
bool pic_draw_texture(struct pic_job *job, struct api_error *err);
bool pic_draw_field(struct pic_job *job, struct api_error *err);

/* The UV layout shared by uv and grid: faces coloured by color, the
 * wireframe, the lattice of grid (NULL for none), the boundary, corners,
 * markers and the panel (colour bar and legend), in that order. */
bool pic_draw_layout(struct pic_job *job, enum api_picture_color color, const struct ap_grid *grid,
                     struct api_error *err);
/* The grid's lattice over the layout: every step-th line (step chosen so
 * lines are at least 4 px apart); returns step. */
int pic_draw_lattice(struct pic_scene *s, const struct ap_grid *g,
                     const struct api_picture_report *rep, int size);

/* The colour bar and legend panel at the right of the layout. */
struct pic_panel {
    double x, y, w, h, font;
};
/* Draws the bar (when scale is non-NULL) and returns the y where the legend
 * starts. */
double pic_draw_colorbar(struct pic_scene *s, const struct pic_panel *p,
                         const struct pic_scale *scale, enum api_picture_color color);
enum pic_swatch { PIC_SWATCH_NONE, PIC_SWATCH_FILL, PIC_SWATCH_RING, PIC_SWATCH_LINE };
/* One legend line with a swatch; returns the next line's y. */
double pic_draw_legend_line(struct pic_scene *s, const struct pic_panel *p, double y,
                            enum pic_swatch kind, struct pic_rgb c, const char *text);

/* Markers: a red dot over a flipped face too small to see, a white ring
 * with a dark edge over a degenerate one. */
void pic_marker_flipped(struct pic_scene *s, double x, double y, double r);
void pic_marker_degenerate(struct pic_scene *s, double x, double y, double r);

/* The shaded surface shared by texture and field: faces painted back to
 * front (vector) or into the raster (small), textured or plain. Fills view
 * and, when zb is non-NULL, the nearest-face buffer. */
bool pic_draw_surface(struct pic_job *job, bool textured, struct pic_view *view,
                      struct pic_zbuffer *zb, struct api_error *err);

/* Sets err to out-of-memory (API_CODE_CORE, AP_ENOMEM) naming what; false. */
bool pic_fail_nomem(struct api_error *err, const char *what);

#endif

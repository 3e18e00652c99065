/*
 * picture_grid.c -- the remeshed grid over the UV layout.
 *
 * The grid samples the map at u = i/(cols-1), v = j/(rows-1) [N] "Remeshed
 * grid", so in the UV plane its lines are a regular lattice; drawn over the
 * layout's triangles they show which triangles each sample falls in, where
 * the grid is dense on the surface (large UV triangles: few samples per
 * triangle) and where it is sparse. A lattice finer than 4 px would be a grey
 * wash: then only every step-th line is drawn (and the last), and the legend
 * says "1/step".
 */
#include <math.h>

#include "api/picture_internal.h"

#define LATTICE_MIN_PX 4.0

int pic_draw_lattice(struct pic_scene *s, const struct ap_grid *g,
                     const struct api_picture_report *rep, int size)
{
    double du = rep->uv_scale / (g->cols - 1), dv = rep->uv_scale / (g->rows - 1);
    int step = (int)ceil(LATTICE_MIN_PX / fmin(du, dv));
    if (step < 1)
        step = 1;
    double x0 = rep->uv_x0, y0 = rep->uv_y0, k = rep->uv_scale;
    pic_scene_group(s, "grid");
    pic_scene_segments_begin(s);
    for (int i = 0; i < g->cols; i++) {
        if (i % step != 0 && i != g->cols - 1)
            continue;
        double x = x0 + k * i / (g->cols - 1);
        pic_scene_segment(s, x, y0, x, y0 - k);
    }
    for (int j = 0; j < g->rows; j++) {
        if (j % step != 0 && j != g->rows - 1)
            continue;
        double y = y0 - k * j / (g->rows - 1);
        pic_scene_segment(s, x0, y, x0 + k, y);
    }
    pic_scene_segments_end(s, PIC_LATTICE, 0.9, fmax(0.8, size / 640.0));
    pic_scene_end(s);
    return step;
}

bool pic_draw_grid(struct pic_job *job, struct api_error *err)
{
    return pic_draw_layout(job, job->rep->color, job->in->grid, err);
}

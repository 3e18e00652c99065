/*
 * picture_colorbar.c -- the panel at the right of the UV pictures: the
 * colour bar with its range, and the legend lines; and the two markers.
 *
 * The bar is the colour map itself (a gradient through the viridis stops,
 * t = 0 at the bottom) with three labels printed "%.4g": the range's low end
 * at the bottom, its high end at the top, and the value at t = 0.5 between
 * (the geometric mean on a log scale). Its <g id="colorbar"> holds only those
 * three <text>s, so a reader can take the range from it; the quantity's name
 * is in the legend group.
 */
#include <stdio.h>

#include "api/picture_internal.h"

static void label(struct pic_scene *s, const struct pic_panel *p, double x, double y, double v)
{
    char t[32];
    snprintf(t, sizeof t, "%.4g", v);
    pic_scene_text(s, x, y + 0.35 * p->font, 0.9 * p->font, PIC_ANCHOR_START, PIC_INK, false, t);
}

double pic_draw_colorbar(struct pic_scene *s, const struct pic_panel *p,
                         const struct pic_scale *scale, enum api_picture_color color)
{
    double f = p->font, y = p->y + f;
    if (!scale)
        return y;
    char title[64];
    snprintf(title, sizeof title, "%s%s", pic_color_title(color), scale->log ? " (log)" : "");
    pic_scene_group(s, "legend");
    pic_scene_text(s, p->x, y, f, PIC_ANCHOR_START, PIC_INK, false, title);
    pic_scene_end(s);
    double bx = p->x, by = y + 0.8 * f, bw = 1.3 * f, bh = 0.5 * p->h;
    pic_scene_group(s, "colorbar");
    pic_scene_ramp(s, bx, by, bw, bh);
    pic_scene_segments_begin(s);
    pic_scene_segment(s, bx, by, bx + bw, by);
    pic_scene_segment(s, bx + bw, by, bx + bw, by + bh);
    pic_scene_segment(s, bx + bw, by + bh, bx, by + bh);
    pic_scene_segment(s, bx, by + bh, bx, by);
    for (int k = 0; k < 3; k++) /* ticks at t = 1, 0.5, 0 */
        pic_scene_segment(s, bx + bw, by + k * bh / 2, bx + bw + 0.3 * f, by + k * bh / 2);
    pic_scene_segments_end(s, PIC_INK, 1, 1);
    double lx = bx + bw + 0.5 * f;
    label(s, p, lx, by, scale->hi);
    label(s, p, lx, by + bh / 2, pic_scale_value(scale, 0.5));
    label(s, p, lx, by + bh, scale->lo);
    pic_scene_end(s);
    return by + bh + 2.0 * f;
}

double pic_draw_legend_line(struct pic_scene *s, const struct pic_panel *p, double y,
                            enum pic_swatch kind, struct pic_rgb c, const char *text)
{
    double f = p->font, cx = p->x + 0.45 * f, cy = y - 0.35 * f;
    switch (kind) {
    case PIC_SWATCH_FILL:
        pic_scene_rect(s, p->x, y - 0.75 * f, 0.9 * f, 0.8 * f, c);
        break;
    case PIC_SWATCH_RING:
        pic_marker_degenerate(s, cx, cy, 0.3 * f);
        break;
    case PIC_SWATCH_LINE:
        pic_scene_segments_begin(s);
        pic_scene_segment(s, p->x, cy, p->x + 0.9 * f, cy);
        pic_scene_segments_end(s, c, 1, 1.5);
        break;
    case PIC_SWATCH_NONE:
        break;
    }
    double tx = kind == PIC_SWATCH_NONE ? p->x : p->x + 1.3 * f;
    pic_scene_text(s, tx, y, 0.85 * f, PIC_ANCHOR_START, PIC_INK, false, text);
    return y + 1.5 * f;
}

void pic_marker_flipped(struct pic_scene *s, double x, double y, double r)
{
    pic_scene_dot(s, x, y, r, true, PIC_FLIPPED, PIC_INK, 0.8);
}

void pic_marker_degenerate(struct pic_scene *s, double x, double y, double r)
{
    pic_scene_dot(s, x, y, r, false, PIC_WHITE, PIC_INK, 2.6);
    pic_scene_dot(s, x, y, r, false, PIC_WHITE, PIC_WHITE, 1.2);
}

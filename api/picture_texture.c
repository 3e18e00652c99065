/*
 * picture_texture.c -- the classic parameterization picture: the surface
 * with a checkerboard mapped through the UVs (API_PICTURE_CHECKER squares per
 * unit of u and of v), seen from the view direction, flat-shaded, painted
 * back to front (picture_surface.c). Even squares on the surface mean a map
 * that keeps angles and areas; stretched or sheared squares show where it
 * does not, and a mirrored square a flipped face.
 */
#include "api/picture_internal.h"

bool pic_draw_texture(struct pic_job *job, struct api_error *err)
{
    struct pic_view view;
    return pic_draw_surface(job, true, &view, NULL, err);
}

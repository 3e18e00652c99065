/*
 * picture_colormap.c -- the colours of the pictures and how values map to
 * them.
 *
 * [V] S. van der Walt, N. Smith, "viridis", the matplotlib colour map (CC0),
 *     designed to be perceptually uniform, readable in grey and by colour-blind
 *     readers. The table below is its value at t = 0, 0.1, ..., 1 (the
 *     hexadecimal stops published with it); between stops we interpolate
 *     linearly in sRGB, which stays within a few units of the full table.
 *
 * Flipped faces are red (220, 20, 30): viridis runs purple, blue, green,
 * yellow and has no colour with r > 0.8 and g < 0.3, so a red pixel means a
 * flipped face (the tests rely on it).
 *
 * pic_scale: t = (x - lo) / (hi - lo), or the same on log10 x for the
 * quantities spanning decades (stretch, area ratio). A range of one value
 * (lo == hi) maps everything to t = 0.5.
 */
#include <math.h>

#include "api/picture_internal.h"

const struct pic_rgb pic_viridis_stops[PIC_VIRIDIS_STOPS] = {
    {0x44, 0x01, 0x54}, {0x48, 0x24, 0x75}, {0x41, 0x44, 0x87}, {0x35, 0x5f, 0x8d},
    {0x2a, 0x78, 0x8e}, {0x21, 0x91, 0x8c}, {0x22, 0xa8, 0x84}, {0x44, 0xbf, 0x70},
    {0x7a, 0xd1, 0x51}, {0xbd, 0xdf, 0x26}, {0xfd, 0xe7, 0x25},
};

const struct pic_rgb PIC_FLIPPED = {220, 20, 30};
const struct pic_rgb PIC_NODATA = {190, 190, 190};
const struct pic_rgb PIC_NEUTRAL = {214, 221, 232};
const struct pic_rgb PIC_INK = {25, 25, 30};
const struct pic_rgb PIC_WHITE = {255, 255, 255};
const struct pic_rgb PIC_LATTICE = {200, 70, 0};

/* (rounding by + 0.5: the values are in [0, 255], and lround is a call) */
static unsigned char mix(unsigned char a, unsigned char b, double w)
{
    return (unsigned char)(a + (b - a) * w + 0.5);
}

struct pic_rgb pic_viridis(double t)
{
    if (!(t > 0.0))
        t = 0.0; /* NaN too: callers colour NaN themselves */
    if (t > 1.0)
        t = 1.0;
    double x = t * (PIC_VIRIDIS_STOPS - 1);
    int i = (int)x;
    if (i >= PIC_VIRIDIS_STOPS - 1)
        return pic_viridis_stops[PIC_VIRIDIS_STOPS - 1];
    double w = x - i;
    const struct pic_rgb a = pic_viridis_stops[i], b = pic_viridis_stops[i + 1];
    return (struct pic_rgb){mix(a.r, b.r, w), mix(a.g, b.g, w), mix(a.b, b.b, w)};
}

struct pic_rgb pic_shaded(struct pic_rgb c, double shade)
{
    if (!(shade > 0.0))
        shade = 0.0;
    if (shade > 1.0)
        shade = 1.0;
    return (struct pic_rgb){(unsigned char)(c.r * shade + 0.5), (unsigned char)(c.g * shade + 0.5),
                            (unsigned char)(c.b * shade + 0.5)};
}

struct pic_rgb pic_checker_rgb(bool dark, double shade)
{
    static const struct pic_rgb light_sq = {250, 246, 236}, dark_sq = {46, 84, 150};
    return pic_shaded(dark ? dark_sq : light_sq, shade);
}

static bool usable(double x, bool log)
{
    return isfinite(x) && (!log || x > 0.0);
}

bool pic_scale_fit(const double *val, const unsigned char *use, size_t n, bool log,
                   struct pic_scale *s)
{
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        if ((use && !use[i]) || !usable(val[i], log))
            continue;
        lo = fmin(lo, val[i]);
        hi = fmax(hi, val[i]);
    }
    s->lo = lo;
    s->hi = hi;
    s->log = log;
    return lo <= hi;
}

double pic_scale_t(const struct pic_scale *s, double x)
{
    if (!usable(x, s->log))
        return NAN;
    double a = s->lo, b = s->hi;
    if (s->log) {
        a = log10(a);
        b = log10(b);
        x = log10(x);
    }
    if (!(b > a))
        return 0.5;
    double t = (x - a) / (b - a);
    return t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t;
}

double pic_scale_value(const struct pic_scale *s, double t)
{
    if (!s->log)
        return s->lo + (s->hi - s->lo) * t;
    return pow(10.0, log10(s->lo) + (log10(s->hi) - log10(s->lo)) * t);
}

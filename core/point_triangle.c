/*
 * point_triangle.c -- the exact closest point of a 3D triangle to a point.
 *
 * [E05] C. Ericson, "Real-Time Collision Detection" (2005), §5.1.5.
 *
 * Not Ericson's single Voronoi-region walk: it divides by sums of dot
 * products that vanish on zero-area triangles. Instead: if the orthogonal
 * projection of p onto the face plane lies inside the triangle (three edge
 * orientation tests against the face normal n = (b-a)x(c-a)), that projection
 * is the answer; otherwise the closest point lies on an edge that has the
 * projection on its outer side (one or two of them), and each edge's
 * closest point is a clamped projection that needs no division by an area.
 * With a bound, a face whose plane is already farther is skipped at once
 * (the plane distance is a lower bound). A face whose |n|^2 is below DEGENERATE * |b-a|^2 |c-a|^2 (a corner under
 * ~1e-12 rad, or an edge of length zero) has no trustworthy plane: edges only.
 */
#include "core/point_triangle.h"

#include <math.h>
#include <stdbool.h>
#include <string.h>

#define DEGENERATE 1e-24

static void sub(const double *a, const double *b, double *d)
{
    d[0] = a[0] - b[0];
    d[1] = a[1] - b[1];
    d[2] = a[2] - b[2];
}

static double dot(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross(const double *a, const double *b, double *c)
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* Closest point of segment [a, b] to p; a zero-length segment is its point. */
static double point_segment_d2(const double *p, const double *a, const double *b, double *q)
{
    double ab[3], ap[3], d[3];
    sub(b, a, ab);
    sub(p, a, ap);
    double len2 = dot(ab, ab), t = 0.0;
    if (len2 > 0.0) {
        t = dot(ap, ab) / len2;
        t = t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t;
    }
    for (int k = 0; k < 3; k++)
        q[k] = a[k] + t * ab[k];
    sub(p, q, d);
    return dot(d, d);
}

/* Is the projection of p on the plane on the inner side of edge (u, v)? */
static int inside_edge(const double *p, const double *u, const double *v, const double *n)
{
    double uv[3], up[3], c[3];
    sub(v, u, uv);
    sub(p, u, up);
    cross(uv, up, c);
    return dot(c, n) >= 0.0;
}

double ap_point_triangle_d2_below(const double p[3], const double a[3], const double b[3],
                                  const double c[3], double bound, double q[3])
{
    double ab[3], ac[3], n[3], ap[3], tmp[3];
    sub(b, a, ab);
    sub(c, a, ac);
    cross(ab, ac, n);
    sub(p, a, ap);
    double nn = dot(n, n), an = dot(ap, n);
    bool planar = nn > DEGENERATE * dot(ab, ab) * dot(ac, ac);
    if (planar && an * an >= bound * nn) /* the plane is no nearer than the bound */
        return INFINITY;
    const double *edge[3][2] = {{a, b}, {b, c}, {c, a}};
    bool outside[3] = {true, true, true};
    if (planar) {
        for (int e = 0; e < 3; e++)
            outside[e] = !inside_edge(p, edge[e][0], edge[e][1], n);
        if (!outside[0] && !outside[1] && !outside[2]) {
            double s = an / nn;
            if (q)
                for (int k = 0; k < 3; k++)
                    q[k] = p[k] - s * n[k];
            return s * an;
        }
    }
    /* the nearest point of a convex polygon to an outside point lies on an
     * edge that has the point on its outer side: only those are tried */
    double best[3] = {a[0], a[1], a[2]}, d2 = INFINITY;
    for (int e = 0; e < 3; e++) {
        if (!outside[e])
            continue;
        double e2 = point_segment_d2(p, edge[e][0], edge[e][1], tmp);
        if (e2 < d2) {
            d2 = e2;
            memcpy(best, tmp, sizeof tmp);
        }
    }
    if (q)
        memcpy(q, best, sizeof best);
    return d2;
}

double ap_point_triangle_d2(const double p[3], const double a[3], const double b[3],
                            const double c[3], double q[3])
{
    return ap_point_triangle_d2_below(p, a, b, c, INFINITY, q);
}

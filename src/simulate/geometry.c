/* feedcov: particle shapes and exact overlap tests for the simulator. GPL-3.0-or-later.
 *
 * Overlap means that the interiors intersect (positive area); touching and other
 * measure-zero contacts count as disjoint, which changes no probability. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "shape_impl.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* ---- construction ------------------------------------------------------------------- */

static double cross3(const double *o, const double *a, const double *b)
{
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

/* Shoelace area (signed, counter-clockwise positive) and centroid. */
static double poly_area_centroid(size_t n, const double *v, double *cx, double *cy)
{
    double a = 0.0, x = 0.0, y = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double *p = v + 2 * i, *q = v + 2 * ((i + 1) % n);
        double w = p[0] * q[1] - q[0] * p[1];
        a += w;
        x += (p[0] + q[0]) * w;
        y += (p[1] + q[1]) * w;
    }
    a *= 0.5;
    if (cx)
        *cx = a != 0.0 ? x / (6.0 * a) : 0.0;
    if (cy)
        *cy = a != 0.0 ? y / (6.0 * a) : 0.0;
    return a;
}

static double poly_perimeter(size_t n, const double *v)
{
    double p = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double *a = v + 2 * i, *b = v + 2 * ((i + 1) % n);
        p += hypot(b[0] - a[0], b[1] - a[1]);
    }
    return p;
}

static int cmp_xy(const void *pa, const void *pb)
{
    const double *a = pa, *b = pb;
    if (a[0] != b[0])
        return a[0] < b[0] ? -1 : 1;
    if (a[1] != b[1])
        return a[1] < b[1] ? -1 : 1;
    return 0;
}

/* Andrew's monotone chain: the hull of n points into h (capacity 2n + 2 points),
 * counter-clockwise without collinear points; returns the number of hull vertices. */
static size_t convex_hull(size_t n, const double *v, double *h)
{
    double *p = malloc(2 * n * sizeof *p);
    if (!p)
        return 0;
    memcpy(p, v, 2 * n * sizeof *p);
    qsort(p, n, 2 * sizeof(double), cmp_xy);
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        while (k >= 2 && cross3(h + 2 * (k - 2), h + 2 * (k - 1), p + 2 * i) <= 0.0)
            k--;
        h[2 * k] = p[2 * i];
        h[2 * k + 1] = p[2 * i + 1];
        k++;
    }
    for (size_t i = n - 1, t = k + 1; i-- > 0;) {
        while (k >= t && cross3(h + 2 * (k - 2), h + 2 * (k - 1), p + 2 * i) <= 0.0)
            k--;
        h[2 * k] = p[2 * i];
        h[2 * k + 1] = p[2 * i + 1];
        k++;
    }
    free(p);
    return k > 1 ? k - 1 : k;
}

/* Do segments p1p2 and q1q2 cross properly (each strictly separates the other's ends)? */
static int seg_cross(const double *p1, const double *p2, const double *q1, const double *q2)
{
    double d1 = cross3(p1, p2, q1), d2 = cross3(p1, p2, q2);
    if (!((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)))
        return 0;
    double d3 = cross3(q1, q2, p1), d4 = cross3(q1, q2, p2);
    return (d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0);
}

/* Do segments touch or cross (including collinear overlap)? For the simplicity check. */
static int on_segment(const double *p, const double *q, const double *r)
{
    return fmin(p[0], q[0]) <= r[0] && r[0] <= fmax(p[0], q[0]) && fmin(p[1], q[1]) <= r[1] &&
           r[1] <= fmax(p[1], q[1]);
}

static int seg_touch(const double *p1, const double *p2, const double *q1, const double *q2)
{
    double d1 = cross3(p1, p2, q1), d2 = cross3(p1, p2, q2);
    double d3 = cross3(q1, q2, p1), d4 = cross3(q1, q2, p2);
    if (((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) &&
        ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)))
        return 1;
    return (d1 == 0.0 && on_segment(p1, p2, q1)) || (d2 == 0.0 && on_segment(p1, p2, q2)) ||
           (d3 == 0.0 && on_segment(q1, q2, p1)) || (d4 == 0.0 && on_segment(q1, q2, p2));
}

/* Point in polygon (crossing number; points on the boundary may go either way). */
static int point_in_poly(size_t n, const double *v, double x, double y)
{
    int in = 0;
    for (size_t i = 0, j = n - 1; i < n; j = i++) {
        double xi = v[2 * i], yi = v[2 * i + 1], xj = v[2 * j], yj = v[2 * j + 1];
        if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi)
            in = !in;
    }
    return in;
}

/* Squared distance from (x, y) to segment ab. */
static double seg_dist2(const double *a, const double *b, double x, double y)
{
    double ex = b[0] - a[0], ey = b[1] - a[1];
    double px = x - a[0], py = y - a[1];
    double l2 = ex * ex + ey * ey;
    double t = l2 > 0.0 ? (px * ex + py * ey) / l2 : 0.0;
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    double dx = px - t * ex, dy = py - t * ey;
    return dx * dx + dy * dy;
}

static fc_shape *shape_alloc(size_t n)
{
    fc_shape *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    if (n) {
        s->v = malloc(2 * n * sizeof(double));
        s->nrm = malloc(2 * n * sizeof(double));
        s->off = malloc(n * sizeof(double));
        if (!s->v || !s->nrm || !s->off) {
            fc_shape_free(s);
            return NULL;
        }
    }
    s->n = n;
    return s;
}

void fc_shape_free(fc_shape *s)
{
    if (!s)
        return;
    free(s->v);
    free(s->nrm);
    free(s->off);
    free(s);
}

/* Removes repeated and collinear vertices of a closed outline in place; returns the new
 * count. */
static size_t clean_outline(size_t n, double *v)
{
    int changed = 1;
    while (changed && n >= 3) {
        changed = 0;
        for (size_t i = 0; i < n && n >= 3; i++) {
            size_t ip = (i + n - 1) % n, in = (i + 1) % n;
            double *a = v + 2 * ip, *b = v + 2 * i, *c = v + 2 * in;
            int same = b[0] == a[0] && b[1] == a[1];
            if (same || cross3(a, b, c) == 0.0) {
                memmove(v + 2 * i, v + 2 * (i + 1), 2 * (n - i - 1) * sizeof *v);
                n--;
                changed = 1;
            }
        }
    }
    return n;
}

/* Fills normals, offsets, perimeter, radii and convexity of a counter-clockwise polygon
 * whose centroid is at the origin. */
static void finish_polygon(fc_shape *s)
{
    size_t n = s->n;
    s->convex = 1;
    s->rmax = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double *a = s->v + 2 * i, *b = s->v + 2 * ((i + 1) % n);
        const double *c = s->v + 2 * ((i + 2) % n);
        double ex = b[0] - a[0], ey = b[1] - a[1], l = hypot(ex, ey);
        s->nrm[2 * i] = ey / l;
        s->nrm[2 * i + 1] = -ex / l;
        s->off[i] = s->nrm[2 * i] * a[0] + s->nrm[2 * i + 1] * a[1];
        if (cross3(a, b, c) <= 0.0)
            s->convex = 0;
        s->rmax = fmax(s->rmax, hypot(a[0], a[1]));
    }
    double x0 = DBL_MAX, x1 = -DBL_MAX, y0 = DBL_MAX, y1 = -DBL_MAX;
    for (size_t i = 0; i < n; i++) {
        x0 = fmin(x0, s->v[2 * i]);
        x1 = fmax(x1, s->v[2 * i]);
        y0 = fmin(y0, s->v[2 * i + 1]);
        y1 = fmax(y1, s->v[2 * i + 1]);
    }
    s->hx = 0.5 * (x1 - x0);
    s->hy = 0.5 * (y1 - y0);
    s->bcx = 0.5 * (x0 + x1);
    s->bcy = 0.5 * (y0 + y1);
    s->area = poly_area_centroid(n, s->v, NULL, NULL);
    s->perimeter = poly_perimeter(n, s->v);
    if (s->convex) {
        s->hull_perimeter = s->perimeter;
    } else {
        double *h = malloc((2 * n + 2) * 2 * sizeof *h);
        size_t hn = h ? convex_hull(n, s->v, h) : 0;
        s->hull_perimeter = hn >= 3 ? poly_perimeter(hn, h) : s->perimeter;
        free(h);
    }
    s->rin = 0.0;
    if (point_in_poly(n, s->v, 0.0, 0.0)) {
        double d2 = DBL_MAX;
        for (size_t i = 0; i < n; i++)
            d2 = fmin(d2, seg_dist2(s->v + 2 * i, s->v + 2 * ((i + 1) % n), 0.0, 0.0));
        s->rin = sqrt(d2);
    }
}

static int bad_size(double x)
{
    return !isfinite(x) || !(x > 0.0);
}

/* Lengths beyond this range would give areas or perimeters that overflow or underflow. */
static int out_of_range(double x)
{
    return !(x >= 1e-100 && x <= 1e100);
}
#define RANGE_MSG "must be within [1e-100, 1e100]"

fc_status fc_shape_rect(double w, double h, fc_shape **out, fc_error *err)
{
    *out = NULL;
    if (bad_size(w) || bad_size(h))
        return fc_error_set(err, FC_EINVAL,
                            "rectangle %gx%g is invalid: width and height must be finite and > 0",
                            w, h);
    if (out_of_range(w) || out_of_range(h))
        return fc_error_set(err, FC_EINVAL,
                            "rectangle %gx%g is invalid: width and height " RANGE_MSG, w, h);
    fc_shape *s = shape_alloc(4);
    if (!s)
        return fc_error_set(err, FC_ENOMEM, "out of memory for a shape");
    double x = 0.5 * w, y = 0.5 * h;
    double v[8] = {-x, -y, x, -y, x, y, -x, y};
    memcpy(s->v, v, sizeof v);
    finish_polygon(s);
    s->area = w * h;
    s->perimeter = s->hull_perimeter = 2.0 * (w + h);
    s->box = 1;
    s->hx = x;
    s->hy = y;
    s->bcx = s->bcy = 0.0;
    *out = s;
    return FC_OK;
}

fc_status fc_shape_disc(double d, fc_shape **out, fc_error *err)
{
    *out = NULL;
    if (bad_size(d))
        return fc_error_set(err, FC_EINVAL,
                            "disc diameter %g is invalid: it must be finite and > 0", d);
    if (out_of_range(d))
        return fc_error_set(err, FC_EINVAL, "disc diameter %g is invalid: it " RANGE_MSG, d);
    fc_shape *s = shape_alloc(0);
    if (!s)
        return fc_error_set(err, FC_ENOMEM, "out of memory for a shape");
    s->disc = 1;
    s->convex = 1;
    s->rmax = s->rin = 0.5 * d;
    s->area = M_PI * s->rmax * s->rmax;
    s->perimeter = s->hull_perimeter = M_PI * d;
    *out = s;
    return FC_OK;
}

fc_status fc_shape_ellipse(double a, double b, size_t nvert, fc_shape **out, fc_error *err)
{
    *out = NULL;
    if (bad_size(a) || bad_size(b))
        return fc_error_set(err, FC_EINVAL,
                            "ellipse %gx%g is invalid: both axes must be finite and > 0", a, b);
    if (out_of_range(a) || out_of_range(b))
        return fc_error_set(err, FC_EINVAL, "ellipse %gx%g is invalid: both axes " RANGE_MSG, a, b);
    if (a == b)
        return fc_shape_disc(a, out, err);
    if (nvert < 8 || nvert > 100000)
        return fc_error_set(err, FC_EINVAL,
                            "ellipse polygon of %zu vertices is invalid: give 8 to 100000", nvert);
    fc_shape *s = shape_alloc(nvert);
    if (!s)
        return fc_error_set(err, FC_ENOMEM, "out of memory for a shape");
    for (size_t i = 0; i < nvert; i++) {
        double t = 2.0 * M_PI * (double)i / (double)nvert;
        s->v[2 * i] = 0.5 * a * cos(t);
        s->v[2 * i + 1] = 0.5 * b * sin(t);
    }
    finish_polygon(s);
    *out = s;
    return FC_OK;
}

fc_status fc_shape_regular(size_t n, double r, fc_shape **out, fc_error *err)
{
    *out = NULL;
    if (n < 3 || n > 100000)
        return fc_error_set(err, FC_EINVAL,
                            "regular polygon of %zu sides is invalid: give 3 to 100000", n);
    if (bad_size(r))
        return fc_error_set(err, FC_EINVAL,
                            "regular polygon circumradius %g is invalid: it must be finite and > 0",
                            r);
    if (out_of_range(r))
        return fc_error_set(err, FC_EINVAL,
                            "regular polygon circumradius %g is invalid: it " RANGE_MSG, r);
    fc_shape *s = shape_alloc(n);
    if (!s)
        return fc_error_set(err, FC_ENOMEM, "out of memory for a shape");
    for (size_t i = 0; i < n; i++) {
        double t = 2.0 * M_PI * (double)i / (double)n;
        s->v[2 * i] = r * cos(t);
        s->v[2 * i + 1] = r * sin(t);
    }
    finish_polygon(s);
    *out = s;
    return FC_OK;
}

fc_status fc_shape_outline(size_t n, const double *xy, int hull, fc_shape **out, fc_error *err)
{
    *out = NULL;
    if (!xy || n < 3)
        return fc_error_set(err, FC_EINVAL, "outline of %zu vertices: at least 3 are needed", n);
    for (size_t i = 0; i < 2 * n; i++)
        if (!isfinite(xy[i]))
            return fc_error_set(err, FC_EINVAL, "outline vertex %zu is not finite", i / 2);
        else if (fabs(xy[i]) > 1e100)
            return fc_error_set(err, FC_EINVAL,
                                "outline vertex %zu is invalid: coordinates must be within "
                                "[-1e100, 1e100]",
                                i / 2);
    double *v = malloc((2 * n + 2) * 2 * sizeof *v);
    if (!v)
        return fc_error_set(err, FC_ENOMEM, "out of memory for an outline of %zu vertices", n);
    size_t m;
    if (hull) {
        m = convex_hull(n, xy, v);
    } else {
        memcpy(v, xy, 2 * n * sizeof *v);
        m = clean_outline(n, v);
    }
    if (m < 3) {
        free(v);
        return fc_error_set(err, FC_EINVAL,
                            "outline is degenerate: fewer than 3 distinct non-collinear vertices");
    }
    double cx, cy, a = poly_area_centroid(m, v, &cx, &cy);
    if (!(fabs(a) > 0.0) || !isfinite(a)) {
        free(v);
        return fc_error_set(err, FC_EINVAL, "outline has zero area");
    }
    if (a < 0.0) { /* make it counter-clockwise */
        for (size_t i = 0, j = m - 1; i < j; i++, j--) {
            double tx = v[2 * i], ty = v[2 * i + 1];
            v[2 * i] = v[2 * j];
            v[2 * i + 1] = v[2 * j + 1];
            v[2 * j] = tx;
            v[2 * j + 1] = ty;
        }
    }
    if (!hull) {
        for (size_t i = 0; i < m; i++)
            for (size_t j = i + 2; j < m; j++) {
                if (i == 0 && j == m - 1)
                    continue; /* adjacent through the closing edge */
                if (seg_touch(v + 2 * i, v + 2 * (i + 1), v + 2 * j, v + 2 * ((j + 1) % m))) {
                    free(v);
                    return fc_error_set(err, FC_EINVAL,
                                        "outline is self-intersecting: edge %zu crosses edge %zu",
                                        i, j);
                }
            }
    }
    fc_shape *s = shape_alloc(m);
    if (!s) {
        free(v);
        return fc_error_set(err, FC_ENOMEM, "out of memory for a shape");
    }
    for (size_t i = 0; i < m; i++) {
        s->v[2 * i] = v[2 * i] - cx;
        s->v[2 * i + 1] = v[2 * i + 1] - cy;
    }
    free(v);
    finish_polygon(s);
    *out = s;
    return FC_OK;
}

double fc_shape_area(const fc_shape *s)
{
    return s->area;
}

double fc_shape_perimeter(const fc_shape *s)
{
    return s->perimeter;
}

double fc_shape_hull_perimeter(const fc_shape *s)
{
    return s->hull_perimeter;
}

double fc_shape_radius(const fc_shape *s)
{
    return s->rmax;
}

int fc_shape_is_convex(const fc_shape *s)
{
    return s->convex;
}

int fc_shape_is_disc(const fc_shape *s, double *radius)
{
    if (s->disc && radius)
        *radius = s->rmax;
    return s->disc;
}

size_t fc_shape_vertices(const fc_shape *s, const double **xy)
{
    *xy = s->v;
    return s->n;
}

/* ---- overlap tests ------------------------------------------------------------------ */

/* Small polygons are tested by brute force, larger convex ones by a rotating walk. */
#define FC_GEO_SMALL 12
#define FC_GEO_STACK 64

/* Is some edge of convex polygon a (own frame) a separating line for the points w
 * (m of them, counter-clockwise convex)? Edge i separates when every w_k lies on its
 * outer side: min_k nrm_i . w_k >= off_i (eq.: the separating axis theorem for convex
 * polygons, axes = edge normals). */
static int separated_by_edges(const fc_shape *a, size_t m, const double *w)
{
    size_t n = a->n;
    if (n + m <= FC_GEO_SMALL) {
        for (size_t i = 0; i < n; i++) {
            double nx = a->nrm[2 * i], ny = a->nrm[2 * i + 1], o = a->off[i];
            size_t k = 0;
            while (k < m && nx * w[2 * k] + ny * w[2 * k + 1] >= o)
                k++;
            if (k == m)
                return 1;
        }
        return 0;
    }
    /* The minimiser of nrm_i . w over the convex w moves counter-clockwise as the normal
     * turns counter-clockwise with i: one full scan for i = 0, then a monotone walk. */
    size_t k = 0;
    double nx = a->nrm[0], ny = a->nrm[1];
    double best = nx * w[0] + ny * w[1];
    for (size_t j = 1; j < m; j++) {
        double d = nx * w[2 * j] + ny * w[2 * j + 1];
        if (d < best) {
            best = d;
            k = j;
        }
    }
    if (best >= a->off[0])
        return 1;
    size_t steps = 0;
    for (size_t i = 1; i < n; i++) {
        nx = a->nrm[2 * i];
        ny = a->nrm[2 * i + 1];
        best = nx * w[2 * k] + ny * w[2 * k + 1];
        for (;;) {
            size_t kn = k + 1 == m ? 0 : k + 1;
            double d = nx * w[2 * kn] + ny * w[2 * kn + 1];
            if (!(d < best) || steps > 2 * m + n)
                break;
            best = d;
            k = kn;
            steps++;
        }
        if (best >= a->off[i])
            return 1;
    }
    return 0;
}

/* Transforms the n vertices v by rotation (c, s) and translation (tx, ty) into w. */
static void transform(size_t n, const double *v, double c, double s, double tx, double ty,
                      double *w)
{
    for (size_t i = 0; i < n; i++) {
        double x = v[2 * i], y = v[2 * i + 1];
        w[2 * i] = c * x - s * y + tx;
        w[2 * i + 1] = s * x + c * y + ty;
    }
}

/* Disc of radius r centred at (x, y) in polygon a's frame. */
static int disc_poly(const fc_shape *a, double x, double y, double r)
{
    double r2 = r * r;
    if (a->convex) {
        int inside = 1;
        for (size_t i = 0; i < a->n; i++) {
            double e = a->nrm[2 * i] * x + a->nrm[2 * i + 1] * y - a->off[i];
            if (e >= r)
                return 0; /* a separating edge line */
            if (e > 0.0)
                inside = 0;
        }
        if (inside)
            return 1;
    } else if (point_in_poly(a->n, a->v, x, y)) {
        return 1;
    }
    for (size_t i = 0; i < a->n; i++)
        if (seg_dist2(a->v + 2 * i, a->v + 2 * ((i + 1) % a->n), x, y) < r2)
            return 1;
    return 0;
}

/* General polygons: interiors meet iff two edges cross properly or one polygon holds a
 * vertex of the other (up to measure-zero contacts). w are b's vertices in a's frame,
 * u are a's vertices in b's frame. */
static int general_poly(const fc_shape *a, const fc_shape *b, const double *w, const double *u)
{
    size_t n = a->n, m = b->n;
    double bx0 = DBL_MAX, by0 = DBL_MAX, bx1 = -DBL_MAX, by1 = -DBL_MAX;
    for (size_t j = 0; j < m; j++) {
        bx0 = fmin(bx0, w[2 * j]);
        bx1 = fmax(bx1, w[2 * j]);
        by0 = fmin(by0, w[2 * j + 1]);
        by1 = fmax(by1, w[2 * j + 1]);
    }
    for (size_t i = 0; i < n; i++) {
        const double *p = a->v + 2 * i, *q = a->v + 2 * (i + 1 == n ? 0 : i + 1);
        if (fmax(p[0], q[0]) < bx0 || fmin(p[0], q[0]) > bx1 || fmax(p[1], q[1]) < by0 ||
            fmin(p[1], q[1]) > by1)
            continue;
        for (size_t j = 0; j < m; j++)
            if (seg_cross(p, q, w + 2 * j, w + 2 * (j + 1 == m ? 0 : j + 1)))
                return 1;
    }
    /* No crossing: disjoint, or one inside the other (test a vertex that is not on the
     * other's boundary: take the first strictly inside, if any). */
    for (size_t j = 0; j < m; j++)
        if (point_in_poly(n, a->v, w[2 * j], w[2 * j + 1]))
            return 1;
    for (size_t i = 0; i < n; i++)
        if (point_in_poly(m, b->v, u[2 * i], u[2 * i + 1]))
            return 1;
    return 0;
}

int fc_geo_overlap_local(const fc_shape *a, const fc_shape *b, double tx, double ty, double c,
                         double s, double *scratch)
{
    double d2 = tx * tx + ty * ty;
    double rs = a->rmax + b->rmax;
    if (d2 >= rs * rs)
        return 0;
    double ri = a->rin + b->rin;
    if (d2 < ri * ri)
        return 1;
    if (a->disc && b->disc)
        return 0; /* rin = rmax for discs, so the two tests above decided */
    if (!a->disc && !b->disc) {
        /* The bounding boxes in the body frames (exact for rectangles, a cheap filter for
         * other polygons): by the separating axis theorem for the two boxes, on axis L they
         * are apart when |T.L| >= the sum of their projected half widths, with T from a's
         * box centre to b's. */
        double ac = fabs(c), as = fabs(s);
        double Tx = tx + c * b->bcx - s * b->bcy - a->bcx;
        double Ty = ty + s * b->bcx + c * b->bcy - a->bcy;
        if (fabs(Tx) >= a->hx + b->hx * ac + b->hy * as)
            return 0;
        if (fabs(Ty) >= a->hy + b->hx * as + b->hy * ac)
            return 0;
        if (fabs(Tx * c + Ty * s) >= b->hx + a->hx * ac + a->hy * as)
            return 0;
        if (fabs(-Tx * s + Ty * c) >= b->hy + a->hx * as + a->hy * ac)
            return 0;
        if (a->box && b->box)
            return 1;
    }
    if (b->disc)
        return disc_poly(a, tx, ty, b->rmax);
    if (a->disc) { /* a's centre in b's frame: R^T (-t) */
        double x = -(c * tx + s * ty), y = -(-s * tx + c * ty);
        return disc_poly(b, x, y, a->rmax);
    }
    double *w = scratch, *u = scratch + 2 * b->n;
    transform(b->n, b->v, c, s, tx, ty, w); /* b in a's frame */
    /* a in b's frame: R^T (v - t) */
    double ux = -(c * tx + s * ty), uy = -(-s * tx + c * ty);
    transform(a->n, a->v, c, -s, ux, uy, u);
    if (a->convex && b->convex)
        return !(separated_by_edges(a, b->n, w) || separated_by_edges(b, a->n, u));
    return general_poly(a, b, w, u);
}

int fc_shape_overlap(const fc_shape *a, double ax, double ay, double ca, double sa,
                     const fc_shape *b, double bx, double by, double cb, double sb)
{
    double dx = bx - ax, dy = by - ay;
    /* b's centre and rotation in a's frame */
    double tx = ca * dx + sa * dy, ty = -sa * dx + ca * dy;
    double c = ca * cb + sa * sb, s = ca * sb - sa * cb;
    double buf[4 * FC_GEO_STACK];
    size_t need = 2 * (a->n + b->n);
    double *scratch = need <= 4 * FC_GEO_STACK ? buf : malloc(need * sizeof *scratch);
    if (!scratch)
        return -1;
    int r = fc_geo_overlap_local(a, b, tx, ty, c, s, scratch);
    if (scratch != buf)
        free(scratch);
    return r;
}

/* Convex-polygon geometry of the synthetic scene generators (feedcov_synth, feedcov_photo).
 * GPL-3.0-or-later.
 *
 * Polygons are vectors of points in pixel coordinates (pixel (i, j) covers [i, i+1] x
 * [j, j+1]); the shape makers return them with a positive shoelace area (counter-clockwise
 * in y-up terms). The coverage rendering gives each pixel the exact area of the polygon
 * inside it, by clipping (a perfect box filter), so what is drawn has exactly the shoelace
 * area, perimeter and centroid of the polygon. Header only: every function is inline. */
#ifndef FEEDCOV_TOOLS_SYNTH_GEOMETRY_HPP
#define FEEDCOV_TOOLS_SYNTH_GEOMETRY_HPP

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace fc_geom
{

const double PI = 3.14159265358979323846;

struct pt {
    double x, y;
};
using poly = std::vector<pt>;

inline double shoelace(const poly &p)
{
    double s = 0;
    for (size_t i = 0; i < p.size(); i++) {
        const pt &a = p[i], &b = p[(i + 1) % p.size()];
        s += a.x * b.y - b.x * a.y;
    }
    return s / 2;
}

inline double perimeter(const poly &p)
{
    double s = 0;
    for (size_t i = 0; i < p.size(); i++) {
        const pt &a = p[i], &b = p[(i + 1) % p.size()];
        s += std::hypot(b.x - a.x, b.y - a.y);
    }
    return s;
}

inline pt centroid(const poly &p)
{
    double a = 0, cx = 0, cy = 0;
    for (size_t i = 0; i < p.size(); i++) {
        const pt &u = p[i], &v = p[(i + 1) % p.size()];
        double c = u.x * v.y - v.x * u.y;
        a += c;
        cx += (u.x + v.x) * c;
        cy += (u.y + v.y) * c;
    }
    return {cx / (3 * a), cy / (3 * a)};
}

/* Keeps the part of p with s * coord >= s * v (coord x if axis 0, else y). */
inline poly clip(const poly &p, int axis, double v, double s)
{
    poly o;
    size_t n = p.size();
    for (size_t i = 0; i < n; i++) {
        const pt &a = p[i], &b = p[(i + 1) % n];
        double da = s * ((axis ? a.y : a.x) - v), db = s * ((axis ? b.y : b.x) - v);
        if (da >= 0)
            o.push_back(a);
        if ((da >= 0) != (db >= 0)) {
            double t = da / (da - db);
            o.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
        }
    }
    return o;
}

/* The part of p inside [x0, x1] x [y0, y1]. */
inline poly clip_box(const poly &p, double x0, double y0, double x1, double y1)
{
    return clip(clip(clip(clip(p, 0, x0, 1), 0, x1, -1), 1, y0, 1), 1, y1, -1);
}

/* Convex hull (monotone chain), counter-clockwise in y-up terms. */
inline poly hull(poly p)
{
    std::sort(p.begin(), p.end(),
              [](const pt &a, const pt &b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    auto cr = [](const pt &o, const pt &a, const pt &b) {
        return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    };
    poly h(2 * p.size());
    size_t k = 0;
    for (size_t i = 0; i < p.size(); i++) {
        while (k >= 2 && cr(h[k - 2], h[k - 1], p[i]) <= 0)
            k--;
        h[k++] = p[i];
    }
    for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
        while (k >= t && cr(h[k - 2], h[k - 1], p[i]) <= 0)
            k--;
        h[k++] = p[i];
    }
    h.resize(k - 1);
    return h;
}

/* Distance from p to the segment ab. */
inline double seg_pt(const pt &a, const pt &b, const pt &p)
{
    double dx = b.x - a.x, dy = b.y - a.y, L = dx * dx + dy * dy;
    double t = L > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / L : 0;
    t = std::min(1.0, std::max(0.0, t));
    return std::hypot(a.x + t * dx - p.x, a.y + t * dy - p.y);
}

/* Whether p is inside the convex polygon q (either orientation). */
inline bool inside(const poly &q, const pt &p)
{
    double s0 = 0;
    for (size_t i = 0; i < q.size(); i++) {
        const pt &a = q[i], &b = q[(i + 1) % q.size()];
        double c = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
        if (i == 0)
            s0 = c;
        else if (c * s0 < 0)
            return false;
    }
    return true;
}

/* Distance between two convex polygons that do not overlap (0 if they do); brute force,
 * O(n m). */
inline double poly_dist(const poly &a, const poly &b)
{
    for (const pt &p : a)
        if (inside(b, p))
            return 0;
    for (const pt &p : b)
        if (inside(a, p))
            return 0;
    double d = INFINITY;
    for (size_t i = 0; i < a.size(); i++)
        for (const pt &p : b)
            d = std::min(d, seg_pt(a[i], a[(i + 1) % a.size()], p));
    for (size_t i = 0; i < b.size(); i++)
        for (const pt &p : a)
            d = std::min(d, seg_pt(b[i], b[(i + 1) % b.size()], p));
    return d;
}

/* Minkowski sum of two convex polygons of positive orientation, O(n + m): the polygon
 * {a + b}. With b negated (-B), the point v lies in A + (-B) exactly when B moved by v
 * overlaps A, and the distance from v to it is the gap between A and B moved by v. */
inline poly minkowski(poly P, poly Q)
{
    auto reorder = [](poly &p) {
        size_t pos = 0;
        for (size_t i = 1; i < p.size(); i++)
            if (p[i].y < p[pos].y || (p[i].y == p[pos].y && p[i].x < p[pos].x))
                pos = i;
        std::rotate(p.begin(), p.begin() + (long)pos, p.end());
    };
    reorder(P);
    reorder(Q);
    size_t n = P.size(), m = Q.size();
    P.push_back(P[0]);
    P.push_back(P[1]);
    Q.push_back(Q[0]);
    Q.push_back(Q[1]);
    poly R;
    R.reserve(n + m);
    size_t i = 0, j = 0;
    while (i < n || j < m) {
        R.push_back({P[i].x + Q[j].x, P[i].y + Q[j].y});
        double ux = P[i + 1].x - P[i].x, uy = P[i + 1].y - P[i].y;
        double vx = Q[j + 1].x - Q[j].x, vy = Q[j + 1].y - Q[j].y;
        double c = ux * vy - uy * vx;
        if (c >= 0 && i < n)
            i++;
        if (c <= 0 && j < m)
            j++;
    }
    return R;
}

/* Signed distance from v to the convex polygon M of positive orientation: the distance if
 * v is outside, minus the distance to the nearest edge line if inside. */
inline double point_poly_dist(const poly &M, const pt &v)
{
    size_t n = M.size();
    bool in = true;
    double pen = INFINITY;
    for (size_t i = 0; i < n; i++) {
        const pt &a = M[i], &b = M[(i + 1) % n];
        double dx = b.x - a.x, dy = b.y - a.y, L = std::hypot(dx, dy);
        if (L <= 0)
            continue;
        double c = (dx * (v.y - a.y) - dy * (v.x - a.x)) / L; /* > 0: inner side */
        if (c < 0)
            in = false;
        pen = std::min(pen, c);
    }
    if (in)
        return -pen;
    double d = INFINITY;
    for (size_t i = 0; i < n; i++)
        d = std::min(d, seg_pt(M[i], M[(i + 1) % n], v));
    return d;
}

/* Where the ray v0 + t u (t >= 0) enters the convex polygon M of positive orientation
 * (Cyrus-Beck): t, or INFINITY if it misses; a negative t if v0 is inside. */
inline double ray_entry(const poly &M, const pt &v0, const pt &u)
{
    double t0 = -INFINITY, t1 = INFINITY;
    size_t n = M.size();
    for (size_t i = 0; i < n; i++) {
        const pt &a = M[i], &b = M[(i + 1) % n];
        double nx = b.y - a.y, ny = -(b.x - a.x); /* outward */
        double s = nx * (v0.x - a.x) + ny * (v0.y - a.y), du = nx * u.x + ny * u.y;
        if (du == 0) {
            if (s > 0)
                return INFINITY;
        } else if (du < 0)
            t0 = std::max(t0, -s / du);
        else
            t1 = std::min(t1, -s / du);
    }
    if (t0 > t1 || t1 < 0)
        return INFINITY;
    return t0;
}

/* Separation of two convex polygons along the best of their edge normals (separating
 * axis theorem): > 0 they are apart by at least that, < 0 they overlap by that much. */
inline double sat_separation(const poly &A, const poly &B)
{
    double best = -INFINITY;
    for (int pass = 0; pass < 2; pass++) {
        const poly &P = pass ? B : A, &Q = pass ? A : B;
        for (size_t i = 0; i < P.size(); i++) {
            const pt &a = P[i], &b = P[(i + 1) % P.size()];
            double nx = b.y - a.y, ny = -(b.x - a.x), L = std::hypot(nx, ny);
            if (L <= 0)
                continue;
            nx /= L;
            ny /= L;
            double pmin = INFINITY, pmax = -INFINITY, qmin = INFINITY, qmax = -INFINITY;
            for (const pt &p : P) {
                double d = nx * p.x + ny * p.y;
                pmin = std::min(pmin, d);
                pmax = std::max(pmax, d);
            }
            for (const pt &q : Q) {
                double d = nx * q.x + ny * q.y;
                qmin = std::min(qmin, d);
                qmax = std::max(qmax, d);
            }
            best = std::max(best, std::max(qmin - pmax, pmin - qmax));
        }
    }
    return best;
}

inline void translate(poly &p, double dx, double dy)
{
    for (pt &q : p) {
        q.x += dx;
        q.y += dy;
    }
}

inline void bbox(const poly &p, double &x0, double &y0, double &x1, double &y1)
{
    x0 = y0 = INFINITY;
    x1 = y1 = -INFINITY;
    for (const pt &q : p) {
        x0 = std::min(x0, q.x);
        y0 = std::min(y0, q.y);
        x1 = std::max(x1, q.x);
        y1 = std::max(y1, q.y);
    }
}

/* Rotates p by rot about the origin and scales it to the area given, positive
 * orientation. */
inline void place_shape(poly &p, double rot, double area)
{
    double c = std::cos(rot), s = std::sin(rot);
    for (pt &q : p)
        q = {c * q.x - s * q.y, s * q.x + c * q.y};
    double k = std::sqrt(area / std::fabs(shoelace(p)));
    for (pt &q : p)
        q = {q.x * k, q.y * k};
    if (shoelace(p) < 0)
        std::reverse(p.begin(), p.end());
}

/* Random convex n-gon (n from 5 to 10, the hull of points at random angles on an
 * ellipse of the aspect given), about the origin, unit scale; U() draws uniform [0, 1). */
template <class Uniform> poly random_convex(Uniform &&U, double aspect)
{
    poly p;
    int n = 5 + (int)(U() * 6);
    for (;;) {
        std::vector<double> ang;
        for (int i = 0; i < n; i++)
            ang.push_back(2 * PI * U());
        std::sort(ang.begin(), ang.end());
        double maxgap = 0;
        for (int i = 0; i < n; i++)
            maxgap = std::max(maxgap, (i + 1 < n ? ang[i + 1] : ang[0] + 2 * PI) - ang[i]);
        if (maxgap > 0.75 * PI) /* avoid slivers */
            continue;
        p.clear();
        for (double a : ang)
            p.push_back({std::cos(a) * aspect, std::sin(a)});
        p = hull(p);
        if (p.size() >= 4)
            return p;
    }
}

/* feedcov_synth's shapes: kind 0 a random convex polygon (aspect 1 to 2.2), kind 1 an
 * ellipse (aspect 1 to 3) drawn as an n-gon; area given, random rotation, about the
 * origin. The uniform draws come in this order: aspect, rotation, then the polygon's. */
template <class Uniform> poly make_shape(Uniform &&U, int kind, double area, int ellipse_n = 256)
{
    double aspect = kind ? 1 + 2 * U() : 1 + 1.2 * U();
    double rot = 2 * PI * U();
    poly p;
    if (kind) {
        for (int i = 0; i < ellipse_n; i++) {
            double t = 2 * PI * i / ellipse_n;
            p.push_back({std::cos(t) * aspect, std::sin(t)});
        }
    } else
        p = random_convex(U, aspect);
    place_shape(p, rot, area);
    return p;
}

/* The Minkowski sum of the convex polygon p (positive orientation) with a disc of radius
 * r, as a polygon whose corner arcs are within sag px of the circle. */
inline poly round_corners(const poly &p, double r, double sag)
{
    size_t n = p.size();
    double step = 2 * std::acos(std::max(-1.0, 1 - sag / r));
    poly o;
    for (size_t i = 0; i < n; i++) {
        const pt &a = p[(i + n - 1) % n], &v = p[i], &b = p[(i + 1) % n];
        /* outward normals of the edges a-v and v-b */
        double f0 = std::atan2(-(v.x - a.x), v.y - a.y), f1 = std::atan2(-(b.x - v.x), b.y - v.y);
        while (f1 < f0)
            f1 += 2 * PI;
        int k = std::max(1, (int)std::ceil((f1 - f0) / step));
        for (int j = 0; j <= k; j++) {
            double f = f0 + (f1 - f0) * j / k;
            o.push_back({v.x + r * std::cos(f), v.y + r * std::sin(f)});
        }
    }
    return hull(o);
}

/* Calls f(x, y, a) with the exact area a of p inside pixel (x, y), for the pixels of rows
 * ylo .. yhi - 1 and columns 0 .. width - 1 that p may touch (a may be 0). With
 * full_pixels, p convex, the pixels wholly inside p get a = 1 without clipping. */
template <class F>
void coverage(const poly &p, int width, int ylo, int yhi, bool full_pixels, F &&f)
{
    double x0, y0, x1, y1;
    bbox(p, x0, y0, x1, y1);
    int ya = std::max(ylo, (int)std::floor(y0)), yb = std::min(yhi - 1, (int)std::floor(y1));
    for (int y = ya; y <= yb; y++) {
        poly s = clip(clip(p, 1, y, 1), 1, y + 1, -1);
        if (s.size() < 3)
            continue;
        double sx0, sy0, sx1, sy1;
        bbox(s, sx0, sy0, sx1, sy1);
        int xa = std::max(0, (int)std::floor(sx0)), xb = std::min(width - 1, (int)std::floor(sx1));
        /* the pixels [x, x+1] x [y, y+1] with all four corners inside every edge's
         * half-plane: fa <= x <= fb */
        double fa = INFINITY, fb = -INFINITY;
        if (full_pixels) {
            fa = -INFINITY;
            fb = INFINITY;
            const double eps = 1e-9;
            for (size_t i = 0; i < p.size() && fa <= fb; i++) {
                const pt &a = p[i], &b = p[(i + 1) % p.size()];
                double nx = b.y - a.y, ny = -(b.x - a.x), L = std::hypot(nx, ny);
                if (L <= 0)
                    continue;
                nx /= L;
                ny /= L;
                double C = ny * (y + (ny > 0 ? 1 : 0) - a.y) - nx * a.x + eps;
                if (nx > 1e-12)
                    fb = std::min(fb, std::floor(-C / nx - 1));
                else if (nx < -1e-12)
                    fa = std::max(fa, std::ceil(-C / nx));
                else if (C > 0)
                    fb = -INFINITY;
            }
        }
        for (int x = xa; x <= xb; x++) {
            if (x >= fa && x <= fb) {
                f(x, y, 1.0);
                continue;
            }
            poly q = clip(clip(s, 0, x, 1), 0, x + 1, -1);
            if (q.size() < 3)
                continue;
            f(x, y, std::fabs(shoelace(q)));
        }
    }
}

} // namespace fc_geom

#endif

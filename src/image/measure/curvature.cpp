/* feedcov image front end: curvature corrections of the hull (sharp and blurred outlines).
 * GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>
#include <vector>
#include <opencv2/imgproc.hpp>

#include "measure/measure.hpp"

namespace fc_img
{

/* The boundary points of a curved edge lie inside it, by about beta times its curvature
 * k: a pixel's coverage is inverted as if the edge were straight, and the arc inside the
 * pixel covers less than its tangent line would (by the sliver between them, second
 * order in the distance along the edge); and the hull's sides are chords across the
 * points. Both scale with k, so the hull's perimeter falls short by beta times the
 * integral of k^2 over the outline: smooth outlines under-read by 0.5-0.7 px^2 over
 * their area (ellipses: -1.3 % below 50 px^2, -0.07 % at 500-2000 px^2;
 * tools/curvature_fit.sh). Each vertex whose two sides are both shorter than 3 px is
 * moved outward along its bisector by beta k, k its turning angle over the mean of its
 * two sides: that adds about beta k^2 ds, the integral's share of the vertex, to the
 * perimeter. A curved outline's hull has sides of 1-2 px; a restored corner lies between
 * two straight sides, of RUN_MIN (sharpen_corners) and more, and is left as it is when
 * one of them reaches 3 px (with 2.5 px here, ellipses below 100 px^2 read 0.02-0.07 %
 * lower, polygons of 100-200 px^2 0.06 % lower: tools/curvature_fit.sh). Offsets are
 * taken from the hull as given; the result is made convex again. moved: the vertices
 * moved. */
std::vector<cv::Point2f> curvature_correct(const std::vector<cv::Point2f> &h, double beta,
                                           size_t &moved)
{
    const size_t n = h.size();
    moved = 0;
    if (n < 3)
        return h;
    const double LS = 3.0;
    std::vector<cv::Point2f> out(h);
    for (size_t i = 0; i < n; i++) {
        const cv::Point2d a = h[(i + n - 1) % n], b = h[i], c = h[(i + 1) % n];
        const cv::Point2d u = b - a, v = c - b;
        const double lu = std::sqrt(u.dot(u)), lv = std::sqrt(v.dot(v));
        if (!(lu > 1e-6 && lv > 1e-6) || std::max(lu, lv) >= LS)
            continue;
        const cv::Point2d uh = u * (1 / lu), vh = v * (1 / lv), o = uh - vh; /* outward */
        const double lo = std::sqrt(o.dot(o));
        if (!(lo > 1e-9))
            continue; /* no turn */
        const double phi = std::fabs(std::atan2(uh.x * vh.y - uh.y * vh.x, uh.dot(vh)));
        /* a mean side below 0.5 px counts as 0.5 px: between near-coincident vertices the
         * turning angle is ill-defined, and two vertices 1e-6 px apart would move a vertex
         * by 1e5 px (rare, but it occurs in photos) */
        const double k = phi / std::max(0.5 * (lu + lv), 0.5);
        const cv::Point2d q = b + o * (beta * k / lo);
        out[i] = cv::Point2f((float)q.x, (float)q.y);
        moved++;
    }
    if (!moved)
        return out;
    std::vector<cv::Point2f> hh;
    cv::convexHull(out, hh, false, true);
    return hh;
}

/* For an ellipse of the given aspect ratio (>= 1), the integral of its curvature squared
 * over its outline times its perimeter over 4 pi^2: 1 for a circle, 1.63 at 2, 2.97 at 3
 * (the hull's shortfall on a blurred edge goes with the integral, which a circle's
 * 4 pi^2 / P understates for elongated outlines). Midpoint rule on the smooth periodic
 * integrands, 96 points (it converges geometrically on them: 1024 points agreed to about
 * 1e-12 at aspect ratios 1 to 3, a one-off check); aspect ratios above 3 are taken as 3,
 * the most the correction was fitted on (an irregular elongated blob is not an ellipse). */
double ellipse_k2(double aspect)
{
    const double a = std::min(std::max(aspect, 1.0), 3.0);
    const int n = 96;
    double I = 0, P = 0;
    for (int i = 0; i < n; i++) {
        const double t = 2 * PI * (i + 0.5) / n, st = std::sin(t), ct = std::cos(t);
        const double q = a * a * st * st + ct * ct; /* semi-axes a and 1 */
        I += a * a / (q * q * std::sqrt(q));
        P += std::sqrt(q);
    }
    const double dt = 2 * PI / n;
    return I * dt * P * dt / (4 * PI * PI);
}

/* The convex polygon h with every side moved outward by d px (each vertex to where its two
 * sides' offset lines meet: d (n1 + n2) / (1 + n1 . n2), n1 and n2 their unit outward
 * normals); the perimeter grows by d times the sum over the vertices of 2 tan(turn / 2),
 * 2 pi d to second order in the turns. A vertex with a side shorter than 1e-9 px stays. */
std::vector<cv::Point2f> offset_hull(const std::vector<cv::Point2f> &h, double d)
{
    const size_t n = h.size();
    if (n < 3)
        return h;
    const double sgn = [&] { /* +1 for a counter-clockwise polygon in the y-down frame */
                             double a = 0;
                             for (size_t i = 0; i < n; i++)
                                 a += (double)h[i].x * h[(i + 1) % n].y -
                                      (double)h[(i + 1) % n].x * h[i].y;
                             return a >= 0 ? 1.0 : -1.0;
    }();
    std::vector<cv::Point2f> o(n);
    for (size_t i = 0; i < n; i++) {
        const cv::Point2d a = h[(i + n - 1) % n], b = h[i], c = h[(i + 1) % n];
        cv::Point2d e1 = b - a, e2 = c - b;
        const double l1 = std::sqrt(e1.dot(e1)), l2 = std::sqrt(e2.dot(e2));
        o[i] = h[i];
        if (!(l1 > 1e-9 && l2 > 1e-9))
            continue;
        e1 *= 1 / l1;
        e2 *= 1 / l2;
        /* outward: to the right of the direction of travel for sgn > 0 */
        const cv::Point2d n1(sgn * e1.y, -sgn * e1.x), n2(sgn * e2.y, -sgn * e2.x);
        const double den = 1 + n1.dot(n2);
        if (!(den > 1e-6))
            continue;
        const cv::Point2d m = (n1 + n2) * (d / den);
        o[i] = cv::Point2f((float)(b.x + m.x), (float)(b.y + m.y));
    }
    return o;
}

} // namespace fc_img

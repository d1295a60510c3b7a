/* feedcov image front end: convex-hull perimeter, area and Feret diameters. GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>
#include <vector>
#include <opencv2/imgproc.hpp>

#include "measure/measure.hpp"

namespace fc_img
{

double hull_perimeter(const std::vector<cv::Point2f> &h)
{
    double p = 0;
    for (size_t i = 0; i < h.size(); i++) {
        const cv::Point2f &a = h[i], &b = h[(i + 1) % h.size()];
        p += std::hypot((double)b.x - a.x, (double)b.y - a.y);
    }
    return p;
}

double hull_area(const std::vector<cv::Point2f> &h)
{
    double s = 0;
    for (size_t i = 0; i < h.size(); i++) {
        const cv::Point2f &a = h[i], &b = h[(i + 1) % h.size()];
        s += (double)a.x * b.y - (double)b.x * a.y;
    }
    return std::fabs(s) / 2;
}

/* The perimeter of the polygon through the points extreme in the 8 directions of the
 * compass (each maximises x, x + y, y, ...), taken in turn: they lie on the points' convex
 * hull in this order, so the polygon is convex, inside the hull, and its perimeter at most
 * the hull's. */
double inscribed_perimeter(const std::vector<cv::Point2f> &pts)
{
    /* the directions (1, 0), (1, 1), (0, 1), (-1, 1) and their opposites: the
     * projections on an opposite are the negatives, exactly */
    size_t best[8] = {0};
    double bv[8];
    for (int k = 0; k < 8; k++)
        bv[k] = -INFINITY;
    for (size_t i = 0; i < pts.size(); i++) {
        const double x = pts[i].x, y = pts[i].y;
        const double v[4] = {x, x + y, y, -x + y};
        for (int k = 0; k < 4; k++) {
            if (v[k] > bv[k]) {
                bv[k] = v[k];
                best[k] = i;
            }
            if (-v[k] > bv[k + 4]) {
                bv[k + 4] = -v[k];
                best[k + 4] = i;
            }
        }
    }
    double p = 0;
    for (int k = 0; k < 8; k++) {
        const cv::Point2f &a = pts[best[k]], &b = pts[best[(k + 1) % 8]];
        p += std::hypot((double)b.x - a.x, (double)b.y - a.y);
    }
    return p;
}

/* Largest and smallest caliper width of a convex polygon (rotating calipers). */
void feret(const std::vector<cv::Point2f> &h, double &fmax, double &fmin)
{
    size_t n = h.size();
    fmax = 0;
    fmin = 0;
    if (n < 2)
        return;
    if (n == 2) {
        fmax = std::hypot(h[1].x - h[0].x, h[1].y - h[0].y);
        return;
    }
    auto cr = [&](size_t i, size_t j) {
        const cv::Point2f &a = h[i % n], &b = h[(i + 1) % n], &c = h[j % n];
        return std::fabs(((double)b.x - a.x) * ((double)c.y - a.y) -
                         ((double)b.y - a.y) * ((double)c.x - a.x));
    };
    fmin = INFINITY;
    size_t j = 1;
    for (size_t i = 0; i < n; i++) {
        size_t guard = 0;
        while (cr(i, j + 1) > cr(i, j) && guard++ < n)
            j++;
        const cv::Point2f &a = h[i], &b = h[(i + 1) % n], &c = h[j % n];
        double e = std::hypot((double)b.x - a.x, (double)b.y - a.y);
        if (e > 0)
            fmin = std::min(fmin, cr(i, j) / e);
        fmax = std::max(fmax, std::hypot((double)c.x - a.x, (double)c.y - a.y));
        fmax = std::max(fmax, std::hypot((double)c.x - b.x, (double)c.y - b.y));
    }
    if (!std::isfinite(fmin))
        fmin = 0;
}

} // namespace fc_img

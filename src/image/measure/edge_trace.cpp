/* feedcov image front end: a particle's outline traced along rays at its edge's steepest
 * step. GPL-3.0-or-later.
 *
 * Beside a cast shadow the background of a particle's edge is not the tray but the tray
 * darkened, by an amount that changes across the shadow: the coverage against the tray
 * reads the shadow as part covered, and no constant background fixes it. But the edge
 * itself is where the colour steps, and a step blurred by a symmetric blur is steepest at
 * its place whatever lies on either side, while a shadow's own border (its penumbra) is
 * a gentler slope. So the outline is found along rays from the particle's centre: on each
 * the steepest descent of the coverage within a few pixels of the blob's outline, placed
 * to a fraction of a pixel by a parabola through the three samples round it. A convex
 * particle is star-shaped about its centre, so one crossing per ray is the outline. The
 * trace is kept only where it looks like a shadow's: moved in on one side, smooth. */
#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "measure/measure.hpp"

namespace fc_img
{

namespace
{

/* c at (x, y) in pixel-centre coordinates of the grid, bilinear; outside: the edge value. */
inline double bilinear(const cv::Mat &c, double x, double y)
{
    x = std::min(std::max(x, 0.0), (double)c.cols - 1.001);
    y = std::min(std::max(y, 0.0), (double)c.rows - 1.001);
    const int x0 = (int)x, y0 = (int)y;
    const double fx = x - x0, fy = y - y0;
    const float *r0 = c.ptr<float>(y0), *r1 = c.ptr<float>(y0 + 1);
    return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) +
           fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
}

/* The centre of the pixels well inside (those the own colour was taken from) and the
 * farthest of the blob's pixels from it; false when fewer than 5 are well inside. */
bool centre_of(const cv::Mat &own, const cv::Mat &din, double &cx, double &cy, double &rmax)
{
    double sx = 0, sy = 0, n = 0;
    for (int y = 0; y < own.rows; y++)
        for (int x = 0; x < own.cols; x++)
            if (din.at<float>(y, x) >= 1.5f) {
                sx += x;
                sy += y;
                n++;
            }
    if (n < 5)
        return false;
    cx = sx / n;
    cy = sy / n;
    rmax = 0;
    for (int y = 0; y < own.rows; y++)
        for (int x = 0; x < own.cols; x++)
            if (own.at<unsigned char>(y, x))
                rmax = std::max(rmax, std::hypot(x - cx, y - cy));
    return true;
}

/* Along the ray from (cx, cy) at angle th: where it leaves the blob's mask (*exit_r), and
 * the edge, the steepest descent of the smoothed coverage c from there - 12 to + 3 px (a
 * difference over a pixel: a shadow reaches up to its offset and its penumbra beyond the
 * particle), refined by a parabola; -1 where no descent of 0.1 or more. */
double ray_edge(const cv::Mat &c, const cv::Mat &own, double cx, double cy, double rmax, double th,
                double *exit_r, std::vector<double> &g)
{
    const double STEP = 0.25, dx = std::cos(th), dy = std::sin(th);
    double rb = 0;
    for (double t = 0; t <= rmax + 1; t += 0.5) {
        const int x = (int)std::lround(cx + t * dx), y = (int)std::lround(cy + t * dy);
        if (x >= 0 && y >= 0 && x < own.cols && y < own.rows && own.at<unsigned char>(y, x))
            rb = t;
    }
    *exit_r = rb;
    const double t0 = std::max(0.5, rb - 12), t1 = rb + 3;
    double best = -INFINITY, bt = -1;
    g.clear();
    for (double t = t0; t <= t1; t += STEP) {
        const double d = bilinear(c, cx + (t - 0.5) * dx, cy + (t - 0.5) * dy) -
                         bilinear(c, cx + (t + 0.5) * dx, cy + (t + 0.5) * dy);
        g.push_back(d);
        if (d > best) {
            best = d;
            bt = t;
        }
    }
    if (!(best > 0.1) || bt < 0)
        return -1;
    /* a parabola through the maximum and its neighbours */
    const size_t k = (size_t)std::lround((bt - t0) / STEP);
    double t = bt;
    if (k > 0 && k + 1 < g.size()) {
        const double den = g[k - 1] - 2 * g[k] + g[k + 1];
        if (den < 0)
            t = bt + 0.5 * STEP * (g[k - 1] - g[k + 1]) / den;
    }
    return t;
}

/* A shadow's signature: the outline moves in from the mask on one side (the shadow's)
 * and agrees with it round the rest, and it is smooth. A particle's own shading (a
 * bright centre, a darker rim) moves it in all round, and texture makes it ragged:
 * those keep the coverage's measurement. */
bool shadow_signature(const std::vector<double> &rad, const std::vector<double> &exit_r, int found)
{
    const int nr = (int)rad.size();
    int agree = 0, ragged = 0;
    for (int i = 0; i < nr; i++) {
        const double r = rad[(size_t)i];
        if (r < 0)
            continue;
        agree += exit_r[(size_t)i] - r < 2.0;
        double nb[4];
        int m = 0;
        for (int d : {-2, -1, 1, 2}) {
            const double q = rad[(size_t)((i + d + nr) % nr)];
            if (q >= 0)
                nb[m++] = q;
        }
        if (m >= 2) {
            std::sort(nb, nb + m);
            const double med = m % 2 ? nb[m / 2] : 0.5 * (nb[m / 2 - 1] + nb[m / 2]);
            ragged += std::fabs(r - med) > 1.0;
        }
    }
    return !(agree < 0.4 * found || ragged > 0.1 * found);
}

} // namespace

bool trace_outline(const cv::Mat &cov, const cv::Mat &own, const cv::Mat &din, cv::Point2d origin,
                   std::vector<cv::Point2f> &outline)
{
    outline.clear();
    double cx, cy, rmax;
    if (!centre_of(own, din, cx, cy, rmax))
        return false;
    /* the coverage smoothed a little against noise, its descent along each ray */
    cv::Mat c;
    cv::GaussianBlur(cov, c, cv::Size(0, 0), 0.7, 0.7, cv::BORDER_REPLICATE);
    const int nr = std::max(64, (int)std::ceil(2 * PI * rmax));
    std::vector<double> rad((size_t)nr, -1), exit_r((size_t)nr, 0);
    std::vector<double> g;
    int found = 0;
    for (int i = 0; i < nr; i++) {
        rad[(size_t)i] = ray_edge(c, own, cx, cy, rmax, 2 * PI * i / nr, &exit_r[(size_t)i], g);
        found += rad[(size_t)i] >= 0;
    }
    if (found < 0.8 * nr || !shadow_signature(rad, exit_r, found))
        return false;
    outline.reserve((size_t)found);
    for (int i = 0; i < nr; i++) {
        const double r = rad[(size_t)i], th = 2 * PI * i / nr;
        if (r >= 0)
            outline.push_back(cv::Point2f((float)(origin.x + cx + 0.5 + r * std::cos(th)),
                                          (float)(origin.y + cy + 0.5 + r * std::sin(th))));
    }
    return true;
}

} // namespace fc_img

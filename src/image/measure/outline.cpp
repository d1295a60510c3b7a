/* feedcov image front end: the 0.5-level outline (marching squares). GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>
#include <vector>
#include "feedcov/simulate.h"
#include <opencv2/imgproc.hpp>

#include "measure/measure.hpp"

namespace fc_img
{

/* The 0.5 level of g (h x w values at pixel centres, 0 beyond the grid) by marching
 * squares over the cells between pixel centres: on each cell edge whose ends lie on
 * either side of 0.5 the crossing is interpolated linearly; a cell with four crossings
 * (a saddle) joins its inside corners when the mean of its four values is >= 0.5. Every
 * segment runs from the crossing where a clockwise walk round its cell leaves the inside
 * to the one where it re-enters, so each crossing starts one segment and ends one, and
 * the segments link into closed, simple loops. Returns the loop of largest area (the
 * outer boundary of the largest part), in grid coordinates of pixel centres. */
std::vector<cv::Point2f> iso_outline(const cv::Mat &g)
{
    const int w = g.cols, h = g.rows, stride = w + 2;
    auto val = [&](int x, int y) -> float {
        return x < 0 || y < 0 || x >= w || y >= h ? 0.f : g.at<float>(y, x);
    };
    /* edge ids: 2 (corner index) for the edge to the right of a corner, + 1 below it */
    auto corner = [&](int x, int y) { return 2 * ((size_t)(y + 1) * stride + (size_t)(x + 1)); };
    const size_t nedges = 2 * (size_t)stride * (size_t)(h + 2);
    std::vector<long> next(nedges, -1);
    std::vector<cv::Point2f> at(nedges);
    for (int y = -1; y < h; y++)
        for (int x = -1; x < w; x++) {
            const int cx[4] = {x, x + 1, x + 1, x}, cy[4] = {y, y, y + 1, y + 1};
            float v[4];
            bool in[4];
            int nin = 0;
            for (int k = 0; k < 4; k++) {
                v[k] = val(cx[k], cy[k]);
                in[k] = v[k] >= 0.5f;
                nin += in[k];
            }
            if (nin == 0 || nin == 4)
                continue;
            /* cell edge k joins corner k to corner k + 1 (clockwise on the screen) */
            const size_t id[4] = {corner(x, y), corner(x + 1, y) + 1, corner(x, y + 1),
                                  corner(x, y) + 1};
            int ce[4], nc = 0, first_out = -1;
            for (int k = 0; k < 4; k++)
                if (in[k] != in[(k + 1) % 4]) {
                    if (in[k] && first_out < 0)
                        first_out = nc;
                    ce[nc++] = k;
                }
            auto cross = [&](int k) {
                int k2 = (k + 1) % 4;
                /* kept off the corners, so that no two crossings coincide */
                double t = (0.5 - v[k]) / ((double)v[k2] - v[k]);
                t = std::min(std::max(t, 1e-4), 1 - 1e-4);
                return cv::Point2f((float)(cx[k] + t * (cx[k2] - cx[k])),
                                   (float)(cy[k] + t * (cy[k2] - cy[k])));
            };
            auto link = [&](int a, int b) {
                next[id[ce[a]]] = (long)id[ce[b]];
                at[id[ce[a]]] = cross(ce[a]);
            };
            int a = first_out;
            if (nc == 2) {
                link(a, (a + 1) % 2);
            } else { /* nc == 4: crossings alternate leaving / entering */
                bool joined = (v[0] + v[1] + v[2] + v[3]) / 4 >= 0.5f;
                if (joined) {
                    link(a, (a + 1) % 4);
                    link((a + 2) % 4, (a + 3) % 4);
                } else {
                    link(a, (a + 3) % 4);
                    link((a + 2) % 4, (a + 1) % 4);
                }
            }
        }
    std::vector<char> seen(nedges, 0);
    std::vector<cv::Point2f> best, loop;
    double best_area = 0;
    for (size_t e = 0; e < nedges; e++) {
        if (next[e] < 0 || seen[e])
            continue;
        loop.clear();
        size_t f = e;
        bool closed = false;
        while (!seen[f]) {
            seen[f] = 1;
            loop.push_back(at[f]);
            if (next[f] < 0)
                break;
            f = (size_t)next[f];
            if (f == e) {
                closed = true;
                break;
            }
        }
        if (!closed || loop.size() < 3)
            continue;
        double area = hull_area(loop); /* the shoelace formula, for any simple polygon */
        if (area > best_area) {
            best_area = area;
            best.swap(loop);
        }
    }
    return best;
}

/* The outline kept for a particle: the loop simplified by Douglas-Peucker to within
 * 0.05 px where the result stays simple (checked as the simulator checks outlines),
 * else the loop itself; in image coordinates (x0 y0 x1 y1 ...); empty if neither is a
 * valid outline. */
std::vector<double> keep_outline(const std::vector<cv::Point2f> &loop, cv::Point2f origin)
{
    std::vector<double> xy;
    if (loop.size() < 3)
        return xy;
    std::vector<cv::Point2f> simple;
    cv::approxPolyDP(loop, simple, 0.05, true);
    for (int attempt = 0; attempt < 2; attempt++) {
        const std::vector<cv::Point2f> &q = attempt == 0 ? simple : loop;
        if (q.size() < 3)
            continue;
        xy.resize(2 * q.size());
        for (size_t i = 0; i < q.size(); i++) {
            xy[2 * i] = (double)q[i].x + origin.x;
            xy[2 * i + 1] = (double)q[i].y + origin.y;
        }
        fc_shape *s = nullptr;
        fc_error e;
        if (fc_shape_outline(q.size(), xy.data(), 0, &s, &e) == FC_OK) {
            fc_shape_free(s);
            return xy;
        }
    }
    xy.clear();
    return xy;
}

} // namespace fc_img

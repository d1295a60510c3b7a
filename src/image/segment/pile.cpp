/* feedcov image front end: a pile with no tray in view, parted along the gaps between
 * its particles. GPL-3.0-or-later.
 *
 * In a pile of pebbles or gravel every particle touches others, and there is no
 * background colour to threshold against: what parts them are the dark gaps between
 * them and the edges of their outlines. The luma, smoothed by 2 px, closed by a disc of
 * radius r and less the luma (the black top-hat) is the depth of the gaps narrower than
 * 2r; above Otsu's threshold on it a pixel is gap. The particles' interiors are what is
 * left; in their distance from the gaps (smoothed by 1 px), a dome at least 1 px high is
 * one particle's core (the h-maxima, by reconstruction by dilation: Vincent, IEEE Trans.
 * Image Processing 2 (1993) 176-201), and the cores are flooded (kernel/flood.cpp) over a
 * relief of the gaps' depth plus the gradient over the whole image, which puts each
 * parting line at the bottom of its gap or on the strongest edge. Neighbours whose common
 * boundary runs lower than a gap's depth (a crack or a pit inside one particle cut it in
 * two) are merged. r is 1.35 % of the
 * image's shorter side, at least 3 px: the photo frames a few tens of particles across. */
#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "kernel/flood.hpp"
#include "segment/segment.hpp"

namespace fc_img
{

namespace
{

cv::Mat disk(int r)
{
    return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1));
}

/* The luma of img (8 or 16 bit, 1 or 3 channels) as fractions of full scale. */
cv::Mat luma(const cv::Mat &img, double scale)
{
    cv::Mat g, f;
    if (img.channels() == 3)
        cv::cvtColor(img, g, cv::COLOR_BGR2GRAY);
    else
        g = img;
    g.convertTo(f, CV_32F, scale);
    return f;
}

/* The particles' interiors: not gap, in pieces of at least min_area px. */
cv::Mat interiors(const cv::Mat &gap_depth, double min_area, double &t_gap)
{
    cv::Mat d8, gap;
    gap_depth.convertTo(d8, CV_8U, 255.0);
    const double t = cv::threshold(d8, gap, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
    cv::Mat inner = d8 <= t;
    t_gap = t / 255.0;
    cv::Mat lab, stats, cent;
    const int n = cv::connectedComponentsWithStats(inner, lab, stats, cent, 8, CV_32S);
    std::vector<unsigned char> small((size_t)n, 0);
    for (int i = 1; i < n; i++)
        small[(size_t)i] = stats.at<int>(i, cv::CC_STAT_AREA) < min_area;
    for (int y = 0; y < lab.rows; y++) {
        const int *l = lab.ptr<int>(y);
        unsigned char *m = inner.ptr<unsigned char>(y);
        for (int x = 0; x < lab.cols; x++)
            if (small[(size_t)l[x]])
                m[x] = 0;
    }
    return inner;
}

/* The cores: the h-maxima (h = 1 px) of the smoothed distance from the gaps, labelled. */
int cores(const cv::Mat &inner, cv::Mat &markers)
{
    cv::Mat dist, rec, next;
    cv::distanceTransform(inner, dist, cv::DIST_L2, 5);
    cv::GaussianBlur(dist, dist, cv::Size(0, 0), 1.0, 1.0, cv::BORDER_REPLICATE);
    const float h = 1.0f;
    rec = cv::max(dist - h, 0.0f);
    const cv::Mat k = cv::Mat::ones(3, 3, CV_8U);
    for (;;) { /* reconstruction of dist - h under dist */
        cv::dilate(rec, next, k);
        next = cv::min(next, dist);
        const bool same = cv::countNonZero(next != rec) == 0;
        rec = next;
        if (same)
            break;
    }
    cv::Mat core = (dist - rec >= h - 1e-3f) & inner;
    return cv::connectedComponents(core, markers, 8, CV_32S) - 1;
}

/* The relief: the gaps' depth plus twice the gradient's magnitude (per px, Sobel's / 8),
 * at 8 bits with its 99.5th percentile at 255. */
cv::Mat relief(const cv::Mat &sm, const cv::Mat &gap_depth, double &per_unit)
{
    cv::Mat gx, gy, mag;
    cv::Sobel(sm, gx, CV_32F, 1, 0, 3, 1.0 / 8, 0, cv::BORDER_REPLICATE);
    cv::Sobel(sm, gy, CV_32F, 0, 1, 3, 1.0 / 8, 0, cv::BORDER_REPLICATE);
    cv::magnitude(gx, gy, mag);
    cv::Mat e = 2 * mag + gap_depth;
    std::vector<float> v;
    const int step = std::max(1, (int)std::sqrt((double)e.total() / 65536.0));
    for (int y = step / 2; y < e.rows; y += step)
        for (int x = step / 2; x < e.cols; x += step)
            v.push_back(e.at<float>(y, x));
    const size_t q = std::min(v.size() - 1, (size_t)(0.995 * (double)v.size()));
    std::nth_element(v.begin(), v.begin() + (long)q, v.end());
    const double top = std::max(1e-6, (double)v[q]);
    cv::Mat e8;
    per_unit = 255.0 / top;
    e.convertTo(e8, CV_8U, per_unit);
    return e8;
}

/* Regions parted by no gap merged: two neighbours whose common boundary's mean relief
 * (the pixels on both sides of it) lies below a gap's depth t (a crack or a pit inside one
 * particle, not the gap between two) are one particle. Labels renumbered in place, 1..n
 * as before with merged ones sharing the smaller root; returns nothing. */
void merge_ungapped(const cv::Mat &elev, double t, int n, cv::Mat &labels)
{
    std::map<std::pair<int, int>, std::pair<double, int>> edge;
    const int W = labels.cols, H = labels.rows;
    for (int y = 0; y < H; y++) {
        const int *l = labels.ptr<int>(y);
        const int *ld = y + 1 < H ? labels.ptr<int>(y + 1) : nullptr;
        const unsigned char *e = elev.ptr<unsigned char>(y);
        const unsigned char *ed = y + 1 < H ? elev.ptr<unsigned char>(y + 1) : nullptr;
        for (int x = 0; x < W; x++) {
            if (x + 1 < W && l[x + 1] != l[x] && l[x] > 0 && l[x + 1] > 0) {
                auto &v = edge[std::minmax(l[x], l[x + 1])];
                v.first += e[x] + e[x + 1];
                v.second += 2;
            }
            if (ld && ld[x] != l[x] && l[x] > 0 && ld[x] > 0) {
                auto &v = edge[std::minmax(l[x], ld[x])];
                v.first += e[x] + ed[x];
                v.second += 2;
            }
        }
    }
    std::vector<int> root((size_t)n + 1);
    for (int i = 0; i <= n; i++)
        root[(size_t)i] = i;
    auto find = [&](int i) {
        while (root[(size_t)i] != i)
            i = root[(size_t)i] = root[(size_t)root[(size_t)i]];
        return i;
    };
    for (const auto &kv : edge)
        if (kv.second.first < t * kv.second.second) {
            const int a = find(kv.first.first), b = find(kv.first.second);
            if (a != b)
                root[(size_t)std::max(a, b)] = std::min(a, b);
        }
    for (int y = 0; y < H; y++) {
        int *l = labels.ptr<int>(y);
        for (int x = 0; x < W; x++)
            if (l[x] > 0)
                l[x] = find(l[x]);
    }
}

/* The regions of labels (1..n) as parts: box, mask, pixel count, whether one reaches the
 * border; those below min_area px left out (small). */
void to_parts(const cv::Mat &labels, int n, double min_area, std::vector<part> &parts,
              size_t &small)
{
    std::vector<cv::Rect> box((size_t)n + 1);
    std::vector<int> npx((size_t)n + 1, 0);
    std::vector<int> x0((size_t)n + 1, labels.cols), y0((size_t)n + 1, labels.rows),
        x1((size_t)n + 1, -1), y1((size_t)n + 1, -1);
    for (int y = 0; y < labels.rows; y++) {
        const int *l = labels.ptr<int>(y);
        for (int x = 0; x < labels.cols; x++) {
            const int i = l[x];
            if (i <= 0)
                continue;
            npx[(size_t)i]++;
            x0[(size_t)i] = std::min(x0[(size_t)i], x);
            x1[(size_t)i] = std::max(x1[(size_t)i], x);
            y0[(size_t)i] = std::min(y0[(size_t)i], y);
            y1[(size_t)i] = std::max(y1[(size_t)i], y);
        }
    }
    small = 0;
    for (int i = 1; i <= n; i++) {
        if (npx[(size_t)i] == 0)
            continue;
        if (npx[(size_t)i] < min_area) {
            small++;
            continue;
        }
        part p;
        p.box = cv::Rect(x0[(size_t)i], y0[(size_t)i], x1[(size_t)i] - x0[(size_t)i] + 1,
                         y1[(size_t)i] - y0[(size_t)i] + 1);
        p.mask = (labels(p.box) == i);
        p.npx = npx[(size_t)i];
        p.border = p.box.x == 0 || p.box.y == 0 || p.box.br().x == labels.cols ||
                   p.box.br().y == labels.rows;
        parts.push_back(std::move(p));
    }
}

} // namespace

size_t pile_parts(const cv::Mat &img, double scale, double min_area, int &gap_px,
                  std::vector<part> &parts, size_t &small)
{
    parts.clear();
    small = 0;
    gap_px = std::max(3, (int)std::lround(0.0135 * std::min(img.cols, img.rows)));
    cv::Mat sm;
    cv::GaussianBlur(luma(img, scale), sm, cv::Size(0, 0), 2.0, 2.0, cv::BORDER_REPLICATE);
    cv::Mat gap_depth;
    cv::morphologyEx(sm, gap_depth, cv::MORPH_BLACKHAT, disk(gap_px), cv::Point(-1, -1), 1,
                     cv::BORDER_REPLICATE);
    double t_gap = 0, per_unit = 1;
    const cv::Mat inner = interiors(gap_depth, min_area, t_gap);
    cv::Mat labels;
    const int n = cores(inner, labels);
    if (n <= 0)
        return 0;
    const cv::Mat everywhere(img.size(), CV_8U, cv::Scalar(255));
    const cv::Mat elev = relief(sm, gap_depth, per_unit);
    flood_from_markers(elev, everywhere, labels);
    merge_ungapped(elev, t_gap * per_unit, n, labels);
    to_parts(labels, n, min_area, parts, small);
    return (size_t)n;
}

} // namespace fc_img

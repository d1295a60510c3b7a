/* feedcov image front end: the mask's blobs grown into the pixels just below the threshold
 * (hysteresis). GPL-3.0-or-later.
 *
 * The threshold has to clear the tray's noise and texture, and where a particle's colour
 * lies near the tray's (a textured stone, a pale flake, a dark chip on a dark belt), part
 * of the particle falls below it: the blob is the particle's darker pieces. In the image
 * smoothed against noise those pixels still stand out at a lower threshold, and every
 * pixel above it that is connected to a blob joins the blob (hysteresis, as in Canny's
 * edge detector). A cast shadow's penumbra stands out at the lower threshold too and would
 * join particles through their shadows: where the shadow test is on (colour images,
 * shadow_ctx), shadow-like pixels are not added. What is added is the grown region
 * without its outer rim of one pixel: the low threshold reaches a pixel further into the
 * blurred edge than the threshold, and the particles are measured from the mask's edge
 * outwards (part.cpp), so that a rim added to a particle found whole would add the halo
 * a photo has round its particles to its area. */
#include <algorithm>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "kernel/parallel.hpp"
#include "segment/segment.hpp"

namespace fc_img
{

namespace
{

/* Pieces of one particle that the low threshold joins are joined (whether they are one
 * particle or several touching ones is the split stage's to decide, as for any blob). A
 * blob alone that grows by less than GROW_MIN px on average round its edge is a particle
 * the threshold found whole (its blurred rim is all the low threshold adds): it stays as
 * it is, so that the measurement of particles found whole does not change. */
const double GROW_MIN = 1.5;

/* Neighbours that the low threshold joins through the blurred gap between them are two
 * particles found whole: two blobs of at least WHOLE_MIN_AREA px, nearly convex (solidity
 * 0.9), keep their region from growing; pieces of one particle are small or not convex. */
const int WHOLE_MIN_AREA = 100;

bool nearly_convex(const cv::Mat &m)
{
    std::vector<std::vector<cv::Point>> cs;
    cv::findContours(m, cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    if (cs.size() != 1)
        return false;
    return pixel_solidity(cs[0], cv::countNonZero(m)) >= 0.9;
}

/* Whether a region of the low threshold's mask (reg, 255, in a window of the image with a
 * margin of one pixel round it; on: the blobs' pixels there) grows: it holds blobs, and
 * not two that look like particles found whole; where it holds one blob, that blob grows
 * by GROW_MIN px or more on average round its edge. */
bool keep_region(const cv::Mat &reg, const cv::Mat &on)
{
    const cv::Mat blobs = on & reg;
    cv::Mat lab, st, ct;
    const int nb = cv::connectedComponentsWithStats(blobs, lab, st, ct, 8, CV_32S) - 1;
    if (nb < 1)
        return false;
    if (nb >= 2) {
        int whole = 0;
        for (int b = 1; b <= nb && whole < 2; b++) {
            if (st.at<int>(b, cv::CC_STAT_AREA) < WHOLE_MIN_AREA)
                continue;
            const cv::Rect r(st.at<int>(b, cv::CC_STAT_LEFT), st.at<int>(b, cv::CC_STAT_TOP),
                             st.at<int>(b, cv::CC_STAT_WIDTH), st.at<int>(b, cv::CC_STAT_HEIGHT));
            whole += nearly_convex(lab(r) == b);
        }
        return whole < 2;
    }
    /* one blob: its edge pixels (a 4-neighbour outside it, or the image's edge) */
    const cv::Mat cross = cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3));
    cv::Mat core;
    cv::erode(blobs, core, cross, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    const double n0 = cv::countNonZero(blobs), edge = n0 - cv::countNonZero(core);
    return (double)cv::countNonZero(reg) - n0 > GROW_MIN * edge;
}

/* Sets the 8-connected region of 255 pixels of m that holds p to v (a flood fill whose
 * cost is the region's, not the image's, as cv::floodFill's is); returns its box. */
cv::Rect fill_region(cv::Mat &m, cv::Point p, unsigned char v, std::vector<cv::Point> &stack)
{
    int x0 = p.x, x1 = p.x, y0 = p.y, y1 = p.y;
    stack.assign(1, p);
    m.at<unsigned char>(p) = v;
    while (!stack.empty()) {
        const cv::Point q = stack.back();
        stack.pop_back();
        x0 = std::min(x0, q.x);
        x1 = std::max(x1, q.x);
        y0 = std::min(y0, q.y);
        y1 = std::max(y1, q.y);
        for (int dy = -1; dy <= 1; dy++)
            for (int dx = -1; dx <= 1; dx++) {
                const int x = q.x + dx, y = q.y + dy;
                if (x < 0 || y < 0 || x >= m.cols || y >= m.rows)
                    continue;
                unsigned char &c = m.at<unsigned char>(y, x);
                if (c == 255) {
                    c = v;
                    stack.push_back(cv::Point(x, y));
                }
            }
    }
    return cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
}

/* The candidates and the blobs in one: low (the low threshold's mask) cleared where a
 * pixel is shadow-like (colour k T of the tray's T, shadow_of), set to 255 in the blobs
 * (mask MASK_ON). */
template <typename T>
void candidates(const cv::Mat &sm, const shadow_ctx &c, const cv::Mat &mask, cv::Mat &low)
{
    parallel_ranges(cv::Range(0, sm.rows), [&](const cv::Range &r) {
        for (int y = r.start; y < r.end; y++) {
            const T *row = sm.ptr<T>(y);
            const unsigned char *m = mask.ptr<unsigned char>(y);
            unsigned char *l = low.ptr<unsigned char>(y);
            for (int x = 0; x < sm.cols; x++) {
                if (m[x] == MASK_ON) {
                    l[x] = 255;
                    continue;
                }
                if (!l[x])
                    continue;
                const float v[3] = {(float)(row[(size_t)x * 3] * c.scale),
                                    (float)(row[(size_t)x * 3 + 1] * c.scale),
                                    (float)(row[(size_t)x * 3 + 2] * c.scale)};
                double t[3], k, rr;
                c.bg->at(x + 0.5, y + 0.5, t);
                shadow_of(v, t, 3, k, rr);
                if (shadow_like(c, k, rr))
                    l[x] = 0;
            }
        }
    });
}

/* The seeds of growth in raster order: the pixels of low whose 3 x 3 neighbourhood is all
 * low (outside the image counts as low, as for cv::erode), not in a blob already. */
std::vector<cv::Point> seeds_of(const cv::Mat &low, const cv::Mat &mask)
{
    const int W = low.cols, H = low.rows;
    const int bands = std::max(1, std::min(H, 64));
    std::vector<std::vector<cv::Point>> found((size_t)bands);
    parallel_ranges(cv::Range(0, bands), [&](const cv::Range &r) {
        for (int b = r.start; b < r.end; b++)
            for (int y = (int)((long long)H * b / bands); y < (int)((long long)H * (b + 1) / bands);
                 y++) {
                const unsigned char *m = mask.ptr<unsigned char>(y), *l = low.ptr<unsigned char>(y);
                const unsigned char *up = y > 0 ? low.ptr<unsigned char>(y - 1) : nullptr,
                                    *dn = y + 1 < H ? low.ptr<unsigned char>(y + 1) : nullptr;
                for (int x = 0; x < W; x++) {
                    if (!l[x] || m[x] == MASK_ON)
                        continue;
                    bool all = true;
                    for (int dx = -1; dx <= 1 && all; dx++) {
                        const int xx = x + dx;
                        if (xx < 0 || xx >= W)
                            continue;
                        all = l[xx] && (!up || up[xx]) && (!dn || dn[xx]);
                    }
                    if (all)
                        found[(size_t)b].push_back(cv::Point(x, y));
                }
            }
    });
    std::vector<cv::Point> seeds;
    for (const std::vector<cv::Point> &f : found)
        seeds.insert(seeds.end(), f.begin(), f.end());
    return seeds;
}

} // namespace

size_t grow_blobs(const cv::Mat &sm, const background &bg, double t_high, double t_low,
                  double scale, const shadow_ctx &sc, cv::Mat &mask, double &t_used)
{
    const int W = mask.cols, H = mask.rows;
    /* the low threshold clears the smoothed image's noise as the faint particles' does
     * (weak.cpp) */
    t_low = std::max({t_low, 4.5 * smoothed_noise(sm, bg, scale), 2.5 * scale});
    t_used = 0;
    if (!(t_low < t_high))
        return 0;
    t_used = t_low;
    cv::Mat low(H, W, CV_8U);
    make_mask(sm, bg, t_low, scale, low);
    /* the candidates: over the low threshold only, not shadow-like; with the blobs */
    if (sm.depth() == CV_16U)
        candidates<uint16_t>(sm, sc, mask, low);
    else
        candidates<uint8_t>(sm, sc, mask, low);
    /* Only what lies inside a grown region's outer rim can be added: the pixels of low
     * whose 3 x 3 neighbourhood is all low, not in a blob already. Where there are none
     * (the candidates are rims of one pixel round blobs, as round particles found whole),
     * nothing is done; else each region that holds one is looked at on its own. */
    const cv::Mat k3 = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
    const std::vector<cv::Point> seeds = seeds_of(low, mask);
    size_t added = 0;
    const unsigned char CUR = 128, DONE = 64;
    std::vector<cv::Point> stack;
    for (const cv::Point &q : seeds) {
        if (low.at<unsigned char>(q) != 255)
            continue; /* its region was looked at */
        const cv::Rect r = fill_region(low, q, CUR, stack);
        const cv::Rect rp =
            cv::Rect(r.x - 1, r.y - 1, r.width + 2, r.height + 2) & cv::Rect(0, 0, W, H);
        const cv::Mat reg = low(rp) == CUR, on = mask(rp) == MASK_ON;
        if (keep_region(reg, on)) {
            cv::Mat in;
            cv::erode(reg, in, k3, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(255));
            in.setTo(cv::Scalar(0), on);
            cv::Mat mr = mask(rp);
            added += (size_t)cv::countNonZero(in);
            mr.setTo(cv::Scalar(MASK_ON), in);
        }
        low(rp).setTo(cv::Scalar(DONE), reg);
    }
    return added;
}

} // namespace fc_img

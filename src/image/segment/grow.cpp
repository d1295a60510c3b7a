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

/* A connected region of the low threshold's mask: its pixels, the blob pixels in it and
 * their edge pixels, whether it holds several blobs (first: one of them). */
struct comp {
    size_t n = 0, n0 = 0, edge = 0;
    int first = 0;
    bool several = false;
    int whole = 0; /* blobs in it that look like particles found whole */
};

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
    std::vector<cv::Point> h;
    cv::convexHull(cs[0], h);
    const double npx = cv::countNonZero(m);
    return npx / (cv::contourArea(h) + cv::arcLength(h, true) / 2 + 1) >= 0.9;
}

/* Clears the shadow-like pixels of low (colour k T of the tray's T, shadow_of). */
template <typename T> void drop_shadow_like(const cv::Mat &sm, const shadow_ctx &c, cv::Mat &low)
{
    parallel_ranges(cv::Range(0, sm.rows), [&](const cv::Range &r) {
        for (int y = r.start; y < r.end; y++) {
            const T *row = sm.ptr<T>(y);
            unsigned char *l = low.ptr<unsigned char>(y);
            for (int x = 0; x < sm.cols; x++) {
                if (!l[x])
                    continue;
                const float v[3] = {(float)(row[(size_t)x * 3] * c.scale),
                                    (float)(row[(size_t)x * 3 + 1] * c.scale),
                                    (float)(row[(size_t)x * 3 + 2] * c.scale)};
                double t[3], k, rr;
                c.bg->at(x + 0.5, y + 0.5, t);
                shadow_of(v, t, 3, k, rr);
                if (k >= c.kmin && k < c.kmax && rr <= c.eps)
                    l[x] = 0;
            }
        }
    });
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
    if (sm.depth() == CV_16U)
        drop_shadow_like<uint16_t>(sm, sc, low);
    else
        drop_shadow_like<uint8_t>(sm, sc, low);
    const cv::Mat on = mask == MASK_ON;
    low.setTo(cv::Scalar(255), on);
    cv::Mat lab0, lab, st0, ct0;
    const int n0 = cv::connectedComponentsWithStats(on, lab0, st0, ct0, 8, CV_32S);
    const int n = cv::connectedComponents(low, lab, 8, CV_32S);
    std::vector<comp> cs((size_t)n);
    std::vector<int> comp_of((size_t)n0, 0); /* each blob's region */
    for (int y = 0; y < H; y++) {
        const int *l = lab.ptr<int>(y), *l0 = lab0.ptr<int>(y);
        for (int x = 0; x < W; x++) {
            comp &c = cs[(size_t)l[x]];
            c.n++;
            if (l0[x] <= 0)
                continue;
            c.n0++;
            comp_of[(size_t)l0[x]] = l[x];
            if (c.first == 0)
                c.first = l0[x];
            else if (c.first != l0[x])
                c.several = true;
            /* an edge pixel of the blob: a 4-neighbour outside it */
            if (x == 0 || y == 0 || x == W - 1 || y == H - 1 || l0[x - 1] <= 0 || l0[x + 1] <= 0 ||
                lab0.at<int>(y - 1, x) <= 0 || lab0.at<int>(y + 1, x) <= 0)
                c.edge++;
        }
    }
    cs[0].n0 = 0;
    /* the blobs that look like particles found whole, in regions of several */
    for (int b = 1; b < n0; b++) {
        comp &c = cs[(size_t)comp_of[(size_t)b]];
        if (c.several && st0.at<int>(b, cv::CC_STAT_AREA) >= WHOLE_MIN_AREA) {
            const cv::Rect r(st0.at<int>(b, cv::CC_STAT_LEFT), st0.at<int>(b, cv::CC_STAT_TOP),
                             st0.at<int>(b, cv::CC_STAT_WIDTH), st0.at<int>(b, cv::CC_STAT_HEIGHT));
            c.whole += nearly_convex(lab0(r) == b);
        }
    }
    std::vector<unsigned char> keep((size_t)n, 0);
    for (int k = 1; k < n; k++) {
        const comp &c = cs[(size_t)k];
        if (c.n0 == 0 || c.n == c.n0 || c.whole >= 2)
            continue;
        keep[(size_t)k] = c.several || (double)(c.n - c.n0) > GROW_MIN * (double)c.edge;
    }
    /* the kept regions without their outer rim (one pixel): the blurred rim of the blobs
     * and of the particle they make is not added, where they are measured from */
    cv::Mat grown = cv::Mat::zeros(H, W, CV_8U);
    for (int y = 0; y < H; y++) {
        const int *l = lab.ptr<int>(y);
        unsigned char *g = grown.ptr<unsigned char>(y);
        for (int x = 0; x < W; x++)
            g[x] = keep[(size_t)l[x]] ? 255 : 0;
    }
    cv::Mat inner;
    cv::erode(grown, inner, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
    size_t added = 0;
    for (int y = 0; y < H; y++) {
        const unsigned char *in = inner.ptr<unsigned char>(y);
        unsigned char *m = mask.ptr<unsigned char>(y);
        for (int x = 0; x < W; x++)
            if (in[x] && m[x] != MASK_ON) {
                m[x] = MASK_ON;
                added++;
            }
    }
    return added;
}

} // namespace fc_img

/* feedcov image front end: particles too faint for the threshold, found in a smoothed
 * image. GPL-3.0-or-later.
 *
 * The threshold of mask.cpp is half of Otsu's where particles stand out well: right for
 * the particles that make Otsu's value, too high for the faint ones among them (dark grey
 * flakes on a dark belt, pale ones on a light tray). Averaged over a few pixels, the
 * background's noise falls by a factor of three or more while a particle's contrast
 * stays, so a faint particle stands out of a smoothed image (Gaussian, sigma 1 px) where
 * its pixels alone do not. Its pixels are added to the mask as weak (WEAK, or WEAK_SURE
 * where they lie well above the noise), away from the particles already found (a
 * smoothed edge's tail reaches a few px beyond it: 3 px off, the mask does not grow round
 * them nor bridge their gaps); a blob of weak pixels only is a particle if it holds a
 * sure one (blobs.cpp). */
#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "kernel/parallel.hpp"
#include "kernel/stats.hpp"
#include "segment/segment.hpp"

namespace fc_img
{

namespace
{

/* The colour distance of pixel x of a row (T samples, ch channels) from b. */
template <typename T>
inline double dist_px(const T *row, int x, int ch, const double *b, double scale)
{
    double q = 0;
    for (int k = 0; k < ch; k++) {
        const double v = row[(size_t)x * ch + k] * scale - b[k];
        q += v * v;
    }
    return std::sqrt(q);
}

template <typename T>
double smoothed_noise(const cv::Mat &sm, const background &bg, double scale, double &t_otsu)
{
    /* a grid of at most about 65 000 pixels */
    const int ch = sm.channels();
    const int step = std::max(1, (int)std::sqrt((double)sm.total() / 65536.0));
    big_vector<float> d;
    std::vector<float> dev[3];
    std::vector<cv::Point> at;
    for (int y = step / 2; y < sm.rows; y += step) {
        const T *row = sm.ptr<T>(y);
        for (int x = step / 2; x < sm.cols; x += step) {
            double b[3];
            bg.at(x + 0.5, y + 0.5, b);
            d.push_back((float)dist_px(row, x, ch, b, scale));
            at.push_back(cv::Point(x, y));
        }
    }
    double mx = 0;
    for (float v : d)
        mx = std::max(mx, (double)v);
    t_otsu = otsu(d, mx);
    /* per channel, the robust sd (1.4826 median absolute deviations) of the background
     * pixels' departures from the model */
    for (size_t i = 0; i < d.size(); i++) {
        if (!(d[i] <= t_otsu))
            continue;
        const T *row = sm.ptr<T>(at[i].y);
        double b[3];
        bg.at(at[i].x + 0.5, at[i].y + 0.5, b);
        for (int k = 0; k < ch; k++)
            dev[k].push_back((float)(row[(size_t)at[i].x * ch + k] * scale - b[k]));
    }
    double var = 0;
    for (int k = 0; k < ch; k++) {
        if (dev[k].empty())
            return 0;
        const double med = median_of(dev[k]);
        for (float &v : dev[k])
            v = (float)std::fabs(v - med);
        const double s = 1.4826 * median_of(dev[k]);
        var += s * s;
    }
    return std::sqrt(var / ch);
}

/* Whether a pixel of r lies within NEAR px (chessboard distance) of a pixel of mask, for
 * the pixels of r: the dilation of mask by a (2 NEAR + 1)-square, computed on r widened by
 * NEAR px (outside the image nothing is near, as for cv::dilate's border). */
const int NEAR = 3;
cv::Mat near_in(const cv::Mat &mask, const cv::Rect &r)
{
    const cv::Rect wide =
        cv::Rect(r.x - NEAR, r.y - NEAR, r.width + 2 * NEAR, r.height + 2 * NEAR) &
        cv::Rect(0, 0, mask.cols, mask.rows);
    cv::Mat src = mask(wide).clone(), d;
    cv::dilate(src, d,
               cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * NEAR + 1, 2 * NEAR + 1)));
    return d(cv::Rect(r.x - wide.x, r.y - wide.y, r.width, r.height));
}

/* The least q >= 0 with sqrt(q) > t: sqrt is correctly rounded, hence monotonic, so that
 * sqrt(q) > t exactly where q >= it. */
double sqrt_above(double t)
{
    double q = t > 0 ? t * t : 0;
    while (q > 0 && std::sqrt(std::nextafter(q, 0.0)) > t)
        q = std::nextafter(q, 0.0);
    while (!(std::sqrt(q) > t))
        q = std::nextafter(q, INFINITY);
    return q;
}

template <typename T>
void mark_weak(const cv::Mat &sm, const background &bg, double scale, double t_weak, double t_sure,
               const cv::Mat &found, cv::Mat &mask)
{
    const int ch = sm.channels(), W = sm.cols;
    /* a constant background and 8 bits: each channel's squared difference from a table
     * (the same double operations as dist_px, in the same order), compared with the
     * squares of the thresholds (sqrt_above); in grey the mark itself from a table */
    std::vector<double> lut;
    unsigned char mark1[256];
    const double qw = sqrt_above(t_weak), qs = sqrt_above(t_sure);
    if (!bg.surface && sizeof(T) == 1) {
        lut.resize((size_t)256 * ch);
        for (int k = 0; k < ch; k++)
            for (int v = 0; v < 256; v++) {
                const double d = v * scale - bg.c[k];
                lut[(size_t)k * 256 + (size_t)v] = d * d;
            }
        for (int v = 0; v < 256; v++) {
            const double dd = std::sqrt(lut[(size_t)v]);
            mark1[v] = dd > t_weak ? (dd > t_sure ? MASK_WEAK_SURE : MASK_WEAK) : 0;
        }
    }
    const double *L = lut.data();
    parallel_ranges(cv::Range(0, sm.rows), [&](const cv::Range &r) {
        const cv::Mat near = near_in(found, cv::Rect(0, r.start, sm.cols, r.end - r.start));
        for (int y = r.start; y < r.end; y++) {
            const T *row = sm.ptr<T>(y);
            const unsigned char *n = near.ptr<unsigned char>(y - r.start);
            unsigned char *m = mask.ptr<unsigned char>(y);
            if (L && ch == 1) {
                for (int x = 0; x < W; x++) {
                    const unsigned char c = mark1[row[x]];
                    if (c && !n[x])
                        m[x] = c;
                }
                continue;
            }
            if (L) {
                for (int x = 0; x < W; x++) {
                    const T *v = row + (size_t)x * 3;
                    const double q = L[v[0]] + L[256 + v[1]] + L[512 + v[2]];
                    if (q >= qw && !n[x])
                        m[x] = q >= qs ? MASK_WEAK_SURE : MASK_WEAK;
                }
                continue;
            }
            for (int x = 0; x < W; x++) {
                if (n[x])
                    continue;
                double b[3];
                bg.at(x + 0.5, y + 0.5, b);
                const double dd = dist_px(row, x, ch, b, scale);
                if (dd > t_weak)
                    m[x] = dd > t_sure ? MASK_WEAK_SURE : MASK_WEAK;
            }
        }
    });
}

/* The faint pixels into mask: the pixels of weak, and those its closing by se (a
 * (2 R + 1)-square element or smaller) adds, as MASK_WEAK, where no pixel of mask is near.
 * The closing is computed only in the tiles that hold a weak pixel within 2 R px
 * (elsewhere the closing of an empty neighbourhood is empty), each on the tile widened by
 * 2 R px (the dilation reaches R px, the erosion R more), so that it is the whole image's;
 * the pixels to set are collected first and set once every tile is done, so that each
 * tile sees mask as it was. */
void close_into(const cv::Mat &weak, const cv::Mat &se, int R, cv::Mat &mask)
{
    const int TILE = 256, W = weak.cols, H = weak.rows, M = 2 * R;
    const int nx = (W + TILE - 1) / TILE, ny = (H + TILE - 1) / TILE;
    struct px {
        int x, y;
        unsigned char v;
    };
    std::vector<std::vector<px>> add((size_t)nx * ny);
    parallel_ranges(cv::Range(0, nx * ny), [&](const cv::Range &r) {
        cv::Mat out;
        for (int i = r.start; i < r.end; i++) {
            const int x0 = (i % nx) * TILE, y0 = (i / nx) * TILE;
            const cv::Rect t(x0, y0, std::min(TILE, W - x0), std::min(TILE, H - y0));
            const cv::Rect wide = cv::Rect(t.x - M, t.y - M, t.width + 2 * M, t.height + 2 * M) &
                                  cv::Rect(0, 0, W, H);
            if (cv::countNonZero(weak(wide)) == 0)
                continue;
            const cv::Mat src = weak(wide).clone();
            cv::morphologyEx(src, out, cv::MORPH_CLOSE, se);
            const cv::Mat near = near_in(mask, t);
            for (int y = 0; y < t.height; y++) {
                const unsigned char *w = weak.ptr<unsigned char>(t.y + y) + t.x,
                                    *c = out.ptr<unsigned char>(t.y - wide.y + y) + (t.x - wide.x),
                                    *n = near.ptr<unsigned char>(y);
                for (int x = 0; x < t.width; x++)
                    if (!n[x] && (w[x] || c[x]))
                        add[(size_t)i].push_back(px{t.x + x, t.y + y, w[x] ? w[x] : MASK_WEAK});
            }
        }
    });
    for (const std::vector<px> &a : add)
        for (const px &p : a)
            mask.ptr<unsigned char>(p.y)[p.x] = p.v;
}

} // namespace

double smoothed_noise(const cv::Mat &sm, const background &bg, double scale)
{
    double t_otsu = 0;
    return sm.depth() == CV_16U ? smoothed_noise<uint16_t>(sm, bg, scale, t_otsu)
                                : smoothed_noise<uint8_t>(sm, bg, scale, t_otsu);
}

size_t add_weak_particles(const cv::Mat &sm, const background &bg, double scale, double t,
                          cv::Mat &mask, double &t_weak)
{
    const int ch = sm.channels();
    double t_otsu = 0;
    const double s = sm.depth() == CV_16U ? smoothed_noise<uint16_t>(sm, bg, scale, t_otsu)
                                          : smoothed_noise<uint8_t>(sm, bg, scale, t_otsu);
    /* the distance of background pixels is chi-distributed: beyond 4.5 sd (3 channels),
     * 4 sd (grey) for fewer than 1 in 1000 of them; sure at twice that */
    t_weak = std::max((ch == 1 ? 4.0 : 4.5) * s, 2.5 * scale);
    if (!(t_weak < t)) {
        t_weak = 0;
        return 0;
    }
    cv::Mat weak = cv::Mat::zeros(mask.size(), CV_8U);
    if (sm.depth() == CV_16U)
        mark_weak<uint16_t>(sm, bg, scale, t_weak, 2 * t_weak, mask, weak);
    else
        mark_weak<uint8_t>(sm, bg, scale, t_weak, 2 * t_weak, mask, weak);
    /* a faint particle's pixels pass the threshold in patches: gaps up to 4 px closed
     * (away from the particles already found), so that it is one blob, not fragments */
    close_into(weak, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5)), 2, mask);
    return 1;
}

} // namespace fc_img

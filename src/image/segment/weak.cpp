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

/* The grid of smoothed_noise: every step-th pixel of every step-th row from step / 2 on. */
int noise_step(const cv::Size &s)
{
    return std::max(1, (int)std::sqrt((double)s.area() / 65536.0));
}

/* smoothed_noise of an image of size sz whose row y (on the grid) row(y) gives. */
template <typename T, typename Row>
double smoothed_noise(cv::Size sz, int ch, const Row &row_of, const background &bg, double scale,
                      double &t_otsu)
{
    /* a grid of at most about 65 000 pixels */
    const int step = noise_step(sz);
    big_vector<float> d;
    std::vector<float> dev[3];
    std::vector<cv::Point> at;
    for (int y = step / 2; y < sz.height; y += step) {
        const T *row = row_of(y);
        for (int x = step / 2; x < sz.width; x += step) {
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
        const T *row = row_of(at[i].y);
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

template <typename T>
double smoothed_noise(const cv::Mat &sm, const background &bg, double scale, double &t_otsu)
{
    return smoothed_noise<T>(
        sm.size(), sm.channels(), [&](int y) { return sm.ptr<T>(y); }, bg, scale, t_otsu);
}

/* The image smoothed against noise (a Gaussian of sigma 1 px, the pixels outside the image
 * replicated), given whole (sm) or computed here a band of rows at a time: OpenCV's kernel
 * for sigma 1 reaches 3 px (4 at 16 bits), so a band computed from the rows HALO px round
 * it is the whole image's there, bit for bit. */
struct smoothed {
    const cv::Mat &img, &sm;
    static const int HALO = 4;

    /* rows [a, b) of the smoothed image */
    cv::Mat rows(int a, int b) const
    {
        if (!sm.empty())
            return sm.rowRange(a, b);
        const int a0 = std::max(0, a - HALO), b0 = std::min(img.rows, b + HALO);
        const cv::Mat src = img.rowRange(a0, b0).clone();
        cv::Mat out;
        cv::GaussianBlur(src, out, cv::Size(0, 0), 1.0, 1.0, cv::BORDER_REPLICATE);
        return out.rowRange(a - a0, b - a0);
    }
};

/* smoothed_noise of the smoothed image: its grid rows only are computed when it is not
 * given whole. */
template <typename T> double smoothed_noise(const smoothed &s, const background &bg, double scale)
{
    double t_otsu = 0;
    if (!s.img.empty() && s.sm.empty()) {
        const int step = noise_step(s.img.size());
        std::vector<int> ys;
        for (int y = step / 2; y < s.img.rows; y += step)
            ys.push_back(y);
        std::vector<cv::Mat> rows(ys.size());
        parallel_ranges(cv::Range(0, (int)ys.size()), [&](const cv::Range &r) {
            for (int i = r.start; i < r.end; i++)
                rows[(size_t)i] = s.rows(ys[(size_t)i], ys[(size_t)i] + 1).clone();
        });
        return smoothed_noise<T>(
            s.img.size(), s.img.channels(),
            [&](int y) { return rows[(size_t)((y - step / 2) / step)].template ptr<T>(0); }, bg,
            scale, t_otsu);
    }
    return smoothed_noise<T>(s.sm, bg, scale, t_otsu);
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

/* The faint pixels' marks: MASK_WEAK beyond t_weak, MASK_WEAK_SURE beyond t_sure, for the
 * pixels of the smoothed image far from the mask. */
template <typename T> class weak_marks
{
  public:
    weak_marks(const background &bg, double scale, double t_weak, double t_sure, int ch)
        : bg_(bg), scale_(scale), tw_(t_weak), ts_(t_sure), qw_(sqrt_above(t_weak)),
          qs_(sqrt_above(t_sure)), ch_(ch)
    {
        /* a constant background and 8 bits: each channel's squared difference from a table
         * (the same double operations as dist_px, in the same order), compared with the
         * squares of the thresholds (sqrt_above); in grey the mark itself from a table */
        if (!bg.surface && sizeof(T) == 1) {
            lut_.resize((size_t)256 * ch);
            for (int k = 0; k < ch; k++)
                for (int v = 0; v < 256; v++) {
                    const double d = v * scale - bg.c[k];
                    lut_[(size_t)k * 256 + (size_t)v] = d * d;
                }
            for (int v = 0; v < 256; v++) {
                const double dd = std::sqrt(lut_[(size_t)v]);
                mark1_[v] = dd > tw_ ? (dd > ts_ ? MASK_WEAK_SURE : MASK_WEAK) : 0;
            }
        }
    }

    /* Marks into m the pixels of row (image row y, W pixels) where n is 0. */
    void row(const T *row, const unsigned char *n, int y, int W, unsigned char *m) const
    {
        const double *L = lut_.data();
        if (L && ch_ == 1) {
            for (int x = 0; x < W; x++) {
                const unsigned char c = mark1_[row[x]];
                if (c && !n[x])
                    m[x] = c;
            }
        } else if (L) {
            for (int x = 0; x < W; x++) {
                const T *v = row + (size_t)x * 3;
                const double q = L[v[0]] + L[256 + v[1]] + L[512 + v[2]];
                if (q >= qw_ && !n[x])
                    m[x] = q >= qs_ ? MASK_WEAK_SURE : MASK_WEAK;
            }
        } else {
            for (int x = 0; x < W; x++) {
                if (n[x])
                    continue;
                double b[3];
                bg_.at(x + 0.5, y + 0.5, b);
                const double dd = dist_px(row, x, ch_, b, scale_);
                if (dd > tw_)
                    m[x] = dd > ts_ ? MASK_WEAK_SURE : MASK_WEAK;
            }
        }
    }

  private:
    const background &bg_;
    double scale_, tw_, ts_, qw_, qs_;
    int ch_;
    std::vector<double> lut_;
    unsigned char mark1_[256] = {};
};

/* The faint pixels into mask: those of the smoothed image beyond t_weak (MASK_WEAK_SURE
 * beyond t_sure), and those their closing by se (reaching R px each way) adds, as
 * MASK_WEAK, where no pixel of mask is near. Computed in bands of rows: a band's closing
 * is the whole image's if it is computed from the marks of the band widened by 2 R rows
 * (the dilation reaches R px, the erosion R more), which need the smoothed image there
 * only. The pixels to set are collected first and set once every band is done, so that
 * each band sees mask as it was. */
template <typename T>
void add_faint(const smoothed &s, const weak_marks<T> &marks, const cv::Mat &se, int R,
               cv::Mat &mask)
{
    const int W = mask.cols, H = mask.rows, BAND = 128, M = 2 * R;
    const int nb = (H + BAND - 1) / BAND;
    struct px {
        int x, y;
        unsigned char v;
    };
    std::vector<std::vector<px>> add((size_t)nb);
    parallel_ranges(cv::Range(0, nb), [&](const cv::Range &r) {
        cv::Mat weak, closed;
        for (int i = r.start; i < r.end; i++) {
            const int a = i * BAND, b = std::min(H, a + BAND);
            const int a0 = std::max(0, a - M), b0 = std::min(H, b + M);
            const cv::Mat sm = s.rows(a0, b0);
            const cv::Mat near = near_in(mask, cv::Rect(0, a0, W, b0 - a0));
            weak = cv::Mat::zeros(b0 - a0, W, CV_8U);
            for (int y = a0; y < b0; y++)
                marks.row(sm.ptr<T>(y - a0), near.ptr<unsigned char>(y - a0), y, W,
                          weak.ptr<unsigned char>(y - a0));
            if (cv::countNonZero(weak) == 0)
                continue;
            cv::morphologyEx(weak, closed, cv::MORPH_CLOSE, se);
            for (int y = a; y < b; y++) {
                const unsigned char *w = weak.ptr<unsigned char>(y - a0),
                                    *c = closed.ptr<unsigned char>(y - a0),
                                    *n = near.ptr<unsigned char>(y - a0);
                for (int x = 0; x < W; x++)
                    if (!n[x] && (w[x] || c[x]))
                        add[(size_t)i].push_back(px{x, y, w[x] ? w[x] : MASK_WEAK});
            }
        }
    });
    for (const std::vector<px> &v : add)
        for (const px &p : v)
            mask.ptr<unsigned char>(p.y)[p.x] = p.v;
}

template <typename T>
size_t add_weak(const smoothed &s, const background &bg, double scale, double t, cv::Mat &mask,
                double &t_weak)
{
    const int ch = s.img.channels();
    const double sd = smoothed_noise<T>(s, bg, scale);
    /* the distance of background pixels is chi-distributed: beyond 4.5 sd (3 channels),
     * 4 sd (grey) for fewer than 1 in 1000 of them; sure at twice that */
    t_weak = std::max((ch == 1 ? 4.0 : 4.5) * sd, 2.5 * scale);
    if (!(t_weak < t)) {
        t_weak = 0;
        return 0;
    }
    /* a faint particle's pixels pass the threshold in patches: gaps up to 4 px closed
     * (away from the particles already found), so that it is one blob, not fragments */
    add_faint<T>(s, weak_marks<T>(bg, scale, t_weak, 2 * t_weak, ch),
                 cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5)), 2, mask);
    return 1;
}

} // namespace

double smoothed_noise(const cv::Mat &sm, const background &bg, double scale)
{
    double t_otsu = 0;
    return sm.depth() == CV_16U ? smoothed_noise<uint16_t>(sm, bg, scale, t_otsu)
                                : smoothed_noise<uint8_t>(sm, bg, scale, t_otsu);
}

size_t add_weak_particles(const cv::Mat &img, const cv::Mat &sm, const background &bg, double scale,
                          double t, cv::Mat &mask, double &t_weak)
{
    const smoothed s{img, sm};
    return img.depth() == CV_16U ? add_weak<uint16_t>(s, bg, scale, t, mask, t_weak)
                                 : add_weak<uint8_t>(s, bg, scale, t, mask, t_weak);
}

} // namespace fc_img

/* feedcov image front end: textured particles made whole from a smoothed image.
 * GPL-3.0-or-later.
 *
 * A particle whose texture reaches down to the background's colour (dark grey stone on a
 * dark belt, speckled grains) passes the threshold only in pieces: ragged fragments with
 * gaps, which the blob stage would count as several small particles or reject. Averaged
 * over a few pixels (2 x 2 means smoothed by 1 px, about a Gaussian of 2 px) its texture
 * cancels and, with the noise, the
 * threshold can fall: there it is one region. A region of the smoothed image's mask that
 * holds three raw pieces or more and that the raw mask covers by less than 60 % is a
 * particle in pieces, and is filled whole; a clean particle, or two close ones, blurred
 * into a wider region, are one or two pieces, and are left as the raw mask has them. */
#include <algorithm>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "kernel/parallel.hpp"
#include "segment/segment.hpp"

namespace fc_img
{

namespace
{

const double COVERED = 0.6;

/* The raw mask's share of each of the n regions of lab, from its 2 x 2 means (a band of
 * rows at a time: each mean is of its own 2 x 2 pixels, and the raw mask is not copied
 * whole). */
std::vector<double> raw_share(const cv::Mat &lab, int n, const cv::Mat &mask)
{
    cv::Mat fr(lab.size(), CV_8U);
    const int BAND = 64;
    parallel_ranges(cv::Range(0, (lab.rows + BAND - 1) / BAND), [&](const cv::Range &r) {
        for (int i = r.start; i < r.end; i++) {
            const int a = i * BAND, b = std::min(lab.rows, a + BAND);
            const cv::Mat on = mask(cv::Rect(0, 2 * a, lab.cols * 2, 2 * (b - a))) != 0;
            cv::Mat d = fr.rowRange(a, b);
            cv::resize(on, d, d.size(), 0, 0, cv::INTER_AREA);
        }
    });
    std::vector<double> raw((size_t)n, 0.0);
    for (int y = 0; y < lab.rows; y++) {
        const int *l = lab.ptr<int>(y);
        const unsigned char *f = fr.ptr<unsigned char>(y);
        for (int x = 0; x < lab.cols; x++)
            if (l[x] > 0)
                raw[(size_t)l[x]] += f[x] / 255.0;
    }
    return raw;
}

/* Each candidate region of lab (covered less than COVERED, at least min_area at full
 * resolution) checked at full resolution: in pieces if the raw mask holds three or more
 * there (a clean particle, or two close ones, blurred into a wider region, are one or two),
 * and then filled whole. A region's check reads the raw mask at its own pixels only and
 * its filling writes them only, so the checks run in parallel and the fillings follow.
 * Returns the regions filled. */
size_t fill_regions(const cv::Mat &lab, const cv::Mat &stats, const std::vector<double> &raw,
                    double min_area, cv::Mat &mask)
{
    std::vector<int> cand;
    for (int i = 1; i < stats.rows; i++) {
        const int a = stats.at<int>(i, cv::CC_STAT_AREA);
        if (4.0 * a >= min_area && raw[(size_t)i] < COVERED * a)
            cand.push_back(i);
    }
    auto box_of = [&](int i) {
        return cv::Rect(
            stats.at<int>(i, cv::CC_STAT_LEFT) * 2, stats.at<int>(i, cv::CC_STAT_TOP) * 2,
            stats.at<int>(i, cv::CC_STAT_WIDTH) * 2, stats.at<int>(i, cv::CC_STAT_HEIGHT) * 2);
    };
    std::vector<unsigned char> pieces(cand.size(), 0);
    parallel_ranges(cv::Range(0, (int)cand.size()), [&](const cv::Range &r) {
        cv::Mat in, rl;
        for (int c = r.start; c < r.end; c++) {
            const int i = cand[(size_t)c];
            if (!(raw[(size_t)i] > 0))
                continue; /* no raw pixel in the region: no piece */
            const cv::Rect box = box_of(i);
            in.create(box.size(), CV_8U);
            for (int y = 0; y < box.height; y++) {
                const int *l = lab.ptr<int>((box.y + y) / 2) + box.x / 2;
                const unsigned char *m = mask.ptr<unsigned char>(box.y + y) + box.x;
                unsigned char *d = in.ptr<unsigned char>(y);
                for (int x = 0; x < box.width; x++)
                    d[x] = l[x / 2] == i && m[x] ? 255 : 0;
            }
            pieces[(size_t)c] = cv::connectedComponents(in, rl, 8, CV_32S) - 1 >= 3;
        }
    });
    size_t filled = 0;
    for (size_t c = 0; c < cand.size(); c++) {
        if (!pieces[c])
            continue;
        const int i = cand[c];
        const cv::Rect box = box_of(i);
        for (int y = 0; y < box.height; y++) {
            const int *l = lab.ptr<int>((box.y + y) / 2) + box.x / 2;
            unsigned char *m = mask.ptr<unsigned char>(box.y + y) + box.x;
            for (int x = 0; x < box.width; x++)
                if (l[x / 2] == i)
                    m[x] = MASK_ON;
        }
        filled++;
    }
    return filled;
}

} // namespace

size_t fill_textured(const cv::Mat &img, const background &bg, double scale, double t,
                     double min_area, cv::Mat &mask, double &t_s)
{
    t_s = 0;
    /* At half the resolution (2 x 2 means) smoothed by 1 px: about the image smoothed by
     * 2 px, at a quarter of the cost; the background's surface at the same scale. */
    if (img.cols < 32 || img.rows < 32 || (bg.surface && bg.tile % 2))
        return 0;
    background bh = bg;
    if (bh.surface)
        bh.tile /= 2;
    cv::Mat half, sm;
    cv::resize(img, half, cv::Size(img.cols / 2, img.rows / 2), 0, 0, cv::INTER_AREA);
    cv::GaussianBlur(half, sm, cv::Size(0, 0), 1.0, 1.0, cv::BORDER_REPLICATE);
    half.release();
    /* as for faint particles (weak.cpp): beyond 4.5 sd of the smoothed background's
     * noise (4 in grey) for fewer than 1 in 1000 background pixels */
    t_s = std::min(t, std::max((img.channels() == 1 ? 4.0 : 4.5) * smoothed_noise(sm, bh, scale),
                               2.5 * scale));
    cv::Mat m2(sm.size(), CV_8U), lab, stats, cent;
    make_mask(sm, bh, t_s, scale, m2);
    sm.release();
    const int n = cv::connectedComponentsWithStats(m2, lab, stats, cent, 8, CV_32S);
    m2.release();
    return fill_regions(lab, stats, raw_share(lab, n, mask), min_area, mask);
}

} // namespace fc_img

/* feedcov image front end: textured particles made whole from a smoothed image.
 * GPL-3.0-or-later.
 *
 * A particle whose texture reaches down to the background's colour (dark grey stone on a
 * dark belt, speckled grains) passes the threshold only in pieces: ragged fragments with
 * gaps, which the blob stage would count as several small particles or reject. Averaged
 * over a few pixels (Gaussian, sigma 2 px) its texture cancels and, with the noise, the
 * threshold can fall: there it is one region. A region of the smoothed image's mask that
 * holds three raw pieces or more and that the raw mask covers by less than 60 % is a
 * particle in pieces, and is filled whole; a clean particle, or two close ones, blurred
 * into a wider region, are one or two pieces, and are left as the raw mask has them. */
#include <algorithm>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "segment/segment.hpp"

namespace fc_img
{

size_t fill_textured(const cv::Mat &img, const background &bg, double scale, double t,
                     double min_area, cv::Mat &mask, double &t_s)
{
    const double SIGMA = 2.0, COVERED = 0.6;
    cv::Mat sm, m2(img.size(), CV_8U), lab, stats, cent;
    cv::GaussianBlur(img, sm, cv::Size(0, 0), SIGMA, SIGMA, cv::BORDER_REPLICATE);
    /* as for faint particles (weak.cpp): beyond 4.5 sd of the smoothed background's
     * noise (4 in grey) for fewer than 1 in 1000 background pixels */
    t_s = std::min(t, std::max((img.channels() == 1 ? 4.0 : 4.5) * smoothed_noise(sm, bg, scale),
                               2.5 * scale));
    make_mask(sm, bg, t_s, scale, m2);
    sm.release();
    const int n = cv::connectedComponentsWithStats(m2, lab, stats, cent, 8, CV_32S);
    /* per region: the raw mask's pixels in it, and the raw pieces (each counted in the
     * region its first pixel lies in) */
    cv::Mat rlab;
    cv::Mat on = mask != 0;
    const int nr = cv::connectedComponents(on, rlab, 8, CV_32S);
    std::vector<int> raw((size_t)n, 0), pieces((size_t)n, 0);
    std::vector<char> seen((size_t)nr, 0);
    for (int y = 0; y < mask.rows; y++) {
        const int *l = lab.ptr<int>(y), *q = rlab.ptr<int>(y);
        for (int x = 0; x < mask.cols; x++) {
            if (l[x] <= 0 || q[x] <= 0)
                continue;
            raw[(size_t)l[x]]++;
            if (!seen[(size_t)q[x]]) {
                seen[(size_t)q[x]] = 1;
                pieces[(size_t)l[x]]++;
            }
        }
    }
    /* in pieces: three or more, covering less than COVERED of the region (one particle,
     * or two close ones, blurred into a wider region, are not) */
    std::vector<char> fill((size_t)n, 0);
    size_t filled = 0;
    for (int i = 1; i < n; i++) {
        const int a = stats.at<int>(i, cv::CC_STAT_AREA);
        if (a >= min_area && pieces[(size_t)i] >= 3 && raw[(size_t)i] < COVERED * a) {
            fill[(size_t)i] = 1;
            filled++;
        }
    }
    if (filled == 0)
        return 0;
    for (int y = 0; y < mask.rows; y++) {
        const int *l = lab.ptr<int>(y);
        unsigned char *m = mask.ptr<unsigned char>(y);
        for (int x = 0; x < mask.cols; x++)
            if (l[x] > 0 && fill[(size_t)l[x]])
                m[x] = MASK_ON;
    }
    return filled;
}

} // namespace fc_img

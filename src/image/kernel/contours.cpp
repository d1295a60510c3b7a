/* feedcov image front end: outer contours traced in parallel bands. GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>
#include <vector>
#include <climits>
#include <opencv2/imgproc.hpp>
#include "kernel/parallel.hpp"
#include "image_impl.hpp"

namespace fc_img
{

namespace
{

struct span {
    int top, bottom; /* first and last row */
};

span rows_of(const std::vector<cv::Point> &c)
{
    span s{INT_MAX, INT_MIN};
    for (const cv::Point &q : c) {
        s.top = std::min(s.top, q.y);
        s.bottom = std::max(s.bottom, q.y);
    }
    return s;
}

/* findContours' order: by the first point (the blob's top-left pixel, where the raster
 * scan meets it), last found first. */
bool traced_before(const std::vector<cv::Point> &a, const std::vector<cv::Point> &b)
{
    return a[0].y > b[0].y || (a[0].y == b[0].y && a[0].x > b[0].x);
}

typedef std::vector<std::vector<cv::Point>> contours;

/* The cut k whose core holds span s whole, or 0. */
int in_core(const std::vector<span> &core, int nb, const span &s)
{
    for (int k = 1; k < nb; k++)
        if (s.top >= core[(size_t)k].top && s.bottom <= core[(size_t)k].bottom)
            return k;
    return 0;
}

/* The bands' pieces that touch a cut (touches), and for each cut k (between bands k - 1
 * and k) the rows they span: the core, where blobs are traced again across the cut.
 * False where that does not work: a blob taller than a band, two cores that meet. */
bool find_cores(const std::vector<contours> &band, const std::vector<int> &cut, int nb,
                std::vector<span> &core, std::vector<std::vector<char>> &touches)
{
    core.assign((size_t)nb + 1, span{INT_MAX, INT_MIN});
    touches.assign((size_t)nb, {});
    bool simple = true;
    for (int b = 0; b < nb; b++) {
        touches[(size_t)b].assign(band[(size_t)b].size(), 0);
        for (size_t i = 0; i < band[(size_t)b].size(); i++) {
            span s = rows_of(band[(size_t)b][i]);
            bool up = b > 0 && s.top == cut[(size_t)b],
                 down = b + 1 < nb && s.bottom == cut[(size_t)b + 1] - 1;
            if (up && down)
                simple = false; /* a blob taller than a band: not handled here */
            for (int k : {up ? b : -1, down ? b + 1 : -1})
                if (k > 0) {
                    core[(size_t)k].top = std::min(core[(size_t)k].top, s.top);
                    core[(size_t)k].bottom = std::max(core[(size_t)k].bottom, s.bottom);
                }
            touches[(size_t)b][i] = up || down;
        }
    }
    for (int k = 1; k + 1 < nb; k++)
        if (core[(size_t)k].top <= core[(size_t)k].bottom &&
            core[(size_t)k + 1].top <= core[(size_t)k + 1].bottom &&
            core[(size_t)k].bottom + 1 >= core[(size_t)k + 1].top)
            simple = false; /* two cores meet */
    return simple;
}

/* The blobs of the cores' tracing (again) on the two rows at their cut (across it or
 * only touching it), then the bands' other blobs: one that lies in a core is kept only if
 * the core's tracing found it too (else it sits in a hole of a blob across the cut). The
 * contours are moved into cs. */
void merge_bands(std::vector<contours> &band, const std::vector<std::vector<char>> &touches,
                 std::vector<contours> &again, const std::vector<span> &core,
                 const std::vector<int> &cut, int nb, contours &cs)
{
    for (int k = 1; k < nb; k++)
        for (auto &c : again[(size_t)k]) {
            span s = rows_of(c);
            if (s.top <= cut[(size_t)k] && s.bottom >= cut[(size_t)k] - 1 &&
                in_core(core, nb, s) == k)
                cs.push_back(std::move(c));
        }
    for (int b = 0; b < nb; b++)
        for (size_t i = 0; i < band[(size_t)b].size(); i++) {
            if (touches[(size_t)b][i])
                continue;
            auto &c = band[(size_t)b][i];
            int k = in_core(core, nb, rows_of(c));
            if (k) {
                bool seen = false;
                for (const auto &d : again[(size_t)k])
                    if (!d.empty() && d[0] == c[0]) {
                        seen = true;
                        break;
                    }
                if (!seen)
                    continue;
            }
            cs.push_back(std::move(c));
        }
}

} // namespace

void outer_contours(const cv::Mat &mask, std::vector<std::vector<cv::Point>> &cs, int bands,
                    double min_pixels, int band_rows)
{
    const int H = mask.rows;
    const int nb = std::max(1, std::min(bands, H / std::max(band_rows, 1)));
    cs.clear();
    if (nb < 2 || (double)mask.total() < min_pixels) {
        cv::findContours(mask, cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
        return;
    }
    std::vector<int> cut((size_t)nb + 1);
    for (int b = 0; b <= nb; b++)
        cut[(size_t)b] = (int)((long long)H * b / nb);
    std::vector<std::vector<std::vector<cv::Point>>> band((size_t)nb);
    parallel_ranges(cv::Range(0, nb), [&](const cv::Range &r) {
        for (int b = r.start; b < r.end; b++)
            cv::findContours(mask.rowRange(cut[(size_t)b], cut[(size_t)b + 1]), band[(size_t)b],
                             cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE,
                             cv::Point(0, cut[(size_t)b]));
    });
    std::vector<span> core;
    std::vector<std::vector<char>> touches;
    if (!find_cores(band, cut, nb, core, touches)) {
        cv::findContours(mask, cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
        return;
    }
    /* each core traced again, one row more on either side, the whole width: its blobs
     * that lie in the core are whole there, and nested as in the whole image (a blob cut
     * by the core's edge can only open holes, never close one) */
    std::vector<std::vector<std::vector<cv::Point>>> again((size_t)nb + 1);
    parallel_ranges(cv::Range(1, nb), [&](const cv::Range &rk) {
        for (int k = rk.start; k < rk.end; k++) {
            const span &c = core[(size_t)k];
            if (c.top > c.bottom)
                continue;
            int a = std::max(0, c.top - 1), e = std::min(H, c.bottom + 2);
            cv::findContours(mask.rowRange(a, e), again[(size_t)k], cv::RETR_EXTERNAL,
                             cv::CHAIN_APPROX_NONE, cv::Point(0, a));
        }
    });
    merge_bands(band, touches, again, core, cut, nb, cs);
    std::sort(cs.begin(), cs.end(), traced_before);
}

} // namespace fc_img

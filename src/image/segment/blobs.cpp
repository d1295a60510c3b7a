/* feedcov image front end: the mask's blobs and their parts (filled, split, tested against
 * the border). GPL-3.0-or-later. */
#include <algorithm>
#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "kernel/parallel.hpp"
#include "segment/segment.hpp"

namespace fc_img
{

blob_set::blob_set(const cv::Mat &mask, const fc_image_options &o, const shadow_ctx *sc)
    : o_(o), mask_(mask), sc_(sc), W_(mask.cols), H_(mask.rows)
{
    /* two bands per thread: cv::findContours copies its input, and a thread's second band
     * reuses the memory of its first's copy instead of faulting in fresh pages; more bands
     * trace more rows again round the cuts (docs/performance.md has the figures) */
    outer_contours(mask, cs_, std::min(2 * thread_budget::current(), 8));
    for (size_t i = 0; i < cs_.size(); i++) {
        cv::Rect b = cv::boundingRect(cs_[i]);
        if ((double)b.width * b.height < o.min_area_px)
            tiny_.push_back((int)i);
        else
            candidates_.push_back((int)i);
    }
    per_.resize(candidates_.size());
    per_cuts_.resize(candidates_.size());
    per_small_.assign(candidates_.size(), 0);
    per_border_.assign(candidates_.size(), 0);
    per_shadow_.assign(candidates_.size(), 0);
    static std::atomic<unsigned long> calls{0};
    call_ = ++calls;
}

blob_set::~blob_set() = default;

/* The pool of the calling thread for this blob set: a thread takes its pool from the
 * registry the first time it works for this set. */
block_pool &blob_set::pool_of_thread()
{
    thread_local unsigned long tl_call = 0;
    thread_local block_pool *tl_pool = nullptr;
    if (tl_call != call_) {
        std::lock_guard<std::mutex> lock(pools_mx_);
        pools_.push_back(std::make_unique<block_pool>());
        tl_pool = pools_.back().get();
        tl_call = call_;
    }
    return *tl_pool;
}

bool blob_set::at_border(const cv::Rect &b, int r) const
{
    return b.x < r || b.y < r || b.x + b.width - 1 + r > W_ - 1 || b.y + b.height - 1 + r > H_ - 1;
}

/* npx over the pixels of hull h grown by half a pixel. */
static double hull_solidity(const std::vector<cv::Point> &h, double npx)
{
    return npx / (cv::contourArea(h) + cv::arcLength(h, true) / 2 + 1);
}

double pixel_solidity(const std::vector<cv::Point> &c, double npx)
{
    std::vector<cv::Point> h;
    cv::convexHull(c, h);
    return hull_solidity(h, npx);
}

/* A filled contour's solidity, pixel_solidity at most 1, and 1 for a hull of fewer than
 * three points. */
static double contour_solidity(const std::vector<cv::Point> &c, int npx)
{
    std::vector<cv::Point> h;
    cv::convexHull(c, h);
    if (h.size() < 3)
        return 1.0;
    return std::min(1.0, hull_solidity(h, npx));
}

/* The highest mask value in the blob (filled mask m over box b): MASK_ON, a pixel over the
 * threshold; MASK_WEAK_SURE, a faint particle's; MASK_WEAK, noise only. */
unsigned char blob_set::level(const cv::Rect &b, const cv::Mat &m) const
{
    unsigned char top = 0;
    for (int y = 0; y < b.height; y++) {
        const unsigned char *a = mask_.ptr<unsigned char>(b.y + y) + b.x,
                            *f = m.ptr<unsigned char>(y);
        for (int x = 0; x < b.width; x++)
            if (f[x])
                top = std::max(top, a[x]);
    }
    return top;
}

/* Fills (and splits) candidate ci for a ring of r px. */
void blob_set::fill(size_t ci, int r)
{
    const double dmin_abs = o_.split == FC_IMAGE_ON ? 1.0 : 2.0,
                 dmin_rel = o_.split == FC_IMAGE_ON ? 0.0 : 0.15;
    block_pool &pool = pool_of_thread();
    per_[ci].clear();
    per_cuts_[ci].clear();
    per_small_[ci] = per_border_[ci] = 0;
    const std::vector<cv::Point> &c = cs_[(size_t)candidates_[ci]];
    cv::Rect b = cv::boundingRect(c);
    cv::Mat m = cv::Mat::zeros(b.height, b.width, CV_8U);
    std::vector<std::vector<cv::Point>> one(1, c);
    cv::drawContours(m, one, 0, cv::Scalar(255), cv::FILLED, cv::LINE_8, cv::noArray(), 0, -b.tl());
    int npx = cv::countNonZero(m);
    const unsigned char lev = level(b, m);
    if (npx < o_.min_area_px || lev < MASK_WEAK_SURE) {
        per_small_[ci] = 1;
        return;
    }
    /* a blob that reaches the border is split too: its parts that do not are whole
     * particles (a cluster of touching particles reaches the border far more often than
     * any one of them) */
    const bool border = at_border(b, r);
    per_border_[ci] = border;
    std::vector<cv::Mat> ms;
    std::vector<cv::Point> offs;
    /* the cast shadow off, where colour tells it (shadow.cpp) */
    std::vector<cv::Mat> pm;
    std::vector<cv::Point> po;
    per_shadow_[ci] = 0;
    /* a convex blob is one particle, its shadow or not: the measurement sees through
     * the shadow (part.cpp); only shadows that join particles into a blob that is not
     * convex are taken off */
    const bool whole =
        !(sc_ && contour_solidity(c, npx) < 0.9 && remove_shadow(*sc_, m, b.tl(), pm, po));
    if (whole) {
        pm.assign(1, m);
        po.assign(1, b.tl());
    } else {
        per_shadow_[ci] = 1;
        if (pm.empty()) {
            per_small_[ci] = 1;
            return;
        }
    }
    for (size_t q = 0; q < pm.size(); q++) {
        const int n = whole ? npx : cv::countNonZero(pm[q]);
        /* a faint blob's outline is ragged with noise: its concavities are not evidence */
        if (o_.split != FC_IMAGE_OFF && lev == MASK_ON) {
            split_blob(pm[q], po[q], dmin_abs, dmin_rel, o_.min_area_px, o_.split == FC_IMAGE_AUTO,
                       0, ms, offs, per_cuts_[ci], whole ? &c : nullptr, (double)n);
        } else {
            ms.push_back(pm[q]);
            offs.push_back(po[q]);
        }
    }
    for (size_t k = 0; k < ms.size(); k++) {
        part p;
        cv::Rect pr = cv::boundingRect(ms[k]);
        p.box = cv::Rect(offs[k] + pr.tl(), pr.size());
        p.border = border && at_border(p.box, r);
        if (p.border && !o_.keep_border) {
            /* left out, but listed: the part's pixels, for the overlay and the count */
            p.mask = ms[k](pr).clone();
            per_[ci].push_back(std::move(p));
            continue;
        }
        /* a blob not split keeps the pixel count taken above */
        const bool tight = pr.size() == ms[k].size();
        p.mask =
            cv::Mat(pr.height, pr.width, CV_8U, pool.take((size_t)pr.width * (size_t)pr.height));
        ms[k](pr).copyTo(p.mask);
        p.split = ms.size() > 1;
        p.npx = tight && ms.size() == 1 && whole ? npx : cv::countNonZero(p.mask);
        per_[ci].push_back(std::move(p));
    }
}

void blob_set::parts_for_ring(int r, bool keep_image, blob_parts &out)
{
    if (!filled_) {
        parallel_ranges(cv::Range(0, (int)candidates_.size()), [&](const cv::Range &rg) {
            for (int ci = rg.start; ci < rg.end; ci++)
                fill((size_t)ci, r);
        });
        filled_ = true;
    } else {
        /* another ring: the blobs near the border, for this ring or the one they were
         * filled for, filled again (their parts' border tests change) */
        for (size_t ci = 0; ci < candidates_.size(); ci++)
            if (!per_small_[ci] &&
                (per_border_[ci] || at_border(cv::boundingRect(cs_[(size_t)candidates_[ci]]), r)))
                fill(ci, r);
    }
    /* collect in order */
    out = blob_parts();
    out.rejected_small = tiny_.size();
    if (keep_image)
        for (int i : tiny_)
            out.small.push_back(cs_[(size_t)i]);
    {
        size_t np = 0; /* reserved: grown by doubling, parts were copied and faulted in */
        for (size_t ci = 0; ci < candidates_.size(); ci++)
            np += per_[ci].size();
        out.parts.reserve(np);
    }
    for (size_t ci = 0; ci < candidates_.size(); ci++) {
        const std::vector<cv::Point> &c = cs_[(size_t)candidates_[ci]];
        out.shadows += per_shadow_[ci];
        if (per_small_[ci]) {
            out.rejected_small++;
            if (keep_image)
                out.small.push_back(c);
            continue;
        }
        size_t kept = 0;
        for (const part &q : per_[ci])
            kept += !(q.border && !o_.keep_border);
        if (kept == 0) {
            out.rejected_border += per_[ci].size();
            if (keep_image)
                out.border.push_back(c);
            continue;
        }
        int bi = -1;
        if (per_[ci].size() > 1) {
            out.split_blobs++;
            out.split_parts += per_[ci].size();
            bi = (int)out.blob_cuts.size();
            out.blob_cuts.push_back(per_cuts_[ci]);
            if (keep_image)
                out.cuts.insert(out.cuts.end(), per_cuts_[ci].begin(), per_cuts_[ci].end());
        } else if (per_[ci][0].border && keep_image) {
            out.border.push_back(c);
        }
        for (const part &q : per_[ci]) {
            if (q.border && !o_.keep_border) {
                out.rejected_border++;
                if (keep_image) {
                    std::vector<std::vector<cv::Point>> pc;
                    cv::findContours(q.mask, pc, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE,
                                     q.box.tl());
                    out.border.insert(out.border.end(), pc.begin(), pc.end());
                }
                continue;
            }
            out.parts.push_back(q); /* a copy: per_ keeps its parts for another ring */
            out.parts.back().blob = bi;
        }
    }
}

} // namespace fc_img

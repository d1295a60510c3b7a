/* feedcov image front end: splitting blobs of touching particles at their concavities.
 * GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>
#include <vector>
#include <opencv2/imgproc.hpp>
#include "segment/segment.hpp"

namespace fc_img
{

namespace
{

/* Solidity of a mask's largest blob: its outline's area over its hull's (pixel-centre
 * polygons). */
double mask_solidity(const cv::Mat &m)
{
    std::vector<std::vector<cv::Point>> cs;
    cv::findContours(m, cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    double best = 0, sol = 1;
    for (const auto &c : cs) {
        const double a = cv::contourArea(c);
        if (a <= best)
            continue;
        std::vector<cv::Point> h;
        cv::convexHull(c, h);
        const double ah = cv::contourArea(h);
        best = a;
        sol = ah > 0 ? a / ah : 1;
    }
    return sol;
}

/* A concavity: its depth in px and its deepest point in the mask's frame. */
typedef std::pair<double, cv::Point> concavity;

/* The concavities of contour cb (in the frame shifted by shift from the mask's): the deep
 * ones (at least dmin) and, with check_parts, the shallow ones (at least 1 px). */
void concavities(const std::vector<cv::Point> &cb, cv::Point shift, double dmin, bool check_parts,
                 std::vector<concavity> &deep, std::vector<concavity> &shallow)
{
    std::vector<cv::Vec4i> defects;
    std::vector<int> hull;
    cv::convexHull(cb, hull, false, false);
    if (hull.size() >= 3) {
        try {
            cv::convexityDefects(cb, hull, defects);
        } catch (const cv::Exception &) {
            defects.clear();
        }
    }
    for (const cv::Vec4i &d : defects) {
        if (d[3] / 256.0 >= dmin)
            deep.push_back({d[3] / 256.0, cb[(size_t)d[2]] - shift});
        else if (check_parts && d[3] / 256.0 >= 1.0)
            shallow.push_back({d[3] / 256.0, cb[(size_t)d[2]] - shift});
    }
}

/* The cut: of the six deepest concavities the pair with the shortest cut per summed depth;
 * with one_deep, the deep one and the shallow one with the shortest cut per depth, if that
 * is at most 2. False: no cut. */
bool best_cut(std::vector<concavity> &deep, const std::vector<concavity> &shallow, bool one_deep,
              cv::Point &pa, cv::Point &pb)
{
    std::sort(deep.begin(), deep.end(),
              [](const auto &a, const auto &b) { return a.first > b.first; });
    if (deep.size() > 6)
        deep.resize(6);
    double bestq = INFINITY;
    for (size_t i = 0; i < deep.size(); i++)
        for (size_t j = i + 1; j < deep.size(); j++) {
            double len = cv::norm(deep[i].second - deep[j].second);
            double q = len / (deep[i].first + deep[j].first);
            if (q < bestq) {
                bestq = q;
                pa = deep[i].second;
                pb = deep[j].second;
            }
        }
    if (!one_deep)
        return true;
    for (const auto &sh : shallow) {
        double len = cv::norm(deep[0].second - sh.second);
        double q = len / (deep[0].first + sh.first);
        if (q < bestq) {
            bestq = q;
            pa = deep[0].second;
            pb = sh.second;
        }
    }
    return bestq <= 2.0;
}

} // namespace

/* Splits a blob mask at pairs of deep concavities, recursively. outer, if not null, is the
 * mask's outer contour in the frame where the mask's origin is off (the caller's contour
 * of the whole image: what findContours would trace on the mask, shifted by off, checked
 * identical on every blob of the test scenes), saving its tracing at the top level; it
 * is used as it is, not copied (the hull and the defects' depths, from differences of
 * integer points, do not depend on the shift). area, if not negative, is the mask's
 * pixel count.
 * With check_parts (--split auto), where only one concavity is deep, a cut is also tried
 * from it to a shallow one (at least 1 px), if the cut is short (at most twice their
 * summed depth: a touching pair whose second neck is shallow), and kept only if every
 * part it leaves is nearly convex (solidity 0.9 and more), so that a crescent, one
 * non-convex particle with one deep concavity, is not cut into horns. */
void split_blob(const cv::Mat &m, cv::Point off, double dmin_abs, double dmin_rel, double min_area,
                bool check_parts, int depth, std::vector<cv::Mat> &masks,
                std::vector<cv::Point> &offs, std::vector<std::pair<cv::Point, cv::Point>> &cuts,
                const std::vector<cv::Point> *outer, double area)
{
    auto keep_whole = [&]() { /* the blob, not cut */
                              masks.push_back(m);
                              offs.push_back(off);
    };
    std::vector<std::vector<cv::Point>> cs;
    const std::vector<cv::Point> *cb = outer; /* the largest outer contour */
    cv::Point shift = off;
    if (!outer) {
        cv::findContours(m, cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
        size_t best = 0;
        for (size_t i = 1; i < cs.size(); i++)
            if (cs[i].size() > cs[best].size())
                best = i;
        cb = cs.empty() ? nullptr : &cs[best];
        shift = cv::Point(0, 0);
    }
    if (depth >= 12 || !cb || cb->size() < 12)
        return keep_whole();
    if (area < 0)
        area = (double)cv::countNonZero(m);
    double dmin = std::max(dmin_abs, dmin_rel * std::sqrt(area / PI));
    std::vector<concavity> deep, shallow;
    concavities(*cb, shift, dmin, check_parts, deep, shallow);
    const bool one_deep = check_parts && deep.size() == 1 && !shallow.empty();
    cv::Point pa, pb;
    if ((deep.size() < 2 && !one_deep) || !best_cut(deep, shallow, one_deep, pa, pb))
        return keep_whole();
    cv::Mat cut = m.clone();
    cv::line(cut, pa, pb, cv::Scalar(0), 1, cv::LINE_4);
    cv::Mat lab, stats, cent;
    int n = cv::connectedComponentsWithStats(cut, lab, stats, cent, 8, CV_32S);
    std::vector<int> big;
    for (int l = 1; l < n; l++)
        if (stats.at<int>(l, cv::CC_STAT_AREA) >= min_area)
            big.push_back(l);
    if (big.size() < 2) {
        return keep_whole();
    }
    std::vector<cv::Mat> pms;
    std::vector<cv::Rect> prs;
    for (int l : big) {
        cv::Rect r(stats.at<int>(l, cv::CC_STAT_LEFT), stats.at<int>(l, cv::CC_STAT_TOP),
                   stats.at<int>(l, cv::CC_STAT_WIDTH), stats.at<int>(l, cv::CC_STAT_HEIGHT));
        pms.push_back(lab(r) == l);
        prs.push_back(r);
        if (one_deep && mask_solidity(pms.back()) < 0.9) {
            return keep_whole();
        }
    }
    cuts.push_back({pa + off, pb + off});
    for (size_t k = 0; k < pms.size(); k++)
        split_blob(pms[k], off + prs[k].tl(), dmin_abs, dmin_rel, min_area, check_parts, depth + 1,
                   masks, offs, cuts);
}

} // namespace fc_img

/* feedcov image front end: a blob's cast shadow taken off. GPL-3.0-or-later.
 *
 * A particle lit from one side casts a shadow on the tray beside it, and a threshold on
 * the distance from the tray's colour takes the shadow in with the particle (the bean
 * photo's hulls reached into them; on a dense tray the shadows bridge the gaps between
 * particles into one network). In a shadow the tray is the tray, darker: the colour is
 * k T, T the tray's colour there and 0 < k < 1, so it keeps the tray's chromaticity. A
 * blob's pixels whose colour, smoothed against noise, is k T within the tolerance the
 * tray's own pixels give (their distance from the line through T, eps), with k from kmin
 * up to just below 1, are shadow-like; the particle is what is left once those are taken
 * off where they reach the blob's outline (those enclosed by the particle are its own:
 * the outlines are filled again), and only where they form a thin region (a crescent or
 * a bridge, at most 8 px wide: a wider one is a grey particle). Where that leaves less
 * than 40 % of the blob, the blob
 * is as grey as the tray's shadow (a grey stone on a grey tray), colour cannot tell them
 * apart, and the blob is left whole. Grey images have no chromaticity to go by. */
#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "segment/segment.hpp"

namespace fc_img
{

namespace
{

/* The blob's pixels (mask m at off) that are not shadow-like, in core; their number, and
 * the blob's in npx. */
int shadow_core(const shadow_ctx &c, const cv::Mat &m, cv::Point off, cv::Mat &core, int &npx)
{
    const cv::Mat &img = *c.img;
    const int M = 3;
    const cv::Rect box(off, m.size());
    const cv::Rect roi = cv::Rect(box.x - M, box.y - M, box.width + 2 * M, box.height + 2 * M) &
                         cv::Rect(0, 0, img.cols, img.rows);
    cv::Mat f;
    img(roi).convertTo(f, CV_32F, c.scale);
    cv::GaussianBlur(f, f, cv::Size(0, 0), 1.0, 1.0, cv::BORDER_REPLICATE);
    const int ox = box.x - roi.x, oy = box.y - roi.y;
    core = cv::Mat::zeros(m.size(), CV_8U);
    int ncore = 0;
    npx = 0;
    for (int y = 0; y < m.rows; y++) {
        const unsigned char *mm = m.ptr<unsigned char>(y);
        unsigned char *cc = core.ptr<unsigned char>(y);
        const float *row = f.ptr<float>(y + oy);
        for (int x = 0; x < m.cols; x++) {
            if (!mm[x])
                continue;
            npx++;
            double t[3], k, r;
            c.bg->at(box.x + x + 0.5, box.y + y + 0.5, t);
            shadow_of(row + (size_t)(x + ox) * 3, t, 3, k, r);
            if (!shadow_like(c, k, r)) {
                cc[x] = 255;
                ncore++;
            }
        }
    }
    return ncore;
}

/* A shadow is a thin crescent beside its particle (or a bridge between two), as wide as
 * the particle is high: a shadow-like region wider than 2 THIN px is a particle as grey as
 * the tray's shadow, and goes back into core. Returns the pixels put back. */
int keep_wide(const cv::Mat &m, cv::Mat &core)
{
    const double THIN = 4.0;
    cv::Mat shade = m & ~core, pad;
    cv::copyMakeBorder(shade, pad, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
    cv::Mat dt, lab;
    cv::distanceTransform(pad, dt, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    const int n = cv::connectedComponents(pad, lab, 8, CV_32S);
    std::vector<float> widest((size_t)n, 0.f);
    for (int y = 0; y < lab.rows; y++)
        for (int x = 0; x < lab.cols; x++) {
            const int l = lab.at<int>(y, x);
            if (l > 0)
                widest[(size_t)l] = std::max(widest[(size_t)l], dt.at<float>(y, x));
        }
    int kept = 0;
    for (int y = 0; y < m.rows; y++)
        for (int x = 0; x < m.cols; x++) {
            const int l = lab.at<int>(y + 1, x + 1);
            if (l > 0 && widest[(size_t)l] > THIN) {
                core.at<unsigned char>(y, x) = 255;
                kept++;
            }
        }
    return kept;
}

/* The core's parts, their outlines filled (the shadow-like pixels a part encloses are its
 * own), labelled 1..np in lab; a part is at least min_area and a fifth of the largest
 * (what noise leaves of a shadow is not one). Returns np. */
int label_parts(const shadow_ctx &c, const cv::Mat &m, const cv::Mat &core, cv::Mat &lab)
{
    std::vector<std::vector<cv::Point>> cs;
    cv::findContours(core, cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    lab = cv::Mat::zeros(m.size(), CV_32S);
    int np = 0;
    double largest = 0;
    for (const auto &q : cs)
        largest = std::max(largest, cv::contourArea(q));
    for (size_t i = 0; i < cs.size(); i++) {
        cv::Mat p = cv::Mat::zeros(m.size(), CV_8U);
        cv::drawContours(p, cs, (int)i, cv::Scalar(255), cv::FILLED, cv::LINE_8);
        const int n = cv::countNonZero(p);
        if (n < c.min_area || n < 0.2 * largest)
            continue;
        lab.setTo(++np, p);
    }
    return np;
}

/* The parts get back the blob's shadow-like pixels within 3 px of them (4-connected steps:
 * their dark rims and the shadow beside them), each pixel the nearest part's. */
void grow_parts(const cv::Mat &m, cv::Mat &lab)
{
    const int dx4[4] = {1, -1, 0, 0}, dy4[4] = {0, 0, 1, -1};
    std::vector<cv::Point> front, next;
    for (int y = 0; y < m.rows; y++)
        for (int x = 0; x < m.cols; x++)
            if (lab.at<int>(y, x) > 0)
                front.push_back(cv::Point(x, y));
    for (int step = 0; step < 3 && !front.empty(); step++) {
        next.clear();
        for (const cv::Point &q : front)
            for (int k = 0; k < 4; k++) {
                const cv::Point u(q.x + dx4[k], q.y + dy4[k]);
                if (u.x < 0 || u.y < 0 || u.x >= m.cols || u.y >= m.rows ||
                    !m.at<unsigned char>(u) || lab.at<int>(u) != 0)
                    continue;
                lab.at<int>(u) = lab.at<int>(q);
                next.push_back(u);
            }
        front.swap(next);
    }
}

/* The parts 1..np of lab as pieces (cropped masks at their offsets), when each is one
 * convex region (pixel solidity >= 0.85): where one is not, the shadow-like pixels cut a
 * particle (one as grey as the tray's shadow), and false leaves the blob whole. */
bool convex_parts(const cv::Mat &lab, int np, cv::Point off, std::vector<cv::Mat> &ps,
                  std::vector<cv::Point> &po)
{
    for (int l = 1; l <= np; l++) {
        const cv::Mat p = lab == l;
        const cv::Rect r = cv::boundingRect(p);
        std::vector<std::vector<cv::Point>> pc;
        cv::findContours(p(r), pc, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
        if (pc.size() != 1)
            return false;
        if (pixel_solidity(pc[0], cv::countNonZero(p(r))) < 0.85)
            return false;
        ps.push_back(p(r).clone());
        po.push_back(off + r.tl());
    }
    return true;
}

} // namespace

double shadow_tolerance(const cv::Mat &sm, const background &bg, double scale, double t)
{
    if (sm.channels() != 3)
        return 0;
    const int step = std::max(1, (int)std::sqrt((double)sm.total() / 65536.0));
    std::vector<float> rs;
    for (int y = step / 2; y < sm.rows; y += step)
        for (int x = step / 2; x < sm.cols; x += step) {
            double b[3], v[3];
            bg.at(x + 0.5, y + 0.5, b);
            if (sm.depth() == CV_16U) {
                const uint16_t *p = sm.ptr<uint16_t>(y) + (size_t)x * 3;
                for (int c = 0; c < 3; c++)
                    v[c] = p[c] * scale;
            } else {
                const uint8_t *p = sm.ptr<uint8_t>(y) + (size_t)x * 3;
                for (int c = 0; c < 3; c++)
                    v[c] = p[c] * scale;
            }
            double d = 0;
            for (int c = 0; c < 3; c++)
                d += (v[c] - b[c]) * (v[c] - b[c]);
            if (!(std::sqrt(d) <= t))
                continue; /* the tray's own pixels only */
            const float fv[3] = {(float)v[0], (float)v[1], (float)v[2]};
            double k, r;
            shadow_of(fv, b, 3, k, r);
            rs.push_back((float)r);
        }
    if (rs.size() < 100)
        return 0;
    /* the tray's 99th percentile, with room for the chroma noise of darker pixels */
    const size_t i = (size_t)(0.99 * (double)(rs.size() - 1));
    std::nth_element(rs.begin(), rs.begin() + (long)i, rs.end());
    return 1.5 * rs[i];
}

bool remove_shadow(const shadow_ctx &c, const cv::Mat &m, cv::Point off,
                   std::vector<cv::Mat> &pieces, std::vector<cv::Point> &offs)
{
    if (c.img->channels() != 3 || !(c.eps > 0))
        return false;
    cv::Mat core;
    int npx = 0;
    const int ncore0 = shadow_core(c, m, off, core, npx);
    if (ncore0 == npx)
        return false;
    const int kept = keep_wide(m, core);
    if (ncore0 + kept == npx)
        return false;
    /* a blob that is all thin shadow (a particle as pale as the tray leaves only its
     * shadow to the threshold): no particle, nothing appended */
    if (kept == 0 && ncore0 < 0.2 * npx)
        return true;
    if (ncore0 < 0.4 * npx)
        return false;
    cv::Mat lab;
    const int np = label_parts(c, m, core, lab);
    /* Only what the shadows joined is parted: a blob the shadow-like pixels do not divide
     * stays whole (the measurement sees through the shadow, part.cpp). */
    if (np < 2)
        return np == 0;
    grow_parts(m, lab);
    std::vector<cv::Mat> ps;
    std::vector<cv::Point> po;
    if (!convex_parts(lab, np, off, ps, po))
        return false;
    pieces.insert(pieces.end(), ps.begin(), ps.end());
    offs.insert(offs.end(), po.begin(), po.end());
    return true;
}

} // namespace fc_img

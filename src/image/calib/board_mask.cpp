/* feedcov image front end: the boards painted over before segmentation, so that their
 * squares and white border are never particles, and the particles that reach them found.
 * GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "calib/calib.hpp"

namespace fc_img
{

namespace
{

/* The per-channel median of img over the pixels where sel != 0 (8 or 16 bit). */
cv::Scalar median_colour(const cv::Mat &img, const cv::Mat &sel)
{
    cv::Scalar out;
    const int ch = img.channels();
    for (int c = 0; c < ch; c++) {
        std::vector<unsigned> v;
        for (int y = 0; y < img.rows; y++) {
            const unsigned char *s = sel.ptr<unsigned char>(y);
            for (int x = 0; x < img.cols; x++) {
                if (!s[x])
                    continue;
                v.push_back(img.depth() == CV_16U ? img.ptr<unsigned short>(y)[x * ch + c]
                                                  : img.ptr<unsigned char>(y)[x * ch + c]);
            }
        }
        if (v.empty())
            continue;
        std::nth_element(v.begin(), v.begin() + (long)(v.size() / 2), v.end());
        out[c] = v[v.size() / 2];
    }
    return out;
}

std::vector<cv::Point> rounded(const std::vector<cv::Point2f> &q)
{
    std::vector<cv::Point> r;
    for (const cv::Point2f &p : q)
        r.emplace_back((int)std::lround(p.x), (int)std::lround(p.y));
    return r;
}

} // namespace

double target_border_mm(const fc_image_target &t)
{
    if (t.border_mm >= 0)
        return t.border_mm;
    return t.kind == FC_IMAGE_TARGET_ARUCO ? marker_cell_mm(t) : t.square_mm;
}

const char *target_noun(const fc_image_target &t)
{
    return t.kind == FC_IMAGE_TARGET_ARUCO ? "ArUco marker" : "chessboard";
}

std::vector<cv::Point2f> board_quad(const board &b, double margin_mm)
{
    const double e = margin_mm;
    const double x0 = b.x0 - e, y0 = b.y0 - e, x1 = b.x1 + e, y1 = b.y1 + e;
    const cv::Point2d c[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    std::vector<cv::Point2f> q;
    for (const cv::Point2d &p : c) {
        const cv::Vec3d v = b.own * cv::Vec3d(p.x, p.y, 1.0);
        q.emplace_back((float)(v[0] / v[2]), (float)(v[1] / v[2]));
    }
    return q;
}

void paint_boards(cv::Mat &img, const std::vector<board> &boards, const fc_image_target &t,
                  cv::Mat &region)
{
    const double border = target_border_mm(t);
    region = cv::Mat::zeros(img.rows, img.cols, CV_8U);
    const cv::Rect all(0, 0, img.cols, img.rows);
    for (const board &b : boards) {
        /* feedcov's frame to OpenCV's pixel centres: 0.5 px; 2 px more (dilation); the work
         * within the quad's box and the band's 8 px around it */
        std::vector<cv::Point2f> q = board_quad(b, border);
        for (cv::Point2f &p : q)
            p -= cv::Point2f(0.5f, 0.5f);
        const cv::Rect box = cv::boundingRect(q);
        const cv::Rect r = cv::Rect(box.x - 10, box.y - 10, box.width + 20, box.height + 20) & all;
        if (r.area() == 0)
            continue;
        std::vector<cv::Point> qr = rounded(q);
        for (cv::Point &p : qr)
            p -= r.tl();
        cv::Mat one = cv::Mat::zeros(r.height, r.width, CV_8U);
        cv::fillConvexPoly(one, qr, cv::Scalar(255));
        cv::dilate(one, one, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5)));
        /* the colour around it: a band 6 px wide */
        cv::Mat band;
        cv::dilate(one, band, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(13, 13)));
        band &= ~one;
        band &= ~region(r);
        cv::Mat roi = img(r);
        roi.setTo(median_colour(roi, band), one);
        region(r) |= one;
    }
}

bool reaches_region(const cv::Mat &region, const std::vector<cv::Point2f> &hull,
                    const cv::Rect &bbox, int ring)
{
    const int m = ring + 2;
    const cv::Rect r = (cv::Rect(bbox.x - m, bbox.y - m, bbox.width + 2 * m, bbox.height + 2 * m) &
                        cv::Rect(0, 0, region.cols, region.rows));
    if (r.area() == 0 || cv::countNonZero(region(r)) == 0)
        return false;
    if (hull.size() < 3)
        return true;
    /* the hull, grown by m px, against the region within the box */
    cv::Mat h = cv::Mat::zeros(r.height, r.width, CV_8U);
    std::vector<cv::Point> pts;
    for (const cv::Point2f &p : hull)
        pts.emplace_back((int)std::lround(p.x - 0.5f - (float)r.x),
                         (int)std::lround(p.y - 0.5f - (float)r.y));
    cv::fillConvexPoly(h, pts, cv::Scalar(255));
    cv::dilate(h, h, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * m + 1, 2 * m + 1)));
    h &= region(r);
    return cv::countNonZero(h) > 0;
}

} // namespace fc_img

/* feedcov image front end: the printed ArUco markers of one dictionary found in a photo,
 * their corners refined on the black square's four edges. GPL-3.0-or-later.
 *
 * Garrido-Jurado, Munoz-Salinas, Madrid-Cuevas and Marin-Jimenez, Automatic generation
 * and detection of highly reliable fiducial markers under occlusion, Pattern Recognition
 * 47 (2014) 2280-2292 (cv::aruco::detectMarkers). */
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>

#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include "calib/calib.hpp"

namespace fc_img
{

namespace
{

const int MAX_MARKERS = 8;

/* OpenCV's predefined dictionaries, in the order of cv::aruco::PREDEFINED_DICTIONARY_NAME. */
const char *const DICTIONARIES[] = {
    "4X4_50",        "4X4_100",        "4X4_250",       "4X4_1000",      "5X5_50",
    "5X5_100",       "5X5_250",        "5X5_1000",      "6X6_50",        "6X6_100",
    "6X6_250",       "6X6_1000",       "7X7_50",        "7X7_100",       "7X7_250",
    "7X7_1000",      "ARUCO_ORIGINAL", "APRILTAG_16H5", "APRILTAG_25H9", "APRILTAG_36H10",
    "APRILTAG_36H11"};
const int N_DICTIONARIES = (int)(sizeof DICTIONARIES / sizeof DICTIONARIES[0]);

/* The grey level of g (CV_32F) at (x, y), OpenCV's coordinates, bilinear; false outside. */
bool sample(const cv::Mat &g, double x, double y, double &v)
{
    const int i = (int)std::floor(x), j = (int)std::floor(y);
    if (i < 0 || j < 0 || i + 1 >= g.cols || j + 1 >= g.rows)
        return false;
    const double a = x - i, b = y - j;
    const float *r0 = g.ptr<float>(j), *r1 = g.ptr<float>(j + 1);
    v = (1 - b) * ((1 - a) * r0[i] + a * r0[i + 1]) + b * ((1 - a) * r1[i] + a * r1[i + 1]);
    return true;
}

/* The edge across the profile from p - R n to p + R n (n the outward normal): with the
 * levels a inside (the black square) and b outside (the white margin) taken at its ends,
 * a step at offset e along n gives integral of (g - a) / (b - a) over [-R, R] = R - e, for
 * any blur symmetric or not that the profile spans (the moment method); false if the
 * profile leaves the image or its contrast is below 8 grey levels. */
bool edge_offset(const cv::Mat &g, cv::Point2d p, cv::Point2d n, double R, double &e)
{
    const int steps = (int)std::ceil(8 * R);
    const double h = 2 * R / steps;
    std::vector<double> v((size_t)steps + 1);
    for (int k = 0; k <= steps; k++) {
        const double s = -R + k * h;
        if (!sample(g, p.x + s * n.x, p.y + s * n.y, v[(size_t)k]))
            return false;
    }
    const double a = 0.5 * (v[0] + v[1]), b = 0.5 * (v[(size_t)steps] + v[(size_t)steps - 1]);
    if (!(b - a > 8))
        return false;
    double area = 0; /* trapezoidal rule */
    for (int k = 0; k < steps; k++)
        area += 0.5 * h * ((v[(size_t)k] - a) + (v[(size_t)k + 1] - a)) / (b - a);
    e = R - area;
    return std::fabs(e) < R;
}

/* The line through the edge points of the side from c0 to c1 (outward normal n), as a
 * point and a direction (cv::fitLine, least squares); false with fewer than 6 points. */
bool side_line(const cv::Mat &g, cv::Point2d c0, cv::Point2d c1, cv::Point2d n, double R,
               cv::Vec4d &line)
{
    const cv::Point2d d = c1 - c0;
    const double L = std::hypot(d.x, d.y);
    std::vector<cv::Point2d> pts;
    /* the middle 70 %, away from the corners' rounded blur */
    for (double t = 0.15 * L; t <= 0.85 * L; t += 1.0) {
        const cv::Point2d p = c0 + d * (t / L);
        double e;
        if (edge_offset(g, p, n, R, e))
            pts.push_back(p + n * e);
    }
    if (pts.size() < 6)
        return false;
    cv::fitLine(pts, line, cv::DIST_L2, 0, 1e-6, 1e-6);
    return true;
}

cv::Point2d intersect(const cv::Vec4d &a, const cv::Vec4d &b, bool &ok)
{
    const double den = a[0] * b[1] - a[1] * b[0];
    ok = std::fabs(den) > 1e-6;
    if (!ok)
        return {};
    const double t = ((b[2] - a[2]) * b[1] - (b[3] - a[3]) * b[0]) / den;
    return {a[2] + t * a[0], a[3] + t * a[1]};
}

/* The marker's corners (OpenCV's coordinates) refined: each side's edge points located
 * across it by the moment method, a line fitted through them, the corners the lines'
 * intersections; twice, the second time from the first's corners. A corner whose sides
 * cannot be fitted keeps the detector's position. */
void refine_corners(const cv::Mat &g, std::vector<cv::Point2f> &c)
{
    for (int pass = 0; pass < 2; pass++) {
        cv::Point2d m(0, 0);
        for (const cv::Point2f &p : c)
            m += cv::Point2d(p.x, p.y) * 0.25;
        cv::Vec4d lines[4];
        bool fitted[4];
        double side = 1e30;
        for (int k = 0; k < 4; k++) {
            const cv::Point2d a(c[(size_t)k].x, c[(size_t)k].y);
            const cv::Point2d b(c[(size_t)(k + 1) % 4].x, c[(size_t)(k + 1) % 4].y);
            side = std::min(side, std::hypot(b.x - a.x, b.y - a.y));
        }
        /* the profile's half length: within the frame's black cells and the margin */
        const double R = std::min(6.0, std::max(2.0, 0.08 * side));
        for (int k = 0; k < 4; k++) {
            const cv::Point2d a(c[(size_t)k].x, c[(size_t)k].y);
            const cv::Point2d b(c[(size_t)(k + 1) % 4].x, c[(size_t)(k + 1) % 4].y);
            const cv::Point2d d = b - a, mid = 0.5 * (a + b);
            cv::Point2d n(d.y, -d.x);
            n *= 1.0 / std::hypot(n.x, n.y);
            if (n.dot(mid - m) < 0)
                n = -n;
            fitted[k] = side_line(g, a, b, n, R, lines[k]);
        }
        for (int k = 0; k < 4; k++) {
            const int prev = (k + 3) % 4; /* corner k joins sides k - 1 and k */
            bool ok = fitted[k] && fitted[prev];
            const cv::Point2d p = ok ? intersect(lines[prev], lines[k], ok) : cv::Point2d();
            const cv::Point2d q(c[(size_t)k].x, c[(size_t)k].y);
            if (ok && std::hypot(p.x - q.x, p.y - q.y) < 3)
                c[(size_t)k] = cv::Point2f((float)p.x, (float)p.y);
        }
    }
}

/* The board of a marker from its refined corners (OpenCV's coordinates). */
board make_marker(const std::vector<cv::Point2f> &c, int id, double side)
{
    board b;
    const cv::Point2d local[4] = {{0, 0}, {side, 0}, {side, side}, {0, side}};
    for (int k = 0; k < 4; k++) {
        b.img.emplace_back(c[(size_t)k].x + 0.5, c[(size_t)k].y + 0.5);
        b.local.push_back(local[k]);
    }
    b.x0 = b.y0 = 0;
    b.x1 = b.y1 = side;
    b.id = id;
    cv::Mat h = cv::findHomography(b.local, b.img, 0);
    b.own = h.empty() ? cv::Matx33d::zeros() : cv::Matx33d(h);
    return b;
}

bool inside(const std::vector<cv::Point2f> &q, int W, int H)
{
    for (const cv::Point2f &p : q)
        if (!(p.x >= 1 && p.y >= 1 && p.x <= W - 1 && p.y <= H - 1))
            return false;
    return true;
}

cv::Ptr<cv::aruco::Dictionary> dictionary_of(const fc_image_target &t)
{
    return cv::aruco::getPredefinedDictionary(t.dictionary);
}

} // namespace

double marker_cell_mm(const fc_image_target &t)
{
    return t.square_mm / (dictionary_of(t)->markerSize + 2);
}

std::string find_markers(const cv::Mat &img, const fc_image_target &t, std::vector<board> &out)
{
    out.clear();
    const cv::Mat g = grey8(img);
    cv::Ptr<cv::aruco::DetectorParameters> par = cv::aruco::DetectorParameters::create();
    par->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
    std::vector<std::vector<cv::Point2f>> corners, rejected;
    std::vector<int> ids;
    cv::aruco::detectMarkers(g, dictionary_of(t), corners, ids, par, rejected);
    /* the edges located in the grey levels of the photo itself (16 bits kept) */
    cv::Mat gf;
    if (img.channels() == 1)
        img.convertTo(gf, CV_32F, img.depth() == CV_16U ? 1.0 / 257 : 1.0);
    else {
        cv::Mat f;
        img.convertTo(f, CV_32F, img.depth() == CV_16U ? 1.0 / 257 : 1.0);
        cv::cvtColor(f, gf, img.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
    }
    std::vector<size_t> order(ids.size());
    std::iota(order.begin(), order.end(), (size_t)0);
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        if (ids[a] != ids[b])
            return ids[a] < ids[b];
        const cv::Point2f &p = corners[a][0], &q = corners[b][0];
        return p.y != q.y ? p.y < q.y : p.x < q.x;
    });
    for (size_t k : order) {
        if ((int)out.size() == MAX_MARKERS + 1)
            break;
        refine_corners(gf, corners[k]);
        board b = make_marker(corners[k], ids[k], t.square_mm);
        if (b.own != cv::Matx33d::zeros())
            out.push_back(b);
    }
    const char *dict = DICTIONARIES[t.dictionary];
    char msg[240];
    if (out.empty()) {
        std::snprintf(msg, sizeof msg,
                      "no ArUco marker of dictionary %s found (is the whole marker with its white "
                      "margin in the photo, flat and unobstructed?)",
                      dict);
        return msg;
    }
    const double margin = target_border_mm(t);
    for (size_t k = 0; k < out.size(); k++)
        if (!inside(board_quad(out[k], margin), img.cols, img.rows)) {
            std::snprintf(msg, sizeof msg,
                          "ArUco marker %zu (id %d) is cut by the image frame (its white margin "
                          "reaches beyond the photo)",
                          k + 1, out[k].id);
            return msg;
        }
    if (t.boards > 0 && (int)out.size() != t.boards) {
        std::snprintf(msg, sizeof msg, "%zu ArUco marker%s of dictionary %s found, %d expected",
                      out.size(), out.size() == 1 ? "" : "s", dict, t.boards);
        return msg;
    }
    if ((int)out.size() > MAX_MARKERS) {
        std::snprintf(msg, sizeof msg, "more than %d ArUco markers of dictionary %s found",
                      MAX_MARKERS, dict);
        return msg;
    }
    if (out.size() < 2) {
        std::snprintf(msg, sizeof msg,
                      "only one ArUco marker (id %d) found: at least 2 are needed (one marker's "
                      "4 corners fix the homography exactly, with nothing left to check it)",
                      out[0].id);
        return msg;
    }
    return "";
}

} // namespace fc_img

extern "C" int fc_image_aruco_dictionary(const char *name)
{
    if (!name)
        return -1;
    if (std::strncmp(name, "DICT_", 5) == 0 || std::strncmp(name, "dict_", 5) == 0)
        name += 5;
    for (int k = 0; k < fc_img::N_DICTIONARIES; k++) {
        const char *d = fc_img::DICTIONARIES[k];
        size_t i = 0;
        while (d[i] && name[i] && std::toupper((unsigned char)name[i]) == d[i])
            i++;
        if (!d[i] && !name[i])
            return k;
    }
    return -1;
}

/* feedcov image front end: the printed chessboards of a pattern found in a photo.
 * GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "calib/calib.hpp"

namespace fc_img
{

cv::Mat grey8(const cv::Mat &img)
{
    cv::Mat g = img;
    if (img.channels() == 3)
        cv::cvtColor(img, g, cv::COLOR_BGR2GRAY);
    else if (img.channels() == 4)
        cv::cvtColor(img, g, cv::COLOR_BGRA2GRAY);
    if (g.depth() == CV_16U) {
        cv::Mat t;
        g.convertTo(t, CV_8U, 1.0 / 257);
        g = t;
    } else if (g.data == img.data) {
        g = img.clone();
    }
    return g;
}

namespace
{

/* Images larger than this are searched at a reduced size, the corners then refined in
 * the full image (findChessboardCornersSB's time grows with the pixels). */
const double SEARCH_PIXELS = 2e6;
const int MAX_BOARDS = 8;

/* One board's corners in the search image (scaled by f from the grey image g), in g's
 * OpenCV coordinates (pixel centres at integers), refined there by cornerSubPix (the
 * saddle point of the grey levels within a quarter of the smallest square's side; SB's
 * own CALIB_CB_ACCURACY refinement gave the same fits at five times the time); false if
 * none is found. */
bool find_one(const cv::Mat &search, const cv::Mat &g, double f, cv::Size pattern,
              std::vector<cv::Point2f> &corners)
{
    if (!cv::findChessboardCornersSB(search, pattern, corners, cv::CALIB_CB_NORMALIZE_IMAGE))
        return false;
    if (f != 1.0)
        for (cv::Point2f &c : corners)
            c = cv::Point2f((float)((c.x + 0.5) / f - 0.5), (float)((c.y + 0.5) / f - 0.5));
    double side = 1e30;
    for (int j = 0; j < pattern.height; j++)
        for (int i = 0; i + 1 < pattern.width; i++) {
            const cv::Point2f d = corners[(size_t)(j * pattern.width + i + 1)] -
                                  corners[(size_t)(j * pattern.width + i)];
            side = std::min(side, (double)std::hypot(d.x, d.y));
        }
    const int win = std::max(2, (int)(side / 4));
    cv::cornerSubPix(g, corners, cv::Size(win, win), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
    return true;
}

/* The median grey level of an 8-bit image, from its histogram. */
unsigned char median_grey(const cv::Mat &g)
{
    size_t hist[256] = {0};
    for (int y = 0; y < g.rows; y++) {
        const unsigned char *r = g.ptr<unsigned char>(y);
        for (int x = 0; x < g.cols; x++)
            hist[r[x]]++;
    }
    const size_t half = (size_t)g.rows * g.cols / 2;
    size_t acc = 0;
    for (int v = 0; v < 256; v++)
        if ((acc += hist[v]) > half)
            return (unsigned char)v;
    return 255;
}

/* The board from its corners (OpenCV coordinates) and its own homography. */
board make_board(const std::vector<cv::Point2f> &c, const fc_image_target &t)
{
    board b;
    for (int j = 0; j < t.rows; j++)
        for (int i = 0; i < t.cols; i++) {
            const cv::Point2f &p = c[(size_t)(j * t.cols + i)];
            b.img.emplace_back(p.x + 0.5, p.y + 0.5); /* feedcov's frame: centres at +0.5 */
            b.local.emplace_back(i * t.square_mm, j * t.square_mm);
        }
    b.x0 = b.y0 = -t.square_mm;
    b.x1 = t.cols * t.square_mm;
    b.y1 = t.rows * t.square_mm;
    cv::Mat h = cv::findHomography(b.local, b.img, 0);
    b.own = h.empty() ? cv::Matx33d::zeros() : cv::Matx33d(h);
    return b;
}

/* Whether quad q lies inside the W x H image, 1 px from its edges. */
bool inside(const std::vector<cv::Point2f> &q, int W, int H)
{
    for (const cv::Point2f &p : q)
        if (!(p.x >= 1 && p.y >= 1 && p.x <= W - 1 && p.y <= H - 1))
            return false;
    return true;
}

} // namespace

std::string find_boards(const cv::Mat &img, const fc_image_target &t, std::vector<board> &out)
{
    out.clear();
    cv::Mat g = grey8(img);
    const double f = std::min(1.0, std::sqrt(SEARCH_PIXELS / ((double)g.cols * g.rows)));
    cv::Mat search = g;
    if (f < 1.0)
        cv::resize(g, search, cv::Size(), f, f, cv::INTER_AREA);
    else
        search = g.clone();
    const cv::Size pattern(t.cols, t.rows);
    const int limit = t.boards > 0 ? std::min(MAX_BOARDS, t.boards + 1) : MAX_BOARDS;
    const unsigned char fill = median_grey(search);
    char msg[200];
    for (int k = 0; k < limit; k++) {
        std::vector<cv::Point2f> c;
        if (!find_one(search, g, f, pattern, c))
            break;
        board b = make_board(c, t);
        if (b.own == cv::Matx33d::zeros())
            break;
        out.push_back(b);
        /* painted over in the search image (with half a square's margin), then again */
        std::vector<cv::Point2f> q = board_quad(b, 0.5 * t.square_mm);
        std::vector<cv::Point> qs;
        for (const cv::Point2f &p : q)
            qs.emplace_back((int)std::lround(p.x * f), (int)std::lround(p.y * f));
        cv::fillConvexPoly(search, qs, cv::Scalar(fill));
    }
    if (out.empty()) {
        std::snprintf(msg, sizeof msg,
                      "no %dx%d chessboard found (inner corners; is the whole board in the photo, "
                      "flat and unobstructed?)",
                      t.cols, t.rows);
        return msg;
    }
    for (size_t k = 0; k < out.size(); k++)
        if (!inside(board_quad(out[k], 0.0), img.cols, img.rows)) {
            std::snprintf(msg, sizeof msg,
                          "chessboard %zu is cut by the image frame (its outer squares reach "
                          "beyond the photo)",
                          k + 1);
            return msg;
        }
    if (t.boards > 0 && (int)out.size() != t.boards) {
        std::snprintf(msg, sizeof msg, "%zu %dx%d chessboard%s found, %d expected", out.size(),
                      t.cols, t.rows, out.size() == 1 ? "" : "s", t.boards);
        return msg;
    }
    return "";
}

} // namespace fc_img

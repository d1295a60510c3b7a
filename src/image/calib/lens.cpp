/* feedcov image front end: points of a photo undistorted with a calibrated camera's lens
 * model (fc_image_camera), before they are mapped to the tray. GPL-3.0-or-later.
 *
 * The inverse of the Brown-Conrady model as OpenCV implements it (cv::undistortPoints,
 * fixed-point iteration), with the ideal points re-projected through the same camera
 * matrix, so that undistorted points stay in pixels and the homography fitted to them is
 * the one of an ideal pinhole camera. */
#include <cstdio>

#include <opencv2/calib3d.hpp>

#include "calib/calib.hpp"
#include "image_impl.hpp"

namespace fc_img
{

lens::lens(const fc_image_camera *c) : on(c != nullptr)
{
    if (!c)
        return;
    K = cv::Matx33d(c->fx, 0, c->cx, 0, c->fy, c->cy, 0, 0, 1);
    dist = cv::Vec<double, 5>(c->k1, c->k2, c->p1, c->p2, c->k3);
    rms_px = c->rms_px;
}

void lens::check_size(const fc_image_camera *c, int W, int H, const char *name)
{
    if (!c || (c->width == W && c->height == H))
        return;
    char msg[200];
    std::snprintf(msg, sizeof msg,
                  "%s: the camera was calibrated on %d x %d photos, this one is %d x %d (a "
                  "camera file fits one image size and orientation)",
                  name, c->width, c->height, W, H);
    throw failure{FC_EINVAL, msg};
}

void lens::undistort(std::vector<cv::Point2d> &p) const
{
    if (!on || p.empty())
        return;
    std::vector<cv::Point2d> src(p.size()), dst;
    for (size_t i = 0; i < p.size(); i++) /* feedcov's frame to OpenCV's: centres at integers */
        src[i] = cv::Point2d(p[i].x - 0.5, p[i].y - 0.5);
    cv::undistortPoints(
        src, dst, K, dist, cv::noArray(), K,
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-12));
    for (size_t i = 0; i < p.size(); i++)
        p[i] = cv::Point2d(dst[i].x + 0.5, dst[i].y + 0.5);
}

void lens::undistort(std::vector<cv::Point2f> &p) const
{
    if (!on)
        return;
    std::vector<cv::Point2d> d(p.begin(), p.end());
    undistort(d);
    for (size_t i = 0; i < p.size(); i++)
        p[i] = cv::Point2f((float)d[i].x, (float)d[i].y);
}

void lens::undistort_xy(std::vector<double> &xy) const
{
    if (!on)
        return;
    std::vector<cv::Point2d> d;
    for (size_t i = 0; i + 1 < xy.size(); i += 2)
        d.emplace_back(xy[i], xy[i + 1]);
    undistort(d);
    for (size_t i = 0; i < d.size(); i++) {
        xy[2 * i] = d[i].x;
        xy[2 * i + 1] = d[i].y;
    }
}

cv::Point2d lens::undistort(double x, double y) const
{
    std::vector<cv::Point2d> d{cv::Point2d(x, y)};
    undistort(d);
    return d[0];
}

} // namespace fc_img

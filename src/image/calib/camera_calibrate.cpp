/* feedcov image front end: a camera's matrix and lens distortion from photos of printed
 * chessboards (fc_image_calibrate_camera). GPL-3.0-or-later.
 *
 * Zhang, A flexible new technique for camera calibration, IEEE PAMI 22 (2000) 1330-1334:
 * each board a view of a plane at a known geometry, the camera matrix and distortion
 * (Brown-Conrady, as OpenCV models it) and every view's pose refined by Levenberg-Marquardt
 * over the corners' reprojection error (cv::calibrateCamera). */
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "calib/calib.hpp"
#include "image_impl.hpp"

namespace fc_img
{

namespace
{

const double MAX_RMS_PX = 1.0; /* a fit worse than this: boards bent, corners wrong */
const int MIN_VIEWS = 3;

/* One photo's boards: image corners (OpenCV's frame) and board points (mm, z = 0). */
void photo_views(const char *path, const fc_image_target &t, const fc_image_options &o,
                 cv::Size &size, std::vector<std::vector<cv::Point2f>> &img,
                 std::vector<std::vector<cv::Point3f>> &obj, fc_image_camera_view &v)
{
    cv::Mat m;
    {
        file_bytes f(path);
        m = decode(f.view(), path, o.max_pixels, threads_for(o));
    }
    if (size.width == 0)
        size = m.size();
    else if (m.size() != size)
        throw failure{FC_EINVAL, std::string(path) + ": " + std::to_string(m.cols) + " x " +
                                     std::to_string(m.rows) + " px, the first photo " +
                                     std::to_string(size.width) + " x " +
                                     std::to_string(size.height) +
                                     " (a camera is calibrated at one image size)"};
    std::vector<board> boards;
    const std::string why = find_boards(m, t, boards);
    v.boards = 0;
    v.rms_px = 0;
    std::snprintf(v.reason, sizeof v.reason, "%s", why.c_str());
    if (!why.empty())
        return;
    for (const board &b : boards) {
        std::vector<cv::Point2f> ip;
        std::vector<cv::Point3f> op;
        for (size_t i = 0; i < b.img.size(); i++) {
            ip.emplace_back((float)(b.img[i].x - 0.5), (float)(b.img[i].y - 0.5));
            op.emplace_back((float)b.local[i].x, (float)b.local[i].y, 0.0f);
        }
        img.push_back(ip);
        obj.push_back(op);
    }
    v.boards = (int)boards.size();
}

/* Each photo's rms reprojection error from the fitted views (first..first+boards). */
void photo_residuals(const std::vector<std::vector<cv::Point2f>> &img,
                     const std::vector<std::vector<cv::Point3f>> &obj, const cv::Mat &K,
                     const cv::Mat &D, const std::vector<cv::Mat> &rv,
                     const std::vector<cv::Mat> &tv, fc_image_camera_view *views, size_t n)
{
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        double ss = 0;
        size_t m = 0;
        for (int b = 0; b < views[i].boards; b++, k++) {
            std::vector<cv::Point2f> p;
            cv::projectPoints(obj[k], rv[k], tv[k], K, D, p);
            for (size_t j = 0; j < p.size(); j++) {
                const cv::Point2f d = p[j] - img[k][j];
                ss += (double)d.x * d.x + (double)d.y * d.y;
            }
            m += p.size();
        }
        views[i].rms_px = m ? std::sqrt(ss / (double)m) : 0;
    }
}

} // namespace

} // namespace fc_img

using fc_img::failure;

extern "C" fc_status fc_image_calibrate_camera(const char *const *paths, size_t n,
                                               const fc_image_target *t,
                                               const fc_image_options *opt, fc_image_camera *cam,
                                               fc_image_camera_view *views, fc_error *err)
{
    if (!paths || !t || !cam)
        return fc_error_set(err, FC_EINVAL, "fc_image_calibrate_camera: NULL argument");
    try {
        fc_image_options given, o;
        fc_img::take_image_options(opt, given);
        if (t->kind != FC_IMAGE_TARGET_CHESSBOARD)
            throw failure{FC_EINVAL, "camera calibration needs a chessboard target"};
        given.target = *t;
        fc_img::take_image_options(&given, o); /* the target checked as a measurement's */
        std::vector<fc_image_camera_view> vs(n);
        std::vector<std::vector<cv::Point2f>> img;
        std::vector<std::vector<cv::Point3f>> obj;
        cv::Size size(0, 0);
        for (size_t i = 0; i < n; i++)
            fc_img::photo_views(paths[i], *t, o, size, img, obj, vs[i]);
        if (views)
            std::copy(vs.begin(), vs.end(), views);
        if ((int)img.size() < fc_img::MIN_VIEWS)
            throw failure{FC_EINVAL, std::to_string(img.size()) + " board" +
                                         (img.size() == 1 ? "" : "s") + " found in " +
                                         std::to_string(n) + " photo" + (n == 1 ? "" : "s") +
                                         ": a camera calibration needs at least 3 views (photos "
                                         "of the board at different angles and places)"};
        cv::Mat K, D;
        std::vector<cv::Mat> rv, tv;
        const double rms = cv::calibrateCamera(
            obj, img, size, K, D, rv, tv, cv::CALIB_FIX_K3,
            cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
        fc_img::photo_residuals(img, obj, K, D, rv, tv, vs.data(), n);
        if (views)
            std::copy(vs.begin(), vs.end(), views);
        if (!(rms <= fc_img::MAX_RMS_PX)) {
            char msg[200];
            std::snprintf(msg, sizeof msg,
                          "the calibration's rms reprojection error is %.3g px (at most %g): "
                          "boards bent, moved during a photo or corners found wrongly",
                          rms, fc_img::MAX_RMS_PX);
            throw failure{FC_EINVAL, msg};
        }
        cam->width = size.width;
        cam->height = size.height;
        cam->fx = K.at<double>(0, 0);
        cam->fy = K.at<double>(1, 1);
        cam->cx = K.at<double>(0, 2);
        cam->cy = K.at<double>(1, 2);
        const double *d = D.ptr<double>();
        cam->k1 = d[0];
        cam->k2 = d[1];
        cam->p1 = d[2];
        cam->p2 = d[3];
        cam->k3 = D.total() > 4 ? d[4] : 0;
        cam->rms_px = rms;
        cam->views = (int)img.size();
        return FC_OK;
    } catch (const failure &f) {
        return fc_error_set(err, f.status, "%s", f.msg.c_str());
    } catch (const std::bad_alloc &) {
        return fc_error_set(err, FC_ENOMEM, "camera calibration: out of memory");
    } catch (const cv::Exception &e) {
        return fc_error_set(err, FC_EINTERNAL, "camera calibration: OpenCV error: %s", e.what());
    } catch (...) {
        return fc_error_set(err, FC_EINTERNAL, "camera calibration: unexpected error");
    }
}

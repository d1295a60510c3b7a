/* feedcov tests: the lens (issue 19). Photos rendered through a known radial distortion
 * (tools/synth/tilt_scene.hpp: k1 -0.15, k2 0.05, f 1500 px, 1280 x 960; a point at the
 * image's corner moves by 4 %, 32 px) calibrated with fc_image_calibrate_camera from six
 * photos of two chessboards each (12 views), the recovered k1 and focal length checked
 * against the truth; then particles measured with and without the camera; the camera
 * file's round trip and its refusals. GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "check.hpp"
#include "feedcov/image.h"
#include "tilt_scene.hpp"

using fc_test::check;
namespace ts = tilt_scene;

namespace
{

const double K1 = -0.15, K2 = 0.05;

std::string num(const char *f, double a, double b = 0)
{
    char buf[200];
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
    std::snprintf(buf, sizeof buf, f, a, b);
#pragma GCC diagnostic pop
    return buf;
}

fc_image_target chessboard()
{
    fc_image_target t;
    std::memset(&t, 0, sizeof t);
    t.kind = FC_IMAGE_TARGET_CHESSBOARD;
    t.cols = 6;
    t.rows = 4;
    t.square_mm = 4;
    t.border_mm = -1;
    return t;
}

ts::scene distorted(double tilt, double roll, double yaw, double bu, double bv)
{
    ts::scene s;
    s.cam.tilt_deg = tilt;
    s.cam.roll_deg = roll;
    s.cam.yaw_deg = yaw;
    s.cam.k1 = K1;
    s.cam.k2 = K2;
    s.boards.push_back(ts::board_at(s.cam, bu * s.cam.W, bv * s.cam.H, 0.15));
    s.boards.push_back(ts::board_at(s.cam, 0.78 * s.cam.W, 0.74 * s.cam.H, -0.3));
    return s;
}

/* Six calibration photos (no particles) at different tilts, rolls and board places. */
std::vector<std::string> calibration_photos(const std::string &dir)
{
    const double v[6][5] = {{20, 0, 7, 0.2, 0.24},      {10, 15, 30, 0.8, 0.22},
                            {25, -10, -20, 0.22, 0.78}, {0, 20, 60, 0.5, 0.5},
                            {15, -20, 100, 0.8, 0.5},   {30, 5, 45, 0.15, 0.5}};
    std::vector<std::string> paths;
    for (int i = 0; i < 6; i++) {
        const ts::scene s = distorted(v[i][0], v[i][1], v[i][2], v[i][3], v[i][4]);
        const std::string p = dir + "/calib" + std::to_string(i) + ".png";
        cv::imwrite(p, ts::render(s, 0.8, 0.01, 0, 40u + (unsigned)i));
        paths.push_back(p);
    }
    return paths;
}

/* The median |relative area error| of a distorted photo at tilt, with camera (or NULL). */
double area_error(const ts::scene &s, const cv::Mat &img, const fc_image_camera *cam,
                  const char *what)
{
    fc_image_options o;
    fc_image_options_default(&o);
    o.threads = 2;
    o.target = chessboard();
    o.target.boards = 2;
    o.camera = cam;
    fc_image_view v = {img.data, img.cols, img.rows, 3, 8, img.step[0]};
    fc_image_result *r = nullptr;
    fc_error err = {{0}};
    const fc_status st = fc_image_measure_view(&v, &o, &r, &err);
    check(st == FC_OK, std::string(what) + ": measured " + err.msg);
    if (st != FC_OK)
        return NAN;
    const fc_image_report *rep = fc_image_result_report(r);
    check(rep->calib.lens_corrected == (cam != nullptr), std::string(what) + ": lens_corrected");
    const size_t n = fc_image_result_count(r);
    const fc_particle *p = fc_image_result_particles(r);
    const fc_plane_particle *q = fc_image_result_plane(r);
    const cv::Matx33d T = ts::tray_to_image(s.cam);
    std::vector<double> e;
    for (const ts::ellipse &t : s.particles) {
        const cv::Point2d at = ts::distort(s.cam, ts::map(T, {t.cx, t.cy}));
        for (size_t i = 0; q && i < n; i++)
            if (std::hypot(p[i].cx_px - at.x, p[i].cy_px - at.y) < 3)
                e.push_back(std::fabs(q[i].area_mm2 / t.area() - 1));
    }
    check(e.size() == s.particles.size(),
          std::string(what) +
              num(": %.0f of %.0f particles found", (double)e.size(), (double)s.particles.size()));
    fc_image_result_free(r);
    if (e.empty())
        return NAN;
    std::sort(e.begin(), e.end());
    return e[e.size() / 2];
}

void test_calibration_recovers_the_lens_and_corrects_areas(const std::string &dir)
{
    const std::vector<std::string> photos = calibration_photos(dir);
    std::vector<const char *> paths;
    for (const std::string &p : photos)
        paths.push_back(p.c_str());
    const fc_image_target t = chessboard();
    fc_image_camera cam;
    fc_image_camera_view views[6];
    fc_error err = {{0}};
    fc_status st =
        fc_image_calibrate_camera(paths.data(), paths.size(), &t, nullptr, &cam, views, &err);
    check(st == FC_OK, std::string("calibration: status OK ") + err.msg);
    if (st != FC_OK)
        return;
    std::printf("calibration: %d views, rms %.4f px; fx %.2f fy %.2f (truth 1500) cx %.2f cy %.2f "
                "(truth 639.5, 479.5); k1 %.5f (%.2f) k2 %.5f (%.2f) p1 %.2g p2 %.2g\n",
                cam.views, cam.rms_px, cam.fx, cam.fy, cam.cx, cam.cy, cam.k1, K1, cam.k2, K2,
                cam.p1, cam.p2);
    check(cam.views == 12 && cam.width == 1280 && cam.height == 960,
          num("calibration: %.0f views (12), width %.0f", cam.views, cam.width));
    /* the corners' rms error of the fit, 0.035 px, moves a corner of the image by
     * ~0.1 px in k1 r^2 for dk1 ~ 3e-4; 0.005 is 15 times that and a quarter of a pixel at
     * the image's corner (r^2 = 0.28, 800 px from the centre) */
    check(std::fabs(cam.k1 - K1) < 0.005,
          num("calibration: k1 %.5f (truth %.2f, within 0.005)", cam.k1, K1));
    /* k2 trades off against k1 (and k3 is fixed): a looser bound */
    check(std::fabs(cam.k2 - K2) < 0.02,
          num("calibration: k2 %.5f (truth %.2f, within 0.02)", cam.k2, K2));
    /* the focal length: 0.5 % (7.5 px), the pixel size's error it would make at the centre */
    check(std::fabs(cam.fx / 1500 - 1) < 0.005 && std::fabs(cam.fy / 1500 - 1) < 0.005,
          num("calibration: fx %.2f, fy %.2f (1500 within 0.5 %%)", cam.fx, cam.fy));
    check(cam.rms_px > 0 && cam.rms_px < 0.1, num("calibration: rms %.4f px (< 0.1)", cam.rms_px));
    for (int i = 0; i < 6; i++)
        check(views[i].boards == 2 && views[i].rms_px > 0 && views[i].rms_px < 0.1,
              num("photo %.0f: 2 boards, rms %.4f px", i, views[i].rms_px));
    /* the camera file's round trip */
    char *json = nullptr;
    st = fc_image_camera_to_json(&cam, &json, &err);
    check(st == FC_OK && json, "camera file written");
    fc_image_camera back;
    std::memset(&back, 0, sizeof back);
    st = json ? fc_image_camera_parse(json, std::strlen(json), "cam", &back, &err) : FC_EINVAL;
    check(st == FC_OK && back.k1 == cam.k1 && back.fx == cam.fx && back.cy == cam.cy &&
              back.width == cam.width && back.views == cam.views && back.rms_px == cam.rms_px,
          std::string("camera file read back exactly ") + err.msg);
    std::free(json);
    /* particles on distorted photos, with and without the camera */
    for (double tilt : {0.0, 20.0}) {
        ts::scene s = distorted(tilt, 0, 7, 0.2, 0.24);
        ts::add_particles(s, 40, 70u + (unsigned)tilt);
        const cv::Mat img = ts::render(s, 0.8, 0.01, 92, 9u);
        const double e0 = area_error(s, img, nullptr, "without --camera");
        const double e1 = area_error(s, img, &cam, "with --camera");
        std::printf("tilt %2.0f deg, k1 %.2f: median |area error| %.3f %% without the camera, "
                    "%.3f %% with it\n",
                    tilt, K1, 100 * e0, 100 * e1);
        check(e1 < 0.005,
              num("tilt %.0f: with the camera, median |area error| %.4f (< 0.5 %%)", tilt, e1));
        check(e0 > 0.015 && e0 > 5 * e1,
              num("tilt %.0f: without it %.4f, large against the camera's", tilt, e0));
    }
    /* a camera of another size is refused */
    fc_image_camera small = cam;
    small.width = 640;
    small.height = 480;
    ts::scene s = distorted(0, 0, 7, 0.2, 0.24);
    const cv::Mat img = ts::render(s, 0.8, 0.01, 0, 3u);
    fc_image_options o;
    fc_image_options_default(&o);
    o.target = chessboard();
    o.camera = &small;
    fc_image_view v = {img.data, img.cols, img.rows, 3, 8, img.step[0]};
    fc_image_result *r = nullptr;
    st = fc_image_measure_view(&v, &o, &r, &err);
    check(st == FC_EINVAL && r == nullptr && std::strstr(err.msg, "640 x 480"),
          std::string("camera of another size refused: ") + err.msg);
    fc_image_result_free(r);
    /* fewer than 3 views */
    st = fc_image_calibrate_camera(paths.data(), 1, &t, nullptr, &cam, views, &err);
    check(st == FC_EINVAL && std::strstr(err.msg, "at least 3 views"),
          std::string("2 views refused: ") + err.msg);
}

void test_bad_camera_files_are_refused()
{
    const char *bad[] = {
        "",
        "{",
        "[]",
        "{\"format\":\"feedcov-camera\"}",
        "{\"format\":\"other\",\"version\":1}",
        "{\"format\":\"feedcov-camera\",\"version\":2}",
        "{\"format\":\"feedcov-camera\",\"version\":1,\"width\":10,\"height\":10,"
        "\"camera_matrix\":{\"fx\":-1,\"fy\":1,\"cx\":1,\"cy\":1},\"distortion\":{\"k1\":0,"
        "\"k2\":0,\"p1\":0,\"p2\":0,\"k3\":0},\"rms_px\":0.1,\"views\":3}"};
    for (const char *b : bad) {
        fc_image_camera c;
        fc_error err = {{0}};
        const fc_status st = fc_image_camera_parse(b, std::strlen(b), "x.json", &c, &err);
        check(st == FC_EFORMAT && std::strstr(err.msg, "x.json"),
              std::string("bad camera file '") + b + "': " + err.msg);
    }
    fc_image_camera c;
    fc_error err = {{0}};
    check(fc_image_camera_read("/nonexistent/cam.json", &c, &err) == FC_EIO,
          std::string("missing camera file: ") + err.msg);
}

} // namespace

int main(int argc, char **argv)
{
    const std::string dir = argc > 1 ? argv[1] : ".";
    test_bad_camera_files_are_refused();
    test_calibration_recovers_the_lens_and_corrects_areas(dir);
    return fc_test::finish("test_lens");
}

/* feedcov tests: ArUco markers as the calibration target (issue 19). Photos of a tray at
 * tilts of 0, 15 and 30 degrees with four ArUco markers (dictionary 4X4_50, 20 mm) near
 * its corners and elliptic particles of known size in tray millimetres
 * (tools/synth/tilt_scene.hpp: the markers' cells from cv::aruco's drawMarker, 8 x 8
 * sub-samples per pixel, blur 0.8 px, noise 1 %, JPEG quality 92), measured through the
 * public C API with an ArUco target; the refusals (no marker, one marker, a marker's
 * margin cut by the frame, fewer than expected, markers that disagree); the dictionary
 * names; bad options. GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "check.hpp"
#include "feedcov/image.h"
#include "tilt_scene.hpp"

using fc_test::check;
namespace ts = tilt_scene;

namespace
{

__attribute__((format(printf, 1, 0))) std::string fmt(const char *f, double a, double b = 0,
                                                      double c = 0)
{
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
    char buf[300];
    std::snprintf(buf, sizeof buf, f, a, b, c);
#pragma GCC diagnostic pop
    return buf;
}

double median(std::vector<double> v)
{
    if (v.empty())
        return NAN;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

fc_image_result *measure(const cv::Mat &img, int markers, fc_status &st, fc_error &err)
{
    fc_image_options o;
    fc_image_options_default(&o);
    o.threads = 2;
    o.target.kind = FC_IMAGE_TARGET_ARUCO;
    o.target.dictionary = fc_image_aruco_dictionary("4X4_50");
    o.target.square_mm = 20;
    o.target.boards = markers;
    fc_image_view v = {img.data, img.cols, img.rows, 3, 8, img.step[0]};
    fc_image_result *r = nullptr;
    st = fc_image_measure_view(&v, &o, &r, &err);
    return r;
}

/* n markers (ids 0..n-1) near the image's corners; the second of side2 mm. */
ts::scene with_markers(double tilt, int n, double side2 = 20)
{
    ts::scene s;
    s.cam.tilt_deg = tilt;
    const double where[4][2] = {{0.16, 0.2}, {0.84, 0.2}, {0.84, 0.8}, {0.16, 0.8}};
    const cv::Matx33d T = ts::tray_to_image(s.cam);
    for (int k = 0; k < n; k++)
        s.markers.push_back(ts::marker_at(T, where[k][0] * s.cam.W, where[k][1] * s.cam.H,
                                          0.2 + 0.4 * k, 0, k, k == 1 ? side2 : 20));
    return s;
}

void test_dictionary_names()
{
    check(fc_image_aruco_dictionary("4X4_50") == 0, "4X4_50 is 0");
    check(fc_image_aruco_dictionary("dict_5x5_100") == 5, "dict_5x5_100 is 5");
    check(fc_image_aruco_dictionary("ARUCO_ORIGINAL") == 16, "ARUCO_ORIGINAL is 16");
    check(fc_image_aruco_dictionary("APRILTAG_36h11") == 20, "APRILTAG_36h11 is 20");
    check(fc_image_aruco_dictionary("4X4_5") == -1, "4X4_5 is none");
    check(fc_image_aruco_dictionary("4X4_500") == -1, "4X4_500 is none");
    check(fc_image_aruco_dictionary("") == -1 && fc_image_aruco_dictionary(nullptr) == -1,
          "empty and NULL names are none");
}

/* At each tilt: the calibration's report against the camera's truth, and the areas and
 * hull perimeters in mm^2 and mm against the ellipses'. */
void test_markers_give_the_tray_plane()
{
    for (double tilt : {0.0, 15.0, 30.0}) {
        ts::scene s = with_markers(tilt, 4);
        ts::add_particles(s, 40, 31u + (unsigned)tilt);
        const cv::Mat img = ts::render(s, 0.8, 0.01, 92, 7u);
        fc_status st;
        fc_error err = {{0}};
        fc_image_result *r = measure(img, 4, st, err);
        check(st == FC_OK, fmt("tilt %.0f: measured (status %.0f) ", tilt, st) + err.msg);
        if (st != FC_OK)
            continue;
        const fc_image_report *rep = fc_image_result_report(r);
        const fc_image_calibration &c = rep->calib;
        check(rep->verdict == FC_IMAGE_MEASURED,
              fmt("tilt %.0f: verdict %.0f ", tilt, rep->verdict) + rep->verdict_reason);
        check(c.kind == FC_IMAGE_TARGET_ARUCO && c.boards == 4 && c.corners == 16,
              fmt("tilt %.0f: %.0f markers, %.0f corners (4, 16)", tilt, c.boards,
                  (double)c.corners));
        const cv::Matx33d T = ts::tray_to_image(s.cam), Ti = T.inv();
        const cv::Point2d ctr = ts::map(Ti, {0.5 * s.cam.W, 0.5 * s.cam.H});
        const double e = 1e-4;
        const cv::Point2d px = ts::map(T, ctr), dx = ts::map(T, ctr + cv::Point2d(e, 0)) - px,
                          dy = ts::map(T, ctr + cv::Point2d(0, e)) - px;
        const double px_per_mm = std::sqrt(std::fabs(dx.x * dy.y - dx.y * dy.x)) / e;
        if (tilt > 0)
            check(std::fabs(c.tilt_deg - tilt) < 0.5,
                  fmt("tilt %.0f: measured %.3f deg (within 0.5)", tilt, c.tilt_deg));
        check(std::fabs(c.mm_per_px_centre * px_per_mm - 1) < 0.002,
              fmt("tilt %.0f: pixel %.6f mm at the centre, true %.6f (within 0.2 %%)", tilt,
                  c.mm_per_px_centre, 1 / px_per_mm));
        check(c.residual_rms_px > 0 && c.residual_rms_px < 0.1,
              fmt("tilt %.0f: residual %.4f px rms (0 < r < 0.1)", tilt, c.residual_rms_px));
        check(c.area_uncertainty_max > 0 && c.area_uncertainty_max < 0.005,
              fmt("tilt %.0f: area uncertainty %.5f at most (0 < u < 0.5 %%)", tilt,
                  c.area_uncertainty_max));
        check(c.board_disagreement < 0.015,
              fmt("tilt %.0f: markers disagree by %.5f (< 1.5 %%)", tilt, c.board_disagreement));
        const size_t n = fc_image_result_count(r);
        const fc_particle *p = fc_image_result_particles(r);
        const fc_plane_particle *q = fc_image_result_plane(r);
        check(q != nullptr, fmt("tilt %.0f: plane values", tilt));
        std::vector<double> ea, ep;
        std::vector<int> used(n, 0);
        for (const ts::ellipse &t : s.particles) {
            const cv::Point2d at = ts::map(T, {t.cx, t.cy});
            size_t best = n;
            double bd = 1e30;
            for (size_t i = 0; i < n; i++) {
                const double d = std::hypot(p[i].cx_px - at.x, p[i].cy_px - at.y);
                if (d < bd)
                    bd = d, best = i;
            }
            if (best == n || bd > 3 || !q)
                continue;
            used[best]++;
            ea.push_back(std::fabs(q[best].area_mm2 / t.area() - 1));
            ep.push_back(std::fabs(q[best].hull_perimeter_mm / t.perimeter() - 1));
        }
        check(ea.size() == s.particles.size() && n == s.particles.size(),
              fmt("tilt %.0f: %.0f of %.0f particles found, %.0f measured (the markers are "
                  "not particles)",
                  tilt, (double)ea.size(), (double)s.particles.size()) +
                  fmt(" %.0f", (double)n));
        const double ma = median(ea), mp = median(ep);
        std::printf("tilt %4.1f deg: %zu particles; median |error| area %.3f %%, hull perimeter "
                    "%.3f %%; residual %.3f px; tilt %.2f; pixel %.5f mm; area uncertainty "
                    "%.3f %%; markers disagree by %.2f %%\n",
                    tilt, ea.size(), 100 * ma, 100 * mp, c.residual_rms_px, c.tilt_deg,
                    c.mm_per_px_centre, 100 * c.area_uncertainty_max, 100 * c.board_disagreement);
        check(ma < (tilt == 0 ? 0.003 : 0.005),
              fmt("tilt %.0f: median |area error| %.4f (< %.1f %%)", tilt, ma,
                  tilt == 0 ? 0.3 : 0.5));
        check(mp < (tilt == 0 ? 0.003 : 0.005),
              fmt("tilt %.0f: median |perimeter error| %.4f (< %.1f %%)", tilt, mp,
                  tilt == 0 ? 0.3 : 0.5));
        fc_image_result_free(r);
    }
}

void refused(const ts::scene &s, int markers, const char *what, const char *reason)
{
    const cv::Mat img = ts::render(s, 0.8, 0.01, 92, 5u);
    fc_status st;
    fc_error err = {{0}};
    fc_image_result *r = measure(img, markers, st, err);
    check(st == FC_OK, std::string(what) + ": status OK " + err.msg);
    if (st != FC_OK)
        return;
    const fc_image_report *rep = fc_image_result_report(r);
    std::printf("%s: %d markers found; refused: %s\n", what, rep->calib.boards,
                rep->verdict_reason);
    check(rep->verdict == FC_IMAGE_NO_TARGET && fc_image_result_count(r) == 0 &&
              fc_image_result_plane(r) == nullptr,
          std::string(what) + ": refused, no particles (" + rep->verdict_reason + ")");
    check(std::strstr(rep->verdict_reason, reason) != nullptr,
          std::string(what) + ": the reason says '" + reason + "': " + rep->verdict_reason);
    fc_image_result_free(r);
}

void test_unusable_markers_are_refused()
{
    ts::scene none = with_markers(12, 0);
    ts::add_particles(none, 20, 3u);
    refused(none, 0, "no marker", "no ArUco marker of dictionary 4X4_50 found");

    ts::scene one = with_markers(12, 1);
    ts::add_particles(one, 20, 4u);
    refused(one, 0, "one marker", "only one ArUco marker (id 0) found");

    ts::scene three = with_markers(12, 3);
    ts::add_particles(three, 20, 5u);
    refused(three, 4, "three of four", "3 ArUco markers of dictionary 4X4_50 found, 4 expected");

    ts::scene cut = with_markers(12, 2);
    /* the first marker's black square inside, its white margin past the left edge */
    const cv::Matx33d T = ts::tray_to_image(cut.cam);
    cut.markers[0] = ts::marker_at(T, 84, 0.5 * cut.cam.H, 0.0, 0, 0);
    ts::add_particles(cut, 20, 6u);
    refused(cut, 0, "margin cut by the frame", "is cut by the image frame");

    ts::scene two = with_markers(12, 4, 22); /* the second marker printed 10 % larger */
    ts::add_particles(two, 20, 7u);
    refused(two, 0, "markers that disagree", "the ArUco markers disagree");
}

void test_bad_aruco_options_are_refused()
{
    const cv::Mat img(64, 64, CV_8UC3, cv::Scalar(128, 128, 128));
    fc_image_view v = {img.data, img.cols, img.rows, 3, 8, img.step[0]};
    struct {
        int dict;
        double side;
        int boards;
        const char *what;
    } bad[] = {{-1, 20, 0, "dictionary -1"},
               {21, 20, 0, "dictionary 21"},
               {0, 0, 0, "side 0"},
               {0, NAN, 0, "side NaN"},
               {0, 20, 9, "9 markers"}};
    for (const auto &b : bad) {
        fc_image_options o;
        fc_image_options_default(&o);
        o.target.kind = FC_IMAGE_TARGET_ARUCO;
        o.target.dictionary = b.dict;
        o.target.square_mm = b.side;
        o.target.boards = b.boards;
        fc_image_result *r = nullptr;
        fc_error err = {{0}};
        const fc_status st = fc_image_measure_view(&v, &o, &r, &err);
        check(st == FC_EINVAL && r == nullptr && err.msg[0],
              std::string(b.what) + ": FC_EINVAL (" + err.msg + ")");
        fc_image_result_free(r);
    }
}

} // namespace

int main()
{
    test_dictionary_names();
    test_bad_aruco_options_are_refused();
    test_unusable_markers_are_refused();
    test_markers_give_the_tray_plane();
    return fc_test::finish("test_aruco");
}

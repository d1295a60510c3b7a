/* feedcov tests: physical units from the photo (issue 19). Photos of a tray taken at tilts
 * of 0, 12 and 25 degrees with two printed chessboards (6 x 4 inner corners, 4 mm squares)
 * and elliptic particles of known size in tray millimetres (tools/synth/tilt_scene.hpp:
 * 8 x 8 sub-samples per pixel, blur 0.8 px, noise 1 %, JPEG quality 92), measured through
 * the public C API with a chessboard target; and the refusals (no board, a board cut by
 * the frame, fewer boards than expected, boards that disagree). GPL-3.0-or-later. */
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

fc_image_result *measure(const cv::Mat &img, int boards, fc_status &st, fc_error &err)
{
    fc_image_options o;
    fc_image_options_default(&o);
    o.threads = 2;
    o.target.kind = FC_IMAGE_TARGET_CHESSBOARD;
    o.target.cols = 6;
    o.target.rows = 4;
    o.target.square_mm = 4;
    o.target.boards = boards;
    fc_image_view v = {img.data, img.cols, img.rows, 3, 8, img.step[0]};
    fc_image_result *r = nullptr;
    st = fc_image_measure_view(&v, &o, &r, &err);
    return r;
}

ts::scene two_boards(double tilt, double square2 = 4)
{
    ts::scene s;
    s.cam.tilt_deg = tilt;
    s.boards.push_back(ts::board_at(s.cam, 0.2 * s.cam.W, 0.24 * s.cam.H, 0.15));
    s.boards.push_back(ts::board_at(s.cam, 0.78 * s.cam.W, 0.74 * s.cam.H, -0.3, square2));
    return s;
}

/* At each tilt: the areas and hull perimeters in mm^2 and mm against the truth, and
 * against the best single scale of the photo (the one that makes the median particle's
 * area right), which is what a scale typed in gives at best. */
void test_tilted_photo_measured_on_the_tray_plane()
{
    for (double tilt : {0.0, 12.0, 25.0}) {
        ts::scene s = two_boards(tilt);
        ts::add_particles(s, 40, 19u + (unsigned)tilt);
        const cv::Mat img = ts::render(s, 0.8, 0.01, 92, 7u);
        fc_status st;
        fc_error err = {{0}};
        fc_image_result *r = measure(img, 2, st, err);
        check(st == FC_OK, fmt("tilt %.0f: measured (status %.0f)", tilt, st) + " " + err.msg);
        if (st != FC_OK)
            continue;
        const fc_image_report *rep = fc_image_result_report(r);
        const fc_image_calibration &c = rep->calib;
        check(rep->verdict == FC_IMAGE_MEASURED,
              fmt("tilt %.0f: verdict %.0f ", tilt, rep->verdict) + rep->verdict_reason);
        check(c.boards == 2 && c.corners == 48, fmt("tilt %.0f: %.0f boards, %.0f corners (2, 48)",
                                                    tilt, c.boards, (double)c.corners));
        /* the truth's tilt and pixel size at the image centre (the camera's principal
         * point: the anisotropy method is exact there) */
        const cv::Matx33d T = ts::tray_to_image(s.cam), Ti = T.inv();
        const cv::Point2d ctr = ts::map(Ti, {0.5 * s.cam.W, 0.5 * s.cam.H});
        const double e = 1e-4;
        const cv::Point2d px = ts::map(T, ctr), dx = ts::map(T, ctr + cv::Point2d(e, 0)) - px,
                          dy = ts::map(T, ctr + cv::Point2d(0, e)) - px;
        const double px_per_mm = std::sqrt(std::fabs(dx.x * dy.y - dx.y * dy.x)) / e;
        /* near 0 the tilt is acos of an anisotropy within noise of 1: what matters for the
         * areas is the anisotropy itself */
        if (tilt > 0)
            check(std::fabs(c.tilt_deg - tilt) < 0.5,
                  fmt("tilt %.0f: measured %.3f deg (within 0.5)", tilt, c.tilt_deg));
        else
            check(c.anisotropy - 1 < 0.003,
                  fmt("tilt 0: anisotropy %.5f (1 within 0.3 %%; tilt %.2f deg)", c.anisotropy,
                      c.tilt_deg));
        check(std::fabs(c.mm_per_px_centre * px_per_mm - 1) < 0.003,
              fmt("tilt %.0f: pixel %.6f mm at the centre, true %.6f (within 0.3 %%)", tilt,
                  c.mm_per_px_centre, 1 / px_per_mm));
        check(c.residual_rms_px > 0 && c.residual_rms_px < 0.2,
              fmt("tilt %.0f: residual %.4f px rms (< 0.2)", tilt, c.residual_rms_px));
        check(c.area_uncertainty_max > 0 && c.area_uncertainty_max < 0.005,
              fmt("tilt %.0f: area uncertainty %.5f at most (0 < u < 0.5 %%)", tilt,
                  c.area_uncertainty_max));
        check(c.board_disagreement < 0.005,
              fmt("tilt %.0f: boards disagree by %.5f (< 0.5 %%)", tilt, c.board_disagreement));
        check(tilt == 0 || c.mm_per_px_max / c.mm_per_px_min > 1.1,
              fmt("tilt %.0f: pixel size range %.5f to %.5f", tilt, c.mm_per_px_min,
                  c.mm_per_px_max));
        /* every particle found once, nothing else (the boards are not particles) */
        const size_t n = fc_image_result_count(r);
        const fc_particle *p = fc_image_result_particles(r);
        const fc_plane_particle *q = fc_image_result_plane(r);
        check(q != nullptr, fmt("tilt %.0f: plane values", tilt));
        std::vector<double> ea, ep, e1, ratio, ear, ear_px;
        std::vector<int> used(n, 0);
        size_t matched = 0;
        for (const ts::ellipse &t : s.particles) {
            const cv::Point2d at = ts::map(T, {t.cx, t.cy});
            size_t best = n;
            double bd = 1e30;
            for (size_t i = 0; i < n; i++) {
                const double d = std::hypot(p[i].cx_px - at.x, p[i].cy_px - at.y);
                if (d < bd)
                    bd = d, best = i;
            }
            if (best == n || bd > 3 || !q) {
                std::printf("tilt %.0f: particle at %.1f,%.1f px (a %.2f mm) not found (nearest "
                            "%.1f px)\n",
                            tilt, at.x, at.y, t.a, bd);
                continue;
            }
            matched++;
            used[best]++;
            ea.push_back(std::fabs(q[best].area_mm2 / t.area() - 1));
            ep.push_back(std::fabs(q[best].hull_perimeter_mm / t.perimeter() - 1));
            ratio.push_back(t.area() / p[best].area_px);
            ear.push_back(std::fabs(q[best].aspect_ratio / (t.a / t.b) - 1));
            ear_px.push_back(std::fabs(p[best].aspect_ratio / (t.a / t.b) - 1));
        }
        size_t extra = 0;
        for (size_t i = 0; i < n; i++)
            extra += used[i] == 0;
        check(matched == s.particles.size(), fmt("tilt %.0f: %.0f of %.0f particles found", tilt,
                                                 (double)matched, (double)s.particles.size()));
        check(extra == 0,
              fmt("tilt %.0f: %.0f particles that are not in the scene", tilt, (double)extra));
        /* the single scale: the one that makes the median particle exact */
        const double s1 = median(ratio);
        for (size_t k = 0; k < ratio.size(); k++)
            e1.push_back(std::fabs(s1 / ratio[k] - 1));
        const double ma = median(ea), mp = median(ep), m1 = median(e1);
        std::printf("tilt %4.1f deg: %zu particles; median |error| area %.3f %%, hull perimeter "
                    "%.3f %%; single best scale %.2f %%; residual %.3f px; tilt %.2f; pixel "
                    "%.5f mm (%.5f-%.5f); area uncertainty %.3f %%; %zu left out at the boards; "
                    "%.2f s for the target\n",
                    tilt, matched, 100 * ma, 100 * mp, 100 * m1, c.residual_rms_px, c.tilt_deg,
                    c.mm_per_px_centre, c.mm_per_px_min, c.mm_per_px_max,
                    100 * c.area_uncertainty_max, rep->rejected_target, c.seconds);
        check(ma < 0.005, fmt("tilt %.0f: median |area error| %.4f (< 0.5 %%)", tilt, ma));
        check(mp < 0.005, fmt("tilt %.0f: median |perimeter error| %.4f (< 0.5 %%)", tilt, mp));
        std::printf("tilt %4.1f deg: aspect ratio median |error| %.3f %% on the tray, %.3f %% in "
                    "the image\n",
                    tilt, 100 * median(ear), 100 * median(ear_px));
        check(median(ear) < 0.01,
              fmt("tilt %.0f: median |aspect ratio error| %.4f on the tray (< 1 %%)", tilt,
                  median(ear)));
        if (tilt >= 12)
            check(m1 > 0.03 && m1 > 5 * ma,
                  fmt("tilt %.0f: the single scale's error %.4f is large against %.4f", tilt, m1,
                      ma));
        fc_image_result_free(r);
    }
}

/* What cannot give a scale is refused, with the reason, and no particle. */
void refused(const ts::scene &s, int boards, const char *what, const char *reason)
{
    const cv::Mat img = ts::render(s, 0.8, 0.01, 92, 5u);
    fc_status st;
    fc_error err = {{0}};
    fc_image_result *r = measure(img, boards, st, err);
    check(st == FC_OK, std::string(what) + ": status OK " + err.msg);
    if (st != FC_OK)
        return;
    const fc_image_report *rep = fc_image_result_report(r);
    std::printf("%s: %d boards found; refused: %s\n", what, rep->calib.boards, rep->verdict_reason);
    check(rep->verdict == FC_IMAGE_NO_TARGET && fc_image_result_count(r) == 0 &&
              fc_image_result_plane(r) == nullptr,
          std::string(what) + ": refused, no particles (" + rep->verdict_reason + ")");
    check(std::strstr(rep->verdict_reason, reason) != nullptr,
          std::string(what) + ": the reason says '" + reason + "': " + rep->verdict_reason);
    fc_image_result_free(r);
}

void test_unusable_targets_are_refused()
{
    ts::scene none;
    none.cam.tilt_deg = 12;
    ts::add_particles(none, 20, 3u);
    refused(none, 0, "no board", "no 6x4 chessboard found");

    ts::scene cut;
    cut.cam.tilt_deg = 12;
    /* the outer squares past the left edge, every inner corner inside */
    cut.boards.push_back(ts::board_at(cut.cam, 95, 0.5 * cut.cam.H, 0.0));
    ts::add_particles(cut, 20, 4u);
    refused(cut, 0, "board cut by the frame", "cut by the image frame");

    ts::scene hidden = two_boards(12); /* a particle lying across board 2's middle */
    const ts::chessboard &h = hidden.boards[1];
    const cv::Point2d mid = h.at(2.5 * h.square, 1.5 * h.square);
    hidden.particles.push_back(ts::ellipse{mid.x, mid.y, 4.5, 3.5, 0.4});
    ts::add_particles(hidden, 20, 7u);
    /* not found: refused only because two were asked for (docs/cli.md: give --boards) */
    refused(hidden, 2, "board partly hidden", "1 6x4 chessboard found, 2 expected");

    ts::scene deep;
    deep.cam.tilt_deg = 12;
    /* half the board beyond the left edge */
    deep.boards.push_back(ts::board_at(deep.cam, 10, 0.5 * deep.cam.H, 0.0));
    ts::add_particles(deep, 20, 8u);
    refused(deep, 0, "board cut in half by the frame", "no 6x4 chessboard found");

    ts::scene one = two_boards(12);
    one.boards.pop_back();
    ts::add_particles(one, 20, 5u);
    refused(one, 2, "one board of two", "1 6x4 chessboard found, 2 expected");

    ts::scene two = two_boards(12, 4.4); /* the second board printed 10 % larger */
    ts::add_particles(two, 20, 6u);
    refused(two, 0, "boards that disagree", "the chessboards disagree");
}

/* A particle lying on a board's white border: left out (it is cut by the painted region),
 * counted, and the others measured. */
void test_particle_on_a_board_is_left_out()
{
    ts::scene s = two_boards(12);
    const ts::chessboard &b = s.boards[0];
    const cv::Point2d at = b.at(-b.square - b.border, 0.5 * (b.rows - 1) * b.square);
    s.particles.push_back(ts::ellipse{at.x, at.y, 3.0, 2.0, 0.3});
    ts::add_particles(s, 20, 8u);
    const cv::Mat img = ts::render(s, 0.8, 0.01, 92, 9u);
    fc_status st;
    fc_error err = {{0}};
    fc_image_result *r = measure(img, 2, st, err);
    check(st == FC_OK, std::string("particle on a board: status OK ") + err.msg);
    if (st != FC_OK)
        return;
    const fc_image_report *rep = fc_image_result_report(r);
    const cv::Point2d px = ts::map(ts::tray_to_image(s.cam), at);
    const size_t n = fc_image_result_count(r);
    const fc_particle *p = fc_image_result_particles(r);
    size_t near = 0;
    for (size_t i = 0; i < n; i++)
        near += std::hypot(p[i].cx_px - px.x, p[i].cy_px - px.y) < 40;
    check(rep->rejected_target == 1 && near == 0,
          fmt("particle on a board: %.0f left out at the boards (1), %.0f measured there (0)",
              (double)rep->rejected_target, (double)near));
    check(n == s.particles.size() - 1, fmt("particle on a board: %.0f others measured, %.0f placed",
                                           (double)n, (double)s.particles.size() - 1));
    fc_image_result_free(r);
}

void test_bad_target_options_are_refused()
{
    const cv::Mat img(64, 64, CV_8UC3, cv::Scalar(128, 128, 128));
    fc_image_view v = {img.data, img.cols, img.rows, 3, 8, img.step[0]};
    struct {
        int cols, rows;
        double sq;
        int boards;
        const char *what;
    } bad[] = {{1, 4, 4, 0, "1 column"},
               {6, 65, 4, 0, "65 rows"},
               {6, 4, 0, 0, "square 0"},
               {6, 4, NAN, 0, "square NaN"},
               {6, 4, 4, 9, "9 boards"}};
    for (const auto &b : bad) {
        fc_image_options o;
        fc_image_options_default(&o);
        o.target.kind = FC_IMAGE_TARGET_CHESSBOARD;
        o.target.cols = b.cols;
        o.target.rows = b.rows;
        o.target.square_mm = b.sq;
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
    test_bad_target_options_are_refused();
    test_unusable_targets_are_refused();
    test_particle_on_a_board_is_left_out();
    test_tilted_photo_measured_on_the_tray_plane();
    return fc_test::finish("test_calib");
}

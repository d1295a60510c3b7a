/* feedcov tools: a photo of a tray at a tilt with printed chessboards and elliptic
 * particles, and its truth in tray mm (tilt_scene.hpp). GPL-3.0-or-later.
 * Usage: feedcov_tilt OUT.jpg|OUT.png [--tilt DEG] [--roll DEG] [--yaw DEG]
 *        [--boards 0|1|2] [--board1 U,V] [--square2 MM] [--k1 K] [--k2 K]
 *        [--particles N] [--seed S] [--truth TRUTH.csv]
 *        [--markers 0..4] [--dict D] [--marker-size MM] [--marker-size2 MM] [--marker1 U,V]
 * --markers puts ArUco markers (ids 0, 1, ...) of OpenCV's dictionary D (default 0,
 * 4X4_50) near the image's corners (the first at --marker1 U, V, image fractions;
 * default 0.16, 0.2), of side MM (default 20; the second's --marker-size2); --roll turns the camera
 * about the image's y axis too; --board1 places the first board's centre at image fractions U, V;
 * --k1, --k2 put the photo through a radial lens distortion (tilt_scene.hpp, distort). */
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "tilt_scene.hpp"

int main(int argc, char **argv)
{
    if (argc < 2) {
        std::fprintf(stderr, "usage: feedcov_tilt OUT [--tilt DEG] [--roll DEG] [--yaw DEG] "
                             "[--boards 0|1|2] [--board1 U,V] [--square2 MM] [--k1 K] [--k2 K] "
                             "[--particles N] [--seed S] [--truth TRUTH.csv] [--markers N] "
                             "[--dict D] [--marker-size MM] [--marker-size2 MM] "
                             "[--marker1 U,V]\n");
        return 2;
    }
    double tilt = 0, square2 = 4, roll = 0, yaw = 7, k1 = 0, k2 = 0, bu = 0.2, bv = 0.24;
    int boards = 2, n = 40, markers = 0, dict = 0;
    double msize = 20, msize2 = -1, mu = 0.16, mv = 0.2;
    unsigned seed = 1;
    const char *truth = nullptr;
    for (int i = 2; i + 1 < argc; i += 2) {
        const std::string k = argv[i];
        if (k == "--tilt")
            tilt = std::atof(argv[i + 1]);
        else if (k == "--roll")
            roll = std::atof(argv[i + 1]);
        else if (k == "--yaw")
            yaw = std::atof(argv[i + 1]);
        else if (k == "--k1")
            k1 = std::atof(argv[i + 1]);
        else if (k == "--k2")
            k2 = std::atof(argv[i + 1]);
        else if (k == "--board1") {
            if (std::sscanf(argv[i + 1], "%lf,%lf", &bu, &bv) != 2) {
                std::fprintf(stderr, "feedcov_tilt: --board1 U,V\n");
                return 2;
            }
        } else if (k == "--marker1") {
            if (std::sscanf(argv[i + 1], "%lf,%lf", &mu, &mv) != 2) {
                std::fprintf(stderr, "feedcov_tilt: --marker1 U,V\n");
                return 2;
            }
        } else if (k == "--markers")
            markers = std::atoi(argv[i + 1]);
        else if (k == "--dict")
            dict = std::atoi(argv[i + 1]);
        else if (k == "--marker-size")
            msize = std::atof(argv[i + 1]);
        else if (k == "--marker-size2")
            msize2 = std::atof(argv[i + 1]);
        else if (k == "--boards")
            boards = std::atoi(argv[i + 1]);
        else if (k == "--square2")
            square2 = std::atof(argv[i + 1]);
        else if (k == "--particles")
            n = std::atoi(argv[i + 1]);
        else if (k == "--seed")
            seed = (unsigned)std::atoi(argv[i + 1]);
        else if (k == "--truth")
            truth = argv[i + 1];
        else {
            std::fprintf(stderr, "feedcov_tilt: unknown option %s\n", argv[i]);
            return 2;
        }
    }
    tilt_scene::scene s;
    s.cam.tilt_deg = tilt;
    s.cam.roll_deg = roll;
    s.cam.yaw_deg = yaw;
    s.cam.k1 = k1;
    s.cam.k2 = k2;
    if (boards >= 1)
        s.boards.push_back(tilt_scene::board_at(s.cam, bu * s.cam.W, bv * s.cam.H, 0.15));
    if (boards >= 2)
        s.boards.push_back(
            tilt_scene::board_at(s.cam, 0.78 * s.cam.W, 0.74 * s.cam.H, -0.3, square2));
    const double where[4][2] = {{mu, mv}, {0.84, 0.2}, {0.84, 0.8}, {0.16, 0.8}};
    for (int k = 0; k < markers && k < 4; k++)
        s.markers.push_back(tilt_scene::marker_at(
            tilt_scene::tray_to_image(s.cam), where[k][0] * s.cam.W, where[k][1] * s.cam.H,
            0.2 + 0.4 * k, dict, k, k == 1 && msize2 > 0 ? msize2 : msize));
    tilt_scene::add_particles(s, n, seed);
    const std::string out = argv[1];
    const bool jpeg = out.size() > 4 && (out.substr(out.size() - 4) == ".jpg");
    const cv::Mat img = tilt_scene::render(s, 0.8, 0.01, jpeg ? 92 : 0, seed + 1000);
    if (!cv::imwrite(out, img, {cv::IMWRITE_JPEG_QUALITY, 95})) {
        std::fprintf(stderr, "feedcov_tilt: cannot write %s\n", argv[1]);
        return 1;
    }
    if (truth) {
        FILE *fp = std::fopen(truth, "w");
        if (!fp)
            return 1;
        const cv::Matx33d T = tilt_scene::tray_to_image(s.cam);
        std::fprintf(fp, "cx_px,cy_px,area_mm2,hull_perimeter_mm,eq_diameter_mm,feret_min_mm\n");
        for (const tilt_scene::ellipse &e : s.particles) {
            const cv::Point2d p = tilt_scene::distort(s.cam, tilt_scene::map(T, {e.cx, e.cy}));
            std::fprintf(fp, "%.6f,%.6f,%.9g,%.9g,%.9g,%.9g\n", p.x, p.y, e.area(), e.perimeter(),
                         2 * std::sqrt(e.a * e.b), 2 * std::min(e.a, e.b));
        }
        std::fclose(fp);
    }
    return 0;
}

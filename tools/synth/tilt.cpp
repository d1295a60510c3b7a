/* feedcov tools: a photo of a tray at a tilt with printed chessboards and elliptic
 * particles, and its truth in tray mm (tilt_scene.hpp). GPL-3.0-or-later.
 * Usage: feedcov_tilt OUT.jpg|OUT.png [--tilt DEG] [--boards 0|1|2] [--square2 MM]
 *        [--particles N] [--seed S] [--truth TRUTH.csv] */
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "tilt_scene.hpp"

int main(int argc, char **argv)
{
    if (argc < 2) {
        std::fprintf(stderr, "usage: feedcov_tilt OUT [--tilt DEG] [--boards 0|1|2] [--square2 MM] "
                             "[--particles N] [--seed S] [--truth TRUTH.csv]\n");
        return 2;
    }
    double tilt = 0, square2 = 4;
    int boards = 2, n = 40;
    unsigned seed = 1;
    const char *truth = nullptr;
    for (int i = 2; i + 1 < argc; i += 2) {
        const std::string k = argv[i];
        if (k == "--tilt")
            tilt = std::atof(argv[i + 1]);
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
    if (boards >= 1)
        s.boards.push_back(tilt_scene::board_at(s.cam, 0.2 * s.cam.W, 0.24 * s.cam.H, 0.15));
    if (boards >= 2)
        s.boards.push_back(
            tilt_scene::board_at(s.cam, 0.78 * s.cam.W, 0.74 * s.cam.H, -0.3, square2));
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
        std::fprintf(fp, "cx_px,cy_px,area_mm2,hull_perimeter_mm\n");
        for (const tilt_scene::ellipse &e : s.particles) {
            const cv::Point2d p = tilt_scene::map(T, {e.cx, e.cy});
            std::fprintf(fp, "%.6f,%.6f,%.9g,%.9g\n", p.x, p.y, e.area(), e.perimeter());
        }
        std::fclose(fp);
    }
    return 0;
}

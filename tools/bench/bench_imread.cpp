/* feedcov_bench_imread: the time OpenCV's own imread takes to decode a file (best of N),
 * the reference for the speed target of feedcov measure. GPL-3.0-or-later. */
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

int main(int argc, char **argv)
{
    if (argc < 2) {
        std::fprintf(stderr, "usage: feedcov_bench_imread FILE [RUNS]\n");
        return 2;
    }
    int runs = argc > 2 ? std::atoi(argv[2]) : 3;
    double best = 1e300;
    size_t bytes = 0;
    for (int i = 0; i < runs; i++) {
        auto t0 = std::chrono::steady_clock::now();
        cv::Mat m = cv::imread(argv[1], cv::IMREAD_UNCHANGED);
        auto t1 = std::chrono::steady_clock::now();
        if (m.empty()) {
            std::fprintf(stderr, "feedcov_bench_imread: cannot read %s\n", argv[1]);
            return 1;
        }
        bytes = m.total() * m.elemSize();
        best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
    }
    std::printf("imread %.4f s decoded %zu bytes\n", best, bytes);
    return 0;
}

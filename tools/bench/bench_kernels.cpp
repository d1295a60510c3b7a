/* feedcov_bench_kernels: the time of the per-particle distance transforms, the module's
 * fused fc_img::chamfer3 against OpenCV's three cv::distanceTransform calls it replaces,
 * on a particle-sized mask (a disc and a neighbour), best of 5 rounds of N calls; checks
 * that the results are the same. Usage: feedcov_bench_kernels [SIZE] [N] (default 42,
 * 10000). Not a test. GPL-3.0-or-later. */
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "image_impl.hpp"

int main(int argc, char **argv)
{
    const int n = argc > 1 ? std::atoi(argv[1]) : 42, reps = argc > 2 ? std::atoi(argv[2]) : 10000;
    if (n < 8 || reps < 1) {
        std::fprintf(stderr, "usage: feedcov_bench_kernels [SIZE >= 8] [N >= 1]\n");
        return 2;
    }
    cv::Mat own = cv::Mat::zeros(n, n, CV_8U), oth = cv::Mat::zeros(n, n, CV_8U);
    cv::circle(own, {n / 2, n / 2}, n / 3, cv::Scalar(255), cv::FILLED);
    cv::circle(oth, {n - 2, n - 2}, n / 8, cv::Scalar(255), cv::FILLED);
    oth &= ~own;
    std::vector<float> a((size_t)n * n), b((size_t)n * n), c((size_t)n * n);
    std::vector<int> t((size_t)3 * (n + 2) * (n + 2) + 3 * (size_t)n);
    float *out[3] = {a.data(), b.data(), c.data()};
    cv::Mat d1, d2, d3;
    double best_f = 1e30, best_o = 1e30;
    for (int round = 0; round < 5; round++) {
        int64 t0 = cv::getTickCount();
        for (int i = 0; i < reps; i++)
            fc_img::chamfer3(own.data, oth.data, own.step, n, n, out, t.data());
        int64 t1 = cv::getTickCount();
        for (int i = 0; i < reps; i++) {
            cv::distanceTransform(~own, d1, cv::DIST_L2, cv::DIST_MASK_3);
            cv::distanceTransform(~oth, d2, cv::DIST_L2, cv::DIST_MASK_3);
            cv::distanceTransform(own, d3, cv::DIST_L2, cv::DIST_MASK_3);
        }
        int64 t2 = cv::getTickCount();
        const double us = 1e6 / cv::getTickFrequency() / reps;
        best_f = std::min(best_f, (double)(t1 - t0) * us);
        best_o = std::min(best_o, (double)(t2 - t1) * us);
    }
    bool same = cv::norm(d1, cv::Mat(n, n, CV_32F, a.data()), cv::NORM_INF) == 0 &&
                cv::norm(d2, cv::Mat(n, n, CV_32F, b.data()), cv::NORM_INF) == 0 &&
                cv::norm(d3, cv::Mat(n, n, CV_32F, c.data()), cv::NORM_INF) == 0;
    std::printf("%d x %d mask: chamfer3 %.2f us, cv::distanceTransform x 3 %.2f us (best of 5 "
                "x %d); results %s\n",
                n, n, best_f, best_o, reps, same ? "identical" : "DIFFERENT");
    return same ? 0 : 1;
}

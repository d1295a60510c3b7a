/* feedcov tests: the image module's fused chamfer distance transform (fc_img::chamfer3 in
 * src/image/measure.cpp) against OpenCV's cv::distanceTransform(DIST_L2, DIST_MASK_3),
 * float for float. GPL-3.0-or-later.
 *
 * Random masks (fixed seeds) of every size from 1 x 1 to 9 x 9 and larger odd ones up to
 * 301 x 203, with densities from empty to full, rows padded (a step wider than the row),
 * with and without the second mask; plus discs and rings, the shapes measure_part gives
 * it. Each of the three outputs must equal OpenCV's transform of ~own, ~other and own
 * exactly. Usage: test_chamfer. */
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "image_impl.hpp"

static int passed, failed;

static void check(bool ok, const std::string &what)
{
    if (ok)
        passed++;
    else {
        failed++;
        std::printf("FAIL %s\n", what.c_str());
    }
}

static bool same(const cv::Mat &ref, const std::vector<float> &got, int w, int h)
{
    cv::Mat g(h, w, CV_32F, const_cast<float *>(got.data()));
    return cv::norm(ref, g, cv::NORM_INF) == 0;
}

/* own and other share one buffer layout: rows `pad` bytes wider than w. */
static void one(const cv::Mat &own, const cv::Mat &other, bool with_other, const std::string &name)
{
    const int w = own.cols, h = own.rows;
    std::vector<float> a((size_t)w * h, -1), b((size_t)w * h, -1), c((size_t)w * h, -1);
    std::vector<int> temp((size_t)3 * (w + 2) * (h + 2) + 3 * (size_t)w);
    float *out[3] = {a.data(), b.data(), c.data()};
    fc_img::chamfer3(own.ptr<unsigned char>(), with_other ? other.ptr<unsigned char>() : nullptr,
                     own.step, w, h, out, temp.data());
    cv::Mat ra, rb, rc;
    cv::distanceTransform(~own, ra, cv::DIST_L2, cv::DIST_MASK_3);
    cv::distanceTransform(own, rc, cv::DIST_L2, cv::DIST_MASK_3);
    check(same(ra, a, w, h), name + ": distance to own pixels equals OpenCV's");
    check(same(rc, c, w, h), name + ": distance inside own equals OpenCV's");
    if (with_other) {
        cv::distanceTransform(~other, rb, cv::DIST_L2, cv::DIST_MASK_3);
        check(same(rb, b, w, h), name + ": distance to other pixels equals OpenCV's");
    } else {
        bool untouched = true;
        for (float v : b)
            untouched &= v == -1;
        check(untouched, name + ": no other mask: its output left alone");
    }
}

/* A w x h view into a buffer whose rows are pad bytes longer. */
static cv::Mat padded(int w, int h, int pad, std::vector<unsigned char> &buf)
{
    buf.assign((size_t)(w + pad) * h, 0);
    return cv::Mat(h, w, CV_8U, buf.data(), (size_t)(w + pad));
}

int main()
{
    cv::RNG rng(20261213);
    std::vector<unsigned char> b1, b2;
    std::vector<std::pair<int, int>> sizes;
    for (int w = 1; w <= 9; w++)
        for (int h = 1; h <= 9; h++)
            sizes.push_back({w, h});
    sizes.insert(sizes.end(), {{42, 42}, {61, 47}, {1, 150}, {150, 1}, {301, 203}});
    for (const auto &s : sizes)
        for (double dens : {0.0, 0.05, 0.5, 0.95, 1.0})
            for (int pad : {0, 3}) {
                cv::Mat own = padded(s.first, s.second, pad, b1);
                cv::Mat oth = padded(s.first, s.second, pad, b2);
                for (int y = 0; y < own.rows; y++)
                    for (int x = 0; x < own.cols; x++) {
                        own.at<unsigned char>(y, x) = rng.uniform(0.0, 1.0) < dens ? 255 : 0;
                        oth.at<unsigned char>(y, x) =
                            !own.at<unsigned char>(y, x) && rng.uniform(0.0, 1.0) < dens ? 255 : 0;
                    }
                std::string name = std::to_string(s.first) + "x" + std::to_string(s.second) +
                                   " density " + std::to_string(dens) + " pad " +
                                   std::to_string(pad);
                one(own, oth, true, name);
                one(own, oth, false, name + " (no other)");
            }
    /* the shapes of measure_part: a particle, a neighbour, a ring */
    for (int r = 3; r <= 40; r += 7) {
        int n = 2 * r + 13;
        cv::Mat own = cv::Mat::zeros(n, n + 5, CV_8U), oth = cv::Mat::zeros(n, n + 5, CV_8U);
        cv::circle(own, cv::Point(n / 2, n / 2), r, cv::Scalar(255), cv::FILLED);
        cv::circle(own, cv::Point(n / 2, n / 2), r / 3, cv::Scalar(0), cv::FILLED);
        cv::circle(oth, cv::Point(n, n), r / 2 + 2, cv::Scalar(255), cv::FILLED);
        oth &= ~own;
        one(own, oth, true, "disc radius " + std::to_string(r));
    }
    std::printf("test_chamfer: %d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}

/* feedcov tests: the image module's own kernels against the OpenCV functions they
 * replace, exactly. GPL-3.0-or-later.
 *
 * fc_img::chamfer3 (the fused chamfer distance transform of measure_part) against
 * cv::distanceTransform(DIST_L2, DIST_MASK_3), float for float: random masks (fixed seeds)
 * of every size from 1 x 1 to 9 x 9 and larger odd ones up to 301 x 203, with densities
 * from empty to full, rows padded (a step wider than the row), with and without the second
 * mask; plus discs and rings, the shapes measure_part gives it. Each of the three outputs
 * must equal OpenCV's transform of ~own, ~other and own.
 *
 * fc_img::outer_contours (blobs traced in bands on several threads) against
 * cv::findContours(RETR_EXTERNAL, CHAIN_APPROX_NONE), point for point and in its order,
 * with 2, 3, 4 and 8 bands, on 2000 x 2100 masks built to catch every case at a cut: blobs
 * across it (discs, rings, 8-connected only diagonally across it), blobs touching it from
 * one side only, one-pixel blobs on its rows, blobs nested in the hole of a ring across it
 * and of a ring beside it, a blob taller than a band, cores of two cuts that meet, random
 * discs and rings by the thousand, empty and full masks.
 *
 * fc_img::flood_from_markers (Meyer's watershed) on a relief with one ridge, where the
 * regions are known (each marker's side, up to the ridge; nothing beyond a wall of pixels
 * not allowed), and on random reliefs against a plain priority-queue flooding written
 * here (std::priority_queue keyed by level and arrival), label for label. Usage:
 * test_kernels. */
#include <cstdio>
#include <cmath>
#include <queue>
#include <tuple>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "check.hpp"
#include "image_impl.hpp"
#include "kernel/flood.hpp"

using fc_test::check;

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

static void same_contours(const cv::Mat &m, const std::string &name)
{
    std::vector<std::vector<cv::Point>> ref;
    cv::findContours(m, ref, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    for (int t : {2, 3, 4, 8}) {
        std::vector<std::vector<cv::Point>> got;
        fc_img::outer_contours(m, got, t);
        check(got == ref, name + ", " + std::to_string(t) +
                              " bands: " + std::to_string(got.size()) +
                              " contours as findContours' " + std::to_string(ref.size()));
    }
}

static void contour_cases(cv::RNG &rng)
{
    const int W = 2000, H = 2100;
    /* the cuts for 2, 3, 4 bands */
    std::vector<int> cuts{H / 2, H / 3, 2 * H / 3, H / 4, 3 * H / 4};
    auto blank = [&] { return cv::Mat(cv::Mat::zeros(H, W, CV_8U)); };
    const cv::Scalar on(255), off(0);
    same_contours(blank(), "empty mask");
    same_contours(cv::Mat(H, W, CV_8U, on), "full mask");
    {
        cv::Mat m = blank();
        int x = 20;
        for (int y : cuts) {
            cv::circle(m, {x, y}, 9, on, cv::FILLED);           /* across */
            cv::circle(m, {x + 40, y - 10}, 9, on, cv::FILLED); /* touching from above */
            cv::circle(m, {x + 80, y + 9}, 9, on, cv::FILLED);  /* touching from below */
            m.at<unsigned char>(y - 1, x + 120) = 255;          /* one pixel each side */
            m.at<unsigned char>(y, x + 130) = 255;
            m.at<unsigned char>(y - 1, x + 140) = 255; /* diagonal across */
            m.at<unsigned char>(y, x + 141) = 255;
            cv::circle(m, {x + 200, y}, 40, on, cv::FILLED); /* a ring across, a disc in it */
            cv::circle(m, {x + 200, y}, 30, off, cv::FILLED);
            cv::circle(m, {x + 200, y + 2}, 8, on, cv::FILLED);
            cv::circle(m, {x + 300, y}, 40, on, cv::FILLED); /* the disc above the cut */
            cv::circle(m, {x + 300, y}, 30, off, cv::FILLED);
            cv::circle(m, {x + 300, y - 15}, 6, on, cv::FILLED);
            cv::circle(m, {x + 400, y - 60}, 40, on, cv::FILLED); /* a ring beside the cut */
            cv::circle(m, {x + 400, y - 60}, 30, off, cv::FILLED);
            cv::circle(m, {x + 400, y - 60}, 6, on, cv::FILLED);
            cv::rectangle(m, {x + 500, y - 30}, {x + 560, y + 30}, on, 3); /* a square ring */
            cv::rectangle(m, {x + 520, y - 5}, {x + 530, y + 5}, on, cv::FILLED);
            x = (x + 600) % (W - 600);
        }
        same_contours(m, "cases at the cuts");
        cv::Mat tall = m.clone();
        cv::rectangle(tall, {1900, 10}, {1910, H - 10}, on, cv::FILLED); /* taller than a band */
        same_contours(tall, "with a blob taller than a band");
        cv::Mat meet = m.clone();
        for (int y = H / 4; y <= 3 * H / 4; y += 20)
            cv::circle(meet, {1950, y}, 14, on, cv::FILLED); /* a chain of blobs */
        cv::rectangle(meet, {1940, H / 4}, {1960, 3 * H / 4}, on, cv::FILLED);
        same_contours(meet, "with cores that meet");
    }
    for (int trial = 0; trial < 6; trial++) {
        cv::Mat m = blank();
        int n = 500 + 700 * trial;
        for (int i = 0; i < n; i++) {
            cv::Point c(rng.uniform(0, W), rng.uniform(0, H));
            int r = rng.uniform(1, 30);
            cv::circle(m, c, r, on, cv::FILLED);
            if (r > 6 && rng.uniform(0, 3) == 0)
                cv::circle(m, c, r / 2, off, cv::FILLED);
        }
        same_contours(m, std::to_string(n) + " random discs and rings");
    }
}

/* A w x h view into a buffer whose rows are pad bytes longer. */
static cv::Mat padded(int w, int h, int pad, std::vector<unsigned char> &buf)
{
    buf.assign((size_t)(w + pad) * h, 0);
    return cv::Mat(h, w, CV_8U, buf.data(), (size_t)(w + pad));
}

/* The reference flooding: a pixel enters at max(its elevation, the level it is reached
 * from), first come first served on a level; 4-connected. */
static cv::Mat flood_reference(const cv::Mat &elev, const cv::Mat &allowed, const cv::Mat &markers)
{
    cv::Mat lab = markers.clone();
    cv::Mat queued(lab.size(), CV_8U, cv::Scalar(0));
    using entry = std::tuple<int, long, int, int>; /* level, arrival, pixel, label */
    std::priority_queue<entry, std::vector<entry>, std::greater<entry>> q;
    long seq = 0;
    const int W = lab.cols, H = lab.rows;
    auto push = [&](int x, int y, int label, int level) {
        const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
        for (int k = 0; k < 4; k++) {
            const int u = x + dx[k], v = y + dy[k];
            if (u < 0 || v < 0 || u >= W || v >= H || !allowed.at<unsigned char>(v, u) ||
                lab.at<int>(v, u) || queued.at<unsigned char>(v, u))
                continue;
            queued.at<unsigned char>(v, u) = 1;
            q.emplace(std::max<int>(elev.at<unsigned char>(v, u), level), seq++, v * W + u, label);
        }
    };
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
            if (lab.at<int>(y, x) > 0)
                push(x, y, lab.at<int>(y, x), 0);
    while (!q.empty()) {
        const auto [level, arrival, i, label] = q.top();
        (void)arrival;
        q.pop();
        lab.at<int>(i / W, i % W) = label;
        push(i % W, i / W, label, level);
    }
    return lab;
}

static void test_flood(cv::RNG &rng)
{
    /* one ridge at column 30, a wall (not allowed) at column 50, an island beyond it */
    cv::Mat elev(40, 70, CV_8U, cv::Scalar(10)), allowed(40, 70, CV_8U, cv::Scalar(255));
    elev.col(30).setTo(200);
    allowed.col(50).setTo(0);
    cv::Mat lab(40, 70, CV_32S, cv::Scalar(0));
    lab.at<int>(20, 5) = 1;
    lab.at<int>(5, 45) = 2;
    fc_img::flood_from_markers(elev, allowed, lab);
    int wrong = 0;
    for (int y = 0; y < 40; y++)
        for (int x = 0; x < 70; x++) {
            const int l = lab.at<int>(y, x);
            const int want = x < 30 ? 1 : x > 30 && x < 50 ? 2 : x == 30 ? -1 : 0;
            if (want >= 0 ? l != want : !(l == 1 || l == 2))
                wrong++;
        }
    check(wrong == 0, "flood: a ridge parts two markers, a wall stops them (" +
                          std::to_string(wrong) + " pixels wrong)");
    /* random reliefs, markers and allowed pixels, against the reference */
    for (int t = 0; t < 40; t++) {
        const int w = 1 + rng.uniform(0, 90), h = 1 + rng.uniform(0, 70);
        cv::Mat e(h, w, CV_8U), a(h, w, CV_8U), m(h, w, CV_32S, cv::Scalar(0));
        const int levels = t % 2 ? 4 : 256; /* few levels: many ties */
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++) {
                e.at<unsigned char>(y, x) = (unsigned char)rng.uniform(0, levels);
                a.at<unsigned char>(y, x) = rng.uniform(0.0, 1.0) < (t % 3 ? 0.95 : 0.7) ? 255 : 0;
                if (rng.uniform(0.0, 1.0) < 0.01)
                    m.at<int>(y, x) = 1 + rng.uniform(0, 9);
            }
        const cv::Mat ref = flood_reference(e, a, m);
        cv::Mat got = m.clone();
        fc_img::flood_from_markers(e, a, got);
        check(cv::countNonZero(ref != got) == 0,
              "flood: random relief " + std::to_string(t) + " (" + std::to_string(w) + "x" +
                  std::to_string(h) + ", " + std::to_string(levels) + " levels) as the reference");
    }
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
    contour_cases(rng);
    /* the tabulated normal distribution function of blurred_interior against erfc, on a
     * grid finer than its table's (1/64) and off it, across and beyond its range */
    double worst = 0, worst_t = 0;
    for (int i = -6 * 1000; i <= 6 * 1000; i++) {
        const double t = i / 1000.0 + 1e-4 * std::sin(i);
        const double e = std::fabs(fc_img::phi_table(t) - 0.5 * std::erfc(-t / std::sqrt(2.0)));
        if (e > worst) {
            worst = e;
            worst_t = t;
        }
    }
    std::printf("phi_table: worst |error| %.3g at %.4f\n", worst, worst_t);
    check(worst < 2e-10, "phi_table within 2e-10 of erfc on [-6, 6] (worst " +
                             std::to_string(worst) + " at " + std::to_string(worst_t) + ")");
    test_flood(rng);
    return fc_test::finish("test_kernels");
}

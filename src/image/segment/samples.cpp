/* feedcov image front end: the subsample the background is estimated from. GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>
#include <vector>
#include <cstdint>
#include "kernel/parallel.hpp"
#include "segment/segment.hpp"

namespace fc_img
{

namespace
{

template <typename T>
void take_samples_t(const cv::Mat &img, int step, double scale, big_vector<sample> &out)
{
    const int ch = img.channels();
    const int nx = std::max(0, (img.cols - step / 2 + step - 1) / step),
              ny = std::max(0, (img.rows - step / 2 + step - 1) / step);
    out.resize((size_t)nx * ny);
    /* rows of samples in parallel, each into its place: the order of a serial scan */
    parallel_ranges(cv::Range(0, ny), [&](const cv::Range &r) {
        for (int j = r.start; j < r.end; j++) {
            const int y = step / 2 + j * step;
            const T *row = img.ptr<T>(y);
            sample *o = out.data() + (size_t)j * nx;
            for (int i = 0; i < nx; i++) {
                const int x = step / 2 + i * step;
                for (int k = 0; k < 3; k++)
                    o[i].v[k] = k < ch ? (float)(row[(size_t)x * ch + k] * scale) : 0.f;
                o[i].x = x;
                o[i].y = y;
            }
        }
    });
}

} // namespace

double dist_to(const background &bg, const sample &s)
{
    double b[3];
    bg.at(s.x + 0.5, s.y + 0.5, b);
    double q = 0;
    for (int k = 0; k < bg.ch; k++)
        q += (s.v[k] - b[k]) * (s.v[k] - b[k]);
    return std::sqrt(q);
}

/* Every step-th pixel of every step-th row, from step / 2, as fractions of full scale. */
void take_samples(const cv::Mat &img, int step, double scale, big_vector<sample> &out)
{
    if (img.depth() == CV_16U)
        take_samples_t<uint16_t>(img, step, scale, out);
    else
        take_samples_t<uint8_t>(img, step, scale, out);
}

} // namespace fc_img

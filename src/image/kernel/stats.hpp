/* feedcov image front end: medians and Otsu's threshold (kernel/stats.cpp). Internal
 * (C++ only). GPL-3.0-or-later. Pure functions; thread-safe. */
#ifndef FEEDCOV_IMAGE_KERNEL_STATS_HPP
#define FEEDCOV_IMAGE_KERNEL_STATS_HPP

#include <algorithm>
#include <cstddef>
#include <vector>

#include "image_impl.hpp"

namespace fc_img
{

/* The median of [b, e) (the upper one of an even count), reordering it; 0 if empty. */
double median_of(float *b, float *e);
double median_of(std::vector<float> &v);

/* Median of the values get(0..n-1) that lie in [lo, hi], from a 4096-bin histogram with
 * linear interpolation inside the bin (others are ignored); lo if there are none. */
template <typename F> double hist_median(size_t n, F get, double lo, double hi)
{
    const int NB = 4096;
    std::vector<double> h(NB, 0.0);
    double cnt = 0;
    for (size_t i = 0; i < n; i++) {
        double x = get(i);
        if (x < lo || x > hi)
            continue;
        int b = std::min(NB - 1, (int)((x - lo) / (hi - lo) * NB));
        h[(size_t)b] += 1;
        cnt++;
    }
    if (cnt == 0)
        return lo;
    double acc = 0;
    for (int b = 0; b < NB; b++) {
        if (acc + h[(size_t)b] >= cnt / 2) {
            double f = h[(size_t)b] > 0 ? (cnt / 2 - acc) / h[(size_t)b] : 0.5;
            return lo + (b + f) * (hi - lo) / NB;
        }
        acc += h[(size_t)b];
    }
    return hi;
}

/* Otsu's threshold of values in [0, vmax] (1024 bins); 0 if there are none. */
double otsu(const big_vector<float> &d, double vmax);

} // namespace fc_img

#endif

/* feedcov image front end: medians and Otsu's threshold. GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>
#include <vector>
#include "kernel/stats.hpp"

namespace fc_img
{

double median_of(float *b, float *e)
{
    if (b == e)
        return 0.0;
    float *m = b + (e - b) / 2;
    std::nth_element(b, m, e);
    return *m;
}

double median_of(std::vector<float> &v)
{
    return median_of(v.data(), v.data() + v.size());
}

double otsu(const big_vector<float> &d, double vmax)
{
    const int NB = 1024;
    if (d.empty() || !(vmax > 0))
        return 0.0;
    std::vector<double> h(NB, 0.0);
    for (float x : d) {
        int b = (int)(x / vmax * (NB - 1) + 0.5);
        h[std::min(std::max(b, 0), NB - 1)] += 1;
    }
    double total = (double)d.size(), sum = 0;
    for (int i = 0; i < NB; i++)
        sum += i * h[i];
    double wb = 0, sb = 0, best = -1;
    int bi = 0;
    for (int i = 0; i < NB; i++) {
        wb += h[i];
        if (wb == 0)
            continue;
        double wf = total - wb;
        if (wf == 0)
            break;
        sb += i * h[i];
        double mb = sb / wb, mf = (sum - sb) / wf;
        double between = wb * wf * (mb - mf) * (mb - mf);
        if (between > best) {
            best = between;
            bi = i;
        }
    }
    return (bi + 0.5) / (NB - 1) * vmax;
}

} // namespace fc_img

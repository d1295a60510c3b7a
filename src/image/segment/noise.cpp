/* feedcov image front end: the background's noise. GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>
#include <vector>

#include "kernel/stats.hpp"
#include "segment/segment.hpp"

namespace fc_img
{

double background_noise(const big_vector<sample> &smp, const big_vector<float> &d, double t_otsu,
                        const background &bg)
{
    const int ch = bg.ch;
    std::vector<float> eall; /* the departures, channel by channel */
    std::vector<size_t> sel; /* the background samples, at most 32768 of them (an sd
                              * to 0.4 %): every stride-th */
    size_t nbg = 0;
    for (size_t i = 0; i < smp.size(); i++)
        nbg += d[i] <= t_otsu;
    const size_t stride = std::max<size_t>(1, (nbg + 32767) / 32768);
    for (size_t i = 0, j = 0; i < smp.size(); i++)
        if (d[i] <= t_otsu && j++ % stride == 0)
            sel.push_back(i);
    eall.resize(sel.size() * (size_t)ch);
    const size_t ns = sel.size();
    for (size_t j = 0; j < ns; j++) {
        const sample &q = smp[sel[j]];
        double b[3];
        bg.at(q.x + 0.5, q.y + 0.5, b);
        for (int k = 0; k < ch; k++)
            eall[(size_t)k * ns + j] = (float)(q.v[k] - b[k]);
    }
    double var = 0;
    for (int k = 0; k < ch; k++) {
        const float *e = eall.data() + (size_t)k * ns;
        const double lim = std::max(t_otsu, 1e-9);
        const double med = hist_median(
            ns, [&](size_t i) { return (double)e[i]; }, -lim, lim);
        const double mad = hist_median(
            ns, [&](size_t i) { return std::fabs(e[i] - med); }, 0.0, 2 * lim);
        /* then the rms within 3.5 of those sd: the median of quantised values moves
         * in steps of the quantum, the rms does not */
        const double cut = 3.5 * 1.4826 * mad;
        double ss = 0;
        size_t m = 0;
        for (size_t i = 0; i < ns; i++)
            if (std::fabs(e[i] - med) <= cut) {
                ss += (e[i] - med) * (e[i] - med);
                m++;
            }
        var += m ? ss / (double)m : 0.0;
    }
    return std::sqrt(var / ch);
}

} // namespace fc_img

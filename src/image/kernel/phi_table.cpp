/* feedcov image front end: the tabulated normal distribution function. GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>
#include <vector>
#include "image_impl.hpp"

namespace fc_img
{

/* The standard normal distribution function Phi(t) for |t| < 5 from a table of Phi and
 * its derivative at steps of h = 1/64, by cubic Hermite interpolation, whose error is at
 * most h^4 / 384 times the largest fourth derivative of Phi (0.55, near t = 0.74): 8.6e-11
 * (test_kernels checks 2e-10 against 0.5 erfc(-t / sqrt 2)). A table because erfc and its
 * exp are called for every pixel of a blurred outline (docs/performance.md). */
double phi_table(double t)
{
    const int N = 64 * 10;
    struct table {
        double p[N + 1], d[N + 1];
        table()
        {
            for (int i = 0; i <= N; i++) {
                const double x = -5.0 + i / 64.0;
                p[i] = 0.5 * std::erfc(-x / std::sqrt(2.0));
                /* the derivative per step: exp(-x^2 / 2) / sqrt(2 pi) / 64 */
                d[i] = std::exp(-0.5 * x * x) * 0.3989422804014327 / 64.0;
            }
        }
    };
    static const table T;
    if (!(t > -5.0))
        return 0.5 * std::erfc(-t / std::sqrt(2.0));
    if (!(t < 5.0))
        return 0.5 * std::erfc(-t / std::sqrt(2.0));
    const double u = (t + 5.0) * 64.0;
    int i = (int)u;
    if (i >= N)
        i = N - 1;
    const double f = u - i, f2 = f * f, f3 = f2 * f;
    return (2 * f3 - 3 * f2 + 1) * T.p[i] + (f3 - 2 * f2 + f) * T.d[i] +
           (-2 * f3 + 3 * f2) * T.p[i + 1] + (f3 - f2) * T.d[i + 1];
}

} // namespace fc_img

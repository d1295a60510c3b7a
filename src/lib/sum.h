/* feedcov: accurate sums (private). GPL-3.0-or-later.
 * Neumaier's compensated summation; the error of a sum of n terms is about
 * 2 eps * sum |x_i| independently of n, so sums over 10^7 particles keep full precision. */
#ifndef FEEDCOV_SUM_H
#define FEEDCOV_SUM_H

#include <math.h>

typedef struct fc_ksum {
    double s, c;
} fc_ksum;

static inline void fc_ksum_add(fc_ksum *k, double x)
{
    double t = k->s + x;
    if (fabs(k->s) >= fabs(x))
        k->c += (k->s - t) + x;
    else
        k->c += (x - t) + k->s;
    k->s = t;
}

static inline double fc_ksum_value(const fc_ksum *k)
{
    return k->s + k->c;
}

#endif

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

/* Blocked summation for long loops: plain (vectorisable) additions within blocks of
 * FC_BSUM_BLOCK terms, compensated additions of the block sums. Relative error of a sum
 * of positive terms at most about (FC_BSUM_BLOCK + 2) eps, whatever n. */
#define FC_BSUM_BLOCK 512

typedef struct fc_bsum {
    double block;
    unsigned cnt;
    fc_ksum total;
} fc_bsum;

static inline void fc_bsum_add(fc_bsum *b, double x)
{
    b->block += x;
    if (++b->cnt == FC_BSUM_BLOCK) {
        fc_ksum_add(&b->total, b->block);
        b->block = 0.0;
        b->cnt = 0;
    }
}

static inline double fc_bsum_value(const fc_bsum *b)
{
    fc_ksum t = b->total;
    fc_ksum_add(&t, b->block);
    return fc_ksum_value(&t);
}

#define FC_BSUM_INIT                                                                               \
    {                                                                                              \
        0.0, 0u,                                                                                   \
        {                                                                                          \
            0.0, 0.0                                                                               \
        }                                                                                          \
    }

#endif

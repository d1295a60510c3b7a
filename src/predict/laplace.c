/* feedcov: compressed Laplace transforms of positive node measures. GPL-3.0-or-later.
 *
 * See laplace.h for the expansion. Truncation: for |y u| <= x, the remainder of the
 * exponential series after order K is at most x^(K+1) / (K+1)! * e^x, relative to the
 * exact exp(-y u) >= e^-x, so the relative error of a bin is at most
 *   r(x) = x^(K+1) / (K+1)! * e^(2x).
 * A bin is expanded only where r(x) <= 2^-53 / 4; otherwise its exact value is bounded
 * above by M_{b,0} exp(-y (1 - delta_b)) and, if that bound is not negligible against
 * the expanded part, the caller sums exactly. Bins are found from the top bits of the
 * IEEE-754 representation of c (exponent and `bits` mantissa bits), no logarithm. */
#define _DEFAULT_SOURCE /* lgamma_r */
#include "laplace.h"

#include "alloc.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

struct fc_laplace {
    size_t nbins;
    int order;       /* K */
    double x_max;    /* largest |y u| for which r(x) <= tol */
    double *cb;      /* bin centres */
    double *delta;   /* max |u| in the bin */
    double *m0;      /* sum of weights in the bin */
    double *S;       /* nbins x (K+1): M_n / n! */
    double *T;       /* nbins x (K+1): (M_n + M_{n+1}) / n!  (for D) */
    size_t *start;   /* nbins + 1: the nodes of bin b are nc[start[b] .. start[b+1]) */
    double *nc, *nw; /* the nodes sorted by bin, summed directly where a bin cannot be expanded */
};

static uint64_t bits_of(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

static double double_of(uint64_t u)
{
    double x;
    memcpy(&x, &u, sizeof x);
    return x;
}

/* Largest x with x^(K+1)/(K+1)! e^(2x) <= tol, by bisection (monotone in x). */
static double expansion_limit(int K, double tol)
{
    double lo = 0.0, hi = 4.0;
    int sign; /* lgamma_r, not lgamma, which writes the global signgam (feeds are built on
               * several threads at once, e.g. by fc_fit_sample's bootstrap) */
    double lgk = lgamma_r((double)K + 2.0, &sign);
    for (int it = 0; it < 200; it++) {
        double mid = 0.5 * (lo + hi);
        double lr = (K + 1) * log(mid) - lgk + 2.0 * mid;
        if (lr <= log(tol))
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

void fc_laplace_free(fc_laplace *lt)
{
    if (!lt)
        return;
    free(lt->cb);
    free(lt->delta);
    free(lt->m0);
    free(lt->S);
    free(lt->T);
    free(lt->start);
    free(lt->nc);
    free(lt->nw);
    free(lt);
}

size_t fc_laplace_nbins(const fc_laplace *lt)
{
    return lt ? lt->nbins : 0;
}

/* The dense bins of the nodes: bin b holds the c whose top bits (exponent and the first
 * bits of the mantissa) are bmin + b; its moments M_{b,n} = sum w u^n, n = 0..K+1, about
 * the bin's centre (u = c / centre - 1), and the largest |u|. */
typedef struct bins {
    int shift, K;
    uint64_t bmin;
    size_t span, stride;
    double *acc;  /* span x stride moments */
    double *dmax; /* largest |u| per bin */
    double *inv;  /* 1 / the bin's centre */
} bins;

static void bins_free(bins *bs)
{
    free(bs->acc);
    free(bs->dmax);
    free(bs->inv);
}

static int bins_fill(bins *bs, size_t n, const double *c, const double *w, int bits, int K)
{
    bs->K = K;
    bs->shift = 52 - bits;
    uint64_t bmin = UINT64_MAX, bmax = 0;
    for (size_t j = 0; j < n; j++) {
        uint64_t b = bits_of(c[j]) >> bs->shift;
        if (b < bmin)
            bmin = b;
        if (b > bmax)
            bmax = b;
    }
    bs->bmin = bmin;
    bs->span = (size_t)(bmax - bmin) + 1;
    bs->stride = (size_t)K + 2;
    bs->acc = calloc(bs->span * bs->stride, sizeof *bs->acc);
    bs->dmax = calloc(bs->span, sizeof *bs->dmax);
    bs->inv = malloc(bs->span * sizeof *bs->inv);
    if (!bs->acc || !bs->dmax || !bs->inv)
        return 0;
    for (size_t b = 0; b < bs->span; b++) {
        double lo = double_of((bmin + b) << bs->shift);
        double hi = double_of((bmin + b + 1) << bs->shift);
        bs->inv[b] = 2.0 / (lo + hi);
    }
    for (size_t j = 0; j < n; j++) {
        size_t b = (size_t)((bits_of(c[j]) >> bs->shift) - bmin);
        double u = c[j] * bs->inv[b] - 1.0;
        double au = fabs(u);
        if (au > bs->dmax[b])
            bs->dmax[b] = au;
        double *m = bs->acc + b * bs->stride;
        double p = w[j];
        for (int k = 0; k < K + 2; k++) {
            m[k] += p;
            p *= u;
        }
    }
    return 1;
}

/* The bins of positive weight, compacted into lt: centres, |u| bounds, M_0 and the
 * Taylor coefficients S_k = M_k / k!, T_k = (M_k + M_{k+1}) / k!. */
static int compact_bins(fc_laplace *lt, const bins *bs)
{
    const int K = bs->K;
    size_t nb = 0;
    for (size_t b = 0; b < bs->span; b++)
        if (bs->acc[b * bs->stride] > 0.0)
            nb++;
    lt->nbins = nb;
    lt->order = K;
    lt->x_max = expansion_limit(K, DBL_EPSILON / 8.0);
    lt->cb = malloc(nb * sizeof(double));
    lt->delta = malloc(nb * sizeof(double));
    lt->m0 = malloc(nb * sizeof(double));
    lt->S = malloc(nb * (size_t)(K + 1) * sizeof(double));
    lt->T = malloc(nb * (size_t)(K + 1) * sizeof(double));
    if (!lt->cb || !lt->delta || !lt->m0 || !lt->S || !lt->T)
        return 0;
    size_t i = 0;
    for (size_t b = 0; b < bs->span; b++) {
        const double *m = bs->acc + b * bs->stride;
        if (!(m[0] > 0.0))
            continue;
        lt->cb[i] = 1.0 / bs->inv[b];
        lt->delta[i] = bs->dmax[b];
        lt->m0[i] = m[0];
        double fact = 1.0;
        for (int k = 0; k <= K; k++) {
            if (k > 0)
                fact *= k;
            lt->S[i * (size_t)(K + 1) + (size_t)k] = m[k] / fact;
            lt->T[i * (size_t)(K + 1) + (size_t)k] = (m[k] + m[k + 1]) / fact;
        }
        i++;
    }
    return 1;
}

/* Counting sort of the nodes by bin (dense bin -> compact index via the weights) into
 * lt->nc, lt->nw, with each bin's first node in lt->start. */
static int sort_nodes(fc_laplace *lt, const bins *bs, size_t n, const double *c, const double *w)
{
    const size_t nb = lt->nbins;
    size_t *map = malloc(bs->span * sizeof *map), *fill = malloc((nb + 1) * sizeof *fill);
    lt->start = calloc(nb + 1, sizeof *lt->start);
    lt->nc = fc_alloc_doubles(n);
    lt->nw = fc_alloc_doubles(n);
    int ok = map && fill && lt->start && lt->nc && lt->nw;
    if (ok) {
        size_t i = 0;
        for (size_t b = 0; b < bs->span; b++)
            map[b] = bs->acc[b * bs->stride] > 0.0 ? i++ : SIZE_MAX;
        for (size_t j = 0; j < n; j++) {
            size_t b = map[(bits_of(c[j]) >> bs->shift) - bs->bmin];
            if (b != SIZE_MAX)
                lt->start[b + 1]++;
        }
        for (size_t b = 0; b < nb; b++)
            lt->start[b + 1] += lt->start[b];
        for (size_t b = 0; b < nb; b++)
            fill[b] = lt->start[b];
        for (size_t j = 0; j < n; j++) {
            size_t b = map[(bits_of(c[j]) >> bs->shift) - bs->bmin];
            if (b == SIZE_MAX)
                continue;
            lt->nc[fill[b]] = c[j];
            lt->nw[fill[b]] = w[j];
            fill[b]++;
        }
    }
    free(map);
    free(fill);
    return ok;
}

fc_laplace *fc_laplace_build(size_t n, const double *c, const double *w, int bits, int order)
{
    if (n == 0 || bits < 1 || bits > 20 || order < 2 || order > 30)
        return NULL;
    bins bs = {0, 0, 0, 0, 0, NULL, NULL, NULL};
    fc_laplace *lt = calloc(1, sizeof *lt);
    int ok = lt && bins_fill(&bs, n, c, w, bits, order) && compact_bins(lt, &bs) &&
             sort_nodes(lt, &bs, n, c, w);
    bins_free(&bs);
    if (!ok) {
        fc_laplace_free(lt);
        return NULL;
    }
    return lt;
}

int fc_laplace_eval(const fc_laplace *lt, double omega, double *E, double *D)
{
    const int K = lt->order;
    const size_t K1 = (size_t)K + 1;
    double e_sum = 0.0, d_sum = 0.0;
    for (size_t b = 0; b < lt->nbins; b++) {
        double y = omega * lt->cb[b];
        double x = y * lt->delta[b];
        if (x > lt->x_max) {
            /* Not expandable: negligible (bounded by m0 exp(-y (1 - delta)) against what is
             * already summed, bins come in increasing c), or summed node by node. */
            double bound = lt->m0[b] * exp(-y * (1.0 - lt->delta[b]));
            if (bound * lt->cb[b] * (1.0 + lt->delta[b]) <= 1e-18 * d_sum && bound <= 1e-18 * e_sum)
                continue;
            for (size_t j = lt->start[b]; j < lt->start[b + 1]; j++) {
                double t = lt->nw[j] * exp(-omega * lt->nc[j]);
                e_sum += t;
                d_sum += t * lt->nc[j];
            }
            continue;
        }
        const double *S = lt->S + b * K1;
        const double *T = lt->T + b * K1;
        double a = S[K], t = T[K];
        for (int k = K - 1; k >= 0; k--) {
            a = a * (-y) + S[k];
            t = t * (-y) + T[k];
        }
        double ey = exp(-y);
        e_sum += ey * a;
        d_sum += ey * t * lt->cb[b];
    }
    if (E)
        *E = e_sum;
    if (D)
        *D = d_sum;
    return 0;
}

/* feedcov: compressed Laplace transforms of positive node measures (private).
 * GPL-3.0-or-later.
 *
 * For nodes (c_j >= 1, w_j >= 0) the predictor needs, at many omega,
 *   E(omega) = sum_j w_j exp(-omega c_j)      and     D(omega) = sum_j w_j c_j exp(-omega c_j).
 * The nodes are grouped into bins of narrow relative width in c; in bin b with centre
 * c_b and u_j = c_j / c_b - 1,
 *   sum_{j in b} w_j exp(-omega c_j) = exp(-y) sum_n (-y)^n / n! M_{b,n},   y = omega c_b,
 *   M_{b,n} = sum_{j in b} w_j u_j^n,
 * which is a Taylor series in y u_j, truncated at order K. Because every term is positive,
 * a relative truncation bound per bin bounds the relative error of the total. */
#ifndef FEEDCOV_LAPLACE_H
#define FEEDCOV_LAPLACE_H

#include <stddef.h>

typedef struct fc_laplace fc_laplace;

/* Builds the compressed form; returns NULL when out of memory. bits: mantissa bits of
 * the bins (relative width 2^-bits); order: Taylor order K (2..30). */
fc_laplace *fc_laplace_build(size_t n, const double *c, const double *w, int bits, int order);
void fc_laplace_free(fc_laplace *lt);
size_t fc_laplace_nbins(const fc_laplace *lt);

/* E and D at omega (either pointer may be NULL). Bins that cannot be expanded to full
 * precision at this omega are summed node by node. Returns 0. */
int fc_laplace_eval(const fc_laplace *lt, double omega, double *E, double *D);

#endif

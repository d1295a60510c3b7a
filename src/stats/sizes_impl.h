/* feedcov: what the size-distribution files share (src/stats/sizes.c, sizes_boot.c; not
 * installed). GPL-3.0-or-later. */
#ifndef FEEDCOV_SIZES_IMPL_H
#define FEEDCOV_SIZES_IMPL_H

#include <stddef.h>

#include "feedcov/status.h"

/* A sample sorted by size with its Q_r weights w_i (x_i / x_max)^r (scaled by the
 * largest size so that x^3 cannot overflow) and their total. */
typedef struct fc_size_sorted {
    size_t n;
    double *x, *v; /* sizes ascending, their weights */
    size_t *idx;   /* each one's place in the caller's arrays */
    double total;
} fc_size_sorted;

/* The sample sorted (the arguments and errors of fc_size_quantiles). */
fc_status fc_size_sort(size_t n, const double *x, const double *w, int r, fc_size_sorted *s,
                       fc_error *err);
void fc_size_sorted_free(fc_size_sorted *s);

/* The quantiles at p[0..np-1] of s, each particle's weight times mult[k] (mult NULL: 1;
 * a bootstrap resample's multiplicities), into out; q: n doubles of work. The weights
 * times mult must not all be 0. */
void fc_size_sorted_quantiles(const fc_size_sorted *s, const double *mult, double *q, size_t np,
                              const double *p, double *out);

#endif

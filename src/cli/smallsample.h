/* feedcov command line: samples too small for a bootstrap interval. GPL-3.0-or-later. */
#ifndef FEEDCOV_SMALLSAMPLE_H
#define FEEDCOV_SMALLSAMPLE_H

#include <stddef.h>

/* Fewest distinct particles (of positive weight) for a bootstrap percentile interval to be
 * reported without a warning. The rule: for the mean of n normal values the percentile
 * interval is mean +- z s sqrt((n - 1) / n) / sqrt(n) where the exact one has t_{n-1}
 * instead of z; at a nominal 95 % it covers about 60 % of the time for n = 2, 85 % for
 * n = 5, 90.5 % for n = 10 and 93 % for n = 20. Below 10 the interval misses more than
 * twice as often as it claims, and a sample's resamples are few: n draws from m distinct
 * particles give at most C(n + m - 1, n) distinct resamples (3 for two particles, 92378
 * for ten), so that the interval's ends are a handful of values repeated. */
#define FC_BOOT_MIN_DISTINCT 10

/* Whether the n particles (weight may be NULL) are too few for a bootstrap interval at
 * level (see FC_BOOT_MIN_DISTINCT); if so writes a one-line note into note (e.g. "2
 * distinct particles: at most 3 distinct resamples; the 95 % intervals are not meaningful
 * below 10 distinct particles") and returns 1. */
int fc_boot_too_small(size_t n, const double *area, const double *perim, const double *weight,
                      double level, char *note, size_t len);

#endif

/* feedcov: size distributions as sieve analyses and image analysers report them (part of
 * the statistics module, with fit.h, ksample.h and resample.h).
 *
 * Copyright (C) 2026 the feedcov authors. GPL-3.0-or-later.
 *
 * ISO 9276-1:1998 notation: Q_r(x) is the cumulative distribution of a size x weighted
 * by x^r, r = 0 by number, 2 by projected area, 3 by volume (mass, at one density); each
 * particle counts with its sampling weight w_i (the Miles-Lantuejoul weight of a border
 * correction, or 1) times x_i^r:
 *
 *   Q_r(x) = sum_{x_i <= x} w_i x_i^r / sum_i w_i x_i^r.
 *
 * The size x is whatever the caller passes: feedcov's commands pass the equivalent circle
 * diameter (sqrt(4 A / pi), for which Q_2 is the share of projected area exactly) and the
 * minimum Feret diameter (the narrowest caliper width of the outline, the width a
 * particle lying flat presents to a sieve's square mesh: it is what decides whether a
 * flat particle passes, ISO 13322-2 and the Camsizer's x_c,min); see docs/methods.md.
 * Q_3 assumes a particle's volume grows as x^3 (one shape at all sizes).
 *
 * Quantiles x_{r,p} (D10, D50, D90 for p = 0.1, 0.5, 0.9) invert Q_r through the
 * midpoints of its steps: the k-th smallest size sits at P_k = (Q_r(x_(k-1)) + Q_r(x_(k)))
 * / 2 (Hazen's plotting position, weighted), linearly interpolated between them and held
 * at the smallest and largest size beyond. A sieve of aperture a passes the share
 * Q_r(a-) of the sample (the sizes below a).
 *
 * Memory: every array is the caller's; nothing is kept between calls. Threads: no global
 * state; any number of calls may run at once.
 */
#ifndef FEEDCOV_SIZES_H
#define FEEDCOV_SIZES_H

#include <stddef.h>

#include "feedcov/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The most sieves fc_sieves_parse accepts. */
#define FC_SIEVES_MAX 64

/* The quantiles x_{r,p[j]} of the sizes x[0..n-1] (each > 0 and finite) weighted by
 * w[i] x[i]^r (w NULL: all 1; else each >= 0 and finite, not all 0), r = 0..3, for the
 * nq probabilities p (each in [0, 1]), into out[0..nq-1]. Errors: FC_EINVAL (n = 0, a
 * size or weight or p out of its domain, r outside 0..3, all weight 0), FC_ENOMEM. */
fc_status fc_size_quantiles(size_t n, const double *x, const double *w, int r, size_t nq,
                            const double *p, double *out, fc_error *err);

/* The shares of the sample passing the na sieves of apertures a[j] (each > 0, in the
 * sizes' unit): Q_r(a[j]-), into out[0..na-1]. Same arguments and errors as
 * fc_size_quantiles. */
fc_status fc_size_passing(size_t n, const double *x, const double *w, int r, size_t na,
                          const double *a, double *out, fc_error *err);

/* The cumulative curve Q_r: the sizes sorted into xs[0..n-1] and the midpoint P_k of
 * each one's step into q[0..n-1] (the points the quantiles interpolate; for a plot).
 * Same arguments and errors as fc_size_quantiles. */
fc_status fc_size_curve(size_t n, const double *x, const double *w, int r, double *xs, double *q,
                        fc_error *err);

/* The bootstrap values of the quantiles: B resamples of the n particles with their
 * weights, resample b the one the figures' bootstrap draws as b under the same seed
 * (fc_fit_bootstrap_figures, fit.h: n draws with replacement from its own stream, drawn
 * again while all weights drawn are 0), each one's quantiles as fc_size_quantiles gives
 * them, into vals[j * B + b] (vals: nq * B doubles, the caller's). B 10..1e6.
 * Deterministic for a seed. Errors: those of fc_size_quantiles, FC_EINVAL for B,
 * FC_ENUMERIC when 1000 draws of a resample in a row weigh 0, FC_ELIMIT for 2^32
 * particles or more (vals partly written then). */
fc_status fc_size_quantiles_boot(size_t n, const double *x, const double *w, int r, size_t nq,
                                 const double *p, size_t B, unsigned long seed, double *vals,
                                 fc_error *err);

/* Percentile bootstrap intervals of the quantiles: the (1 - level) / 2 and (1 + level) / 2
 * quantiles of the B values fc_size_quantiles_boot gives for each, into lo[0..nq-1] and
 * hi[0..nq-1]. 0 < level < 1. Errors: those of fc_size_quantiles_boot, FC_EINVAL for
 * level, FC_ENOMEM. */
fc_status fc_size_quantiles_ci(size_t n, const double *x, const double *w, int r, size_t nq,
                               const double *p, size_t B, unsigned long seed, double level,
                               double *lo, double *hi, fc_error *err);

/* Parses a list of sieve apertures, "2.8,4,5.6": 1 to FC_SIEVES_MAX numbers separated by
 * commas (spaces allowed around them), each > 0 and finite, strictly increasing, into
 * a[0..*n-1] (a holds FC_SIEVES_MAX). Errors: FC_EINVAL, naming the item and its
 * position, for anything else. */
fc_status fc_sieves_parse(const char *text, double *a, size_t *n, fc_error *err);

#ifdef __cplusplus
}
#endif

#endif

/* feedcov: a description of the particles fed onto the plane.
 *
 * Copyright (C) 2026 the feedcov authors. GPL-3.0-or-later.
 *
 * A feed is what the predictor needs to know of the particles: their area and
 * (convex-hull) perimeter, as a number distribution. Four kinds exist:
 *
 *   identical   all particles alike, shape factor s = P / sqrt(4 pi A)   (eq. 22, 29)
 *   mixture     N types with number fractions k_i, areas A_i, perimeters P_i (eqs. 10-21, 24-28)
 *   lognormal   A ~ LN(mu_A, sigma_A) and (s - 1) ~ LN(mu_s, sigma_s), independent (sect. 2.4)
 *   empirical   a table of measured particles, each one type, optional weights
 *
 * Areas and perimeters may be in any consistent unit (px^2 and px, mm^2 and mm);
 * the coverage fractions do not depend on the unit. A feed is immutable once made
 * and may be used from several threads at once.
 *
 * Ownership: every constructor allocates a new fc_feed into *out that the caller
 * releases with fc_feed_free(); on error *out is set to NULL. Input arrays are
 * copied; the caller keeps ownership of them.
 */
#ifndef FEEDCOV_FEED_H
#define FEEDCOV_FEED_H

#include <stddef.h>

#include "feedcov/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct fc_feed fc_feed;

typedef enum fc_feed_kind {
    FC_FEED_IDENTICAL = 0,
    FC_FEED_MIXTURE = 1,
    FC_FEED_LOGNORMAL = 2,
    FC_FEED_EMPIRICAL = 3
} fc_feed_kind;

/* How a feed is turned into the numbers the predictor sums over. */
typedef struct fc_feed_options {
    /* sizeof(fc_feed_options) as the caller was compiled with, set by
     * fc_feed_options_default: options added to later versions go at the end, and a
     * caller built against an earlier header gets their defaults; a size this library
     * does not know is refused (FC_EINVAL). Fill the struct with fc_feed_options_default,
     * then change what you need. The caller owns the struct; the library reads it during
     * the call only. */
    size_t size;
    /* Mixtures: the number fractions must sum to 1 within this absolute tolerance;
     * they are then divided by their sum. Default 1e-6. */
    double k_sum_tol;
    /* A perimeter below that of the circle of the same area, sqrt(4 pi A), by a
     * relative amount up to this tolerance, is taken as exactly that circle's (s = 1);
     * below that it is an error. Default 1e-9 (rounding in a printed table). */
    double circle_tol;
    /* Lognormal feeds: target relative error of the quadrature over (A, s). The
     * trapezoidal rule in the normal variates converges geometrically; the step is
     * chosen from the rule's analytic error bound for this target, which is
     * conservative: the measured error is about 100 times smaller (tools/bench_predict).
     * Default 1e-12. */
    double quad_eps;
    /* Feeds with more than this many types (quadrature nodes or particles) are also
     * compressed into per-bin Taylor moments so that omega_opt can be searched
     * without summing over every type at every step; 0 disables compression.
     * Default 256. */
    size_t compress_min;
    /* Compression: mantissa bits of the bins in c (relative bin width 2^-bits) and
     * Taylor order. Defaults 4 and 16 (relative truncation error below 3e-17 for
     * every bin that is used; see laplace.c and tools/bench_predict). */
    int compress_bits;
    int compress_order;
} fc_feed_options;

/* Fills *opt with the defaults above. */
void fc_feed_options_default(fc_feed_options *opt);

/* Identical particles of shape factor s >= 1 (s = P / sqrt(4 pi A), eq. 22).
 * Errors: FC_EINVAL if s is not finite or below 1. */
fc_status fc_feed_identical(double s, fc_feed **out, fc_error *err);

/* A mixture of n >= 1 types (eq. 10): number fractions k[i] >= 0 summing to 1
 * (within opt->k_sum_tol), areas area[i] > 0, perimeters perimeter[i] >= sqrt(4 pi area[i]).
 * opt may be NULL for the defaults. Errors: FC_EINVAL naming the first bad value
 * and its position (counted from 1). */
fc_status fc_feed_mixture(size_t n, const double *k, const double *area, const double *perimeter,
                          const fc_feed_options *opt, fc_feed **out, fc_error *err);

/* Independent lognormal area and shape factor (section 2.4): ln A ~ N(mu_a, sigma_a^2),
 * ln(s - 1) ~ N(mu_s, sigma_s^2); sigma >= 0 (0 gives a point mass). mu_a only sets the
 * size scale, which the coverage fractions do not depend on. opt may be NULL.
 * Errors: FC_EINVAL if a value is not finite, sigma < 0 or sigma > 8, or the
 * distribution's moments overflow. */
fc_status fc_feed_lognormal(double mu_a, double sigma_a, double mu_s, double sigma_s,
                            const fc_feed_options *opt, fc_feed **out, fc_error *err);

/* An empirical sample of n >= 1 particles, each its own type: area[i] > 0,
 * hull_perimeter[i] >= sqrt(4 pi area[i]), and optional weights weight[i] >= 0 (not all 0;
 * NULL for equal weights), e.g. Miles-Lantuejoul edge-correction weights. The number
 * fraction of particle i is weight[i] / sum(weight). opt may be NULL.
 * Errors: FC_EINVAL naming the first bad particle (counted from 1), FC_ENOMEM. */
fc_status fc_feed_empirical(size_t n, const double *area, const double *hull_perimeter,
                            const double *weight, const fc_feed_options *opt, fc_feed **out,
                            fc_error *err);

/* Releases a feed; NULL is harmless. */
void fc_feed_free(fc_feed *feed);

/* Facts about a feed (feed must not be NULL). */
fc_feed_kind fc_feed_get_kind(const fc_feed *feed);
/* Number of types: 1 (identical), n (mixture, empirical), or the number of
 * quadrature nodes of a lognormal feed. */
size_t fc_feed_ntypes(const fc_feed *feed);
/* Number-mean area, eq. 13 (in the feed's unit; 1 for an identical feed, whose size is
 * irrelevant; exp(mu_a + sigma_a^2 / 2) for a lognormal). */
double fc_feed_mean_area(const fc_feed *feed);
/* Number-mean perimeter, eq. 13 (in the feed's unit; for an identical feed that of
 * a particle of area 1). */
double fc_feed_mean_perimeter(const fc_feed *feed);
/* Area-weighted mean shape factor sum(k A s) / sum(k A) (the paper's s-bar, sect. 2.4). */
double fc_feed_mean_shape_factor(const fc_feed *feed);
/* Name of the kind: "identical", "mixture", "lognormal", "empirical". */
const char *fc_feed_kind_name(fc_feed_kind kind);

#ifdef __cplusplus
}
#endif

#endif

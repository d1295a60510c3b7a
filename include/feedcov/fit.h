/* feedcov: lognormal fits of a measured particle sample, their uncertainty and goodness
 * of fit, and the uncertainty of the coverage predicted from them.
 *
 * Copyright (C) 2026 the feedcov authors. GPL-3.0-or-later.
 *
 * The paper (section 2.4, Figs 5-6) fits lognormal distributions to the particle area A
 * and to s - 1, s = P / sqrt(4 pi A) the shape factor of the convex hull, and feeds them
 * to eqs. 21 and 28. This module fits them to a sample, says how far to trust the fit and
 * the prediction built on it, and compares three feeds: the empirical sample, the fitted
 * independent lognormals, and lognormals joined by the measured correlation of ln A and
 * ln(s - 1) (a bivariate normal in the logarithms, i.e. a Gaussian copula).
 *
 * Threads: the functions here keep no state between calls and change no global state
 * (random numbers come from generators they create from the seed they are given); any
 * number of threads may call them at once, on inputs shared read-only and outputs of
 * their own.
 *
 * Weights. Each particle may carry a weight 0 <= w_i <= 1e300 (e.g. a Miles-Lantuejoul edge
 * correction); every estimate is then the weighted one, and every interval that a
 * formula gives (t, chi-square, the correlation's t test) uses the effective sample
 * size n_eff = (sum w)^2 / sum w^2 (Kish) in place of n. With equal weights n_eff = n
 * and the intervals are exact for lognormal data.
 *
 * Randomness. The goodness-of-fit p-values and the bootstrap draw each resample from a
 * random stream of its own (xoshiro256**, seeded from fc_fit_options.seed, the task and
 * the resample's index), so the same seed and options give the same results on any number
 * of threads, except the run times in fc_fit_step.seconds.
 *
 * Threads. fc_fit_lognormal, fc_fit_sample and fc_fit_bootstrap_curves run their
 * resamples on fc_fit_options.threads threads of the call's own, started and joined
 * within the call; the thread count changes no result.
 *
 * None of these functions print, read files or keep state; results go to caller-owned
 * structs. Errors: FC_EINVAL with a message naming the first bad value (particles counted
 * from 1), FC_ENOMEM, FC_ENUMERIC.
 */
#ifndef FEEDCOV_FIT_H
#define FEEDCOV_FIT_H

#include <stddef.h>

#include "feedcov/feed.h"
#include "feedcov/predict.h"
#include "feedcov/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct fc_fit_options {
    /* sizeof(fc_fit_options) as the caller was compiled with, set by
     * fc_fit_options_default: options added to later versions go at the end, and a caller
     * built against an earlier header gets their defaults. Fill the struct with
     * fc_fit_options_default, then change what you need; a size this library does not
     * know is refused (FC_EINVAL). */
    size_t size;
    /* Confidence level of every interval, in (0, 1). Default 0.95. */
    double level;
    /* Most parametric-bootstrap resamples for the KS and AD p-values (0: no p-values,
     * reported as 1). Default 999. */
    size_t gof_resamples;
    /* Particle resamples for the prediction intervals (0: no bootstrap; the intervals are
     * then the point estimate). Default 200. */
    size_t bootstrap;
    /* Seed of the random streams. Default 1. */
    unsigned long seed;
    /* Stated precision: the relative half-width of the intervals of omega_opt,
     * rho_free_max and rho_stick_max that the sample should reach; a larger one sets
     * fc_fit_result.too_small and the particle count needed. Default 0.01. */
    double precision;
    /* Gauss-Hermite nodes per dimension of the correlated lognormal feed. Default 48. */
    size_t copula_nodes;
    fc_feed_options feed;
    fc_predict_options predict;
    /* Sequential p-values (Besag & Clifford 1991): a statistic's resampling stops at the
     * gof_stop-th resampled value >= the observed one (at resample l: p = gof_stop / l);
     * a statistic that never gets there takes all gof_resamples resamples, p = (1 + g) /
     * (1 + gof_resamples) with g exceedances, the p-value without stopping. 0: never stop.
     * Default 20. */
    size_t gof_stop;
    /* Threads for the resamples, 1 to 1024; no result depends on it. Default 1. */
    unsigned threads;
} fc_fit_options;

/* Fills *opt with the defaults above. */
void fc_fit_options_default(fc_fit_options *opt);

/* A lognormal fit ln x ~ N(mu, sigma^2) and its goodness of fit. */
typedef struct fc_lognormal_fit {
    double mu;          /* weighted maximum-likelihood mean of ln x */
    double sigma;       /* maximum-likelihood standard deviation (divisor sum w) */
    double mu_ci[2];    /* mu +- t_{n_eff-1} s / sqrt(n_eff), s^2 = sigma^2 n_eff / (n_eff-1) */
    double sigma_ci[2]; /* sqrt((n_eff-1) s^2 / chi2_{n_eff-1}(upper, lower quantile)) */
    double ks;          /* Kolmogorov-Smirnov distance sup |F_n - Phi((ln x - mu)/sigma)| */
    double ad;          /* Anderson-Darling A^2 = n_eff int (F_n - F)^2 / (F (1 - F)) dF */
    double ks_p, ad_p;  /* p-values for parameters estimated from the same data */
    size_t ks_resamples, ad_resamples; /* resamples each p-value took (sequential stopping) */
} fc_lognormal_fit;

/* Fits a lognormal to n >= 3 values x[i] > 0 with optional weights w[i] in [0, 1e300] (NULL for
 * equal weights; n_eff must be >= 3). The p-values come from at most opt->gof_resamples
 * parametric-bootstrap samples of n values drawn from the fitted lognormal, with the same
 * weights, each refitted: p = (1 + #{T_b >= T}) / (1 + B), or h / l when the resampling of
 * a statistic stopped at its h = opt->gof_stop-th exceedance, at resample l (Besag &
 * Clifford 1991; both are valid p-values). (The weighted mean and deviation are
 * location-scale equivariant, so for given weights the statistics with estimated
 * parameters do not depend on the true mu and sigma: these p-values are exact up to the
 * Monte Carlo error, the weights taken as fixed.) stream selects the random streams (any
 * integer; the same stream and seed give the same p-values). opt may be NULL. Errors:
 * FC_EINVAL (bad value or option, too few values, no spread), FC_ENOMEM. */
fc_status fc_fit_lognormal(size_t n, const double *x, const double *w, const fc_fit_options *opt,
                           unsigned long stream, fc_lognormal_fit *out, fc_error *err);

/* The three outputs of a prediction. */
typedef struct fc_fit_prediction {
    double omega_opt, rho_free_max, rho_stick_max;
} fc_fit_prediction;

/* One row of the bootstrap's convergence record: the intervals from the first resamples
 * resamples, and the run time spent on them (CPU seconds of the threads that drew them,
 * summed). */
typedef struct fc_fit_step {
    size_t resamples;
    double seconds;
    double omega_opt_ci[2], rho_free_max_ci[2], rho_stick_max_ci[2];
} fc_fit_step;

#define FC_FIT_MAX_STEPS 40

typedef struct fc_fit_result {
    size_t n;               /* particles */
    double n_eff;           /* (sum w)^2 / sum w^2 */
    int weighted;           /* weights were given */
    double level;           /* confidence level used */
    fc_lognormal_fit area;  /* fit of A */
    fc_lognormal_fit shape; /* fit of s - 1 */
    /* Correlation of ln A and ln(s - 1): weighted Pearson r (the maximum-likelihood
     * correlation of the bivariate normal), p from t = r sqrt((n_eff-2)/(1-r^2)) with
     * n_eff - 2 degrees of freedom; Spearman's rank correlation (unweighted, mid-ranks
     * for ties), p from the same t approximation with n - 2. */
    double pearson, pearson_p, spearman, spearman_p;
    int correlated;                         /* pearson_p or spearman_p below 1 - level */
    fc_fit_prediction empirical;            /* fc_feed_empirical of the sample (with its weights) */
    fc_fit_prediction lognormal;            /* fc_feed_lognormal of the two fits (independent) */
    fc_fit_prediction correlated_lognormal; /* fc_fit_feed_correlated with r = pearson */
    /* Bootstrap percentile intervals of the empirical prediction (particles resampled
     * with replacement, weights carried along, fc_feed_empirical + fc_predict; a resample
     * is the feed of the particles drawn, each weighted by the times it was drawn). */
    size_t resamples;
    double omega_opt_ci[2], rho_free_max_ci[2], rho_stick_max_ci[2];
    size_t nsteps; /* rows of steps: resamples 25, 50, 100, ... and the last */
    fc_fit_step steps[FC_FIT_MAX_STEPS];
    /* Sample size: the largest relative half-width of the three intervals, and the
     * particle count that would bring it to opt->precision (half-widths fall as
     * 1/sqrt(n)): n_needed = ceil(n (half_width / precision)^2). too_small = n_needed > n.
     * 0 without bootstrap. */
    double rel_half_width;
    size_t n_needed;
    int too_small;
} fc_fit_result;

/* Fits a measured sample of n >= 3 particles: area[i] > 0, hull_perimeter[i] >= the
 * perimeter of the circle of that area (within opt->feed.circle_tol) and > it for s - 1
 * to have a logarithm, optional weight[i] >= 0 (NULL for equal weights). Fills *out
 * (see fc_fit_result); the area fit uses stream 1, the shape fit stream 2, the
 * bootstrap stream 3. opt may be NULL. Errors: FC_EINVAL naming the first bad particle,
 * a sample without spread (all areas or all shape factors equal), a shape factor of
 * exactly 1, too few particles; FC_ENOMEM; FC_ENUMERIC from the predictor. */
fc_status fc_fit_sample(size_t n, const double *area, const double *hull_perimeter,
                        const double *weight, const fc_fit_options *opt, fc_fit_result *out,
                        fc_error *err);

/* Pointwise bootstrap band of the empirical curves rho_free(omega), rho_stick(omega)
 * (eqs. 21, 28) at m deposition ratios omega[j] >= 0: the percentile interval at
 * opt->level over resamples >= 2 particle resamples, the same resamples (stream 3) as the
 * first ones of fc_fit_sample with the same seed. The four output arrays of m elements are
 * owned by the caller. Memory: 16 resamples m bytes. Errors: FC_EINVAL (as
 * fc_feed_empirical, or resamples < 2), FC_ELIMIT (resamples x m > 5e7), FC_ENOMEM. */
fc_status fc_fit_bootstrap_curves(size_t n, const double *area, const double *hull_perimeter,
                                  const double *weight, const fc_fit_options *opt, size_t resamples,
                                  size_t m, const double *omega, double *free_lo, double *free_hi,
                                  double *stick_lo, double *stick_hi, fc_error *err);

/* The figures of a sample's empirical feed (fc_feed_empirical with opt->feed, fc_predict
 * with opt->predict) that get bootstrap intervals: the optimum (eqs. 21-30 at omega_opt),
 * the point at a given omega, and the mean particle area (for rates per particle). */
enum {
    FC_FIG_OMEGA_OPT,  /* omega_opt */
    FC_FIG_FREE_MAX,   /* rho_free_max = rho_free(omega_opt) */
    FC_FIG_STICK_MAX,  /* rho_stick_max */
    FC_FIG_STICK_OPT,  /* rho_stick(omega_opt) */
    FC_FIG_NFREE_OPT,  /* n_free(omega_opt) */
    FC_FIG_NSTICK_OPT, /* n_stick(omega_opt) */
    FC_FIG_FREE_W,     /* rho_free(omega) */
    FC_FIG_STICK_W,    /* rho_stick(omega) */
    FC_FIG_NFREE_W,    /* n_free(omega) */
    FC_FIG_NSTICK_W,   /* n_stick(omega) */
    FC_FIG_MEAN_AREA,  /* weighted mean area */
    FC_FIG_COUNT
};

/* fig[0..FC_FIG_COUNT) of the empirical feed of the n >= 1 particles (weight may be NULL),
 * the point ones at omega >= 0. opt may be NULL. Errors: as fc_feed_empirical and
 * fc_predict_at. */
fc_status fc_fit_figures(size_t n, const double *area, const double *hull_perimeter,
                         const double *weight, const fc_fit_options *opt, double omega,
                         double fig[FC_FIG_COUNT], fc_error *err);

/* The figures of fc_fit_figures for each of `resamples` >= 1 particle resamples:
 * figs[b * FC_FIG_COUNT + k] (caller-owned, resamples x FC_FIG_COUNT doubles). The
 * resamples are those of fc_fit_sample's bootstrap with the same seed (stream 3; a
 * resample is the feed of the particles drawn, each weighted by the times it was drawn,
 * times its weight), run on opt->threads threads; the thread count changes no result.
 * Errors: as fc_fit_figures, FC_EINVAL (NULL argument, resamples < 1), FC_ELIMIT (n >=
 * 2^32), FC_ENOMEM, FC_ENUMERIC (resamples of weight 0 only). */
fc_status fc_fit_bootstrap_figures(size_t n, const double *area, const double *hull_perimeter,
                                   const double *weight, const fc_fit_options *opt,
                                   size_t resamples, double omega, double *figs, fc_error *err);

/* A lognormal feed with correlated logarithms: (ln A, ln(s - 1)) bivariate normal with
 * means mu_a, mu_s, deviations sigma_a, sigma_s >= 0 and correlation r in [-1, 1], as an
 * fc_feed_empirical over the nodes x nodes tensor Gauss-Hermite rule in the two standard
 * normal variates (z1, r z1 + sqrt(1 - r^2) z2), weights the products of the rule's
 * weights. With r = 0 it is the feed of fc_feed_lognormal up to the rule's error. nodes in
 * [2, 200]; opt may be NULL. The caller frees *out with fc_feed_free(). Errors: FC_EINVAL,
 * FC_ENOMEM. */
fc_status fc_fit_feed_correlated(double mu_a, double sigma_a, double mu_s, double sigma_s, double r,
                                 size_t nodes, const fc_feed_options *opt, fc_feed **out,
                                 fc_error *err);

#ifdef __cplusplus
}
#endif

#endif

/* feedcov command line: plots of a fit (PLplot, PNG through cairo and SVG). No numerics
 * beyond binning a histogram and evaluating the fitted density. GPL-3.0-or-later. */
#ifndef FEEDCOV_PLOT_H
#define FEEDCOV_PLOT_H

#include <stddef.h>

/* A histogram of x[i] (weights w[i], NULL for equal) as a density, with the density of
 * shift + LN(mu, sigma) over it (the paper's Figs 5 and 6). */
typedef struct fc_plot_hist {
    const double *x, *w;
    size_t n;
    double shift, mu, sigma;
    const char *xlabel, *title, *fit_label;
} fc_plot_hist;

/* One feed's curves rho_free(omega), rho_stick(omega) at n points, with an optional
 * pointwise band (lo, hi arrays of n points; NULL for none). */
typedef struct fc_plot_curve {
    const double *omega, *rho_free, *rho_stick;
    size_t n;
    const char *label;
    const double *free_lo, *free_hi, *stick_lo, *stick_hi;
} fc_plot_curve;

/* The optimum of the first curve and its bootstrap intervals. */
typedef struct fc_plot_optimum {
    double omega_opt, omega_ci[2];
    double free_max, free_ci[2];
    double stick_max, stick_ci[2];
} fc_plot_optimum;

/* 1 if this build can plot (PLplot with the pngcairo and svg devices). */
int fc_plot_available(void);

/* Write base.png and base.svg, each whole or not at all. Return 1 on success; on failure
 * 0 and a message in msg. */
int fc_plot_histogram(const char *base, const fc_plot_hist *h, char *msg, size_t msg_len);
int fc_plot_coverage(const char *base, const fc_plot_curve *c, size_t nc,
                     const fc_plot_optimum *opt, const char *title, char *msg, size_t msg_len);

/* Several samples' histograms (as densities, on common bins) overlaid as step outlines,
 * labelled by each h[i].fit_label; the fit fields are not used. */
int fc_plot_histograms(const char *base, const fc_plot_hist *h, size_t nh, const char *xlabel,
                       const char *title, char *msg, size_t msg_len);

#endif

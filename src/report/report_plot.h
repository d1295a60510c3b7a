/* feedcov report: plots of fits and coverage curves with PLplot (PNG through its cairo
 * driver, and SVG), one picture in one format into one file. No numerics beyond binning a
 * histogram and evaluating the fitted density. GPL-3.0-or-later.
 *
 * Part of the report module (src/report, the static library feedcov_report linked into
 * the program; not exported by libfeedcov). The caller owns every array and string it
 * passes; nothing is kept after a call returns. Threads: PLplot keeps one process-wide
 * current stream, so at most one plot may be drawn at a time in a process; these functions
 * are not thread-safe. They never print and never end the process: PLplot ends the
 * program when it cannot open its output, so the file is opened first and a failure
 * reported as FC_EIO. */
#ifndef FEEDCOV_REPORT_PLOT_H
#define FEEDCOV_REPORT_PLOT_H

#include <stddef.h>

#include "feedcov/status.h"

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

/* The file formats of a plot. */
typedef enum fc_plot_format { FC_PLOT_PNG, FC_PLOT_SVG, FC_PLOT_NFORMATS } fc_plot_format;

/* 1 if this build can plot (PLplot with the pngcairo and svgcairo devices), else 0. */
int fc_report_plot_available(void);

/* Draws the picture in format fmt into the file path (created or truncated; the caller
 * makes it whole or removes it). FC_EIO when path cannot be written, FC_EINVAL for no
 * histogram (nh == 0), FC_EUNSUPPORTED in a build without PLplot; a message in err. */
fc_status fc_report_plot_histogram(fc_plot_format fmt, const char *path, const fc_plot_hist *h,
                                   fc_error *err);
fc_status fc_report_plot_coverage(fc_plot_format fmt, const char *path, const fc_plot_curve *c,
                                  size_t nc, const fc_plot_optimum *opt, const char *title,
                                  fc_error *err);
/* Several samples' histograms (as densities, on common bins) overlaid as step outlines,
 * labelled by each h[i].fit_label; the fit fields are not used. */
fc_status fc_report_plot_histograms(fc_plot_format fmt, const char *path, const fc_plot_hist *h,
                                    size_t nh, const char *xlabel, const char *title,
                                    fc_error *err);

#endif

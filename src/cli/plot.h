/* feedcov command line: the plots of fit, analyze and compare as base.png and base.svg,
 * both whole or neither (temporary files renamed into place, removed on a signal). The
 * drawing is the report module's (src/report/report_plot.h). GPL-3.0-or-later. */
#ifndef FEEDCOV_CLI_PLOT_H
#define FEEDCOV_CLI_PLOT_H

#include <stddef.h>

#include "report_plot.h"

/* 1 if this build can plot. */
int fc_plot_available(void);

/* Write base.png and base.svg, each whole or not at all. Return 1 on success; on failure
 * 0 and a message in msg. */
int fc_plot_histogram(const char *base, const fc_plot_hist *h, char *msg, size_t msg_len);
int fc_plot_coverage(const char *base, const fc_plot_curve *c, size_t nc,
                     const fc_plot_optimum *opt, const char *title, char *msg, size_t msg_len);
int fc_plot_histograms(const char *base, const fc_plot_hist *h, size_t nh, const char *xlabel,
                       const char *title, char *msg, size_t msg_len);

#endif

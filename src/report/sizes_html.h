/* feedcov report: the size distributions of analyze's page (summary.json's
 * size_distribution: D10/D50/D90 of Q0, Q2, Q3, the sieves, the cumulative curves as an
 * inline SVG). No numerics, no process state; the caller owns the tree. Thread-safe.
 * GPL-3.0-or-later. */
#ifndef FEEDCOV_SIZES_HTML_H
#define FEEDCOV_SIZES_HTML_H

#include <stdio.h>

#include <cjson/cJSON.h>

/* Writes the page's "Size distribution" section from the summary (nothing if it has no
 * size_distribution). */
void fc_report_put_sizes(FILE *fp, const cJSON *summary);

/* One cumulative curve of a size plot: its sizes at 0, 1/(n-1), ..., 100 % (a JSON array
 * of numbers, the percentiles of summary.json), its colour, solid or dashed, and its
 * legend text (escaped here). */
typedef struct fc_report_size_line {
    const cJSON *percentiles;
    const char *colour;
    int dashed;
    const char *label;
} fc_report_size_line;

/* The nc curves on one log size axis (mm) as an inline SVG figure with a legend, the
 * caption (HTML, written as given) below it; nothing if no curve has a size > 0. */
void fc_report_put_size_curves(FILE *fp, const fc_report_size_line *c, int nc, const char *caption);

#endif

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

#endif

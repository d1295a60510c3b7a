/* feedcov report: the HTML pages of feedcov analyze and compare (used by the command-line
 * program; no numerics, no process state). GPL-3.0-or-later.
 *
 * Part of the report module (src/report, the static library feedcov_report). The caller
 * owns the cJSON trees and the message buffers; nothing is allocated that outlives a call.
 * Any number of pages may be written at once from different threads (no shared state);
 * nothing is printed and the process is never ended. */
#ifndef FEEDCOV_REPORT_HTML_H
#define FEEDCOV_REPORT_HTML_H

#include <stddef.h>
#include <stdio.h>

#include <cjson/cJSON.h>

/* Writes dir/report.html from the summary (the tree written as summary.json), embedding
 * dir/plots/{area,shape,coverage}.png when have_plots and each image's overlay PNG.
 * Returns 1, or 0 with a message. */
int fc_report_html(const char *dir, const cJSON *summary, int have_plots, char *msg,
                   size_t msg_len);

/* The same with the review of the segmentation (review_html.c): review is the page's data
 * (the CLI's fc_review_page_data; NULL: no review); the overlays become interactive and the
 * figures are computed again in the page by the embedded WebAssembly predictor. */
int fc_report_html_review(const char *dir, const cJSON *summary, const cJSON *review,
                          int have_plots, char *msg, size_t msg_len);

/* Writes the review (the panel, the data, the predictor and the script) to fp; nothing
 * when review is NULL, a note when the build has no predictor. Returns 1, or 0 when out of
 * memory. */
int fc_report_put_review(FILE *fp, const cJSON *summary, const cJSON *review);

/* Writes the n bytes b in base64 to fp. */
void fc_report_put_base64(FILE *fp, const unsigned char *b, size_t n);

/* Writes dir/compare.html from the comparison (the tree written as compare.json), embedding
 * dir/plots/coverage.png, area.png and shape.png for the bits 1, 2 and 4 of have_plots.
 * Returns 1, or 0 with a message (a file that cannot be read leaves the page incomplete;
 * the caller discards the folder). */
int fc_report_compare_html(const char *dir, const cJSON *cmp, int have_plots, char *msg,
                           size_t msg_len);

/* Writes "data:image/png;base64,..." of the PNG file at path to fp. Returns 1, or 0 if the
 * file cannot be read (nothing written then). */
int fc_report_put_png(FILE *fp, const char *path);

/* Writes s (NULL: nothing) to fp with <, >, & and " escaped as HTML entities, for text and
 * attribute values alike. The one HTML escaper of the program. */
void fc_report_put_escaped(FILE *fp, const char *s);

#endif

/* feedcov report: the HTML pages of feedcov analyze and compare (used by the command-line
 * program; no numerics, no process state). GPL-3.0-or-later. */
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

/* Writes "data:image/png;base64,..." of the PNG file at path to fp. Returns 1, or 0 if the
 * file cannot be read (nothing written then). */
int fc_report_put_png(FILE *fp, const char *path);

/* Writes s (NULL: nothing) to fp with <, >, & and " escaped as HTML entities, for text and
 * attribute values alike. The one HTML escaper of the program. */
void fc_report_put_escaped(FILE *fp, const char *s);

#endif

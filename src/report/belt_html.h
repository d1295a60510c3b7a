/* feedcov belt: the self-contained HTML page (src/report/belt_html.c). No numerics, no
 * process state. GPL-3.0-or-later. */
#ifndef FEEDCOV_BELT_HTML_H
#define FEEDCOV_BELT_HTML_H

#include <stdio.h>

#include "feedcov/belt.h"

/* One measured frame as the command lists it. */
typedef struct belt_frame_row {
    char name[320];
    unsigned long index; /* the image's place on the command line, or the video frame */
    int width, height;
    double seconds;
    fc_belt_frame fig;
} belt_frame_row;

typedef struct belt_html_input {
    const belt_frame_row *rows;
    size_t n;
    const fc_belt_frame *pool;
    const fc_belt_advice *advice; /* NULL: no feed */
    const char *advice_text;      /* NULL: no feed */
    const char *feed_name;
    const char *area_unit; /* "mm^2" or "px^2" */
    double level;
} belt_html_input;

/* Writes the page to fp: the advice, the time series of omega (with its interval and
 * omega_opt) and of rho_free (with the prediction at each frame's omega is not drawn: the
 * pooled prediction and rho_free_max as lines), drawn as inline SVG, and the frames' table.
 * Write errors show in ferror(fp). */
void belt_html_write(FILE *fp, const belt_html_input *in);

#endif

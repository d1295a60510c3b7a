/* feedcov report: the picture of a deposited patch (like Fig. 3 of the paper) and its PNG
 * encoding. Drawing only; no numerics. GPL-3.0-or-later.
 *
 * Part of the report module (src/report, the static library feedcov_report linked into
 * the program; not exported by libfeedcov). fc_report_patch_draw allocates the picture's
 * pixels, which the caller frees with fc_report_picture_free; the shapes and particles
 * stay the caller's. Every function may run in several threads at once on different
 * pictures; none prints, keeps state or ends the process. */
#ifndef FEEDCOV_REPORT_PATCH_H
#define FEEDCOV_REPORT_PATCH_H

#include <stddef.h>
#include <stdio.h>

#include "feedcov/simulate.h"
#include "feedcov/status.h"

/* An RGB picture, 3 bytes per pixel, rows top to bottom without padding. */
typedef struct fc_report_picture {
    unsigned width, height;
    unsigned char *rgb;
} fc_report_picture;

/* Draws the n particles p (drop order, later on top) of a width x height torus into a
 * picture px pixels across (its height in proportion): free particles (or, if
 * highlight_sticking, all sticking ones) in red, the rest in blue, as in Fig. 3.
 * FC_ENOMEM when the picture cannot be allocated (*pic is then empty); message in err. */
fc_status fc_report_patch_draw(size_t ntypes, const fc_shape *const *shapes,
                               const fc_sim_particle *p, size_t n, double width, double height,
                               int highlight_sticking, unsigned px, fc_report_picture *pic,
                               fc_error *err);

/* Frees the pixels of pic (NULL or empty: nothing) and empties it. */
void fc_report_picture_free(fc_report_picture *pic);

/* 1 if this build can write PNG (libpng), else 0. */
int fc_report_png_available(void);

/* Writes pic as an 8-bit RGB PNG to fp (open for writing; the caller closes it and makes
 * the file whole or removes it). FC_ENOMEM, FC_EIO when encoding or writing fails,
 * FC_EUNSUPPORTED in a build without libpng; message in err. */
fc_status fc_report_png_write(FILE *fp, const fc_report_picture *pic, fc_error *err);

#endif

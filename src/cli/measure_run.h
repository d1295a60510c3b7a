/* feedcov command line: measuring many images, shared by `measure` and `analyze`.
 * GPL-3.0-or-later. */
#ifndef FEEDCOV_MEASURE_RUN_H
#define FEEDCOV_MEASURE_RUN_H

#include <stdio.h>

#include "feedcov/image.h"
#include "image_opts.h" /* the options parsed for measuring */
#include "review.h"

/* What happened to one image. */
typedef struct fc_run_image {
    const char *path;
    int code;               /* 0, or the exit code of its first failure (cli.h) */
    char message[400];      /* the one-line message of that failure when code != 0 */
    fc_image_report report; /* valid when the image was decoded */
    int decoded;
    int measured; /* its rows are in the table (its overlay may still have failed) */
    size_t particles;
    char *overlay;        /* path of its overlay PNG (malloc'd), or NULL */
    fc_run_review review; /* with a review (fc_run_spec.edits): its particles, edits */
    int review_failed;    /* the review refused it (code: FC_EXIT_EDITS) or failed */
} fc_run_image;

/* How the overlays of fc_run_spec.overlay are named. */
typedef enum fc_run_overlay_names {
    FC_RUN_OVERLAY_FILE,     /* one image: overlay is the file (or "-", standard output) */
    FC_RUN_OVERLAY_BASENAME, /* overlay is a folder: DIR/BASENAME.overlay.png (measure) */
    FC_RUN_OVERLAY_NUMBERED  /* DIR/NNN-BASENAME.png, NNN the image's position, so that
                              * equal base names do not collide (analyze) */
} fc_run_overlay_names;

/* What to measure with, and where the results go. */
typedef struct fc_run_spec {
    const char *cmd;             /* the command, in messages */
    const fc_image_options *opt; /* its threads member is replaced by threads */
    double mm_per_px;            /* <= 0: no scale */
    int threads;                 /* cores per image (0: all) */
    FILE *csv;                   /* the particle table (the header written by the caller) */
    FILE *outlines;              /* or NULL: the measured particles' outlines (outline.h;
                                  * the header written by the caller) */
    const char *overlay;         /* or NULL: where the overlay PNGs go (overlay_names) */
    fc_run_overlay_names overlay_names;
    int progress; /* a progress line on stderr */
    int verbose;  /* a line on stderr per image measured (and its calibration's) */
    int quiet;    /* no messages about failed images nor warnings (a file that cannot be
                   * written is told whatever quiet says) */
    const fc_run_edits *edits; /* NULL: no review; else each image's review (info's review),
                                * the edits (NULL: none) applied: the rejected particles'
                                * rows and outlines left out, their ids in a comment line */
    int stop_at_refusal;       /* 1: no image measured after one whose review failed */
} fc_run_spec;

/* Measures n images one after the other, in their order, each on spec->threads cores.
 * For each image: its comment lines in spec->csv (what the pipeline found, the
 * calibration); unless its verdict or its review refused it, its rows there and its outlines in
 * spec->outlines; its overlay, if asked for, even when refused (it shows why). Messages
 * for a failed image appear on stderr as it is found (unless quiet). Write errors of csv
 * and outlines are the caller's to see (ferror, fclose). Fills info[0..n-1]; returns the
 * number of images whose rows are in the table. Not thread-safe (one call at a time: the
 * progress line). */
int fc_run_measure(const fc_run_spec *spec, char *const *images, int n, fc_run_image *info);

/* Frees what fc_run_measure allocated in info. */
void fc_run_images_free(fc_run_image *info, int n);

/* Writes the CSV header of the particle table (scale, or the calibration target if
 * target is not NULL and not FC_IMAGE_TARGET_NONE, in the comment line). subpixel: 1
 * sub-pixel measurement, 0 pixel counts (--pixel), 2 pixel counts of pile mode. */
void fc_run_csv_header(FILE *csv, double mm_per_px, const fc_image_target *target, int subpixel);

/* The comment line that says what the calibration target gave in one image (nothing
 * without a target). */
void fc_run_csv_calibration(FILE *csv, const char *path, const fc_image_report *r);

/* The comment line that says what the pipeline found and did in one image. */
void fc_run_csv_report(FILE *csv, const char *path, const fc_image_report *r);

/* The calibration target's figures of one image as a JSON object (summary.json; keys in
 * docs/cli.md); the caller owns it. */
struct cJSON;
struct cJSON *fc_run_json_calibration(const fc_image_report *r);

/* One row per particle of one image (mm_per_px <= 0: no scale; with a calibration
 * target, the tray plane's values in mm). */
void fc_run_csv_rows(FILE *csv, const char *path, const fc_image_result *res, double mm_per_px);

/* The same, leaving out the particles i with keep[i] == 0 (keep NULL: none); the kept
 * rows keep their ids. */
void fc_run_csv_rows_kept(FILE *csv, const char *path, const fc_image_result *res, double mm_per_px,
                          const unsigned char *keep);

/* "chessboard(s)" or "ArUco marker(s)", for messages. */
const char *fc_run_target_noun(fc_image_target_kind kind);

/* The CSV comment line of the camera file used (--camera): its path and values. */
void fc_run_csv_camera(FILE *csv, const char *path, const fc_image_camera *cam);

#endif

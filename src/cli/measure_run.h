/* feedcov command line: measuring many images, shared by `measure` and `analyze`.
 * GPL-3.0-or-later. */
#ifndef FEEDCOV_MEASURE_RUN_H
#define FEEDCOV_MEASURE_RUN_H

#include <stdio.h>

#include "feedcov/image.h"
#include "image_opts.h" /* the options parsed for measuring */

/* What happened to one image. */
typedef struct fc_run_image {
    const char *path;
    int code;               /* 0, or the exit code of its failure (cli.h) */
    char message[400];      /* the one-line message when code != 0 */
    fc_image_report report; /* valid when the image was decoded */
    int decoded;
    size_t particles;
    char *overlay; /* path of its overlay PNG (malloc'd), or NULL */
} fc_run_image;

/* Measures n images one after the other, each on `threads` cores (0: all), writes the
 * particle table (header, a comment line per image, one row per particle, in image
 * order whatever the thread count) to csv, and, if overlay_dir is non-NULL, one overlay
 * PNG per image into it as NNN-BASENAME.png (NNN the image's position, so that equal base
 * names do not collide). mm_per_px <= 0: no scale. progress: a progress line on stderr.
 * Fills info[0..n-1]; returns the number of images that gave particles. Messages for
 * failed images are printed on stderr as they are found, unless quiet. */
int fc_run_measure(const char *cmd, char *const *images, int n, const fc_image_options *opt,
                   double mm_per_px, FILE *csv, const char *overlay_dir, int threads, int progress,
                   int quiet, fc_run_image *info);

/* Frees what fc_run_measure allocated in info. */
void fc_run_images_free(fc_run_image *info, int n);

/* Writes the CSV header of the particle table (scale, or the calibration target if
 * target is not NULL and not FC_IMAGE_TARGET_NONE, in the comment line). */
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

/* The CSV comment line of the camera file used (--camera): its path and values. */
void fc_run_csv_camera(FILE *csv, const char *path, const fc_image_camera *cam);

#endif

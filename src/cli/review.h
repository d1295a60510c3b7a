/* feedcov command line: the review of the segmentation, for analyze's report page and for
 * --edits (measure and analyze): what each image's particles were, which the edits reject,
 * and the page's data. The edits themselves are read, matched and applied by the library
 * (feedcov/edits.h). GPL-3.0-or-later. */
#ifndef FEEDCOV_REVIEW_H
#define FEEDCOV_REVIEW_H

#include <stddef.h>
#include <stdio.h>

#include <cjson/cJSON.h>

#include "feedcov/edits.h"
#include "feedcov/image.h"

/* One image's particles as measured (before the edits) and the edits' verdict. */
typedef struct fc_run_review {
    int have;             /* 1: filled by fc_review_image */
    fc_edits_identity id; /* the file and its segmentation */
    int width, height;    /* the image, px */
    double *v;            /* id.particles x 3: area, hull_perimeter, weight as in the table */
    int *bbox;            /* id.particles x 4: x, y, w, h of the thresholded pixels, px */
    unsigned char *keep;  /* id.particles: 0 for a particle the edits reject */
    size_t rejected;      /* how many */
} fc_run_review;

/* What fc_run_measure does for the review: nothing (NULL), or each image's fc_run_review,
 * with the edits (NULL: none) of the file at path applied. */
typedef struct fc_run_edits {
    const fc_edits *edits;
    const char *path;
} fc_run_edits;

/* Fills rv for the image at path measured as res (scale mm_per_px, <= 0: none): the file's
 * identity, the particles' table values and the edits' keep flags. Returns 0, or an exit
 * code with a one-line message in msg (the file cannot be read again: FC_EXIT_READ; the
 * edits do not match it: FC_EXIT_EDITS; out of memory: FC_EXIT_INTERNAL). */
int fc_review_image(const char *path, const fc_image_result *res, double mm_per_px,
                    const fc_edits *edits, fc_run_review *rv, char *msg, size_t msg_len);

/* Frees what fc_review_image allocated in rv (and zeroes it). */
void fc_review_free(fc_run_review *rv);

/* The comment line of particles.csv that records an image's edits ("# PATH: edits: N
 * particles rejected (ids ...) by EDITS"); nothing without edits for it. */
void fc_review_csv_comment(FILE *csv, const char *path, const fc_run_review *rv,
                           const char *edits_path);

/* Reads edits.json at path (the library's parser); NULL path: *out = NULL. Returns -1, or
 * after a message the exit code (unreadable 4, malformed 5, too large 8). */
int fc_review_read_edits(const char *cmd, const char *path, fc_edits **out);

/* Checks that every entry of the edits is for one of the n images ids. Returns 0, or
 * FC_EXIT_EDITS after a message. */
int fc_review_check_edits_ids(const char *cmd, const fc_edits *e, const fc_edits_identity *ids,
                              size_t n);

struct fc_run_image; /* measure_run.h */

/* Checks that every entry of the edits is for one of the n images (those without a review
 * are skipped). Returns 0, or FC_EXIT_EDITS after a message. */
int fc_review_check_edits(const char *cmd, const fc_edits *e, const struct fc_run_image *info,
                          int n);

/* summary.json's record of an image's edits (images[].edits), or NULL without any. */
cJSON *fc_review_json_edits(const fc_run_review *rv);

/* The page's review data (src/report/review.js): the n images that have a review and an
 * overlay (the page's k-th overlay for the k-th image with one), the omega of the point
 * figures and the feeder (plane_rate <= 0: none; density > 0, or mass > 0, else no mass
 * figures; sorter 0: none). NULL when no image has both, when an image with a review has
 * no overlay (the page could not compute the report's figures), or out of memory. */
cJSON *fc_review_page_data(const struct fc_run_image *info, int n, double omega, double plane_rate,
                           double density, double mass, double sorter);

#endif

/* feedcov compare: the batches' size distributions (include/feedcov/sizes.h): D10, D50,
 * D90 of Q0, Q2, Q3 of the equivalent and the minimum Feret diameter with bootstrap
 * intervals, their curves, and each batch's differences from the first with paired
 * percentile intervals. GPL-3.0-or-later. */
#ifndef FEEDCOV_COMPARE_SIZES_H
#define FEEDCOV_COMPARE_SIZES_H

#include <stddef.h>

#include <cjson/cJSON.h>

#include "feedcov/status.h"

/* One batch's sizes and their bootstrap. */
typedef struct fc_cmp_sizes {
    size_t n;
    double *x[2];       /* eq_diameter (from area where the table has none), feret_min (NULL if
                         * the table has none) */
    double *w;          /* border-correction weights (1 where the table has none) */
    const char *unit;   /* "mm", or "px" for a table measured without a scale */
    double d[2][3][3];  /* measure, Q0/Q2/Q3, D10/D50/D90 */
    double *boot[2][3]; /* their B bootstrap values each, [j * B + b] (NULL: none) */
} fc_cmp_sizes;

/* Reads the sizes of the particle table at path into *s. Errors: those of fc_csv_read. */
fc_status fc_cmp_sizes_read(const char *path, fc_cmp_sizes *s, fc_error *err);

/* The D-values of *s and their B bootstrap values, resample b of the library's
 * bootstrap under seed. Errors: those of fc_size_quantiles_boot. */
fc_status fc_cmp_sizes_compute(fc_cmp_sizes *s, size_t B, unsigned long seed, fc_error *err);

void fc_cmp_sizes_free(fc_cmp_sizes *s);

/* A batch's "size_distribution" object (docs/cli.md), intervals at level. */
cJSON *fc_cmp_sizes_json(const fc_cmp_sizes *s, size_t B, double level);

/* Batch s's "size_difference" from the first batch s0: its D-values minus s0's with the
 * percentile intervals of the B paired resample differences; NULL, with the reason in
 * note, when the two are in different units. */
cJSON *fc_cmp_sizes_difference(const fc_cmp_sizes *s, const fc_cmp_sizes *s0, size_t B,
                               double level, char *note, size_t len);

#endif

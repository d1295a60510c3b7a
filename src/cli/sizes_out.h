/* feedcov command line: the size distributions of analyze's sample in summary.json
 * (include/feedcov/sizes.h: D10/D50/D90 of Q0, Q2, Q3 with intervals, the sieves'
 * passing shares). GPL-3.0-or-later. */
#ifndef FEEDCOV_SIZES_OUT_H
#define FEEDCOV_SIZES_OUT_H

#include <stddef.h>

#include <cjson/cJSON.h>

#include "feedcov/sizes.h"

/* Parses --sieves LIST into a[0..*n-1] (a holds FC_SIEVES_MAX). Returns -1, or after a
 * message the exit code. */
int fc_sizes_parse_option(const char *cmd, const char *text, double *a, size_t *n);

/* What the size distributions are computed with. */
typedef struct fc_sizes_request {
    const char *const *tables; /* particle tables: columns area (mm^2; required),
                                * eq_diameter, feret_min (mm) and weight (optional) */
    int ntables;
    const double *sieves; /* apertures, mm; NULL or nsieves 0: none */
    size_t nsieves;
    size_t bootstrap; /* resamples for the intervals */
    unsigned long seed;
    double level;
} fc_sizes_request;

/* summary.json's "size_distribution" (docs/cli.md) into *out (a new tree, the caller's
 * to free). Errors: those of reading a table and of sizes.h (*out NULL then). */
fc_status fc_sizes_json(const fc_sizes_request *rq, cJSON **out, fc_error *err);

#endif

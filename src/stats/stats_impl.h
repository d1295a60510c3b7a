/* feedcov: what the statistics module's files share (not installed). GPL-3.0-or-later. */
#ifndef FEEDCOV_STATS_IMPL_H
#define FEEDCOV_STATS_IMPL_H

#include <stddef.h>

#include <gsl/gsl_rng.h>

#include "feedcov/resample.h"

struct fc_stream {
    gsl_rng rng;
};

/* The most items a draw from an MT19937 stream can index: gsl_rng_uniform_int (and
 * gsl_ran_shuffle through it) calls the GSL error handler for more. */
#define FC_STREAM_MAX_N 4294967296.0

/* fc_resample on a GSL generator (fc_fit_sample's streams). */
fc_status fc_resample_rng(gsl_rng *rng, size_t n, const double *area, const double *perim,
                          const double *weight, double *ra, double *rp, double *rw, fc_error *err);

#endif

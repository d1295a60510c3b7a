/* feedcov: random streams and the particle resampler of the bootstrap (part of the
 * statistics module, with fit.h and ksample.h).
 *
 * Copyright (C) 2026 the feedcov authors. GPL-3.0-or-later.
 *
 * A caller's own bootstrap draws its resamples with the resampler below, so that a
 * resample depends only on the stream it is drawn from. (The library's own bootstraps,
 * fc_fit_sample, fc_fit_bootstrap_curves and fc_fit_bootstrap_figures, draw each resample
 * from a stream of its own, as multiplicities of the particles, so that they run on
 * threads; see fit.h. feedcov's commands use those.)
 *
 * Memory: fc_stream_new allocates a stream, fc_stream_free frees it; the arrays are the
 * caller's. Threads: no global state; a stream is used by one thread at a time, and
 * different streams may be used concurrently.
 */
#ifndef FEEDCOV_RESAMPLE_H
#define FEEDCOV_RESAMPLE_H

#include <stddef.h>

#include "feedcov/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A random stream (MT19937). */
typedef struct fc_stream fc_stream;

/* A stream seeded with seed (GSL's MT19937 seeding). Errors: FC_ENOMEM. */
fc_status fc_stream_new(unsigned long seed, fc_stream **out, fc_error *err);

/* Frees a stream; s may be NULL. */
void fc_stream_free(fc_stream *s);

/* One bootstrap resample of n >= 1 particles: n indices drawn uniformly with replacement
 * from the stream, the area, perimeter and (when weight is not NULL) weight of each
 * copied into ra, rp and rw (n elements each; rw may be NULL when weight is). Drawn again
 * while every weight drawn is 0, at most 1000 times: then FC_ENUMERIC. */
fc_status fc_resample(fc_stream *stream, size_t n, const double *area, const double *perim,
                      const double *weight, double *ra, double *rp, double *rw, fc_error *err);

#ifdef __cplusplus
}
#endif

#endif

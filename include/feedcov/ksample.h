/* feedcov: k-sample tests with permutation p-values (part of the statistics module, with
 * fit.h): do several samples of particles come from one distribution?
 *
 * Copyright (C) 2026 the feedcov authors. GPL-3.0-or-later.
 *
 * Memory: every argument is owned by the caller (the results go into the caller's arrays);
 * the random stream is an fc_stream (feedcov/resample.h).
 * Threads: no global state; a stream is used by one thread at a time, and different
 * streams may be used concurrently.
 */
#ifndef FEEDCOV_KSAMPLE_H
#define FEEDCOV_KSAMPLE_H

#include <stddef.h>

#include "feedcov/resample.h"
#include "feedcov/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The k >= 2 samples x[i][0..n[i]) (each n[i] >= 1) pooled and sorted, then:
 *   ks[i]: the Kolmogorov-Smirnov distance between sample i and sample 0 (ks[0] = 0);
 *   ad:    the Scholz & Stephens (1987) k-sample Anderson-Darling statistic
 *          A2 = 1/N sum_i 1/n_i sum_{j=1}^{N-1} (N M_ij - j n_i)^2 / (j (N - j)),
 *          M_ij the number of sample i among the j smallest pooled values;
 * and their p-values from `permutations` random relabellings of the pooled values drawn
 * from stream: (1 + #{permuted statistic >= observed}) / (1 + permutations) (ks_p[0] = 1).
 * ks and ks_p have k elements. The stream advances by the permutations drawn.
 * Errors: FC_EINVAL (k < 2, an empty sample), FC_ENOMEM. */
fc_status fc_ksample_tests(size_t k, const size_t *n, const double *const *x, size_t permutations,
                           fc_stream *stream, double *ks, double *ks_p, double *ad, double *ad_p,
                           fc_error *err);

#ifdef __cplusplus
}
#endif

#endif

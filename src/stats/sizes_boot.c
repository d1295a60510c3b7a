/* feedcov: percentile bootstrap intervals of a size distribution's quantiles
 * (include/feedcov/sizes.h). Efron and Tibshirani, An Introduction to the Bootstrap
 * (1993), section 13.3. GPL-3.0-or-later. */
#include "feedcov/sizes.h"

#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include "feedcov/resample.h"

fc_status fc_size_quantiles_ci(size_t n, const double *x, const double *w, int r, size_t nq,
                               const double *p, size_t B, unsigned long seed, double level,
                               double *lo, double *hi, fc_error *err)
{
    if (B < 10 || B > 1000000)
        return fc_error_set(err, FC_EINVAL, "%zu bootstrap resamples: give 10 to 1e6", B);
    if (!(level > 0 && level < 1))
        return fc_error_set(err, FC_EINVAL, "confidence level %g must be in (0, 1)", level);
    double *probe = malloc((nq ? nq : 1) * sizeof *probe);
    if (!probe)
        return fc_error_set(err, FC_ENOMEM, "out of memory");
    /* the sample itself first: its errors are the caller's */
    fc_status st = fc_size_quantiles(n, x, w, r, nq, p, probe, err);
    free(probe);
    if (st != FC_OK)
        return st;
    double *rx = malloc(n * sizeof *rx), *rd = malloc(n * sizeof *rd);
    double *rw = w ? malloc(n * sizeof *rw) : NULL;
    double *val = malloc(B * (nq ? nq : 1) * sizeof *val);
    double *one = malloc((nq ? nq : 1) * sizeof *one);
    fc_stream *s = NULL;
    if (!rx || !rd || (w && !rw) || !val || !one) {
        st = fc_error_set(err, FC_ENOMEM, "out of memory for %zu resamples", B);
        goto done;
    }
    if ((st = fc_stream_new(seed, &s, err)) != FC_OK)
        goto done;
    for (size_t b = 0; b < B; b++) {
        /* the resampler copies two columns: the sizes, and the sizes again (unused) */
        if ((st = fc_resample(s, n, x, x, w, rx, rd, rw, err)) != FC_OK)
            goto done;
        if ((st = fc_size_quantiles(n, rx, rw, r, nq, p, one, err)) != FC_OK)
            goto done;
        for (size_t j = 0; j < nq; j++)
            val[j * B + b] = one[j];
    }
    for (size_t j = 0; j < nq; j++) {
        double *v = val + j * B;
        gsl_sort(v, 1, B);
        lo[j] = gsl_stats_quantile_from_sorted_data(v, 1, B, 0.5 * (1 - level));
        hi[j] = gsl_stats_quantile_from_sorted_data(v, 1, B, 0.5 * (1 + level));
    }
done:
    fc_stream_free(s);
    free(rx);
    free(rd);
    free(rw);
    free(val);
    free(one);
    return st;
}

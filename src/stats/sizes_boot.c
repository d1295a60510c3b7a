/* feedcov: bootstrap values and percentile intervals of a size distribution's quantiles
 * (include/feedcov/sizes.h). Efron and Tibshirani, An Introduction to the Bootstrap
 * (1993), section 13.3. Resample b is the library's bootstrap resample b
 * (fc_boot_counts: the multiplicities of the particles from its own stream), so the
 * sample is sorted once and each resample's quantiles take one pass over it.
 * GPL-3.0-or-later. */
#include "feedcov/sizes.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include "sizes_impl.h"
#include "stats_impl.h"

fc_status fc_size_quantiles_boot(size_t n, const double *x, const double *w, int r, size_t nq,
                                 const double *p, size_t B, unsigned long seed, double *vals,
                                 fc_error *err)
{
    if (B < 10 || B > 1000000)
        return fc_error_set(err, FC_EINVAL, "%zu bootstrap resamples: give 10 to 1e6", B);
    for (size_t j = 0; j < nq; j++)
        if (!(p[j] >= 0 && p[j] <= 1))
            return fc_error_set(err, FC_EINVAL, "probability %zu is %g: it must be in [0, 1]",
                                j + 1, p[j]);
    fc_size_sorted s;
    fc_status st = fc_size_sort(n, x, w, r, &s, err);
    if (st != FC_OK)
        return st;
    const size_t m = nq ? nq : 1;
    double *mult = malloc(n * sizeof *mult), *q = malloc(n * sizeof *q);
    double *one = malloc(m * sizeof *one);
    uint32_t *count = malloc(n * sizeof *count);
    gsl_rng *g = fc_task_rng_alloc();
    if (!mult || !q || !one || !count || !g) {
        st = fc_error_set(err, FC_ENOMEM, "out of memory for %zu resamples", B);
        goto done;
    }
    for (size_t b = 0; b < B; b++) {
        if ((st = fc_boot_counts(g, seed, b, n, w, count, err)) != FC_OK)
            goto done;
        for (size_t k = 0; k < n; k++)
            mult[k] = count[s.idx[k]];
        fc_size_sorted_quantiles(&s, mult, q, nq, p, one);
        for (size_t j = 0; j < nq; j++)
            vals[j * B + b] = one[j];
    }
done:
    if (g)
        gsl_rng_free(g);
    free(count);
    fc_size_sorted_free(&s);
    free(mult);
    free(q);
    free(one);
    return st;
}

fc_status fc_size_quantiles_ci(size_t n, const double *x, const double *w, int r, size_t nq,
                               const double *p, size_t B, unsigned long seed, double level,
                               double *lo, double *hi, fc_error *err)
{
    if (B < 10 || B > 1000000)
        return fc_error_set(err, FC_EINVAL, "%zu bootstrap resamples: give 10 to 1e6", B);
    if (!(level > 0 && level < 1))
        return fc_error_set(err, FC_EINVAL, "confidence level %g must be in (0, 1)", level);
    double *val = malloc(B * (nq ? nq : 1) * sizeof *val);
    if (!val)
        return fc_error_set(err, FC_ENOMEM, "out of memory for %zu resamples", B);
    fc_status st = fc_size_quantiles_boot(n, x, w, r, nq, p, B, seed, val, err);
    for (size_t j = 0; st == FC_OK && j < nq; j++) {
        double *v = val + j * B;
        gsl_sort(v, 1, B);
        lo[j] = gsl_stats_quantile_from_sorted_data(v, 1, B, 0.5 * (1 - level));
        hi[j] = gsl_stats_quantile_from_sorted_data(v, 1, B, 0.5 * (1 + level));
    }
    free(val);
    return st;
}

/* feedcov: k-sample tests with permutation p-values (include/feedcov/ksample.h).
 * GPL-3.0-or-later. */
#include "feedcov/ksample.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_sort.h>

#include "stats_impl.h"

typedef struct pooled {
    size_t N;
    size_t k;
    double *z;        /* sorted values */
    int *label;       /* sample of each sorted value */
    const size_t *nk; /* sizes */
    long *count;      /* scratch: k */
} pooled;

/* Kolmogorov-Smirnov distance between samples a and b of the pooled labels, evaluated
 * after each run of equal values. */
static double ks_stat(const pooled *P, const int *label, int a, int b)
{
    long ca = 0, cb = 0;
    double d = 0;
    for (size_t j = 0; j < P->N; j++) {
        ca += label[j] == a;
        cb += label[j] == b;
        if (j + 1 < P->N && P->z[j + 1] == P->z[j])
            continue;
        double diff = fabs((double)ca / (double)P->nk[a] - (double)cb / (double)P->nk[b]);
        if (diff > d)
            d = diff;
    }
    return d;
}

/* Scholz & Stephens (1987) k-sample Anderson-Darling statistic (see the header). */
static double ad_stat(const pooled *P, const int *label)
{
    for (size_t i = 0; i < P->k; i++)
        P->count[i] = 0;
    double A = 0, N = (double)P->N;
    for (size_t j = 1; j < P->N; j++) {
        P->count[label[j - 1]]++;
        double jj = (double)j, denom = jj * (N - jj);
        for (size_t i = 0; i < P->k; i++) {
            double t = N * (double)P->count[i] - jj * (double)P->nk[i];
            A += t * t / (denom * (double)P->nk[i]);
        }
    }
    return A / N;
}

fc_status fc_ksample_tests(size_t k, const size_t *n, const double *const *x, size_t permutations,
                           fc_stream *stream, double *ks, double *ks_p, double *ad, double *ad_p,
                           fc_error *err)
{
    if (k < 2 || k > (size_t)INT32_MAX)
        return fc_error_set(err, FC_EINVAL, "%zu samples: the tests need at least 2", k);
    pooled P = {0, k, NULL, NULL, n, NULL};
    for (size_t i = 0; i < k; i++) {
        if (n[i] == 0)
            return fc_error_set(err, FC_EINVAL, "sample %zu is empty", i + 1);
        P.N += n[i];
    }
    if ((double)P.N > FC_STREAM_MAX_N)
        return fc_error_set(err, FC_ELIMIT, "%zu values: the permutations take at most 2^32", P.N);
    double *v = malloc(P.N * sizeof *v);
    size_t *idx = malloc(P.N * sizeof *idx);
    int *lab0 = malloc(P.N * sizeof *lab0);
    P.z = malloc(P.N * sizeof *P.z);
    P.label = malloc(P.N * sizeof *P.label);
    P.count = malloc(k * sizeof *P.count);
    int *perm = malloc(P.N * sizeof *perm);
    long *ge_ks = calloc(k, sizeof *ge_ks);
    fc_status st = FC_OK;
    if (!(v && idx && lab0 && P.z && P.label && P.count && perm && ge_ks)) {
        st = fc_error_set(err, FC_ENOMEM, "out of memory for the tests");
        goto done;
    }
    size_t m = 0;
    for (size_t i = 0; i < k; i++)
        for (size_t j = 0; j < n[i]; j++, m++) {
            v[m] = x[i][j];
            lab0[m] = (int)i;
        }
    gsl_sort_index(idx, v, 1, P.N);
    for (size_t j = 0; j < P.N; j++) {
        P.z[j] = v[idx[j]];
        P.label[j] = lab0[idx[j]];
    }
    *ad = ad_stat(&P, P.label);
    long ge_ad = 0;
    for (size_t i = 1; i < k; i++)
        ks[i] = ks_stat(&P, P.label, 0, (int)i);
    memcpy(perm, P.label, P.N * sizeof *perm);
    for (size_t r = 0; r < permutations; r++) {
        gsl_ran_shuffle(&stream->rng, perm, P.N, sizeof *perm);
        ge_ad += ad_stat(&P, perm) >= *ad * (1 - 1e-12);
        for (size_t i = 1; i < k; i++)
            ge_ks[i] += ks_stat(&P, perm, 0, (int)i) >= ks[i] * (1 - 1e-12);
    }
    *ad_p = (1.0 + (double)ge_ad) / (1.0 + (double)permutations);
    ks_p[0] = 1.0;
    ks[0] = 0.0;
    for (size_t i = 1; i < k; i++)
        ks_p[i] = (1.0 + (double)ge_ks[i]) / (1.0 + (double)permutations);
done:
    free(v);
    free(idx);
    free(lab0);
    free(P.z);
    free(P.label);
    free(P.count);
    free(perm);
    free(ge_ks);
    return st;
}

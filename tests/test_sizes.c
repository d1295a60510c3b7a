/* feedcov tests: size distributions as sieves report them (include/feedcov/sizes.h,
 * issue 19): D10/D50/D90 of Q0, Q2 and Q3 against a lognormal's exact quantiles
 * (Hatch-Choate: the x^r-weighted lognormal is lognormal with mu + r sigma^2), on
 * quantile nodes and on a random sample; small samples worked by hand; sieve passing;
 * bootstrap values and intervals; the sieve list's parser; bad arguments. GPL-3.0-or-later. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include "feedcov/sizes.h"
#include "testutil.h"

static const double P[3] = {0.1, 0.5, 0.9};

/* x_{r,p} of the lognormal (mu, sigma) */
static double lognormal_q(double mu, double sigma, int r, double p)
{
    return exp(mu + r * sigma * sigma + sigma * gsl_cdf_ugaussian_Pinv(p));
}

static void check_lognormal(const char *what, size_t n, const double *x, double mu, double sigma,
                            double tol)
{
    for (int r = 0; r <= 3; r++) {
        double d[3];
        fc_error err = {{0}};
        CHECK_OK(fc_size_quantiles(n, x, NULL, r, 3, P, d, &err));
        for (int j = 0; j < 3; j++) {
            char label[120];
            snprintf(label, sizeof label, "%s: Q%d D%.0f", what, r, 100 * P[j]);
            CHECK_REL(d[j], lognormal_q(mu, sigma, r, P[j]), tol, label);
        }
    }
}

static void test_lognormal_nodes(void)
{
    /* the lognormal's own quantiles at (i - 0.5) / n: Q0's are exact but for the linear
     * interpolation between nodes; Q3's from the weighted midpoints. The nodes end at
     * z = 4.06, which Q3 sees at 4.06 - 3 sigma: sigma 0.3 keeps the mass Q3 loses beyond
     * the last node below 0.1 % (at sigma 0.5 it is 0.5 %, and D90 reads 0.35 % low) */
    const size_t n = 20001;
    const double mu = log(2.0), sigma = 0.3;
    double *x = malloc(n * sizeof *x);
    for (size_t i = 0; i < n; i++)
        x[i] = exp(mu + sigma * gsl_cdf_ugaussian_Pinv((i + 0.5) / (double)n));
    check_lognormal("nodes", n, x, mu, sigma, 0.002);
    free(x);
}

static void test_lognormal_sample(void)
{
    /* a random sample of 200000 (GSL's MT19937, seed 11): its D-values within 1 % of the
     * population's (the target); the sampling error of Q3's D90 is 0.46 % (sd
     * over 200 samples; 0.92 % at 50000: the x^3 weighting leans on the largest few) */
    const size_t n = 200000;
    const double mu = log(3.0), sigma = 0.35;
    double *x = malloc(n * sizeof *x);
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 11);
    for (size_t i = 0; i < n; i++)
        x[i] = gsl_ran_lognormal(g, mu, sigma);
    /* shuffled order must not matter: the sizes as drawn */
    check_lognormal("random sample", n, x, mu, sigma, 0.01);
    gsl_rng_free(g);
    free(x);
}

static void test_by_hand(void)
{
    const double x[4] = {3, 1, 4, 2};
    double d[3], q[2];
    fc_error err = {{0}};
    /* Q0: midpoints 1/8, 3/8, 5/8, 7/8 at 1, 2, 3, 4 */
    CHECK_OK(fc_size_quantiles(4, x, NULL, 0, 3, P, d, &err));
    CHECK(d[0] == 1 && fabs(d[1] - 2.5) < 1e-15 && d[2] == 4,
          "Q0 of 1..4: D10 %g (1), D50 %g (2.5), D90 %g (4)", d[0], d[1], d[2]);
    /* Q3: weights 1, 8, 27, 64 of 100; midpoints 0.005, 0.05, 0.225, 0.68 */
    CHECK_OK(fc_size_quantiles(4, x, NULL, 3, 3, P, d, &err));
    CHECK(fabs(d[1] - (3 + 0.275 / 0.455)) < 1e-12 && fabs(d[0] - (2 + 0.05 / 0.175)) < 1e-12 &&
              d[2] == 4,
          "Q3 of 1..4: D10 %.15g, D50 %.15g, D90 %g", d[0], d[1], d[2]);
    const double a[2] = {2, 3.5};
    CHECK_OK(fc_size_passing(4, x, NULL, 0, 2, a, q, &err));
    CHECK(q[0] == 0.25 && q[1] == 0.75, "Q0 passing 2 and 3.5: %g (0.25), %g (0.75)", q[0], q[1]);
    CHECK_OK(fc_size_passing(4, x, NULL, 3, 2, a, q, &err));
    CHECK(fabs(q[0] - 0.01) < 1e-15 && fabs(q[1] - 0.36) < 1e-15,
          "Q3 passing 2 and 3.5: %g (0.01), %g (0.36)", q[0], q[1]);
    /* weights: the particle of weight 0 is not there; weight 2 counts twice */
    const double y[4] = {1, 5, 3, 2}, w[4] = {1, 0, 1, 2};
    CHECK_OK(fc_size_quantiles(4, y, w, 0, 3, P, d, &err));
    /* weights 1, 2, 1 at 1, 2, 3: midpoints 1/8, 1/2, 7/8 */
    CHECK(d[1] == 2 && d[0] == 1 && d[2] == 3, "weighted: D10 %g (1), D50 %g (2), D90 %g (3)", d[0],
          d[1], d[2]);
    double xs[4], c[4];
    CHECK_OK(fc_size_curve(4, x, NULL, 0, xs, c, &err));
    CHECK(xs[0] == 1 && xs[3] == 4 && c[0] == 0.125 && c[3] == 0.875, "curve: %g at %g, %g at %g",
          c[0], xs[0], c[3], xs[3]);
    /* one particle: every quantile is its size */
    CHECK_OK(fc_size_quantiles(1, x, NULL, 3, 3, P, d, &err));
    CHECK(d[0] == 3 && d[1] == 3 && d[2] == 3, "one particle: %g %g %g", d[0], d[1], d[2]);
}

static void test_intervals(void)
{
    const size_t n = 2000;
    const double mu = log(2.0), sigma = 0.4;
    double *x = malloc(n * sizeof *x);
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 5);
    for (size_t i = 0; i < n; i++)
        x[i] = gsl_ran_lognormal(g, mu, sigma);
    gsl_rng_free(g);
    double lo[3], hi[3], lo2[3], hi2[3], d[3];
    fc_error err = {{0}};
    CHECK_OK(fc_size_quantiles(n, x, NULL, 0, 3, P, d, &err));
    CHECK_OK(fc_size_quantiles_ci(n, x, NULL, 0, 3, P, 400, 7, 0.95, lo, hi, &err));
    CHECK_OK(fc_size_quantiles_ci(n, x, NULL, 0, 3, P, 400, 7, 0.95, lo2, hi2, &err));
    for (int j = 0; j < 3; j++) {
        /* the sample's D-value inside; the width near the asymptotic one, 2 z sd with
         * sd = sqrt(p (1 - p) / n) / f(x_p) of the sample quantile */
        const double xp = lognormal_q(mu, sigma, 0, P[j]);
        const double f = gsl_ran_lognormal_pdf(xp, mu, sigma);
        const double width = 2 * 1.96 * sqrt(P[j] * (1 - P[j]) / (double)n) / f;
        CHECK(lo[j] < d[j] && d[j] < hi[j] && hi[j] - lo[j] > 0.6 * width &&
                  hi[j] - lo[j] < 1.6 * width,
              "D%.0f %g in [%g, %g], width %g (asymptotic %g)", 100 * P[j], d[j], lo[j], hi[j],
              hi[j] - lo[j], width);
        CHECK(lo[j] == lo2[j] && hi[j] == hi2[j], "D%.0f: the same interval for the same seed",
              100 * P[j]);
    }
    CHECK(fc_size_quantiles_ci(n, x, NULL, 0, 3, P, 5, 7, 0.95, lo, hi, &err) == FC_EINVAL,
          "5 resamples refused: %s", err.msg);
    free(x);
}

/* The bootstrap values: their percentiles are the intervals, their spread the sample
 * quantile's asymptotic one, and resample b is the same whatever B (its own stream). */
static void test_boot_values(void)
{
    const size_t n = 2000, B = 400;
    const double mu = log(2.0), sigma = 0.4;
    double *x = malloc(n * sizeof *x), *v = malloc(3 * B * sizeof *v), v10[30];
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 6);
    for (size_t i = 0; i < n; i++)
        x[i] = gsl_ran_lognormal(g, mu, sigma);
    gsl_rng_free(g);
    double lo[3], hi[3];
    fc_error err = {{0}};
    CHECK_OK(fc_size_quantiles_boot(n, x, NULL, 0, 3, P, B, 9, v, &err));
    CHECK_OK(fc_size_quantiles_boot(n, x, NULL, 0, 3, P, 10, 9, v10, &err));
    CHECK_OK(fc_size_quantiles_ci(n, x, NULL, 0, 3, P, B, 9, 0.9, lo, hi, &err));
    for (int j = 0; j < 3; j++) {
        double *vj = v + (size_t)j * B;
        int same = 1;
        for (size_t b = 0; b < 10; b++)
            same &= v10[(size_t)j * 10 + b] == vj[b];
        CHECK(same, "D%.0f: resamples 0..9 differ between B = 10 and B = 400", 100 * P[j]);
        const double sd = gsl_stats_sd(vj, 1, B);
        const double xp = lognormal_q(mu, sigma, 0, P[j]);
        const double f = gsl_ran_lognormal_pdf(xp, mu, sigma);
        const double asd = sqrt(P[j] * (1 - P[j]) / (double)n) / f;
        CHECK(sd > 0.6 * asd && sd < 1.6 * asd, "D%.0f: bootstrap sd %g (asymptotic %g)",
              100 * P[j], sd, asd);
        gsl_sort(vj, 1, B);
        CHECK(gsl_stats_quantile_from_sorted_data(vj, 1, B, 0.5 * (1 - 0.9)) == lo[j] &&
                  gsl_stats_quantile_from_sorted_data(vj, 1, B, 0.5 * (1 + 0.9)) == hi[j],
              "D%.0f: the interval [%g, %g] is not the values' percentiles", 100 * P[j], lo[j],
              hi[j]);
    }
    CHECK(fc_size_quantiles_boot(n, x, NULL, 0, 3, P, 9, 9, v, &err) == FC_EINVAL,
          "9 resamples refused: %s", err.msg);
    free(x);
    free(v);
}

static void test_bad_arguments(void)
{
    const double x[3] = {1, 2, 3}, bad[3] = {1, 0, 3}, nanx[3] = {1, NAN, 3}, w0[3] = {0, 0, 0},
                 wneg[3] = {1, -1, 1};
    double d[3];
    const double p2[1] = {1.5};
    fc_error err = {{0}};
    CHECK(fc_size_quantiles(0, x, NULL, 0, 3, P, d, &err) == FC_EINVAL &&
              strstr(err.msg, "no particles"),
          "n 0: %s", err.msg);
    CHECK(fc_size_quantiles(3, bad, NULL, 0, 3, P, d, &err) == FC_EINVAL &&
              strstr(err.msg, "size 2"),
          "size 0: %s", err.msg);
    CHECK(fc_size_quantiles(3, nanx, NULL, 0, 3, P, d, &err) == FC_EINVAL, "size NaN: %s", err.msg);
    CHECK(fc_size_quantiles(3, x, w0, 0, 3, P, d, &err) == FC_EINVAL && strstr(err.msg, "weight"),
          "all weights 0: %s", err.msg);
    CHECK(fc_size_quantiles(3, x, wneg, 0, 3, P, d, &err) == FC_EINVAL &&
              strstr(err.msg, "weight 2"),
          "weight -1: %s", err.msg);
    CHECK(fc_size_quantiles(3, x, NULL, 4, 3, P, d, &err) == FC_EINVAL && strstr(err.msg, "Q_4"),
          "r 4: %s", err.msg);
    CHECK(fc_size_quantiles(3, x, NULL, 0, 1, p2, d, &err) == FC_EINVAL, "p 1.5: %s", err.msg);
    const double a0[1] = {0};
    CHECK(fc_size_passing(3, x, NULL, 0, 1, a0, d, &err) == FC_EINVAL && strstr(err.msg, "sieve 1"),
          "aperture 0: %s", err.msg);
}

static void test_sieves_parse(void)
{
    double a[FC_SIEVES_MAX];
    size_t n = 99;
    fc_error err = {{0}};
    CHECK_OK(fc_sieves_parse("1,2,4,8", a, &n, &err));
    CHECK(n == 4 && a[0] == 1 && a[3] == 8, "1,2,4,8: %zu sieves", n);
    CHECK_OK(fc_sieves_parse(" 2.8 , 4,5.6 ", a, &n, &err));
    CHECK(n == 3 && a[0] == 2.8 && a[2] == 5.6, "' 2.8 , 4,5.6 ': %zu sieves", n);
    struct {
        const char *text, *says;
    } bad[] = {{"", "no sieve"},
               {"1,,2", "sieve 2 ('') is not a number"},
               {"2,1", "sieve 2 (1) is not larger"},
               {"1,x", "sieve 2 ('x') is not a number"},
               {"0", "sieve 1 is 0"},
               {"1e999", "sieve 1 is inf"},
               {"1;2", "sieve 1: ';' after the number"},
               {"1,2,", "sieve 3 ('') is not a number"},
               {"nan", "sieve 1 ('nan') is not a number"},
               {"-1", "sieve 1 is -1"}};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        n = 99;
        const fc_status st = fc_sieves_parse(bad[k].text, a, &n, &err);
        CHECK(st == FC_EINVAL && n == 0 && strstr(err.msg, bad[k].says), "'%s': refused, '%s' (%s)",
              bad[k].text, bad[k].says, err.msg);
    }
    char many[1024] = "";
    for (int k = 1; k <= FC_SIEVES_MAX + 1; k++)
        snprintf(many + strlen(many), sizeof many - strlen(many), "%s%d", k > 1 ? "," : "", k);
    CHECK(fc_sieves_parse(many, a, &n, &err) == FC_EINVAL && strstr(err.msg, "more than 64"),
          "65 sieves: %s", err.msg);
}

int main(void)
{
    test_by_hand();
    test_lognormal_nodes();
    test_lognormal_sample();
    test_intervals();
    test_boot_values();
    test_bad_arguments();
    test_sieves_parse();
    return fc_test_summary("test_sizes");
}

/* feedcov: tests of the fit module (issue 4). Samples are drawn from known lognormals;
 * the statistics are checked against the textbook formulas computed here another way,
 * the intervals' coverage and the goodness-of-fit tests' false-alarm rate by simulation
 * over many seeds, and every degenerate sample provokes its error.
 * Usage: test_fit [--slow] [-v]   (--slow adds the bootstrap coverage study)
 * GPL-3.0-or-later. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include "feedcov/fit.h"
#include "feedcov/predict.h"
#include "testutil.h"

/* A particle sample with ln A ~ N(ma, sa^2), ln(s - 1) ~ N(ms, ss^2), correlation r. */
static void draw_sample(gsl_rng *g, size_t n, double ma, double sa, double ms, double ss, double r,
                        double *A, double *P)
{
    for (size_t i = 0; i < n; i++) {
        double z1 = gsl_ran_gaussian(g, 1.0), z2 = gsl_ran_gaussian(g, 1.0);
        A[i] = exp(ma + sa * z1);
        double s = 1.0 + exp(ms + ss * (r * z1 + sqrt(1 - r * r) * z2));
        P[i] = s * sqrt(4 * M_PI * A[i]);
    }
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void fit_statistics_match_textbook_formulas(void)
{
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 11);
    enum { N = 57 };
    double x[N], y[N];
    for (int i = 0; i < N; i++)
        x[i] = exp(1.3 + 0.7 * gsl_ran_gaussian(g, 1.0));
    fc_fit_options o;
    fc_fit_options_default(&o);
    o.gof_resamples = 0;
    fc_lognormal_fit f;
    fc_error err = {{0}};
    fc_status st = fc_fit_lognormal(N, x, NULL, &o, 1, &f, &err);
    CHECK(st == FC_OK, "fit ok (%s)", err.msg);
    /* reference: MLE, then the usual unweighted KS and AD formulas */
    double mu = 0, v = 0;
    for (int i = 0; i < N; i++)
        mu += log(x[i]) / N;
    for (int i = 0; i < N; i++)
        v += (log(x[i]) - mu) * (log(x[i]) - mu) / N;
    CHECK_REL(f.mu, mu, 1e-13, "mu is the mean of ln x");
    CHECK_REL(f.sigma, sqrt(v), 1e-13, "sigma is the MLE deviation of ln x");
    for (int i = 0; i < N; i++)
        y[i] = gsl_cdf_ugaussian_P((log(x[i]) - mu) / sqrt(v));
    qsort(y, N, sizeof y[0], cmp_d);
    double d = 0, a = 0;
    for (int i = 0; i < N; i++) {
        d = fmax(d, fmax((i + 1.0) / N - y[i], y[i] - (double)i / N));
        a += (2.0 * i + 1) * (log(y[i]) + log(1 - y[N - 1 - i]));
    }
    a = -N - a / N;
    CHECK_REL(f.ks, d, 1e-12, "KS distance");
    CHECK_REL(f.ad, a, 1e-9, "Anderson-Darling A^2");
    /* exact t and chi-square intervals */
    double s2 = v * N / (N - 1.0), t = gsl_cdf_tdist_Pinv(0.975, N - 1.0);
    CHECK_REL(f.mu_ci[1] - f.mu, t * sqrt(s2 / N), 1e-12, "mu interval half-width t s/sqrt(n)");
    CHECK_REL(f.sigma_ci[0], sqrt((N - 1) * s2 / gsl_cdf_chisq_Pinv(0.975, N - 1.0)), 1e-12,
              "sigma lower bound");
    CHECK(f.ks_p == 1.0 && f.ad_p == 1.0, "no resamples: p-values 1 (%g, %g)", f.ks_p, f.ad_p);

    /* equal weights give the unweighted fit; weights 2 on each particle too */
    double w[N];
    for (int i = 0; i < N; i++)
        w[i] = 2.0;
    fc_lognormal_fit fw;
    st = fc_fit_lognormal(N, x, w, &o, 1, &fw, &err);
    CHECK(st == FC_OK && fc_close(fw.mu, f.mu, 1e-14) && fc_close(fw.ad, f.ad, 1e-10) &&
              fc_close(fw.sigma_ci[1], f.sigma_ci[1], 1e-12),
          "constant weights change nothing (ad %.17g vs %.17g)", fw.ad, f.ad);
    /* an integer weight is a repeated particle for the point estimates */
    double x2[N + 1], w2[N];
    memcpy(x2, x, sizeof x);
    x2[N] = x[0];
    for (int i = 0; i < N; i++)
        w2[i] = i == 0 ? 2.0 : 1.0;
    fc_lognormal_fit fa, fb;
    CHECK_OK(fc_fit_lognormal(N, x, w2, &o, 1, &fa, &err));
    CHECK_OK(fc_fit_lognormal(N + 1, x2, NULL, &o, 1, &fb, &err));
    CHECK(fc_close(fa.mu, fb.mu, 1e-13) && fc_close(fa.sigma, fb.sigma, 1e-13) &&
              fc_close(fa.ks, fb.ks, 1e-12),
          "weight 2 = particle twice: mu %.15g vs %.15g, ks %.15g vs %.15g", fa.mu, fb.mu, fa.ks,
          fb.ks);
    /* weights near the documented bound (1e300): sum w^2 would overflow, n_eff must not */
    double wbig[N];
    for (int i = 0; i < N; i++)
        wbig[i] = 1e300 * w2[i] / 2.0;
    fc_lognormal_fit fbig;
    CHECK_OK(fc_fit_lognormal(N, x, wbig, &o, 1, &fbig, &err));
    CHECK(fc_close(fbig.mu, fa.mu, 1e-13) && fc_close(fbig.sigma, fa.sigma, 1e-13) &&
              fc_close(fbig.sigma_ci[1], fa.sigma_ci[1], 1e-12),
          "weights x 5e299 change nothing (n_eff): sigma_ci %.15g vs %.15g", fbig.sigma_ci[1],
          fa.sigma_ci[1]);
    wbig[0] = 1e308; /* beyond the bound: refused, and the message says which bound */
    st = fc_fit_lognormal(N, x, wbig, &o, 1, &fbig, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "[0, 1e300]"), "weight 1e308 refused: %s", err.msg);
    gsl_rng_free(g);
}

/* Large samples: GSL's chi-square inversion fails above about 5e4 degrees of freedom;
 * the interval must still be there, close to sigma (1 +- z / sqrt(2 n)). */
static void large_sample_has_finite_intervals(void)
{
    enum { N = 200000 };
    double *x = malloc(N * sizeof *x);
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 3);
    for (int i = 0; i < N; i++)
        x[i] = exp(0.6 * gsl_ran_gaussian(g, 1.0));
    fc_fit_options o;
    fc_fit_options_default(&o);
    o.gof_resamples = 0;
    fc_lognormal_fit f;
    fc_error err = {{0}};
    fc_status st = fc_fit_lognormal(N, x, NULL, &o, 1, &f, &err);
    double z = gsl_cdf_ugaussian_Pinv(0.975), h = z / sqrt(2.0 * N);
    CHECK(st == FC_OK, "fit of %d values (%s)", N, err.msg);
    CHECK_REL(f.sigma_ci[0], f.sigma * (1 - h), 1e-4, "large-n sigma lower bound");
    CHECK_REL(f.sigma_ci[1], f.sigma * (1 + h), 1e-4, "large-n sigma upper bound");
    gsl_rng_free(g);
    free(x);
}

/* Intervals: over many samples the true mu and sigma fall inside at the stated rate.
 * Binomial sd of the rate over R samples: sqrt(0.95 0.05 / R); bands of about 3.5 sd. */
static void intervals_cover_at_the_stated_rate(void)
{
    const int R = 2000;
    const size_t N = 25;
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 2024);
    fc_fit_options o;
    fc_fit_options_default(&o);
    o.gof_resamples = 0;
    double x[25], w[25];
    for (int weighted = 0; weighted < 2; weighted++) {
        int cm = 0, cs = 0;
        double neff_sum = 0;
        for (int r = 0; r < R; r++) {
            for (size_t i = 0; i < N; i++) {
                x[i] = exp(3.9 + 0.6 * gsl_ran_gaussian(g, 1.0));
                w[i] = 0.2 + 1.6 * gsl_rng_uniform(g);
            }
            fc_lognormal_fit f;
            fc_error err;
            if (fc_fit_lognormal(N, x, weighted ? w : NULL, &o, 1, &f, &err) != FC_OK)
                continue;
            cm += f.mu_ci[0] <= 3.9 && 3.9 <= f.mu_ci[1];
            cs += f.sigma_ci[0] <= 0.6 && 0.6 <= f.sigma_ci[1];
            double sw = 0, sw2 = 0;
            for (size_t i = 0; i < N; i++) {
                sw += weighted ? w[i] : 1;
                sw2 += weighted ? w[i] * w[i] : 1;
            }
            neff_sum += sw * sw / sw2;
        }
        double pm = (double)cm / R, ps = (double)cs / R;
        const char *what = weighted ? "weighted (n_eff)" : "unweighted (exact)";
        printf("coverage %s, n = %zu, mean n_eff %.1f, %d samples: mu %.4f, sigma %.4f\n", what, N,
               neff_sum / R, R, pm, ps);
        CHECK(pm > 0.933 && pm < 0.967, "%s mu interval covers %.4f of samples (0.95)", what, pm);
        CHECK(ps > 0.933 && ps < 0.967, "%s sigma interval covers %.4f of samples (0.95)", what,
              ps);
    }
    gsl_rng_free(g);
}

/* KS and AD p-values with estimated parameters: under the null, P(p < 0.05) = 0.05;
 * and they detect a distribution that is not lognormal. */
static void gof_false_alarm_rate_is_nominal(void)
{
    const int R = 600;
    enum { N = 60 };
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 7);
    fc_fit_options o;
    fc_fit_options_default(&o);
    o.gof_resamples = 199;
    double x[N];
    int ks = 0, ad = 0;
    for (int r = 0; r < R; r++) {
        for (int i = 0; i < N; i++)
            x[i] = exp(-2.1 + 0.62 * gsl_ran_gaussian(g, 1.0));
        fc_lognormal_fit f;
        fc_error err;
        o.seed = (unsigned long)r + 1;
        if (fc_fit_lognormal(N, x, NULL, &o, 1, &f, &err) != FC_OK)
            continue;
        ks += f.ks_p < 0.05;
        ad += f.ad_p < 0.05;
    }
    double pk = (double)ks / R, pa = (double)ad / R;
    printf("false alarms at 0.05, n = %d, %d samples, 199 resamples: KS %.4f, AD %.4f\n", N, R, pk,
           pa);
    /* sd of the rate sqrt(0.05 0.95 / 600) = 0.0089 */
    CHECK(pk > 0.02 && pk < 0.08, "KS false-alarm rate %.4f (0.05)", pk);
    CHECK(pa > 0.02 && pa < 0.08, "AD false-alarm rate %.4f (0.05)", pa);
    /* the same with unequal weights (fixed per sample): still nominal */
    const int RW = 300;
    double w[N];
    int ksw = 0, adw = 0;
    for (int r = 0; r < RW; r++) {
        for (int i = 0; i < N; i++) {
            x[i] = exp(-2.1 + 0.62 * gsl_ran_gaussian(g, 1.0));
            w[i] = 0.2 + 1.6 * gsl_rng_uniform(g);
        }
        fc_lognormal_fit f;
        fc_error err;
        o.seed = (unsigned long)r + 1000;
        if (fc_fit_lognormal(N, x, w, &o, 1, &f, &err) != FC_OK)
            continue;
        ksw += f.ks_p < 0.05;
        adw += f.ad_p < 0.05;
    }
    double pkw = (double)ksw / RW, paw = (double)adw / RW;
    printf("false alarms at 0.05, weighted, n = %d, %d samples: KS %.4f, AD %.4f\n", N, RW, pkw,
           paw);
    /* sd sqrt(0.05 0.95 / 300) = 0.0126 */
    CHECK(pkw > 0.01 && pkw < 0.095, "weighted KS false-alarm rate %.4f (0.05)", pkw);
    CHECK(paw > 0.01 && paw < 0.095, "weighted AD false-alarm rate %.4f (0.05)", paw);
    /* power: areas uniform on [1, 3] are not lognormal */
    int rk = 0, ra = 0;
    const int RP = 60;
    double y[300];
    for (int r = 0; r < RP; r++) {
        for (int i = 0; i < 300; i++)
            y[i] = 1.0 + 2.0 * gsl_rng_uniform(g);
        fc_lognormal_fit f;
        fc_error err;
        if (fc_fit_lognormal(300, y, NULL, &o, 1, &f, &err) != FC_OK)
            continue;
        rk += f.ks_p < 0.05;
        ra += f.ad_p < 0.05;
    }
    printf("power against uniform[1,3], n = 300: KS %.3f, AD %.3f\n", (double)rk / RP,
           (double)ra / RP);
    CHECK(ra > 0.8 * RP, "AD rejects a uniform sample of 300 in %d of %d", ra, RP);
    CHECK(rk > 0.5 * RP, "KS rejects a uniform sample of 300 in %d of %d", rk, RP);
    gsl_rng_free(g);
}

/* Sequential p-values (Besag & Clifford 1991). A sample the lognormal does not fit never
 * reaches gof_stop exceedances: its p-values and resample counts are those of the full
 * run, bit for bit. A lognormal sample stops at its gof_stop-th exceedance: p = h / l,
 * and the full run over the first l resamples has exactly h exceedances there (the
 * l-th one among them), h - 1 in the first l - 1. */
static void sequential_p_values_match_the_full_count(void)
{
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 23);
    enum { N = 300 };
    double y[N], x[N];
    for (int i = 0; i < N; i++) {
        y[i] = 1.0 + 2.0 * gsl_rng_uniform(g);
        x[i] = exp(0.3 + 0.8 * gsl_ran_gaussian(g, 1.0));
    }
    fc_fit_options o;
    fc_fit_options_default(&o);
    o.gof_resamples = 199;
    fc_error err = {{0}};
    fc_lognormal_fit seq, full;
    o.gof_stop = 20;
    CHECK_OK(fc_fit_lognormal(N, y, NULL, &o, 1, &seq, &err));
    o.gof_stop = 0;
    CHECK_OK(fc_fit_lognormal(N, y, NULL, &o, 1, &full, &err));
    CHECK(seq.ad_resamples == 199 && full.ad_resamples == 199 && seq.ad_p == full.ad_p &&
              seq.ad_p < 0.05,
          "uniform sample: AD p %.17g (%zu resamples) = full %.17g (%zu)", seq.ad_p,
          seq.ad_resamples, full.ad_p, full.ad_resamples);
    CHECK(seq.ks_resamples < 199 || (seq.ks_p == full.ks_p && seq.ks_resamples == 199),
          "uniform sample: KS p %.17g (%zu resamples), full %.17g", seq.ks_p, seq.ks_resamples,
          full.ks_p);
    /* the lognormal sample, with a small h so that both statistics stop */
    const size_t h = 5;
    o.gof_stop = h;
    CHECK_OK(fc_fit_lognormal(N, x, NULL, &o, 1, &seq, &err));
    size_t l[2] = {seq.ks_resamples, seq.ad_resamples};
    double p[2] = {seq.ks_p, seq.ad_p};
    for (int k = 0; k < 2; k++) {
        const char *what = k ? "AD" : "KS";
        if (l[k] >= 199) {
            CHECK(p[k] < (double)h / 199.0 + 1e-12, "%s did not stop: p %.4f is small", what, p[k]);
            continue;
        }
        CHECK(p[k] == (double)h / (double)l[k], "%s stopped at %zu: p %.17g = h / l", what, l[k],
              p[k]);
        o.gof_stop = 0;
        o.gof_resamples = l[k];
        CHECK_OK(fc_fit_lognormal(N, x, NULL, &o, 1, &full, &err));
        double pf = k ? full.ad_p : full.ks_p;
        CHECK(fabs(pf * (double)(l[k] + 1) - (double)(h + 1)) < 1e-9,
              "%s: the full run of %zu resamples has %zu exceedances (p %.6f)", what, l[k], h, pf);
        o.gof_resamples = l[k] - 1;
        CHECK_OK(fc_fit_lognormal(N, x, NULL, &o, 1, &full, &err));
        pf = k ? full.ad_p : full.ks_p;
        CHECK(fabs(pf * (double)l[k] - (double)h) < 1e-9,
              "%s: the full run of %zu resamples has %zu exceedances (p %.6f)", what, l[k] - 1,
              h - 1, pf);
        o.gof_resamples = 199;
        o.gof_stop = h;
    }
    /* under the null, with h = 5 and 199 resamples: P(p <= 5/101) = 5/101 (Besag &
     * Clifford), the rate of p < 0.05 */
    const int R = 600;
    enum { M = 60 };
    int ks = 0, ad = 0;
    double used = 0;
    for (int r = 0; r < R; r++) {
        for (int i = 0; i < M; i++)
            x[i] = exp(-2.1 + 0.62 * gsl_ran_gaussian(g, 1.0));
        fc_lognormal_fit f;
        o.seed = (unsigned long)r + 1;
        if (fc_fit_lognormal(M, x, NULL, &o, 1, &f, &err) != FC_OK)
            continue;
        ks += f.ks_p < 0.05;
        ad += f.ad_p < 0.05;
        used += (double)(f.ks_resamples + f.ad_resamples) / (2.0 * R);
    }
    double pk = (double)ks / R, pa = (double)ad / R;
    printf("sequential p (h = 5, at most 199): false alarms at 0.05 KS %.4f AD %.4f (exact "
           "%.4f), mean resamples %.1f\n",
           pk, pa, 5.0 / 101.0, used);
    /* sd sqrt(0.05 0.95 / 600) = 0.0089 */
    CHECK(pk > 0.02 && pk < 0.08, "sequential KS false-alarm rate %.4f (0.0495)", pk);
    CHECK(pa > 0.02 && pa < 0.08, "sequential AD false-alarm rate %.4f (0.0495)", pa);
    /* E[min(l, 199)] under the null is about h (1 + ln(199 / h)) = 23 */
    CHECK(used > 10 && used < 40, "sequential: %.1f resamples on average", used);
    gsl_rng_free(g);
}

/* The same seed gives the same result, bit for bit, on 1, 2 and 3 threads (the bootstrap's
 * run times aside), with and without weights, and the same bootstrap band. */
static void results_do_not_depend_on_the_thread_count(void)
{
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 41);
    enum { N = 500, M = 7 };
    double A[N], P[N], W[N];
    draw_sample(g, N, 3.9, 0.6, -2.1, 0.62, 0.2, A, P);
    for (int i = 0; i < N; i++)
        W[i] = 0.5 + gsl_rng_uniform(g);
    fc_fit_options o;
    fc_fit_options_default(&o);
    o.gof_resamples = 99;
    o.gof_stop = 5;
    o.bootstrap = 60;
    o.seed = 3;
    fc_error err = {{0}};
    static fc_fit_result r[3];
    const double om[M] = {0.0, 0.05, 0.1, 0.2, 0.4, 0.8, 2.0};
    double band[3][4 * M];
    for (int weighted = 0; weighted < 2; weighted++) {
        for (unsigned t = 1; t <= 3; t++) {
            o.threads = t;
            const double *w = weighted ? W : NULL;
            CHECK_OK(fc_fit_sample(N, A, P, w, &o, &r[t - 1], &err));
            for (size_t k = 0; k < r[t - 1].nsteps; k++)
                r[t - 1].steps[k].seconds = 0.0;
            CHECK_OK(fc_fit_bootstrap_curves(N, A, P, w, &o, 40, M, om, band[t - 1],
                                             band[t - 1] + M, band[t - 1] + 2 * M,
                                             band[t - 1] + 3 * M, &err));
        }
        for (int t = 1; t < 3; t++) {
            CHECK(memcmp(&r[0], &r[t], sizeof r[0]) == 0,
                  "%s fit on %d threads: the same bytes as on 1 (omega_opt_ci %.17g, %.17g; KS p "
                  "%.17g, %.17g)",
                  weighted ? "weighted" : "unweighted", t + 1, r[0].omega_opt_ci[0],
                  r[t].omega_opt_ci[0], r[0].area.ks_p, r[t].area.ks_p);
            CHECK(memcmp(band[0], band[t], sizeof band[0]) == 0,
                  "%s bootstrap band on %d threads: the same as on 1",
                  weighted ? "weighted" : "unweighted", t + 1);
        }
        CHECK(r[0].area.ks_resamples < 99 || r[0].shape.ks_resamples < 99 ||
                  r[0].area.ad_resamples < 99 || r[0].shape.ad_resamples < 99,
              "some p-value stopped early (%zu %zu %zu %zu)", r[0].area.ks_resamples,
              r[0].area.ad_resamples, r[0].shape.ks_resamples, r[0].shape.ad_resamples);
    }
    gsl_rng_free(g);
}

/* fc_fit_options.size: a size the library does not know is refused; a caller built with a
 * later header (a larger size) is served; the thread count is checked. */
static void options_of_unknown_size_are_refused(void)
{
    double x[5] = {1, 2, 3, 4, 6};
    fc_fit_options o;
    fc_fit_options_default(&o);
    CHECK(o.size == sizeof o && o.gof_stop == 20 && o.threads == 1, "defaults: size %zu", o.size);
    o.gof_resamples = 19;
    fc_lognormal_fit f;
    fc_error err = {{0}};
    o.size = 8;
    fc_status st = fc_fit_lognormal(5, x, NULL, &o, 1, &f, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "fc_fit_options.size 8"), "size 8: %s", err.msg);
    double A[5] = {1, 2, 3, 4, 6}, P[5] = {4, 6, 7, 8, 10};
    fc_fit_result *r = malloc(sizeof *r);
    CHECK(r != NULL, "memory");
    st = fc_fit_sample(5, A, P, NULL, &o, r, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "fc_fit_options.size"), "fit_sample, size 8: %s",
          err.msg);
    free(r);
    struct {
        fc_fit_options o;
        double later_field;
    } later;
    memset(&later, 0, sizeof later);
    fc_fit_options_default(&later.o);
    later.o.size = sizeof later;
    later.o.gof_resamples = 19;
    CHECK_OK(fc_fit_lognormal(5, x, NULL, &later.o, 1, &f, &err));
    fc_fit_options_default(&o);
    o.threads = 0;
    st = fc_fit_lognormal(5, x, NULL, &o, 1, &f, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "threads = 0"), "threads 0: %s", err.msg);
}

static void correlated_feed_with_r0_is_the_lognormal_feed(void)
{
    fc_feed *a = NULL, *b = NULL;
    fc_error err;
    fc_status s1 = fc_feed_lognormal(3.9, 0.6, -2.1, 0.62, NULL, &a, &err);
    fc_status s2 = fc_fit_feed_correlated(3.9, 0.6, -2.1, 0.62, 0.0, 48, NULL, &b, &err);
    CHECK(s1 == FC_OK && s2 == FC_OK, "feeds built (%s)", err.msg);
    fc_prediction pa, pb;
    CHECK_OK(fc_predict(a, NULL, &pa, &err));
    CHECK_OK(fc_predict(b, NULL, &pb, &err));
    CHECK_REL(pb.omega_opt, pa.omega_opt, 1e-9, "copula r = 0: omega_opt");
    CHECK_REL(pb.rho_free_max, pa.rho_free_max, 1e-9, "copula r = 0: rho_free_max");
    CHECK_REL(pb.rho_stick_max, pa.rho_stick_max, 1e-9, "copula r = 0: rho_stick_max");
    fc_feed_free(a);
    fc_feed_free(b);
    /* r != 0 against a large Monte Carlo sample of the same bivariate lognormal */
    enum { M = 400000 };
    double *A = malloc(M * sizeof *A), *P = malloc(M * sizeof *P);
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 5);
    draw_sample(g, M, 0.0, 0.6, -2.1, 0.62, 0.7, A, P);
    CHECK_OK(fc_feed_empirical(M, A, P, NULL, NULL, &a, &err));
    CHECK_OK(fc_fit_feed_correlated(0.0, 0.6, -2.1, 0.62, 0.7, 48, NULL, &b, &err));
    CHECK_OK(fc_predict(a, NULL, &pa, &err));
    CHECK_OK(fc_predict(b, NULL, &pb, &err));
    CHECK_REL(pb.rho_free_max, pa.rho_free_max, 2e-3, "copula r = 0.7 vs 4e5 draws: rho_free_max");
    CHECK_REL(pb.rho_stick_max, pa.rho_stick_max, 2e-3,
              "copula r = 0.7 vs 4e5 draws: rho_stick_max");
    fc_feed_free(a);
    fc_feed_free(b);
    gsl_rng_free(g);
    free(A);
    free(P);
}

static void sample_fit_recovers_parameters_and_flags_correlation(void)
{
    enum { N = 2000 };
    double *A = malloc(N * sizeof *A), *P = malloc(N * sizeof *P);
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 99);
    fc_fit_options o;
    fc_fit_options_default(&o);
    o.gof_resamples = 99;
    o.bootstrap = 60;
    fc_fit_result r, r2;
    fc_error err = {{0}};
    for (int corr = 0; corr < 2; corr++) {
        double rr = corr ? 0.6 : 0.0;
        draw_sample(g, N, 3.9, 0.6, -2.1, 0.62, rr, A, P);
        fc_status st = fc_fit_sample(N, A, P, NULL, &o, &r, &err);
        CHECK(st == FC_OK, "fit of %d particles (%s)", N, err.msg);
        CHECK(fabs(r.area.mu - 3.9) < 0.06 && fabs(r.area.sigma - 0.6) < 0.04 &&
                  fabs(r.shape.mu + 2.1) < 0.06 && fabs(r.shape.sigma - 0.62) < 0.04,
              "parameters recovered: %g %g %g %g", r.area.mu, r.area.sigma, r.shape.mu,
              r.shape.sigma);
        CHECK(fabs(r.pearson - rr) < 0.06, "pearson %g (true %g)", r.pearson, rr);
        if (corr)
            CHECK(r.correlated == 1 && r.pearson_p < 1e-6,
                  "correlation 0.6 flagged (p %g, spearman %g p %g)", r.pearson_p, r.spearman,
                  r.spearman_p);
        else
            CHECK(r.correlated == 0 && r.pearson_p > 1.0 - o.level && r.spearman_p > 1.0 - o.level,
                  "no correlation flagged for independent A and s (p %g, spearman %g p %g)",
                  r.pearson_p, r.spearman, r.spearman_p);
        /* the prediction of the model that generated the data lies near the empirical one */
        const fc_fit_prediction *model = corr ? &r.correlated_lognormal : &r.lognormal;
        CHECK(fabs(model->rho_free_max - r.empirical.rho_free_max) <
                  3 * (r.rho_free_max_ci[1] - r.rho_free_max_ci[0]),
              "model rho_free_max %g vs empirical %g (ci %g..%g)", model->rho_free_max,
              r.empirical.rho_free_max, r.rho_free_max_ci[0], r.rho_free_max_ci[1]);
        if (corr) {
            /* the independent model misses the correlation; the copula does not */
            double d_ind = fabs(r.lognormal.rho_free_max - r.empirical.rho_free_max);
            double d_cor = fabs(r.correlated_lognormal.rho_free_max - r.empirical.rho_free_max);
            CHECK(d_cor < 0.5 * d_ind && r.lognormal.rho_free_max > r.rho_free_max_ci[1],
                  "r = 0.6: correlated feed off by %g, independent by %g (ci to %g)", d_cor, d_ind,
                  r.rho_free_max_ci[1]);
        }
        CHECK(r.rho_free_max_ci[0] <= r.empirical.rho_free_max &&
                  r.empirical.rho_free_max <= r.rho_free_max_ci[1] &&
                  r.omega_opt_ci[0] < r.omega_opt_ci[1],
              "bootstrap interval brackets the estimate");
        CHECK(r.nsteps >= 2 && r.steps[r.nsteps - 1].resamples == 60 && r.steps[0].resamples == 25,
              "convergence record %zu rows", r.nsteps);
        CHECK(r.n_needed > 0 && (r.too_small == (r.n_needed > N)), "n_needed %zu", r.n_needed);
    }
    /* determinism */
    CHECK_OK(fc_fit_sample(N, A, P, NULL, &o, &r, &err));
    CHECK_OK(fc_fit_sample(N, A, P, NULL, &o, &r2, &err));
    for (size_t i = 0; i < r.nsteps; i++)
        r.steps[i].seconds = r2.steps[i].seconds = 0;
    CHECK(memcmp(&r, &r2, sizeof r) == 0, "same seed, same result");
    o.seed = 2;
    CHECK_OK(fc_fit_sample(N, A, P, NULL, &o, &r2, &err));
    CHECK(r.omega_opt_ci[0] != r2.omega_opt_ci[0], "another seed, another bootstrap");
    gsl_rng_free(g);
    free(A);
    free(P);
}

/* The pointwise band uses the same resamples as fc_fit_sample: per resample
 * rho_free(omega) <= rho_free_max and rho_stick(omega) <= rho_stick_max, so the band's
 * percentiles lie below those of the maxima; and it brackets the sample's own curve. */
static void bootstrap_curve_band_matches_the_sample_bootstrap(void)
{
    enum { N = 300, M = 5 };
    double A[N], P[N], w[N];
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 17);
    draw_sample(g, N, 3.9, 0.6, -2.1, 0.62, 0.0, A, P);
    for (int i = 0; i < N; i++)
        w[i] = 0.5 + gsl_rng_uniform(g);
    fc_fit_options o;
    fc_fit_options_default(&o);
    o.gof_resamples = 0;
    o.bootstrap = 100;
    for (int weighted = 0; weighted < 2; weighted++) {
        const double *wp = weighted ? w : NULL;
        fc_fit_result r;
        fc_error err = {{0}};
        fc_status st = fc_fit_sample(N, A, P, wp, &o, &r, &err);
        double om[M] = {0.05, r.empirical.omega_opt, 0.5, 2.0, 50.0};
        double flo[M], fhi[M], slo[M], shi[M];
        if (st == FC_OK)
            st = fc_fit_bootstrap_curves(N, A, P, wp, &o, 100, M, om, flo, fhi, slo, shi, &err);
        CHECK(st == FC_OK, "band (%s)", err.msg);
        CHECK(fhi[1] <= r.rho_free_max_ci[1] && flo[1] <= r.rho_free_max_ci[0] &&
                  fhi[1] > r.rho_free_max_ci[1] - 1e-3,
              "band at omega_opt [%.6f, %.6f] below the interval of the maximum [%.6f, %.6f]",
              flo[1], fhi[1], r.rho_free_max_ci[0], r.rho_free_max_ci[1]);
        CHECK(shi[4] <= r.rho_stick_max_ci[1] && slo[4] <= r.rho_stick_max_ci[0],
              "rho_stick band at omega 50 [%.6f, %.6f] below [%.6f, %.6f]", slo[4], shi[4],
              r.rho_stick_max_ci[0], r.rho_stick_max_ci[1]);
        fc_feed *f = NULL;
        fc_point pt[M];
        CHECK_OK(fc_feed_empirical(N, A, P, wp, NULL, &f, &err));
        CHECK_OK(fc_predict_curve(f, M, om, pt, &err));
        fc_feed_free(f);
        int inside = 1;
        for (int j = 0; j < M; j++)
            inside &= flo[j] <= pt[j].rho_free && pt[j].rho_free <= fhi[j] &&
                      slo[j] <= pt[j].rho_stick && pt[j].rho_stick <= shi[j];
        CHECK(inside, "band brackets the sample's curve (%s)", weighted ? "weighted" : "equal");
    }
    fc_error err;
    double om1 = 0.2, x[1];
    fc_status st = fc_fit_bootstrap_curves(N, A, P, NULL, &o, 1, 1, &om1, x, x, x, x, &err);
    CHECK(st == FC_EINVAL, "one resample refused: %s", err.msg);
    gsl_rng_free(g);
}

/* fc_fit_figures is the sample's feed predicted through the public calls; the figures'
 * bootstrap draws the resamples of fc_fit_sample (the same percentile intervals of the
 * three outputs, bit for bit), does not depend on the thread count, and its mean-area
 * column spreads as the standard error of the mean area. */
static void bootstrap_figures_match_the_sample_bootstrap(void)
{
    enum { N = 400, B = 120 };
    double A[N], P[N], w[N];
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 23);
    draw_sample(g, N, 3.9, 0.6, -2.1, 0.62, 0.0, A, P);
    for (int i = 0; i < N; i++)
        w[i] = 0.5 + gsl_rng_uniform(g);
    fc_fit_options o;
    fc_fit_options_default(&o);
    o.gof_resamples = 0;
    o.bootstrap = B;
    o.seed = 9;
    static double figs[3][B * FC_FIG_COUNT];
    double col[B];
    for (int weighted = 0; weighted < 2; weighted++) {
        const double *wp = weighted ? w : NULL;
        const char *what = weighted ? "weighted" : "equal weights";
        fc_error err = {{0}};
        fc_fit_result r;
        CHECK_OK(fc_fit_sample(N, A, P, wp, &o, &r, &err));
        double q[FC_FIG_COUNT];
        double omega = r.empirical.omega_opt;
        CHECK_OK(fc_fit_figures(N, A, P, wp, &o, omega, q, &err));
        fc_feed *f = NULL;
        fc_prediction pr;
        fc_point at;
        CHECK_OK(fc_feed_empirical(N, A, P, wp, NULL, &f, &err));
        CHECK_OK(fc_predict(f, NULL, &pr, &err));
        CHECK_OK(fc_predict_at(f, omega, &at, &err));
        double sw = 0, swa = 0;
        for (int i = 0; i < N; i++) {
            sw += wp ? wp[i] : 1.0;
            swa += (wp ? wp[i] : 1.0) * A[i];
        }
        CHECK(q[FC_FIG_OMEGA_OPT] == pr.omega_opt && q[FC_FIG_FREE_MAX] == pr.rho_free_max &&
                  q[FC_FIG_STICK_MAX] == pr.rho_stick_max &&
                  q[FC_FIG_NFREE_OPT] == pr.at_opt.n_free && q[FC_FIG_FREE_W] == at.rho_free &&
                  q[FC_FIG_NSTICK_W] == at.n_stick,
              "figures (%s) are the sample's prediction", what);
        CHECK(fabs(q[FC_FIG_MEAN_AREA] - swa / sw) <= 1e-12 * swa / sw,
              "mean area (%s) %.15g, the weighted mean %.15g", what, q[FC_FIG_MEAN_AREA], swa / sw);
        fc_feed_free(f);
        for (unsigned t = 1; t <= 3; t++) {
            o.threads = t;
            CHECK_OK(fc_fit_bootstrap_figures(N, A, P, wp, &o, B, omega, figs[t - 1], &err));
        }
        o.threads = 1;
        for (int t = 1; t < 3; t++)
            CHECK(memcmp(figs[0], figs[t], sizeof figs[0]) == 0,
                  "figures' bootstrap (%s) on %d threads: the same bytes as on 1", what, t + 1);
        const int key[3] = {FC_FIG_OMEGA_OPT, FC_FIG_FREE_MAX, FC_FIG_STICK_MAX};
        const double *ci[3] = {r.omega_opt_ci, r.rho_free_max_ci, r.rho_stick_max_ci};
        for (int k = 0; k < 3; k++) {
            for (int b = 0; b < B; b++)
                col[b] = figs[0][b * FC_FIG_COUNT + key[k]];
            gsl_sort(col, 1, B);
            double a = 1.0 - o.level; /* the quantiles as fit.h's percentile intervals */
            double lo = gsl_stats_quantile_from_sorted_data(col, 1, B, a / 2.0);
            double hi = gsl_stats_quantile_from_sorted_data(col, 1, B, 1.0 - a / 2.0);
            CHECK(lo == ci[k][0] && hi == ci[k][1],
                  "figure %d (%s): interval [%.17g, %.17g], fc_fit_sample's [%.17g, %.17g]", key[k],
                  what, lo, hi, ci[k][0], ci[k][1]);
        }
        /* every resample's rho_free at the sample's omega_opt is at most its own maximum */
        int below = 1;
        for (int b = 0; b < B; b++)
            below &= figs[0][b * FC_FIG_COUNT + FC_FIG_FREE_W] <=
                     figs[0][b * FC_FIG_COUNT + FC_FIG_FREE_MAX] * (1 + 1e-12);
        CHECK(below, "rho_free(omega) <= rho_free_max in every resample (%s)", what);
        if (!weighted) {
            /* sd of the resampled mean areas against s / sqrt(N): relative error of an sd
             * from 120 values about 1 / sqrt(240) = 6.5 %, so 25 % is four of them */
            double m = 0, v = 0, ma = swa / sw, va = 0;
            for (int b = 0; b < B; b++)
                m += figs[0][b * FC_FIG_COUNT + FC_FIG_MEAN_AREA] / B;
            for (int b = 0; b < B; b++) {
                double d = figs[0][b * FC_FIG_COUNT + FC_FIG_MEAN_AREA] - m;
                v += d * d / (B - 1);
            }
            for (int i = 0; i < N; i++)
                va += (A[i] - ma) * (A[i] - ma) / (N - 1);
            double se = sqrt(va / N);
            CHECK(fabs(sqrt(v) / se - 1) < 0.25 && fabs(m - ma) < 4 * se / sqrt(B) + 1e-9 * ma,
                  "resampled mean areas: mean %.4f sd %.4f against %.4f, se %.4f", m, sqrt(v), ma,
                  se);
        }
    }
    fc_error err = {{0}};
    double x[FC_FIG_COUNT];
    fc_status st = fc_fit_bootstrap_figures(N, A, P, NULL, &o, 0, 0.2, x, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "0 resamples"), "no resamples refused: %s", err.msg);
    double Abad[3] = {1, -2, 3};
    st = fc_fit_bootstrap_figures(3, Abad, P, NULL, &o, 5, 0.2, figs[0], &err);
    CHECK(st == FC_EINVAL, "a negative area refused: %s", err.msg);
    gsl_rng_free(g);
}

static void degenerate_samples_are_refused(void)
{
    fc_fit_result r;
    fc_error err;
    double circ = sqrt(4 * M_PI * 2.0);
    double A[4] = {2, 2, 2, 2}, P[4] = {1.2 * circ, 1.2 * circ, 1.2 * circ, 1.2 * circ};
    fc_status st = fc_fit_sample(1, A, P, NULL, NULL, &r, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "1 particle:"), "one particle: %s", err.msg);
    st = fc_fit_sample(4, A, P, NULL, NULL, &r, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "all 4 values are equal"), "identical: %s", err.msg);
    double A2[4] = {1, 2, 3, 4}, P2[4];
    for (int i = 0; i < 4; i++)
        P2[i] = sqrt(4 * M_PI * A2[i]);
    st = fc_fit_sample(4, A2, P2, NULL, NULL, &r, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "s = 1"), "circles: %s", err.msg);
    P2[0] *= 1.1;
    P2[1] *= 1.2;
    P2[2] *= 1.3;
    st = fc_fit_sample(4, A2, P2, NULL, NULL, &r, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "1 of 4 particles (the first is particle 4)"),
          "one circle: %s", err.msg);
    P2[3] *= 0.9;
    st = fc_fit_sample(4, A2, P2, NULL, NULL, &r, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "particle 4: hull perimeter"), "below circle: %s",
          err.msg);
    P2[3] *= 1.4 / 0.9;
    A2[2] = -1;
    st = fc_fit_sample(4, A2, P2, NULL, NULL, &r, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "particle 3: area -1"), "negative: %s", err.msg);
    A2[2] = NAN;
    st = fc_fit_sample(4, A2, P2, NULL, NULL, &r, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "particle 3: area nan"), "NaN: %s", err.msg);
    A2[2] = 3;
    double w0[4] = {0, 0, 0, 0};
    st = fc_fit_sample(4, A2, P2, w0, NULL, &r, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "every weight is 0"), "zero weights: %s", err.msg);
    double w1[4] = {1, 1e-9, 1e-9, 1e-9};
    st = fc_fit_sample(4, A2, P2, w1, NULL, &r, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "effective sample size"), "n_eff 1: %s", err.msg);
    double wn[4] = {1, 1, -1, 1};
    st = fc_fit_sample(4, A2, P2, wn, NULL, &r, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "weight -1"), "negative weight: %s", err.msg);
    fc_fit_options o;
    fc_fit_options_default(&o);
    o.level = 1.0;
    st = fc_fit_sample(4, A2, P2, NULL, &o, &r, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "level"), "level 1: %s", err.msg);
    /* the shape factors all equal while the areas differ */
    for (int i = 0; i < 4; i++)
        P2[i] = 1.3 * sqrt(4 * M_PI * A2[i]);
    st = fc_fit_sample(4, A2, P2, NULL, NULL, &r, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "shape factor s - 1: all 4 values are equal"),
          "equal shapes: %s", err.msg);
    /* three distinct particles: the smallest sample that fits */
    P2[0] *= 1.05;
    P2[1] *= 1.1;
    fc_fit_options_default(&o);
    o.gof_resamples = 19;
    o.bootstrap = 30;
    st = fc_fit_sample(3, A2, P2, NULL, &o, &r, &err);
    CHECK(st == FC_OK && isfinite(r.area.sigma_ci[1]) && isfinite(r.shape.mu_ci[0]) && r.too_small,
          "three particles fit, too small (%s), n_needed %zu", err.msg, r.n_needed);
    fc_feed *f = NULL;
    st = fc_fit_feed_correlated(0, 0.5, -2, 0.5, 1.5, 10, NULL, &f, &err);
    CHECK(st == FC_EINVAL && !f && strstr(err.msg, "correlation 1.5"), "r 1.5: %s", err.msg);
}

/* A larger false-alarm study (--slow). With B resamples, p = (1 + k) / (B + 1) < 0.05
 * needs k <= 8 of B = 199, so the exact null rate is 9 / 200 = 0.045 (0.095 at 0.10). */
static void gof_false_alarm_study(void)
{
    const int R = 3000;
    enum { N = 60 };
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 99);
    fc_fit_options o;
    fc_fit_options_default(&o);
    o.gof_resamples = 199;
    double x[N], w[N];
    for (int weighted = 0; weighted < 2; weighted++) {
        int k5 = 0, a5 = 0, k10 = 0, a10 = 0;
        for (int r = 0; r < R; r++) {
            for (int i = 0; i < N; i++) {
                x[i] = exp(gsl_ran_gaussian(g, 1.0));
                w[i] = 0.2 + 1.6 * gsl_rng_uniform(g);
            }
            o.seed = (unsigned long)r + 1;
            fc_lognormal_fit f;
            fc_error err;
            if (fc_fit_lognormal(N, x, weighted ? w : NULL, &o, 1, &f, &err) != FC_OK)
                continue;
            k5 += f.ks_p < 0.05;
            a5 += f.ad_p < 0.05;
            k10 += f.ks_p < 0.10;
            a10 += f.ad_p < 0.10;
        }
        const char *what = weighted ? "weighted" : "unweighted";
        printf("false alarms, %s, n = %d, %d samples, 199 resamples: at 0.05 KS %.4f AD %.4f "
               "(exact 0.045); at 0.10 KS %.4f AD %.4f (exact 0.095)\n",
               what, N, R, (double)k5 / R, (double)a5 / R, (double)k10 / R, (double)a10 / R);
        /* sd 0.0038 and 0.0054: bands of 3.5 sd */
        CHECK(fabs((double)k5 / R - 0.045) < 0.0133 && fabs((double)a5 / R - 0.045) < 0.0133,
              "%s false alarms at 0.05: KS %d, AD %d of %d", what, k5, a5, R);
        CHECK(fabs((double)k10 / R - 0.095) < 0.019 && fabs((double)a10 / R - 0.095) < 0.019,
              "%s false alarms at 0.10: KS %d, AD %d of %d", what, k10, a10, R);
    }
    gsl_rng_free(g);
}

/* Bootstrap percentile intervals of rho_free_max etc. cover the true value (the
 * prediction of the generating lognormal) at about the stated rate. */
static void bootstrap_intervals_cover(void)
{
    const int R = 200;
    enum { N = 400 };
    double A[N], P[N];
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 31);
    fc_feed *truth = NULL;
    fc_error err;
    fc_prediction pt;
    CHECK_OK(fc_feed_lognormal(3.9, 0.6, -2.1, 0.62, NULL, &truth, &err));
    CHECK_OK(fc_predict(truth, NULL, &pt, &err));
    fc_feed_free(truth);
    fc_fit_options o;
    fc_fit_options_default(&o);
    o.gof_resamples = 0;
    o.bootstrap = 200;
    int co = 0, cf = 0, cs = 0;
    for (int r = 0; r < R; r++) {
        draw_sample(g, N, 3.9, 0.6, -2.1, 0.62, 0.0, A, P);
        o.seed = (unsigned long)r + 1;
        fc_fit_result fr;
        if (fc_fit_sample(N, A, P, NULL, &o, &fr, &err) != FC_OK)
            continue;
        co += fr.omega_opt_ci[0] <= pt.omega_opt && pt.omega_opt <= fr.omega_opt_ci[1];
        cf += fr.rho_free_max_ci[0] <= pt.rho_free_max && pt.rho_free_max <= fr.rho_free_max_ci[1];
        cs += fr.rho_stick_max_ci[0] <= pt.rho_stick_max &&
              pt.rho_stick_max <= fr.rho_stick_max_ci[1];
    }
    printf("bootstrap coverage, n = %d, %d samples, 200 resamples: omega_opt %.3f, rho_free_max "
           "%.3f, rho_stick_max %.3f\n",
           N, R, (double)co / R, (double)cf / R, (double)cs / R);
    /* sd sqrt(0.95 0.05 / 200) = 0.015; percentile intervals run slightly narrow */
    CHECK(co > 0.88 * R && co < 0.99 * R, "omega_opt interval covers %d of %d", co, R);
    CHECK(cf > 0.88 * R && cf < 0.99 * R, "rho_free_max interval covers %d of %d", cf, R);
    CHECK(cs > 0.88 * R && cs < 0.99 * R, "rho_stick_max interval covers %d of %d", cs, R);
    gsl_rng_free(g);
}

int main(int argc, char **argv)
{
    gsl_set_error_handler_off();
    int slow = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--slow") == 0)
            slow = 1;
        if (strcmp(argv[i], "-v") == 0)
            fc_test_verbose = 1;
    }
    fit_statistics_match_textbook_formulas();
    intervals_cover_at_the_stated_rate();
    large_sample_has_finite_intervals();
    gof_false_alarm_rate_is_nominal();
    sequential_p_values_match_the_full_count();
    results_do_not_depend_on_the_thread_count();
    options_of_unknown_size_are_refused();
    correlated_feed_with_r0_is_the_lognormal_feed();
    sample_fit_recovers_parameters_and_flags_correlation();
    bootstrap_curve_band_matches_the_sample_bootstrap();
    bootstrap_figures_match_the_sample_bootstrap();
    degenerate_samples_are_refused();
    if (slow) {
        gof_false_alarm_study();
        bootstrap_intervals_cover();
    }
    return fc_test_summary("test_fit");
}

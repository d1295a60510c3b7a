/* The library never lets GSL call the error handler (issue: architecture). This test does
 * not call gsl_set_error_handler_off: it installs a handler that records every call, fits
 * samples whose sizes made GSL's chi-square inversion fail (50,001 particles, and sizes
 * 2321 and 3110, and 60,001), and checks each status and that the handler was never called.
 * GPL-3.0-or-later. */
#include "feedcov/fit.h"

#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "testutil.h"

static int handler_calls;
static char handler_reason[200];

static void record_handler(const char *reason, const char *file, int line, int gsl_errno)
{
    (void)file;
    (void)line;
    (void)gsl_errno;
    if (!handler_calls)
        snprintf(handler_reason, sizeof handler_reason, "%s", reason);
    handler_calls++;
}

/* ln A ~ N(3.9, 0.6^2), ln(s - 1) ~ N(-2.1, 0.62^2), independent. */
static void draw_sample(gsl_rng *g, size_t n, double *A, double *P)
{
    for (size_t i = 0; i < n; i++) {
        A[i] = exp(3.9 + 0.6 * gsl_ran_gaussian(g, 1.0));
        double s = 1.0 + exp(-2.1 + 0.62 * gsl_ran_gaussian(g, 1.0));
        P[i] = s * sqrt(4 * M_PI * A[i]);
    }
}

static void fit_without_handler_calls(size_t n, size_t gof, size_t boot)
{
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 5);
    double *A = malloc(n * sizeof *A), *P = malloc(n * sizeof *P);
    if (!g || !A || !P) {
        CHECK(0, "allocation for %zu particles", n);
        goto done;
    }
    draw_sample(g, n, A, P);
    fc_fit_options o;
    fc_fit_options_default(&o);
    o.gof_resamples = gof;
    o.bootstrap = boot;
    fc_fit_result r;
    fc_error err = {{0}};
    handler_calls = 0;
    fc_status st = fc_fit_sample(n, A, P, NULL, &o, &r, &err);
    CHECK(st == FC_OK, "fit of %zu particles: status %d (%s)", n, (int)st, err.msg);
    CHECK(handler_calls == 0, "fit of %zu particles: GSL error handler called %d times (%s)", n,
          handler_calls, handler_reason);
    if (st == FC_OK) {
        /* sigma's interval: about sigma (1 -+ 1.96 / sqrt(2 n)) */
        double s = r.area.sigma, h = 1.959964 * s / sqrt(2.0 * (double)n);
        CHECK(fabs(r.area.sigma_ci[0] - (s - h)) < 0.1 * h &&
                  fabs(r.area.sigma_ci[1] - (s + h)) < 0.1 * h,
              "n %zu: sigma %.6f in [%.6f, %.6f] (expected about +-%.6f)", n, s, r.area.sigma_ci[0],
              r.area.sigma_ci[1], h);
        double hm = 1.959964 * s / sqrt((double)n);
        CHECK(fabs(r.area.mu_ci[1] - r.area.mu - hm) < 0.01 * hm, "n %zu: mu's half-width %.6g", n,
              r.area.mu_ci[1] - r.area.mu);
    }
done:
    free(A);
    free(P);
    gsl_rng_free(g);
}

/* Below the degrees of freedom where the library uses them, GSL's chi-square and t
 * inversions converge (a sample of the grid the library's threshold was set on). */
static void gsl_quantiles_converge_below_threshold(void)
{
    const double ps[] = {1e-15, 1e-10, 1e-6, 1e-3, 0.005, 0.025, 0.05, 0.25, 0.5};
    int fails = 0;
    handler_calls = 0;
    for (double df = 2.0; df < 2000.0; df *= 1.01)
        for (size_t i = 0; i < sizeof ps / sizeof *ps; i++)
            for (int up = 0; up < 2; up++) {
                double p = up ? 1.0 - ps[i] : ps[i];
                fails += !isfinite(gsl_cdf_chisq_Pinv(p, df));
                fails += !isfinite(gsl_cdf_tdist_Pinv(p, df));
            }
    CHECK(handler_calls == 0 && fails == 0,
          "GSL quantiles below df 2000: %d handler calls, %d "
          "failures",
          handler_calls, fails);
}

/* The Gauss-Hermite rules the copula uses (2 to 200 nodes) are computed without error. */
static void hermite_rules_allocate(void)
{
    handler_calls = 0;
    int null = 0;
    for (size_t n = 2; n <= 200; n++) {
        gsl_integration_fixed_workspace *w =
            gsl_integration_fixed_alloc(gsl_integration_fixed_hermite, n, 0.0, 1.0, 0.0, 0.0);
        null += !w;
        gsl_integration_fixed_free(w);
    }
    CHECK(handler_calls == 0 && null == 0, "Gauss-Hermite 2..200 nodes: %d handler calls",
          handler_calls);
}

int main(int argc, char **argv)
{
    fc_test_verbose = argc > 1;
    (void)argv;
    gsl_set_error_handler(record_handler);
    fit_without_handler_calls(50001, 19, 20);
    fit_without_handler_calls(2321, 19, 20); /* df 2320: GSL fails at p = 0.975 */
    fit_without_handler_calls(3110, 0, 0);   /* df 3109: fails at p = 0.025 */
    fit_without_handler_calls(60001, 0, 0);
    gsl_quantiles_converge_below_threshold();
    hermite_rules_allocate();
    return fc_test_summary("test_gsl_handler");
}

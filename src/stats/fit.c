/* feedcov: lognormal fits and their intervals, the correlation, the three predictions and
 * the correlated lognormal feed; fc_fit_sample's steps in order (the goodness of fit is in
 * gof.c, the bootstrap in bootstrap.c). GPL-3.0-or-later. */
#include "feedcov/fit.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_sort.h>

#include "stats_impl.h"

/* The library never lets GSL call the caller's error handler (abort by default).
 * gsl_cdf_chisq_Pinv calls it when its Newton iteration fails to converge, which happens
 * from df = 2157 on (p = 0.975) and for most df above 5e4; gsl_cdf_tdist_Pinv can too.
 * Below FC_GSL_QUANTILE_DF neither was seen to fail on a dense grid of df (ratio 1.0007)
 * and p (1e-15 to 0.5 and their complements; tests/test_gsl_handler.c repeats a sample of
 * it), so GSL's values, and every output of earlier versions, are kept there; above it
 * the quantiles are computed here, without GSL's inversions. */
#define FC_GSL_QUANTILE_DF 2000.0
#define FC_GSL_QUANTILE_P 1e-15

/* ln(x^a e^-x / Gamma(a)) for a >= 1000, x > 0, without the cancellation of its three
 * large terms: with x = a (1 + t) and Stirling's series for ln Gamma(a) (the first omitted
 * term is below 1e-22), a (ln(1 + t) - t) + ln(a) / 2 - ln(2 pi) / 2 - series. */
static double gamma_log_prefactor(double a, double x)
{
    double t = (x - a) / a, r = 1.0 / a, r2 = r * r;
    double series = r * (1.0 / 12.0 - r2 * (1.0 / 360.0 - r2 * (1.0 / 1260.0 - r2 / 1680.0)));
    return a * (log1p(t) - t) + 0.5 * log(a) - 0.91893853320467274178 - series;
}

/* Regularized incomplete gamma P(a, x) (lower = 1) or Q(a, x) (lower = 0) for a >= 1000,
 * x > 0: the series for x < a + 1, Lentz's continued fraction otherwise. NaN if neither
 * converges in 100000 terms. */
static double gamma_inc_big(double a, double x, int lower)
{
    double lpre = gamma_log_prefactor(a, x);
    if (x < a + 1.0) {
        double term = 1.0 / a, sum = term;
        for (int n = 1; n < 100000; n++) {
            term *= x / (a + n);
            sum += term;
            if (term < sum * 1e-17) {
                double P = exp(lpre) * sum;
                return lower ? P : 1.0 - P;
            }
        }
        return NAN;
    }
    const double tiny = 1e-300;
    double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
    for (int i = 1; i < 100000; i++) {
        double an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        if (fabs(d) < tiny)
            d = tiny;
        c = b + an / c;
        if (fabs(c) < tiny)
            c = tiny;
        d = 1.0 / d;
        double del = d * c;
        h *= del;
        if (fabs(del - 1.0) < 1e-16) {
            double Q = exp(lpre) * h;
            return lower ? 1.0 - Q : Q;
        }
    }
    return NAN;
}

/* Quantile of chi-square with df >= FC_GSL_QUANTILE_DF degrees of freedom: Newton's
 * method on P (p < 1/2) or Q (p >= 1/2), to 1e-14, from the Wilson-Hilferty value
 *   df (1 - 2 / (9 df) + z_p sqrt(2 / (9 df)))^3;
 * NaN if it does not converge. */
static double chisq_quantile_big(double p, double df)
{
    double a = df / 2.0, z = gsl_cdf_ugaussian_Pinv(p), c = 2.0 / (9.0 * df);
    double b = 1.0 - c + z * sqrt(c);
    double x = df * b * b * b / 2.0; /* in units of the gamma(a, 1) variable */
    if (!(x > 0.0) || !isfinite(x))
        return NAN;
    int lower = p < 0.5;
    double target = lower ? p : 1.0 - p;
    for (int it = 0; it < 60; it++) {
        double F = gamma_inc_big(a, x, lower);
        if (!isfinite(F))
            return NAN;
        double pdf = exp(gamma_log_prefactor(a, x)) / x;
        if (!(pdf > 0.0))
            return NAN;
        double step = (lower ? target - F : F - target) / pdf;
        double xn = x + step;
        if (!(xn > 0.0))
            xn = x / 2.0;
        if (fabs(xn - x) <= 1e-14 * x)
            return 2.0 * xn;
        x = xn;
    }
    return NAN;
}

/* Quantile of chi-square with df degrees of freedom (NaN if it cannot be computed). */
static double chisq_quantile(double p, double df)
{
    if (df < FC_GSL_QUANTILE_DF && p >= FC_GSL_QUANTILE_P && p <= 1.0 - FC_GSL_QUANTILE_P)
        return gsl_cdf_chisq_Pinv(p, df);
    if (df < FC_GSL_QUANTILE_DF)
        return NAN;
    return chisq_quantile_big(p, df);
}

/* Quantile of Student's t with df degrees of freedom. Above FC_GSL_QUANTILE_DF, the
 * Cornish-Fisher expansion in 1/df to the fourth order (its first omitted term is below
 * 1e-11 relative there for |z| <= 6). */
static double t_quantile(double p, double df)
{
    if (df < FC_GSL_QUANTILE_DF && p >= FC_GSL_QUANTILE_P && p <= 1.0 - FC_GSL_QUANTILE_P)
        return gsl_cdf_tdist_Pinv(p, df);
    if (df < FC_GSL_QUANTILE_DF)
        return NAN;
    double z = gsl_cdf_ugaussian_Pinv(p), z2 = z * z;
    double g1 = z * (z2 + 1.0) / 4.0;
    double g2 = z * (3.0 + z2 * (16.0 + 5.0 * z2)) / 96.0;
    double g3 = z * (-15.0 + z2 * (17.0 + z2 * (19.0 + 3.0 * z2))) / 384.0;
    double g4 = z * (-945.0 + z2 * (-1920.0 + z2 * (1482.0 + z2 * (776.0 + 79.0 * z2)))) / 92160.0;
    double r = 1.0 / df;
    return z + r * (g1 + r * (g2 + r * (g3 + r * g4)));
}

fc_status fc_fit_lognormal(size_t n, const double *x, const double *w, const fc_fit_options *opt_in,
                           unsigned long stream, fc_lognormal_fit *out, fc_error *err)
{
    if (!x || !out)
        return fc_error_set(err, FC_EINVAL, "fc_fit_lognormal: NULL argument");
    fc_fit_options optv;
    fc_status st = fc_fit_options_take(opt_in, &optv, err);
    if (st != FC_OK)
        return st;
    const fc_fit_options *opt = &optv;
    memset(out, 0, sizeof *out);
    if (n < 3)
        return fc_error_set(err, FC_EINVAL, "%zu value%s: a lognormal fit needs at least 3", n,
                            n == 1 ? "" : "s");
    if ((double)n > FC_STREAM_MAX_N) /* the parametric bootstrap's shuffles */
        return fc_error_set(err, FC_ELIMIT, "%zu values: a lognormal fit takes at most 2^32", n);
    for (size_t i = 0; i < n; i++) {
        if (!(x[i] > 0.0) || !isfinite(x[i]))
            return fc_error_set(err, FC_EINVAL, "value %zu is %g: it must be finite and > 0", i + 1,
                                x[i]);
        if (w && !(w[i] >= 0.0 && w[i] <= 1e300)) /* as fc_feed_empirical's */
            return fc_error_set(err, FC_EINVAL, "weight %zu is %g: it must be in [0, 1e300]", i + 1,
                                w[i]);
    }
    double *y = malloc(n * sizeof *y);
    fc_zw *work = malloc(n * sizeof *work);
    if (!y || !work) {
        st = fc_error_set(err, FC_ENOMEM, "out of memory fitting %zu values", n);
        goto done;
    }
    for (size_t i = 0; i < n; i++)
        y[i] = log(x[i]);
    fc_wmoments m = fc_moments(n, y, w);
    if (!(m.sw > 0.0)) {
        st = fc_error_set(err, FC_EINVAL, "every weight is 0");
        goto done;
    }
    if (!(m.neff >= 3.0)) {
        st = fc_error_set(err, FC_EINVAL,
                          "effective sample size (sum w)^2 / sum w^2 = %.3g: a fit needs at "
                          "least 3",
                          m.neff);
        goto done;
    }
    /* No spread: every value equal (to rounding in the logarithm). */
    if (!(m.var > 0.0) || sqrt(m.var) <= 1e-12 * fmax(1.0, fabs(m.mean))) {
        st = fc_error_set(err, FC_EINVAL,
                          "all %zu values are equal (%.6g): a lognormal fit needs spread", n,
                          exp(m.mean));
        goto done;
    }
    fc_wmoments mm;
    fc_gof_fit_logs(n, y, w, m.sw, work, &mm, &out->ks, &out->ad, 0);
    out->mu = m.mean;
    out->sigma = sqrt(m.var);

    /* Intervals (exact for equal weights; n -> n_eff for weights):
     *   s^2 = sigma^2 n_eff / (n_eff - 1),
     *   mu in mean +- t_{1-a/2, n_eff-1} s / sqrt(n_eff),
     *   sigma^2 in [(n_eff-1) s^2 / chi2_{1-a/2}, (n_eff-1) s^2 / chi2_{a/2}]. */
    double a = 1.0 - opt->level, df = m.neff - 1.0;
    double s2 = m.var * m.neff / df;
    double t = t_quantile(1.0 - a / 2.0, df);
    double h = t * sqrt(s2 / m.neff);
    out->mu_ci[0] = m.mean - h;
    out->mu_ci[1] = m.mean + h;
    double chi_hi = chisq_quantile(1.0 - a / 2.0, df);
    double chi_lo = chisq_quantile(a / 2.0, df);
    out->sigma_ci[0] = sqrt(df * s2 / chi_hi);
    out->sigma_ci[1] = sqrt(df * s2 / chi_lo);
    if (!isfinite(out->sigma_ci[0]) || !isfinite(out->sigma_ci[1]) || !isfinite(h)) {
        st = fc_error_set(err, FC_ENUMERIC, "interval of the lognormal fit is not finite");
        goto done;
    }

    /* the parametric bootstrap of the statistics with estimated parameters */
    st = fc_gof_pvalues(n, w, m.sw, opt, stream, out, err);
done:
    free(y);
    free(work);
    if (st != FC_OK)
        memset(out, 0, sizeof *out);
    return st;
}

fc_status fc_fit_feed_correlated(double mu_a, double sigma_a, double mu_s, double sigma_s, double r,
                                 size_t nodes, const fc_feed_options *opt, fc_feed **out,
                                 fc_error *err)
{
    if (!out)
        return fc_error_set(err, FC_EINVAL, "fc_fit_feed_correlated: NULL out");
    *out = NULL;
    if (!isfinite(mu_a) || !isfinite(mu_s) || !(sigma_a >= 0 && sigma_a <= 8) ||
        !(sigma_s >= 0 && sigma_s <= 8))
        return fc_error_set(err, FC_EINVAL,
                            "correlated lognormal (%g, %g, %g, %g): means must be finite and "
                            "sigmas in [0, 8]",
                            mu_a, sigma_a, mu_s, sigma_s);
    if (!(r >= -1.0 && r <= 1.0))
        return fc_error_set(err, FC_EINVAL, "correlation %g is invalid: it must be in [-1, 1]", r);
    if (nodes < 2 || nodes > 200)
        return fc_error_set(err, FC_EINVAL, "%zu Gauss-Hermite nodes: give 2 to 200", nodes);
    /* Gauss-Hermite for weight exp(-x^2): z = sqrt(2) x, weight / sqrt(pi). */
    gsl_integration_fixed_workspace *gh =
        gsl_integration_fixed_alloc(gsl_integration_fixed_hermite, nodes, 0.0, 1.0, 0.0, 0.0);
    size_t m = nodes * nodes;
    double *A = malloc(m * sizeof *A), *P = malloc(m * sizeof *P), *W = malloc(m * sizeof *W);
    fc_status st = FC_OK;
    if (!gh || !A || !P || !W) {
        st = fc_error_set(err, FC_ENOMEM, "out of memory for %zu quadrature nodes", m);
    } else {
        const double *x = gsl_integration_fixed_nodes(gh);
        const double *wt = gsl_integration_fixed_weights(gh);
        double q = sqrt(fmax(0.0, 1.0 - r * r));
        size_t k = 0;
        for (size_t i = 0; i < nodes; i++)
            for (size_t j = 0; j < nodes; j++, k++) {
                double z1 = M_SQRT2 * x[i], z2 = M_SQRT2 * x[j];
                double la = mu_a + sigma_a * z1;
                double ls = mu_s + sigma_s * (r * z1 + q * z2);
                /* shift the log area: the coverage does not depend on the size scale, and
                 * this keeps large mu_a from overflowing */
                A[k] = exp(la - mu_a);
                P[k] = (1.0 + exp(ls)) * sqrt(4.0 * M_PI * A[k]);
                W[k] = wt[i] * wt[j] / M_PI;
            }
        st = fc_feed_empirical(m, A, P, W, opt, out, err);
    }
    gsl_integration_fixed_free(gh);
    free(A);
    free(P);
    free(W);
    return st;
}

static fc_status predict3(const fc_feed *f, const fc_predict_options *po, fc_fit_prediction *out,
                          fc_error *err)
{
    fc_prediction pr;
    fc_status st = fc_predict(f, po, &pr, err);
    if (st == FC_OK) {
        out->omega_opt = pr.omega_opt;
        out->rho_free_max = pr.rho_free_max;
        out->rho_stick_max = pr.rho_stick_max;
    }
    return st;
}

/* Average ranks (1-based, mid-ranks for ties) of v into rank; idx is workspace. */
static void mid_ranks(size_t n, const double *v, size_t *idx, double *rank)
{
    gsl_sort_index(idx, v, 1, n);
    size_t i = 0;
    while (i < n) {
        size_t j = i;
        while (j + 1 < n && v[idx[j + 1]] == v[idx[i]])
            j++;
        double rk = 0.5 * (double)(i + j) + 1.0;
        for (size_t k = i; k <= j; k++)
            rank[idx[k]] = rk;
        i = j + 1;
    }
}

/* Weighted Pearson correlation. */
static double wpearson(size_t n, const double *x, const double *y, const double *w)
{
    fc_wmoments mx = fc_moments(n, x, w), my = fc_moments(n, y, w);
    double c = 0;
    for (size_t i = 0; i < n; i++)
        c += (w ? w[i] : 1.0) * (x[i] - mx.mean) * (y[i] - my.mean);
    c /= mx.sw;
    double r = c / sqrt(mx.var * my.var);
    return fmax(-1.0, fmin(1.0, r));
}

/* Two-sided p of a correlation r from t = r sqrt(df / (1 - r^2)), t_df. */
static double corr_p(double r, double df)
{
    if (!(df > 0.0))
        return 1.0;
    if (fabs(r) >= 1.0)
        return 0.0;
    double t = fabs(r) * sqrt(df / (1.0 - r * r));
    return 2.0 * gsl_cdf_tdist_Q(t, df);
}

/* Validates the particles and takes the logarithms: la = ln A, sm1 = s - 1, ls = ln(s - 1). */
static fc_status sample_logs(size_t n, const double *area, const double *hull_perimeter,
                             const double *weight, double circle_tol, double *sm1, double *la,
                             double *ls, fc_error *err)
{
    size_t circles = 0, first_circle = 0;
    for (size_t i = 0; i < n; i++) {
        double A = area[i], P = hull_perimeter[i];
        if (!(A > 0.0) || !isfinite(A))
            return fc_error_set(err, FC_EINVAL, "particle %zu: area %g must be finite and > 0",
                                i + 1, A);
        if (!isfinite(P) || !(P > 0.0))
            return fc_error_set(err, FC_EINVAL,
                                "particle %zu: hull perimeter %g must be finite and > 0", i + 1, P);
        if (weight && !(weight[i] >= 0.0 && weight[i] <= 1e300)) /* as fc_feed_empirical's */
            return fc_error_set(err, FC_EINVAL, "particle %zu: weight %g must be in [0, 1e300]",
                                i + 1, weight[i]);
        double circ = sqrt(4.0 * M_PI * A);
        double s = P / circ;
        if (s < 1.0 - circle_tol)
            return fc_error_set(err, FC_EINVAL,
                                "particle %zu: hull perimeter %.17g is below that of a circle of "
                                "area %.17g (%.17g)",
                                i + 1, P, A, circ);
        sm1[i] = s - 1.0;
        if (!(sm1[i] > circle_tol)) {
            if (!circles++)
                first_circle = i;
        }
        la[i] = log(A);
    }
    if (circles)
        return fc_error_set(err, FC_EINVAL,
                            "%zu of %zu particles (the first is particle %zu) have shape factor "
                            "s = 1 (a circle): ln(s - 1) is undefined, so s - 1 cannot be "
                            "lognormal",
                            circles, n, first_circle + 1);
    for (size_t i = 0; i < n; i++)
        ls[i] = log(sm1[i]);
    return FC_OK;
}

/* fc_fit_lognormal of x on stream, its message prefixed with what was fitted. */
static fc_status fit_one(size_t n, const double *x, const double *weight, const fc_fit_options *opt,
                         unsigned long stream, const char *what, fc_lognormal_fit *out,
                         fc_error *err)
{
    fc_status st = fc_fit_lognormal(n, x, weight, opt, stream, out, err);
    if (st != FC_OK) {
        char msg[FC_ERROR_MAX];
        snprintf(msg, sizeof msg, "%s", err ? err->msg : "");
        st = fc_error_set(err, st, "%s: %s", what, msg);
    }
    return st;
}

/* Pearson and Spearman correlation of la and ls and their p-values; idx, ra, rs are
 * workspaces of n. */
static void correlation(size_t n, const double *la, const double *ls, const double *weight,
                        double neff, double level, size_t *idx, double *ra, double *rs,
                        fc_fit_result *out)
{
    out->pearson = wpearson(n, la, ls, weight);
    out->pearson_p = corr_p(out->pearson, neff - 2.0);
    mid_ranks(n, la, idx, ra);
    mid_ranks(n, ls, idx, rs);
    out->spearman = wpearson(n, ra, rs, NULL);
    out->spearman_p = corr_p(out->spearman, (double)n - 2.0);
    out->correlated = out->pearson_p < 1.0 - level || out->spearman_p < 1.0 - level;
}

/* The empirical, independent lognormal and correlated lognormal predictions. */
static fc_status three_predictions(size_t n, const double *area, const double *hull_perimeter,
                                   const double *weight, const fc_fit_options *opt,
                                   fc_fit_result *out, fc_error *err)
{
    fc_feed *feed = NULL;
    fc_status st = fc_feed_empirical(n, area, hull_perimeter, weight, &opt->feed, &feed, err);
    if (st == FC_OK)
        st = predict3(feed, &opt->predict, &out->empirical, err);
    fc_feed_free(feed);
    feed = NULL;
    if (st != FC_OK)
        return st;
    st = fc_feed_lognormal(out->area.mu, out->area.sigma, out->shape.mu, out->shape.sigma,
                           &opt->feed, &feed, err);
    if (st == FC_OK)
        st = predict3(feed, &opt->predict, &out->lognormal, err);
    fc_feed_free(feed);
    feed = NULL;
    if (st != FC_OK)
        return st;
    st = fc_fit_feed_correlated(out->area.mu, out->area.sigma, out->shape.mu, out->shape.sigma,
                                out->pearson, opt->copula_nodes, &opt->feed, &feed, err);
    if (st == FC_OK)
        st = predict3(feed, &opt->predict, &out->correlated_lognormal, err);
    fc_feed_free(feed);
    return st;
}

fc_status fc_fit_sample(size_t n, const double *area, const double *hull_perimeter,
                        const double *weight, const fc_fit_options *opt_in, fc_fit_result *out,
                        fc_error *err)
{
    if (!area || !hull_perimeter || !out)
        return fc_error_set(err, FC_EINVAL, "fc_fit_sample: NULL argument");
    fc_fit_options optv;
    fc_status st = fc_fit_options_take(opt_in, &optv, err);
    if (st != FC_OK)
        return st;
    const fc_fit_options *opt = &optv;
    memset(out, 0, sizeof *out);
    if (n < 3)
        return fc_error_set(err, FC_EINVAL,
                            "%zu particle%s: fitting a distribution needs at least 3", n,
                            n == 1 ? "" : "s");
    double *sm1 = malloc(n * sizeof *sm1);
    double *la = malloc(n * sizeof *la), *ls = malloc(n * sizeof *ls);
    double *ra = malloc(n * sizeof *ra), *rs = malloc(n * sizeof *rs);
    size_t *idx = malloc(n * sizeof *idx);
    if (!sm1 || !la || !ls || !ra || !rs || !idx)
        st = fc_error_set(err, FC_ENOMEM, "out of memory for %zu particles", n);
    if (st == FC_OK)
        st = sample_logs(n, area, hull_perimeter, weight, opt->feed.circle_tol, sm1, la, ls, err);
    out->n = n;
    out->weighted = weight != NULL;
    out->level = opt->level;
    if (st == FC_OK)
        st = fit_one(n, area, weight, opt, 1, "area", &out->area, err);
    if (st == FC_OK)
        st = fit_one(n, sm1, weight, opt, 2, "shape factor s - 1", &out->shape, err);
    if (st == FC_OK) {
        /* the weights are valid now (the fits checked them) */
        out->n_eff = fc_moments(n, la, weight).neff;
        correlation(n, la, ls, weight, out->n_eff, opt->level, idx, ra, rs, out);
        st = three_predictions(n, area, hull_perimeter, weight, opt, out, err);
    }
    if (st == FC_OK) /* bootstrap of the empirical prediction */
        st = fc_fit_bootstrap_prediction(n, area, hull_perimeter, weight, opt, out, err);
    free(sm1);
    free(la);
    free(ls);
    free(ra);
    free(rs);
    free(idx);
    if (st != FC_OK)
        memset(out, 0, sizeof *out);
    return st;
}

/* feedcov fit: lognormal fits of a particle sample, their uncertainty, goodness of fit
 * and the prediction's bootstrap intervals. GPL-3.0-or-later. */
#define _GNU_SOURCE
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "cli.h"
#include "json_out.h"
#include "outputs.h"
#include "smallsample.h"
#include "feedcov/feed.h"
#include "feedcov/fit.h"
#include "feedcov/io.h"
#include "feedcov/predict.h"
#include "plot.h"

static const char *CMD = "fit";

static void usage(FILE *fp)
{
    fputs("Usage: feedcov fit PARTICLES.csv [OPTIONS]\n"
          "\n"
          "Fits lognormal distributions to the particle area A and to s - 1, s = P / sqrt(4 pi A)\n"
          "the shape factor of the convex hull (Wen, Lohlefink, Rem 2021, sect. 2.4), says how\n"
          "well they fit and how far the coverage predicted from them can be trusted.\n"
          "PARTICLES.csv has columns area and hull_perimeter (any consistent unit) and an\n"
          "optional weight (e.g. edge-correction weights); other columns are ignored (the\n"
          "output of feedcov measure). '-' is standard input.\n"
          "\n"
          "Reports: maximum-likelihood mu and sigma of ln A and ln(s - 1) with confidence\n"
          "intervals (t and chi-square; with weights, n -> n_eff = (sum w)^2 / sum w^2);\n"
          "Kolmogorov-Smirnov and Anderson-Darling p-values valid for estimated parameters\n"
          "(parametric bootstrap); Pearson and Spearman correlation of ln A and ln(s - 1);\n"
          "omega_opt, rho_free_max, rho_stick_max from the empirical sample, the fitted\n"
          "independent lognormals and the lognormals with the measured correlation\n"
          "(Gaussian copula); bootstrap intervals of the empirical prediction and how they\n"
          "settle as the resamples grow; the particle count the stated precision needs.\n"
          "\n"
          "Options:\n"
          "  --bootstrap N       particle resamples for the prediction intervals (default 200,\n"
          "                      at least 20)\n"
          "  --gof-resamples N   most parametric resamples for the KS and AD p-values\n"
          "                      (default 999, at least 19)\n"
          "  --gof-stop H        stop a p-value's resampling at the H-th resampled statistic\n"
          "                      at or above the observed one, p = H / resamples (Besag &\n"
          "                      Clifford; default 20); 0: always all --gof-resamples\n"
          "  --seed S            seed of the random streams (default 1); same seed, same output\n"
          "                      (but for the run times)\n"
          "  --level L           confidence level of every interval (default 0.95)\n"
          "  --precision P       wanted relative half-width of the prediction intervals\n"
          "                      (default 0.01); a wider one prints a warning with the\n"
          "                      particle count needed\n"
          "  --threads N         threads for the resamples (default: all cores); the output\n"
          "                      does not depend on it\n"
          "  --plots DIR         write area, shape and coverage plots (PNG and SVG) into DIR\n"
          "  --json              one JSON object on standard output instead of a table; it is\n"
          "                      also a feed for feedcov predict --feed\n"
          "  -o, --output FILE   write to FILE (whole or not at all) instead of stdout\n"
          "  -h, --help          this help\n"
          "\n"
          "Exit codes: 0 success, 2 usage, 3 invalid value (too few particles, no spread,\n"
          "s = 1), 4 unreadable input, 5 malformed input, 6 output not written, 7 numerical\n"
          "failure, 9 plots not in this build.\n",
          fp);
}

enum {
    OPT_BOOT = 1000,
    OPT_GOF,
    OPT_GOF_STOP,
    OPT_THREADS,
    OPT_SEED,
    OPT_LEVEL,
    OPT_PRECISION,
    OPT_PLOTS,
    OPT_JSON
};

unsigned fc_cli_fit_threads(unsigned long long requested)
{
    if (requested == 0) {
        long c = sysconf(_SC_NPROCESSORS_ONLN);
        requested = c > 0 ? (unsigned long long)c : 1;
    }
    return requested > 1024 ? 1024u : (unsigned)requested;
}

typedef struct fit_args {
    const char *input, *output, *plots;
    int json;
    fc_fit_options fo;
} fit_args;

/* The statistics' options: -1, or an exit code. */
static int parse_stats(int c, const char *arg, fc_fit_options *fo)
{
    unsigned long long v;
    switch (c) {
    case OPT_BOOT:
        if (!fc_cli_parse_size(CMD, "--bootstrap", arg, 1000000, &v))
            return FC_EXIT_USAGE;
        if (v < 20) {
            fc_cli_errorf(CMD, "--bootstrap: %llu resamples: give at least 20", v);
            return FC_EXIT_INVALID;
        }
        fo->bootstrap = (size_t)v;
        return -1;
    case OPT_GOF:
        if (!fc_cli_parse_size(CMD, "--gof-resamples", arg, 1000000, &v))
            return FC_EXIT_USAGE;
        if (v < 19) {
            fc_cli_errorf(CMD, "--gof-resamples: %llu resamples: give at least 19", v);
            return FC_EXIT_INVALID;
        }
        fo->gof_resamples = (size_t)v;
        return -1;
    case OPT_GOF_STOP:
        if (!fc_cli_parse_size(CMD, "--gof-stop", arg, 1000000, &v))
            return FC_EXIT_USAGE;
        fo->gof_stop = (size_t)v;
        return -1;
    case OPT_THREADS:
        if (!fc_cli_parse_size(CMD, "--threads", arg, 1024, &v))
            return FC_EXIT_USAGE;
        if (v < 1) {
            fc_cli_errorf(CMD, "--threads: 0 threads: give 1 to 1024");
            return FC_EXIT_INVALID;
        }
        fo->threads = (unsigned)v;
        return -1;
    case OPT_SEED:
        if (!fc_cli_parse_size(CMD, "--seed", arg, 0xFFFFFFFFull, &v))
            return FC_EXIT_USAGE;
        fo->seed = (unsigned long)v;
        return -1;
    case OPT_LEVEL:
        if (!fc_cli_parse_double(CMD, "--level", arg, &fo->level))
            return FC_EXIT_USAGE;
        if (!(fo->level >= 0.5 && fo->level < 1.0)) {
            fc_cli_errorf(CMD, "--level: %g is invalid: give a level in [0.5, 1)", fo->level);
            return FC_EXIT_INVALID;
        }
        return -1;
    case OPT_PRECISION:
        if (!fc_cli_parse_double(CMD, "--precision", arg, &fo->precision))
            return FC_EXIT_USAGE;
        if (!(fo->precision > 0.0 && fo->precision < 1.0)) {
            fc_cli_errorf(CMD,
                          "--precision: %g is invalid: give a relative half-width in "
                          "(0, 1)",
                          fo->precision);
            return FC_EXIT_INVALID;
        }
        return -1;
    default:
        return FC_EXIT_INTERNAL;
    }
}

static int parse_args(int argc, char **argv, fit_args *a)
{
    static const struct option longopts[] = {{"bootstrap", required_argument, NULL, OPT_BOOT},
                                             {"gof-resamples", required_argument, NULL, OPT_GOF},
                                             {"gof-stop", required_argument, NULL, OPT_GOF_STOP},
                                             {"threads", required_argument, NULL, OPT_THREADS},
                                             {"seed", required_argument, NULL, OPT_SEED},
                                             {"level", required_argument, NULL, OPT_LEVEL},
                                             {"precision", required_argument, NULL, OPT_PRECISION},
                                             {"plots", required_argument, NULL, OPT_PLOTS},
                                             {"json", no_argument, NULL, OPT_JSON},
                                             {"output", required_argument, NULL, 'o'},
                                             {"help", no_argument, NULL, 'h'},
                                             {NULL, 0, NULL, 0}};
    memset(a, 0, sizeof *a);
    fc_fit_options_default(&a->fo);
    a->fo.threads = fc_cli_fit_threads(0);
    opterr = 0;
    optind = 1;
    int c, rc;
    while ((c = getopt_long(argc, argv, ":ho:", longopts, NULL)) != -1) {
        switch (c) {
        case 'h':
            usage(stdout);
            return FC_EXIT_OK;
        case 'o':
            a->output = optarg;
            break;
        case OPT_PLOTS:
            a->plots = optarg;
            break;
        case OPT_JSON:
            a->json = 1;
            break;
        case ':':
            fc_cli_errorf(CMD, "option %s needs a value (see feedcov fit --help)",
                          argv[optind - 1]);
            return FC_EXIT_USAGE;
        case '?':
            fc_cli_bad_option(CMD, longopts, argv[optind - 1]);
            return FC_EXIT_USAGE;
        default:
            if ((rc = parse_stats(c, optarg, &a->fo)) >= 0)
                return rc;
        }
    }
    if (optind >= argc) {
        fc_cli_errorf(CMD, "no particle table given (see feedcov fit --help)");
        return FC_EXIT_USAGE;
    }
    a->input = argv[optind++];
    if (optind < argc) {
        fc_cli_errorf(CMD, "unexpected argument '%s' (see feedcov fit --help)", argv[optind]);
        return FC_EXIT_USAGE;
    }
    if (a->plots && !fc_plot_available()) {
        fc_cli_errorf(CMD, "--plots: plots are not in this build (PLplot with the pngcairo and "
                           "svg devices was not found)");
        return FC_EXIT_UNSUPPORTED;
    }
    return -1;
}

static cJSON *diff_json(const fc_fit_prediction *p, const fc_fit_prediction *e)
{
    fc_fit_prediction d = {p->omega_opt - e->omega_opt, p->rho_free_max - e->rho_free_max,
                           p->rho_stick_max - e->rho_stick_max};
    return fc_json_prediction(&d);
}

/* Every number in the tree is finite (a NaN would not be valid JSON). */
static int all_finite(const cJSON *j)
{
    if (cJSON_IsNumber(j) && !isfinite(j->valuedouble))
        return 0;
    for (const cJSON *c = j->child; c; c = c->next)
        if (!all_finite(c))
            return 0;
    return 1;
}

/* Warnings, one line each, into buf[k] (at most 4). */
static size_t warnings(const fc_fit_result *r, const fc_fit_options *fo, char buf[4][400])
{
    size_t k = 0;
    double a = 1.0 - r->level;
    if (r->too_small)
        snprintf(buf[k++], sizeof buf[0],
                 "%zu particles give the prediction to +-%.2g %% (relative half-width of the "
                 "%g %% bootstrap interval); +-%.2g %% needs about %zu particles",
                 r->n, 100.0 * r->rel_half_width, 100.0 * r->level, 100.0 * fo->precision,
                 r->n_needed);
    if (r->area.ks_p < a || r->area.ad_p < a)
        snprintf(buf[k++], sizeof buf[0],
                 "the area is not lognormal at the %g level (KS p = %.3g, AD p = %.3g): "
                 "prefer the empirical prediction",
                 a, r->area.ks_p, r->area.ad_p);
    if (r->shape.ks_p < a || r->shape.ad_p < a)
        snprintf(buf[k++], sizeof buf[0],
                 "s - 1 is not lognormal at the %g level (KS p = %.3g, AD p = %.3g): prefer "
                 "the empirical prediction",
                 a, r->shape.ks_p, r->shape.ad_p);
    if (r->correlated)
        snprintf(buf[k++], sizeof buf[0],
                 "ln A and ln(s - 1) are correlated (Pearson r = %.3f, p = %.2g; Spearman %.3f, "
                 "p = %.2g): the independent-lognormal rho_free_max differs from the "
                 "correlated one by %+.3g %%",
                 r->pearson, r->pearson_p, r->spearman, r->spearman_p,
                 100.0 * (r->lognormal.rho_free_max / r->correlated_lognormal.rho_free_max - 1.0));
    return k;
}

static cJSON *result_json(const char *input, const fc_fit_result *r, const fc_fit_options *fo)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "name", input);
    cJSON_AddStringToObject(root, "source", "feedcov fit");
    cJSON_AddNumberToObject(root, "n", (double)r->n);
    cJSON_AddNumberToObject(root, "n_eff", r->n_eff);
    cJSON_AddBoolToObject(root, "weighted", r->weighted);
    cJSON_AddNumberToObject(root, "level", r->level);
    cJSON_AddItemToObject(root, "area", fc_json_lognormal_fit(&r->area, "A"));
    cJSON_AddItemToObject(root, "shape", fc_json_lognormal_fit(&r->shape, "s - 1"));
    cJSON *c = cJSON_AddObjectToObject(root, "correlation");
    cJSON_AddStringToObject(c, "of", "ln A, ln(s - 1)");
    cJSON_AddNumberToObject(c, "pearson", r->pearson);
    cJSON_AddNumberToObject(c, "pearson_p", r->pearson_p);
    cJSON_AddNumberToObject(c, "spearman", r->spearman);
    cJSON_AddNumberToObject(c, "spearman_p", r->spearman_p);
    cJSON_AddBoolToObject(c, "correlated", r->correlated);
    cJSON *p = cJSON_AddObjectToObject(root, "predictions");
    cJSON_AddItemToObject(p, "empirical", fc_json_prediction(&r->empirical));
    cJSON_AddItemToObject(p, "lognormal", fc_json_prediction(&r->lognormal));
    cJSON_AddItemToObject(p, "correlated_lognormal", fc_json_prediction(&r->correlated_lognormal));
    cJSON_AddItemToObject(p, "lognormal_minus_empirical", diff_json(&r->lognormal, &r->empirical));
    cJSON_AddItemToObject(p, "correlated_lognormal_minus_empirical",
                          diff_json(&r->correlated_lognormal, &r->empirical));
    cJSON_AddItemToObject(root, "omega_opt_ci", fc_json_pair(r->omega_opt_ci));
    cJSON_AddItemToObject(root, "rho_free_max_ci", fc_json_pair(r->rho_free_max_ci));
    cJSON_AddItemToObject(root, "rho_stick_max_ci", fc_json_pair(r->rho_stick_max_ci));
    cJSON *b = cJSON_AddObjectToObject(root, "bootstrap");
    cJSON_AddNumberToObject(b, "resamples", (double)r->resamples);
    cJSON_AddNumberToObject(b, "gof_resamples", (double)fo->gof_resamples);
    cJSON_AddNumberToObject(b, "gof_stop", (double)fo->gof_stop);
    cJSON_AddNumberToObject(b, "seed", (double)fo->seed);
    cJSON *steps = cJSON_AddArrayToObject(b, "steps");
    for (size_t i = 0; i < r->nsteps; i++) {
        const fc_fit_step *s = &r->steps[i];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddNumberToObject(o, "resamples", (double)s->resamples);
        cJSON_AddNumberToObject(o, "seconds", s->seconds);
        cJSON_AddItemToObject(o, "omega_opt_ci", fc_json_pair(s->omega_opt_ci));
        cJSON_AddItemToObject(o, "rho_free_max_ci", fc_json_pair(s->rho_free_max_ci));
        cJSON_AddItemToObject(o, "rho_stick_max_ci", fc_json_pair(s->rho_stick_max_ci));
        cJSON_AddItemToArray(steps, o);
    }
    cJSON *ss = cJSON_AddObjectToObject(root, "sample_size");
    cJSON_AddNumberToObject(ss, "precision", fo->precision);
    cJSON_AddNumberToObject(ss, "rel_half_width", r->rel_half_width);
    cJSON_AddNumberToObject(ss, "n_needed", (double)r->n_needed);
    cJSON_AddBoolToObject(ss, "too_small", r->too_small);
    char w[4][400];
    size_t nw = warnings(r, fo, w);
    cJSON *wa = cJSON_AddArrayToObject(root, "warnings");
    for (size_t i = 0; i < nw; i++)
        cJSON_AddItemToArray(wa, cJSON_CreateString(w[i]));
    return root;
}

static void print_fit(FILE *fp, const char *name, const fc_lognormal_fit *f)
{
    fprintf(fp, "  %-8s %9.4f [%9.4f, %9.4f] %8.4f [%7.4f, %7.4f] %7.4f %6.3f %7.4f %6.3f\n", name,
            f->mu, f->mu_ci[0], f->mu_ci[1], f->sigma, f->sigma_ci[0], f->sigma_ci[1], f->ks,
            f->ks_p, f->ad, f->ad_p);
}

static void print_pred(FILE *fp, const char *name, const fc_fit_prediction *p,
                       const fc_fit_prediction *e)
{
    fprintf(fp, "  %-22s %9.4f %9.4f %9.4f", name, 100 * p->omega_opt, 100 * p->rho_free_max,
            100 * p->rho_stick_max);
    if (e)
        fprintf(fp, "   %+8.4f %+8.4f %+8.4f", 100 * (p->omega_opt - e->omega_opt),
                100 * (p->rho_free_max - e->rho_free_max),
                100 * (p->rho_stick_max - e->rho_stick_max));
    fputc('\n', fp);
}

static void print_table(FILE *fp, const char *input, const fc_fit_result *r,
                        const fc_fit_options *fo)
{
    double L = 100.0 * r->level;
    fprintf(fp, "particles: %zu from %s%s", r->n, input, r->weighted ? ", weighted" : "");
    if (r->weighted)
        fprintf(fp, " (effective sample size %.1f)", r->n_eff);
    fprintf(fp, "\n\nlognormal fits, ln x ~ N(mu, sigma^2); %g %% intervals; p-values from ", L);
    if (fo->gof_stop)
        fprintf(fp,
                "up to %zu parametric resamples, each stopped at %zu exceedances\n  "
                "(resamples taken: A KS %zu, AD %zu; s - 1 KS %zu, AD %zu)\n",
                fo->gof_resamples, fo->gof_stop, r->area.ks_resamples, r->area.ad_resamples,
                r->shape.ks_resamples, r->shape.ad_resamples);
    else
        fprintf(fp, "%zu parametric resamples\n", fo->gof_resamples);
    fprintf(fp, "  %-8s %9s %23s %8s %17s %7s %6s %7s %6s\n", "x", "mu", "interval", "sigma",
            "interval", "KS", "p", "AD", "p");
    print_fit(fp, "A", &r->area);
    print_fit(fp, "s - 1", &r->shape);
    fprintf(fp,
            "\ncorrelation of ln A and ln(s - 1): Pearson %.4f (p = %.3g), Spearman %.4f (p = "
            "%.3g)%s\n",
            r->pearson, r->pearson_p, r->spearman, r->spearman_p,
            r->correlated ? ": correlated" : ": no evidence of correlation");
    fprintf(fp, "\npredictions (%%)            omega_opt rho_free_max rho_stick_max   minus "
                "empirical\n");
    print_pred(fp, "empirical sample", &r->empirical, NULL);
    print_pred(fp, "lognormal, independent", &r->lognormal, &r->empirical);
    print_pred(fp, "lognormal, correlated", &r->correlated_lognormal, &r->empirical);
    fprintf(fp, "  %-22s [%.4f, %.4f] [%.4f, %.4f] [%.4f, %.4f]\n", "bootstrap interval",
            100 * r->omega_opt_ci[0], 100 * r->omega_opt_ci[1], 100 * r->rho_free_max_ci[0],
            100 * r->rho_free_max_ci[1], 100 * r->rho_stick_max_ci[0],
            100 * r->rho_stick_max_ci[1]);
    fprintf(fp, "\nbootstrap intervals (%g %%, percentile) as the resamples grow\n", L);
    fprintf(fp, "  %9s %9s %21s %21s %21s\n", "resamples", "cpu s", "omega_opt %", "rho_free_max %",
            "rho_stick_max %");
    for (size_t i = 0; i < r->nsteps; i++) {
        const fc_fit_step *s = &r->steps[i];
        fprintf(fp, "  %9zu %9.3f   [%7.4f, %7.4f]   [%7.4f, %7.4f]   [%7.4f, %7.4f]\n",
                s->resamples, s->seconds, 100 * s->omega_opt_ci[0], 100 * s->omega_opt_ci[1],
                100 * s->rho_free_max_ci[0], 100 * s->rho_free_max_ci[1],
                100 * s->rho_stick_max_ci[0], 100 * s->rho_stick_max_ci[1]);
    }
    char w[4][400];
    size_t nw = warnings(r, fo, w);
    if (nw)
        fputc('\n', fp);
    for (size_t i = 0; i < nw; i++)
        fprintf(fp, "warning: %s\n", w[i]);
}

/* The plots: histograms of A and s with their fits, and the coverage curves. */
/* The area and shape-factor histograms with their fitted densities, as dir/area and
 * dir/shape. 0, or an exit code. */
static int plot_histograms(const char *dir, size_t n, const double *area, const double *perim,
                           const double *weight, const fc_fit_result *r)
{
    size_t len = strlen(dir) + 32;
    char *base = malloc(len);
    double *s = malloc(n * sizeof *s);
    if (!base || !s) {
        free(base);
        free(s);
        fc_cli_errorf(CMD, "out of memory for the plots");
        return FC_EXIT_INTERNAL;
    }
    for (size_t i = 0; i < n; i++)
        s[i] = perim[i] / sqrt(4.0 * M_PI * area[i]);
    char label[2][128];
    snprintf(label[0], sizeof label[0], "A ~ LN(%.3f, %.3f)", r->area.mu, r->area.sigma);
    fc_plot_hist ha = {area,
                       weight,
                       n,
                       0.0,
                       r->area.mu,
                       r->area.sigma,
                       "particle area A (unit of the table)",
                       "Area distribution (cf. Fig. 5)",
                       label[0]};
    snprintf(label[1], sizeof label[1], "s - 1 ~ LN(%.3f, %.3f)", r->shape.mu, r->shape.sigma);
    fc_plot_hist hs = {s,
                       weight,
                       n,
                       1.0,
                       r->shape.mu,
                       r->shape.sigma,
                       "shape factor s = P / sqrt(4#gpA)",
                       "Shape factor distribution (cf. Fig. 6)",
                       label[1]};
    char msg[512];
    int rc = FC_EXIT_OK;
    snprintf(base, len, "%s/area", dir);
    if (!fc_plot_histogram(base, &ha, msg, sizeof msg)) {
        rc = FC_EXIT_WRITE;
    } else {
        snprintf(base, len, "%s/shape", dir);
        if (!fc_plot_histogram(base, &hs, msg, sizeof msg))
            rc = FC_EXIT_WRITE;
    }
    if (rc)
        fc_cli_errorf(CMD, "--plots: %s", msg);
    free(base);
    free(s);
    return rc;
}

enum { NC = 3, NP = 201 }; /* the coverage plot: curves, points per curve */

/* The free and sticking coverage curves at the np omegas om of the empirical feed, the
 * independent and the correlated lognormal fit into cf and cs (NC x np each). */
static fc_status coverage_curves(size_t n, const double *area, const double *perim,
                                 const double *weight, const fc_fit_result *r,
                                 const fc_fit_options *fo, const double *om, double *cf, double *cs,
                                 fc_error *err)
{
    fc_feed *feeds[NC] = {NULL, NULL, NULL};
    fc_point *pt = malloc(NP * sizeof *pt);
    if (!pt)
        return fc_error_set(err, FC_ENOMEM, "out of memory for the plots");
    fc_status st = fc_feed_empirical(n, area, perim, weight, &fo->feed, &feeds[0], err);
    if (st == FC_OK)
        st = fc_feed_lognormal(r->area.mu, r->area.sigma, r->shape.mu, r->shape.sigma, &fo->feed,
                               &feeds[1], err);
    if (st == FC_OK)
        st = fc_fit_feed_correlated(r->area.mu, r->area.sigma, r->shape.mu, r->shape.sigma,
                                    r->pearson, fo->copula_nodes, &fo->feed, &feeds[2], err);
    for (size_t k = 0; k < NC && st == FC_OK; k++) {
        st = fc_predict_curve(feeds[k], NP, om, pt, err);
        for (size_t i = 0; i < NP && st == FC_OK; i++) {
            cf[k * NP + i] = pt[i].rho_free;
            cs[k * NP + i] = pt[i].rho_stick;
        }
    }
    for (size_t k = 0; k < NC; k++)
        fc_feed_free(feeds[k]);
    free(pt);
    return st;
}

/* The coverage plot (dir/coverage): the three curves, the empirical one's pointwise
 * bootstrap band (the fit's first resamples) and the optimum with its intervals. 0, or an
 * exit code. */
static int plot_coverage(const char *dir, size_t n, const double *area, const double *perim,
                         const double *weight, const fc_fit_result *r, const fc_fit_options *fo)
{
    size_t len = strlen(dir) + 32;
    char *base = malloc(len);
    double *om = malloc(NP * sizeof *om), *cf = malloc(NC * NP * sizeof *cf),
           *cs = malloc(NC * NP * sizeof *cs), *band = malloc(4 * NP * sizeof *band);
    int rc = FC_EXIT_OK;
    fc_error err = {{0}};
    if (!base || !om || !cf || !cs || !band) {
        fc_cli_errorf(CMD, "out of memory for the plots");
        rc = FC_EXIT_INTERNAL;
        goto done;
    }
    double wmax = fmax(1.0, 5.0 * r->empirical.omega_opt);
    for (size_t i = 0; i < NP; i++)
        om[i] = wmax * (double)i / (NP - 1);
    fc_status st = coverage_curves(n, area, perim, weight, r, fo, om, cf, cs, &err);
    size_t nb = r->resamples < 1000 ? r->resamples : 1000;
    int has_band = nb >= 2;
    if (st == FC_OK && has_band)
        st = fc_fit_bootstrap_curves(n, area, perim, weight, fo, nb, NP, om, band, band + NP,
                                     band + 2 * NP, band + 3 * NP, &err);
    if (st != FC_OK) {
        rc = fc_cli_fail(CMD, st, &err);
        goto done;
    }
    fc_plot_curve curves[NC] = {
        {om, cf, cs, NP, "empirical sample", has_band ? band : NULL, has_band ? band + NP : NULL,
         has_band ? band + 2 * NP : NULL, has_band ? band + 3 * NP : NULL},
        {om, cf + NP, cs + NP, NP, "lognormal fit, independent", NULL, NULL, NULL, NULL},
        {om, cf + 2 * NP, cs + 2 * NP, NP, "lognormal fit, correlated", NULL, NULL, NULL, NULL},
    };
    fc_plot_optimum o = {
        r->empirical.omega_opt,     {r->omega_opt_ci[0], r->omega_opt_ci[1]},
        r->empirical.rho_free_max,  {r->rho_free_max_ci[0], r->rho_free_max_ci[1]},
        r->empirical.rho_stick_max, {r->rho_stick_max_ci[0], r->rho_stick_max_ci[1]}};
    char title[200], msg[512];
    snprintf(title, sizeof title,
             "#gr#dfree#u and #gr#dstick#u (cf. Figs 7-10), %zu particles, %g%% bootstrap", n,
             100.0 * r->level);
    snprintf(base, len, "%s/coverage", dir);
    if (!fc_plot_coverage(base, curves, NC, &o, title, msg, sizeof msg)) {
        fc_cli_errorf(CMD, "--plots: %s", msg);
        rc = FC_EXIT_WRITE;
    }
done:
    free(base);
    free(om);
    free(cf);
    free(cs);
    free(band);
    return rc;
}

int fc_cli_fit_plots(const char *dir, size_t n, const double *area, const double *perim,
                     const double *weight, const fc_fit_result *r, const fc_fit_options *fo)
{
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        fc_cli_errorf(CMD, "--plots: cannot create directory %s: %s", dir, strerror(errno));
        return FC_EXIT_WRITE;
    }
    int rc = plot_histograms(dir, n, area, perim, weight, r);
    return rc ? rc : plot_coverage(dir, n, area, perim, weight, r, fo);
}

/* Outputs that would overwrite each other or the table, refused before any work. 0, or an
 * exit code. */
static int check_outputs(const fit_args *a)
{
    fc_cli_paths ps = {0}; /* no output over another or over the table */
    fc_cli_paths_add(&ps, a->output ? "-o" : "the results", a->output ? a->output : "-", 0, 0);
    static const char *const plots[] = {"area.png",  "area.svg",     "shape.png",
                                        "shape.svg", "coverage.png", "coverage.svg"};
    for (size_t i = 0; a->plots && i < sizeof plots / sizeof plots[0]; i++)
        fc_cli_paths_add_in(&ps, "--plots", a->plots, plots[i], NULL);
    fc_cli_paths_add(&ps, NULL, a->input, 0, 1);
    return fc_cli_paths_check(CMD, &ps);
}

/* The table or the JSON (with the warning of a small sample) into -o or standard output,
 * whole or not at all. 0, or an exit code. */
static int write_result(const fit_args *a, const char *name, const fc_fit_result *r, cJSON *root,
                        const char *bnote)
{
    fc_cli_out out;
    if (!fc_cli_out_open(&out, CMD, a->output))
        return FC_EXIT_WRITE;
    if (a->json) {
        char *text = cJSON_Print(root);
        if (!text) {
            fc_cli_out_abort(&out);
            fc_cli_errorf(CMD, "out of memory formatting the output");
            return FC_EXIT_INTERNAL;
        }
        fputs(text, out.fp);
        fputc('\n', out.fp);
        free(text);
    } else {
        print_table(out.fp, name, r, &a->fo);
        if (bnote[0])
            fprintf(out.fp, "%swarning: %s\n",
                    cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(root, "warnings")) > 1
                        ? ""
                        : "\n",
                    bnote);
    }
    return fc_cli_out_commit(&out, CMD) ? FC_EXIT_OK : FC_EXIT_WRITE;
}

int fc_cmd_fit(int argc, char **argv)
{
    fit_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    if ((rc = check_outputs(&a)) != 0)
        return rc;
    fc_error err = {{0}};
    double *col[3] = {NULL, NULL, NULL};
    size_t n = 0;
    const char *name = strcmp(a.input, "-") == 0 ? "standard input" : a.input;
    fc_status st = fc_particles_read(a.input, NULL, col, &n, &err);
    if (st != FC_OK)
        return fc_cli_fail(CMD, st, &err);
    fc_fit_result *r = malloc(sizeof *r);
    cJSON *root = NULL;
    if (!r) {
        st = fc_error_set(&err, FC_ENOMEM, "out of memory");
    } else {
        st = fc_fit_sample(n, col[0], col[1], col[2], &a.fo, r, &err);
        if (st != FC_OK) {
            char m[FC_ERROR_MAX];
            snprintf(m, sizeof m, "%s", err.msg);
            fc_error_set(&err, st, "%s: %s", name, m);
        }
    }
    if (st != FC_OK) {
        rc = fc_cli_fail(CMD, st, &err);
        goto done;
    }
    char bnote[300] = ""; /* too few particles for the bootstrap intervals: said, in the output */
    if (a.fo.bootstrap &&
        fc_boot_too_small(n, col[0], col[1], col[2], a.fo.level, bnote, sizeof bnote))
        fc_cli_errorf(CMD, "warning: %s", bnote);
    root = result_json(name, r, &a.fo);
    if (root && bnote[0])
        cJSON_AddItemToArray(cJSON_GetObjectItemCaseSensitive(root, "warnings"),
                             cJSON_CreateString(bnote));
    if (!root || !all_finite(root)) {
        fc_cli_errorf(CMD, root ? "a result is not finite (please report this)"
                                : "out of memory formatting the output");
        rc = root ? FC_EXIT_NUMERIC : FC_EXIT_INTERNAL;
        goto done;
    }
    if (a.plots)
        rc = fc_cli_fit_plots(a.plots, n, col[0], col[1], col[2], r, &a.fo);
    if (rc == FC_EXIT_OK)
        rc = write_result(&a, name, r, root, bnote);
done:
    cJSON_Delete(root);
    for (int i = 0; i < 3; i++)
        free(col[i]);
    free(r);
    return rc;
}

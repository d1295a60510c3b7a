/* feedcov compare: batches side by side, from the report folders of feedcov analyze.
 * GPL-3.0-or-later. */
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
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include "batch.h"
#include "cli.h"
#include "outputs.h"
#include "smallsample.h"
#include "feedcov/feed.h"
#include "feedcov/io.h"
#include "feedcov/ksample.h"
#include "feedcov/predict.h"
#include "feedcov/version.h"
#include "plot.h"
#include "report_html.h"

static const char *CMD = "compare";

static void usage(FILE *fp)
{
    fputs("Usage: feedcov compare OUTDIR_A OUTDIR_B [OUTDIR...] -o OUTDIR [OPTIONS]\n"
          "\n"
          "Compares batches analysed by feedcov analyze (each OUTDIR_* its report folder):\n"
          "counts, fits, omega_opt, rho_free_max, rho_stick_max and free mass rate side by\n"
          "side with bootstrap intervals, each batch's difference from the first with its\n"
          "interval, two-sample Kolmogorov-Smirnov and k-sample Anderson-Darling tests on\n"
          "the particle area and shape factor (permutation p-values), the rho(omega) curves\n"
          "overlaid, and one plain-language line per batch. OUTDIR gets compare.json,\n"
          "compare.html and plots/, whole or not at all.\n"
          "\n"
          "Options:\n"
          "  -o, --output OUTDIR   the comparison folder (must not exist, unless --force)\n"
          "  --bootstrap N         particle resamples per batch (default 200)\n"
          "  --permutations N      permutations for the test p-values (default 999)\n"
          "  --seed S              seed (default 1)\n"
          "  --level L             confidence level (default 0.95)\n"
          "  --force               replace an existing OUTDIR\n"
          "  --no-plots            leave out the plots\n"
          "  -q, --quiet           no message on success\n"
          "  -h, --help            this help\n"
          "\n"
          "Exit codes: 0 success, 2 usage, 3 invalid value, 4 a batch folder or its files\n"
          "cannot be read, 5 malformed summary.json or particles.csv, 6 output not written.\n",
          fp);
}

enum { OPT_BOOT = 1000, OPT_PERM, OPT_SEED, OPT_LEVEL, OPT_FORCE, OPT_NO_PLOTS };

typedef struct batch {
    const char *dir;
    size_t n;
    double *area, *perim, *weight, *s; /* s: shape factor */
    cJSON *summary;
    double omega; /* the point omega of the figures */
    double val[Q_COUNT];
    double *qs;                 /* bootstrap */
    double density, plane_rate; /* from the summary's capacity, 0 if absent */
} batch;

static void batch_free(batch *b)
{
    free(b->area);
    free(b->perim);
    free(b->weight);
    free(b->s);
    free(b->qs);
    cJSON_Delete(b->summary);
}

static double jnum(const cJSON *o, const char *k)
{
    const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, k);
    return cJSON_IsNumber(it) ? it->valuedouble : NAN;
}

static int load_batch(batch *b, const char *dir)
{
    memset(b, 0, sizeof *b);
    b->dir = dir;
    char *p = fc_batch_join(dir, "summary.json");
    FILE *fp = p ? fopen(p, "rb") : NULL;
    if (!fp) {
        fc_cli_errorf(CMD, "%s: cannot read summary.json: %s (is it a feedcov analyze folder?)",
                      dir, strerror(errno));
        free(p);
        return FC_EXIT_READ;
    }
    char *text = NULL;
    size_t cap = 0;
    FILE *mem = open_memstream(&text, &cap);
    char buf[65536];
    size_t got;
    while (mem && (got = fread(buf, 1, sizeof buf, fp)) > 0)
        fwrite(buf, 1, got, mem);
    fclose(fp);
    if (mem)
        fclose(mem);
    b->summary = text ? cJSON_Parse(text) : NULL;
    free(text);
    if (!b->summary) {
        fc_cli_errorf(CMD, "%s: not valid JSON (not a feedcov analyze summary)", p);
        free(p);
        return FC_EXIT_FORMAT;
    }
    if (!cJSON_IsNumber(cJSON_GetObjectItemCaseSensitive(b->summary, "omega_opt"))) {
        fc_cli_errorf(CMD, "%s: not a feedcov analyze summary (no omega_opt)", p);
        free(p);
        return FC_EXIT_FORMAT;
    }
    free(p);
    const cJSON *w = cJSON_GetObjectItemCaseSensitive(b->summary, "at_omega");
    b->omega = w ? jnum(w, "omega") : 0.5;
    const cJSON *capj = cJSON_GetObjectItemCaseSensitive(b->summary, "capacity");
    b->density = jnum(capj, "areal_density_kg_per_m2");
    b->plane_rate = jnum(capj, "plane_rate_m2_per_s");
    p = fc_batch_join(dir, "particles.csv");
    fc_csv_column spec[3] = {
        {"area", 1, 0.0, 1}, {"hull_perimeter", 1, 0.0, 1}, {"weight", 0, 0.0, 0}};
    double *col[3];
    fc_error err = {{0}};
    fc_status st = p ? fc_csv_read(p, 3, spec, NULL, col, &b->n, &err) : FC_ENOMEM;
    free(p);
    if (st != FC_OK)
        return fc_cli_fail(CMD, st, &err);
    b->area = col[0];
    b->perim = col[1];
    b->weight = col[2];
    b->s = malloc(b->n * sizeof *b->s);
    if (!b->s) {
        fc_cli_errorf(CMD, "out of memory");
        return FC_EXIT_INTERNAL;
    }
    for (size_t i = 0; i < b->n; i++)
        b->s[i] = b->perim[i] / sqrt(4.0 * M_PI * b->area[i]);
    return 0;
}

/* ---- two-sample and k-sample tests with permutation p-values (the library's) ---- */

typedef struct tests {
    double ks_p[16]; /* batch i against the first (0 for i = 0) */
    double ks[16];
    double ad, ad_p; /* k-sample */
} tests;

static int run_tests(batch *B, int nb, int use_shape, size_t perms, fc_stream *rng, tests *out)
{
    size_t n[16];
    const double *x[16];
    for (int i = 0; i < nb; i++) {
        n[i] = B[i].n;
        x[i] = use_shape ? B[i].s : B[i].area;
    }
    return fc_ksample_tests((size_t)nb, n, x, perms, rng, out->ks, out->ks_p, &out->ad, &out->ad_p,
                            NULL) == FC_OK;
}

/* ---- differences from the first batch ---- */

/* Percentile interval of batch i's figure k minus the first batch's, resample b of one
 * paired with resample b of the other (independent resamples of independent batches). */
static void diff_ci(const double *qi, const double *q0, size_t B, int k, double level, double *work,
                    double ci[2])
{
    for (size_t b = 0; b < B; b++)
        work[b] = qi[b * Q_COUNT + (size_t)k] - q0[b * Q_COUNT + (size_t)k];
    gsl_sort(work, 1, B);
    ci[0] = gsl_stats_quantile_from_sorted_data(work, 1, B, 0.5 * (1 - level));
    ci[1] = gsl_stats_quantile_from_sorted_data(work, 1, B, 0.5 * (1 + level));
}

int fc_cmd_compare(int argc, char **argv)
{
    static const struct option longopts[] = {{"bootstrap", required_argument, NULL, OPT_BOOT},
                                             {"permutations", required_argument, NULL, OPT_PERM},
                                             {"seed", required_argument, NULL, OPT_SEED},
                                             {"level", required_argument, NULL, OPT_LEVEL},
                                             {"force", no_argument, NULL, OPT_FORCE},
                                             {"no-plots", no_argument, NULL, OPT_NO_PLOTS},
                                             {"output", required_argument, NULL, 'o'},
                                             {"quiet", no_argument, NULL, 'q'},
                                             {"help", no_argument, NULL, 'h'},
                                             {NULL, 0, NULL, 0}};
    const char *outdir = NULL;
    unsigned long long boots = 200, perms = 999, seed = 1;
    double level = 0.95;
    int force = 0, no_plots = 0, quiet = 0, c;
    opterr = 0;
    optind = 1;
    while ((c = getopt_long(argc, argv, ":ho:q", longopts, NULL)) != -1) {
        switch (c) {
        case 'h':
            usage(stdout);
            return FC_EXIT_OK;
        case 'o':
            outdir = optarg;
            break;
        case 'q':
            quiet = 1;
            break;
        case OPT_BOOT:
            if (!fc_cli_parse_size(CMD, "--bootstrap", optarg, 100000, &boots))
                return FC_EXIT_USAGE;
            if (boots < 20) {
                fc_cli_errorf(CMD, "--bootstrap: %llu resamples: give at least 20", boots);
                return FC_EXIT_INVALID;
            }
            break;
        case OPT_PERM:
            if (!fc_cli_parse_size(CMD, "--permutations", optarg, 1000000, &perms))
                return FC_EXIT_USAGE;
            if (perms < 19) {
                fc_cli_errorf(CMD, "--permutations: %llu: give at least 19", perms);
                return FC_EXIT_INVALID;
            }
            break;
        case OPT_SEED:
            if (!fc_cli_parse_size(CMD, "--seed", optarg, 4294967295ull, &seed))
                return FC_EXIT_USAGE;
            break;
        case OPT_LEVEL:
            if (!fc_cli_parse_double(CMD, "--level", optarg, &level))
                return FC_EXIT_USAGE;
            if (!(level > 0.5 && level < 1)) {
                fc_cli_errorf(CMD, "--level: %g is outside (0.5, 1)", level);
                return FC_EXIT_INVALID;
            }
            break;
        case OPT_FORCE:
            force = 1;
            break;
        case OPT_NO_PLOTS:
            no_plots = 1;
            break;
        case ':':
            fc_cli_errorf(CMD, "option %s needs a value (see feedcov compare --help)",
                          argv[optind - 1]);
            return FC_EXIT_USAGE;
        default:
            fc_cli_bad_option(CMD, longopts, argv[optind - 1]);
            return FC_EXIT_USAGE;
        }
    }
    int nb = argc - optind;
    if (nb < 2) {
        fc_cli_errorf(CMD, "give at least two report folders of feedcov analyze");
        return FC_EXIT_USAGE;
    }
    if (nb > 16) {
        fc_cli_errorf(CMD, "%d batches: at most 16", nb);
        return FC_EXIT_LIMIT;
    }
    if (!outdir) {
        fc_cli_errorf(CMD, "no output folder: give -o OUTDIR");
        return FC_EXIT_USAGE;
    }
    fc_cli_paths ps = {0}; /* the folder must not replace an input report */
    fc_cli_paths_add(&ps, "-o", outdir, 1, 0);
    for (int i = optind; i < argc; i++)
        fc_cli_paths_add(&ps, NULL, argv[i], 1, 1);
    int prc = fc_cli_paths_check(CMD, &ps);
    if (prc != 0)
        return prc;
    struct stat sb;
    if (stat(outdir, &sb) == 0 && !force) {
        fc_cli_errorf(CMD, "%s already exists: give another -o or --force to replace it", outdir);
        return FC_EXIT_WRITE;
    }
    batch B[16];
    int loaded = 0, rc = 0;
    for (; loaded < nb && rc == 0; loaded++)
        rc = load_batch(&B[loaded], argv[optind + loaded]);
    char *tmp = NULL;
    int tmp_slot = -1;
    cJSON *root = NULL;
    double *work = malloc((size_t)boots * sizeof *work);
    fc_stream *rng = NULL;
    if (rc != 0)
        goto done;
    if (!work || fc_stream_new((unsigned long)seed, &rng, NULL) != FC_OK ||
        asprintf(&tmp, "%s.tmp.%ld", outdir, (long)getpid()) < 0) {
        fc_cli_errorf(CMD, "out of memory");
        rc = FC_EXIT_INTERNAL;
        goto done;
    }
    if ((tmp_slot = fc_batch_tmpdir(CMD, tmp, outdir, "folder")) < 0) {
        free(tmp);
        tmp = NULL;
        rc = FC_EXIT_WRITE;
        goto done;
    }
    /* Figures and bootstrap of every batch (independent resamples, one seed each). */
    fc_error err = {{0}};
    for (int i = 0; i < nb; i++) {
        fc_status st = fc_batch_quantities(B[i].n, B[i].area, B[i].perim, B[i].weight, B[i].omega,
                                           B[i].val, &err);
        if (st == FC_OK)
            st = fc_batch_bootstrap(B[i].n, B[i].area, B[i].perim, B[i].weight, B[i].omega,
                                    (size_t)boots, (unsigned long)seed + 1000u * (unsigned)i,
                                    &B[i].qs, &err);
        if (st != FC_OK) {
            fc_cli_errorf(CMD, "%s: %s", B[i].dir, err.msg);
            rc = fc_cli_exit_code(st);
            goto done;
        }
    }
    tests ta, ts;
    if (!run_tests(B, nb, 0, (size_t)perms, rng, &ta) ||
        !run_tests(B, nb, 1, (size_t)perms, rng, &ts)) {
        fc_cli_errorf(CMD, "out of memory for the tests");
        rc = FC_EXIT_INTERNAL;
        goto done;
    }
    /* compare.json */
    root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "feedcov_version", fc_version());
    cJSON_AddNumberToObject(root, "level", level);
    cJSON_AddNumberToObject(root, "bootstrap", (double)boots);
    cJSON_AddNumberToObject(root, "permutations", (double)perms);
    cJSON_AddNumberToObject(root, "seed", (double)seed);
    cJSON *arr = cJSON_AddArrayToObject(root, "batches");
    const int keys[3] = {Q_OMEGA_OPT, Q_FREE_MAX, Q_STICK_MAX};
    const char *names[3] = {"omega_opt", "rho_free_max", "rho_stick_max"};
    char verdict[16][400];
    for (int i = 0; i < nb; i++) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "dir", B[i].dir);
        cJSON_AddNumberToObject(o, "n_particles", (double)B[i].n);
        char bnote[300]; /* too few particles for this batch's intervals */
        if (fc_boot_too_small(B[i].n, B[i].area, B[i].perim, B[i].weight, level, bnote,
                              sizeof bnote)) {
            cJSON_AddStringToObject(o, "interval_warning", bnote);
            if (!quiet)
                fc_cli_errorf(CMD, "warning: %s: %s", B[i].dir, bnote);
        }
        const cJSON *fit = cJSON_GetObjectItemCaseSensitive(B[i].summary, "fit");
        if (fit) {
            cJSON *f = cJSON_AddObjectToObject(o, "fit");
            cJSON_AddItemToObject(
                f, "area", cJSON_Duplicate(cJSON_GetObjectItemCaseSensitive(fit, "area"), 1));
            cJSON_AddItemToObject(
                f, "shape", cJSON_Duplicate(cJSON_GetObjectItemCaseSensitive(fit, "shape"), 1));
        }
        /* The batch's feeder capacity as analyze computed it (with its intervals). */
        const cJSON *capj = cJSON_GetObjectItemCaseSensitive(B[i].summary, "capacity");
        if (capj)
            cJSON_AddItemToObject(o, "capacity", cJSON_Duplicate(capj, 1));
        boot bt = {B[i].qs, (size_t)boots, level, work};
        double ci[2];
        for (int k = 0; k < 3; k++) {
            fc_boot_ci(&bt, fc_boot_q_index, &keys[k], ci);
            fc_batch_add_ci(o, names[k], B[i].val[keys[k]], ci);
        }
        cJSON_AddNumberToObject(o, "area_ks_vs_first", ta.ks[i]);
        cJSON_AddNumberToObject(o, "area_ks_p_vs_first", ta.ks_p[i]);
        cJSON_AddNumberToObject(o, "shape_ks_vs_first", ts.ks[i]);
        cJSON_AddNumberToObject(o, "shape_ks_p_vs_first", ts.ks_p[i]);
        if (i > 0) {
            cJSON *d = cJSON_AddObjectToObject(o, "difference_from_first");
            int sig[3];
            double dci[3][2];
            for (int k = 0; k < 3; k++) {
                diff_ci(B[i].qs, B[0].qs, (size_t)boots, keys[k], level, work, dci[k]);
                fc_batch_add_ci(d, names[k], B[i].val[keys[k]] - B[0].val[keys[k]], dci[k]);
                sig[k] = dci[k][0] > 0 || dci[k][1] < 0;
                char sk[64];
                snprintf(sk, sizeof sk, "%s_significant", names[k]);
                cJSON_AddBoolToObject(d, sk, sig[k]);
            }
            double dfree = B[i].val[Q_FREE_MAX] - B[0].val[Q_FREE_MAX];
            snprintf(verdict[i], sizeof verdict[i],
                     "%s: %s for feeding than %s: at most %.2f %% of the belt free against "
                     "%.2f %% (%+.2f points, %g %% interval %+.2f to %+.2f), %s; area "
                     "distribution %s (KS p = %.3g), shape %s (KS p = %.3g)",
                     B[i].dir, dfree > 0 ? "better" : "worse", B[0].dir, 100 * B[i].val[Q_FREE_MAX],
                     100 * B[0].val[Q_FREE_MAX], 100 * dfree, 100 * level, 100 * dci[1][0],
                     100 * dci[1][1],
                     sig[1] ? "a significant difference" : "not a significant difference",
                     ta.ks_p[i] < 1 - level ? "differs" : "does not differ significantly",
                     ta.ks_p[i], ts.ks_p[i] < 1 - level ? "differs" : "does not differ",
                     ts.ks_p[i]);
        } else {
            snprintf(verdict[i], sizeof verdict[i], "%s: the reference batch", B[i].dir);
        }
        cJSON_AddStringToObject(o, "verdict", verdict[i]);
        cJSON_AddItemToArray(arr, o);
    }
    cJSON *tj = cJSON_AddObjectToObject(root, "k_sample_anderson_darling");
    cJSON_AddNumberToObject(tj, "area", ta.ad);
    cJSON_AddNumberToObject(tj, "area_p", ta.ad_p);
    cJSON_AddNumberToObject(tj, "shape_factor", ts.ad);
    cJSON_AddNumberToObject(tj, "shape_factor_p", ts.ad_p);
    cJSON *lo = cJSON_AddArrayToObject(root, "left_out");
    /* Plots: the curves of every batch overlaid. */
    int have_plot = 0;
    if (!no_plots && fc_plot_available()) {
        enum { NP = 121 };
        double om[NP], *cf = malloc((size_t)nb * NP * sizeof *cf),
                       *cs = malloc((size_t)nb * NP * sizeof *cs);
        fc_plot_curve curves[16];
        fc_point pt[NP];
        int okc = cf && cs;
        double wmax = 4.0 * B[0].val[Q_OMEGA_OPT];
        for (int j = 0; j < NP; j++)
            om[j] = wmax * j / (NP - 1);
        for (int i = 0; i < nb && okc; i++) {
            fc_feed *f;
            if (fc_feed_empirical(B[i].n, B[i].area, B[i].perim, B[i].weight, NULL, &f, &err) !=
                    FC_OK ||
                fc_predict_curve(f, NP, om, pt, &err) != FC_OK)
                okc = 0;
            fc_feed_free(f);
            for (int j = 0; j < NP && okc; j++) {
                cf[i * NP + j] = pt[j].rho_free;
                cs[i * NP + j] = pt[j].rho_stick;
            }
            curves[i] =
                (fc_plot_curve){om, cf + i * NP, cs + i * NP, NP, B[i].dir, NULL, NULL, NULL, NULL};
        }
        boot bt = {B[0].qs, (size_t)boots, level, work};
        fc_plot_optimum o;
        o.omega_opt = B[0].val[Q_OMEGA_OPT];
        o.free_max = B[0].val[Q_FREE_MAX];
        o.stick_max = B[0].val[Q_STICK_MAX];
        fc_boot_ci(&bt, fc_boot_q_index, &keys[0], o.omega_ci);
        fc_boot_ci(&bt, fc_boot_q_index, &keys[1], o.free_ci);
        fc_boot_ci(&bt, fc_boot_q_index, &keys[2], o.stick_ci);
        char msg[300], *pdir = fc_batch_join(tmp, "plots"), *base = NULL;
        if (okc && pdir && mkdir(pdir, 0777) == 0 && asprintf(&base, "%s/coverage", pdir) >= 0 &&
            fc_plot_coverage(base, curves, (size_t)nb, &o,
                             "#gr#dfree#u and #gr#dstick#u of the batches (first: interval)", msg,
                             sizeof msg))
            have_plot = 1;
        else
            cJSON_AddItemToArray(lo, cJSON_CreateString("coverage plot: could not be drawn"));
        free(base);
        base = NULL;
        /* The area and shape-factor histograms of the batches overlaid. */
        fc_plot_hist hh[16];
        for (int i = 0; i < nb; i++)
            hh[i] = (fc_plot_hist){B[i].area, B[i].weight, B[i].n, 0, 0, 1, NULL, NULL, B[i].dir};
        if (have_plot && asprintf(&base, "%s/area", pdir) >= 0 &&
            fc_plot_histograms(base, hh, (size_t)nb, "particle area A (mm#u2#d)",
                               "Particle area of the batches", msg, sizeof msg))
            have_plot |= 2;
        free(base);
        base = NULL;
        for (int i = 0; i < nb; i++)
            hh[i] = (fc_plot_hist){B[i].s, B[i].weight, B[i].n, 1, 0, 1, NULL, NULL, B[i].dir};
        if (have_plot && asprintf(&base, "%s/shape", pdir) >= 0 &&
            fc_plot_histograms(base, hh, (size_t)nb, "shape factor s = P / sqrt(4#gpA)",
                               "Shape factor of the batches", msg, sizeof msg))
            have_plot |= 4;
        if ((have_plot & 6) != 6)
            cJSON_AddItemToArray(lo, cJSON_CreateString("overlaid histograms: could not be drawn"));
        free(base);
        free(pdir);
        free(cf);
        free(cs);
    } else {
        cJSON_AddItemToArray(lo, cJSON_CreateString(no_plots ? "plots (--no-plots)"
                                                             : "plots: no PLplot in this build"));
    }
    /* compare.json and compare.html, then into place. */
    char *jp = fc_batch_join(tmp, "compare.json"), *hp = fc_batch_join(tmp, "compare.html");
    char *text = cJSON_Print(root);
    FILE *jf = jp ? fopen(jp, "wb") : NULL;
    int ok = text && jf && fputs(text, jf) >= 0 && fputc('\n', jf) != EOF;
    if (jf && fclose(jf) != 0)
        ok = 0;
    free(text);
    FILE *hf = ok && hp ? fopen(hp, "wb") : NULL;
    if (hf) {
        fputs("<!DOCTYPE html>\n<html lang=en>\n<head>\n<meta charset=utf-8>\n<title>feedcov batch "
              "comparison</title>\n<style>body{font-family:sans-serif;max-width:64em;margin:2em "
              "auto;padding:0 1em}th,td{padding:.25em .7em;border-bottom:1px solid "
              "#eee;text-align:left}td.n{text-align:right}.ci{color:#666;font-size:.9em}"
              "img{max-width:100%;border:1px solid #ddd}</style>\n</head>\n<body>\n<h1>Batch "
              "comparison</h1>\n<ul>\n",
              hf);
        for (int i = 0; i < nb; i++) {
            fputs("<li>", hf);
            fc_report_put_escaped(hf, verdict[i]);
            fputs("</li>\n", hf);
        }
        fputs("</ul>\n<table><tr><th>batch</th><th>particles</th><th>&omega;<sub>opt</sub> "
              "%</th><th>&rho;<sub>free</sub> max %</th><th>&rho;<sub>stick</sub> max "
              "%</th><th>free output at best</th><th>area KS p</th><th>shape KS p</th></tr>\n",
              hf);
        const cJSON *o;
        cJSON_ArrayForEach(o, arr)
        {
            fputs("<tr><td>", hf);
            fc_report_put_escaped(hf,
                                  cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(o, "dir")));
            fprintf(hf, "</td><td class=n>%g</td>", jnum(o, "n_particles"));
            for (int k = 0; k < 3; k++) {
                char ck[64];
                snprintf(ck, sizeof ck, "%s_ci", names[k]);
                const cJSON *ci = cJSON_GetObjectItemCaseSensitive(o, ck);
                fprintf(hf, "<td class=n>%.2f <span class=ci>(%.2f&ndash;%.2f)</span></td>",
                        100 * jnum(o, names[k]), 100 * cJSON_GetArrayItem(ci, 0)->valuedouble,
                        100 * cJSON_GetArrayItem(ci, 1)->valuedouble);
            }
            const cJSON *at = cJSON_GetObjectItemCaseSensitive(
                cJSON_GetObjectItemCaseSensitive(o, "capacity"), "at_opt");
            const char *fk = cJSON_GetObjectItemCaseSensitive(at, "free_kg_per_h")
                                 ? "free_kg_per_h"
                                 : "free_particles_per_s";
            const cJSON *fci = cJSON_GetObjectItemCaseSensitive(
                at,
                strcmp(fk, "free_kg_per_h") == 0 ? "free_kg_per_h_ci" : "free_particles_per_s_ci");
            if (at && cJSON_GetArraySize(fci) == 2)
                fprintf(hf, "<td class=n>%.1f %s <span class=ci>(%.1f&ndash;%.1f)</span></td>",
                        jnum(at, fk), strcmp(fk, "free_kg_per_h") == 0 ? "kg/h" : "particles/s",
                        cJSON_GetArrayItem(fci, 0)->valuedouble,
                        cJSON_GetArrayItem(fci, 1)->valuedouble);
            else
                fputs("<td>no feeder given</td>", hf);
            if (o == cJSON_GetArrayItem(arr, 0))
                fputs("<td class=n>reference</td><td class=n>reference</td></tr>\n", hf);
            else
                fprintf(hf, "<td class=n>%.3g</td><td class=n>%.3g</td></tr>\n",
                        jnum(o, "area_ks_p_vs_first"), jnum(o, "shape_ks_p_vs_first"));
        }
        fprintf(hf,
                "</table>\n<p>k-sample Anderson-Darling (Scholz &amp; Stephens): area A2 = "
                "%.3f, p = %.3g; shape factor A2 = %.3f, p = %.3g (%llu permutations). "
                "Intervals: %g %% bootstrap percentiles, %llu resamples per batch.</p>\n",
                ta.ad, ta.ad_p, ts.ad, ts.ad_p, perms, 100 * level, boots);
        const char *plots[3] = {"plots/coverage.png", "plots/area.png", "plots/shape.png"};
        for (int q = 0; q < 3; q++) {
            if (!(have_plot & (1 << q)))
                continue;
            char *pp = fc_batch_join(tmp, plots[q]);
            fprintf(hf, "<figure><img alt=\"%s\" src=\"", plots[q]);
            if (!pp || !fc_report_put_png(hf, pp))
                ok = 0;
            fputs("\"></figure>\n", hf);
            free(pp);
        }
        fputs("</body>\n</html>\n", hf);
        if (ferror(hf))
            ok = 0;
        if (fclose(hf) != 0)
            ok = 0;
    } else {
        ok = 0;
    }
    free(jp);
    free(hp);
    if (!ok) {
        fc_cli_errorf(CMD, "%s: cannot write compare.json or compare.html", outdir);
        rc = FC_EXIT_WRITE;
        goto done;
    }
    if ((rc = fc_batch_install(CMD, tmp, tmp_slot, outdir, force)) != 0)
        goto done;
    free(tmp);
    tmp = NULL;
    if (!quiet && isatty(2)) /* quiet by default when not on a terminal */
        for (int i = 1; i < nb; i++)
            fprintf(stderr, "feedcov compare: %s\n", verdict[i]);
done:
    if (tmp)
        fc_batch_discard(tmp, tmp_slot);
    free(tmp);
    for (int i = 0; i < loaded; i++)
        batch_free(&B[i]);
    cJSON_Delete(root);
    free(work);
    fc_stream_free(rng);
    return rc;
}

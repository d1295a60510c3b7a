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
#include "compare_sizes.h"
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
          "overlaid, the size distributions (D10, D50, D90 of the equivalent and minimum\n"
          "Feret diameters; batches in other units than the first are not compared) with\n"
          "their differences, and one plain-language line per batch. OUTDIR gets\n"
          "compare.json, compare.html and plots/, whole or not at all.\n"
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
    fc_cmp_sizes sz;            /* the size distributions */
} batch;

static void batch_free(batch *b)
{
    free(b->area);
    free(b->perim);
    free(b->weight);
    free(b->s);
    free(b->qs);
    fc_cmp_sizes_free(&b->sz);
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
    double *col[3];
    fc_error err = {{0}};
    fc_status st = p ? fc_particles_read(p, NULL, col, &b->n, &err) : FC_ENOMEM;
    if (st == FC_OK)
        st = fc_cmp_sizes_read(p, &b->sz, &err);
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

typedef struct compare_args {
    const char *outdir;
    unsigned long long boots, perms, seed;
    double level;
    int force, no_plots, quiet;
    int first, nb; /* the batch folders: argv[first .. first + nb) */
} compare_args;

/* Parses the options into a. Returns -1 to go on, or an exit code (0 after --help). */
static int parse_args(int argc, char **argv, compare_args *a)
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
    *a = (compare_args){NULL, 200, 999, 1, 0.95, 0, 0, 0, 0, 0};
    int c;
    opterr = 0;
    optind = 1;
    while ((c = getopt_long(argc, argv, ":ho:q", longopts, NULL)) != -1) {
        switch (c) {
        case 'h':
            usage(stdout);
            return FC_EXIT_OK;
        case 'o':
            a->outdir = optarg;
            break;
        case 'q':
            a->quiet = 1;
            break;
        case OPT_BOOT:
            if (!fc_cli_parse_size(CMD, "--bootstrap", optarg, 100000, &a->boots))
                return FC_EXIT_USAGE;
            if (a->boots < 20) {
                fc_cli_errorf(CMD, "--bootstrap: %llu resamples: give at least 20", a->boots);
                return FC_EXIT_INVALID;
            }
            break;
        case OPT_PERM:
            if (!fc_cli_parse_size(CMD, "--permutations", optarg, 1000000, &a->perms))
                return FC_EXIT_USAGE;
            if (a->perms < 19) {
                fc_cli_errorf(CMD, "--permutations: %llu: give at least 19", a->perms);
                return FC_EXIT_INVALID;
            }
            break;
        case OPT_SEED:
            if (!fc_cli_parse_size(CMD, "--seed", optarg, 4294967295ull, &a->seed))
                return FC_EXIT_USAGE;
            break;
        case OPT_LEVEL:
            if (!fc_cli_parse_double(CMD, "--level", optarg, &a->level))
                return FC_EXIT_USAGE;
            if (!(a->level > 0.5 && a->level < 1)) {
                fc_cli_errorf(CMD, "--level: %g is outside (0.5, 1)", a->level);
                return FC_EXIT_INVALID;
            }
            break;
        case OPT_FORCE:
            a->force = 1;
            break;
        case OPT_NO_PLOTS:
            a->no_plots = 1;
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
    a->first = optind;
    a->nb = argc - optind;
    return -1;
}

/* The batch folders and the output folder: enough of them, and none over another. Returns
 * 0, or an exit code after a message. */
static int check_folders(char **argv, const compare_args *a)
{
    if (a->nb < 2) {
        fc_cli_errorf(CMD, "give at least two report folders of feedcov analyze");
        return FC_EXIT_USAGE;
    }
    if (a->nb > 16) {
        fc_cli_errorf(CMD, "%d batches: at most 16", a->nb);
        return FC_EXIT_LIMIT;
    }
    if (!a->outdir) {
        fc_cli_errorf(CMD, "no output folder: give -o OUTDIR");
        return FC_EXIT_USAGE;
    }
    fc_cli_paths ps = {0}; /* the folder must not replace an input report */
    fc_cli_paths_add(&ps, "-o", a->outdir, 1, 0);
    for (int i = 0; i < a->nb; i++)
        fc_cli_paths_add(&ps, NULL, argv[a->first + i], 1, 1);
    int prc = fc_cli_paths_check(CMD, &ps);
    if (prc != 0)
        return prc;
    struct stat sb;
    if (stat(a->outdir, &sb) == 0 && !a->force) {
        fc_cli_errorf(CMD, "%s already exists: give another -o or --force to replace it",
                      a->outdir);
        return FC_EXIT_WRITE;
    }
    return 0;
}

/* One comparison in the making. */
typedef struct compare_run {
    const compare_args *a;
    batch *B;
    int nb;
    double *work;    /* boots doubles of scratch */
    tests ta, ts;    /* area and shape factor */
    const char *tmp; /* the temporary folder */
} compare_run;

static const int KEYS[3] = {Q_OMEGA_OPT, Q_FREE_MAX, Q_STICK_MAX};
static const char *const NAMES[3] = {"omega_opt", "rho_free_max", "rho_stick_max"};

/* Figures and bootstrap of every batch (independent resamples, one seed each). Returns 0,
 * or an exit code after a message. */
static int batch_figures(compare_run *r)
{
    fc_error err = {{0}};
    fc_fit_options fo;
    fc_fit_options_default(&fo);
    fo.threads = fc_cli_fit_threads(0);
    for (int i = 0; i < r->nb; i++) {
        batch *b = &r->B[i];
        fo.seed = (unsigned long)r->a->seed + 1000u * (unsigned)i;
        fc_status st =
            fc_fit_figures(b->n, b->area, b->perim, b->weight, &fo, b->omega, b->val, &err);
        if (st == FC_OK)
            st = fc_batch_bootstrap(b->n, b->area, b->perim, b->weight, b->omega,
                                    (size_t)r->a->boots, &fo, &b->qs, &err);
        if (st == FC_OK) /* resample b of the sizes is resample b of the figures */
            st = fc_cmp_sizes_compute(&b->sz, (size_t)r->a->boots, fo.seed, &err);
        if (st != FC_OK) {
            fc_cli_errorf(CMD, "%s: %s", b->dir, err.msg);
            return fc_cli_exit_code(st);
        }
    }
    return 0;
}

/* Batch i's difference from the first into d, and its plain-language verdict. */
static void add_difference(const compare_run *r, int i, cJSON *d, char *verdict, size_t len)
{
    const batch *B = r->B;
    double level = r->a->level;
    int sig[3];
    double dci[3][2];
    for (int k = 0; k < 3; k++) {
        diff_ci(B[i].qs, B[0].qs, (size_t)r->a->boots, KEYS[k], level, r->work, dci[k]);
        fc_batch_add_ci(d, NAMES[k], B[i].val[KEYS[k]] - B[0].val[KEYS[k]], dci[k]);
        sig[k] = dci[k][0] > 0 || dci[k][1] < 0;
        char sk[64];
        snprintf(sk, sizeof sk, "%s_significant", NAMES[k]);
        cJSON_AddBoolToObject(d, sk, sig[k]);
    }
    double dfree = B[i].val[Q_FREE_MAX] - B[0].val[Q_FREE_MAX];
    const tests *ta = &r->ta, *ts = &r->ts;
    snprintf(verdict, len,
             "%s: %s for feeding than %s: at most %.2f %% of the belt free against "
             "%.2f %% (%+.2f points, %g %% interval %+.2f to %+.2f), %s; area "
             "distribution %s (KS p = %.3g), shape %s (KS p = %.3g)",
             B[i].dir, dfree > 0 ? "better" : "worse", B[0].dir, 100 * B[i].val[Q_FREE_MAX],
             100 * B[0].val[Q_FREE_MAX], 100 * dfree, 100 * level, 100 * dci[1][0], 100 * dci[1][1],
             sig[1] ? "a significant difference" : "not a significant difference",
             ta->ks_p[i] < 1 - level ? "differs" : "does not differ significantly", ta->ks_p[i],
             ts->ks_p[i] < 1 - level ? "differs" : "does not differ", ts->ks_p[i]);
}

/* Batch i's object of compare.json, its verdict written into verdict. */
static cJSON *batch_json(const compare_run *r, int i, char *verdict, size_t len)
{
    const batch *b = &r->B[i];
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "dir", b->dir);
    cJSON_AddNumberToObject(o, "n_particles", (double)b->n);
    char bnote[300]; /* too few particles for this batch's intervals */
    if (fc_boot_too_small(b->n, b->area, b->perim, b->weight, r->a->level, bnote, sizeof bnote)) {
        cJSON_AddStringToObject(o, "interval_warning", bnote);
        if (!r->a->quiet)
            fc_cli_errorf(CMD, "warning: %s: %s", b->dir, bnote);
    }
    const cJSON *fit = cJSON_GetObjectItemCaseSensitive(b->summary, "fit");
    if (fit) {
        cJSON *f = cJSON_AddObjectToObject(o, "fit");
        cJSON_AddItemToObject(f, "area",
                              cJSON_Duplicate(cJSON_GetObjectItemCaseSensitive(fit, "area"), 1));
        cJSON_AddItemToObject(f, "shape",
                              cJSON_Duplicate(cJSON_GetObjectItemCaseSensitive(fit, "shape"), 1));
    }
    /* The batch's feeder capacity as analyze computed it (with its intervals). */
    const cJSON *capj = cJSON_GetObjectItemCaseSensitive(b->summary, "capacity");
    if (capj)
        cJSON_AddItemToObject(o, "capacity", cJSON_Duplicate(capj, 1));
    boot bt = {b->qs, (size_t)r->a->boots, r->a->level, r->work};
    double ci[2];
    for (int k = 0; k < 3; k++) {
        fc_boot_ci(&bt, fc_boot_q_index, &KEYS[k], ci);
        fc_batch_add_ci(o, NAMES[k], b->val[KEYS[k]], ci);
    }
    cJSON_AddNumberToObject(o, "area_ks_vs_first", r->ta.ks[i]);
    cJSON_AddNumberToObject(o, "area_ks_p_vs_first", r->ta.ks_p[i]);
    cJSON_AddNumberToObject(o, "shape_ks_vs_first", r->ts.ks[i]);
    cJSON_AddNumberToObject(o, "shape_ks_p_vs_first", r->ts.ks_p[i]);
    const size_t nboot = (size_t)r->a->boots;
    cJSON_AddItemToObject(o, "size_distribution", fc_cmp_sizes_json(&b->sz, nboot, r->a->level));
    if (i > 0) {
        char note[200];
        cJSON *sd =
            fc_cmp_sizes_difference(&b->sz, &r->B[0].sz, nboot, r->a->level, note, sizeof note);
        if (sd)
            cJSON_AddItemToObject(o, "size_difference", sd);
        else
            cJSON_AddStringToObject(o, "size_note", note);
    }
    if (i > 0)
        add_difference(r, i, cJSON_AddObjectToObject(o, "difference_from_first"), verdict, len);
    else
        snprintf(verdict, len, "%s: the reference batch", b->dir);
    cJSON_AddStringToObject(o, "verdict", verdict);
    return o;
}

/* The tree of compare.json, without left_out. */
static cJSON *compare_json(const compare_run *r, char (*verdict)[400])
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "feedcov_version", fc_version());
    cJSON_AddNumberToObject(root, "level", r->a->level);
    cJSON_AddNumberToObject(root, "bootstrap", (double)r->a->boots);
    cJSON_AddNumberToObject(root, "permutations", (double)r->a->perms);
    cJSON_AddNumberToObject(root, "seed", (double)r->a->seed);
    cJSON *arr = cJSON_AddArrayToObject(root, "batches");
    for (int i = 0; i < r->nb; i++)
        cJSON_AddItemToArray(arr, batch_json(r, i, verdict[i], sizeof verdict[i]));
    cJSON *tj = cJSON_AddObjectToObject(root, "k_sample_anderson_darling");
    cJSON_AddNumberToObject(tj, "area", r->ta.ad);
    cJSON_AddNumberToObject(tj, "area_p", r->ta.ad_p);
    cJSON_AddNumberToObject(tj, "shape_factor", r->ts.ad);
    cJSON_AddNumberToObject(tj, "shape_factor_p", r->ts.ad_p);
    return root;
}

/* The curves of every batch overlaid, with the first batch's optimum and intervals, into
 * base.png and base.svg. Returns 1 if drawn. */
static int plot_coverage(const compare_run *r, const char *pdir)
{
    enum { NP = 121 };
    const batch *B = r->B;
    int nb = r->nb;
    double om[NP], *cf = malloc((size_t)nb * NP * sizeof *cf),
                   *cs = malloc((size_t)nb * NP * sizeof *cs);
    fc_plot_curve curves[16];
    fc_point pt[NP];
    fc_error err = {{0}};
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
    boot bt = {B[0].qs, (size_t)r->a->boots, r->a->level, r->work};
    fc_plot_optimum o;
    o.omega_opt = B[0].val[Q_OMEGA_OPT];
    o.free_max = B[0].val[Q_FREE_MAX];
    o.stick_max = B[0].val[Q_STICK_MAX];
    fc_boot_ci(&bt, fc_boot_q_index, &KEYS[0], o.omega_ci);
    fc_boot_ci(&bt, fc_boot_q_index, &KEYS[1], o.free_ci);
    fc_boot_ci(&bt, fc_boot_q_index, &KEYS[2], o.stick_ci);
    char msg[300], *base = NULL;
    int ok = okc && pdir && mkdir(pdir, 0777) == 0 && asprintf(&base, "%s/coverage", pdir) >= 0 &&
             fc_plot_coverage(base, curves, (size_t)nb, &o,
                              "#gr#dfree#u and #gr#dstick#u of the batches (first: interval)", msg,
                              sizeof msg);
    free(base);
    free(cf);
    free(cs);
    return ok;
}

/* The area (shape 0) or shape-factor (1) histograms of the batches overlaid. Returns 1 if
 * drawn. */
static int plot_histograms(const compare_run *r, const char *pdir, int shape)
{
    fc_plot_hist hh[16];
    for (int i = 0; i < r->nb; i++) {
        const batch *b = &r->B[i];
        hh[i] = (fc_plot_hist){
            shape ? b->s : b->area, b->weight, b->n, shape, 0, 1, NULL, NULL, b->dir};
    }
    char msg[300], *base = NULL;
    int ok =
        asprintf(&base, "%s/%s", pdir, shape ? "shape" : "area") >= 0 &&
        fc_plot_histograms(base, hh, (size_t)r->nb,
                           shape ? "shape factor s = P / sqrt(4#gpA)" : "particle area A (mm#u2#d)",
                           shape ? "Shape factor of the batches" : "Particle area of the batches",
                           msg, sizeof msg);
    free(base);
    return ok;
}

/* The plots into tmp/plots, what could not be drawn added to lo. Returns the bits 1
 * (coverage), 2 (area) and 4 (shape) of the plots drawn. */
static int draw_plots(const compare_run *r, cJSON *lo)
{
    if (r->a->no_plots || !fc_plot_available()) {
        cJSON_AddItemToArray(lo,
                             cJSON_CreateString(r->a->no_plots ? "plots (--no-plots)"
                                                               : "plots: no PLplot in this build"));
        return 0;
    }
    char *pdir = fc_batch_join(r->tmp, "plots");
    int have_plot = 0;
    if (plot_coverage(r, pdir))
        have_plot = 1;
    else
        cJSON_AddItemToArray(lo, cJSON_CreateString("coverage plot: could not be drawn"));
    if (have_plot && plot_histograms(r, pdir, 0))
        have_plot |= 2;
    if (have_plot && plot_histograms(r, pdir, 1))
        have_plot |= 4;
    if ((have_plot & 6) != 6)
        cJSON_AddItemToArray(lo, cJSON_CreateString("overlaid histograms: could not be drawn"));
    free(pdir);
    return have_plot;
}

/* compare.json and compare.html into the temporary folder. Returns 1, or 0. */
static int write_pages(const compare_run *r, const cJSON *root, int have_plot)
{
    char *jp = fc_batch_join(r->tmp, "compare.json");
    char *text = cJSON_Print(root);
    FILE *jf = jp ? fopen(jp, "wb") : NULL;
    int ok = text && jf && fputs(text, jf) >= 0 && fputc('\n', jf) != EOF;
    if (jf && fclose(jf) != 0)
        ok = 0;
    free(text);
    free(jp);
    char msg[300];
    return ok && fc_report_compare_html(r->tmp, root, have_plot, msg, sizeof msg);
}

/* Everything once the batches are loaded: figures, tests, compare.json, plots, the page,
 * all into the temporary folder r->tmp. Returns 0, or an exit code after a message. */
static int compare_batches(compare_run *r, fc_stream *rng, char (*verdict)[400])
{
    int rc = batch_figures(r);
    if (rc != 0)
        return rc;
    if (!run_tests(r->B, r->nb, 0, (size_t)r->a->perms, rng, &r->ta) ||
        !run_tests(r->B, r->nb, 1, (size_t)r->a->perms, rng, &r->ts)) {
        fc_cli_errorf(CMD, "out of memory for the tests");
        return FC_EXIT_INTERNAL;
    }
    cJSON *root = compare_json(r, verdict);
    int have_plot = draw_plots(r, cJSON_AddArrayToObject(root, "left_out"));
    int ok = write_pages(r, root, have_plot);
    cJSON_Delete(root);
    if (!ok) {
        fc_cli_errorf(CMD, "%s: cannot write compare.json or compare.html", r->a->outdir);
        return FC_EXIT_WRITE;
    }
    return 0;
}

int fc_cmd_compare(int argc, char **argv)
{
    compare_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    if ((rc = check_folders(argv, &a)) != 0)
        return rc;
    batch B[16];
    int loaded = 0, nb = a.nb;
    for (; loaded < nb && rc == 0; loaded++)
        rc = load_batch(&B[loaded], argv[a.first + loaded]);
    char *tmp = NULL;
    int tmp_slot = -1;
    double *work = malloc((size_t)a.boots * sizeof *work);
    fc_stream *rng = NULL;
    if (rc != 0)
        goto done;
    if (!work || fc_stream_new((unsigned long)a.seed, &rng, NULL) != FC_OK ||
        asprintf(&tmp, "%s.tmp.%ld", a.outdir, (long)getpid()) < 0) {
        fc_cli_errorf(CMD, "out of memory");
        rc = FC_EXIT_INTERNAL;
        goto done;
    }
    if ((tmp_slot = fc_batch_tmpdir(CMD, tmp, a.outdir, "folder")) < 0) {
        free(tmp);
        tmp = NULL;
        rc = FC_EXIT_WRITE;
        goto done;
    }
    compare_run r = {.a = &a, .B = B, .nb = nb, .work = work, .tmp = tmp};
    char verdict[16][400];
    if ((rc = compare_batches(&r, rng, verdict)) != 0)
        goto done;
    if ((rc = fc_batch_install(CMD, tmp, tmp_slot, a.outdir, a.force)) != 0)
        goto done;
    free(tmp);
    tmp = NULL;
    if (!a.quiet && isatty(2)) /* quiet by default when not on a terminal */
        for (int i = 1; i < nb; i++)
            fprintf(stderr, "feedcov compare: %s\n", verdict[i]);
done:
    if (tmp)
        fc_batch_discard(tmp, tmp_slot);
    free(tmp);
    for (int i = 0; i < loaded; i++)
        batch_free(&B[i]);
    free(work);
    fc_stream_free(rng);
    return rc;
}

/* feedcov analyze: from sample photos (or measured tables) to a feeder-capacity report.
 * Built on measure (fc_run_measure), fit (fc_fit_sample, fc_cli_fit_plots) and predict.
 * GPL-3.0-or-later. */
#define _GNU_SOURCE
#include <errno.h>
#include <stddef.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <ftw.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <cjson/cJSON.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include "cli.h"
#include "json_out.h"
#include "outputs.h"
#include "smallsample.h"
#include "feedcov/capacity.h"
#include "feedcov/feed.h"
#include "feedcov/fit.h"
#include "feedcov/image.h"
#include "feedcov/io.h"
#include "feedcov/predict.h"
#include "feedcov/version.h"
#include "batch.h"
#include "measure_run.h"
#include "report_html.h"
#include "sizes_out.h"
#include "review.h"

static const char *CMD = "analyze";

static void usage(FILE *fp)
{
    fputs("Usage: feedcov analyze IMAGE... (--scale MM_PER_PX | --dpi DPI) -o OUTDIR [OPTIONS]\n"
          "       feedcov analyze --particles FILE.csv... -o OUTDIR [OPTIONS]\n"
          "\n"
          "Measures every photo of one sample (on all cores), pools the particles, fits\n"
          "lognormal distributions, predicts the free and sticking coverage with bootstrap\n"
          "intervals and turns them into a feeder capacity. OUTDIR gets particles.csv,\n"
          "summary.json, report.html (one self-contained page), one overlay PNG per image\n"
          "(overlays/) and the plots (plots/). OUTDIR is written whole or not at all.\n"
          "With --particles the tables of feedcov measure (e.g. from shards run elsewhere)\n"
          "are pooled in the order given: the same rows give the same report.\n"
          "Intervals from fewer than 10 distinct particles carry a warning (stderr, report):\n"
          "they cover far less often than their level says. An OUTDIR that is, holds or\n"
          "lies inside an input is refused (exit 2) before anything is read.\n"
          "\n"
          "Sample:\n"
          "  --scale MM_PER_PX         pixel size in mm (1e-100 to 1e100); or --dpi DPI\n"
          "  --chessboard COLSxROWS:SQUARE_MM[:BORDER_MM]  or units from printed chessboards\n"
          "                            on the tray, each particle on the tray plane (see\n"
          "                            feedcov measure --help); --boards N: exactly N;\n"
          "                            --camera FILE: the lens undone (feedcov calibrate)\n"
          "  --aruco DICT:SIZE_MM[:MARGIN_MM]  or units from printed ArUco markers (2 to 8;\n"
          "                            see feedcov measure --help)\n"
          "  --particles FILE.csv...   measured tables (area in mm^2, hull_perimeter in mm,\n"
          "                            optional weight) instead of images\n"
          "  --threshold T, --min-area PX, --pile on|off   passed to the measurement (see\n"
          "                            feedcov measure)\n"
          "  --sieves A1,A2,...        sieve apertures in mm (increasing): the share of the\n"
          "                            sample passing each, by number, area and volume\n"
          "                            (minimum Feret diameter; summary.json, report)\n"
          "  --edits FILE              the particles rejected in a report's review (its\n"
          "                            edits.json), for the same images and options\n"
          "Feeder (optional; without them the report gives fractions only):\n"
          "  --belt-width M            belt (or chute) width in m\n"
          "  --belt-speed M_PER_S      belt speed in m/s\n"
          "  --plane-rate M2_PER_S     plane area passing the sorter per second, instead\n"
          "  --areal-density KG_PER_M2 mass per m^2 of particle area, or\n"
          "  --sample-mass KG          the mass of the particles photographed (the density\n"
          "                            is then this over their total measured area)\n"
          "  --omega W                 also report at deposition ratio W (e.g. the feed rate\n"
          "                            the plant runs at)\n"
          "  --sorter-capacity C       the sorter's nominal capacity as monolayer coverage\n"
          "                            (fraction of the belt, e.g. 0.45)\n"
          "Statistics:\n"
          "  --bootstrap N             particle resamples for every interval (default 200)\n"
          "  --gof-resamples N         resamples for the fits' p-values (default 999)\n"
          "  --seed S                  seed (default 1): same inputs and seed, same report\n"
          "  --level L                 confidence level (default 0.95)\n"
          "Output:\n"
          "  -o, --output OUTDIR       the report folder (must not exist, unless --force)\n"
          "  --force                   replace an existing OUTDIR\n"
          "  --no-plots                leave out the plots\n"
          "  --threads N               cores per image and for the fit's resamples (default:\n"
          "                            all)\n"
          "  -q, --quiet               no messages about failed images either (progress and\n"
          "                            the closing line appear only on a terminal)\n"
          "  -h, --help                this help\n"
          "\n"
          "Exit codes: 0 success, 2 usage, 3 invalid value, 4 unreadable input, 5 malformed\n"
          "input, 6 output not written, 7 numerical failure, 10 no particles in any image,\n"
          "12 calibration target refused (--chessboard, --aruco), 13 --edits made on\n"
          "another image or segmentation;\n"
          "when some images fail and others do not, the report is written, the failures are\n"
          "listed in it and on standard error, and the exit code is that of the first failure.\n",
          fp);
}

enum {
    OPT_SCALE = 1000,
    OPT_DPI,
    OPT_CHESSBOARD,
    OPT_ARUCO,
    OPT_BOARDS,
    OPT_PARTICLES,
    OPT_THRESHOLD,
    OPT_MIN_AREA,
    OPT_PILE,
    OPT_WIDTH,
    OPT_SPEED,
    OPT_RATE,
    OPT_DENSITY,
    OPT_MASS,
    OPT_OMEGA,
    OPT_SORTER,
    OPT_BOOT,
    OPT_GOF,
    OPT_SEED,
    OPT_LEVEL,
    OPT_FORCE,
    OPT_NO_PLOTS,
    OPT_THREADS,
    OPT_CAMERA,
    OPT_SIEVES,
    OPT_EDITS
};

typedef struct analyze_args {
    double mm_per_px;
    int from_tables;
    char **inputs;
    int ninputs;
    double belt_width, belt_speed, plane_rate, density, mass, omega, sorter;
    int has_width, has_speed, has_rate, has_density, has_mass, has_omega, has_sorter;
    const char *outdir;
    int force, no_plots, quiet;
    unsigned long long threads;
    fc_image_options io;
    fc_fit_options fo;
    const char *camera_path; /* --camera, or NULL */
    const char *edits_path;  /* --edits, or NULL */
    fc_image_camera camera;
    double sieves[FC_SIEVES_MAX]; /* --sieves, mm */
    size_t nsieves;
} analyze_args;

static int positive(const char *opt, double v)
{
    if (!(v > 0.0)) {
        fc_cli_errorf(CMD, "%s: %g must be > 0", opt, v);
        return 0;
    }
    return 1;
}

/* The feeder's numbers: each option's name, where its value goes, and its domain. */
enum { V_POSITIVE, V_FRACTION, V_NONNEGATIVE };
typedef struct value_opt {
    int code;
    const char *name;
    size_t value, has; /* offsets in analyze_args */
    int domain;
} value_opt;

#define VALUE_OPT(code, name, v, h, domain)                                                        \
    {                                                                                              \
        code, name, offsetof(analyze_args, v), offsetof(analyze_args, h), domain                   \
    }
static const value_opt feeder_opts[] = {
    VALUE_OPT(OPT_WIDTH, "--belt-width", belt_width, has_width, V_POSITIVE),
    VALUE_OPT(OPT_SPEED, "--belt-speed", belt_speed, has_speed, V_POSITIVE),
    VALUE_OPT(OPT_RATE, "--plane-rate", plane_rate, has_rate, V_POSITIVE),
    VALUE_OPT(OPT_DENSITY, "--areal-density", density, has_density, V_POSITIVE),
    VALUE_OPT(OPT_MASS, "--sample-mass", mass, has_mass, V_POSITIVE),
    VALUE_OPT(OPT_SORTER, "--sorter-capacity", sorter, has_sorter, V_FRACTION),
    VALUE_OPT(OPT_OMEGA, "--omega", omega, has_omega, V_NONNEGATIVE),
};

/* A feeder value (feeder_opts): -1, or the exit code after its message. */
static int parse_feeder(const value_opt *o, const char *text, analyze_args *a)
{
    double v;
    if (!fc_cli_parse_double(CMD, o->name, text, &v))
        return FC_EXIT_USAGE;
    if (o->domain == V_NONNEGATIVE && !(v >= 0.0)) {
        fc_cli_errorf(CMD, "%s: %g is negative", o->name, v);
        return FC_EXIT_INVALID;
    }
    if (o->domain != V_NONNEGATIVE && !positive(o->name, v))
        return FC_EXIT_INVALID;
    if (o->domain == V_FRACTION && v > 1.0) {
        fc_cli_errorf(CMD, "%s: %g is a coverage fraction: at most 1", o->name, v);
        return FC_EXIT_INVALID;
    }
    *(double *)((char *)a + o->value) = v;
    *(int *)((char *)a + o->has) = 1;
    return -1;
}

/* What parse_args needs to know after the loop: which of the sample's options were given. */
typedef fc_run_units_given given;

/* The sample's options (scale, calibration, the measurement): -1, or an exit code. */
static int parse_sample(int c, const char *arg, analyze_args *a, given *g)
{
    switch (c) {
    case OPT_SCALE:
    case OPT_DPI:
        *(c == OPT_SCALE ? &g->scale : &g->dpi) = 1;
        return fc_run_parse_pixel_size(CMD, c == OPT_DPI, arg, &a->mm_per_px);
    case OPT_ARUCO:
        g->targets++;
        return fc_run_parse_aruco(CMD, arg, &a->io.target);
    case OPT_CHESSBOARD:
        g->targets++;
        return fc_run_parse_chessboard(CMD, arg, &a->io.target);
    case OPT_BOARDS:
        g->boards = 1;
        return fc_run_parse_boards(CMD, arg, &a->io.target);
    case OPT_CAMERA:
        a->camera_path = arg;
        return -1;
    case OPT_EDITS:
        a->edits_path = arg;
        return -1;
    case OPT_PARTICLES:
        a->from_tables = 1;
        return -1;
    case OPT_THRESHOLD:
        return fc_run_parse_threshold(CMD, arg, &a->io.threshold);
    case OPT_MIN_AREA:
        return fc_run_parse_min_area(CMD, arg, &a->io.min_area_px);
    case OPT_PILE:
        return fc_run_parse_pile(CMD, arg, &a->io.pile);
    default:
        return FC_EXIT_INTERNAL;
    }
}

/* The statistics' options: -1, or an exit code. */
static int parse_stats(int c, const char *arg, analyze_args *a)
{
    unsigned long long u;
    switch (c) {
    case OPT_SIEVES:
        return fc_sizes_parse_option(CMD, arg, a->sieves, &a->nsieves);
    case OPT_BOOT:
        if (!fc_cli_parse_size(CMD, "--bootstrap", arg, 100000, &u))
            return FC_EXIT_USAGE;
        if (u < 20) {
            fc_cli_errorf(CMD, "--bootstrap: %llu resamples: give at least 20", u);
            return FC_EXIT_INVALID;
        }
        a->fo.bootstrap = (size_t)u;
        return -1;
    case OPT_GOF:
        if (!fc_cli_parse_size(CMD, "--gof-resamples", arg, 1000000, &u))
            return FC_EXIT_USAGE;
        if (u < 19) {
            fc_cli_errorf(CMD, "--gof-resamples: %llu: give at least 19", u);
            return FC_EXIT_INVALID;
        }
        a->fo.gof_resamples = (size_t)u;
        return -1;
    case OPT_SEED:
        if (!fc_cli_parse_size(CMD, "--seed", arg, 4294967295ull, &u))
            return FC_EXIT_USAGE;
        a->fo.seed = (unsigned long)u;
        return -1;
    case OPT_LEVEL:
        if (!fc_cli_parse_double(CMD, "--level", arg, &a->fo.level))
            return FC_EXIT_USAGE;
        if (!(a->fo.level > 0.5 && a->fo.level < 1.0)) {
            fc_cli_errorf(CMD, "--level: %g is outside (0.5, 1)", a->fo.level);
            return FC_EXIT_INVALID;
        }
        return -1;
    default:
        return FC_EXIT_INTERNAL;
    }
}

/* One option other than -h and getopt's errors: -1, or an exit code. */
static int parse_option(int c, const char *arg, analyze_args *a, given *g)
{
    for (size_t k = 0; k < sizeof feeder_opts / sizeof feeder_opts[0]; k++)
        if (feeder_opts[k].code == c)
            return parse_feeder(&feeder_opts[k], arg, a);
    switch (c) {
    case 'o':
        a->outdir = arg;
        return -1;
    case 'q':
        a->quiet = 1;
        return -1;
    case OPT_FORCE:
        a->force = 1;
        return -1;
    case OPT_NO_PLOTS:
        a->no_plots = 1;
        return -1;
    case OPT_THREADS:
        return fc_cli_parse_size(CMD, "--threads", arg, 256, &a->threads) ? -1 : FC_EXIT_USAGE;
    case OPT_SIEVES:
    case OPT_BOOT:
    case OPT_GOF:
    case OPT_SEED:
    case OPT_LEVEL:
        return parse_stats(c, arg, a);
    default:
        return parse_sample(c, arg, a, g);
    }
}

/* The sample's options together: a scale or a target for images, none for tables; the
 * camera file read. -1, or an exit code. */
static int check_sample(analyze_args *a, const given *g)
{
    const int has_target = a->io.target.kind != FC_IMAGE_TARGET_NONE;
    const int u = fc_run_check_units(CMD, g, &a->io.target, a->camera_path != NULL, "");
    if (u >= 0)
        return u;
    if (a->camera_path) {
        int r = fc_run_read_camera(CMD, a->camera_path, &a->camera);
        if (r >= 0)
            return r;
        a->io.camera = &a->camera;
    }
    if (a->from_tables && a->edits_path) {
        fc_cli_errorf(CMD, "--edits: the edits are of images, not of --particles tables");
        return FC_EXIT_USAGE;
    }
    if (a->from_tables && has_target) {
        fc_cli_errorf(CMD, "--particles tables are already calibrated: no --chessboard or --aruco");
        return FC_EXIT_USAGE;
    }
    if (!a->from_tables && !(g->scale || g->dpi || has_target)) {
        fc_cli_errorf(CMD, "images need a scale: give --scale MM_PER_PX, --dpi DPI or "
                           "--chessboard COLSxROWS:SQUARE_MM or --aruco DICT:SIZE_MM");
        return FC_EXIT_USAGE;
    }
    if (a->from_tables && (g->scale || g->dpi)) {
        fc_cli_errorf(CMD, "--particles tables are already calibrated: no --scale or --dpi");
        return FC_EXIT_USAGE;
    }
    return -1;
}

/* The feeder's options together (a belt or a plane rate, a density or a mass); the plane
 * rate of a belt. -1, or an exit code. */
static int check_feeder(analyze_args *a)
{
    if (a->has_width != a->has_speed) {
        fc_cli_errorf(CMD, "--belt-width and --belt-speed go together");
        return FC_EXIT_USAGE;
    }
    if (a->has_rate && a->has_width) {
        fc_cli_errorf(CMD, "--plane-rate or --belt-width/--belt-speed: give one");
        return FC_EXIT_USAGE;
    }
    if (a->has_density && a->has_mass) {
        fc_cli_errorf(CMD, "--areal-density or --sample-mass: give one");
        return FC_EXIT_USAGE;
    }
    if (a->has_width)
        a->plane_rate = a->belt_width * a->belt_speed;
    a->has_rate = a->has_rate || a->has_width;
    return -1;
}

/* Returns -1 to go on, else an exit code. */
static int parse_args(int argc, char **argv, analyze_args *a)
{
    static const struct option longopts[] = {
        {"scale", required_argument, NULL, OPT_SCALE},
        {"dpi", required_argument, NULL, OPT_DPI},
        {"chessboard", required_argument, NULL, OPT_CHESSBOARD},
        {"aruco", required_argument, NULL, OPT_ARUCO},
        {"boards", required_argument, NULL, OPT_BOARDS},
        {"camera", required_argument, NULL, OPT_CAMERA},
        {"sieves", required_argument, NULL, OPT_SIEVES},
        {"edits", required_argument, NULL, OPT_EDITS},
        {"particles", no_argument, NULL, OPT_PARTICLES},
        {"threshold", required_argument, NULL, OPT_THRESHOLD},
        {"min-area", required_argument, NULL, OPT_MIN_AREA},
        {"pile", required_argument, NULL, OPT_PILE},
        {"belt-width", required_argument, NULL, OPT_WIDTH},
        {"belt-speed", required_argument, NULL, OPT_SPEED},
        {"plane-rate", required_argument, NULL, OPT_RATE},
        {"areal-density", required_argument, NULL, OPT_DENSITY},
        {"sample-mass", required_argument, NULL, OPT_MASS},
        {"omega", required_argument, NULL, OPT_OMEGA},
        {"sorter-capacity", required_argument, NULL, OPT_SORTER},
        {"bootstrap", required_argument, NULL, OPT_BOOT},
        {"gof-resamples", required_argument, NULL, OPT_GOF},
        {"seed", required_argument, NULL, OPT_SEED},
        {"level", required_argument, NULL, OPT_LEVEL},
        {"force", no_argument, NULL, OPT_FORCE},
        {"no-plots", no_argument, NULL, OPT_NO_PLOTS},
        {"threads", required_argument, NULL, OPT_THREADS},
        {"output", required_argument, NULL, 'o'},
        {"quiet", no_argument, NULL, 'q'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    memset(a, 0, sizeof *a);
    fc_image_options_default(&a->io);
    a->io.want_overlay = 1;
    fc_fit_options_default(&a->fo);
    opterr = 0;
    optind = 1;
    given g = {0, 0, 0, 0};
    int c, rc;
    while ((c = getopt_long(argc, argv, ":ho:q", longopts, NULL)) != -1) {
        if (c == 'h') {
            usage(stdout);
            return FC_EXIT_OK;
        }
        if (c == ':') {
            fc_cli_errorf(CMD, "option %s needs a value (see feedcov analyze --help)",
                          argv[optind - 1]);
            return FC_EXIT_USAGE;
        }
        if (c == '?') {
            fc_cli_bad_option(CMD, longopts, argv[optind - 1]);
            return FC_EXIT_USAGE;
        }
        if ((rc = parse_option(c, optarg, a, &g)) >= 0)
            return rc;
    }
    a->inputs = argv + optind;
    a->ninputs = argc - optind;
    if (a->ninputs == 0) {
        fc_cli_errorf(CMD, "no %s given (see feedcov analyze --help)",
                      a->from_tables ? "particle tables" : "images");
        return FC_EXIT_USAGE;
    }
    if (!a->outdir) {
        fc_cli_errorf(CMD, "no report folder: give -o OUTDIR");
        return FC_EXIT_USAGE;
    }
    if ((rc = check_sample(a, &g)) >= 0)
        return rc;
    return check_feeder(a);
}

/* A capacity figure (the library's capacity model) from the quantities q of one sample
 * or resample, at the optimum (omega = q[Q_OMEGA_OPT]) or at a given omega. */
typedef struct cap_ctx {
    fc_capacity_feeder feeder;
    double omega; /* < 0: the optimum of each resample */
    int idx[4];   /* rho_free, rho_stick, n_free, n_stick */
    fc_capacity_figure what;
} cap_ctx;

static double cap_value(const double *q, const void *vctx)
{
    const cap_ctx *c = vctx;
    fc_capacity_point pt = {c->omega < 0 ? q[Q_OMEGA_OPT] : c->omega,
                            q[c->idx[0]],
                            q[c->idx[1]],
                            q[c->idx[2]],
                            q[c->idx[3]],
                            q[Q_MEAN_AREA]};
    return fc_capacity_value(&c->feeder, &pt, c->what);
}

/* ---- JSON helpers ---- */

/* The first number in o (recursively) that is not finite, as "key.key[i]" in path; 0 if
 * none. cJSON would print it as null. */
static int first_nonfinite(const cJSON *o, const char *at, char *path, size_t len)
{
    if (cJSON_IsNumber(o) && !isfinite(o->valuedouble)) {
        snprintf(path, len, "%s", at);
        return 1;
    }
    int i = 0;
    for (const cJSON *c = o->child; c; c = c->next, i++) {
        char sub[200];
        if (c->string)
            snprintf(sub, sizeof sub, "%s.%s", at, c->string);
        else
            snprintf(sub, sizeof sub, "%s[%d]", at, i);
        if (first_nonfinite(c, sub, path, len))
            return 1;
    }
    return 0;
}

/* Capacity at the optimum (omega < 0) or at omega: every figure with its interval. */
/* Wall-clock seconds (the stages' times in summary.json). */
static double wall_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static cJSON *capacity_at(const analyze_args *a, double omega, const int idx[4], double density,
                          const double *val, const boot *bt)
{
    cJSON *o = cJSON_CreateObject();
    cap_ctx c = {{a->plane_rate, density > 0 ? density : 0.0, a->has_sorter ? a->sorter : 0.0},
                 omega,
                 {idx[0], idx[1], idx[2], idx[3]},
                 FC_CAP_FEED_AREA};
    double ci[2];
    if (omega < 0) {
        int k = Q_OMEGA_OPT;
        fc_boot_ci(bt, fc_boot_q_index, &k, ci);
        fc_batch_add_ci(o, "omega", val[Q_OMEGA_OPT], ci);
    } else {
        cJSON_AddNumberToObject(o, "omega", omega);
    }
    for (int w = 0; w < FC_CAP_COUNT; w++) {
        c.what = (fc_capacity_figure)w;
        if (!fc_capacity_applies(&c.feeder, c.what))
            continue;
        if (c.what == FC_CAP_FEED_AREA && omega >= 0) { /* fixed by the given omega: no interval */
            cJSON_AddNumberToObject(o, fc_capacity_key(c.what), omega * a->plane_rate);
            continue;
        }
        fc_boot_ci(bt, cap_value, &c, ci);
        fc_batch_add_ci(o, fc_capacity_key(c.what), cap_value(val, &c), ci);
    }
    return o;
}

/* summary.json's entry for one image: what was measured and how (fc_run_image). */
static cJSON *json_image(const fc_run_image *inf, const char *camera_path)
{
    cJSON *im = cJSON_CreateObject();
    cJSON_AddStringToObject(im, "path", inf->path);
    cJSON_AddStringToObject(im, "status", inf->code ? "failed" : "measured");
    if (inf->code) {
        cJSON_AddNumberToObject(im, "exit_code", inf->code);
        cJSON_AddStringToObject(im, "message", inf->message);
    }
    cJSON_AddNumberToObject(im, "particles", (double)inf->particles);
    if (inf->decoded) {
        const fc_image_report *r = &inf->report;
        cJSON_AddNumberToObject(im, "width", r->width);
        cJSON_AddNumberToObject(im, "height", r->height);
        cJSON_AddStringToObject(im, "background", r->background_light ? "light" : "dark");
        cJSON_AddBoolToObject(im, "lighting_corrected", r->lighting_corrected);
        cJSON_AddStringToObject(im, "lighting", r->lighting_reason);
        cJSON_AddNumberToObject(im, "threshold", r->threshold);
        cJSON_AddNumberToObject(im, "blobs", (double)r->blobs);
        cJSON_AddNumberToObject(im, "split_blobs", (double)r->split_blobs);
        cJSON_AddNumberToObject(im, "rejected_small", (double)r->rejected_small);
        cJSON_AddNumberToObject(im, "rejected_border", (double)r->rejected_border);
        cJSON_AddNumberToObject(im, "noise", r->noise);
        cJSON_AddNumberToObject(im, "blurred_edges", (double)r->blurred_edges);
        cJSON_AddNumberToObject(im, "noisy_edges", (double)r->noisy_edges);
        cJSON_AddNumberToObject(im, "curved_outlines", (double)r->curved_outlines);
        cJSON_AddNumberToObject(im, "ring_px", r->ring_px);
        cJSON_AddBoolToObject(im, "ring_automatic", r->ring_auto);
        cJSON_AddNumberToObject(im, "blur_sigma_median", r->blur_sigma_median);
        cJSON *cs = cJSON_AddArrayToObject(im, "chroma_sampling");
        cJSON_AddItemToArray(cs, cJSON_CreateNumber(r->chroma_sampling[0]));
        cJSON_AddItemToArray(cs, cJSON_CreateNumber(r->chroma_sampling[1]));
        cJSON_AddNumberToObject(im, "luma_edges", (double)r->luma_edges);
        cJSON_AddNumberToObject(im, "convexity_checked", (double)r->convexity_checked);
        cJSON_AddNumberToObject(im, "nonconvex", (double)r->nonconvex);
        if (r->segmentation_warning)
            cJSON_AddStringToObject(im, "segmentation_warning", r->segmentation_reason);
        if (r->calib.kind != FC_IMAGE_TARGET_NONE) {
            cJSON *cal = fc_run_json_calibration(r);
            if (camera_path)
                cJSON_AddStringToObject(cal, "camera_file", camera_path);
            cJSON_AddItemToObject(im, "calibration", cal);
        }
    }
    if (inf->overlay) {
        const char *b = strrchr(inf->overlay, '/');
        char rel[600];
        snprintf(rel, sizeof rel, "overlays/%s", b ? b + 1 : inf->overlay);
        cJSON_AddStringToObject(im, "overlay", rel);
    }
    return im;
}

/* summary.json's left_out: what the report leaves out, and why. */
static void json_left_out(cJSON *root, const analyze_args *a, const char *fit_note,
                          const char *plot_note, double density)
{
    cJSON *omitted = cJSON_AddArrayToObject(root, "left_out");
    if (fit_note[0])
        cJSON_AddItemToArray(omitted, cJSON_CreateString(fit_note));
    if (plot_note[0])
        cJSON_AddItemToArray(omitted, cJSON_CreateString(plot_note));
    if (!a->has_rate)
        cJSON_AddItemToArray(omitted, cJSON_CreateString("feeder capacity: no feeder given"));
    if (a->has_rate && !(density > 0))
        cJSON_AddItemToArray(omitted,
                             cJSON_CreateString("mass rates: no --areal-density or --sample-mass"));
    if (!a->has_omega)
        cJSON_AddItemToArray(omitted, cJSON_CreateString("values at a given omega: no --omega"));
    if (!a->has_sorter)
        cJSON_AddItemToArray(omitted,
                             cJSON_CreateString("sorter comparison: no --sorter-capacity"));
}

/* summary.json's fit (where there is one) and predictions. */
static void json_fit(cJSON *root, int have_fit, const fc_fit_result *fr, const double *val)
{
    cJSON *preds = cJSON_CreateObject();
    if (have_fit) {
        cJSON *fit = cJSON_AddObjectToObject(root, "fit");
        cJSON_AddItemToObject(fit, "area", fc_json_lognormal_fit(&fr->area, NULL));
        cJSON_AddItemToObject(fit, "shape", fc_json_lognormal_fit(&fr->shape, NULL));
        cJSON_AddNumberToObject(fit, "pearson", fr->pearson);
        cJSON_AddNumberToObject(fit, "pearson_p", fr->pearson_p);
        cJSON_AddNumberToObject(fit, "spearman", fr->spearman);
        cJSON_AddNumberToObject(fit, "spearman_p", fr->spearman_p);
        cJSON_AddBoolToObject(fit, "correlated", fr->correlated);
        cJSON_AddNumberToObject(fit, "n_needed", (double)fr->n_needed);
        cJSON_AddBoolToObject(fit, "too_small", fr->too_small);
        cJSON_AddItemToObject(preds, "empirical", fc_json_prediction(&fr->empirical));
        cJSON_AddItemToObject(preds, "lognormal", fc_json_prediction(&fr->lognormal));
        cJSON_AddItemToObject(preds, "correlated_lognormal",
                              fc_json_prediction(&fr->correlated_lognormal));
    } else {
        fc_fit_prediction e = {val[Q_OMEGA_OPT], val[Q_FREE_MAX], val[Q_STICK_MAX]};
        cJSON_AddItemToObject(preds, "empirical", fc_json_prediction(&e));
    }
    cJSON_AddItemToObject(root, "predictions", preds);
}

/* One run of analyze: the report folder being built and what its stages found. */
typedef struct run {
    analyze_args a;
    char *tmp;    /* the temporary report folder, renamed to a.outdir at the end */
    int tmp_slot; /* its slot in the interruption registry */
    char *csv_path;
    int first_fail; /* the exit code of the first image that failed, or 0 */
    fc_run_image *info;
    fc_edits *edits; /* --edits, or NULL */
    double *col[3];  /* area, hull_perimeter, weight of the n particles */
    size_t n;
    fc_fit_options fo;
    fc_fit_result fr;
    int have_fit, have_plots;
    char fit_note[FC_ERROR_MAX + 64], boot_note[300], plot_note[200];
    double val[Q_COUNT], ci[Q_COUNT][2];
    double *qs, *work; /* the resamples' figures and the intervals' work array */
    boot bt;
    double total_area_mm2, density;
    cJSON *root;
    double t_start, t_table, t_fit, t_boot, t_plots; /* wall-clock seconds of the stages */
} run;

/* Refuses an output folder that is an input or exists (without --force), then makes the
 * temporary folder. 0, or an exit code. */
static int start(run *r)
{
    const analyze_args *a = &r->a;
    fc_cli_paths ps = {0}; /* the report folder must not replace an input */
    fc_cli_paths_add(&ps, "-o", a->outdir, 1, 0);
    for (int i = 0; i < a->ninputs; i++)
        fc_cli_paths_add(&ps, NULL, a->inputs[i], 0, 1);
    fc_cli_paths_add(&ps, "--camera", a->camera_path, 0, 1);
    fc_cli_paths_add(&ps, "--edits", a->edits_path, 0, 1);
    int rc = fc_cli_paths_check(CMD, &ps);
    if (rc != 0)
        return rc;
    if ((rc = fc_review_read_edits(CMD, a->edits_path, &r->edits)) >= 0)
        return rc;
    struct stat st_out;
    if (stat(a->outdir, &st_out) == 0 && !a->force) {
        fc_cli_errorf(CMD, "%s already exists: give another -o or --force to replace it",
                      a->outdir);
        return FC_EXIT_WRITE;
    }
    if (asprintf(&r->tmp, "%s.tmp.%ld", a->outdir, (long)getpid()) < 0) {
        r->tmp = NULL;
        return FC_EXIT_INTERNAL;
    }
    r->tmp_slot = fc_batch_tmpdir(CMD, r->tmp, a->outdir, "report folder");
    if (r->tmp_slot < 0)
        return FC_EXIT_WRITE;
    r->csv_path = fc_batch_join(r->tmp, "particles.csv");
    return 0;
}

/* --edits made on another image or segmentation: the first refusal (already said, unless
 * quiet), or an entry for none of the images: FC_EXIT_EDITS and no report. */
static int edits_refused(const analyze_args *a, const fc_edits *edits, const fc_run_image *info)
{
    for (int i = 0; i < a->ninputs; i++) {
        if (info[i].code == FC_EXIT_EDITS) {
            if (a->quiet)
                fc_cli_errorf(CMD, "%s", info[i].message);
            return FC_EXIT_EDITS;
        }
    }
    return fc_review_check_edits(CMD, edits, info, a->ninputs);
}

/* particles.csv from the images (fc_run_measure), the overlays beside it. 0, or an exit
 * code. */
static int table_from_images(run *r)
{
    const analyze_args *a = &r->a;
    char *ovdir = fc_batch_join(r->tmp, "overlays");
    if (ovdir)
        mkdir(ovdir, 0777);
    FILE *csv = r->csv_path ? fopen(r->csv_path, "wb") : NULL;
    r->info = calloc((size_t)a->ninputs, sizeof *r->info);
    if (!csv || !r->info || !ovdir) {
        fc_cli_errorf(CMD, "%s: cannot write particles.csv", a->outdir);
        if (csv)
            fclose(csv);
        free(ovdir);
        return FC_EXIT_WRITE;
    }
    fc_run_csv_header(csv, a->mm_per_px, &a->io.target,
                      a->io.pile == FC_IMAGE_ON ? 2 : a->io.subpixel);
    if (a->camera_path)
        fc_run_csv_camera(csv, a->camera_path, &a->camera);
    const fc_run_edits review = {r->edits, a->edits_path};
    fc_run_spec spec = {CMD,
                        &a->io,
                        a->mm_per_px,
                        (int)a->threads,
                        csv,
                        NULL,
                        ovdir,
                        FC_RUN_OVERLAY_NUMBERED,
                        !a->quiet && isatty(2),
                        0,
                        a->quiet,
                        &review, /* the page's review, the edits applied */
                        0};
    int measured = fc_run_measure(&spec, a->inputs, a->ninputs, r->info);
    free(ovdir);
    if (fclose(csv) != 0) {
        fc_cli_errorf(CMD, "%s: write failed: %s", r->csv_path, strerror(errno));
        return FC_EXIT_WRITE;
    }
    for (int i = 0; i < a->ninputs; i++)
        if (r->info[i].code && !r->first_fail)
            r->first_fail = r->info[i].code;
    int rc = edits_refused(a, r->edits, r->info);
    if (rc)
        return rc;
    if (measured == 0) {
        fc_cli_errorf(CMD, "no image gave particles: no report");
        return r->first_fail ? r->first_fail : FC_EXIT_NO_PARTICLES;
    }
    return 0;
}

/* Appends the m rows of one table (columns c, weight 1 where it has none) to r->col and,
 * with its number t + 1 as the source, to csv. 0, or an exit code. */
static int append_table(run *r, FILE *csv, int t, double *const c[3], size_t m)
{
    for (int k = 0; k < 3; k++) {
        double *grown = realloc(r->col[k], (r->n + m) * sizeof(double));
        if (!grown) {
            fc_cli_errorf(CMD, "out of memory");
            return FC_EXIT_INTERNAL;
        }
        r->col[k] = grown;
    }
    for (size_t i = 0; i < m; i++) {
        r->col[0][r->n + i] = c[0][i];
        r->col[1][r->n + i] = c[1][i];
        r->col[2][r->n + i] = c[2] ? c[2][i] : 1.0;
        fprintf(csv, "%d,%.17g,%.17g,%.17g\n", t + 1, c[0][i], c[1][i], r->col[2][r->n + i]);
    }
    r->n += m;
    return 0;
}

/* particles.csv pooled from the given tables, in their order. 0, or an exit code. */
static int table_from_tables(run *r)
{
    const analyze_args *a = &r->a;
    FILE *csv = r->csv_path ? fopen(r->csv_path, "wb") : NULL;
    if (!csv) {
        fc_cli_errorf(CMD, "%s: cannot write particles.csv", a->outdir);
        return FC_EXIT_WRITE;
    }
    fputs("source,area,hull_perimeter,weight\n", csv);
    for (int t = 0; t < a->ninputs; t++) {
        double *c[3];
        size_t m;
        fc_error err = {{0}};
        fc_status st = fc_particles_read(a->inputs[t], NULL, c, &m, &err);
        if (st != FC_OK) {
            fclose(csv);
            return fc_cli_fail(CMD, st, &err);
        }
        int rc = append_table(r, csv, t, c, m);
        for (int k = 0; k < 3; k++)
            free(c[k]);
        if (rc) {
            fclose(csv);
            return rc;
        }
    }
    if (fclose(csv) != 0) {
        fc_cli_errorf(CMD, "%s: write failed", r->csv_path);
        return FC_EXIT_WRITE;
    }
    return 0;
}

/* 1. The particle table: measured here, or pooled from the given tables. Measured, it is
 * read back: the report is computed from the table exactly as analyze --particles would
 * compute it from the same rows. 0, or an exit code. */
static int particle_table(run *r)
{
    if (r->a.from_tables)
        return table_from_tables(r);
    int rc = table_from_images(r);
    if (rc)
        return rc;
    fc_error err = {{0}};
    fc_status st = fc_particles_read(r->csv_path, NULL, r->col, &r->n, &err);
    return st == FC_OK ? 0 : fc_cli_fail(CMD, st, &err);
}

/* 2. The lognormal fits and the predictions (a sample they cannot describe is noted and
 * the report goes on from the particles themselves). 0, or an exit code. */
static int fit(run *r)
{
    r->fo = r->a.fo;
    r->fo.threads = fc_cli_fit_threads(r->a.threads); /* the fit's resamples: as many cores */
    fc_error err = {{0}};
    fc_status st = fc_fit_sample(r->n, r->col[0], r->col[1], r->col[2], &r->fo, &r->fr, &err);
    r->have_fit = st == FC_OK;
    if (st == FC_EINVAL) {
        /* A sample the lognormal model cannot describe (shape factors of exactly 1, no
         * spread, too few particles): the report goes on from the particles themselves. */
        snprintf(r->fit_note, sizeof r->fit_note, "lognormal fits and their plots: %s", err.msg);
        if (!r->a.quiet)
            fc_cli_errorf(CMD, "no lognormal fit (the report uses the particles themselves): %s",
                          err.msg);
    } else if (st != FC_OK) {
        return fc_cli_fail(CMD, st, &err);
    }
    return 0;
}

/* 3. Every figure with its bootstrap interval; the warning when there are too few
 * particles for them; the sample's total area and the areal density. 0, or an exit code. */
static int intervals(run *r)
{
    const analyze_args *a = &r->a;
    double omega_user = a->has_omega ? a->omega : 0.5;
    size_t B = r->fo.bootstrap ? r->fo.bootstrap : 200;
    fc_error err = {{0}};
    fc_status st =
        fc_fit_figures(r->n, r->col[0], r->col[1], r->col[2], &r->fo, omega_user, r->val, &err);
    if (st == FC_OK)
        st = fc_batch_bootstrap(r->n, r->col[0], r->col[1], r->col[2], omega_user, B, &r->fo,
                                &r->qs, &err);
    if (st != FC_OK)
        return fc_cli_fail(CMD, st, &err);
    r->work = malloc(B * sizeof *r->work);
    if (!r->work) {
        fc_cli_errorf(CMD, "out of memory");
        return FC_EXIT_INTERNAL;
    }
    r->bt = (boot){r->qs, B, r->fo.level, r->work};
    for (int k = 0; k < Q_COUNT; k++)
        fc_boot_ci(&r->bt, fc_boot_q_index, &k, r->ci[k]);
    r->t_boot = wall_seconds();
    /* too few particles for the intervals: said, in the report too */
    if (fc_boot_too_small(r->n, r->col[0], r->col[1], r->col[2], r->fo.level, r->boot_note,
                          sizeof r->boot_note) &&
        !a->quiet)
        fc_cli_errorf(CMD, "warning: %s", r->boot_note);
    for (size_t i = 0; i < r->n; i++)
        r->total_area_mm2 += r->col[0][i];
    r->density = a->has_density ? a->density
                 : a->has_mass  ? a->mass / (r->total_area_mm2 * 1e-6)
                                : 0;
    return 0;
}

/* 4. The plots, or the note why there are none. 0, or an exit code. */
static int plots(run *r)
{
    if (!r->have_fit) {
        snprintf(r->plot_note, sizeof r->plot_note, "plots left out: no fit");
    } else if (!r->a.no_plots) {
        char *pdir = fc_batch_join(r->tmp, "plots");
        int prc =
            pdir ? fc_cli_fit_plots(pdir, r->n, r->col[0], r->col[1], r->col[2], &r->fr, &r->fo)
                 : 1;
        free(pdir);
        if (prc == 0)
            r->have_plots = 1;
        else if (prc == FC_EXIT_UNSUPPORTED)
            snprintf(r->plot_note, sizeof r->plot_note, "plots left out: this build has no PLplot");
        else
            return prc;
    } else {
        snprintf(r->plot_note, sizeof r->plot_note, "plots left out (--no-plots)");
    }
    return 0;
}

/* summary.json's sample figures with their intervals, and those at the given omega. */
static void json_figures(cJSON *root, const run *r)
{
    const double *val = r->val;
    const double(*ci)[2] = (const double(*)[2])r->ci;
    cJSON_AddStringToObject(root, "feedcov_version", fc_version());
    cJSON_AddNumberToObject(root, "n_particles", (double)r->n);
    if (r->have_fit)
        cJSON_AddNumberToObject(root, "n_eff", r->fr.n_eff);
    cJSON_AddNumberToObject(root, "level", r->fo.level);
    cJSON_AddNumberToObject(root, "bootstrap", (double)r->bt.B);
    cJSON_AddNumberToObject(root, "seed", (double)r->fo.seed);
    if (r->boot_note[0])
        cJSON_AddStringToObject(root, "interval_warning", r->boot_note);
    fc_batch_add_ci(root, "omega_opt", val[Q_OMEGA_OPT], ci[Q_OMEGA_OPT]);
    fc_batch_add_ci(root, "rho_free_max", val[Q_FREE_MAX], ci[Q_FREE_MAX]);
    fc_batch_add_ci(root, "rho_stick_max", val[Q_STICK_MAX], ci[Q_STICK_MAX]);
    fc_batch_add_ci(root, "rho_stick_at_opt", val[Q_STICK_OPT], ci[Q_STICK_OPT]);
    fc_batch_add_ci(root, "n_free_at_opt", val[Q_NFREE_OPT], ci[Q_NFREE_OPT]);
    fc_batch_add_ci(root, "n_stick_at_opt", val[Q_NSTICK_OPT], ci[Q_NSTICK_OPT]);
    fc_batch_add_ci(root, "mean_area_mm2", val[Q_MEAN_AREA], ci[Q_MEAN_AREA]);
    cJSON_AddNumberToObject(root, "total_area_mm2", r->total_area_mm2);
    if (r->a.has_omega) {
        cJSON *w = cJSON_AddObjectToObject(root, "at_omega");
        cJSON_AddNumberToObject(w, "omega", r->a.omega);
        fc_batch_add_ci(w, "rho_free", val[Q_FREE_W], ci[Q_FREE_W]);
        fc_batch_add_ci(w, "rho_stick", val[Q_STICK_W], ci[Q_STICK_W]);
        fc_batch_add_ci(w, "n_free", val[Q_NFREE_W], ci[Q_NFREE_W]);
        fc_batch_add_ci(w, "n_stick", val[Q_NSTICK_W], ci[Q_NSTICK_W]);
    }
}

/* summary.json's capacity: the feeder and its figures at the optimum and at the given
 * omega, or the note that there is no feeder. 0, or FC_EXIT_INVALID when a figure
 * overflows (the feeder's values too large). */
static int json_capacity(cJSON *root, const run *r)
{
    const analyze_args *a = &r->a;
    cJSON *cap = cJSON_AddObjectToObject(root, "capacity");
    if (a->has_rate) {
        cJSON_AddNumberToObject(cap, "plane_rate_m2_per_s", a->plane_rate);
        if (a->has_width) {
            cJSON_AddNumberToObject(cap, "belt_width_m", a->belt_width);
            cJSON_AddNumberToObject(cap, "belt_speed_m_per_s", a->belt_speed);
        }
        if (r->density > 0) {
            cJSON_AddNumberToObject(cap, "areal_density_kg_per_m2", r->density);
            cJSON_AddStringToObject(cap, "areal_density_from",
                                    a->has_mass ? "sample mass / measured particle area"
                                                : "--areal-density");
        }
        if (a->has_sorter)
            cJSON_AddNumberToObject(cap, "sorter_capacity_coverage", a->sorter);
        const int at_opt_idx[4] = {Q_FREE_MAX, Q_STICK_OPT, Q_NFREE_OPT, Q_NSTICK_OPT};
        cJSON_AddItemToObject(cap, "at_opt",
                              capacity_at(a, -1.0, at_opt_idx, r->density, r->val, &r->bt));
        if (a->has_omega) {
            const int at_w_idx[4] = {Q_FREE_W, Q_STICK_W, Q_NFREE_W, Q_NSTICK_W};
            cJSON_AddItemToObject(cap, "at_omega",
                                  capacity_at(a, a->omega, at_w_idx, r->density, r->val, &r->bt));
        }
    } else {
        cJSON_AddStringToObject(cap, "note",
                                "no feeder given (--belt-width/--belt-speed or --plane-rate): "
                                "fractions only");
    }
    char bad[200];
    if (first_nonfinite(cap, "capacity", bad, sizeof bad)) {
        fc_cli_errorf(CMD,
                      "%s overflows: the feeder values (--belt-width, --belt-speed, --plane-rate, "
                      "--areal-density, --sample-mass, --omega) are too large",
                      bad);
        return FC_EXIT_INVALID;
    }
    return 0;
}

/* summary.json's size distributions (D10/D50/D90, sieves) from the table(s) the fit read.
 * 0, or an exit code. */
static int json_sizes(cJSON *root, const run *r)
{
    const analyze_args *a = &r->a;
    const char *one[1] = {r->csv_path};
    fc_sizes_request rq = {a->from_tables ? (const char *const *)a->inputs : one,
                           a->from_tables ? a->ninputs : 1,
                           a->sieves,
                           a->nsieves,
                           r->bt.B,
                           r->fo.seed,
                           r->fo.level};
    cJSON *sd = NULL;
    fc_error err = {{0}};
    fc_status st = fc_sizes_json(&rq, &sd, &err);
    if (st != FC_OK)
        return fc_cli_fail(CMD, st, &err);
    cJSON_AddItemToObject(root, "size_distribution", sd);
    return 0;
}

/* 5. summary.json's tree (without the stages' times) and report.html from it. 0, or an
 * exit code. */
static int summary_and_page(run *r)
{
    const analyze_args *a = &r->a;
    r->root = cJSON_CreateObject();
    json_figures(r->root, r);
    json_fit(r->root, r->have_fit, &r->fr, r->val);
    int rc = json_capacity(r->root, r);
    if (rc || (rc = json_sizes(r->root, r)) != 0)
        return rc;
    json_left_out(r->root, a, r->fit_note, r->plot_note, r->density);
    cJSON *imgs = cJSON_AddArrayToObject(r->root, "images");
    for (int i = 0; !a->from_tables && i < a->ninputs; i++) {
        cJSON *im = json_image(&r->info[i], a->camera_path);
        cJSON *ed = fc_review_json_edits(&r->info[i].review);
        if (ed)
            cJSON_AddItemToObject(im, "edits", ed);
        cJSON_AddItemToArray(imgs, im);
    }
    if (a->edits_path)
        cJSON_AddStringToObject(r->root, "edits", a->edits_path);
    for (int t = 0; a->from_tables && t < a->ninputs; t++) {
        cJSON *im = cJSON_CreateObject();
        cJSON_AddStringToObject(im, "table", a->inputs[t]);
        cJSON_AddItemToArray(imgs, im);
    }
    char msg[300];
    cJSON *review =
        a->from_tables
            ? NULL
            : fc_review_page_data(r->info, a->ninputs, a->has_omega ? a->omega : 0.5,
                                  a->has_rate ? a->plane_rate : 0, a->has_density ? a->density : 0,
                                  a->has_mass ? a->mass : 0, a->has_sorter ? a->sorter : 0);
    int ok = fc_report_html_review(r->tmp, r->root, review, r->have_plots, msg, sizeof msg);
    cJSON_Delete(review);
    if (!ok) {
        fc_cli_errorf(CMD, "%s: %s", a->outdir, msg);
        return FC_EXIT_WRITE;
    }
    return 0;
}

/* 6. summary.json, with the stages' wall-clock times. 0, or an exit code. */
static int write_summary(run *r)
{
    cJSON *secs = cJSON_AddObjectToObject(r->root, "seconds");
    cJSON_AddNumberToObject(secs, r->a.from_tables ? "tables" : "measure", r->t_table - r->t_start);
    cJSON_AddNumberToObject(secs, "fit", r->t_fit - r->t_table);
    cJSON_AddNumberToObject(secs, "bootstrap", r->t_boot - r->t_fit);
    cJSON_AddNumberToObject(secs, "plots", r->t_plots - r->t_boot);
    cJSON_AddNumberToObject(secs, "report", wall_seconds() - r->t_plots);
    char *text = cJSON_Print(r->root);
    char *p = fc_batch_join(r->tmp, "summary.json");
    FILE *fp = p ? fopen(p, "wb") : NULL;
    int ok = text && fp && fputs(text, fp) >= 0 && fputc('\n', fp) != EOF;
    if (fp && fclose(fp) != 0)
        ok = 0;
    free(text);
    free(p);
    if (!ok) {
        fc_cli_errorf(CMD, "%s: cannot write summary.json", r->a.outdir);
        return FC_EXIT_WRITE;
    }
    return 0;
}

/* The stages in order, in the temporary folder, then 7. the folder into place. 0, or the
 * exit code of the stage that failed. */
static int stages(run *r)
{
    int rc;
    r->t_start = wall_seconds();
    if ((rc = particle_table(r)) != 0)
        return rc;
    r->t_table = wall_seconds();
    if ((rc = fit(r)) != 0)
        return rc;
    r->t_fit = wall_seconds();
    if ((rc = intervals(r)) != 0 || (rc = plots(r)) != 0)
        return rc;
    r->t_plots = wall_seconds();
    if ((rc = summary_and_page(r)) != 0 || (rc = write_summary(r)) != 0)
        return rc;
    return fc_batch_install(CMD, r->tmp, r->tmp_slot, r->a.outdir, r->a.force);
}

int fc_cmd_analyze(int argc, char **argv)
{
    run r;
    memset(&r, 0, sizeof r);
    r.tmp_slot = -1;
    int rc = parse_args(argc, argv, &r.a);
    if (rc >= 0)
        return rc;
    rc = start(&r);
    if (rc == 0)
        rc = stages(&r);
    if (rc == 0) {
        if (!r.a.quiet && isatty(2)) /* quiet by default when not on a terminal */
            fprintf(stderr, "feedcov analyze: %zu particles; report in %s/report.html\n", r.n,
                    r.a.outdir);
        rc = r.first_fail;
    } else if (r.tmp_slot >= 0) {
        fc_batch_discard(r.tmp, r.tmp_slot);
    }
    if (r.info)
        fc_run_images_free(r.info, r.a.ninputs);
    free(r.info);
    for (int k = 0; k < 3; k++)
        free(r.col[k]);
    free(r.qs);
    free(r.work);
    cJSON_Delete(r.root);
    free(r.csv_path);
    free(r.tmp);
    fc_edits_free(r.edits);
    return rc;
}

/* feedcov analyze: from sample photos (or measured tables) to a feeder-capacity report.
 * Built on measure (fc_run_measure), fit (fc_fit_sample, fc_cli_fit_plots) and predict.
 * GPL-3.0-or-later. */
#define _GNU_SOURCE
#include <errno.h>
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
    int c, has_scale = 0, has_dpi = 0, has_boards = 0, n_targets = 0;
    unsigned long long u;
    double v;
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
        case OPT_SCALE:
        case OPT_DPI:
            if (!fc_cli_parse_double(CMD, c == OPT_SCALE ? "--scale" : "--dpi", optarg, &v))
                return FC_EXIT_USAGE;
            if (!positive(c == OPT_SCALE ? "--scale" : "--dpi", v))
                return FC_EXIT_INVALID;
            a->mm_per_px = c == OPT_SCALE ? v : 25.4 / v;
            if (!fc_cli_check_pixel_size(CMD, c == OPT_DPI, v, a->mm_per_px))
                return FC_EXIT_INVALID;
            *(c == OPT_SCALE ? &has_scale : &has_dpi) = 1;
            break;
        case OPT_ARUCO: {
            int r = fc_run_parse_aruco(CMD, optarg, &a->io.target);
            if (r >= 0)
                return r;
            n_targets++;
            break;
        }
        case OPT_CHESSBOARD: {
            int r = fc_run_parse_chessboard(CMD, optarg, &a->io.target);
            if (r >= 0)
                return r;
            n_targets++;
            break;
        }
        case OPT_BOARDS: {
            int r = fc_run_parse_boards(CMD, optarg, &a->io.target);
            if (r >= 0)
                return r;
            has_boards = 1;
            break;
        }
        case OPT_SIEVES: {
            int r = fc_sizes_parse_option(CMD, optarg, a->sieves, &a->nsieves);
            if (r >= 0)
                return r;
            break;
        }
        case OPT_CAMERA:
            a->camera_path = optarg;
            break;
        case OPT_EDITS:
            a->edits_path = optarg;
            break;
        case OPT_PARTICLES:
            a->from_tables = 1;
            break;
        case OPT_THRESHOLD:
            if (!fc_cli_parse_double(CMD, "--threshold", optarg, &a->io.threshold))
                return FC_EXIT_USAGE;
            if (!(a->io.threshold > 0 && a->io.threshold < 1.8)) {
                fc_cli_errorf(CMD, "--threshold: %g is outside (0, 1.8)", a->io.threshold);
                return FC_EXIT_INVALID;
            }
            break;
        case OPT_PILE:
            if (strcmp(optarg, "on") && strcmp(optarg, "off")) {
                fc_cli_errorf(CMD, "--pile: '%s' is neither on nor off", optarg);
                return FC_EXIT_USAGE;
            }
            a->io.pile = strcmp(optarg, "on") ? FC_IMAGE_OFF : FC_IMAGE_ON;
            break;
        case OPT_MIN_AREA:
            if (!fc_cli_parse_double(CMD, "--min-area", optarg, &a->io.min_area_px))
                return FC_EXIT_USAGE;
            if (!(a->io.min_area_px >= 1)) {
                fc_cli_errorf(CMD, "--min-area: %g must be >= 1 (pixels)", a->io.min_area_px);
                return FC_EXIT_INVALID;
            }
            break;
        case OPT_WIDTH:
        case OPT_SPEED:
        case OPT_RATE:
        case OPT_DENSITY:
        case OPT_MASS:
        case OPT_SORTER:
        case OPT_OMEGA: {
            /* (not argv[optind - 1]: that is the value when it is a separate argument) */
            const char *name = c == OPT_WIDTH     ? "--belt-width"
                               : c == OPT_SPEED   ? "--belt-speed"
                               : c == OPT_RATE    ? "--plane-rate"
                               : c == OPT_DENSITY ? "--areal-density"
                               : c == OPT_MASS    ? "--sample-mass"
                               : c == OPT_SORTER  ? "--sorter-capacity"
                                                  : "--omega";
            if (!fc_cli_parse_double(CMD, name, optarg, &v))
                return FC_EXIT_USAGE;
            if (c == OPT_OMEGA ? !(v >= 0.0) : !positive(name, v)) {
                if (c == OPT_OMEGA)
                    fc_cli_errorf(CMD, "--omega: %g is negative", v);
                return FC_EXIT_INVALID;
            }
            if (c == OPT_SORTER && v > 1.0) {
                fc_cli_errorf(CMD, "--sorter-capacity: %g is a coverage fraction: at most 1", v);
                return FC_EXIT_INVALID;
            }
            double *dst = c == OPT_WIDTH     ? &a->belt_width
                          : c == OPT_SPEED   ? &a->belt_speed
                          : c == OPT_RATE    ? &a->plane_rate
                          : c == OPT_DENSITY ? &a->density
                          : c == OPT_MASS    ? &a->mass
                          : c == OPT_SORTER  ? &a->sorter
                                             : &a->omega;
            int *has = c == OPT_WIDTH     ? &a->has_width
                       : c == OPT_SPEED   ? &a->has_speed
                       : c == OPT_RATE    ? &a->has_rate
                       : c == OPT_DENSITY ? &a->has_density
                       : c == OPT_MASS    ? &a->has_mass
                       : c == OPT_SORTER  ? &a->has_sorter
                                          : &a->has_omega;
            *dst = v;
            *has = 1;
            break;
        }
        case OPT_BOOT:
            if (!fc_cli_parse_size(CMD, "--bootstrap", optarg, 100000, &u))
                return FC_EXIT_USAGE;
            if (u < 20) {
                fc_cli_errorf(CMD, "--bootstrap: %llu resamples: give at least 20", u);
                return FC_EXIT_INVALID;
            }
            a->fo.bootstrap = (size_t)u;
            break;
        case OPT_GOF:
            if (!fc_cli_parse_size(CMD, "--gof-resamples", optarg, 1000000, &u))
                return FC_EXIT_USAGE;
            if (u < 19) {
                fc_cli_errorf(CMD, "--gof-resamples: %llu: give at least 19", u);
                return FC_EXIT_INVALID;
            }
            a->fo.gof_resamples = (size_t)u;
            break;
        case OPT_SEED:
            if (!fc_cli_parse_size(CMD, "--seed", optarg, 4294967295ull, &u))
                return FC_EXIT_USAGE;
            a->fo.seed = (unsigned long)u;
            break;
        case OPT_LEVEL:
            if (!fc_cli_parse_double(CMD, "--level", optarg, &a->fo.level))
                return FC_EXIT_USAGE;
            if (!(a->fo.level > 0.5 && a->fo.level < 1.0)) {
                fc_cli_errorf(CMD, "--level: %g is outside (0.5, 1)", a->fo.level);
                return FC_EXIT_INVALID;
            }
            break;
        case OPT_FORCE:
            a->force = 1;
            break;
        case OPT_NO_PLOTS:
            a->no_plots = 1;
            break;
        case OPT_THREADS:
            if (!fc_cli_parse_size(CMD, "--threads", optarg, 256, &a->threads))
                return FC_EXIT_USAGE;
            break;
        case ':':
            fc_cli_errorf(CMD, "option %s needs a value (see feedcov analyze --help)",
                          argv[optind - 1]);
            return FC_EXIT_USAGE;
        default:
            fc_cli_bad_option(CMD, longopts, argv[optind - 1]);
            return FC_EXIT_USAGE;
        }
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
    if (has_scale && has_dpi) {
        fc_cli_errorf(CMD, "--scale and --dpi: give at most one");
        return FC_EXIT_USAGE;
    }
    const int has_target = a->io.target.kind != FC_IMAGE_TARGET_NONE;
    if (n_targets > 1) {
        fc_cli_errorf(CMD, "--chessboard, --aruco: give one calibration target");
        return FC_EXIT_USAGE;
    }
    if ((has_scale || has_dpi) && has_target) {
        fc_cli_errorf(CMD, "--chessboard or --aruco gives the scale: no --scale or --dpi with it");
        return FC_EXIT_USAGE;
    }
    if (has_boards && !has_target) {
        fc_cli_errorf(CMD, "--boards: give --chessboard or --aruco too");
        return FC_EXIT_USAGE;
    }
    if (a->camera_path && !has_target) {
        fc_cli_errorf(CMD, "--camera: give --chessboard or --aruco too");
        return FC_EXIT_USAGE;
    }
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
    if (!a->from_tables && !(has_scale || has_dpi || has_target)) {
        fc_cli_errorf(CMD, "images need a scale: give --scale MM_PER_PX, --dpi DPI or "
                           "--chessboard COLSxROWS:SQUARE_MM or --aruco DICT:SIZE_MM");
        return FC_EXIT_USAGE;
    }
    if (a->from_tables && (has_scale || has_dpi)) {
        fc_cli_errorf(CMD, "--particles tables are already calibrated: no --scale or --dpi");
        return FC_EXIT_USAGE;
    }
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

int fc_cmd_analyze(int argc, char **argv)
{
    analyze_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    fc_cli_paths ps = {0}; /* the report folder must not replace an input */
    fc_cli_paths_add(&ps, "-o", a.outdir, 1, 0);
    for (int i = 0; i < a.ninputs; i++)
        fc_cli_paths_add(&ps, NULL, a.inputs[i], 0, 1);
    fc_cli_paths_add(&ps, "--camera", a.camera_path, 0, 1);
    fc_cli_paths_add(&ps, "--edits", a.edits_path, 0, 1);
    if ((rc = fc_cli_paths_check(CMD, &ps)) != 0)
        return rc;
    fc_edits *edits = NULL;
    if ((rc = fc_review_read_edits(CMD, a.edits_path, &edits)) >= 0)
        return rc;
    struct stat st_out;
    if (stat(a.outdir, &st_out) == 0 && !a.force) {
        fc_cli_errorf(CMD, "%s already exists: give another -o or --force to replace it", a.outdir);
        return FC_EXIT_WRITE;
    }
    char *tmp = NULL;
    if (asprintf(&tmp, "%s.tmp.%ld", a.outdir, (long)getpid()) < 0)
        return FC_EXIT_INTERNAL;
    int tmp_slot = fc_batch_tmpdir(CMD, tmp, a.outdir, "report folder");
    if (tmp_slot < 0) {
        free(tmp);
        return FC_EXIT_WRITE;
    }
    int exit_code = FC_EXIT_OK, first_fail = 0;
    fc_run_image *info = NULL;
    double *col[3] = {NULL, NULL, NULL};
    double *qs = NULL, *work = NULL;
    size_t n = 0;
    fc_error err = {{0}};
    fc_status st = FC_OK;
    cJSON *root = NULL;
    char *csv_path = fc_batch_join(tmp, "particles.csv");
    int progress = !a.quiet && isatty(2);

    /* Wall-clock seconds of the stages: the table, the fit, the figures' bootstrap, the
     * plots, the page. */
    double t_start = wall_seconds(), t_table = 0, t_fit = 0, t_boot = 0, t_plots = 0;

    /* 1. The particle table: measured here, or pooled from the given tables. */
    if (!a.from_tables) {
        char *ovdir = fc_batch_join(tmp, "overlays");
        mkdir(ovdir, 0777);
        FILE *csv = fopen(csv_path, "wb");
        info = calloc((size_t)a.ninputs, sizeof *info);
        if (!csv || !info || !ovdir) {
            fc_cli_errorf(CMD, "%s: cannot write particles.csv", a.outdir);
            exit_code = FC_EXIT_WRITE;
            if (csv)
                fclose(csv);
            free(ovdir);
            goto fail;
        }
        fc_run_csv_header(csv, a.mm_per_px, &a.io.target,
                          a.io.pile == FC_IMAGE_ON ? 2 : a.io.subpixel);
        if (a.camera_path)
            fc_run_csv_camera(csv, a.camera_path, &a.camera);
        fc_run_edits review = {edits, a.edits_path}; /* the page's review, the edits applied */
        int measured = fc_run_measure(CMD, a.inputs, a.ninputs, &a.io, a.mm_per_px, csv, ovdir,
                                      (int)a.threads, progress, a.quiet, &review, info);
        free(ovdir);
        if (fclose(csv) != 0) {
            fc_cli_errorf(CMD, "%s: write failed: %s", csv_path, strerror(errno));
            exit_code = FC_EXIT_WRITE;
            goto fail;
        }
        for (int i = 0; i < a.ninputs; i++)
            if (info[i].code && !first_fail)
                first_fail = info[i].code;
        if ((exit_code = edits_refused(&a, edits, info)) != 0)
            goto fail;
        if (measured == 0) {
            fc_cli_errorf(CMD, "no image gave particles: no report");
            exit_code = first_fail ? first_fail : FC_EXIT_NO_PARTICLES;
            goto fail;
        }
    } else {
        FILE *csv = fopen(csv_path, "wb");
        if (!csv) {
            fc_cli_errorf(CMD, "%s: cannot write particles.csv", a.outdir);
            exit_code = FC_EXIT_WRITE;
            goto fail;
        }
        fputs("source,area,hull_perimeter,weight\n", csv);
        for (int t = 0; t < a.ninputs; t++) {
            fc_csv_column spec[3] = {
                {"area", 1, 0.0, 1}, {"hull_perimeter", 1, 0.0, 1}, {"weight", 0, 0.0, 0}};
            double *c[3];
            size_t m;
            st = fc_csv_read(a.inputs[t], 3, spec, NULL, c, &m, &err);
            if (st != FC_OK) {
                fclose(csv);
                exit_code = fc_cli_fail(CMD, st, &err);
                goto fail;
            }
            double *na = realloc(col[0], (n + m) * sizeof(double));
            if (na)
                col[0] = na;
            double *np = realloc(col[1], (n + m) * sizeof(double));
            if (np)
                col[1] = np;
            double *nw = realloc(col[2], (n + m) * sizeof(double));
            if (nw)
                col[2] = nw;
            if (!na || !np || !nw) {
                fclose(csv);
                free(c[0]);
                free(c[1]);
                free(c[2]);
                fc_cli_errorf(CMD, "out of memory");
                exit_code = FC_EXIT_INTERNAL;
                goto fail;
            }
            for (size_t i = 0; i < m; i++) {
                col[0][n + i] = c[0][i];
                col[1][n + i] = c[1][i];
                col[2][n + i] = c[2] ? c[2][i] : 1.0;
                fprintf(csv, "%d,%.17g,%.17g,%.17g\n", t + 1, c[0][i], c[1][i], col[2][n + i]);
            }
            n += m;
            free(c[0]);
            free(c[1]);
            free(c[2]);
        }
        if (fclose(csv) != 0) {
            fc_cli_errorf(CMD, "%s: write failed", csv_path);
            exit_code = FC_EXIT_WRITE;
            goto fail;
        }
    }
    if (!a.from_tables) {
        /* Read back what was written: the report is computed from the table exactly as
         * analyze --particles would compute it from the same rows. */
        fc_csv_column spec[3] = {
            {"area", 1, 0.0, 1}, {"hull_perimeter", 1, 0.0, 1}, {"weight", 0, 0.0, 0}};
        st = fc_csv_read(csv_path, 3, spec, NULL, col, &n, &err);
        if (st != FC_OK) {
            exit_code = fc_cli_fail(CMD, st, &err);
            goto fail;
        }
    }

    /* 2. Fit and predict; 3. intervals of every figure. */
    t_table = wall_seconds();
    fc_fit_result fr;
    fc_fit_options fo = a.fo;
    fo.threads = fc_cli_fit_threads(a.threads); /* the fit's resamples: as many cores */
    char fit_note[FC_ERROR_MAX + 64] = "";
    st = fc_fit_sample(n, col[0], col[1], col[2], &fo, &fr, &err);
    int have_fit = st == FC_OK;
    if (st == FC_EINVAL) {
        /* A sample the lognormal model cannot describe (shape factors of exactly 1, no
         * spread, too few particles): the report goes on from the particles themselves. */
        snprintf(fit_note, sizeof fit_note, "lognormal fits and their plots: %s", err.msg);
        if (!a.quiet)
            fc_cli_errorf(CMD, "no lognormal fit (the report uses the particles themselves): %s",
                          err.msg);
    } else if (st != FC_OK) {
        exit_code = fc_cli_fail(CMD, st, &err);
        goto fail;
    }
    t_fit = wall_seconds();
    double omega_user = a.has_omega ? a.omega : 0.5;
    double val[Q_COUNT], ci[Q_COUNT][2];
    size_t B = fo.bootstrap ? fo.bootstrap : 200;
    st = fc_fit_figures(n, col[0], col[1], col[2], &fo, omega_user, val, &err);
    if (st == FC_OK)
        st = fc_batch_bootstrap(n, col[0], col[1], col[2], omega_user, B, &fo, &qs, &err);
    if (st != FC_OK) {
        exit_code = fc_cli_fail(CMD, st, &err);
        goto fail;
    }
    work = malloc(B * sizeof *work);
    if (!work) {
        fc_cli_errorf(CMD, "out of memory");
        exit_code = FC_EXIT_INTERNAL;
        goto fail;
    }
    boot bt = {qs, B, fo.level, work};
    for (int k = 0; k < Q_COUNT; k++)
        fc_boot_ci(&bt, fc_boot_q_index, &k, ci[k]);
    t_boot = wall_seconds();
    char boot_note[300] = ""; /* too few particles for the intervals: said, in the report too */
    if (fc_boot_too_small(n, col[0], col[1], col[2], fo.level, boot_note, sizeof boot_note) &&
        !a.quiet)
        fc_cli_errorf(CMD, "warning: %s", boot_note);

    /* The sample's total measured area and the areal density. */
    double total_area_mm2 = 0;
    for (size_t i = 0; i < n; i++)
        total_area_mm2 += col[0][i];
    double density = a.has_density ? a.density : a.has_mass ? a.mass / (total_area_mm2 * 1e-6) : 0;

    /* 4. Plots. */
    int have_plots = 0;
    char plot_note[200] = "";
    if (!have_fit) {
        snprintf(plot_note, sizeof plot_note, "plots left out: no fit");
    } else if (!a.no_plots) {
        char *pdir = fc_batch_join(tmp, "plots");
        int prc = pdir ? fc_cli_fit_plots(pdir, n, col[0], col[1], col[2], &fr, &fo) : 1;
        free(pdir);
        if (prc == 0)
            have_plots = 1;
        else if (prc == FC_EXIT_UNSUPPORTED)
            snprintf(plot_note, sizeof plot_note, "plots left out: this build has no PLplot");
        else {
            exit_code = prc;
            goto fail;
        }
    } else {
        snprintf(plot_note, sizeof plot_note, "plots left out (--no-plots)");
    }

    t_plots = wall_seconds();

    /* 5. summary.json */
    root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "feedcov_version", fc_version());
    cJSON_AddNumberToObject(root, "n_particles", (double)n);
    if (have_fit)
        cJSON_AddNumberToObject(root, "n_eff", fr.n_eff);
    cJSON_AddNumberToObject(root, "level", fo.level);
    cJSON_AddNumberToObject(root, "bootstrap", (double)B);
    cJSON_AddNumberToObject(root, "seed", (double)fo.seed);
    if (boot_note[0])
        cJSON_AddStringToObject(root, "interval_warning", boot_note);
    fc_batch_add_ci(root, "omega_opt", val[Q_OMEGA_OPT], ci[Q_OMEGA_OPT]);
    fc_batch_add_ci(root, "rho_free_max", val[Q_FREE_MAX], ci[Q_FREE_MAX]);
    fc_batch_add_ci(root, "rho_stick_max", val[Q_STICK_MAX], ci[Q_STICK_MAX]);
    fc_batch_add_ci(root, "rho_stick_at_opt", val[Q_STICK_OPT], ci[Q_STICK_OPT]);
    fc_batch_add_ci(root, "n_free_at_opt", val[Q_NFREE_OPT], ci[Q_NFREE_OPT]);
    fc_batch_add_ci(root, "n_stick_at_opt", val[Q_NSTICK_OPT], ci[Q_NSTICK_OPT]);
    fc_batch_add_ci(root, "mean_area_mm2", val[Q_MEAN_AREA], ci[Q_MEAN_AREA]);
    cJSON_AddNumberToObject(root, "total_area_mm2", total_area_mm2);
    if (a.has_omega) {
        cJSON *w = cJSON_AddObjectToObject(root, "at_omega");
        cJSON_AddNumberToObject(w, "omega", a.omega);
        fc_batch_add_ci(w, "rho_free", val[Q_FREE_W], ci[Q_FREE_W]);
        fc_batch_add_ci(w, "rho_stick", val[Q_STICK_W], ci[Q_STICK_W]);
        fc_batch_add_ci(w, "n_free", val[Q_NFREE_W], ci[Q_NFREE_W]);
        fc_batch_add_ci(w, "n_stick", val[Q_NSTICK_W], ci[Q_NSTICK_W]);
    }
    json_fit(root, have_fit, &fr, val);
    cJSON *cap = cJSON_AddObjectToObject(root, "capacity");
    if (a.has_rate) {
        cJSON_AddNumberToObject(cap, "plane_rate_m2_per_s", a.plane_rate);
        if (a.has_width) {
            cJSON_AddNumberToObject(cap, "belt_width_m", a.belt_width);
            cJSON_AddNumberToObject(cap, "belt_speed_m_per_s", a.belt_speed);
        }
        if (density > 0) {
            cJSON_AddNumberToObject(cap, "areal_density_kg_per_m2", density);
            cJSON_AddStringToObject(cap, "areal_density_from",
                                    a.has_mass ? "sample mass / measured particle area"
                                               : "--areal-density");
        }
        if (a.has_sorter)
            cJSON_AddNumberToObject(cap, "sorter_capacity_coverage", a.sorter);
        const int at_opt_idx[4] = {Q_FREE_MAX, Q_STICK_OPT, Q_NFREE_OPT, Q_NSTICK_OPT};
        cJSON_AddItemToObject(cap, "at_opt", capacity_at(&a, -1.0, at_opt_idx, density, val, &bt));
        if (a.has_omega) {
            const int at_w_idx[4] = {Q_FREE_W, Q_STICK_W, Q_NFREE_W, Q_NSTICK_W};
            cJSON_AddItemToObject(cap, "at_omega",
                                  capacity_at(&a, a.omega, at_w_idx, density, val, &bt));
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
        exit_code = FC_EXIT_INVALID;
        goto fail;
    }
    {
        /* the size distributions (D10/D50/D90, sieves) from the table(s) the fit read */
        const char *one[1] = {csv_path};
        fc_sizes_request rq = {a.from_tables ? (const char *const *)a.inputs : one,
                               a.from_tables ? a.ninputs : 1,
                               a.sieves,
                               a.nsieves,
                               B,
                               fo.seed,
                               fo.level};
        cJSON *sd = NULL;
        st = fc_sizes_json(&rq, &sd, &err);
        if (st != FC_OK) {
            exit_code = fc_cli_fail(CMD, st, &err);
            goto fail;
        }
        cJSON_AddItemToObject(root, "size_distribution", sd);
    }
    json_left_out(root, &a, fit_note, plot_note, density);
    cJSON *imgs = cJSON_AddArrayToObject(root, "images");
    for (int i = 0; !a.from_tables && i < a.ninputs; i++) {
        cJSON *im = json_image(&info[i], a.camera_path);
        cJSON *ed = fc_review_json_edits(&info[i].review);
        if (ed)
            cJSON_AddItemToObject(im, "edits", ed);
        cJSON_AddItemToArray(imgs, im);
    }
    if (a.edits_path)
        cJSON_AddStringToObject(root, "edits", a.edits_path);
    for (int t = 0; a.from_tables && t < a.ninputs; t++) {
        cJSON *im = cJSON_CreateObject();
        cJSON_AddStringToObject(im, "table", a.inputs[t]);
        cJSON_AddItemToArray(imgs, im);
    }
    /* 5b. report.html (from the tree; the stages' times are added after it) */
    {
        char msg[300];
        cJSON *review =
            a.from_tables
                ? NULL
                : fc_review_page_data(info, a.ninputs, omega_user, a.has_rate ? a.plane_rate : 0,
                                      a.has_density ? a.density : 0, a.has_mass ? a.mass : 0,
                                      a.has_sorter ? a.sorter : 0);
        int ok = fc_report_html_review(tmp, root, review, have_plots, msg, sizeof msg);
        cJSON_Delete(review);
        if (!ok) {
            fc_cli_errorf(CMD, "%s: %s", a.outdir, msg);
            exit_code = FC_EXIT_WRITE;
            goto fail;
        }
    }
    /* 6. summary.json, with the stages' wall-clock times */
    cJSON *secs = cJSON_AddObjectToObject(root, "seconds");
    cJSON_AddNumberToObject(secs, a.from_tables ? "tables" : "measure", t_table - t_start);
    cJSON_AddNumberToObject(secs, "fit", t_fit - t_table);
    cJSON_AddNumberToObject(secs, "bootstrap", t_boot - t_fit);
    cJSON_AddNumberToObject(secs, "plots", t_plots - t_boot);
    cJSON_AddNumberToObject(secs, "report", wall_seconds() - t_plots);
    {
        char *text = cJSON_Print(root);
        char *p = fc_batch_join(tmp, "summary.json");
        FILE *fp = p ? fopen(p, "wb") : NULL;
        int ok = text && fp && fputs(text, fp) >= 0 && fputc('\n', fp) != EOF;
        if (fp && fclose(fp) != 0)
            ok = 0;
        free(text);
        free(p);
        if (!ok) {
            fc_cli_errorf(CMD, "%s: cannot write summary.json", a.outdir);
            exit_code = FC_EXIT_WRITE;
            goto fail;
        }
    }
    /* 7. Into place. */
    if ((exit_code = fc_batch_install(CMD, tmp, tmp_slot, a.outdir, a.force)) != 0)
        goto fail;
    if (!a.quiet && isatty(2)) /* quiet by default when not on a terminal */
        fprintf(stderr, "feedcov analyze: %zu particles; report in %s/report.html\n", n, a.outdir);
    exit_code = first_fail;
    goto done;
fail:
    fc_batch_discard(tmp, tmp_slot);
done:
    if (info)
        fc_run_images_free(info, a.ninputs);
    free(info);
    for (int k = 0; k < 3; k++)
        free(col[k]);
    free(qs);
    free(work);
    cJSON_Delete(root);
    free(csv_path);
    free(tmp);
    fc_edits_free(edits);
    return exit_code;
}

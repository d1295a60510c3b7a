/* feedcov belt: what a running feeder's belt carries, from camera frames, against its feed.
 * GPL-3.0-or-later. */
#define _GNU_SOURCE
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "belt_html.h"
#include "cli.h"
#include "image_opts.h"
#include "outputs.h"
#include "feedcov/belt.h"
#include "feedcov/image.h"
#include "feedcov/io.h"
#include "feedcov/version.h"

static const char *CMD = "belt";

static void usage(FILE *fp)
{
    fputs("Usage: feedcov belt IMAGE... [--video FILE [--every N]] [--feed FEED.json |\n"
          "                    --report DIR] [--scale MM_PER_PX] [--json] [-o FILE]\n"
          "                    [--html FILE] [OPTIONS]\n"
          "\n"
          "Reads camera frames of a running belt fed at random and says what it carries:\n"
          "per frame the covered fraction, the fed coverage omega = -ln(1 - covered) (the\n"
          "Boolean model: true whatever the particles' shapes) with its interval (the\n"
          "sampling error of a frame of that size), the free coverage rho_free (area of\n"
          "the convex components, which are single particles, not cut by the frame, with\n"
          "Miles-Lantuejoul edge weights, over the frame area) and the free particles per\n"
          "area; then all frames pooled. With the sample's feed, the predicted rho_free at\n"
          "the measured omega (a check of the theory on the belt), the best omega and how\n"
          "much to change the feed rate to reach it.\n"
          "\n"
          "Options:\n"
          "  --video FILE          frames from a video file (OpenCV videoio), besides or\n"
          "                        instead of images\n"
          "  --every N             measure every N-th frame of the video, from the first\n"
          "                        (default 1)\n"
          "  --feed FEED.json      the feed: feedcov fit --json output or a feed file\n"
          "                        (feedcov predict --feed); areas in mm^2\n"
          "  --report DIR          the feed from a feedcov analyze report (its fit)\n"
          "  --scale MM_PER_PX     pixel size in mm: free particles per mm^2 (else per px^2)\n"
          "  --belt-width M        belt width in m, with --belt-speed: free particles per\n"
          "  --belt-speed M_PER_S  second now and at the optimum (needs a feed)\n"
          "  --solidity S          a component at least this convex is one free particle\n"
          "                        (0 < S <= 1, default 0.97)\n"
          "  --level L             interval coverage (default 0.95)\n"
          "  --json                one JSON object instead of the text report\n"
          "  -o, --output FILE     the report or JSON (whole or not at all; default\n"
          "                        standard output)\n"
          "  --html FILE           one self-contained HTML page: the time series, the\n"
          "                        frames' table and the advice\n"
          "  --lighting auto|on|off  correct uneven lighting (default off: on a belt more\n"
          "                        than half covered the background's tiles are particles)\n"
          "  --threshold T         colour distance from the belt (default: the belt's noise\n"
          "                        floor, so that dark particles are found)\n"
          "  --min-area PX, --background auto|on|off, --faint auto|on|off, --max-pixels N,\n"
          "  --threads N           as for feedcov measure\n"
          "  -q, --quiet           no per-frame line on standard error\n"
          "  -h, --help            this help\n"
          "\n"
          "A frame that cannot be measured is reported and skipped; the others are written\n"
          "and the exit code is that of the first failure. A frame with no particle reads\n"
          "omega = 0.\n"
          "Exit codes: 0 success, 2 usage, 3 invalid value, 4 unreadable file, 5 malformed\n"
          "image or feed, 6 output not written, 8 image over the pixel limit, 9 unsupported\n"
          "image format or no video support, 10 no particle in any frame, 11 a frame\n"
          "covered whole (no background: omega cannot be read).\n",
          fp);
}

enum {
    OPT_VIDEO = 1000,
    OPT_EVERY,
    OPT_FEED,
    OPT_REPORT,
    OPT_SCALE,
    OPT_WIDTH,
    OPT_SPEED,
    OPT_SOLIDITY,
    OPT_LEVEL,
    OPT_JSON,
    OPT_HTML,
    OPT_THRESHOLD,
    OPT_MIN_AREA,
    OPT_BACKGROUND,
    OPT_LIGHTING,
    OPT_FAINT,
    OPT_MAX_PIXELS,
    OPT_THREADS
};

typedef struct belt_args {
    const char *video, *feed, *report, *output, *html;
    unsigned long long every;
    double mm_per_px; /* 0: none */
    double width, speed;
    int json, quiet;
    fc_belt_options bo;
    fc_image_options opt;
    char **images;
    int nimages;
} belt_args;

/* A positive finite number for option opt, or a message and 0. */
static int positive(const char *opt, const char *text, double *out, int *rc)
{
    if (!fc_cli_parse_double(CMD, opt, text, out)) {
        *rc = FC_EXIT_USAGE;
        return 0;
    }
    if (!(*out > 0)) {
        fc_cli_errorf(CMD, "%s: %g is not positive", opt, *out);
        *rc = FC_EXIT_INVALID;
        return 0;
    }
    return 1;
}

/* The options that are values of the belt or the statistics. Returns -1 or an exit code. */
static int parse_value(int c, const char *arg, belt_args *a)
{
    int rc = -1;
    double v;
    unsigned long long u;
    switch (c) {
    case OPT_EVERY:
        if (!fc_cli_parse_size(CMD, "--every", arg, 1ull << 40, &u))
            return FC_EXIT_USAGE;
        if (u < 1) {
            fc_cli_errorf(CMD, "--every: 0: give 1 or more");
            return FC_EXIT_INVALID;
        }
        a->every = u;
        return -1;
    case OPT_SCALE:
        return fc_run_parse_pixel_size(CMD, 0, arg, &a->mm_per_px);
    case OPT_WIDTH:
        return positive("--belt-width", arg, &a->width, &rc) ? -1 : rc;
    case OPT_SPEED:
        return positive("--belt-speed", arg, &a->speed, &rc) ? -1 : rc;
    case OPT_SOLIDITY:
        if (!fc_cli_parse_double(CMD, "--solidity", arg, &v))
            return FC_EXIT_USAGE;
        if (!(v > 0 && v <= 1)) {
            fc_cli_errorf(CMD, "--solidity: %g is outside (0, 1]", v);
            return FC_EXIT_INVALID;
        }
        a->bo.solidity_min = v;
        return -1;
    case OPT_LEVEL:
        if (!fc_cli_parse_double(CMD, "--level", arg, &v))
            return FC_EXIT_USAGE;
        if (!(v > 0 && v < 1)) {
            fc_cli_errorf(CMD, "--level: %g is outside (0, 1)", v);
            return FC_EXIT_INVALID;
        }
        a->bo.level = v;
        return -1;
    case OPT_THRESHOLD:
        return fc_run_parse_threshold(CMD, arg, &a->opt.threshold);
    case OPT_MIN_AREA:
        return fc_run_parse_min_area(CMD, arg, &a->opt.min_area_px);
    case OPT_MAX_PIXELS:
        return fc_run_parse_max_pixels(CMD, arg, &a->opt.max_pixels);
    case OPT_THREADS:
        if (!fc_cli_parse_size(CMD, "--threads", arg, 1024, &u))
            return FC_EXIT_USAGE;
        a->opt.threads = (int)u;
        return -1;
    case OPT_BACKGROUND:
        return fc_run_parse_switch(CMD, "--background", arg, &a->opt.background);
    case OPT_LIGHTING:
        return fc_run_parse_switch(CMD, "--lighting", arg, &a->opt.lighting);
    case OPT_FAINT:
        return fc_run_parse_switch(CMD, "--faint", arg, &a->opt.faint);
    default:
        return FC_EXIT_INTERNAL;
    }
}

/* The options together: frames to measure, --every with a video, one feed, a belt with
 * a feed. -1, or an exit code. */
static int check_args(const belt_args *a, int have_every)
{
    if (a->nimages == 0 && !a->video) {
        fc_cli_errorf(CMD, "no image or --video given (see feedcov belt --help)");
        return FC_EXIT_USAGE;
    }
    if (have_every && !a->video) {
        fc_cli_errorf(CMD, "--every applies to --video only");
        return FC_EXIT_USAGE;
    }
    if (a->feed && a->report) {
        fc_cli_errorf(CMD, "--feed and --report: give at most one");
        return FC_EXIT_USAGE;
    }
    if ((a->width > 0) != (a->speed > 0)) {
        fc_cli_errorf(CMD, "--belt-width and --belt-speed: give both or neither");
        return FC_EXIT_USAGE;
    }
    if (a->width > 0 && !a->feed && !a->report) {
        fc_cli_errorf(CMD, "--belt-width and --belt-speed need the feed (--feed or --report)");
        return FC_EXIT_USAGE;
    }
    return -1;
}

/* Returns -1 to go on, else an exit code. */
static int parse_args(int argc, char **argv, belt_args *a)
{
    static const struct option longopts[] = {
        {"video", required_argument, NULL, OPT_VIDEO},
        {"every", required_argument, NULL, OPT_EVERY},
        {"feed", required_argument, NULL, OPT_FEED},
        {"report", required_argument, NULL, OPT_REPORT},
        {"scale", required_argument, NULL, OPT_SCALE},
        {"belt-width", required_argument, NULL, OPT_WIDTH},
        {"belt-speed", required_argument, NULL, OPT_SPEED},
        {"solidity", required_argument, NULL, OPT_SOLIDITY},
        {"level", required_argument, NULL, OPT_LEVEL},
        {"json", no_argument, NULL, OPT_JSON},
        {"output", required_argument, NULL, 'o'},
        {"html", required_argument, NULL, OPT_HTML},
        {"threshold", required_argument, NULL, OPT_THRESHOLD},
        {"min-area", required_argument, NULL, OPT_MIN_AREA},
        {"background", required_argument, NULL, OPT_BACKGROUND},
        {"lighting", required_argument, NULL, OPT_LIGHTING},
        {"faint", required_argument, NULL, OPT_FAINT},
        {"max-pixels", required_argument, NULL, OPT_MAX_PIXELS},
        {"threads", required_argument, NULL, OPT_THREADS},
        {"quiet", no_argument, NULL, 'q'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    memset(a, 0, sizeof *a);
    fc_image_options_default(&a->opt);
    /* a belt's lighting is taken as even: on a belt more than half covered the tile medians
     * the correction is estimated from are the particles' colours */
    a->opt.lighting = FC_IMAGE_OFF;
    fc_belt_options_default(&a->bo);
    a->every = 1;
    int have_every = 0;
    opterr = 0;
    optind = 1;
    int c;
    while ((c = getopt_long(argc, argv, ":ho:q", longopts, NULL)) != -1) {
        int rc = -1;
        switch (c) {
        case 'h':
            usage(stdout);
            return FC_EXIT_OK;
        case 'o':
            a->output = optarg;
            break;
        case 'q':
            a->quiet = 1;
            break;
        case OPT_VIDEO:
            a->video = optarg;
            break;
        case OPT_FEED:
            a->feed = optarg;
            break;
        case OPT_REPORT:
            a->report = optarg;
            break;
        case OPT_JSON:
            a->json = 1;
            break;
        case OPT_HTML:
            a->html = optarg;
            break;
        case ':':
            fc_cli_errorf(CMD, "option %s needs a value (see feedcov belt --help)",
                          argv[optind - 1]);
            return FC_EXIT_USAGE;
        case '?':
            fc_cli_bad_option(CMD, longopts, argv[optind - 1]);
            return FC_EXIT_USAGE;
        default:
            have_every |= c == OPT_EVERY;
            rc = parse_value(c, optarg, a);
        }
        if (rc >= 0)
            return rc;
    }
    a->images = argv + optind;
    a->nimages = argc - optind;
    return check_args(a, have_every);
}

/* The frames measured so far. */
typedef struct frames {
    belt_frame_row *v;
    size_t n, cap;
} frames;

static int frames_push(frames *fs, const belt_frame_row *r)
{
    if (fs->n == fs->cap) {
        size_t cap = fs->cap ? 2 * fs->cap : 16;
        belt_frame_row *v = realloc(fs->v, cap * sizeof *v);
        if (!v)
            return 0;
        fs->v = v;
        fs->cap = cap;
    }
    fs->v[fs->n++] = *r;
    return 1;
}

/* One measured frame into row: its components as blobs (in mm with a scale), the frame's
 * figures. Returns 0 or an exit code (after a message). */
static int frame_figures(const belt_args *a, const fc_image_frame *f, const char *name,
                         unsigned long index, belt_frame_row *row)
{
    const fc_image_frame_report *r = fc_image_frame_get_report(f);
    memset(row, 0, sizeof *row);
    snprintf(row->name, sizeof row->name, "%s", name);
    row->index = index;
    row->width = r->width;
    row->height = r->height;
    row->seconds = r->seconds_decode + r->seconds_measure;
    if (r->verdict == FC_IMAGE_NO_BACKGROUND) {
        fc_cli_errorf(CMD, "%s: the belt is covered whole (%s)", name, r->verdict_reason);
        return FC_EXIT_NO_BACKGROUND;
    }
    const double s = a->mm_per_px > 0 ? a->mm_per_px : 1.0;
    const fc_particle *p = fc_image_frame_components(f);
    fc_belt_blob *b = r->components ? malloc(r->components * sizeof *b) : NULL;
    if (r->components && !b) {
        fc_cli_errorf(CMD, "out of memory");
        return FC_EXIT_INTERNAL;
    }
    for (size_t i = 0; i < r->components; i++) {
        b[i].area = p[i].area_px * s * s;
        b[i].perimeter = 0;
        b[i].solidity = p[i].solidity;
        b[i].weight = p[i].weight;
    }
    fc_error err;
    fc_status st = fc_belt_frame_compute((double)r->width * r->height * s * s, r->covered,
                                         r->components, b, &a->bo, &row->fig, &err);
    free(b);
    if (st != FC_OK) {
        fc_cli_errorf(CMD, "%s: %s", name, err.msg);
        return fc_cli_exit_code(st);
    }
    if (!a->quiet)
        fprintf(stderr,
                "feedcov belt: %s: covered %.4f, omega %.4f [%.4f, %.4f], rho_free %.4f, "
                "%zu components (%zu free), %.3f s\n",
                name, row->fig.covered, row->fig.omega, row->fig.omega_lo, row->fig.omega_hi,
                row->fig.rho_free, row->fig.components, row->fig.free_components, row->seconds);
    return 0;
}

/* Measures the images and the video's frames into fs. Returns the first failure's exit code
 * (0: none); a frame that fails is skipped. */
static int measure_all(const belt_args *a, frames *fs)
{
    int first = 0;
    for (int i = 0; i < a->nimages; i++) {
        fc_image_frame *f = NULL;
        fc_error err;
        fc_status st = fc_image_frame_measure_file(a->images[i], &a->opt, &f, &err);
        int rc = st == FC_OK ? 0 : fc_cli_fail(CMD, st, &err);
        belt_frame_row row;
        if (rc == 0) {
            rc = frame_figures(a, f, a->images[i], (unsigned long)i, &row);
            if (rc == 0 && !frames_push(fs, &row)) {
                fc_cli_errorf(CMD, "out of memory");
                rc = FC_EXIT_INTERNAL;
            }
        }
        fc_image_frame_free(f);
        if (rc && !first)
            first = rc;
    }
    if (!a->video)
        return first;
    fc_image_video *v = NULL;
    fc_error err;
    fc_status st = fc_image_video_open(a->video, &v, &err);
    if (st != FC_OK) {
        int rc = fc_cli_fail(CMD, st, &err);
        return first ? first : rc;
    }
    for (unsigned long skip = 0;; skip = (unsigned long)a->every - 1) {
        fc_image_frame *f = NULL;
        unsigned long idx = 0;
        st = fc_image_video_next(v, skip, &a->opt, &f, &idx, &err);
        if (st != FC_OK) {
            int rc = fc_cli_fail(CMD, st, &err);
            first = first ? first : rc;
            break;
        }
        if (!f)
            break;
        char name[300];
        snprintf(name, sizeof name, "%s#%lu", a->video, idx);
        belt_frame_row row;
        int rc = frame_figures(a, f, name, idx, &row);
        if (rc == 0 && !frames_push(fs, &row)) {
            fc_cli_errorf(CMD, "out of memory");
            rc = FC_EXIT_INTERNAL;
        }
        fc_image_frame_free(f);
        if (rc && !first)
            first = rc;
        if (rc == FC_EXIT_INTERNAL)
            break;
    }
    fc_image_video_close(v);
    return first;
}

/* The feed from --feed or from --report DIR/summary.json's fit. Returns 0 or an exit code. */
static int load_feed(const belt_args *a, fc_feed **feed, char *name, size_t name_len)
{
    fc_error err;
    if (a->feed) {
        fc_status st = fc_feed_read_json(a->feed, NULL, feed, name, name_len, &err);
        return st == FC_OK ? 0 : fc_cli_fail(CMD, st, &err);
    }
    size_t n = strlen(a->report) + sizeof "/summary.json";
    char *path = malloc(n);
    if (!path)
        return FC_EXIT_INTERNAL;
    snprintf(path, n, "%s/summary.json", a->report);
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        fc_cli_errorf(CMD, "--report %s: cannot read summary.json (not a feedcov analyze report?)",
                      a->report);
        free(path);
        return FC_EXIT_READ;
    }
    char *text = NULL;
    size_t len = 0, cap = 0, got;
    char buf[65536];
    int rc = 0;
    while ((got = fread(buf, 1, sizeof buf, fp)) > 0 && len < (64u << 20)) {
        if (len + got + 1 > cap) {
            cap = 2 * (len + got + 1);
            char *t = realloc(text, cap);
            if (!t) {
                rc = FC_EXIT_INTERNAL;
                break;
            }
            text = t;
        }
        memcpy(text + len, buf, got);
        len += got;
    }
    fclose(fp);
    cJSON *root = rc || !text ? NULL : (text[len] = 0, cJSON_Parse(text));
    free(text);
    const cJSON *fit = root ? cJSON_GetObjectItemCaseSensitive(root, "fit") : NULL;
    char *fit_text = fit ? cJSON_PrintUnformatted(fit) : NULL;
    if (!rc && !root) {
        fc_cli_errorf(CMD, "%s: not JSON", path);
        rc = FC_EXIT_FORMAT;
    } else if (!rc && !fit_text) {
        fc_cli_errorf(CMD,
                      "%s: no \"fit\" object (the report has no lognormal fit: too few "
                      "particles?); give --feed",
                      path);
        rc = FC_EXIT_FORMAT;
    } else if (!rc) {
        fc_status st = fc_feed_parse_json(fit_text, path, NULL, feed, name, name_len, &err);
        if (st != FC_OK)
            rc = fc_cli_fail(CMD, st, &err);
    }
    free(fit_text);
    cJSON_Delete(root);
    free(path);
    return rc;
}

/* The advice in plain words. */
static void advice_text(const fc_belt_frame *pool, const fc_belt_advice *ad, char *out, size_t len)
{
    if (ad->omega_opt >= pool->omega_lo && ad->omega_opt <= pool->omega_hi) {
        snprintf(out, len,
                 "the belt carries omega = %.2f, the optimum is %.2f: within the measurement's "
                 "interval [%.2f, %.2f], keep the feed rate (free coverage %.1f %%, at best "
                 "%.1f %%)",
                 ad->omega, ad->omega_opt, pool->omega_lo, pool->omega_hi,
                 100 * ad->rho_free_observed, 100 * ad->rho_free_max);
        return;
    }
    snprintf(out, len,
             "the belt carries omega = %.2f, the optimum is %.2f: %s the feed rate by %.0f %% to "
             "raise free coverage from %.1f %% to %.1f %%",
             ad->omega, ad->omega_opt, ad->feed_change < 0 ? "reduce" : "increase",
             100 * fabs(ad->feed_change), 100 * ad->rho_free_observed, 100 * ad->rho_free_max);
}

static void add_figures(cJSON *o, const fc_belt_frame *f)
{
    cJSON_AddNumberToObject(o, "covered", f->covered);
    cJSON_AddNumberToObject(o, "omega", f->omega);
    cJSON_AddNumberToObject(o, "omega_se", f->omega_se);
    cJSON *ci = cJSON_AddArrayToObject(o, "omega_ci");
    cJSON_AddItemToArray(ci, cJSON_CreateNumber(f->omega_lo));
    cJSON_AddItemToArray(ci, isfinite(f->omega_hi) ? cJSON_CreateNumber(f->omega_hi)
                                                   : cJSON_CreateNull());
    cJSON_AddNumberToObject(o, "rho_free", f->rho_free);
    cJSON_AddNumberToObject(o, "rho_free_se", f->rho_free_se);
    cJSON_AddNumberToObject(o, "n_free", f->n_free);
    cJSON_AddNumberToObject(o, "n_free_per_area", f->n_free_per_area);
    cJSON_AddNumberToObject(o, "components", (double)f->components);
    cJSON_AddNumberToObject(o, "free_components", (double)f->free_components);
    cJSON_AddNumberToObject(o, "border_components", (double)f->border_components);
}

static cJSON *json_report(const belt_args *a, const frames *fs, const fc_belt_frame *pool,
                          const fc_belt_advice *ad, const char *advice, const char *feed_name)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "feedcov_version", fc_version());
    cJSON_AddStringToObject(root, "area_unit", a->mm_per_px > 0 ? "mm^2" : "px^2");
    cJSON_AddNumberToObject(root, "solidity_min", a->bo.solidity_min);
    cJSON_AddNumberToObject(root, "level", a->bo.level);
    cJSON *imgs = cJSON_AddArrayToObject(root, "images");
    for (size_t i = 0; i < fs->n; i++) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "image", fs->v[i].name);
        cJSON_AddNumberToObject(o, "index", (double)fs->v[i].index);
        cJSON_AddNumberToObject(o, "width", fs->v[i].width);
        cJSON_AddNumberToObject(o, "height", fs->v[i].height);
        add_figures(o, &fs->v[i].fig);
        cJSON_AddNumberToObject(o, "seconds", fs->v[i].seconds);
        cJSON_AddItemToArray(imgs, o);
    }
    cJSON_AddNumberToObject(root, "frames", (double)fs->n);
    add_figures(root, pool);
    if (ad) {
        cJSON_AddStringToObject(root, "feed", feed_name);
        cJSON_AddNumberToObject(root, "rho_free_predicted", ad->rho_free_predicted);
        cJSON_AddNumberToObject(root, "omega_opt", ad->omega_opt);
        cJSON_AddNumberToObject(root, "rho_free_max", ad->rho_free_max);
        cJSON_AddNumberToObject(root, "feed_change", ad->feed_change);
        cJSON_AddNumberToObject(root, "rho_free_gain", ad->rho_free_gain);
        if (isfinite(ad->free_per_s_now)) {
            cJSON_AddNumberToObject(root, "belt_width_m", a->width);
            cJSON_AddNumberToObject(root, "belt_speed_m_per_s", a->speed);
            cJSON_AddNumberToObject(root, "free_particles_per_s", ad->free_per_s_now);
            cJSON_AddNumberToObject(root, "free_particles_per_s_at_opt", ad->free_per_s_opt);
            cJSON_AddNumberToObject(root, "free_particles_per_s_gain",
                                    ad->free_per_s_opt - ad->free_per_s_now);
        }
        cJSON_AddStringToObject(root, "advice", advice);
    }
    return root;
}

static void text_report(FILE *fp, const belt_args *a, const frames *fs, const fc_belt_frame *pool,
                        const fc_belt_advice *ad, const char *advice)
{
    const char *unit = a->mm_per_px > 0 ? "mm^2" : "px^2";
    fprintf(fp, "# feedcov belt %s: %zu frames; omega interval at %g; free: solidity >= %g\n",
            fc_version(), fs->n, a->bo.level, a->bo.solidity_min);
    fprintf(fp, "%-32s %8s %8s %18s %9s %14s\n", "frame", "covered", "omega", "omega interval",
            "rho_free", "free per area");
    for (size_t i = 0; i < fs->n; i++) {
        const fc_belt_frame *f = &fs->v[i].fig;
        fprintf(fp, "%-32s %8.4f %8.4f   [%6.4f, %6.4f] %9.4f %11.4g/%s\n", fs->v[i].name,
                f->covered, f->omega, f->omega_lo, f->omega_hi, f->rho_free, f->n_free_per_area,
                unit);
    }
    fprintf(fp, "%-32s %8.4f %8.4f   [%6.4f, %6.4f] %9.4f %11.4g/%s\n", "pooled", pool->covered,
            pool->omega, pool->omega_lo, pool->omega_hi, pool->rho_free, pool->n_free_per_area,
            unit);
    if (!ad)
        return;
    fprintf(fp, "\nrho_free predicted at omega %.4f: %.4f (observed %.4f)\n", ad->omega,
            ad->rho_free_predicted, ad->rho_free_observed);
    fprintf(fp, "omega_opt %.4f, rho_free_max %.4f, feed change %+.1f %%\n", ad->omega_opt,
            ad->rho_free_max, 100 * ad->feed_change);
    if (isfinite(ad->free_per_s_now))
        fprintf(fp, "free particles per second: %.4g now, %.4g at the optimum (%+.4g)\n",
                ad->free_per_s_now, ad->free_per_s_opt, ad->free_per_s_opt - ad->free_per_s_now);
    fprintf(fp, "advice: %s\n", advice);
}

/* Writes the report (text or JSON) and the HTML page. Returns 0 or an exit code. */
static int write_outputs(const belt_args *a, const frames *fs, const fc_belt_frame *pool,
                         const fc_belt_advice *ad, const char *advice, const char *feed_name)
{
    fc_cli_out out, page;
    memset(&page, 0, sizeof page);
    if (!fc_cli_out_open(&out, CMD, a->output))
        return FC_EXIT_WRITE;
    if (a->html && !fc_cli_out_open(&page, CMD, a->html)) {
        fc_cli_out_abort(&out);
        return FC_EXIT_WRITE;
    }
    if (a->json) {
        cJSON *root = json_report(a, fs, pool, ad, advice, feed_name);
        char *s = root ? cJSON_Print(root) : NULL;
        cJSON_Delete(root);
        if (!s) {
            fc_cli_out_abort(&out);
            if (a->html)
                fc_cli_out_abort(&page);
            fc_cli_errorf(CMD, "out of memory");
            return FC_EXIT_INTERNAL;
        }
        fprintf(out.fp, "%s\n", s);
        free(s);
    } else {
        text_report(out.fp, a, fs, pool, ad, advice);
    }
    if (a->html) {
        belt_html_input in = {fs->v,
                              fs->n,
                              pool,
                              ad,
                              ad ? advice : NULL,
                              feed_name,
                              a->mm_per_px > 0 ? "mm^2" : "px^2",
                              a->bo.level};
        belt_html_write(page.fp, &in);
    }
    /* both outputs or neither */
    if (a->html && !fc_cli_out_commit(&page, CMD)) {
        fc_cli_out_abort(&out);
        return FC_EXIT_WRITE;
    }
    return fc_cli_out_commit(&out, CMD) ? 0 : FC_EXIT_WRITE;
}

int fc_cmd_belt(int argc, char **argv)
{
    belt_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    fc_cli_paths ps = {0};
    fc_cli_paths_add(&ps,
                     a.output ? "-o"
                     : a.json ? "the JSON"
                              : "the report",
                     a.output ? a.output : "-", 0, 0);
    fc_cli_paths_add(&ps, "--html", a.html, 0, 0);
    fc_cli_paths_add(&ps, "--video", a.video, 0, 1);
    fc_cli_paths_add(&ps, "--feed", a.feed, 0, 1);
    fc_cli_paths_add(&ps, "--report", a.report, 1, 1);
    for (int i = 0; i < a.nimages; i++)
        fc_cli_paths_add(&ps, NULL, a.images[i], 0, 1);
    if ((rc = fc_cli_paths_check(CMD, &ps)) != 0)
        return rc;
    fc_feed *feed = NULL;
    char feed_name[256] = "";
    if ((a.feed || a.report) && (rc = load_feed(&a, &feed, feed_name, sizeof feed_name)) != 0)
        return rc;
    frames fs = {0};
    int first = measure_all(&a, &fs);
    fc_belt_frame pool;
    fc_belt_advice ad;
    char advice[400] = "";
    fc_belt_frame *figs = fs.n ? malloc(fs.n * sizeof *figs) : NULL;
    if (fs.n == 0) {
        if (!first)
            fc_cli_errorf(CMD, "no frame was measured");
        rc = first ? first : FC_EXIT_NO_PARTICLES;
        goto done;
    }
    if (!figs) {
        fc_cli_errorf(CMD, "out of memory");
        rc = FC_EXIT_INTERNAL;
        goto done;
    }
    for (size_t i = 0; i < fs.n; i++)
        figs[i] = fs.v[i].fig;
    fc_error err;
    fc_status st = fc_belt_pool(fs.n, figs, &a.bo, &pool, &err);
    if (st != FC_OK) {
        rc = fc_cli_fail(CMD, st, &err);
        goto done;
    }
    if (!(pool.covered > 0) || pool.components == 0) {
        fc_cli_errorf(CMD,
                      "no particle in any of the %zu frames: the belt is empty, or the "
                      "particles do not stand out from it (try --threshold)",
                      fs.n);
        rc = FC_EXIT_NO_PARTICLES;
        goto done;
    }
    if (feed) {
        fc_capacity_feeder fd = {a.width * a.speed, 0, 0};
        st = fc_belt_advise(feed, pool.omega, pool.rho_free, a.width > 0 ? &fd : NULL, &ad, &err);
        if (st != FC_OK) {
            rc = fc_cli_fail(CMD, st, &err);
            goto done;
        }
        advice_text(&pool, &ad, advice, sizeof advice);
    }
    rc = write_outputs(&a, &fs, &pool, feed ? &ad : NULL, advice, feed_name);
done:
    fc_feed_free(feed);
    free(figs);
    free(fs.v);
    return rc ? rc : first;
}

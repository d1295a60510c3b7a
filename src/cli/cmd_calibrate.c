/* feedcov calibrate: a camera's matrix and lens distortion from photos of printed
 * chessboards, into a camera file for measure/analyze --camera. GPL-3.0-or-later. */
#define _GNU_SOURCE
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "measure_run.h"
#include "outputs.h"
#include "feedcov/image.h"

static const char *CMD = "calibrate";

static void usage(FILE *fp)
{
    fputs("Usage: feedcov calibrate PHOTO... --chessboard COLSxROWS:SQUARE_MM -o camera.json\n"
          "\n"
          "Estimates the camera matrix and lens distortion (OpenCV calibrateCamera, Zhang's\n"
          "method) from photos of printed chessboards taken with one camera at one zoom and\n"
          "image size: every board found in every photo is a view; give at least 3 views at\n"
          "different angles and places, boards reaching the photo's corners. Writes the\n"
          "camera file (JSON, see docs/cli.md) that measure and analyze take with --camera,\n"
          "and on stdout each photo's boards and residual, then the fit.\n"
          "\n"
          "Options:\n"
          "  --chessboard COLSxROWS:SQUARE_MM  the boards' inner corners and square size\n"
          "  --boards N            exactly N boards per photo (1-8; default any)\n"
          "  -o, --output FILE     the camera file (required; written whole or not at all)\n"
          "  --max-pixels N        largest photo accepted (default 250000000)\n"
          "  --threads N           decoding threads (default all cores)\n"
          "  -q, --quiet           no per-photo lines\n"
          "\n"
          "Exit status: 0 success, 2 usage, 3 fewer than 3 boards found in all, photos of\n"
          "different sizes, or a fit worse than 1 px rms, 4 a photo cannot be read, 5 a\n"
          "photo is malformed, 6 the camera file cannot be written.\n",
          fp);
}

enum { OPT_CHESSBOARD = 1000, OPT_BOARDS, OPT_MAX_PIXELS, OPT_THREADS };

typedef struct calibrate_args {
    const char *output;
    int quiet;
    fc_image_options opt;
} calibrate_args;

/* Returns -1 to go on, else an exit code. */
static int parse_args(int argc, char **argv, calibrate_args *a)
{
    static const struct option longopts[] = {
        {"chessboard", required_argument, NULL, OPT_CHESSBOARD},
        {"boards", required_argument, NULL, OPT_BOARDS},
        {"output", required_argument, NULL, 'o'},
        {"max-pixels", required_argument, NULL, OPT_MAX_PIXELS},
        {"threads", required_argument, NULL, OPT_THREADS},
        {"quiet", no_argument, NULL, 'q'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    memset(a, 0, sizeof *a);
    fc_image_options_default(&a->opt);
    unsigned long long u;
    opterr = 0;
    optind = 1;
    int c;
    while ((c = getopt_long(argc, argv, ":ho:q", longopts, NULL)) != -1) {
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
        case OPT_CHESSBOARD: {
            int r = fc_run_parse_chessboard(CMD, optarg, &a->opt.target);
            if (r >= 0)
                return r;
            break;
        }
        case OPT_BOARDS: {
            int r = fc_run_parse_boards(CMD, optarg, &a->opt.target);
            if (r >= 0)
                return r;
            break;
        }
        case OPT_MAX_PIXELS:
            if (!fc_cli_parse_size(CMD, "--max-pixels", optarg, ~0ULL, &u))
                return FC_EXIT_USAGE;
            if (u == 0) {
                fc_cli_errorf(CMD, "--max-pixels: must be positive");
                return FC_EXIT_INVALID;
            }
            a->opt.max_pixels = u;
            break;
        case OPT_THREADS:
            if (!fc_cli_parse_size(CMD, "--threads", optarg, 1024, &u))
                return FC_EXIT_USAGE;
            a->opt.threads = (int)u;
            break;
        case ':':
            fc_cli_errorf(CMD, "option %s needs a value (see feedcov calibrate --help)",
                          argv[optind - 1]);
            return FC_EXIT_USAGE;
        default:
            fc_cli_bad_option(CMD, longopts, argv[optind - 1]);
            return FC_EXIT_USAGE;
        }
    }
    if (a->opt.target.kind == FC_IMAGE_TARGET_NONE) {
        fc_cli_errorf(CMD, "give --chessboard COLSxROWS:SQUARE_MM (the boards in the photos)");
        return FC_EXIT_USAGE;
    }
    if (!a->output) {
        fc_cli_errorf(CMD, "give -o camera.json (the camera file to write)");
        return FC_EXIT_USAGE;
    }
    if (optind >= argc) {
        fc_cli_errorf(CMD, "no photo given (see feedcov calibrate --help)");
        return FC_EXIT_USAGE;
    }
    return -1;
}

/* Each photo's boards and residual on stdout. */
static void print_views(char *const *photos, size_t n, const fc_image_camera_view *v)
{
    for (size_t i = 0; i < n; i++) {
        if (v[i].boards > 0 && v[i].rms_px > 0)
            printf("%s: %d board(s), rms %.4f px\n", photos[i], v[i].boards, v[i].rms_px);
        else if (v[i].boards > 0)
            printf("%s: %d board(s)\n", photos[i], v[i].boards);
        else
            printf("%s: not used: %s\n", photos[i], v[i].reason);
    }
}

int fc_cmd_calibrate(int argc, char **argv)
{
    calibrate_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    char *const *photos = argv + optind;
    const size_t n = (size_t)(argc - optind);
    fc_cli_paths ps = {0}; /* the camera file over no photo */
    fc_cli_paths_add(&ps, "-o", a.output, 0, 0);
    for (size_t i = 0; i < n; i++)
        fc_cli_paths_add(&ps, NULL, photos[i], 0, 1);
    if ((rc = fc_cli_paths_check(CMD, &ps)) != 0)
        return rc;
    fc_image_camera_view *views = calloc(n, sizeof *views);
    if (!views) {
        fc_cli_errorf(CMD, "out of memory");
        return FC_EXIT_INTERNAL;
    }
    fc_image_camera cam;
    fc_error err = {0};
    fc_status st = fc_image_calibrate_camera((const char *const *)photos, n, &a.opt.target, &a.opt,
                                             &cam, views, &err);
    if (!a.quiet && (st == FC_OK || st == FC_EINVAL))
        print_views(photos, n, views);
    free(views);
    if (st != FC_OK)
        return fc_cli_fail(CMD, st, &err);
    char *json = NULL;
    if ((st = fc_image_camera_to_json(&cam, &json, &err)) != FC_OK)
        return fc_cli_fail(CMD, st, &err);
    fc_cli_out o;
    if (!fc_cli_out_open(&o, CMD, a.output)) {
        free(json);
        return FC_EXIT_WRITE;
    }
    const size_t len = strlen(json);
    const int ok = fwrite(json, 1, len, o.fp) == len && fputc('\n', o.fp) != EOF;
    free(json);
    if (!ok) {
        fc_cli_errorf(CMD, "%s: write error", a.output);
        fc_cli_out_abort(&o);
        return FC_EXIT_WRITE;
    }
    if (!fc_cli_out_commit(&o, CMD))
        return FC_EXIT_WRITE;
    printf("camera: %d x %d px, %d views, rms %.4f px; fx %.6g fy %.6g cx %.6g cy %.6g px; "
           "k1 %.6g k2 %.6g p1 %.6g p2 %.6g k3 %.6g\n",
           cam.width, cam.height, cam.views, cam.rms_px, cam.fx, cam.fy, cam.cx, cam.cy, cam.k1,
           cam.k2, cam.p1, cam.p2, cam.k3);
    return FC_EXIT_OK;
}

/* feedcov measure: particles' area and convex-hull perimeter from photos. GPL-3.0-or-later. */
#define _GNU_SOURCE
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "outputs.h"
#include "measure_run.h"
#include "review.h"
#include "feedcov/image.h"
#include "feedcov/outline.h"
#include "feedcov/version.h"

static const char *CMD = "measure";

static void usage(FILE *fp)
{
    fputs("Usage: feedcov measure IMAGE... [--scale MM_PER_PX | --dpi DPI] -o particles.csv\n"
          "                       [--overlay overlay.png] [OPTIONS]\n"
          "\n"
          "Finds the particles in photos or scans of a sample spread on a tray or sheet\n"
          "(PNG, JPEG or TIFF; 8 or 16 bit; grey or colour) and writes one CSV row per\n"
          "particle: its area and convex-hull perimeter, measured to sub-pixel precision\n"
          "from the grey levels. The columns area and hull_perimeter (mm^2 and mm with a\n"
          "scale, else px^2 and px) and weight are read by feedcov predict --particles.\n"
          "\n"
          "Columns: image,id,cx_px,cy_px,area_px,hull_perimeter_px,area_mm2,\n"
          "hull_perimeter_mm,area,hull_perimeter,shape_factor,hull_area,solidity,feret_max,\n"
          "feret_min,eq_diameter,aspect_ratio,border,weight (hull_area, feret_*, eq_diameter\n"
          "calibrated like area and hull_perimeter; area_mm2 and hull_perimeter_mm empty\n"
          "without a scale). Comment lines (#) report, per image, which stages ran and why.\n"
          "\n"
          "Options:\n"
          "  --scale MM_PER_PX     pixel size in mm (1e-100 to 1e100)\n"
          "  --dpi DPI             scan resolution (> 0): pixel size 25.4 / DPI mm\n"
          "  --chessboard COLSxROWS:SQUARE_MM[:BORDER_MM]  units from printed chessboards\n"
          "                        on the tray (inner corners, e.g. 6x4:4 for 7 x 5 squares\n"
          "                        of 4 mm; border: its white margin, default one square):\n"
          "                        every board found, one homography to the tray fitted,\n"
          "                        each particle measured on the tray plane in mm; the\n"
          "                        boards are never particles; instead of --scale, --dpi\n"
          "  --aruco DICT:SIZE_MM[:MARGIN_MM]  units from printed ArUco markers instead\n"
          "                        (OpenCV dictionary, e.g. 4X4_50:20 for markers of 20 mm;\n"
          "                        margin: their white border, default one cell): each\n"
          "                        marker's 4 corners enter the same fit; 2 to 8 markers\n"
          "  --boards N            with --chessboard or --aruco: exactly N boards or markers\n"
          "                        (1-8; default any)\n"
          "  --camera FILE         with a target: undo the lens distortion calibrated by\n"
          "                        feedcov calibrate (outlines and corners, not the image)\n",
          fp);
    fputs("  -o, --output FILE     the CSV (whole or not at all; default standard output)\n"
          "  --overlay FILE        PNG of the photo with kept outlines and ids (green),\n"
          "                        blobs too small (red), cut by the border (orange),\n"
          "                        split cuts (magenta); with several images, a directory\n"
          "                        that gets one IMAGE-NAME.overlay.png per image\n"
          "  --outlines FILE       every kept particle's true (non-convex) outline, one per\n"
          "                        line: x1 y1 x2 y2 ... in mm with a scale, else px (image\n"
          "                        frame), :W its weight as in the CSV, then '# IMAGE ID' as\n"
          "                        in the CSV; the 0.5 level of its coverage, as feedcov\n"
          "                        simulate --particles reads it\n"
          "  --edits FILE          leave out the particles rejected in analyze's report page\n"
          "                        (its edits.json; same images and options, else exit 13)\n"
          "  --threshold T         colour distance from the background that separates\n"
          "                        particles, as a fraction of full scale (default: Otsu,\n"
          "                        raised above the background noise)\n"
          "  --min-area PX         reject blobs of fewer pixels (default 20)\n"
          "  --split auto|on|off   split touching particles: where evident (default),\n"
          "                        also at shallow necks, never\n"
          "  --background auto|on|off  which colour is the background: the median colour,\n"
          "                        unless another clearly looks like it (the particles\n"
          "                        are islands in it: a tray more than half covered;\n"
          "                        default), the colour that looks most like it, the median\n"
          "  --faint auto|on|off   look for particles too faint for the threshold in the\n"
          "                        image smoothed by 1 px (default and on), or not\n"
          "  --texture auto|on|off fill whole the textured particles the threshold finds in\n"
          "                        pieces, from the image smoothed by 2 px (default and\n"
          "                        on), or not\n"
          "  --grow auto|on|off    grow the blobs into the pixels connected to them just\n"
          "                        below the threshold (half of it, in the image smoothed\n"
          "                        by 1 px), not shadow-like: colour images with the\n"
          "                        shadow test (default and on), or not\n"
          "  --pile on|off         a pile with no tray in view (gravel, pebbles): part it\n"
          "                        along the dark gaps between the particles, measured by\n"
          "                        pixel counts (on), or threshold against the tray (off,\n"
          "                        default)\n"
          "  --shadows auto|on|off measure particles that hold a cast shadow against the\n"
          "                        shadow and part particles that shadows join (default\n"
          "                        and on), or not\n"
          "  --lighting auto|on|off  correct uneven lighting: when detected (default),\n"
          "                        always, never\n"
          "  --edge-select auto|on|off  choose boundary points by their neighbours'\n"
          "                        coverage (unbiased by noise): when the noise exceeds\n"
          "                        0.03 of the contrast (default), always, never\n"
          "  --luma-edges auto|on|off  locate colour particles' edges in the luma\n"
          "                        (brightness): when the JPEG stores the colour at a\n"
          "                        lower resolution, as 4:2:0 does (default), always, never\n"
          "  --keep-border         keep particles cut by the border (border=1, weight=0)\n",
          fp);
    fprintf(fp,
            "  --no-curvature        leave sharp curved outlines' hulls as the boundary\n"
            "                        points give them (by default each vertex on a curved\n"
            "                        part moves out by %g px times the curvature there)\n",
            FC_IMAGE_CURVATURE_BETA);
    fputs("  --pixel               plain pixel counts and pixel-centre hulls (comparison)\n"
          "  --ring PX|auto        coverage ring width, 1-8 (default auto: 2, or about 3x the\n"
          "                        blur sigma where most outlines are blurred)\n"
          "  --max-pixels N        refuse larger images (default 250000000)\n"
          "  --threads N           threads (default: all cores)\n"
          "  -q, --quiet           no per-image summary on standard error\n"
          "  -h, --help            this help\n"
          "\n"
          "With several images, an image that cannot be measured is reported and skipped;\n"
          "the others are written and the exit code is that of the first failure.\n"
          "Exit codes: 0 success, 2 usage, 3 invalid value, 4 unreadable file,\n"
          "5 malformed or truncated image, 6 output not written, 8 image over the pixel\n"
          "limit, 9 unsupported image format, 10 no particles found, 11 no background\n"
          "(the foreground covers the image), 12 calibration target refused (no board or\n"
          "fewer than 2 markers, one cut by the frame, not --boards N of them, boards or\n"
          "markers that disagree), 13 --edits made on another image or segmentation.\n",
          fp);
}

enum {
    OPT_SCALE = 1000,
    OPT_DPI,
    OPT_CHESSBOARD,
    OPT_ARUCO,
    OPT_BOARDS,
    OPT_OVERLAY,
    OPT_OUTLINES,
    OPT_THRESHOLD,
    OPT_MIN_AREA,
    OPT_SPLIT,
    OPT_BACKGROUND,
    OPT_LIGHTING,
    OPT_FAINT,
    OPT_TEXTURE,
    OPT_GROW,
    OPT_PILE,
    OPT_SHADOWS,
    OPT_EDGE_SELECT,
    OPT_LUMA_EDGES,
    OPT_KEEP_BORDER,
    OPT_NO_CURVATURE,
    OPT_PIXEL,
    OPT_RING,
    OPT_MAX_PIXELS,
    OPT_THREADS,
    OPT_CAMERA,
    OPT_EDITS
};

typedef struct measure_args {
    double mm_per_px; /* 0: no scale */
    const char *output;
    const char *overlay;
    const char *outlines;
    int quiet;
    const char *camera_path; /* --camera, or NULL */
    const char *edits_path;  /* --edits, or NULL */
    fc_image_camera camera;
    fc_image_options opt;
} measure_args;

static int parse_switch(const char *opt, const char *v, fc_image_switch *out)
{
    if (strcmp(v, "auto") == 0)
        *out = FC_IMAGE_AUTO;
    else if (strcmp(v, "on") == 0 || strcmp(v, "always") == 0 || strcmp(v, "force") == 0)
        *out = FC_IMAGE_ON;
    else if (strcmp(v, "off") == 0 || strcmp(v, "never") == 0)
        *out = FC_IMAGE_OFF;
    else {
        fc_cli_errorf(CMD, "%s: '%s' is not one of auto, on, off", opt, v);
        return 0;
    }
    return 1;
}

/* Returns -1 to go on, else an exit code. */
static int parse_args(int argc, char **argv, measure_args *a)
{
    static const struct option longopts[] = {
        {"scale", required_argument, NULL, OPT_SCALE},
        {"dpi", required_argument, NULL, OPT_DPI},
        {"chessboard", required_argument, NULL, OPT_CHESSBOARD},
        {"aruco", required_argument, NULL, OPT_ARUCO},
        {"boards", required_argument, NULL, OPT_BOARDS},
        {"camera", required_argument, NULL, OPT_CAMERA},
        {"edits", required_argument, NULL, OPT_EDITS},
        {"output", required_argument, NULL, 'o'},
        {"overlay", required_argument, NULL, OPT_OVERLAY},
        {"outlines", required_argument, NULL, OPT_OUTLINES},
        {"threshold", required_argument, NULL, OPT_THRESHOLD},
        {"min-area", required_argument, NULL, OPT_MIN_AREA},
        {"split", required_argument, NULL, OPT_SPLIT},
        {"background", required_argument, NULL, OPT_BACKGROUND},
        {"lighting", required_argument, NULL, OPT_LIGHTING},
        {"faint", required_argument, NULL, OPT_FAINT},
        {"texture", required_argument, NULL, OPT_TEXTURE},
        {"grow", required_argument, NULL, OPT_GROW},
        {"pile", required_argument, NULL, OPT_PILE},
        {"shadows", required_argument, NULL, OPT_SHADOWS},
        {"edge-select", required_argument, NULL, OPT_EDGE_SELECT},
        {"luma-edges", required_argument, NULL, OPT_LUMA_EDGES},
        {"keep-border", no_argument, NULL, OPT_KEEP_BORDER},
        {"no-curvature", no_argument, NULL, OPT_NO_CURVATURE},
        {"pixel", no_argument, NULL, OPT_PIXEL},
        {"ring", required_argument, NULL, OPT_RING},
        {"max-pixels", required_argument, NULL, OPT_MAX_PIXELS},
        {"threads", required_argument, NULL, OPT_THREADS},
        {"quiet", no_argument, NULL, 'q'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    memset(a, 0, sizeof *a);
    fc_image_options_default(&a->opt);
    int have_scale = 0, have_dpi = 0, have_boards = 0, n_targets = 0;
    double v;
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
        case OPT_SCALE:
        case OPT_DPI:
            if (!fc_cli_parse_double(CMD, c == OPT_SCALE ? "--scale" : "--dpi", optarg, &v))
                return FC_EXIT_USAGE;
            if (!(v > 0.0)) {
                fc_cli_errorf(CMD, "%s: %g is not positive", c == OPT_SCALE ? "--scale" : "--dpi",
                              v);
                return FC_EXIT_INVALID;
            }
            if (c == OPT_SCALE) {
                have_scale = 1;
                a->mm_per_px = v;
            } else {
                have_dpi = 1;
                a->mm_per_px = 25.4 / v;
            }
            if (!fc_cli_check_pixel_size(CMD, c == OPT_DPI, v, a->mm_per_px))
                return FC_EXIT_INVALID;
            break;
        case OPT_ARUCO: {
            int r = fc_run_parse_aruco(CMD, optarg, &a->opt.target);
            if (r >= 0)
                return r;
            n_targets++;
            break;
        }
        case OPT_CHESSBOARD: {
            int r = fc_run_parse_chessboard(CMD, optarg, &a->opt.target);
            if (r >= 0)
                return r;
            n_targets++;
            break;
        }
        case OPT_BOARDS: {
            int r = fc_run_parse_boards(CMD, optarg, &a->opt.target);
            if (r >= 0)
                return r;
            have_boards = 1;
            break;
        }
        case OPT_CAMERA:
            a->camera_path = optarg;
            break;
        case OPT_EDITS:
            a->edits_path = optarg;
            break;
        case OPT_OVERLAY:
            a->overlay = optarg;
            break;
        case OPT_OUTLINES:
            a->outlines = optarg;
            break;
        case OPT_THRESHOLD:
            if (!fc_cli_parse_double(CMD, "--threshold", optarg, &v))
                return FC_EXIT_USAGE;
            if (!(v > 0.0 && v < 1.8)) {
                fc_cli_errorf(CMD, "--threshold: %g is outside (0, 1.8) (a fraction of full scale)",
                              v);
                return FC_EXIT_INVALID;
            }
            a->opt.threshold = v;
            break;
        case OPT_MIN_AREA:
            if (!fc_cli_parse_double(CMD, "--min-area", optarg, &v))
                return FC_EXIT_USAGE;
            if (!(v >= 1.0)) {
                fc_cli_errorf(CMD, "--min-area: %g must be >= 1 pixel", v);
                return FC_EXIT_INVALID;
            }
            a->opt.min_area_px = v;
            break;
        case OPT_SPLIT:
            if (!parse_switch("--split", optarg, &a->opt.split))
                return FC_EXIT_USAGE;
            break;
        case OPT_BACKGROUND:
            if (!parse_switch("--background", optarg, &a->opt.background))
                return FC_EXIT_USAGE;
            break;
        case OPT_FAINT:
            if (!parse_switch("--faint", optarg, &a->opt.faint))
                return FC_EXIT_USAGE;
            break;
        case OPT_TEXTURE:
            if (!parse_switch("--texture", optarg, &a->opt.texture))
                return FC_EXIT_USAGE;
            break;
        case OPT_GROW:
            if (!parse_switch("--grow", optarg, &a->opt.grow))
                return FC_EXIT_USAGE;
            break;
        case OPT_PILE:
            if (strcmp(optarg, "on") && strcmp(optarg, "off")) {
                fc_cli_errorf(CMD, "--pile: '%s' is neither on nor off", optarg);
                return FC_EXIT_USAGE;
            }
            a->opt.pile = strcmp(optarg, "on") ? FC_IMAGE_OFF : FC_IMAGE_ON;
            break;
        case OPT_SHADOWS:
            if (!parse_switch("--shadows", optarg, &a->opt.shadows))
                return FC_EXIT_USAGE;
            break;
        case OPT_LIGHTING:
            if (!parse_switch("--lighting", optarg, &a->opt.lighting))
                return FC_EXIT_USAGE;
            break;
        case OPT_EDGE_SELECT:
            if (!parse_switch("--edge-select", optarg, &a->opt.edge_select))
                return FC_EXIT_USAGE;
            break;
        case OPT_LUMA_EDGES:
            if (!parse_switch("--luma-edges", optarg, &a->opt.luma_edges))
                return FC_EXIT_USAGE;
            break;
        case OPT_KEEP_BORDER:
            a->opt.keep_border = 1;
            break;
        case OPT_NO_CURVATURE:
            a->opt.curvature = 0;
            break;
        case OPT_PIXEL:
            a->opt.subpixel = 0;
            break;
        case OPT_RING:
            if (strcmp(optarg, "auto") == 0) {
                a->opt.ring_px = 0;
                break;
            }
            if (strspn(optarg, "0123456789") != strlen(optarg) || !*optarg) {
                fc_cli_errorf(CMD, "--ring: '%s' is not auto or a whole number of px (1..8)",
                              optarg);
                return FC_EXIT_USAGE;
            }
            if (!fc_cli_parse_size(CMD, "--ring", optarg, 1000, &u))
                return FC_EXIT_USAGE;
            if (u < 1 || u > 8) {
                fc_cli_errorf(CMD, "--ring: %llu is outside 1..8", u);
                return FC_EXIT_INVALID;
            }
            a->opt.ring_px = (int)u;
            break;
        case OPT_MAX_PIXELS:
            if (!fc_cli_parse_size(CMD, "--max-pixels", optarg, 1ull << 40, &u))
                return FC_EXIT_USAGE;
            if (u < 1) {
                fc_cli_errorf(CMD, "--max-pixels: must be at least 1");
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
            fc_cli_errorf(CMD, "option %s needs a value (see feedcov measure --help)",
                          argv[optind - 1]);
            return FC_EXIT_USAGE;
        default:
            fc_cli_bad_option(CMD, longopts, argv[optind - 1]);
            return FC_EXIT_USAGE;
        }
    }
    if (have_scale && have_dpi) {
        fc_cli_errorf(CMD, "--scale and --dpi: give at most one");
        return FC_EXIT_USAGE;
    }
    if (n_targets > 1) {
        fc_cli_errorf(CMD, "--chessboard, --aruco: give one calibration target");
        return FC_EXIT_USAGE;
    }
    if ((have_scale || have_dpi) && a->opt.target.kind != FC_IMAGE_TARGET_NONE) {
        fc_cli_errorf(CMD, "--chessboard or --aruco gives the scale: no --scale or --dpi with it");
        return FC_EXIT_USAGE;
    }
    if (have_boards && a->opt.target.kind == FC_IMAGE_TARGET_NONE) {
        fc_cli_errorf(CMD, "--boards: give --chessboard or --aruco too");
        return FC_EXIT_USAGE;
    }
    if (a->camera_path && a->opt.target.kind == FC_IMAGE_TARGET_NONE) {
        fc_cli_errorf(CMD, "--camera: give --chessboard or --aruco too (the lens is undone on "
                           "the way to the tray plane)");
        return FC_EXIT_USAGE;
    }
    if (optind >= argc) {
        fc_cli_errorf(CMD, "no image given (see feedcov measure --help)");
        return FC_EXIT_USAGE;
    }
    if (a->camera_path) {
        int r = fc_run_read_camera(CMD, a->camera_path, &a->camera);
        if (r >= 0)
            return r;
        a->opt.camera = &a->camera;
    }
    a->opt.want_overlay = a->overlay != NULL;
    a->opt.want_outlines = a->outlines != NULL;
    return -1;
}

/* The outlines of one image's particles, one per line (see --outlines), in the library's
 * outline format (include/feedcov/outline.h); write errors are seen at the commit. */
static void write_outlines(FILE *fp, const char *image, const fc_image_result *res, double mm,
                           const unsigned char *keep)
{
    const int plane = fc_image_result_plane(res) != NULL; /* mm on the tray already */
    double f = mm > 0 && !plane ? mm : 1.0;
    size_t n = fc_image_result_count(res);
    const fc_particle *pt = fc_image_result_particles(res);
    for (size_t i = 0; i < n; i++) {
        if (keep && !keep[i]) /* rejected by --edits */
            continue;
        const double *xy;
        size_t m =
            plane ? fc_image_result_outline_mm(res, i, &xy) : fc_image_result_outline(res, i, &xy);
        /* the Miles-Lantuejoul weight, the CSV's: simulate's number fractions */
        fc_outline_write(fp, m, xy, f, pt[i].weight, image, i + 1, NULL);
    }
}

static int is_dir(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

/* DIR/BASENAME.overlay.png; malloc'd. */
static char *overlay_path(const char *dir, const char *image)
{
    const char *b = strrchr(image, '/');
    b = b ? b + 1 : image;
    size_t n = strlen(dir) + strlen(b) + 16;
    char *p = malloc(n);
    if (p)
        snprintf(p, n, "%s/%s.overlay.png", dir, b);
    return p;
}

static int write_overlay(const fc_image_result *res, const char *path)
{
    unsigned char *png = NULL;
    size_t len = 0;
    fc_error err = {{0}};
    fc_status st = fc_image_overlay_png(res, &png, &len, &err);
    if (st != FC_OK)
        return fc_cli_fail(CMD, st, &err);
    fc_cli_out o;
    if (!fc_cli_out_open(&o, CMD, path)) {
        free(png);
        return FC_EXIT_WRITE;
    }
    size_t w = fwrite(png, 1, len, o.fp);
    free(png);
    if (w != len) {
        fc_cli_errorf(CMD, "%s: write error", path);
        fc_cli_out_abort(&o);
        return FC_EXIT_WRITE;
    }
    return fc_cli_out_commit(&o, CMD) ? FC_EXIT_OK : FC_EXIT_WRITE;
}

int fc_cmd_measure(int argc, char **argv)
{
    measure_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    int nimg = argc - optind;
    char **images = argv + optind;
    if (a.overlay && nimg > 1 && !is_dir(a.overlay)) {
        fc_cli_errorf(CMD, "--overlay %s: with %d images, give an existing directory", a.overlay,
                      nimg);
        return FC_EXIT_USAGE;
    }
    if (a.overlay && nimg == 1 && strcmp(a.overlay, "-") == 0 && !a.output) {
        fc_cli_errorf(CMD, "--overlay -: standard output already carries the CSV");
        return FC_EXIT_USAGE;
    }
    fc_cli_paths ps = {0}; /* no output over another or over an image */
    fc_cli_paths_add(&ps, a.output ? "-o" : "the CSV", a.output ? a.output : "-", 0, 0);
    fc_cli_paths_add(&ps, "--outlines", a.outlines, 0, 0);
    if (nimg == 1)
        fc_cli_paths_add(&ps, "--overlay", a.overlay, 0, 0);
    for (int i = 0; i < nimg; i++) {
        if (nimg > 1)
            fc_cli_paths_add_in(&ps, "--overlay", a.overlay, images[i], ".overlay.png");
        fc_cli_paths_add(&ps, NULL, images[i], 0, 1);
    }
    fc_cli_paths_add(&ps, "--camera", a.camera_path, 0, 1);
    fc_cli_paths_add(&ps, "--edits", a.edits_path, 0, 1);
    if ((rc = fc_cli_paths_check(CMD, &ps)) != 0)
        return rc;
    fc_review_run ed = {NULL, a.edits_path, NULL, 0, 0};
    if ((rc = fc_review_read_edits(CMD, a.edits_path, &ed.edits)) >= 0)
        return rc;
    fc_cli_out out;
    if (!fc_cli_out_open(&out, CMD, a.output)) {
        fc_review_run_done(&ed, CMD);
        return FC_EXIT_WRITE;
    }
    fc_cli_out olines = {0};
    if (a.outlines) {
        if (a.output && strcmp(a.outlines, a.output) == 0) {
            fc_cli_errorf(CMD, "--outlines %s: the same file as the CSV", a.outlines);
            fc_cli_out_abort(&out);
            return FC_EXIT_USAGE;
        }
        if (strcmp(a.outlines, "-") == 0 && !a.output) {
            fc_cli_errorf(CMD, "--outlines -: standard output already carries the CSV");
            fc_cli_out_abort(&out);
            return FC_EXIT_USAGE;
        }
        if (!fc_cli_out_open(&olines, CMD, a.outlines)) {
            fc_cli_out_abort(&out);
            return FC_EXIT_WRITE;
        }
        const int mm = a.mm_per_px > 0 || a.opt.target.kind != FC_IMAGE_TARGET_NONE;
        fc_outline_write_header(olines.fp, fc_version(), mm ? "mm" : "px", NULL);
    }
    fc_run_csv_header(out.fp, a.mm_per_px, &a.opt.target,
                      a.opt.pile == FC_IMAGE_ON ? 2 : a.opt.subpixel);
    if (a.camera_path)
        fc_run_csv_camera(out.fp, a.camera_path, &a.camera);
    int first_fail = 0, measured = 0;
    for (int i = 0; i < nimg; i++) {
        fc_error err = {{0}};
        fc_image_result *res = NULL;
        fc_status st = fc_image_measure_file(images[i], &a.opt, &res, &err);
        int code = 0;
        if (st != FC_OK) {
            code = fc_cli_fail(CMD, st, &err);
        } else {
            const fc_image_report *r = fc_image_result_report(res);
            fc_run_csv_report(out.fp, images[i], r);
            fc_run_csv_calibration(out.fp, images[i], r);
            if (r->verdict == FC_IMAGE_NO_TARGET) {
                fc_cli_errorf(CMD, "%s: calibration target refused: %s", images[i],
                              r->verdict_reason);
                code = FC_EXIT_NO_TARGET;
            } else if (r->verdict == FC_IMAGE_NO_PARTICLES) {
                fc_cli_errorf(CMD, "%s: no particles found: %s", images[i], r->verdict_reason);
                code = FC_EXIT_NO_PARTICLES;
            } else if (r->verdict == FC_IMAGE_NO_BACKGROUND) {
                fc_cli_errorf(CMD, "%s: %s", images[i], r->verdict_reason);
                code = FC_EXIT_NO_BACKGROUND;
            } else {
                fc_run_review rv = {0};
                if (!fc_review_run_image(&ed, CMD, out.fp, images[i], res, a.mm_per_px, &rv)) {
                    fc_image_result_free(res);
                    break;
                }
                fc_run_csv_rows_kept(out.fp, images[i], res, a.mm_per_px, rv.keep);
                if (a.outlines)
                    write_outlines(olines.fp, images[i], res, a.mm_per_px, rv.keep);
                fc_review_free(&rv);
                measured++;
                if (!a.quiet)
                    fprintf(stderr,
                            "feedcov measure: %s: %zu particles (%zu blobs, %zu split, %zu at "
                            "the border, %zu too small), threshold %.4f, lighting %s, %.3f s\n",
                            images[i], r->particles, r->blobs, r->split_blobs, r->rejected_border,
                            r->rejected_small, r->threshold,
                            r->lighting_corrected ? "corrected" : "uniform",
                            r->seconds_decode + r->seconds_measure);
                if (r->segmentation_warning)
                    fc_cli_errorf(CMD, "warning: %s: %s", images[i], r->segmentation_reason);
                if (!a.quiet && r->calib.kind != FC_IMAGE_TARGET_NONE)
                    fprintf(stderr,
                            "feedcov measure: %s: %d %s, residual %.3f px rms, tilt "
                            "%.1f deg, pixel %.4g mm at the centre (%.4g to %.4g), area "
                            "uncertainty %.2f%% at most\n",
                            images[i], r->calib.boards, fc_run_target_noun(r->calib.kind),
                            r->calib.residual_rms_px, r->calib.tilt_deg, r->calib.mm_per_px_centre,
                            r->calib.mm_per_px_min, r->calib.mm_per_px_max,
                            100 * r->calib.area_uncertainty_max);
            }
            if (a.overlay) {
                char *op = nimg > 1 ? overlay_path(a.overlay, images[i]) : NULL;
                int orc = write_overlay(res, op ? op : a.overlay);
                free(op);
                if (orc && !code)
                    code = orc;
            }
        }
        fc_image_result_free(res);
        if (code && !first_fail)
            first_fail = code;
    }
    int erc = fc_review_run_done(&ed, CMD);
    if (!measured || erc) {
        fc_cli_out_abort(&out);
        if (a.outlines)
            fc_cli_out_abort(&olines);
        return erc ? erc : first_fail ? first_fail : FC_EXIT_NO_PARTICLES;
    }
    /* both files or neither: the outlines are committed only after the table */
    if (!fc_cli_out_commit(&out, CMD)) {
        if (a.outlines)
            fc_cli_out_abort(&olines);
        return FC_EXIT_WRITE;
    }
    if (a.outlines && !fc_cli_out_commit(&olines, CMD))
        return FC_EXIT_WRITE;
    return first_fail;
}

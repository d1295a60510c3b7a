/* feedcov measure: particles' area and convex-hull perimeter from photos. GPL-3.0-or-later. */
#define _GNU_SOURCE
#include <getopt.h>
#include <stddef.h>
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

/* The stages' switches and pile mode. */
static void usage_stages(FILE *fp)
{
    fputs("  --split auto|on|off   split touching particles: where evident (default),\n"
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
          "                        lower resolution, as 4:2:0 does (default), always, never\n",
          fp);
}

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
          "  --min-area PX         reject blobs of fewer pixels (default 20)\n",
          fp);
    usage_stages(fp);
    fputs("  --keep-border         keep particles cut by the border (border=1, weight=0)\n", fp);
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

static int is_dir(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

/* The stages' switches (auto, on, off): each option's name and its member. */
typedef struct switch_opt {
    int code;
    const char *name;
    size_t member; /* offset in fc_image_options */
} switch_opt;
static const switch_opt switches[] = {
    {OPT_SPLIT, "--split", offsetof(fc_image_options, split)},
    {OPT_BACKGROUND, "--background", offsetof(fc_image_options, background)},
    {OPT_FAINT, "--faint", offsetof(fc_image_options, faint)},
    {OPT_TEXTURE, "--texture", offsetof(fc_image_options, texture)},
    {OPT_GROW, "--grow", offsetof(fc_image_options, grow)},
    {OPT_SHADOWS, "--shadows", offsetof(fc_image_options, shadows)},
    {OPT_LIGHTING, "--lighting", offsetof(fc_image_options, lighting)},
    {OPT_EDGE_SELECT, "--edge-select", offsetof(fc_image_options, edge_select)},
    {OPT_LUMA_EDGES, "--luma-edges", offsetof(fc_image_options, luma_edges)},
};

/* What parse_args needs to know after the loop: which of the scale's options were given. */
typedef fc_run_units_given given;

/* --ring auto or 1..8 px. -1, or an exit code. */
static int parse_ring(const char *arg, int *ring_px)
{
    unsigned long long u;
    if (strcmp(arg, "auto") == 0) {
        *ring_px = 0;
        return -1;
    }
    if (strspn(arg, "0123456789") != strlen(arg) || !*arg) {
        fc_cli_errorf(CMD, "--ring: '%s' is not auto or a whole number of px (1..8)", arg);
        return FC_EXIT_USAGE;
    }
    if (!fc_cli_parse_size(CMD, "--ring", arg, 1000, &u))
        return FC_EXIT_USAGE;
    if (u < 1 || u > 8) {
        fc_cli_errorf(CMD, "--ring: %llu is outside 1..8", u);
        return FC_EXIT_INVALID;
    }
    *ring_px = (int)u;
    return -1;
}

/* The measurement's options: the scale, the calibration target and the pipeline's
 * settings. -1, or an exit code. */
static int parse_measurement(int c, const char *arg, measure_args *a, given *g)
{
    fc_image_options *o = &a->opt;
    unsigned long long u;
    for (size_t k = 0; k < sizeof switches / sizeof switches[0]; k++)
        if (switches[k].code == c)
            return fc_run_parse_switch(CMD, switches[k].name, arg,
                                       (fc_image_switch *)((char *)o + switches[k].member));
    switch (c) {
    case OPT_SCALE:
    case OPT_DPI:
        *(c == OPT_SCALE ? &g->scale : &g->dpi) = 1;
        return fc_run_parse_pixel_size(CMD, c == OPT_DPI, arg, &a->mm_per_px);
    case OPT_CHESSBOARD:
        g->targets++;
        return fc_run_parse_chessboard(CMD, arg, &o->target);
    case OPT_ARUCO:
        g->targets++;
        return fc_run_parse_aruco(CMD, arg, &o->target);
    case OPT_BOARDS:
        g->boards = 1;
        return fc_run_parse_boards(CMD, arg, &o->target);
    case OPT_CAMERA:
        a->camera_path = arg;
        return -1;
    case OPT_PILE:
        return fc_run_parse_pile(CMD, arg, &o->pile);
    case OPT_THRESHOLD:
        return fc_run_parse_threshold(CMD, arg, &o->threshold);
    case OPT_MIN_AREA:
        return fc_run_parse_min_area(CMD, arg, &o->min_area_px);
    case OPT_RING:
        return parse_ring(arg, &o->ring_px);
    case OPT_MAX_PIXELS:
        return fc_run_parse_max_pixels(CMD, arg, &o->max_pixels);
    case OPT_THREADS:
        if (!fc_cli_parse_size(CMD, "--threads", arg, 1024, &u))
            return FC_EXIT_USAGE;
        o->threads = (int)u;
        return -1;
    default:
        return FC_EXIT_INTERNAL;
    }
}

/* One option other than -h and getopt's errors: -1, or an exit code. */
static int parse_option(int c, const char *arg, measure_args *a, given *g)
{
    switch (c) {
    case 'o':
        a->output = arg;
        return -1;
    case 'q':
        a->quiet = 1;
        return -1;
    case OPT_OVERLAY:
        a->overlay = arg;
        return -1;
    case OPT_OUTLINES:
        a->outlines = arg;
        return -1;
    case OPT_EDITS:
        a->edits_path = arg;
        return -1;
    case OPT_KEEP_BORDER:
        a->opt.keep_border = 1;
        return -1;
    case OPT_NO_CURVATURE:
        a->opt.curvature = 0;
        return -1;
    case OPT_PIXEL:
        a->opt.subpixel = 0;
        return -1;
    default:
        return parse_measurement(c, arg, a, g);
    }
}

/* The options together: one scale, a target for --boards and --camera, an image; the
 * camera file read. -1, or an exit code. */
static int check_args(measure_args *a, const given *g, int nimages)
{
    const int u = fc_run_check_units(CMD, g, &a->opt.target, a->camera_path != NULL,
                                     " (the lens is undone on the way to the tray plane)");
    if (u >= 0)
        return u;
    if (nimages == 0) {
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
    given g = {0, 0, 0, 0};
    opterr = 0;
    optind = 1;
    int c, rc;
    while ((c = getopt_long(argc, argv, ":ho:q", longopts, NULL)) != -1) {
        if (c == 'h') {
            usage(stdout);
            return FC_EXIT_OK;
        }
        if (c == ':') {
            fc_cli_errorf(CMD, "option %s needs a value (see feedcov measure --help)",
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
    return check_args(a, &g, argc - optind);
}

/* Outputs that would overwrite each other or an image, refused before any work. 0, or an
 * exit code. */
static int check_outputs(const measure_args *a, char **images, int nimg)
{
    if (a->overlay && nimg > 1 && !is_dir(a->overlay)) {
        fc_cli_errorf(CMD, "--overlay %s: with %d images, give an existing directory", a->overlay,
                      nimg);
        return FC_EXIT_USAGE;
    }
    if (a->overlay && nimg == 1 && strcmp(a->overlay, "-") == 0 && !a->output) {
        fc_cli_errorf(CMD, "--overlay -: standard output already carries the CSV");
        return FC_EXIT_USAGE;
    }
    fc_cli_paths ps = {0}; /* no output over another or over an image */
    fc_cli_paths_add(&ps, a->output ? "-o" : "the CSV", a->output ? a->output : "-", 0, 0);
    fc_cli_paths_add(&ps, "--outlines", a->outlines, 0, 0);
    if (nimg == 1)
        fc_cli_paths_add(&ps, "--overlay", a->overlay, 0, 0);
    for (int i = 0; i < nimg; i++) {
        if (nimg > 1)
            fc_cli_paths_add_in(&ps, "--overlay", a->overlay, images[i], ".overlay.png");
        fc_cli_paths_add(&ps, NULL, images[i], 0, 1);
    }
    fc_cli_paths_add(&ps, "--camera", a->camera_path, 0, 1);
    fc_cli_paths_add(&ps, "--edits", a->edits_path, 0, 1);
    return fc_cli_paths_check(CMD, &ps);
}

/* The CSV (with its header) and, with --outlines, the outline file (with its header),
 * each written whole or not at all. 0, or an exit code. */
static int open_outputs(const measure_args *a, fc_cli_out *out, fc_cli_out *olines)
{
    if (!fc_cli_out_open(out, CMD, a->output))
        return FC_EXIT_WRITE;
    if (a->outlines) {
        if (a->output && strcmp(a->outlines, a->output) == 0) {
            fc_cli_errorf(CMD, "--outlines %s: the same file as the CSV", a->outlines);
            fc_cli_out_abort(out);
            return FC_EXIT_USAGE;
        }
        if (strcmp(a->outlines, "-") == 0 && !a->output) {
            fc_cli_errorf(CMD, "--outlines -: standard output already carries the CSV");
            fc_cli_out_abort(out);
            return FC_EXIT_USAGE;
        }
        if (!fc_cli_out_open(olines, CMD, a->outlines)) {
            fc_cli_out_abort(out);
            return FC_EXIT_WRITE;
        }
        const int mm = a->mm_per_px > 0 || a->opt.target.kind != FC_IMAGE_TARGET_NONE;
        fc_outline_write_header(olines->fp, fc_version(), mm ? "mm" : "px", NULL);
    }
    fc_run_csv_header(out->fp, a->mm_per_px, &a->opt.target,
                      a->opt.pile == FC_IMAGE_ON ? 2 : a->opt.subpixel);
    if (a->camera_path)
        fc_run_csv_camera(out->fp, a->camera_path, &a->camera);
    return 0;
}

/* --edits after the run: the exit code of the image whose review failed (its message said;
 * no image measured after it), else whether every entry was for an image measured (0, or
 * FC_EXIT_EDITS after a message). */
static int edits_verdict(const fc_edits *edits, const fc_run_image *info, int nimg)
{
    for (int i = 0; i < nimg; i++)
        if (info[i].review_failed)
            return info[i].code;
    return fc_review_check_edits(CMD, edits, info, nimg);
}

int fc_cmd_measure(int argc, char **argv)
{
    measure_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    int nimg = argc - optind;
    char **images = argv + optind;
    if ((rc = check_outputs(&a, images, nimg)) != 0)
        return rc;
    fc_edits *edits = NULL;
    if ((rc = fc_review_read_edits(CMD, a.edits_path, &edits)) >= 0)
        return rc;
    fc_run_image *info = calloc((size_t)nimg, sizeof *info);
    if (!info) {
        fc_cli_errorf(CMD, "out of memory");
        fc_edits_free(edits);
        return FC_EXIT_INTERNAL;
    }
    fc_cli_out out, olines = {0};
    if ((rc = open_outputs(&a, &out, &olines)) != 0) {
        fc_edits_free(edits);
        free(info);
        return rc;
    }
    const fc_run_edits review = {edits, a.edits_path};
    fc_run_spec spec = {CMD,
                        &a.opt,
                        a.mm_per_px,
                        a.opt.threads,
                        out.fp,
                        a.outlines ? olines.fp : NULL,
                        a.overlay,
                        nimg > 1 ? FC_RUN_OVERLAY_BASENAME : FC_RUN_OVERLAY_FILE,
                        0,
                        !a.quiet,
                        0,
                        a.edits_path ? &review : NULL,
                        1};
    int measured = fc_run_measure(&spec, images, nimg, info);
    int first_fail = 0;
    for (int i = 0; i < nimg && !first_fail; i++)
        first_fail = info[i].code;
    const int erc = edits ? edits_verdict(edits, info, nimg) : 0;
    fc_edits_free(edits);
    fc_run_images_free(info, nimg);
    free(info);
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

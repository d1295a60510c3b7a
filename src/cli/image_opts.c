/* feedcov command line: the image options measure, analyze, belt and calibrate share.
 * GPL-3.0-or-later. */
#include "image_opts.h"

#include <stdio.h>
#include <string.h>

#include "cli.h"

int fc_run_parse_pixel_size(const char *cmd, int dpi, const char *text, double *mm_per_px)
{
    const char *opt = dpi ? "--dpi" : "--scale";
    double v;
    if (!fc_cli_parse_double(cmd, opt, text, &v))
        return FC_EXIT_USAGE;
    if (!(v > 0.0)) {
        fc_cli_errorf(cmd, "%s: %g is not positive", opt, v);
        return FC_EXIT_INVALID;
    }
    const double mm = dpi ? 25.4 / v : v;
    if (!fc_cli_check_pixel_size(cmd, dpi, v, mm))
        return FC_EXIT_INVALID;
    *mm_per_px = mm; /* only a value taken is stored */
    return -1;
}

int fc_run_parse_threshold(const char *cmd, const char *text, double *out)
{
    double v;
    if (!fc_cli_parse_double(cmd, "--threshold", text, &v))
        return FC_EXIT_USAGE;
    if (!(v > 0.0 && v < 1.8)) {
        fc_cli_errorf(cmd, "--threshold: %g is outside (0, 1.8) (a fraction of full scale)", v);
        return FC_EXIT_INVALID;
    }
    *out = v;
    return -1;
}

int fc_run_parse_min_area(const char *cmd, const char *text, double *out)
{
    double v;
    if (!fc_cli_parse_double(cmd, "--min-area", text, &v))
        return FC_EXIT_USAGE;
    if (!(v >= 1.0)) {
        fc_cli_errorf(cmd, "--min-area: %g must be >= 1 pixel", v);
        return FC_EXIT_INVALID;
    }
    *out = v;
    return -1;
}

int fc_run_parse_max_pixels(const char *cmd, const char *text, unsigned long long *out)
{
    unsigned long long u;
    if (!fc_cli_parse_size(cmd, "--max-pixels", text, 1ull << 40, &u))
        return FC_EXIT_USAGE;
    if (u < 1) {
        fc_cli_errorf(cmd, "--max-pixels: must be at least 1");
        return FC_EXIT_INVALID;
    }
    *out = u;
    return -1;
}

int fc_run_parse_switch(const char *cmd, const char *opt, const char *text, fc_image_switch *out)
{
    if (strcmp(text, "auto") == 0)
        *out = FC_IMAGE_AUTO;
    else if (strcmp(text, "on") == 0 || strcmp(text, "always") == 0 || strcmp(text, "force") == 0)
        *out = FC_IMAGE_ON;
    else if (strcmp(text, "off") == 0 || strcmp(text, "never") == 0)
        *out = FC_IMAGE_OFF;
    else {
        fc_cli_errorf(cmd, "%s: '%s' is not one of auto, on, off", opt, text);
        return FC_EXIT_USAGE;
    }
    return -1;
}

int fc_run_parse_pile(const char *cmd, const char *text, fc_image_switch *out)
{
    if (strcmp(text, "on") && strcmp(text, "off")) {
        fc_cli_errorf(cmd, "--pile: '%s' is neither on nor off", text);
        return FC_EXIT_USAGE;
    }
    *out = strcmp(text, "on") ? FC_IMAGE_OFF : FC_IMAGE_ON;
    return -1;
}

int fc_run_parse_chessboard(const char *cmd, const char *text, fc_image_target *t)
{
    unsigned cols = 0, rows = 0;
    int used = 0;
    if (sscanf(text, "%3u%*[xX]%3u:%n", &cols, &rows, &used) != 2 || used == 0 ||
        !(text[0] >= '0' && text[0] <= '9')) {
        fc_cli_errorf(cmd,
                      "--chessboard: '%s' is not COLSxROWS:SQUARE_MM[:BORDER_MM] (inner corners, "
                      "e.g. 6x4:4)",
                      text);
        return FC_EXIT_USAGE;
    }
    char buf[128];
    snprintf(buf, sizeof buf, "%s", text + used);
    char *colon = strchr(buf, ':');
    if (colon)
        *colon = '\0';
    double sq, border = -1;
    if (!fc_cli_parse_double(cmd, "--chessboard (square size)", buf, &sq))
        return FC_EXIT_USAGE;
    if (colon && !fc_cli_parse_double(cmd, "--chessboard (border)", colon + 1, &border))
        return FC_EXIT_USAGE;
    if (cols < 2 || cols > 64 || rows < 2 || rows > 64) {
        fc_cli_errorf(cmd, "--chessboard: %ux%u inner corners: each must be 2..64", cols, rows);
        return FC_EXIT_INVALID;
    }
    if (!(sq > 0 && sq <= 1e6)) {
        fc_cli_errorf(cmd, "--chessboard: square size %g mm must be > 0 (at most 1e6)", sq);
        return FC_EXIT_INVALID;
    }
    if (colon && !(border >= 0 && border <= 1e6)) {
        fc_cli_errorf(cmd, "--chessboard: border %g mm must be >= 0 (at most 1e6)", border);
        return FC_EXIT_INVALID;
    }
    t->kind = FC_IMAGE_TARGET_CHESSBOARD;
    t->cols = (int)cols;
    t->rows = (int)rows;
    t->square_mm = sq;
    t->border_mm = border;
    return -1;
}

int fc_run_parse_aruco(const char *cmd, const char *text, fc_image_target *t)
{
    char name[64];
    const char *colon = strchr(text, ':');
    if (!colon || colon == text || (size_t)(colon - text) >= sizeof name) {
        fc_cli_errorf(cmd,
                      "--aruco: '%s' is not DICT:SIZE_MM[:MARGIN_MM] (an OpenCV dictionary and "
                      "the marker's side, e.g. 4X4_50:20)",
                      text);
        return FC_EXIT_USAGE;
    }
    memcpy(name, text, (size_t)(colon - text));
    name[colon - text] = '\0';
    const int dict = fc_image_aruco_dictionary(name);
    if (dict < 0) {
        fc_cli_errorf(cmd,
                      "--aruco: '%s' is not one of OpenCV's dictionaries (4X4_50 ... 7X7_1000, "
                      "ARUCO_ORIGINAL, APRILTAG_16h5, APRILTAG_25h9, APRILTAG_36h10, "
                      "APRILTAG_36h11)",
                      name);
        return FC_EXIT_INVALID;
    }
    char buf[128];
    snprintf(buf, sizeof buf, "%s", colon + 1);
    char *c2 = strchr(buf, ':');
    if (c2)
        *c2 = '\0';
    double side, margin = -1;
    if (!fc_cli_parse_double(cmd, "--aruco (marker side)", buf, &side))
        return FC_EXIT_USAGE;
    if (c2 && !fc_cli_parse_double(cmd, "--aruco (margin)", c2 + 1, &margin))
        return FC_EXIT_USAGE;
    if (!(side > 0 && side <= 1e6)) {
        fc_cli_errorf(cmd, "--aruco: marker side %g mm must be > 0 (at most 1e6)", side);
        return FC_EXIT_INVALID;
    }
    if (c2 && !(margin >= 0 && margin <= 1e6)) {
        fc_cli_errorf(cmd, "--aruco: margin %g mm must be >= 0 (at most 1e6)", margin);
        return FC_EXIT_INVALID;
    }
    t->kind = FC_IMAGE_TARGET_ARUCO;
    t->dictionary = dict;
    t->cols = t->rows = 0;
    t->square_mm = side;
    t->border_mm = margin;
    return -1;
}

int fc_run_parse_boards(const char *cmd, const char *text, fc_image_target *t)
{
    unsigned long long u = 0;
    if (!fc_cli_parse_size(cmd, "--boards", text, 1000, &u))
        return FC_EXIT_USAGE;
    if (u < 1 || u > 8) {
        fc_cli_errorf(cmd, "--boards: %llu is outside 1..8", u);
        return FC_EXIT_INVALID;
    }
    t->boards = (int)u;
    return -1;
}

int fc_run_read_camera(const char *cmd, const char *path, fc_image_camera *cam)
{
    fc_error err = {0};
    fc_status st = fc_image_camera_read(path, cam, &err);
    if (st != FC_OK)
        return fc_cli_fail(cmd, st, &err);
    return -1;
}

int fc_run_check_units(const char *cmd, const fc_run_units_given *g, const fc_image_target *t,
                       int camera, const char *camera_why)
{
    const int has_target = t->kind != FC_IMAGE_TARGET_NONE;
    if (g->scale && g->dpi) {
        fc_cli_errorf(cmd, "--scale and --dpi: give at most one");
        return FC_EXIT_USAGE;
    }
    if (g->targets > 1) {
        fc_cli_errorf(cmd, "--chessboard, --aruco: give one calibration target");
        return FC_EXIT_USAGE;
    }
    if ((g->scale || g->dpi) && has_target) {
        fc_cli_errorf(cmd, "--chessboard or --aruco gives the scale: no --scale or --dpi with it");
        return FC_EXIT_USAGE;
    }
    if (g->boards && !has_target) {
        fc_cli_errorf(cmd, "--boards: give --chessboard or --aruco too");
        return FC_EXIT_USAGE;
    }
    if (camera && !has_target) {
        fc_cli_errorf(cmd, "--camera: give --chessboard or --aruco too%s", camera_why);
        return FC_EXIT_USAGE;
    }
    return -1;
}

/* feedcov command line: the image options that measure, analyze and belt share, parsed in
 * one place (one message per bad value, the same in every command). GPL-3.0-or-later.
 *
 * Each parser returns -1 when the value was taken, else the exit code after its one-line
 * message on stderr: FC_EXIT_USAGE for a malformed value, FC_EXIT_INVALID for one outside
 * its domain (cli.h). cmd names the command in the message. */
#ifndef FEEDCOV_IMAGE_OPTS_H
#define FEEDCOV_IMAGE_OPTS_H

#include "feedcov/image.h"

/* --scale MM_PER_PX (dpi 0) or --dpi DPI (dpi 1): the pixel size in mm, positive and
 * within [1e-100, 1e100] (fc_cli_check_pixel_size), into *mm_per_px. */
int fc_run_parse_pixel_size(const char *cmd, int dpi, const char *text, double *mm_per_px);

/* --threshold T: a colour distance in (0, 1.8), a fraction of full scale. */
int fc_run_parse_threshold(const char *cmd, const char *text, double *out);

/* --min-area PX: at least 1 pixel. */
int fc_run_parse_min_area(const char *cmd, const char *text, double *out);

/* --max-pixels N: a decoded image's pixel limit, 1 to 2^40. */
int fc_run_parse_max_pixels(const char *cmd, const char *text, unsigned long long *out);

/* A stage's switch (--faint, --lighting, ...): auto; on (always, force); off (never). */
int fc_run_parse_switch(const char *cmd, const char *opt, const char *text, fc_image_switch *out);

/* --pile on|off: pile mode (fc_image_options.pile), on or off (no auto). */
int fc_run_parse_pile(const char *cmd, const char *text, fc_image_switch *out);

/* --chessboard COLSxROWS:SQUARE_MM[:BORDER_MM] into t (boards left as they are). */
int fc_run_parse_chessboard(const char *cmd, const char *text, fc_image_target *t);

/* --aruco DICT:SIZE_MM[:MARGIN_MM] into t (boards left as they are): the dictionary by
 * its OpenCV name (fc_image_aruco_dictionary), the side of the marker's black square and
 * its white margin. */
int fc_run_parse_aruco(const char *cmd, const char *text, fc_image_target *t);

/* --boards N (1..8) into t->boards. */
int fc_run_parse_boards(const char *cmd, const char *text, fc_image_target *t);

/* Which of the units' options a command was given (each a count of times). */
typedef struct fc_run_units_given {
    int scale, dpi, boards, targets;
} fc_run_units_given;

/* The units' options together: at most one of --scale and --dpi, one calibration target
 * (t), no scale beside a target, --boards and --camera (camera non-zero) only with a
 * target; camera_why is appended to --camera's message. -1, or FC_EXIT_USAGE after its
 * message. */
int fc_run_check_units(const char *cmd, const fc_run_units_given *g, const fc_image_target *t,
                       int camera, const char *camera_why);

/* Reads the camera file at path into cam (--camera); FC_EXIT_READ and the like when it
 * cannot be read (the library's status mapped by fc_cli_fail). */
int fc_run_read_camera(const char *cmd, const char *path, fc_image_camera *cam);

#endif

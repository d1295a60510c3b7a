/* libFuzzer harness: the image options that measure, analyze and belt parse in one place
 * (src/cli/image_opts.c): --scale/--dpi, --threshold, --min-area, --max-pixels, a stage
 * switch, --pile, --chessboard, --aruco, --boards.
 *
 * Input: the first byte picks the parser (modulo 10), the rest is the option's value (cut
 * at the first NUL). Checks: each parser returns -1 (taken) or one of the documented exit
 * codes, FC_EXIT_USAGE or FC_EXIT_INVALID; a value taken lies in the domain its help
 * states (the pixel size in [1e-100, 1e100], the threshold in (0, 1.8), the minimum area
 * >= 1, the pixel limit in 1..2^40, a switch one of its three values, the pile on or off, a
 * chessboard of 2..64 x 2..64 inner corners with squares in (0, 1e6] mm and a border of -1
 * (default) or [0, 1e6], a marker of a known dictionary with a side in (0, 1e6] and a margin
 * of -1 or [0, 1e6], 1..8 boards); a value refused leaves the output as it was. Messages go
 * to standard error (run with -close_fd_mask=2 to silence them). GPL-3.0-or-later. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "image_opts.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check(int ok)
{
    if (!ok)
        abort();
}

static void check_code(int rc)
{
    check(rc == -1 || rc == FC_EXIT_USAGE || rc == FC_EXIT_INVALID);
}

static void target_values(int rc, const fc_image_target *t, const fc_image_target *before)
{
    if (rc != -1) {
        check(memcmp(t, before, sizeof *t) == 0);
        return;
    }
    check(t->square_mm > 0 && t->square_mm <= 1e6);
    check(t->border_mm == -1 || (t->border_mm >= 0 && t->border_mm <= 1e6));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1 || size > 256)
        return 0;
    char text[256];
    memcpy(text, data + 1, size - 1);
    text[size - 1] = '\0';
    const char *cmd = "fuzz";
    fc_image_target t, before;
    memset(&t, 0, sizeof t);
    t.boards = 3;
    before = t;
    double v = 7, v0 = v;
    unsigned long long u = 7;
    fc_image_switch sw = FC_IMAGE_AUTO;
    int rc;
    switch (data[0] % 10) {
    case 0:
    case 1:
        rc = fc_run_parse_pixel_size(cmd, data[0] % 10, text, &v);
        check_code(rc);
        check(rc == -1 ? (v >= 1e-100 && v <= 1e100) : v == v0);
        break;
    case 2:
        rc = fc_run_parse_threshold(cmd, text, &v);
        check_code(rc);
        check(rc == -1 ? (v > 0 && v < 1.8) : v == v0);
        break;
    case 3:
        rc = fc_run_parse_min_area(cmd, text, &v);
        check_code(rc);
        check(rc == -1 ? (v >= 1 && isfinite(v)) : v == v0);
        break;
    case 4:
        rc = fc_run_parse_max_pixels(cmd, text, &u);
        check_code(rc);
        check(rc == -1 ? (u >= 1 && u <= (1ull << 40)) : u == 7);
        break;
    case 5:
        rc = fc_run_parse_switch(cmd, "--faint", text, &sw);
        check_code(rc);
        check(sw == FC_IMAGE_AUTO || sw == FC_IMAGE_ON || sw == FC_IMAGE_OFF);
        break;
    case 6:
        sw = (fc_image_switch)-1;
        rc = fc_run_parse_pile(cmd, text, &sw);
        check_code(rc);
        check(rc == -1 ? (sw == FC_IMAGE_ON || sw == FC_IMAGE_OFF) : sw == (fc_image_switch)-1);
        break;
    case 7:
        rc = fc_run_parse_chessboard(cmd, text, &t);
        check_code(rc);
        target_values(rc, &t, &before);
        if (rc == -1)
            check(t.kind == FC_IMAGE_TARGET_CHESSBOARD && t.cols >= 2 && t.cols <= 64 &&
                  t.rows >= 2 && t.rows <= 64 && t.boards == 3);
        break;
    case 8:
        rc = fc_run_parse_aruco(cmd, text, &t);
        check_code(rc);
        target_values(rc, &t, &before);
        if (rc == -1)
            check(t.kind == FC_IMAGE_TARGET_ARUCO && t.dictionary >= 0 && t.boards == 3);
        break;
    default:
        rc = fc_run_parse_boards(cmd, text, &t);
        check_code(rc);
        check(rc == -1 ? (t.boards >= 1 && t.boards <= 8) : t.boards == 3);
        break;
    }
    return 0;
}

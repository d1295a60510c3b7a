/* libFuzzer harness: image files (fc_image_measure_file: feedcov's own PNG, JPEG and
 * TIFF header checks, then OpenCV's decoders, then the measurement). The library has
 * no in-memory decoding entry point, so the input is written to a temporary file.
 * The pixel limit is 2^16 (a 256 x 256 image), so that absurd headers are refused
 * before decoding and every run stays small. Checks as fuzz_image.c (never
 * FC_EINTERNAL; a result that keeps the header's promises). GPL-3.0-or-later. */
#define _POSIX_C_SOURCE 200809L
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "feedcov/image.h"
#include "fuzz_image_check.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char path[64];

static void cleanup(void)
{
    if (path[0])
        unlink(path);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    snprintf(path, sizeof path, "/tmp/fuzz_image_file.XXXXXX");
    int fd = mkstemp(path);
    if (fd < 0)
        abort();
    close(fd);
    atexit(cleanup);
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    FILE *fp = fopen(path, "wb");
    if (!fp)
        abort();
    if (fwrite(data, 1, size, fp) != size || fclose(fp) != 0)
        abort();
    fc_image_options opt;
    fc_image_options_default(&opt);
    opt.max_pixels = 1u << 16;
    opt.threads = 1;
    opt.want_overlay = size > 0 && (data[size - 1] & 1);
    fc_image_result *res = NULL;
    fc_error err;
    fc_status st = fc_image_measure_file(path, &opt, &res, &err);
    fc_fuzz_check_image(st, res, &err, 0, 0, opt.want_overlay);
    fc_image_result_free(res);
    return 0;
}

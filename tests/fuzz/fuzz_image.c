/* libFuzzer harness: the image front end (fc_image_measure_view) on small images built
 * from the input, 1 to 64 pixels wide and high, 8 or 16 bits, 1, 3 or 4 channels, with
 * options from the input, and the overlay when asked. GPL-3.0-or-later.
 *
 * Input: byte 0 width - 1, byte 1 height - 1 (each mod 64), byte 2 channels (bits 0-1:
 * 1, 3, 4), 16 bit (bit 2), row padding in samples (bits 3-4), one byte more (bit 5,
 * see below), drawn scene (bit 7);
 * byte 3 options: lighting (bits 0-1), split (bits 2-3), keep_border (bit 4), pixel
 * counts instead of sub-pixel (bit 5), overlay (bit 6), manual threshold (bit 7);
 * byte 4 ring width 1..8, byte 5 the manual threshold, byte 6 min_area_px, byte 7
 * threads (1 or 2). Then either raw samples (repeated to fill the image) or, for a
 * drawn scene, a background level and discs and rectangles with anti-aliased edges
 * (8 bytes each: kind, centre x, y, radii x, y, level, angle), so that the deeper stages
 * (splitting, corners, sub-pixel edges) see particle-like blobs, not only noise.
 *
 * Checks (include/feedcov/image.h): a valid view never gives FC_EINTERNAL; the count
 * agrees with the report and the verdict; every particle has a finite positive area,
 * finite lengths, shape factor >= 1, weight >= 0, a bounding box inside the image and a
 * centroid near it. */
#define _GNU_SOURCE
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "feedcov/image.h"
#include "fuzz_image_check.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The levels of a drawn scene (width x height, in [0, 1]): 4 x 4 samples per pixel, each
 * the level of the last shape that covers it, else the background. */
static void draw_scene(const uint8_t *shapes, size_t nshapes, double bg, int width, int height,
                       double *level)
{
    double cx[12], cy[12], irx2[12], iry2[12], rx[12], ry[12], c[12], sn[12], v[12];
    for (size_t k = 0; k < nshapes; k++) {
        const uint8_t *s = shapes + 8 * k;
        cx[k] = s[1] / 4.0; /* 0 .. 64 */
        cy[k] = s[2] / 4.0;
        rx[k] = 0.5 + s[3] / 8.0;
        ry[k] = 0.5 + s[4] / 8.0;
        irx2[k] = 1.0 / (rx[k] * rx[k]);
        iry2[k] = 1.0 / (ry[k] * ry[k]);
        double ang = s[6] * (M_PI / 128.0);
        c[k] = cos(ang);
        sn[k] = sin(ang);
        v[k] = s[5] / 255.0;
    }
    for (int y = 0; y < height; y++)
        for (int x = 0; x < width; x++) {
            double sum = 0.0;
            for (int sy = 0; sy < 4; sy++)
                for (int sx = 0; sx < 4; sx++) {
                    double px = x + (sx + 0.5) / 4.0, py = y + (sy + 0.5) / 4.0, l = bg;
                    for (size_t k = 0; k < nshapes; k++) {
                        double u = (px - cx[k]) * c[k] + (py - cy[k]) * sn[k];
                        double w = -(px - cx[k]) * sn[k] + (py - cy[k]) * c[k];
                        int in = (shapes[8 * k] & 1) ? (fabs(u) <= rx[k] && fabs(w) <= ry[k])
                                                     : (u * u * irx2[k] + w * w * iry2[k] <= 1.0);
                        if (in)
                            l = v[k];
                    }
                    sum += l;
                }
            level[(size_t)y * (size_t)width + (size_t)x] = sum / 16.0;
        }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 8)
        return 0;
    const int width = 1 + data[0] % 64, height = 1 + data[1] % 64;
    static const int CH[4] = {1, 3, 4, 3};
    const int channels = CH[data[2] & 3];
    const int bytes = (data[2] & 4) ? 2 : 1;
    const int pad = (data[2] >> 3) & 3;
    const int drawn = (data[2] >> 7) & 1;
    fc_image_options opt;
    fc_image_options_default(&opt);
    opt.lighting = (fc_image_switch)((data[3] & 3) % 3);
    opt.split = (fc_image_switch)(((data[3] >> 2) & 3) % 3);
    opt.keep_border = (data[3] >> 4) & 1;
    opt.subpixel = !((data[3] >> 5) & 1);
    opt.want_overlay = (data[3] >> 6) & 1;
    if (data[3] & 0x80)
        opt.threshold = 0.005 + 1.79 * data[5] / 255.0;
    opt.ring_px = 1 + data[4] % 8;
    opt.min_area_px = data[6] % 64;
    opt.threads = 1 + (data[7] & 1);
    const uint8_t *rest = data + 8;
    size_t nrest = size - 8;

    /* The padding is whole samples, and with bit 5 one byte more: a 16-bit view with an
     * odd stride must be refused as FC_EINVAL (it was FC_EINTERNAL, OpenCV's cv::Mat
     * throwing: tests/fuzz/corpus/image/odd-stride-16bit). */
    const int odd_stride = 1;
    size_t stride = (size_t)(width * channels + pad) * (size_t)bytes +
                    (size_t)(odd_stride && ((data[2] >> 5) & 1));
    uint8_t *img = calloc(stride, (size_t)height);
    if (!img)
        return 0;
    const double full = bytes == 2 ? 65535.0 : 255.0;
    size_t nshapes = drawn && nrest >= 2 ? (nrest - 2) / 8 : 0;
    if (nshapes > 12)
        nshapes = 12;
    double bg = drawn && nrest >= 1 ? rest[0] / 255.0 : 0.0;
    double tint = drawn && nrest >= 2 ? rest[1] / 255.0 : 1.0;
    double *level = drawn ? malloc((size_t)width * (size_t)height * sizeof *level) : NULL;
    if (drawn && !level) {
        free(img);
        return 0;
    }
    if (drawn)
        draw_scene(rest + 2, nshapes, bg, width, height, level);
    size_t k = 0;
    for (int y = 0; y < height; y++)
        for (int x = 0; x < width * channels + pad; x++) {
            unsigned v;
            if (drawn) {
                double f = 0.5; /* padding */
                if (x < width * channels) {
                    double l = level[(size_t)y * (size_t)width + (size_t)(x / channels)];
                    /* colour: the channels differ by the tint */
                    int c = x % channels;
                    f = c == 0 ? l : c == 1 ? l * tint + (1 - tint) * bg : 1.0 - l;
                }
                v = (unsigned)lrint(f * full);
            } else if (nrest == 0) {
                v = 0;
            } else if (bytes == 2) {
                v = (unsigned)rest[k % nrest] << 8 | rest[(k + 1) % nrest];
                k += 2;
            } else {
                v = rest[k++ % nrest];
            }
            if (bytes == 2) {
                uint16_t s = (uint16_t)v;
                memcpy(img + (size_t)y * stride + 2 * (size_t)x, &s, 2);
            } else {
                img[(size_t)y * stride + (size_t)x] = (uint8_t)v;
            }
        }
    fc_image_view view = {img, width, height, channels, 8 * bytes, stride};
    fc_image_result *res = NULL;
    fc_error err;
    fc_status st = fc_image_measure_view(&view, &opt, &res, &err);
    fc_fuzz_check_image(st, res, &err, width, height, opt.want_overlay);
    fc_image_result_free(res);
    free(level);
    free(img);
    return 0;
}

/* The checks the image fuzzers make on a measurement (include/feedcov/image.h).
 * GPL-3.0-or-later. */
#ifndef FEEDCOV_FUZZ_IMAGE_CHECK_H
#define FEEDCOV_FUZZ_IMAGE_CHECK_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "feedcov/image.h"

static void fc_fuzz_fail(const char *what, size_t i)
{
    fprintf(stderr, "fuzz image: %s (particle %zu)\n", what, i + 1);
    abort();
}

/* Aborts on an internal error or a result that breaks the header's promises. For a
 * result measured with want_overlay, the overlay is encoded and must be a PNG. */
static void fc_fuzz_check_image(fc_status st, const fc_image_result *res, const fc_error *err,
                                int width, int height, int overlay)
{
    if (getenv("FUZZ_VERBOSE"))
        fprintf(stderr, "fuzz image: status %d, %zu particles%s%s\n", (int)st,
                fc_image_result_count(res), st != FC_OK ? ": " : "", st != FC_OK ? err->msg : "");
    if (st == FC_EINTERNAL) {
        fprintf(stderr, "fuzz image: internal error: %s\n", err->msg);
        abort();
    }
    if (st != FC_OK) {
        if (res)
            fc_fuzz_fail("a result despite an error", 0);
        return;
    }
    const fc_image_report *rep = fc_image_result_report(res);
    size_t n = fc_image_result_count(res);
    const fc_particle *p = fc_image_result_particles(res);
    if (!rep || rep->particles != n || (n > 0) != (rep->verdict == FC_IMAGE_MEASURED) ||
        (n > 0 && !p))
        fc_fuzz_fail("count, report and verdict disagree", 0);
    if (width > 0 && (rep->width != width || rep->height != height))
        fc_fuzz_fail("report size differs from the image", 0);
    width = rep->width;
    height = rep->height;
    for (size_t i = 0; i < n; i++) {
        const fc_particle *q = &p[i];
        if (!(q->area_px > 0) || !isfinite(q->area_px))
            fc_fuzz_fail("area not finite and positive", i);
        if (!isfinite(q->hull_perimeter_px) || !isfinite(q->hull_area_px) ||
            !isfinite(q->solidity) || !isfinite(q->feret_max_px) || !isfinite(q->feret_min_px) ||
            !isfinite(q->eq_diameter_px) || !isfinite(q->aspect_ratio) || !isfinite(q->cx_px) ||
            !isfinite(q->cy_px))
            fc_fuzz_fail("a length is not finite", i);
        if (!(q->shape_factor >= 1.0 - 1e-12) || !isfinite(q->shape_factor))
            fc_fuzz_fail("shape factor below 1", i);
        if (!(q->weight >= 0) || !isfinite(q->weight))
            fc_fuzz_fail("weight negative or not finite", i);
        if (q->bbox_w < 1 || q->bbox_h < 1 || q->bbox_x < 0 || q->bbox_y < 0 ||
            q->bbox_x + q->bbox_w > width || q->bbox_y + q->bbox_h > height)
            fc_fuzz_fail("bounding box outside the image", i);
        if (q->cx_px < -10 || q->cy_px < -10 || q->cx_px > width + 10 || q->cy_px > height + 10)
            fc_fuzz_fail("centroid far outside the image", i);
    }
    if (overlay) {
        unsigned char *png = NULL;
        size_t len = 0;
        fc_error e2;
        fc_status s2 = fc_image_overlay_png(res, &png, &len, &e2);
        if (s2 != FC_OK) {
            fprintf(stderr, "fuzz image: overlay: %s\n", e2.msg);
            abort();
        }
        if (len < 8 || png[0] != 0x89 || png[1] != 'P')
            fc_fuzz_fail("overlay is not a PNG", 0);
        free(png);
    }
}

#endif

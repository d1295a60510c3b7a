/* feedcov tests: the image front end's segmentation stages on scenes that need them:
 * a tray mostly covered, degenerate blobs. Scenes drawn with exact truth (scene.h).
 * GPL-3.0-or-later. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "feedcov/image.h"
#include "scene.h"
#include "testutil.h"

static fc_image_result *measure_scene(const scene *s, int bits, double noise,
                                      const fc_image_options *opt, fc_status *st, fc_error *err)
{
    void *data = quantise(s, bits, noise, NULL);
    fc_image_view v = {data, s->w, s->h, s->ch, bits, (size_t)s->w * s->ch * (size_t)(bits / 8)};
    fc_image_result *r = NULL;
    *st = fc_image_measure_view(&v, opt, &r, err);
    free(data);
    return r;
}

/* Large light discs on a dark tray, covering 62 % of it: the median colour is a disc's,
 * and the tray is found by what it looks like (the discs are islands in it). */
static void test_mostly_covered_tray_keeps_its_background(void)
{
    const double bg[1] = {0.15}, fg[1] = {0.75};
    const int W = 600, H = 480, nx = 6, ny = 5;
    scene s = scene_new(W, H, 1, bg);
    double drawn = 0;
    int n = 0;
    truth t[64];
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx; i++) {
            pt p[200];
            const double cx = (i + 0.5) * W / nx + 3 * (urand() - 0.5),
                         cy = (j + 0.5) * H / ny + 3 * (urand() - 0.5);
            const double r = 40.5 + 2 * urand();
            regular(p, 200, cx, cy, r, 0, 1);
            draw_truth(&s, p, 200, fg, bg, cx, cy, t, &n);
            drawn += t[n - 1].area;
        }
    CHECK(drawn / (W * H) > 0.55, "discs cover %.1f%% of the tray", 100 * drawn / (W * H));
    fc_image_options o;
    fc_image_options_default(&o);
    fc_status st;
    fc_error err = {0};
    fc_image_result *r = measure_scene(&s, 8, 0.01, &o, &st, &err);
    CHECK(st == FC_OK, "covered tray: status %d (%s)", st, err.msg);
    if (st == FC_OK) {
        const fc_image_report *rep = fc_image_result_report(r);
        CHECK(rep->background_by_appearance == 1, "background by appearance (%s)",
              rep->background_reason);
        CHECK(fabs(rep->background[0] - bg[0]) < 0.02, "background %.4f, drawn %.4f",
              rep->background[0], bg[0]);
        CHECK(fc_image_result_count(r) == (size_t)n, "%zu particles, %d drawn",
              fc_image_result_count(r), n);
        int matched = 0;
        double worst = 0;
        for (int k = 0; k < n; k++) {
            const fc_particle *p = fc_image_result_particles(r);
            for (size_t q = 0; q < fc_image_result_count(r); q++)
                if (hypot(p[q].cx_px - t[k].cx, p[q].cy_px - t[k].cy) < 1) {
                    matched++;
                    worst = fmax(worst, fabs(p[q].area_px / t[k].area - 1));
                }
        }
        CHECK(matched == n, "%d of %d discs matched within 1 px", matched, n);
        CHECK(worst < 0.003, "worst |area error| %.3f%% < 0.3%%", 100 * worst);
    }
    fc_image_result_free(r);
    /* the median colour, as before: the gaps between the discs are taken for particles */
    o.background = FC_IMAGE_OFF;
    r = measure_scene(&s, 8, 0.01, &o, &st, &err);
    CHECK(st == FC_OK && fc_image_result_report(r)->background_by_appearance == 0 &&
              fabs(fc_image_result_report(r)->background[0] - fg[0]) < 0.05,
          "background off: the median, a disc's colour (%.4f)",
          st == FC_OK ? fc_image_result_report(r)->background[0] : -1);
    fc_image_result_free(r);
    free(s.v);
}

/* A clean scene with the tray the majority keeps the median colour. */
static void test_sparse_tray_keeps_the_median(void)
{
    const double bg[1] = {0.8}, fg[1] = {0.3};
    scene s = scene_new(400, 300, 1, bg);
    truth t[16];
    int n = 0;
    for (int i = 0; i < 6; i++) {
        pt p[200];
        scaled_shape(p, 200, 60 + 55 * i, 150, 900, 1.4);
        draw_truth(&s, p, 200, fg, bg, 60 + 55 * i, 150, t, &n);
    }
    fc_status st;
    fc_error err = {0};
    fc_image_result *r = measure_scene(&s, 8, 0.01, NULL, &st, &err);
    CHECK(st == FC_OK && fc_image_result_report(r)->background_by_appearance == 0 &&
              fc_image_result_count(r) == 6,
          "sparse tray: the median colour (%s), %zu particles",
          st == FC_OK ? fc_image_result_report(r)->background_reason : "-",
          st == FC_OK ? fc_image_result_count(r) : 0);
    fc_image_result_free(r);
    free(s.v);
}

/* A thin dark ring with the tray's colour inside: its filled blob is mostly uncovered,
 * the coverage of its pixels says so, and it is left out as degenerate; a disc beside it
 * is kept. Every kept value is finite, hull areas are at least the areas. */
static void test_degenerate_blob_is_left_out(void)
{
    const double bg[1] = {0.85}, fg[1] = {0.2};
    scene s = scene_new(300, 200, 1, bg);
    pt outer[200], inner[200];
    regular(outer, 200, 90, 100, 40, 0, 1);
    draw(&s, outer, 200, fg, bg);
    regular(inner, 200, 90, 100, 37.5, 0, 1);
    draw(&s, inner, 200, bg, fg); /* the inside back to the tray's colour */
    truth t[2];
    int n = 0;
    pt disc[200];
    regular(disc, 200, 220, 100, 30, 0, 1);
    draw_truth(&s, disc, 200, fg, bg, 220, 100, t, &n);
    fc_status st;
    fc_error err = {0};
    fc_image_result *r = measure_scene(&s, 8, 0.01, NULL, &st, &err);
    CHECK(st == FC_OK, "ring and disc: status %d (%s)", st, err.msg);
    if (st == FC_OK) {
        const fc_image_report *rep = fc_image_result_report(r);
        CHECK(fc_image_result_count(r) == 1 && rep->rejected_degenerate == 1,
              "ring left out: %zu kept, %zu degenerate", fc_image_result_count(r),
              rep->rejected_degenerate);
        const fc_particle *p = fc_image_result_particles(r);
        for (size_t i = 0; i < fc_image_result_count(r); i++) {
            CHECK(isfinite(p[i].area_px) && p[i].area_px > 0 && p[i].hull_area_px >= p[i].area_px &&
                      p[i].solidity <= 1,
                  "kept particle %zu: area %.3f, hull area %.3f, solidity %.6f", i + 1, p[i].area_px,
                  p[i].hull_area_px, p[i].solidity);
            CHECK(fabs(p[i].cx_px - 220) < 0.5 && fabs(p[i].area_px / t[0].area - 1) < 0.005,
                  "the disc: area %.2f, exact %.2f", p[i].area_px, t[0].area);
        }
    }
    fc_image_result_free(r);
    free(s.v);
}

int main(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fc_test_verbose = getenv("FC_TEST_VERBOSE") != NULL;
    test_mostly_covered_tray_keeps_its_background();
    test_sparse_tray_keeps_the_median();
    test_degenerate_blob_is_left_out();
    return fc_test_summary("test_segment");
}

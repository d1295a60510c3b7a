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

/* A grey tray covered by a network of touching discs of many greys, darker and lighter,
 * so that no grey's complement breaks into islands; the tray, 45 % of the frame and
 * textured by noise, is the dominant smooth grey and is found as such. */
static void test_dense_grey_network_finds_the_tray(void)
{
    const double bg[1] = {0.72};
    const int W = 640, H = 480;
    scene s = scene_new(W, H, 1, bg);
    double drawn = 0;
    int n = 0;
    truth t[256];
    /* chains of discs along rows, each touching the next, rows linked by discs between */
    for (int j = 0; j < 8; j++)
        for (int i = 0; i < 14; i++) {
            pt p[200];
            const double r = 20 + 2 * urand(), cx = 25 + i * 42.5 + (j % 2) * 21,
                         cy = 30 + j * 58 + 2 * (urand() - 0.5);
            const double g[1] = {urand() < 0.5 ? 0.2 + 0.25 * urand() : 0.45 + 0.15 * urand()};
            regular(p, 200, cx, cy, r, 0, 1);
            draw_truth(&s, p, 200, g, bg, cx, cy, t, &n);
            drawn += t[n - 1].area;
        }
    CHECK(drawn / (W * H) > 0.45, "discs cover %.1f%% of the tray", 100 * drawn / (W * H));
    fc_image_options o;
    fc_image_options_default(&o);
    fc_status st;
    fc_error err = {0};
    fc_image_result *r = measure_scene(&s, 8, 0.025, &o, &st, &err);
    CHECK(st == FC_OK, "grey network: status %d (%s)", st, err.msg);
    if (st == FC_OK) {
        const fc_image_report *rep = fc_image_result_report(r);
        CHECK(rep->background_by_appearance == 1 && strstr(rep->background_reason, "dominant"),
              "grey network: background by its dominant smooth grey (%s)", rep->background_reason);
        CHECK(fabs(rep->background[0] - bg[0]) < 0.02, "grey network: background %.4f, drawn %.4f",
              rep->background[0], bg[0]);
    }
    fc_image_result_free(r);
    free(s.v);
}

/* Discs of speckled particles: 3 x 3 px dots of grey 0.3 on the tray's 0.55, parted by
 * lines of tray 1 px wide (56 % of each disc dotted): the threshold finds dots, each below
 * the least area; smoothed by 2 px each disc is one region, filled whole. */
static void test_textured_particles_are_whole(void)
{
    const double bg[1] = {0.55}, fg[1] = {0.3};
    const int W = 640, H = 400;
    scene s = scene_new(W, H, 1, bg);
    truth t[32];
    int n = 0;
    for (int j = 0; j < 3; j++)
        for (int i = 0; i < 6; i++) {
            pt p[200];
            const double cx = 60 + i * 104, cy = 70 + j * 130, r = 28 + 4 * urand();
            regular(p, 200, cx, cy, r, 0, 1);
            draw_truth(&s, p, 200, fg, bg, cx, cy, t, &n);
        }
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
            if (x % 4 == 3 || y % 4 == 3)
                s.v[(size_t)y * W + x] = bg[0];
    size_t found[2] = {0, 0}, count[2] = {0, 0}, filled = 0;
    for (int mode = 0; mode < 2; mode++) {
        fc_image_options o;
        fc_image_options_default(&o);
        o.texture = mode ? FC_IMAGE_OFF : FC_IMAGE_AUTO;
        fc_status st;
        fc_error err = {0};
        fc_image_result *r = measure_scene(&s, 8, 0.004, &o, &st, &err);
        CHECK(st == FC_OK, "speckled discs, texture %s: status %d (%s)", mode ? "off" : "auto", st,
              err.msg);
        if (st != FC_OK)
            continue;
        count[mode] = fc_image_result_count(r);
        const fc_particle *p = fc_image_result_particles(r);
        for (int k = 0; k < n; k++)
            for (size_t q = 0; q < count[mode]; q++)
                if (hypot(p[q].cx_px - t[k].cx, p[q].cy_px - t[k].cy) < 2 &&
                    p[q].area_px > 0.4 * t[k].area && p[q].area_px < 1.1 * t[k].area)
                    found[mode]++;
        if (mode == 0)
            filled = fc_image_result_report(r)->textured_filled;
        fc_image_result_free(r);
    }
    CHECK(filled == (size_t)n && found[0] == (size_t)n && count[0] == (size_t)n,
          "texture auto: %zu regions filled, %zu of %d discs found whole, %zu particles", filled,
          found[0], n, count[0]);
    CHECK(found[1] == 0, "texture off: %zu of %d discs whole (%zu particles): dots only", found[1],
          n, count[1]);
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
                  "kept particle %zu: area %.3f, hull area %.3f, solidity %.6f", i + 1,
                  p[i].area_px, p[i].hull_area_px, p[i].solidity);
            CHECK(fabs(p[i].cx_px - 220) < 0.5 && fabs(p[i].area_px / t[0].area - 1) < 0.005,
                  "the disc: area %.2f, exact %.2f", p[i].area_px, t[0].area);
        }
    }
    fc_image_result_free(r);
    free(s.v);
}

/* Faint particles (contrast 0.06 on a grey tray with 1 % noise) beside strong ones: the
 * threshold (half of Otsu's, set by the strong ones) misses them, the smoothed image finds
 * them, and their areas come out of the coverage as the strong ones' do. */
static void test_faint_particles_are_found(void)
{
    const double bg[1] = {0.5}, strong[1] = {0.1}, faint[1] = {0.56};
    scene s = scene_new(640, 400, 1, bg);
    truth t[32];
    int n = 0, nfaint = 0;
    for (int j = 0; j < 3; j++)
        for (int i = 0; i < 6; i++) {
            pt p[200];
            const double cx = 55 + 105 * i, cy = 70 + 130 * j;
            scaled_shape(p, 200, cx, cy, 1400 + 400 * urand(), 1.3);
            const int f = (i + j) % 2;
            draw_truth(&s, p, 200, f ? faint : strong, bg, cx, cy, t, &n);
            nfaint += f;
        }
    fc_image_options o;
    fc_image_options_default(&o);
    fc_status st;
    fc_error err = {0};
    fc_image_result *r = measure_scene(&s, 8, 0.01, &o, &st, &err);
    CHECK(st == FC_OK, "faint: status %d (%s)", st, err.msg);
    if (st == FC_OK) {
        const fc_image_report *rep = fc_image_result_report(r);
        CHECK(rep->faint_threshold > 0 && rep->faint_threshold < rep->threshold,
              "faint threshold %.4f below the threshold %.4f", rep->faint_threshold,
              rep->threshold);
        int found = 0;
        double worst = 0;
        const fc_particle *p = fc_image_result_particles(r);
        for (int k = 0; k < n; k++)
            for (size_t q = 0; q < fc_image_result_count(r); q++)
                if (hypot(p[q].cx_px - t[k].cx, p[q].cy_px - t[k].cy) < 2) {
                    found++;
                    worst = fmax(worst, fabs(p[q].area_px / t[k].area - 1));
                }
        CHECK(found == n && fc_image_result_count(r) == (size_t)n,
              "faint: %d of %d found (%zu particles)", found, n, fc_image_result_count(r));
        CHECK(worst < 0.03, "faint and strong: worst |area error| %.2f%% < 3%%", 100 * worst);
    }
    fc_image_result_free(r);
    o.faint = FC_IMAGE_OFF;
    r = measure_scene(&s, 8, 0.01, &o, &st, &err);
    CHECK(st == FC_OK && fc_image_result_count(r) == (size_t)(n - nfaint),
          "faint off: %zu particles, the %d strong ones",
          st == FC_OK ? fc_image_result_count(r) : 0, n - nfaint);
    fc_image_result_free(r);
    free(s.v);
}

/* Dark grey discs casting soft shadows on a light grey tray (the tray darkened by 35 %
 * under each disc shifted by 6 px, the shadow's edge blurred): the threshold takes the
 * shadows in; the measurement sees through them. */
static void test_cast_shadow_is_not_counted(int colour)
{
    const double tray[3] = {0.78, 0.8, 0.82}, grey[3] = {0.33, 0.35, 0.36},
                 red[3] = {0.12, 0.1, 0.45};
    const int ch = colour ? 3 : 1, W = 560, H = 300;
    scene s = scene_new(W, H, ch, tray);
    truth t[16];
    int n = 0;
    pt shade[16][200];
    double rr[16];
    for (int i = 0; i < 8; i++) {
        const double cx = 50 + 65 * i, cy = 80 + 140 * (i % 2), r0 = 18 + 6 * urand();
        regular(shade[i], 200, cx + 6, cy + 6, r0, 0, 1);
        rr[i] = r0;
        t[n].cx = cx;
        t[n].cy = cy;
        n++;
    }
    /* the shadows: the coverage of the shifted discs, blurred (a Gaussian of 1.5 px, by
     * sums over a 9 x 9 window), darkening the tray */
    double *cov = calloc((size_t)W * H, sizeof(double)),
           *blur = calloc((size_t)W * H, sizeof(double));
    scene one = scene_new(W, H, 1, (const double[1]){0});
    for (int i = 0; i < 8; i++)
        draw(&one, shade[i], 200, (const double[1]){1}, (const double[1]){0});
    for (size_t q = 0; q < (size_t)W * H; q++)
        cov[q] = fmin(one.v[q], 1);
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            double a = 0, wsum = 0;
            for (int dy = -4; dy <= 4; dy++)
                for (int dx = -4; dx <= 4; dx++) {
                    const int yy = y + dy, xx = x + dx;
                    if (yy < 0 || xx < 0 || yy >= H || xx >= W)
                        continue;
                    const double g = exp(-(dx * dx + dy * dy) / (2 * 1.5 * 1.5));
                    a += g * cov[(size_t)yy * W + xx];
                    wsum += g;
                }
            blur[(size_t)y * W + x] = a / wsum;
        }
    for (size_t q = 0; q < (size_t)W * H; q++)
        for (int k = 0; k < ch; k++)
            s.v[q * ch + k] *= 1 - 0.35 * blur[q];
    for (int i = 0; i < 8; i++) {
        pt p[200];
        regular(p, 200, t[i].cx, t[i].cy, rr[i], 0, 1);
        draw_over(&s, p, 200, colour && i % 2 ? red : grey);
        t[i].area = poly_area(p, 200);
    }
    double err_on = 0, err_off = 0;
    for (int mode = 0; mode < 2; mode++) {
        fc_image_options o;
        fc_image_options_default(&o);
        o.shadows = mode ? FC_IMAGE_OFF : FC_IMAGE_AUTO;
        fc_status st;
        fc_error err = {0};
        fc_image_result *r = measure_scene(&s, 8, 0.005, &o, &st, &err);
        CHECK(st == FC_OK && fc_image_result_count(r) == 8,
              "%s shadows %s: %zu particles, %zu measured by chroma, %zu against the shadow (%s)",
              colour ? "colour" : "grey", mode ? "off" : "auto",
              st == FC_OK ? fc_image_result_count(r) : 0,
              st == FC_OK ? fc_image_result_report(r)->chroma_coverage : 0,
              st == FC_OK ? fc_image_result_report(r)->field_coverage : 0, err.msg);
        double worst = 0;
        if (st == FC_OK) {
            const fc_particle *p = fc_image_result_particles(r);
            for (int i = 0; i < n; i++)
                for (size_t q = 0; q < fc_image_result_count(r); q++)
                    if (hypot(p[q].cx_px - t[i].cx, p[q].cy_px - t[i].cy) < 3)
                        worst = fmax(worst, fabs(p[q].area_px / t[i].area - 1));
        }
        *(mode ? &err_off : &err_on) = worst;
        fc_image_result_free(r);
    }
    CHECK(err_on < 0.02, "%s discs in their shadows: worst |area error| %.2f%% < 2%%",
          colour ? "colour" : "grey", 100 * err_on);
    CHECK(err_off > 0.04, "%s, shadows off: worst |area error| %.2f%% (the shadow counted)",
          colour ? "colour" : "grey", 100 * err_off);
    free(cov);
    free(blur);
    free(one.v);
    free(s.v);
}

/* Three touching discs in a row, the first cut by the image border: the blob reaches the
 * border, and its two other parts are whole particles, kept. */
static void test_touching_cluster_at_border_is_split(void)
{
    const double bg[1] = {0.8}, fg[1] = {0.25};
    scene s = scene_new(300, 160, 1, bg);
    truth t[4];
    int n = 0;
    const double r = 30;
    for (int i = 0; i < 3; i++) {
        pt p[200];
        const double cx = 10 + 2 * r * i, cy = 80;
        regular(p, 200, cx, cy, r, 0, 1);
        draw_truth(&s, p, 200, fg, bg, cx, cy, t, &n);
    }
    fc_status st;
    fc_error err = {0};
    fc_image_result *res = measure_scene(&s, 8, 0.01, NULL, &st, &err);
    CHECK(st == FC_OK, "cluster at the border: status %d (%s)", st, err.msg);
    if (st == FC_OK) {
        const fc_particle *p = fc_image_result_particles(res);
        int kept = 0;
        for (size_t q = 0; q < fc_image_result_count(res); q++)
            for (int i = 1; i < 3; i++)
                if (hypot(p[q].cx_px - t[i].cx, p[q].cy_px - t[i].cy) < 1 &&
                    fabs(p[q].area_px / t[i].area - 1) < 0.01)
                    kept++;
        CHECK(kept == 2 && fc_image_result_count(res) == 2,
              "cluster at the border: the 2 whole discs kept (%d matched, %zu particles, %zu "
              "cut by the border)",
              kept, fc_image_result_count(res), fc_image_result_report(res)->rejected_border);
    }
    fc_image_result_free(res);
    free(s.v);
}

/* The convexity check: 24 discs give no warning; 24 C-shaped particles (annular sectors of
 * 270 degrees, solidity about 0.5), as a segmentation that finds pieces gives them, do. */
static void test_convexity_check(void)
{
    const double bg[1] = {0.8}, fg[1] = {0.25};
    for (int c = 0; c < 2; c++) {
        scene s = scene_new(720, 480, 1, bg);
        for (int i = 0; i < 24; i++) {
            const double cx = 60 + 120 * (i % 6), cy = 60 + 120 * (i / 6);
            pt p[200];
            if (c == 0) {
                regular(p, 200, cx, cy, 30, 0, 1);
            } else { /* outer arc out, inner arc back */
                for (int k = 0; k < 100; k++) {
                    const double a = SCENE_PI / 4 + 1.5 * SCENE_PI * k / 99.0;
                    p[k] = (pt){cx + 30 * cos(a), cy + 30 * sin(a)};
                    p[199 - k] = (pt){cx + 18 * cos(a), cy + 18 * sin(a)};
                }
            }
            draw(&s, p, 200, fg, bg);
        }
        fc_status st;
        fc_error err = {0};
        fc_image_result *r = measure_scene(&s, 8, 0.01, NULL, &st, &err);
        CHECK(st == FC_OK, "convexity scene %d: status %d (%s)", c, st, err.msg);
        if (st == FC_OK) {
            const fc_image_report *rep = fc_image_result_report(r);
            CHECK(rep->convexity_checked == 24 && rep->nonconvex == (c ? 24u : 0u) &&
                      rep->segmentation_warning == c && (rep->segmentation_reason[0] != 0) == c,
                  "%s: %zu checked, %zu not convex, warning %d (%s)", c ? "C shapes" : "discs",
                  rep->convexity_checked, rep->nonconvex, rep->segmentation_warning,
                  rep->segmentation_reason);
        }
        fc_image_result_free(r);
        free(s.v);
    }
}

/* Discs whose colour lies near the tray's (between half the threshold and the threshold),
 * speckled with dark 3 x 3 px dots (14 % of each disc): the threshold finds the dots, each
 * below the least area, the blobs grown below it (hysteresis) join them into the discs,
 * whole; not grown, nothing. Full dark discs beside them set the threshold. (The areas
 * come out about 9 % low: the coverage model takes a particle to be of one colour, and
 * the dots are another.) */
static void test_blobs_grow_below_the_threshold(void)
{
    const double bg[3] = {0.60, 0.70, 0.70}, body[3] = {0.70, 0.60, 0.70},
                 dark[3] = {0.15, 0.15, 0.15};
    const int W = 640, H = 400;
    scene s = scene_new(W, H, 3, bg);
    truth t[32];
    int n = 0;
    double rs[32];
    for (int j = 0; j < 3; j++)
        for (int i = 0; i < 5; i++) {
            pt p[200];
            const double cx = 65 + 125 * i, cy = 70 + 130 * j, r = 30 + 4 * urand();
            regular(p, 200, cx, cy, r, 0, 1);
            if (j == 1) { /* full dark discs */
                draw(&s, p, 200, dark, bg);
                continue;
            }
            rs[n] = r;
            draw_truth(&s, p, 200, body, bg, cx, cy, t, &n);
        }
    for (int k = 0; k < n; k++)
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++)
                if (x % 8 < 3 && y % 8 < 3 &&
                    hypot(x + 0.5 - t[k].cx, y + 0.5 - t[k].cy) < rs[k] - 3)
                    for (int c = 0; c < 3; c++)
                        s.v[((size_t)y * W + x) * 3 + c] = dark[c];
    size_t whole[2] = {0, 0};
    for (int mode = 0; mode < 2; mode++) {
        fc_image_options o;
        fc_image_options_default(&o);
        o.faint = FC_IMAGE_OFF; /* the faint stage would find the discs' rims too */
        o.texture = FC_IMAGE_OFF;
        o.grow = mode ? FC_IMAGE_OFF : FC_IMAGE_ON;
        fc_status st;
        fc_error err = {0};
        fc_image_result *r = measure_scene(&s, 8, 0.01, &o, &st, &err);
        CHECK(st == FC_OK, "cored discs, grow %s: status %d (%s)", mode ? "off" : "on", st,
              err.msg);
        if (st != FC_OK)
            continue;
        const fc_image_report *rep = fc_image_result_report(r);
        if (mode == 0)
            CHECK(rep->grown_px > 0 && fabs(rep->grow_threshold / rep->threshold - 0.5) < 1e-9,
                  "grown by %zu px, low threshold %.4f of the threshold %.4f", rep->grown_px,
                  rep->grow_threshold, rep->threshold);
        else
            CHECK(rep->grown_px == 0 && rep->grow_threshold == 0, "grow off: %zu px, %.4f",
                  rep->grown_px, rep->grow_threshold);
        const fc_particle *p = fc_image_result_particles(r);
        for (int k = 0; k < n; k++)
            for (size_t q = 0; q < fc_image_result_count(r); q++)
                if (hypot(p[q].cx_px - t[k].cx, p[q].cy_px - t[k].cy) < 2 &&
                    p[q].area_px > 0.85 * t[k].area && p[q].area_px < 1.1 * t[k].area)
                    whole[mode]++;
        fc_image_result_free(r);
    }
    CHECK(whole[0] == (size_t)n,
          "grow on: %zu of %d discs whole (one particle each, 85-110 %% of its area)", whole[0], n);
    CHECK(whole[1] == 0, "grow off: %zu of %d discs whole: dots only", whole[1], n);
    free(s.v);
}

int main(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fc_test_verbose = getenv("FC_TEST_VERBOSE") != NULL;
    test_mostly_covered_tray_keeps_its_background();
    test_dense_grey_network_finds_the_tray();
    test_sparse_tray_keeps_the_median();
    test_degenerate_blob_is_left_out();
    test_faint_particles_are_found();
    test_cast_shadow_is_not_counted(0);
    test_cast_shadow_is_not_counted(1);
    test_touching_cluster_at_border_is_split();
    test_textured_particles_are_whole();
    test_convexity_check();
    test_blobs_grow_below_the_threshold();
    return fc_test_summary("test_segment");
}

/* feedcov tests: the image front end (include/feedcov/image.h) on synthetic scenes with
 * exact truth and on real files. GPL-3.0-or-later.
 *
 * Scenes are rendered here, independently of the library: every particle is a polygon
 * (convex but for the outline test) and every pixel gets the exact area of the polygon inside it
 * (clipping), so the true area and perimeter are known exactly. Noise comes from a fixed-seed LCG.
 * FC_TEST_VERBOSE=1 prints every check with its figure; FC_TEST_SEED=N starts the LCG at N
 * instead, to see how the checks' figures spread over other draws of the scenes (ctest
 * runs the default seed).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jpeglib.h>

#include "feedcov/image.h"
#include "feedcov/simulate.h"

#ifndef FC_TEST_DATA
#define FC_TEST_DATA "data/images"
#endif

static const double PI = 3.14159265358979323846;
static int passed, failed;

#define CHECK(cond, ...)                                                                           \
    do {                                                                                           \
        if (cond) {                                                                                \
            passed++;                                                                              \
        } else {                                                                                   \
            failed++;                                                                              \
            printf("FAIL %s:%d: ", __FILE__, __LINE__);                                            \
        }                                                                                          \
        if (!(cond) || getenv("FC_TEST_VERBOSE")) {                                                \
            if (cond)                                                                              \
                printf("PASS ");                                                                   \
            printf(__VA_ARGS__);                                                                   \
            printf("\n");                                                                          \
        }                                                                                          \
    } while (0)

#include "scene.h"

/* The relative hull perimeter error of each drawn particle (t[0..nt)) that a measured
 * particle's centroid lies within 3 px of, into e[]; returns how many. */
static int perimeter_errors(const fc_image_result *r, const truth *t, int nt, double *e)
{
    int matched = 0;
    for (int i = 0; i < nt; i++) {
        double d;
        const fc_particle *q = nearest(r, t[i].cx, t[i].cy, &d);
        if (!q || d > 3)
            continue;
        e[matched++] = q->hull_perimeter_px / t[i].perim - 1;
    }
    return matched;
}

static double mean_of(const double *e, int n)
{
    double sum = 0;
    for (int i = 0; i < n; i++)
        sum += e[i];
    return sum / (n > 0 ? n : 1);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* A grid of separated polygons and near-ellipses: exact truth, every one found,
 * median errors small, sub-pixel much better than pixel counts, s >= 1. */
static void test_separated_scene_is_measured_to_subpixel_accuracy(int bits, int colour)
{
    const int W = 640, H = 480;
    double bg[3] = {0.85, 0.85, 0.85};
    scene s = scene_new(W, H, colour ? 3 : 1, bg);
    truth t[64];
    int nt = 0;
    for (int gy = 0; gy < 5; gy++)
        for (int gx = 0; gx < 7; gx++) {
            pt p[MAXV];
            int kind = (gx + gy) % 3;
            int n = kind == 0 ? 4 + (gx % 4) : 200;
            double area = 500 + 2500 * urand();
            double aspect = kind == 0 ? 1.0 : 1.0 + urand();
            double cx = 50 + gx * 90 + 6 * urand(), cy = 50 + gy * 92 + 6 * urand();
            scaled_shape(p, n, cx, cy, area, aspect);
            double col[3];
            if (colour) {
                /* flakes of any colour, also light ones: pale yellow, dark blue, red */
                static const double pal[3][3] = {
                    {0.35, 0.95, 0.98}, {0.5, 0.1, 0.05}, {0.15, 0.2, 0.85}};
                memcpy(col, pal[(gx + 2 * gy) % 3], sizeof col);
            } else {
                col[0] = col[1] = col[2] = 0.15 + 0.35 * urand();
            }
            draw_truth(&s, p, n, col, bg, cx, cy, t, &nt);
        }
    void *img = quantise(&s, bits, 0.01, NULL);
    fc_image_options o;
    fc_image_options_default(&o);
    fc_error err = {{0}};
    fc_status st;
    fc_image_result *r = measure(img, W, H, s.ch, bits, &o, &st, &err);
    CHECK(st == FC_OK, "%d-bit %s scene: status %d (%s)", bits, colour ? "colour" : "grey", st,
          err.msg);
    if (st != FC_OK) {
        free(img);
        free(s.v);
        return;
    }
    CHECK(fc_image_result_count(r) == (size_t)nt, "%d-bit %s: %zu particles found, %d drawn", bits,
          colour ? "colour" : "grey", fc_image_result_count(r), nt);
    double ea[64], ep[64], eapx[64];
    int matched = 0, sf_ok = 1;
    for (int i = 0; i < nt; i++) {
        double d;
        const fc_particle *p = nearest(r, t[i].cx, t[i].cy, &d);
        if (!p || d > 3)
            continue;
        ea[matched] = fabs(p->area_px / t[i].area - 1);
        ep[matched] = fabs(p->hull_perimeter_px / t[i].perim - 1);
        matched++;
        sf_ok &= p->shape_factor >= 1.0;
    }
    CHECK(matched == nt, "%d of %d drawn particles matched within 3 px", matched, nt);
    qsort(ea, (size_t)matched, sizeof(double), cmp_double);
    qsort(ep, (size_t)matched, sizeof(double), cmp_double);
    CHECK(ea[matched / 2] < 0.003, "%d-bit %s: median |area error| %.4f%% < 0.3%%", bits,
          colour ? "colour" : "grey", 100 * ea[matched / 2]);
    CHECK(ep[matched / 2] < 0.005, "%d-bit %s: median |hull perimeter error| %.4f%% < 0.5%%", bits,
          colour ? "colour" : "grey", 100 * ep[matched / 2]);
    CHECK(sf_ok, "every shape factor >= 1");
    fc_image_result_free(r);

    /* plain pixel counts are visibly worse: the reason for the sub-pixel stage */
    o.subpixel = 0;
    r = measure(img, W, H, s.ch, bits, &o, &st, &err);
    int m2 = 0;
    for (int i = 0; i < nt && st == FC_OK; i++) {
        double d;
        const fc_particle *p = nearest(r, t[i].cx, t[i].cy, &d);
        if (p && d <= 3)
            eapx[m2++] = fabs(p->hull_perimeter_px / t[i].perim - 1);
    }
    if (m2) {
        qsort(eapx, (size_t)m2, sizeof(double), cmp_double);
        CHECK(eapx[m2 / 2] > 3 * ep[matched / 2],
              "pixel-centre hull perimeter error %.3f%% is over 3x the sub-pixel %.3f%%",
              100 * eapx[m2 / 2], 100 * ep[matched / 2]);
    } else {
        CHECK(0, "pixel mode measured nothing");
    }
    fc_image_result_free(r);
    free(img);
    free(s.v);
}

/* Ellipses under heavy noise (sd 0.03 of full scale, 0.06 of the contrast): the noise
 * estimate matches the sd drawn; every particle has its boundary points chosen by its
 * neighbours' coverage (edge_select AUTO), and that removes most of the outward bias
 * that choosing them by their own coverage (OFF) gives the hull perimeter. */
static void test_noisy_edges_do_not_inflate_the_hull(void)
{
    const int W = 640, H = 480;
    const double sigma = 0.03;
    double bg[3] = {0.85, 0.85, 0.85}, col[3] = {0.35, 0.35, 0.35};
    scene s = scene_new(W, H, 1, bg);
    truth t[64];
    int nt = 0;
    for (int gy = 0; gy < 5; gy++)
        for (int gx = 0; gx < 7; gx++) {
            pt p[MAXV];
            const int n = 200;
            double area = 800 + 1700 * urand(), aspect = 1.0 + urand();
            double cx = 50 + gx * 90 + 6 * urand(), cy = 50 + gy * 92 + 6 * urand();
            scaled_shape(p, n, cx, cy, area, aspect);
            draw_truth(&s, p, n, col, bg, cx, cy, t, &nt);
        }
    void *img = quantise(&s, 8, sigma, NULL);
    double bias[2] = {0, 0};
    for (int mode = 0; mode < 2; mode++) {
        fc_image_options o;
        fc_image_options_default(&o);
        o.edge_select = mode == 0 ? FC_IMAGE_AUTO : FC_IMAGE_OFF;
        fc_error err = {{0}};
        fc_status st;
        fc_image_result *r = measure(img, W, H, 1, 8, &o, &st, &err);
        CHECK(st == FC_OK, "noisy scene: status %d (%s)", st, err.msg);
        if (st != FC_OK)
            continue;
        const fc_image_report *rep = fc_image_result_report(r);
        if (mode == 0) {
            CHECK(fabs(rep->noise / sigma - 1) < 0.1, "noise estimate %.4f for sd %.4f", rep->noise,
                  sigma);
            CHECK(rep->noisy_edges + rep->blurred_edges == (size_t)nt && rep->blurred_edges == 0,
                  "%zu noisy and %zu blurred outlines of %d", rep->noisy_edges, rep->blurred_edges,
                  nt);
        } else {
            CHECK(rep->noisy_edges == 0, "edge_select OFF: %zu noisy outlines", rep->noisy_edges);
        }
        double e[64];
        const int matched = perimeter_errors(r, t, nt, e);
        CHECK(matched == nt, "noisy scene: %d of %d matched", matched, nt);
        bias[mode] = mean_of(e, matched);
        fc_image_result_free(r);
    }
    CHECK(fabs(bias[0]) < 0.002, "hull perimeter bias %+.3f%% within 0.2%% (edge_select auto)",
          100 * bias[0]);
    CHECK(bias[1] - bias[0] > 0.0015,
          "own-coverage choice biases it by %+.3f%% against %+.3f%% (over 0.15%% more)",
          100 * bias[1], 100 * bias[0]);
    free(img);
    free(s.v);
}

/* Small sharp ellipses (60-250 px^2, aspect 1-2.5): their boundary points lie inside the
 * curved edge by about beta times its curvature, which made the hull perimeter under-read
 * by about 0.6 % at these sizes; with the curvature correction (the default) the bias is
 * within 0.15 %, without it (curvature = 0) below -0.3 %. Every outline is corrected by
 * default, none with the correction off. */
static void test_curved_edges_are_corrected_for_curvature(void)
{
    const int W = 400, H = 300;
    double bg[3] = {0.85, 0.85, 0.85}, col[3] = {0.3, 0.3, 0.3};
    scene s = scene_new(W, H, 1, bg);
    truth t[64];
    int nt = 0;
    for (int gy = 0; gy < 6; gy++)
        for (int gx = 0; gx < 8; gx++) {
            pt p[MAXV];
            const int n = 200;
            double area = 60 + 190 * urand(), aspect = 1.0 + 1.5 * urand();
            double cx = 30 + gx * 48 + 4 * urand(), cy = 30 + gy * 48 + 4 * urand();
            scaled_shape(p, n, cx, cy, area, aspect);
            draw_truth(&s, p, n, col, bg, cx, cy, t, &nt);
        }
    void *img = quantise(&s, 8, 0.005, NULL);
    double bias[2] = {0, 0};
    for (int mode = 0; mode < 2; mode++) {
        fc_image_options o;
        fc_image_options_default(&o);
        o.curvature = mode == 0;
        o.min_area_px = 10;
        fc_error err = {{0}};
        fc_status st;
        fc_image_result *r = measure(img, W, H, 1, 8, &o, &st, &err);
        CHECK(st == FC_OK, "small ellipses: status %d (%s)", st, err.msg);
        if (st != FC_OK)
            continue;
        const size_t curved = fc_image_result_report(r)->curved_outlines;
        CHECK(curved == (mode == 0 ? (size_t)nt : 0), "curvature %s: %zu of %d hulls corrected",
              mode == 0 ? "on" : "off", curved, nt);
        double e[64];
        const int matched = perimeter_errors(r, t, nt, e);
        CHECK(matched == nt, "small ellipses: %d of %d matched", matched, nt);
        bias[mode] = mean_of(e, matched);
        fc_image_result_free(r);
    }
    CHECK(fabs(bias[0]) < 0.0015, "small ellipses: hull perimeter bias %+.3f%% within 0.15%%",
          100 * bias[0]);
    CHECK(bias[1] < -0.003, "without the correction: %+.3f%% (below -0.3%%)", 100 * bias[1]);
    free(img);
    free(s.v);
}

/* 192 small sharp polygons (5-8 sides, 100-250 px^2): sides of 4-8 px leave straight
 * runs of 2.5-3 px between the rounded corners, which are restored (runs from 2.5 px
 * fitted to 3 points). The hull perimeter's bias must lie within (-0.13 %, +0.1 %), its
 * median |error| below 0.2 %. Over 12 draws of this scene (other seeds of the shared
 * random sequence) the bias read +0.00 to -0.11 % and the median 0.10-0.16 %; with runs
 * from 3 px fitted to 4 points, -0.13 to -0.28 % and 0.15-0.21 % (a trial build). */
static void test_small_polygons_keep_their_corners(void)
{
    const int W = 800, H = 600;
    double bg[3] = {0.85, 0.85, 0.85}, col[3] = {0.3, 0.3, 0.3};
    scene s = scene_new(W, H, 1, bg);
    truth t[192];
    int nt = 0;
    for (int gy = 0; gy < 12; gy++)
        for (int gx = 0; gx < 16; gx++) {
            pt p[MAXV];
            const int n = 5 + (gx + gy) % 4;
            double area = 100 + 150 * urand();
            double cx = 30 + gx * 48 + 4 * urand(), cy = 30 + gy * 48 + 4 * urand();
            const double aspect = 1.0 + 0.3 * urand();
            scaled_shape(p, n, cx, cy, area, aspect);
            draw_truth(&s, p, n, col, bg, cx, cy, t, &nt);
        }
    void *img = quantise(&s, 8, 0.005, NULL);
    fc_image_options o;
    fc_image_options_default(&o);
    o.min_area_px = 10;
    fc_error err = {{0}};
    fc_status st;
    fc_image_result *r = measure(img, W, H, 1, 8, &o, &st, &err);
    CHECK(st == FC_OK, "small polygons: status %d (%s)", st, err.msg);
    double e[192], ae[192];
    const int matched = st == FC_OK ? perimeter_errors(r, t, nt, e) : 0;
    CHECK(matched == nt, "small polygons: %d of %d matched", matched, nt);
    if (matched > 0) {
        const double bias = mean_of(e, matched);
        for (int i = 0; i < matched; i++)
            ae[i] = fabs(e[i]);
        qsort(ae, (size_t)matched, sizeof ae[0], cmp_double);
        CHECK(bias > -0.0013 && bias < 0.001, "small polygons: hull perimeter bias %+.3f%%",
              100 * bias);
        CHECK(ae[matched / 2] < 0.002, "small polygons: median |hull perimeter error| %.3f%%",
              100 * ae[matched / 2]);
    }
    fc_image_result_free(r);
    free(img);
    free(s.v);
}

/* Squares with one corner cut by a short edge (2.5-4.5 px), at several angles: the cut
 * is rounded off by the pixels as a corner is, but must not be taken for one (restoring
 * the corner would add 0.5-1 %); the other three corners must be restored. Checked on the
 * shared random sequence's draw of the noise and on 7 draws of their own (which leave the
 * shared sequence where it was): at 93 degrees the noise can bend the end of a side into
 * a short straight run of its own, and before sharpen_corners knew such bent ends, the
 * square lost a corner on 5 of 12 draws (-0.32 to -0.60 %). */
static void test_short_edges_are_not_taken_for_corners(void)
{
    const int W = 400, H = 200;
    double bg[3] = {0.85, 0.85, 0.85}, col[3] = {0.3, 0.3, 0.3};
    scene s = scene_new(W, H, 1, bg);
    truth t[8];
    int nt = 0;
    for (int i = 0; i < 8; i++) {
        const double a = 0.15 + 0.37 * i, cut = 2.5 + 0.3 * i, side = 40;
        const double cx = 50 + (i % 4) * 100, cy = 50 + (i / 4) * 100;
        /* the square's corners, counter-clockwise, the first cut by a short edge at 45 deg */
        const double k = cut / sqrt(2.0);
        const double lx[5] = {-side / 2 + k, side / 2, side / 2, -side / 2, -side / 2},
                     ly[5] = {-side / 2, -side / 2, side / 2, side / 2, -side / 2 + k};
        pt p[5];
        for (int j = 0; j < 5; j++) {
            p[j].x = cx + lx[j] * cos(a) - ly[j] * sin(a);
            p[j].y = cy + lx[j] * sin(a) + ly[j] * cos(a);
        }
        draw_truth(&s, p, 5, col, bg, cx, cy, t, &nt);
    }
    uint64_t after_shared = 0;
    for (int draw = 0; draw < 8; draw++) {
        if (draw > 0)
            lcg = 0x9e3779b97f4a7c15ull * (uint64_t)draw + 12345;
        void *img = quantise(&s, 8, 0.005, NULL);
        if (draw == 0)
            after_shared = lcg;
        fc_error err = {{0}};
        fc_status st;
        fc_image_result *r = measure(img, W, H, 1, 8, NULL, &st, &err); /* defaults */
        CHECK(st == FC_OK, "cut squares, draw %d: status %d (%s)", draw, st, err.msg);
        double worst = 0;
        int worst_i = -1, found = 0;
        for (int i = 0; st == FC_OK && i < nt; i++) {
            double d;
            const fc_particle *q = nearest(r, t[i].cx, t[i].cy, &d);
            if (!q || d >= 3)
                continue;
            found++;
            const double e = q->hull_perimeter_px / t[i].perim - 1;
            if (draw == 0)
                CHECK(fabs(e) < 0.002, "cut square %d (cut %.1f px): hull perimeter error %+.3f%%",
                      i, 2.5 + 0.3 * i, 100 * e);
            if (fabs(e) >= fabs(worst)) {
                worst = e;
                worst_i = i;
            }
        }
        CHECK(found == nt, "cut squares, draw %d: %d of %d found", draw, found, nt);
        if (draw > 0)
            CHECK(fabs(worst) < 0.002,
                  "cut squares, own noise draw %d: largest hull perimeter error %+.3f%% (square "
                  "%d)",
                  draw, 100 * worst, worst_i);
        fc_image_result_free(r);
        free(img);
    }
    lcg = after_shared; /* the later scenes draw as before */
    free(s.v);
}

/* An ellipse whose end touches the side of another (the pair of beans 7 and 8 of the bean
 * photo): one neck is deep, the other shallow, so the rule of two deep concavities does not
 * cut it; the cut from the deep one to the shallow one, which leaves two convex parts, does
 * (split auto). A crescent (a disc less an offset disc), one particle with one deep
 * concavity, is not cut: its pieces would not be convex. */
static void test_end_to_side_pair_is_split_and_a_crescent_is_not(void)
{
    const int W = 320, H = 160;
    double bg[1] = {0.9}, col[1] = {0.2};
    scene s = scene_new(W, H, 1, bg);
    pt e1[MAXV], e2[MAXV], cr[MAXV];
    const int n = 200;
    {
        /* both 24 x 12 px; the second's end overlaps the first's upper side by 4 px at the
         * point of parameter 30 degrees, its axis at 60 degrees (the build before this
         * rule keeps the pair whole; it splits it with the end at 35 degrees) */
        const double th = 60 * PI / 180, ph = 30 * PI / 180, ov = 4;
        const double px = 60.3 + 24 * cos(ph), py = 80.2 - 12 * sin(ph); /* on e1, above */
        const double ux = cos(th), uy = -sin(th);
        const double cx2 = px + (24 - ov) * ux, cy2 = py + (24 - ov) * uy;
        for (int i = 0; i < n; i++) {
            const double t = 2 * PI * i / n, x = 24 * cos(t), y = 12 * sin(t);
            e1[i].x = 60.3 + x;
            e1[i].y = 80.2 + y;
            e2[i].x = cx2 + x * ux - y * uy;
            e2[i].y = cy2 + x * uy + y * ux;
        }
    }
    /* the crescent: the disc of radius 28 at (230, 80) less the disc of radius 22 at
     * (242, 80), as one polygon (outer arc, then the inner arc back) */
    int m = 0;
    const double dx = 12, R = 28, r = 22;
    const double xi = (R * R - r * r + dx * dx) / (2 * dx), yi = sqrt(R * R - xi * xi);
    const double ta = atan2(yi, xi), tb = atan2(yi, xi - dx);
    for (int i = 0; i <= 100; i++) { /* outer arc from ta to 2 pi - ta */
        const double t = ta + (2 * PI - 2 * ta) * i / 100;
        cr[m].x = 230.4 + R * cos(t);
        cr[m++].y = 80.3 + R * sin(t);
    }
    for (int i = 1; i < 100; i++) { /* inner arc back from -tb to tb */
        const double t = -tb + 2 * tb * i / 100;
        cr[m].x = 230.4 + dx + r * cos(t);
        cr[m++].y = 80.3 - r * sin(t);
    }
    draw(&s, e1, n, col, bg);
    draw(&s, e2, n, col, bg);
    draw(&s, cr, m, col, bg);
    void *img = quantise(&s, 8, 0.005, NULL);
    fc_image_options o;
    fc_image_options_default(&o);
    fc_error err = {{0}};
    fc_status st;
    fc_image_result *res = measure(img, W, H, 1, 8, &o, &st, &err);
    CHECK(st == FC_OK, "end-to-side pair and crescent: status %d (%s)", st, err.msg);
    int left = 0, right = 0;
    for (size_t i = 0; st == FC_OK && i < fc_image_result_count(res); i++)
        *(fc_image_result_particles(res)[i].cx_px < 160 ? &left : &right) += 1;
    CHECK(left == 2, "end-to-side pair: %d particles (want 2)", left);
    CHECK(right == 1, "crescent: %d particles (want 1)", right);
    fc_image_result_free(res);
    free(img);
    free(s.v);
}

/* Two squares side by side, touching along part of an edge: split in two by default,
 * kept as one blob with split off. */
static void test_touching_pair_is_split_only_when_allowed(void)
{
    const int W = 200, H = 160;
    double bg[1] = {0.9}, col[1] = {0.2};
    scene s = scene_new(W, H, 1, bg);
    pt a[4] = {{40.3, 50.2}, {80.3, 50.2}, {80.3, 90.2}, {40.3, 90.2}};
    pt b[4] = {{80.3, 70.7}, {115.6, 70.7}, {115.6, 106.0}, {80.3, 106.0}};
    draw(&s, a, 4, col, bg);
    draw(&s, b, 4, col, bg);
    void *img = quantise(&s, 8, 0.005, NULL);
    fc_image_options o;
    fc_image_options_default(&o);
    fc_error err = {{0}};
    fc_status st;
    fc_image_result *r = measure(img, W, H, 1, 8, &o, &st, &err);
    CHECK(st == FC_OK && fc_image_result_count(r) == 2, "touching pair: %zu particles (want 2)",
          fc_image_result_count(r));
    if (st == FC_OK && fc_image_result_count(r) == 2) {
        const fc_particle *p = fc_image_result_particles(r);
        double sum = p[0].area_px + p[1].area_px, want = 1600 + 35.3 * 35.3;
        CHECK(fabs(sum / want - 1) < 0.01, "touching pair: total area %.1f, exact %.1f", sum, want);
        CHECK(p[0].split && p[1].split, "both parts flagged split");
        CHECK(fc_image_result_report(r)->split_blobs == 1, "report: 1 blob split");
    }
    fc_image_result_free(r);
    o.split = FC_IMAGE_OFF;
    r = measure(img, W, H, 1, 8, &o, &st, &err);
    CHECK(st == FC_OK && fc_image_result_count(r) == 1, "split off: %zu particle (want 1)",
          fc_image_result_count(r));
    fc_image_result_free(r);
    free(img);
    free(s.v);
}

/* A particle cut by the border is left out; kept ones carry the Miles-Lantuejoul
 * weight W H / ((W - w) (H - h)); keep_border keeps it with weight 0. */
static void test_border_particles_are_excluded_and_weights_follow_miles_lantuejoul(void)
{
    const int W = 300, H = 200;
    double bg[1] = {0.1}, col[1] = {0.8};
    scene s = scene_new(W, H, 1, bg);
    pt a[4] = {{-10, 30}, {30, 30}, {30, 70}, {-10, 70}};
    pt b[4] = {{100.5, 60.5}, {160.5, 60.5}, {160.5, 100.5}, {100.5, 100.5}};
    draw(&s, a, 4, col, bg);
    draw(&s, b, 4, col, bg);
    void *img = quantise(&s, 8, 0.005, NULL);
    fc_image_options o;
    fc_image_options_default(&o);
    fc_error err = {{0}};
    fc_status st;
    fc_image_result *r = measure(img, W, H, 1, 8, &o, &st, &err);
    CHECK(st == FC_OK && fc_image_result_count(r) == 1, "border: %zu kept (want 1)",
          fc_image_result_count(r));
    if (st == FC_OK && fc_image_result_count(r) == 1) {
        const fc_particle *p = fc_image_result_particles(r);
        /* the square covers pixel columns 100..160 and rows 60..100: 61 x 41 pixels,
         * and the kept zone adds the 2 px ring on each side less one */
        CHECK(p->bbox_w == 61 && p->bbox_h == 41, "bbox %d x %d (want 61 x 41)", p->bbox_w,
              p->bbox_h);
        double want = (300.0 / (300 - 64)) * (200.0 / (200 - 44));
        CHECK(fabs(p->weight - want) < 1e-9, "weight %.9f, Miles-Lantuejoul %.9f", p->weight, want);
        CHECK(fabs(p->area_px / 2400 - 1) < 0.003, "kept square area %.2f, exact 2400", p->area_px);
        CHECK(fc_image_result_report(r)->rejected_border == 1, "report: 1 cut by the border");
    }
    fc_image_result_free(r);
    o.keep_border = 1;
    r = measure(img, W, H, 1, 8, &o, &st, &err);
    int nb = 0;
    for (size_t i = 0; st == FC_OK && i < fc_image_result_count(r); i++)
        nb += fc_image_result_particles(r)[i].border == 1 &&
              fc_image_result_particles(r)[i].weight == 0.0;
    CHECK(st == FC_OK && fc_image_result_count(r) == 2 && nb == 1,
          "keep_border: %zu rows, %d with border=1 weight=0", fc_image_result_count(r), nb);
    fc_image_result_free(r);
    free(img);
    free(s.v);
}

static double gradient_light(int x, int y)
{
    (void)y;
    return 1.0 - 0.45 * x / 600.0;
}

/* A strong left-to-right lighting fall-off is detected and corrected; a uniform
 * background is not corrected. */
static void test_uneven_lighting_is_detected_and_corrected(void)
{
    const int W = 600, H = 300;
    double bg[1] = {0.9}, col[1] = {0.45};
    scene s = scene_new(W, H, 1, bg);
    truth t[32];
    int nt = 0;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 3; j++) {
            pt p[MAXV];
            double cx = 50 + i * 100, cy = 50 + j * 100;
            int n = regular(p, 128, cx, cy, 18 + 3 * urand(), 0, 1.0);
            draw_truth(&s, p, n, col, bg, cx, cy, t, &nt);
        }
    void *img = quantise(&s, 8, 0.005, gradient_light);
    fc_image_options o;
    fc_image_options_default(&o);
    fc_error err = {{0}};
    fc_status st;
    fc_image_result *r = measure(img, W, H, 1, 8, &o, &st, &err);
    const fc_image_report *rep = fc_image_result_report(r);
    CHECK(st == FC_OK && rep->lighting_corrected, "gradient: lighting corrected (%s)",
          rep ? rep->lighting_reason : err.msg);
    CHECK(st == FC_OK && fc_image_result_count(r) == (size_t)nt, "gradient: %zu found of %d",
          fc_image_result_count(r), nt);
    double worst = 0;
    for (int i = 0; st == FC_OK && i < nt; i++) {
        double d;
        const fc_particle *p = nearest(r, t[i].cx, t[i].cy, &d);
        if (p && d < 3)
            worst = fmax(worst, fabs(p->area_px / t[i].area - 1));
        else
            worst = 1;
    }
    CHECK(worst < 0.01, "gradient: worst |area error| %.3f%% < 1%%", 100 * worst);
    fc_image_result_free(r);
    free(img);
    img = quantise(&s, 8, 0.005, NULL);
    r = measure(img, W, H, 1, 8, &o, &st, &err);
    CHECK(st == FC_OK && !fc_image_result_report(r)->lighting_corrected,
          "uniform: not corrected (%s)",
          st == FC_OK ? fc_image_result_report(r)->lighting_reason : "");
    fc_image_result_free(r);
    free(img);
    free(s.v);
}

/* The shape factor never drops below 1, however small the particle. */
static void test_shape_factor_is_at_least_one_for_tiny_particles(void)
{
    const int W = 400, H = 120;
    double bg[1] = {0.8}, col[1] = {0.2};
    scene s = scene_new(W, H, 1, bg);
    for (int i = 0; i < 30; i++) {
        pt p[MAXV];
        int n =
            regular(p, 64, 15 + i * 12.7, 30 + 60 * (i % 2) + urand(), 2.6 + 1.5 * urand(), 0, 1.0);
        draw(&s, p, n, col, bg);
    }
    void *img = quantise(&s, 8, 0.02, NULL);
    fc_image_options o;
    fc_image_options_default(&o);
    o.min_area_px = 5;
    fc_error err = {{0}};
    fc_status st;
    fc_image_result *r = measure(img, W, H, 1, 8, &o, &st, &err);
    double smin = 1e9;
    for (size_t i = 0; st == FC_OK && i < fc_image_result_count(r); i++)
        smin = fmin(smin, fc_image_result_particles(r)[i].shape_factor);
    CHECK(st == FC_OK && fc_image_result_count(r) >= 25 && smin >= 1.0,
          "tiny discs: %zu found, smallest shape factor %.6f >= 1", fc_image_result_count(r), smin);
    fc_image_result_free(r);
    free(img);
    free(s.v);
}

static void test_empty_full_single_and_bad_views(void)
{
    const int W = 200, H = 150;
    double bg[1] = {0.7}, col[1] = {0.1};
    scene s = scene_new(W, H, 1, bg);
    void *img = quantise(&s, 8, 0.01, NULL);
    fc_image_options o;
    fc_image_options_default(&o);
    fc_error err = {{0}};
    fc_status st;
    fc_image_result *r = measure(img, W, H, 1, 8, &o, &st, &err);
    CHECK(st == FC_OK && fc_image_result_report(r)->verdict == FC_IMAGE_NO_PARTICLES &&
              fc_image_result_count(r) == 0,
          "all background: verdict %d (%s)",
          st == FC_OK ? (int)fc_image_result_report(r)->verdict : -1,
          st == FC_OK ? fc_image_result_report(r)->verdict_reason : err.msg);
    fc_image_result_free(r);
    free(img);

    pt big[4] = {{2, 2}, {198, 2}, {198, 148}, {2, 148}};
    draw(&s, big, 4, col, bg);
    img = quantise(&s, 8, 0.01, NULL);
    r = measure(img, W, H, 1, 8, &o, &st, &err);
    CHECK(st == FC_OK && fc_image_result_count(r) == 0 &&
              fc_image_result_report(r)->verdict != FC_IMAGE_MEASURED,
          "all foreground: no particles, verdict %d (%s)",
          st == FC_OK ? (int)fc_image_result_report(r)->verdict : -1,
          st == FC_OK ? fc_image_result_report(r)->verdict_reason : err.msg);
    fc_image_result_free(r);
    free(img);
    free(s.v);

    s = scene_new(W, H, 1, bg);
    pt one[5];
    regular(one, 5, 100.2, 70.7, 25, 0.3, 1.0);
    draw(&s, one, 5, col, bg);
    img = quantise(&s, 8, 0.01, NULL);
    r = measure(img, W, H, 1, 8, &o, &st, &err);
    CHECK(st == FC_OK && fc_image_result_count(r) == 1 &&
              fabs(fc_image_result_particles(r)[0].area_px / poly_area(one, 5) - 1) < 0.005,
          "single pentagon: %zu found, area %.2f exact %.2f", fc_image_result_count(r),
          st == FC_OK && fc_image_result_count(r) ? fc_image_result_particles(r)[0].area_px : 0,
          poly_area(one, 5));
    fc_image_result_free(r);

    o.max_pixels = 1000;
    r = measure(img, W, H, 1, 8, &o, &st, &err);
    CHECK(st == FC_ELIMIT && r == NULL, "30000 px over a 1000 px limit: status %d (%s)", st,
          err.msg);
    fc_image_options_default(&o);
    o.ring_px = 9;
    r = measure(img, W, H, 1, 8, &o, &st, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "ring"), "ring 9: status %d (%s)", st, err.msg);
    fc_image_options_default(&o);
    fc_image_view v = {img, W, H, 2, 8, (size_t)W};
    st = fc_image_measure_view(&v, &o, &r, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "channels"), "2 channels: status %d (%s)", st,
          err.msg);
    fc_image_view v2 = {img, W, H, 1, 8, (size_t)W - 1};
    st = fc_image_measure_view(&v2, &o, &r, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "stride"), "short stride: status %d (%s)", st,
          err.msg);
    /* a 16-bit view whose rows are an odd number of bytes apart (OpenCV's cv::Mat refuses
     * it: that must be the caller's error, not an internal one) */
    fc_image_view v3 = {img, W / 4, H / 4, 1, 16, (size_t)(W / 4) * 2 + 1};
    st = fc_image_measure_view(&v3, &o, &r, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "not a multiple of the 2-byte sample"),
          "16-bit view with an odd stride: status %d (%s)", st, err.msg);
    unsigned char *png = NULL;
    size_t len = 0;
    CHECK(fc_image_overlay_png(NULL, &png, &len, &err) == FC_EINVAL, "overlay of NULL refused");
    fc_image_result_free(NULL);
    free(img);
    free(s.v);
}

/* Files: real photos with known counts, and every way a file can be bad. */
static void write_bytes(const char *path, const unsigned char *b, size_t n)
{
    FILE *fp = fopen(path, "wb");
    if (fp) {
        fwrite(b, 1, n, fp);
        fclose(fp);
    }
}

static unsigned char *slurp(const char *path, size_t *n)
{
    FILE *fp = fopen(path, "rb");
    *n = 0;
    if (!fp)
        return NULL;
    fseek(fp, 0, SEEK_END);
    long sz = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    unsigned char *b = malloc((size_t)sz);
    if (b && fread(b, 1, (size_t)sz, fp) == (size_t)sz)
        *n = (size_t)sz;
    fclose(fp);
    return b;
}

static void test_files(const char *tmpdir)
{
    char path[1024];
    fc_image_options o;
    fc_image_options_default(&o);
    fc_error err = {{0}};
    fc_image_result *r = NULL;
    static const struct {
        const char *file;
        int count, tol;
    } known[] = {{"rice-count-50-640x480-IMG_7802.jpg", 50, 1},
                 {"red-beans-count-31_640x480-IMG_7804.jpg", 31, 2}};
    for (size_t i = 0; i < sizeof known / sizeof known[0]; i++) {
        snprintf(path, sizeof path, "%s/%s", FC_TEST_DATA, known[i].file);
        fc_status st = fc_image_measure_file(path, &o, &r, &err);
        long n = st == FC_OK ? (long)fc_image_result_count(r) : -1;
        CHECK(st == FC_OK && labs(n - known[i].count) <= known[i].tol,
              "%s: %ld particles, author's count %d (+-%d) (%s)", known[i].file, n, known[i].count,
              known[i].tol, st == FC_OK ? "" : err.msg);
        fc_image_result_free(r);
    }
    snprintf(path, sizeof path, "%s/no-such-file.png", tmpdir);
    fc_status st = fc_image_measure_file(path, &o, &r, &err);
    CHECK(st == FC_EIO && r == NULL, "missing file: status %d (%s)", st, err.msg);
    snprintf(path, sizeof path, "%s/empty.png", tmpdir);
    write_bytes(path, (const unsigned char *)"", 0);
    st = fc_image_measure_file(path, &o, &r, &err);
    CHECK(st == FC_EFORMAT && strstr(err.msg, "empty"), "zero-size file: status %d (%s)", st,
          err.msg);
    snprintf(path, sizeof path, "%s/blobs.gif", FC_TEST_DATA);
    st = fc_image_measure_file(path, &o, &r, &err);
    CHECK(st == FC_EUNSUPPORTED && strstr(err.msg, "GIF"), "GIF: status %d (%s)", st, err.msg);
    static const char *const cut[] = {"rice-count-50-640x480-IMG_7802.jpg", "coins.png",
                                      "mini_blobs.tif"};
    for (size_t i = 0; i < 3; i++) {
        size_t n;
        snprintf(path, sizeof path, "%s/%s", FC_TEST_DATA, cut[i]);
        unsigned char *b = slurp(path, &n);
        CHECK(b && n > 1000, "read %s (%zu bytes)", cut[i], n);
        if (!b)
            continue;
        snprintf(path, sizeof path, "%s/truncated-%s", tmpdir, cut[i]);
        write_bytes(path, b, n / 2);
        st = fc_image_measure_file(path, &o, &r, &err);
        CHECK(st == FC_EFORMAT && r == NULL, "%s cut in half: status %d (%s)", cut[i], st, err.msg);
        o.max_pixels = 4000;
        snprintf(path, sizeof path, "%s/%s", FC_TEST_DATA, cut[i]);
        st = fc_image_measure_file(path, &o, &r, &err);
        CHECK(st == FC_ELIMIT && strstr(err.msg, "limit"), "%s over 4000 px: status %d (%s)",
              cut[i], st, err.msg);
        fc_image_options_default(&o);
        free(b);
    }
    snprintf(path, sizeof path, "%s/%s", FC_TEST_DATA, "mini_blobs.tif");
    o.want_overlay = 1;
    st = fc_image_measure_file(path, &o, &r, &err);
    unsigned char *png = NULL;
    size_t len = 0;
    fc_status st2 = st == FC_OK ? fc_image_overlay_png(r, &png, &len, &err) : st;
    CHECK(st2 == FC_OK && len > 8 && memcmp(png, "\x89PNG", 4) == 0, "overlay PNG of %zu bytes",
          len);
    free(png);
    fc_image_result_free(r);
}

/* Distance from (x, y) to the boundary of polygon p. */
static double boundary_distance(const pt *p, int n, double x, double y)
{
    double best = 1e300;
    for (int i = 0; i < n; i++) {
        pt a = p[i], b = p[(i + 1) % n];
        double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
        double t = l2 > 0 ? ((x - a.x) * dx + (y - a.y) * dy) / l2 : 0;
        t = fmin(fmax(t, 0), 1);
        best = fmin(best, hypot(x - a.x - t * dx, y - a.y - t * dy));
    }
    return best;
}

static double outline_area(const double *xy, size_t n)
{
    double s = 0;
    for (size_t i = 0; i < n; i++) {
        size_t j = (i + 1) % n;
        s += xy[2 * i] * xy[2 * j + 1] - xy[2 * j] * xy[2 * i + 1];
    }
    return fabs(s) / 2;
}

/* Non-convex particles (five-pointed stars and L shapes) with exact truth: with
 * want_outlines every particle has an outline that follows the true boundary to a
 * fraction of a pixel, encloses the true area, is simple (the simulator accepts it)
 * and is not its convex hull; without want_outlines there are none. */
static void test_outlines_follow_non_convex_particles(void)
{
    const int W = 650, H = 300;
    double bg[1] = {0.9}, col[1] = {0.2};
    scene s = scene_new(W, H, 1, bg);
    pt shapes[10][12];
    int nv[10], ns = 0;
    double solidity[10];
    for (int gx = 0; gx < 5; gx++)
        for (int gy = 0; gy < 2; gy++) {
            pt *p = shapes[ns];
            /* 130 px apart: an L reaches sqrt(2) R <= 59.4 px from its centre, so none touch */
            double cx = 65 + 130 * gx + 4 * urand(), cy = 75 + 150 * gy + 4 * urand();
            double rot = 2 * PI * urand(), R = 30 + 12 * urand();
            int n;
            if (gy == 0) { /* star, inner radius 0.45 R */
                n = 10;
                for (int i = 0; i < n; i++) {
                    double r = i % 2 ? 0.45 * R : R, t = rot + PI * i / 5;
                    p[i].x = cx + r * cos(t);
                    p[i].y = cy + r * sin(t);
                }
            } else { /* L: a 2R x 2R square less a 1.2R x 1.2R corner */
                static const double L[6][2] = {{-1, -1},     {1, -1},   {1, -0.2},
                                               {-0.2, -0.2}, {-0.2, 1}, {-1, 1}};
                n = 6;
                for (int i = 0; i < n; i++) {
                    double x = R * L[i][0], y = R * L[i][1];
                    p[i].x = cx + x * cos(rot) - y * sin(rot);
                    p[i].y = cy + x * sin(rot) + y * cos(rot);
                }
            }
            nv[ns] = n;
            solidity[ns] = 0; /* set below from the shape's hull */
            draw(&s, p, n, col, bg);
            ns++;
        }
    void *img = quantise(&s, 8, 0.01, NULL);
    fc_image_options o;
    fc_image_options_default(&o);
    o.want_outlines = 1;
    o.split = FC_IMAGE_OFF; /* a star has five deep concavities: AUTO would cut it */
    fc_error err = {{0}};
    fc_status st;
    fc_image_result *r = measure(img, W, H, 1, 8, &o, &st, &err);
    CHECK(st == FC_OK && fc_image_result_count(r) == (size_t)ns,
          "non-convex scene: status %d, %zu particles of %d", st, fc_image_result_count(r), ns);
    double worst_dist = 0, worst_area = 0, worst_sol = 0, worst_sol_star = 0;
    int simple = 0, found = 0;
    for (int k = 0; k < ns && st == FC_OK; k++) {
        const pt *p = shapes[k];
        int n = nv[k];
        double tx = 0, ty = 0, ta = poly_area(p, n);
        for (int i = 0; i < n; i++) {
            tx += p[i].x / n;
            ty += p[i].y / n;
        }
        double d;
        const fc_particle *q = nearest(r, tx, ty, &d);
        size_t idx = (size_t)(q - fc_image_result_particles(r));
        const double *xy;
        size_t m = fc_image_result_outline(r, idx, &xy);
        if (m < 3 || !xy)
            continue;
        found++;
        for (size_t i = 0; i < m; i++)
            worst_dist = fmax(worst_dist, boundary_distance(p, n, xy[2 * i], xy[2 * i + 1]));
        worst_area = fmax(worst_area, fabs(outline_area(xy, m) / ta - 1));
        fc_shape *sh = NULL, *hull = NULL;
        if (fc_shape_outline(m, xy, 0, &sh, &err) == FC_OK &&
            fc_shape_outline(m, xy, 1, &hull, &err) == FC_OK) {
            simple++;
            /* true solidity: area over hull area (the hull of the drawn vertices) */
            fc_shape *th = NULL;
            double txy[24];
            for (int i = 0; i < n; i++) {
                txy[2 * i] = p[i].x;
                txy[2 * i + 1] = p[i].y;
            }
            if (fc_shape_outline((size_t)n, txy, 1, &th, &err) == FC_OK) {
                solidity[k] = ta / fc_shape_area(th);
                double e = fabs(fc_shape_area(sh) / fc_shape_area(hull) - solidity[k]);
                if (n == 6)
                    worst_sol = fmax(worst_sol, e);
                else
                    worst_sol_star = fmax(worst_sol_star, e);
                fc_shape_free(th);
            }
        }
        fc_shape_free(sh);
        fc_shape_free(hull);
    }
    CHECK(found == ns, "%d of %d particles have an outline", found, ns);
    CHECK(simple == ns, "%d of %d outlines are simple polygons (fc_shape_outline)", simple, ns);
    CHECK(worst_dist < 0.6, "every outline vertex within %.3f px < 0.6 px of the true boundary",
          worst_dist);
    CHECK(worst_area < 0.01, "outline areas within %.3f%% < 1%% of the true areas",
          100 * worst_area);
    /* over 12 draws of the scene (seeds of the shared random sequence): L shapes
     * 0.0011-0.0029, stars 0.022-0.030 */
    CHECK(worst_sol < 0.004, "L shapes: outline solidity within %.4f < 0.004 of the truth %.3f",
          worst_sol, solidity[1]);
    /* A 36-degree tip is thinner than a pixel over its last 1.5 px, where no pixel is half
     * covered: the 0.5 level stops short there, and the hull loses about 4% of its area. */
    CHECK(worst_sol_star < 0.035, "stars: outline solidity within %.4f < 0.035 of the truth %.3f",
          worst_sol_star, solidity[0]);
    fc_image_result_free(r);

    o.want_outlines = 0;
    r = measure(img, W, H, 1, 8, &o, &st, &err);
    const double *xy = (const double *)&o; /* must be reset to NULL */
    CHECK(st == FC_OK && fc_image_result_outline(r, 0, &xy) == 0 && xy == NULL,
          "no outlines without want_outlines");
    fc_image_result_free(r);
    free(img);
    free(s.v);
}

/* The scene blurred in place by a Gaussian of sd sigma px (separable, to 4 sigma, the
 * border replicated). */
static void blur_scene(scene *s, double sigma)
{
    const int R = (int)ceil(4 * sigma), W = s->w, H = s->h, C = s->ch;
    double k[64], sum = 0;
    for (int i = -R; i <= R; i++)
        sum += k[i + R] = exp(-0.5 * i * i / (sigma * sigma));
    for (int i = 0; i <= 2 * R; i++)
        k[i] /= sum;
    double *t = malloc(sizeof(double) * (size_t)W * H * C);
    for (int pass = 0; pass < 2; pass++) {
        const double *src = pass ? t : s->v;
        double *dst = pass ? s->v : t;
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++)
                for (int c = 0; c < C; c++) {
                    double v = 0;
                    for (int i = -R; i <= R; i++) {
                        int xx = pass ? x : x + i, yy = pass ? y + i : y;
                        xx = xx < 0 ? 0 : xx >= W ? W - 1 : xx;
                        yy = yy < 0 ? 0 : yy >= H ? H - 1 : yy;
                        v += k[i + R] * src[((size_t)yy * W + xx) * C + c];
                    }
                    dst[((size_t)y * W + x) * C + c] = v;
                }
    }
    free(t);
}

/* A 720 x 480 grey scene (background 0.85) of 54 ellipses (areas uniform in [amin, amax],
 * aspect ratios 1 to 1.6, shades 0.2 to 0.4) on a 9 x 6 grid of 80 px cells, their truth
 * in t (64 rows) and their number in *nt. The caller frees s.v. */
static scene ellipse_grid(double amin, double amax, truth *t, int *nt)
{
    const double bg[1] = {0.85};
    scene s = scene_new(720, 480, 1, bg);
    *nt = 0;
    for (int gy = 0; gy < 6; gy++)
        for (int gx = 0; gx < 9; gx++) {
            pt p[MAXV];
            const double area = amin + (amax - amin) * urand(), aspect = 1.0 + 0.6 * urand();
            const double cx = 40 + gx * 80 + 4 * urand(), cy = 40 + gy * 80 + 4 * urand();
            const double col[1] = {0.2 + 0.2 * urand()};
            scaled_shape(p, 200, cx, cy, area, aspect);
            draw_truth(&s, p, 200, col, bg, cx, cy, t, nt);
        }
    return s;
}

/* Small ellipses blurred as a slightly out-of-focus photo gives them: 150-600 px^2 by
 * 1 px, 100-400 px^2 by 0.7 px. Every outline is blurred (the 0.5 level), the area stays
 * within the targets, and the hull is offset for the 0.5 level's inward shift on curved
 * edges (the README's blurred size scene read -1.3 % at 100-200 px^2 and sigma 1 without
 * it); curvature off leaves the shortfall. The correction's constants were fitted on
 * feedcov_synth's ellipses (aspect ratios 1 to 3, tools/curvature_fit.sh); these are
 * rounder (1 to 1.6) and drawn here. Its own random draws. */
static void test_blurred_ellipses_are_corrected(void)
{
    const uint64_t saved = lcg;
    lcg = getenv("FC_TEST_SEED") ? saved ^ 1000003ull : 1000003ull;
    static const struct {
        double sigma, amin, amax;
        int ring;
    } cfg[2] = {{1.0, 150, 600, 4}, {0.7, 100, 400, 3}};
    for (int c = 0; c < 2; c++) {
        truth t[64];
        int nt;
        scene s = ellipse_grid(cfg[c].amin, cfg[c].amax, t, &nt);
        const int W = s.w, H = s.h;
        blur_scene(&s, cfg[c].sigma);
        void *img = quantise(&s, 8, 0.005, NULL);
        fc_image_options o;
        fc_image_options_default(&o);
        o.ring_px = cfg[c].ring; /* at least 3 sigma, as the README advises */
        fc_error err = {{0}};
        double ea[2] = {0, 0}, ep[2] = {0, 0}, sp[2] = {0, 0};
        int m[2] = {0, 0};
        for (int mode = 0; mode < 2; mode++) {
            o.curvature = mode == 0;
            fc_status st;
            fc_image_result *r = measure(img, W, H, 1, 8, &o, &st, &err);
            const fc_image_report *rep = st == FC_OK ? fc_image_result_report(r) : NULL;
            CHECK(rep && fc_image_result_count(r) == (size_t)nt && rep->blurred_edges == (size_t)nt,
                  "sigma %.1f, curvature %s: status %d, %zu particles and %zu blurred outlines "
                  "of %d",
                  cfg[c].sigma, mode ? "off" : "on", st, rep ? fc_image_result_count(r) : 0,
                  rep ? rep->blurred_edges : 0, nt);
            for (int i = 0; i < nt && rep; i++) {
                double d;
                const fc_particle *q = nearest(r, t[i].cx, t[i].cy, &d);
                if (!q || d > 3)
                    continue;
                const double e = q->hull_perimeter_px / t[i].perim - 1;
                ea[mode] += q->area_px / t[i].area - 1;
                ep[mode] += e;
                sp[mode] += e * e;
                m[mode]++;
            }
            fc_image_result_free(r);
        }
        for (int mode = 0; mode < 2; mode++) {
            ea[mode] /= m[mode] > 0 ? m[mode] : 1;
            ep[mode] /= m[mode] > 0 ? m[mode] : 1;
            sp[mode] = m[mode] > 1
                           ? sqrt(fmax(sp[mode] / m[mode] - ep[mode] * ep[mode], 0) / (m[mode] - 1))
                           : 1;
        }
        CHECK(m[0] == nt && fabs(ea[0]) < 0.001,
              "blurred ellipses, sigma %.1f: area bias %+.3f%% within 0.1%% (%d matched)",
              cfg[c].sigma, 100 * ea[0], m[0]);
        CHECK(ea[0] == ea[1], "sigma %.1f: the area does not depend on the curvature correction",
              cfg[c].sigma);
        CHECK(ep[1] < -0.0025,
              "blurred ellipses, sigma %.1f, curvature off: hull perimeter bias %+.3f%% (the 0.5 "
              "level's inward shift, beyond -0.25%%)",
              cfg[c].sigma, 100 * ep[1]);
        CHECK(fabs(ep[0]) < 0.001 + 3 * sp[0] && fabs(ep[0]) < 0.25 * fabs(ep[1]),
              "blurred ellipses, sigma %.1f, corrected: hull perimeter bias %+.3f%% +- %.3f%% "
              "within 0.1%% and 3 standard errors, under a quarter of the uncorrected",
              cfg[c].sigma, 100 * ep[0], 100 * sp[0]);
        free(img);
        free(s.v);
    }
    lcg = saved;
}

/* An 8-bit BGR image as a baseline JPEG of the given quality, its luma sampled hs x vs
 * times as finely as its chroma (2 2: 4:2:0, 1 1: 4:4:4), by libjpeg itself. */
static int write_jpeg(const char *path, const unsigned char *bgr, int w, int h, int quality, int hs,
                      int vs)
{
    FILE *fp = fopen(path, "wb");
    if (!fp)
        return 0;
    struct jpeg_compress_struct c;
    struct jpeg_error_mgr e;
    c.err = jpeg_std_error(&e);
    jpeg_create_compress(&c);
    jpeg_stdio_dest(&c, fp);
    c.image_width = (JDIMENSION)w;
    c.image_height = (JDIMENSION)h;
    c.input_components = 3;
    c.in_color_space = JCS_EXT_BGR;
    jpeg_set_defaults(&c);
    jpeg_set_quality(&c, quality, TRUE);
    c.comp_info[0].h_samp_factor = hs;
    c.comp_info[0].v_samp_factor = vs;
    for (int k = 1; k < 3; k++)
        c.comp_info[k].h_samp_factor = c.comp_info[k].v_samp_factor = 1;
    jpeg_start_compress(&c, TRUE);
    while (c.next_scanline < c.image_height) {
        JSAMPROW row = (JSAMPROW)(bgr + (size_t)c.next_scanline * (size_t)w * 3);
        jpeg_write_scanlines(&c, &row, 1);
    }
    jpeg_finish_compress(&c);
    jpeg_destroy_compress(&c);
    return fclose(fp) == 0;
}

/* Blurred particles' interiors and the automatic ring. The pixels a blurred particle's
 * own colour is taken from are blurred too, and every coverage read high by the factor
 * the measurement divides back (blurred_interior): before that, small ellipses at 1 px
 * read +1.5 to +3 % in area, larger ones at 1.7 px +0.8 % (tools' scenes). With ring_px
 * 0 the ring is chosen from the outlines' median blur; unblurred, it stays 2. Its own
 * random draws, as test_blurred_ellipses_are_corrected's. */
static void test_blurred_interiors_and_the_automatic_ring(void)
{
    const uint64_t saved = lcg;
    lcg = getenv("FC_TEST_SEED") ? saved ^ 2000003ull : 2000003ull;
    static const struct {
        double sigma, amin, amax, tol;
    } cfg[3] = {{1.0, 60, 250, 0.0025}, {1.7, 600, 1500, 0.0015}, {0.0, 60, 250, 0.0025}};
    for (int c = 0; c < 3; c++) {
        truth t[64];
        int nt;
        scene s = ellipse_grid(cfg[c].amin, cfg[c].amax, t, &nt);
        const int W = s.w, H = s.h;
        if (cfg[c].sigma > 0)
            blur_scene(&s, cfg[c].sigma);
        void *img = quantise(&s, 8, 0.005, NULL);
        fc_image_options o;
        fc_image_options_default(&o); /* ring_px 0: automatic */
        fc_error err = {{0}};
        fc_status st;
        fc_image_result *r = measure(img, W, H, 1, 8, &o, &st, &err);
        const fc_image_report *rep = st == FC_OK ? fc_image_result_report(r) : NULL;
        const int want_ring =
            cfg[c].sigma > 0 && rep ? (int)ceil(3 * rep->blur_sigma_median - 0.05) : 2;
        CHECK(rep && fc_image_result_count(r) == (size_t)nt && rep->ring_auto &&
                  rep->ring_px == want_ring &&
                  (cfg[c].sigma > 0 ? fabs(rep->blur_sigma_median / cfg[c].sigma - 1) < 0.1
                                    : rep->blurred_edges == 0),
              "sigma %.1f: status %d, %zu particles of %d, ring %d px (automatic %d; %d wanted), "
              "blur sigma %.3f px median",
              cfg[c].sigma, st, rep ? fc_image_result_count(r) : 0, nt, rep ? rep->ring_px : 0,
              rep ? rep->ring_auto : 0, want_ring, rep ? rep->blur_sigma_median : 0);
        double ea = 0, sa = 0;
        int m = 0;
        for (int i = 0; i < nt && rep; i++) {
            double d;
            const fc_particle *q = nearest(r, t[i].cx, t[i].cy, &d);
            if (!q || d > 3)
                continue;
            const double e = q->area_px / t[i].area - 1;
            ea += e;
            sa += e * e;
            m++;
        }
        ea /= m > 0 ? m : 1;
        const double se = m > 1 ? sqrt(fmax(sa / m - ea * ea, 0) / (m - 1)) : 1;
        CHECK(m == nt && fabs(ea) < cfg[c].tol,
              "sigma %.1f, %g-%g px^2: area bias %+.3f%% (se %.3f%%) within %.2f%% (%d matched)",
              cfg[c].sigma, cfg[c].amin, cfg[c].amax, 100 * ea, 100 * se, 100 * cfg[c].tol, m);
        fc_image_result_free(r);
        free(img);
        free(s.v);
    }
    lcg = saved;
}

/* The automatic ring widened on a blurred scene moves the border test with it: a disc
 * whose blob starts 4 px from the left edge is kept with a 2 px ring and cut by the
 * border with the wider automatic one (filled again, not the whole scene rebuilt); with
 * keep_border it stays, flagged, weight 0, and the others do not move. */
static void test_a_wider_ring_moves_the_border_test(void)
{
    const int W = 480, H = 320;
    double bg[1] = {0.85}, col[1] = {0.3};
    scene s = scene_new(W, H, 1, bg);
    int n = 0;
    for (int gy = 0; gy < 3; gy++)
        for (int gx = 0; gx < 4; gx++) {
            pt p[MAXV];
            /* the first disc: true edge 5 px from the left, its blob (threshold below the
             * 0.5 level) from column 4 */
            const double cx = gx == 0 && gy == 0 ? 5 + 14 : 90 + gx * 100, cy = 60 + gy * 100;
            scaled_shape(p, 200, cx, cy, PI * 14 * 14, 1.0);
            draw(&s, p, 200, col, bg);
            n++;
        }
    blur_scene(&s, 1.7);
    void *img = quantise(&s, 8, 0.005, NULL);
    fc_image_options o;
    fc_error err = {{0}};
    fc_status st;
    double areas[2][16];
    int bx[2][16];
    size_t counts[2] = {0, 0};
    for (int mode = 0; mode < 2; mode++) {
        fc_image_options_default(&o);
        o.ring_px = mode == 0 ? 2 : 0;
        fc_image_result *r = measure(img, W, H, 1, 8, &o, &st, &err);
        const fc_image_report *rep = st == FC_OK ? fc_image_result_report(r) : NULL;
        counts[mode] = rep ? fc_image_result_count(r) : 0;
        for (size_t i = 0; i < counts[mode] && i < 16; i++) {
            areas[mode][i] = fc_image_result_particles(r)[i].area_px;
            bx[mode][i] = fc_image_result_particles(r)[i].bbox_x * 1000 +
                          fc_image_result_particles(r)[i].bbox_y;
        }
        CHECK(rep && (mode == 0
                          ? rep->ring_px == 2 && counts[0] == (size_t)n && rep->rejected_border == 0
                          : rep->ring_px >= 5 && counts[1] == (size_t)n - 1 &&
                                rep->rejected_border == 1),
              "ring %s: status %d, ring %d px, %zu particles of %d, %zu cut by the border",
              mode ? "automatic" : "2 px", st, rep ? rep->ring_px : 0, counts[mode], n,
              rep ? rep->rejected_border : 0);
        fc_image_result_free(r);
    }
    fc_image_options_default(&o);
    o.keep_border = 1;
    fc_image_result *r = measure(img, W, H, 1, 8, &o, &st, &err);
    int nb = 0, same = st == FC_OK && counts[1] + 1 == fc_image_result_count(r);
    for (size_t i = 0; st == FC_OK && i < fc_image_result_count(r); i++) {
        const fc_particle *q = &fc_image_result_particles(r)[i];
        nb += q->border == 1 && q->weight == 0.0;
        /* the others as without keep_border (matched by their boxes) */
        if (q->border)
            continue;
        int found = 0;
        for (size_t j = 0; j < counts[1] && j < 16; j++)
            found |= bx[1][j] == q->bbox_x * 1000 + q->bbox_y && areas[1][j] == q->area_px;
        same &= found;
    }
    CHECK(st == FC_OK && fc_image_result_count(r) == (size_t)n && nb == 1 && same,
          "automatic ring, keep_border: %zu rows, %d with border=1 weight=0, the others' areas "
          "%s",
          st == FC_OK ? fc_image_result_count(r) : 0, nb, same ? "unchanged" : "CHANGED");
    fc_image_result_free(r);
    free(img);
    free(s.v);
}

/* Colour flakes saved as JPEG. With 4:2:0 chroma the colour edges are blurred by the
 * chroma's upsampling and the hull of the colour coverage's boundary points lies outward
 * (ellipses read +0.2 %); luma_edges AUTO finds the subsampling in the file and locates
 * the edges in the luma, for the flakes with luma contrast (not the pale yellow ones);
 * the area still comes from the colour coverage, so it does not move. With 4:4:4 chroma
 * and in grey files nothing changes. Its own random draws (the shared sequence is left
 * as it was; other ones with FC_TEST_SEED). The pale yellow flakes, without luma
 * contrast, keep the colour coverage and its blur: open. */
static void test_subsampled_chroma_edges_come_from_luma(const char *tmpdir)
{
    const uint64_t saved = lcg;
    lcg = getenv("FC_TEST_SEED") ? saved ^ 20261214ull : 20261214ull;
    const int W = 800, H = 600;
    double bg[3] = {0.85, 0.85, 0.85};
    scene s = scene_new(W, H, 3, bg);
    truth t[64];
    int nt = 0, pale = 0, is_pale[64];
    /* dark blue, red, green, pale yellow (luma contrast 0.08 of its colour distance) */
    static const double pal[4][3] = {
        {0.5, 0.1, 0.05}, {0.15, 0.2, 0.85}, {0.2, 0.55, 0.1}, {0.35, 0.95, 0.98}};
    for (int gy = 0; gy < 6; gy++)
        for (int gx = 0; gx < 8; gx++) {
            pt p[MAXV];
            const int kind = (gx + gy) % 3, k = (gx + 3 * gy) % 4;
            const int n = kind == 0 ? 4 + (gx % 4) : 200;
            const double area = 500 + 2000 * urand(), aspect = kind == 0 ? 1.0 : 1.0 + urand();
            const double cx = 50 + gx * 100 + 6 * urand(), cy = 50 + gy * 100 + 6 * urand();
            scaled_shape(p, n, cx, cy, area, aspect);
            is_pale[nt] = k == 3;
            pale += k == 3;
            draw_truth(&s, p, n, pal[k], bg, cx, cy, t, &nt);
        }
    unsigned char *img = quantise(&s, 8, 0.005, NULL);
    char path[3][1024];
    static const int samp[3][2] = {{2, 2}, {1, 1}, {2, 1}};
    static const char *const name[3] = {"4:2:0", "4:4:4", "4:2:2"};
    for (int j = 0; j < 3; j++) {
        snprintf(path[j], sizeof path[j], "%s/chroma-%d%d.jpg", tmpdir, samp[j][0], samp[j][1]);
        CHECK(write_jpeg(path[j], img, W, H, 95, samp[j][0], samp[j][1]), "wrote %s", path[j]);
    }
    fc_image_options o;
    fc_image_options_default(&o);
    fc_error err = {{0}};
    /* [file][AUTO, OFF] mean relative errors: hull perimeter of the flakes with luma
     * contrast, area of all */
    double bias[3][2], area_bias[3][2], perr[3][2][64];
    for (int j = 0; j < 3; j++)
        for (int mode = 0; mode < 2; mode++) {
            o.luma_edges = mode == 0 ? FC_IMAGE_AUTO : FC_IMAGE_OFF;
            fc_image_result *r = NULL;
            fc_status st = fc_image_measure_file(path[j], &o, &r, &err);
            CHECK(st == FC_OK && fc_image_result_count(r) == (size_t)nt,
                  "%s, luma_edges %s: status %d, %zu particles of %d (%s)", name[j],
                  mode ? "off" : "auto", st, st == FC_OK ? fc_image_result_count(r) : 0, nt,
                  err.msg);
            bias[j][mode] = area_bias[j][mode] = NAN;
            if (st != FC_OK)
                continue;
            const fc_image_report *rep = fc_image_result_report(r);
            CHECK(rep->chroma_sampling[0] == samp[j][0] && rep->chroma_sampling[1] == samp[j][1],
                  "%s: chroma sampling %d x %d read from the file", name[j],
                  rep->chroma_sampling[0], rep->chroma_sampling[1]);
            const size_t want = mode == 0 && j != 1 ? (size_t)(nt - pale) : 0;
            CHECK(rep->luma_edges == want, "%s, luma_edges %s: %zu edges in the luma, want %zu",
                  name[j], mode ? "off" : "auto", rep->luma_edges, want);
            double ep = 0, ea = 0;
            int m = 0;
            for (int i = 0; i < nt; i++) {
                double d;
                const fc_particle *q = nearest(r, t[i].cx, t[i].cy, &d);
                if (!q || d > 3)
                    continue;
                m++;
                ea += q->area_px / t[i].area - 1;
                perr[j][mode][i] = q->hull_perimeter_px / t[i].perim - 1;
                ep += is_pale[i] ? 0 : perr[j][mode][i];
            }
            bias[j][mode] = m == nt ? ep / (nt - pale) : NAN;
            area_bias[j][mode] = m == nt ? ea / nt : NAN;
            fc_image_result_free(r);
        }
    /* against the 4:4:4 file's, whose colour edges are sharp, flake by flake: the mean
     * difference, its standard error, and the mean absolute difference (the chroma's blur
     * moves an ellipse's hull outward and rounds a polygon's corners: the two cancel in the
     * mean) */
    double dm[3][2], dse[3][2], dabs[3][2];
    for (int f = 0; f < 3; f++)
        for (int mode = 0; mode < 2; mode++) {
            double s1 = 0, s2 = 0, sa = 0;
            for (int i = 0; i < nt; i++)
                if (!is_pale[i]) {
                    const double d = perr[f][mode][i] - perr[1][0][i];
                    s1 += d;
                    s2 += d * d;
                    sa += fabs(d);
                }
            const int n = nt - pale;
            dm[f][mode] = s1 / n;
            dse[f][mode] = sqrt(fmax(s2 / n - dm[f][mode] * dm[f][mode], 0) / (n - 1));
            dabs[f][mode] = sa / n;
        }
    CHECK(dabs[0][1] > 0.001,
          "4:2:0 from the colour coverage: hull perimeters %.3f%% from 4:4:4's on average "
          "(mean %+.3f%%; the chroma's blur: over 0.1%%)",
          100 * dabs[0][1], 100 * dm[0][1]);
    for (int f = 0; f < 3; f += 2)
        CHECK(dabs[f][0] < 0.25 * dabs[0][1] && fabs(dm[f][0]) < 3 * dse[f][0] &&
                  fabs(bias[f][0]) < 0.001,
              "%s in the luma: hull perimeters %.3f%% from 4:4:4's on average (under a quarter "
              "of the colour coverage's), mean %+.3f%% +- %.3f%% (within 3 standard errors); "
              "bias %+.3f%% within 0.1%%",
              name[f], 100 * dabs[f][0], 100 * dm[f][0], 100 * dse[f][0], 100 * bias[f][0]);
    /* the pale flakes keep the colour coverage, and its blur (open) */
    double pabs = 0;
    int psame = 1;
    for (int i = 0; i < nt; i++)
        if (is_pale[i]) {
            pabs += fabs(perr[0][0][i] - perr[1][0][i]) / pale;
            psame &= perr[0][0][i] == perr[0][1][i];
        }
    CHECK(psame,
          "4:2:0, pale flakes: the colour coverage either way (hulls %.3f%% from 4:4:4's "
          "on average)",
          100 * pabs);
    CHECK(bias[1][0] == bias[1][1], "4:4:4: the same perimeters either way (bias %+.3f%%)",
          100 * bias[1][0]);
    CHECK(area_bias[0][0] == area_bias[0][1] && fabs(area_bias[0][0]) < 0.001,
          "4:2:0: area from the colour coverage either way (bias %+.3f%%, within 0.1%%)",
          100 * area_bias[0][0]);
    /* grey files have no chroma */
    snprintf(path[0], sizeof path[0], "%s/Cell_Colony.jpg", FC_TEST_DATA);
    fc_image_options_default(&o);
    fc_image_result *r = NULL;
    fc_status st = fc_image_measure_file(path[0], &o, &r, &err);
    const fc_image_report *rep = st == FC_OK ? fc_image_result_report(r) : NULL;
    CHECK(rep && rep->chroma_sampling[0] == 1 && rep->chroma_sampling[1] == 1 &&
              rep->luma_edges == 0,
          "grey JPEG: chroma 1 x 1, no edges in the luma (status %d)", st);
    fc_image_result_free(r);
    /* ON: a view in memory, whose file is unknown, in the luma too */
    o.luma_edges = FC_IMAGE_ON;
    r = measure(img, W, H, 3, 8, &o, &st, &err);
    rep = st == FC_OK ? fc_image_result_report(r) : NULL;
    CHECK(rep && rep->luma_edges == (size_t)(nt - pale) && rep->chroma_sampling[0] == 1,
          "luma_edges ON on a view: %zu edges in the luma, want %d", rep ? rep->luma_edges : 0,
          nt - pale);
    fc_image_result_free(r);
    o.luma_edges = (fc_image_switch)3; /* in the enum's range, not one of its values */
    r = measure(img, W, H, 3, 8, &o, &st, &err);
    CHECK(st == FC_EINVAL && r == NULL, "luma_edges 3 refused: status %d (%s)", st, err.msg);
    free(img);
    free(s.v);
    lcg = saved;
}

int main(int argc, char **argv)
{
    if (getenv("FC_TEST_SEED"))
        lcg = strtoull(getenv("FC_TEST_SEED"), NULL, 10);
    const char *tmp = argc > 1 ? argv[1] : "/tmp";
    test_separated_scene_is_measured_to_subpixel_accuracy(8, 0);
    test_separated_scene_is_measured_to_subpixel_accuracy(16, 0);
    test_separated_scene_is_measured_to_subpixel_accuracy(8, 1);
    test_noisy_edges_do_not_inflate_the_hull();
    test_short_edges_are_not_taken_for_corners();
    test_touching_pair_is_split_only_when_allowed();
    test_border_particles_are_excluded_and_weights_follow_miles_lantuejoul();
    test_uneven_lighting_is_detected_and_corrected();
    test_shape_factor_is_at_least_one_for_tiny_particles();
    test_empty_full_single_and_bad_views();
    test_outlines_follow_non_convex_particles();
    test_files(tmp);
    /* last: these draw from the shared random sequence, which the scenes above depend on */
    test_curved_edges_are_corrected_for_curvature();
    test_small_polygons_keep_their_corners();
    test_end_to_side_pair_is_split_and_a_crescent_is_not();
    test_subsampled_chroma_edges_come_from_luma(tmp);
    test_blurred_ellipses_are_corrected();
    test_blurred_interiors_and_the_automatic_ring();
    test_a_wider_ring_moves_the_border_test();
    printf("test_image: %d passed, %d failed\n", passed, failed);
    return failed != 0;
}

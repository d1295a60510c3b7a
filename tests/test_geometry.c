/* Tests of the simulator's shapes and exact overlap tests (geometry.c) against an
 * independent reference: the area of intersection by polygon clipping (Sutherland-Hodgman
 * of one polygon against the ear-clipped triangles of the other), and for discs the
 * bracket between inscribed and circumscribed polygons. GPL-3.0-or-later. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "feedcov/simulate.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int failures = 0;

static void check(int ok, const char *name, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static void check(int ok, const char *name, const char *fmt, ...)
{
    va_list ap;
    printf("%s %s: ", ok ? "PASS" : "FAIL", name);
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
    printf("\n");
    if (!ok)
        failures++;
}

/* A library call the test relies on: its status must be FC_OK (never ignored). */
#define CHECK_OK(call)                                                                             \
    do {                                                                                           \
        fc_status st_ok_ = (call);                                                                 \
        check(st_ok_ == FC_OK, #call, "%s", fc_strerror(st_ok_));                                  \
    } while (0)

static void check_close(const char *name, double observed, double expected, double rtol)
{
    check(fabs(observed - expected) <= rtol * fabs(expected), name,
          "observed %.15g, expected %.15g", observed, expected);
}

/* ---- reference: polygon clipping ---------------------------------------------------- */

typedef struct poly {
    size_t n;
    double *v;
} poly;

static double shoelace(size_t n, const double *v)
{
    double a = 0.0;
    for (size_t i = 0; i < n; i++) {
        size_t j = (i + 1) % n;
        a += v[2 * i] * v[2 * j + 1] - v[2 * j] * v[2 * i + 1];
    }
    return 0.5 * a;
}

/* Clips subject (any simple polygon) against the counter-clockwise triangle t; returns
 * the signed area of the result, which is the area of the intersection. */
static double clip_area(const poly *subj, const double *t)
{
    size_t cap = 2 * subj->n + 16;
    double *in = malloc(2 * cap * sizeof *in), *out = malloc(2 * cap * sizeof *out);
    memcpy(in, subj->v, 2 * subj->n * sizeof *in);
    size_t n = subj->n;
    for (int e = 0; e < 3 && n > 0; e++) {
        const double *a = t + 2 * e, *b = t + 2 * ((e + 1) % 3);
        size_t m = 0;
        for (size_t i = 0; i < n; i++) {
            const double *p = in + 2 * i, *q = in + 2 * ((i + 1) % n);
            double dp = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
            double dq = (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0]);
            if (dp >= 0.0) {
                out[2 * m] = p[0];
                out[2 * m + 1] = p[1];
                m++;
            }
            if ((dp >= 0.0) != (dq >= 0.0)) {
                double s = dp / (dp - dq);
                out[2 * m] = p[0] + s * (q[0] - p[0]);
                out[2 * m + 1] = p[1] + s * (q[1] - p[1]);
                m++;
            }
        }
        double *tmp = in;
        in = out;
        out = tmp;
        n = m;
    }
    double a = n >= 3 ? shoelace(n, in) : 0.0;
    free(in);
    free(out);
    return a;
}

/* Ear clipping of a simple counter-clockwise polygon into n - 2 triangles (tri: 6 each). */
static size_t ear_clip(const poly *p, double *tri)
{
    size_t n = p->n, nt = 0;
    size_t *idx = malloc(n * sizeof *idx);
    for (size_t i = 0; i < n; i++)
        idx[i] = i;
    const double *v = p->v;
    while (n > 3) {
        int found = 0;
        for (size_t i = 0; i < n && !found; i++) {
            size_t a = idx[(i + n - 1) % n], b = idx[i], c = idx[(i + 1) % n];
            double cr = (v[2 * b] - v[2 * a]) * (v[2 * c + 1] - v[2 * a + 1]) -
                        (v[2 * b + 1] - v[2 * a + 1]) * (v[2 * c] - v[2 * a]);
            if (cr <= 0.0)
                continue;
            int inside = 0;
            for (size_t j = 0; j < n && !inside; j++) {
                size_t q = idx[j];
                if (q == a || q == b || q == c)
                    continue;
                double px = v[2 * q], py = v[2 * q + 1];
                double d1 = (v[2 * b] - v[2 * a]) * (py - v[2 * a + 1]) -
                            (v[2 * b + 1] - v[2 * a + 1]) * (px - v[2 * a]);
                double d2 = (v[2 * c] - v[2 * b]) * (py - v[2 * b + 1]) -
                            (v[2 * c + 1] - v[2 * b + 1]) * (px - v[2 * b]);
                double d3 = (v[2 * a] - v[2 * c]) * (py - v[2 * c + 1]) -
                            (v[2 * a + 1] - v[2 * c + 1]) * (px - v[2 * c]);
                inside = d1 >= 0.0 && d2 >= 0.0 && d3 >= 0.0;
            }
            if (inside)
                continue;
            double t[6] = {v[2 * a], v[2 * a + 1], v[2 * b], v[2 * b + 1], v[2 * c], v[2 * c + 1]};
            memcpy(tri + 6 * nt++, t, sizeof t);
            memmove(idx + i, idx + i + 1, (n - i - 1) * sizeof *idx);
            n--;
            found = 1;
        }
        if (!found)
            break;
    }
    if (n == 3) {
        double t[6] = {v[2 * idx[0]],     v[2 * idx[0] + 1], v[2 * idx[1]],
                       v[2 * idx[1] + 1], v[2 * idx[2]],     v[2 * idx[2] + 1]};
        memcpy(tri + 6 * nt++, t, sizeof t);
    }
    free(idx);
    return nt;
}

/* Placed copy of a polygon (or an n-gon standing in for a disc of radius r). */
static poly placed(const fc_shape *s, double x, double y, double c, double sn, size_t disc_n,
                   double disc_scale)
{
    poly p;
    double r;
    if (fc_shape_is_disc(s, &r)) {
        p.n = disc_n;
        p.v = malloc(2 * p.n * sizeof *p.v);
        for (size_t i = 0; i < p.n; i++) {
            double t = 2.0 * M_PI * (double)i / (double)p.n;
            p.v[2 * i] = x + disc_scale * r * cos(t);
            p.v[2 * i + 1] = y + disc_scale * r * sin(t);
        }
        return p;
    }
    const double *v;
    p.n = fc_shape_vertices(s, &v);
    p.v = malloc(2 * p.n * sizeof *p.v);
    for (size_t i = 0; i < p.n; i++) {
        p.v[2 * i] = x + c * v[2 * i] - sn * v[2 * i + 1];
        p.v[2 * i + 1] = y + sn * v[2 * i] + c * v[2 * i + 1];
    }
    return p;
}

static double inter_area(const poly *a, const poly *b)
{
    double *tri = malloc(6 * b->n * sizeof *tri);
    size_t nt = ear_clip(b, tri);
    double s = 0.0;
    for (size_t i = 0; i < nt; i++)
        s += clip_area(a, tri + 6 * i);
    free(tri);
    return s;
}

/* A fixed-seed generator for the test placements (not the simulator's). */
static unsigned long long lcg = 12345;
static double urand(void)
{
    lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(lcg >> 11) * 0x1.0p-53;
}

/* Random placements of b around a; the overlap test must agree with the reference. */
static void overlap_against_reference(const char *name, const fc_shape *a, const fc_shape *b,
                                      int trials)
{
    int mismatches = 0, ambiguous = 0, overlaps = 0, asym = 0;
    double ra = fc_shape_radius(a), rb = fc_shape_radius(b);
    double scale = fmin(fc_shape_area(a), fc_shape_area(b));
    int discs = fc_shape_is_disc(a, NULL) || fc_shape_is_disc(b, NULL);
    size_t dn = fc_shape_is_disc(a, NULL) && fc_shape_is_disc(b, NULL) ? 128 : 1024;
    for (int t = 0; t < trials; t++) {
        double ta = 2.0 * M_PI * urand(), tb = 2.0 * M_PI * urand();
        double ca = cos(ta), sa = sin(ta), cb = cos(tb), sb = sin(tb);
        double ax = urand() - 0.5, ay = urand() - 0.5;
        double w = 1.05 * (ra + rb);
        double bx = ax + w * (2.0 * urand() - 1.0), by = ay + w * (2.0 * urand() - 1.0);
        int got = fc_shape_overlap(a, ax, ay, ca, sa, b, bx, by, cb, sb);
        int back = fc_shape_overlap(b, bx, by, cb, sb, a, ax, ay, ca, sa);
        if (got != back)
            asym++;
        overlaps += got == 1;
        int expect;
        if (!discs) {
            poly pa = placed(a, ax, ay, ca, sa, 0, 1.0), pb = placed(b, bx, by, cb, sb, 0, 1.0);
            double ar = inter_area(&pa, &pb);
            free(pa.v);
            free(pb.v);
            expect = ar > 1e-9 * scale ? 1 : (ar <= 1e-14 * scale ? 0 : -1);
        } else {
            /* inscribed polygons overlap => discs overlap; circumscribed disjoint => not */
            poly ia = placed(a, ax, ay, ca, sa, dn, 1.0), ib = placed(b, bx, by, cb, sb, dn, 1.0);
            double sc = 1.0 / cos(M_PI / (double)dn);
            poly oa = placed(a, ax, ay, ca, sa, dn, sc), ob = placed(b, bx, by, cb, sb, dn, sc);
            double ain = inter_area(&ia, &ib), aout = inter_area(&oa, &ob);
            free(ia.v);
            free(ib.v);
            free(oa.v);
            free(ob.v);
            expect = ain > 1e-9 * scale ? 1 : (aout <= 0.0 ? 0 : -1);
        }
        if (expect < 0)
            ambiguous++;
        else if (expect != got)
            mismatches++;
    }
    char label[160];
    snprintf(label, sizeof label,
             "overlap_matches_clipping_reference_%s (%d trials, %d overlap, "
             "%d within the reference's tolerance band)",
             name, trials, overlaps, ambiguous);
    check(mismatches == 0, label, "mismatches %d, expected 0", mismatches);
    snprintf(label, sizeof label, "overlap_is_symmetric_%s", name);
    check(asym == 0, label, "asymmetric answers %d, expected 0", asym);
    /* The placements must exercise both answers. */
    snprintf(label, sizeof label, "placements_cover_both_answers_%s", name);
    check(overlaps > trials / 10 && overlaps < trials - trials / 10, label,
          "overlapping placements %d of %d", overlaps, trials);
}

#define EXPECT_EINVAL(name, call)                                                                  \
    do {                                                                                           \
        bad = (fc_shape *)&err;                                                                    \
        fc_status st_ = call;                                                                      \
        expect_error(name, st_, bad);                                                              \
    } while (0)

static void expect_error(const char *name, fc_status st, fc_shape *s)
{
    check(st == FC_EINVAL && s == NULL, name, "status %d, expected %d", (int)st, (int)FC_EINVAL);
}

int main(void)
{
    fc_error err;
    fc_shape *rect, *rect2, *tri, *pent, *ell, *ell_big, *disc, *disc2, *lshape, *star, *lhull;
    CHECK_OK(fc_shape_rect(1.0, 2.0, &rect, &err));
    CHECK_OK(fc_shape_rect(3.0, 0.5, &rect2, &err));
    CHECK_OK(fc_shape_regular(3, 1.0, &tri, &err));
    CHECK_OK(fc_shape_regular(5, 0.8, &pent, &err));
    CHECK_OK(fc_shape_ellipse(2.0, 1.0, 16, &ell, &err));
    CHECK_OK(fc_shape_ellipse(2.5, 1.0, 200, &ell_big, &err));
    CHECK_OK(fc_shape_disc(1.0, &disc, &err));
    CHECK_OK(fc_shape_ellipse(0.6, 0.6, 64, &disc2, &err)); /* a == b: the exact disc */
    /* An L (clockwise, to check reorientation) and a 5-pointed star. */
    double L[] = {0, 0, 0, 2, 1, 2, 1, 1, 2, 1, 2, 0};
    CHECK_OK(fc_shape_outline(6, L, 0, &lshape, &err));
    CHECK_OK(fc_shape_outline(6, L, 1, &lhull, &err));
    double S[20];
    for (int i = 0; i < 10; i++) {
        double r = i % 2 ? 0.4 : 1.0, t = 2.0 * M_PI * i / 10.0;
        S[2 * i] = r * cos(t);
        S[2 * i + 1] = r * sin(t);
    }
    CHECK_OK(fc_shape_outline(10, S, 0, &star, &err));

    /* ---- exact sizes ---- */
    check_close("rect_area_is_w_h", fc_shape_area(rect), 2.0, 1e-15);
    check_close("rect_perimeter_is_2_w_plus_h", fc_shape_perimeter(rect), 6.0, 1e-15);
    check_close("rect_radius_is_half_diagonal", fc_shape_radius(rect), sqrt(5.0) / 2.0, 1e-15);
    check_close("triangle_area", fc_shape_area(tri), 1.5 * sin(2.0 * M_PI / 3.0), 1e-14);
    check_close("triangle_perimeter", fc_shape_perimeter(tri), 3.0 * sqrt(3.0), 1e-14);
    check_close("ellipse_polygon_area_is_its_own", fc_shape_area(ell),
                8.0 * 1.0 * 0.5 * sin(2.0 * M_PI / 16.0), 1e-14);
    check_close("ellipse_polygon_area_close_to_ellipse_at_200", fc_shape_area(ell_big),
                M_PI * 1.25 * 0.5, 2e-4);
    check_close("disc_area", fc_shape_area(disc), M_PI * 0.25, 1e-15);
    check_close("disc_perimeter", fc_shape_perimeter(disc), M_PI, 1e-15);
    check(fc_shape_is_disc(disc2, NULL) == 1, "ellipse_with_equal_axes_is_exact_disc",
          "is_disc %d, expected 1", fc_shape_is_disc(disc2, NULL));
    check_close("lshape_area", fc_shape_area(lshape), 3.0, 1e-15);
    check_close("lshape_perimeter", fc_shape_perimeter(lshape), 8.0, 1e-15);
    check_close("lshape_hull_perimeter", fc_shape_hull_perimeter(lshape), 6.0 + sqrt(2.0), 1e-15);
    check(!fc_shape_is_convex(lshape) && fc_shape_is_convex(lhull), "lshape_not_convex_hull_is",
          "convex %d, hull convex %d", fc_shape_is_convex(lshape), fc_shape_is_convex(lhull));
    check_close("lshape_hull_area", fc_shape_area(lhull), 3.5, 1e-15);
    {
        const double *v;
        size_t n = fc_shape_vertices(lshape, &v);
        double cx = 0, cy = 0, a = 0;
        for (size_t i = 0; i < n; i++) {
            size_t j = (i + 1) % n;
            double w = v[2 * i] * v[2 * j + 1] - v[2 * j] * v[2 * i + 1];
            a += w;
            cx += (v[2 * i] + v[2 * j]) * w;
            cy += (v[2 * i + 1] + v[2 * j + 1]) * w;
        }
        check(a > 0.0 && fabs(cx) < 1e-12 && fabs(cy) < 1e-12,
              "outline_is_counter_clockwise_about_its_centroid", "centroid x %g, y %g", cx, cy);
    }

    /* ---- overlap against the reference ---- */
    overlap_against_reference("rect_rect", rect, rect, 3000);
    overlap_against_reference("rect_thin_rect", rect, rect2, 3000);
    overlap_against_reference("triangle_pentagon", tri, pent, 3000);
    overlap_against_reference("ellipse16_rect", ell, rect, 2000);
    overlap_against_reference("ellipse200_ellipse200", ell_big, ell_big, 400);
    overlap_against_reference("ellipse200_triangle", ell_big, tri, 800);
    overlap_against_reference("lshape_lshape", lshape, lshape, 3000);
    overlap_against_reference("star_rect", star, rect, 3000);
    overlap_against_reference("star_star", star, star, 2000);
    overlap_against_reference("disc_disc", disc, disc2, 400);
    overlap_against_reference("disc_rect", disc, rect, 300);
    overlap_against_reference("disc_star", disc2, star, 300);

    /* ---- bad shapes ---- */
    fc_shape *bad;
    EXPECT_EINVAL("rect_zero_width_is_rejected", fc_shape_rect(0.0, 1.0, &bad, &err));
    EXPECT_EINVAL("rect_negative_height_is_rejected", fc_shape_rect(1.0, -2.0, &bad, &err));
    EXPECT_EINVAL("rect_nan_is_rejected", fc_shape_rect(NAN, 1.0, &bad, &err));
    EXPECT_EINVAL("disc_zero_is_rejected", fc_shape_disc(0.0, &bad, &err));
    EXPECT_EINVAL("ellipse_zero_axis_is_rejected", fc_shape_ellipse(1.0, 0.0, 64, &bad, &err));
    EXPECT_EINVAL("ellipse_too_few_vertices_is_rejected",
                  fc_shape_ellipse(2.0, 1.0, 4, &bad, &err));
    EXPECT_EINVAL("regular_two_sides_is_rejected", fc_shape_regular(2, 1.0, &bad, &err));
    EXPECT_EINVAL("regular_negative_radius_is_rejected", fc_shape_regular(5, -1.0, &bad, &err));
    double two[] = {0, 0, 1, 1};
    EXPECT_EINVAL("outline_of_two_points_is_rejected", fc_shape_outline(2, two, 0, &bad, &err));
    double col[] = {0, 0, 1, 1, 2, 2, 3, 3};
    EXPECT_EINVAL("collinear_outline_is_rejected", fc_shape_outline(4, col, 0, &bad, &err));
    double bow[] = {0, 0, 2, 2, 2, 0, 0, 1};
    EXPECT_EINVAL("self_intersecting_outline_is_rejected", fc_shape_outline(4, bow, 0, &bad, &err));
    printf("  message: %s\n", err.msg);
    double nan_pt[] = {0, 0, 1, NAN, 1, 1};
    EXPECT_EINVAL("outline_with_nan_is_rejected", fc_shape_outline(3, nan_pt, 0, &bad, &err));
    fc_shape *bowhull = NULL;
    fc_status st = fc_shape_outline(4, bow, 1, &bowhull, &err);
    check(st == FC_OK && bowhull && fabs(fc_shape_area(bowhull) - 3.0) < 1e-15,
          "hull_of_self_intersecting_outline_is_its_convex_hull", "area %g, expected %g",
          bowhull ? fc_shape_area(bowhull) : -1.0, 3.0);
    fc_shape_free(bowhull);
    fc_shape_free(NULL);

    fc_shape_free(rect);
    fc_shape_free(rect2);
    fc_shape_free(tri);
    fc_shape_free(pent);
    fc_shape_free(ell);
    fc_shape_free(ell_big);
    fc_shape_free(disc);
    fc_shape_free(disc2);
    fc_shape_free(lshape);
    fc_shape_free(lhull);
    fc_shape_free(star);
    printf("%s: %d failure(s)\n", failures ? "FAIL" : "PASS", failures);
    return failures ? 1 : 0;
}

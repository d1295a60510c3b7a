/* feedcov tests: synthetic scenes with exact truth for the image front end's tests.
 * GPL-3.0-or-later.
 *
 * Every particle is a polygon and every pixel gets the exact area of the polygon inside it
 * (clipping), so the true area and perimeter are known exactly; noise comes from a
 * fixed-seed LCG (lcg, which a test may set). Header-only: each test program has its own
 * copy of the state. */
#ifndef FEEDCOV_TEST_SCENE_H
#define FEEDCOV_TEST_SCENE_H

#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "feedcov/image.h"

#if defined(__GNUC__)
#define FC_SCENE_UNUSED __attribute__((unused))
#else
#define FC_SCENE_UNUSED
#endif

static const double SCENE_PI = 3.14159265358979323846;

/* ---- exact polygon rendering ---- */
typedef struct {
    double x, y;
} pt;
#define MAXV 300

FC_SCENE_UNUSED static int clip(const pt *in, int n, int axis, double v, double s, pt *out)
{
    int m = 0;
    for (int i = 0; i < n; i++) {
        pt a = in[i], b = in[(i + 1) % n];
        double da = s * ((axis ? a.y : a.x) - v), db = s * ((axis ? b.y : b.x) - v);
        if (da >= 0)
            out[m++] = a;
        if ((da >= 0) != (db >= 0)) {
            double t = da / (da - db);
            out[m].x = a.x + t * (b.x - a.x);
            out[m].y = a.y + t * (b.y - a.y);
            m++;
        }
    }
    return m;
}

FC_SCENE_UNUSED static double poly_area(const pt *p, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        s += p[i].x * p[(i + 1) % n].y - p[(i + 1) % n].x * p[i].y;
    return fabs(s) / 2;
}

FC_SCENE_UNUSED static double poly_perimeter(const pt *p, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        s += hypot(p[(i + 1) % n].x - p[i].x, p[(i + 1) % n].y - p[i].y);
    return s;
}

/* A scene: float coverage-weighted colour, channels 1 or 3. */
typedef struct {
    int w, h, ch;
    double *v;
} scene;

FC_SCENE_UNUSED static scene scene_new(int w, int h, int ch, const double *bg)
{
    scene s = {w, h, ch, malloc(sizeof(double) * (size_t)w * h * ch)};
    for (size_t i = 0; i < (size_t)w * h; i++)
        for (int k = 0; k < ch; k++)
            s.v[i * ch + k] = bg[k];
    return s;
}

/* Calls paint(v, ch, cov, col, bg) for every pixel v of the scene that the polygon covers,
 * cov the exact area of the polygon in it (clipped to the pixel's square). */
typedef void (*scene_paint)(double *v, int ch, double cov, const double *col, const double *bg);
FC_SCENE_UNUSED static void cover(scene *s, const pt *p, int n, scene_paint paint,
                                  const double *col, const double *bg)
{
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (int i = 0; i < n; i++) {
        x0 = fmin(x0, p[i].x);
        x1 = fmax(x1, p[i].x);
        y0 = fmin(y0, p[i].y);
        y1 = fmax(y1, p[i].y);
    }
    pt a[MAXV + 8], b[MAXV + 8], c[MAXV + 8], d[MAXV + 8];
    for (int y = (int)fmax(0, floor(y0)); y <= (int)fmin(s->h - 1, floor(y1)); y++) {
        int na = clip(p, n, 1, y, 1, a);
        int nb = clip(a, na, 1, y + 1, -1, b);
        if (nb < 3)
            continue;
        for (int x = (int)fmax(0, floor(x0)); x <= (int)fmin(s->w - 1, floor(x1)); x++) {
            int nc = clip(b, nb, 0, x, 1, c);
            int nd = clip(c, nc, 0, x + 1, -1, d);
            if (nd < 3)
                continue;
            paint(&s->v[((size_t)y * s->w + x) * s->ch], s->ch, poly_area(d, nd), col, bg);
        }
    }
}

FC_SCENE_UNUSED static void paint_add(double *v, int ch, double cov, const double *col,
                                      const double *bg)
{
    for (int k = 0; k < ch; k++)
        v[k] += cov * (col[k] - bg[k]);
}

FC_SCENE_UNUSED static void paint_over(double *v, int ch, double cov, const double *col,
                                       const double *bg)
{
    (void)bg;
    for (int k = 0; k < ch; k++)
        v[k] = (1 - cov) * v[k] + cov * col[k];
}

/* Draws the polygon in colour col on a scene of background bg: each pixel gains its
 * covered area times (col - bg). */
FC_SCENE_UNUSED static void draw(scene *s, const pt *p, int n, const double *col, const double *bg)
{
    cover(s, p, n, paint_add, col, bg);
}

/* Draws the polygon over whatever the scene holds: each pixel becomes (1 - a) v + a col, a
 * the exact area of the polygon in it (a particle over a shadowed tray). */
FC_SCENE_UNUSED static void draw_over(scene *s, const pt *p, int n, const double *col)
{
    cover(s, p, n, paint_over, col, NULL);
}

static uint64_t lcg = 88172645463325252ull;
FC_SCENE_UNUSED static double urand(void)
{
    lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(lcg >> 11) / 9007199254740992.0;
}
FC_SCENE_UNUSED static double nrand(void)
{
    double u = urand(), v = urand();
    return sqrt(-2 * log(u + 1e-300)) * cos(2 * SCENE_PI * v);
}

/* Quantises a scene to 8 or 16 bits with Gaussian noise of sd sigma (full scale 1). */
FC_SCENE_UNUSED static void *quantise(const scene *s, int bits, double sigma,
                                      double (*light)(int, int))
{
    size_t n = (size_t)s->w * s->h * s->ch;
    double full = bits == 16 ? 65535.0 : 255.0;
    void *out = malloc(n * (size_t)(bits / 8));
    for (size_t i = 0; i < n; i++) {
        size_t px = i / (size_t)s->ch;
        double L = light ? light((int)(px % (size_t)s->w), (int)(px / (size_t)s->w)) : 1.0;
        double v = s->v[i] * L + sigma * nrand();
        v = fmin(fmax(v * full + 0.5, 0), full);
        if (bits == 16)
            ((uint16_t *)out)[i] = (uint16_t)v;
        else
            ((uint8_t *)out)[i] = (uint8_t)v;
    }
    return out;
}

FC_SCENE_UNUSED static int regular(pt *p, int n, double cx, double cy, double r, double rot,
                                   double aspect)
{
    for (int i = 0; i < n; i++) {
        double t = rot + 2 * SCENE_PI * i / n;
        double ex = r * aspect * cos(2 * SCENE_PI * i / n), ey = r * sin(2 * SCENE_PI * i / n);
        (void)t;
        p[i].x = cx + ex * cos(rot) - ey * sin(rot);
        p[i].y = cy + ex * sin(rot) + ey * cos(rot);
    }
    return n;
}

/* A regular n-gon (n = 200: an ellipse) of the given area and aspect ratio at (cx, cy),
 * at a random rotation (one urand()). */
FC_SCENE_UNUSED static void scaled_shape(pt *p, int n, double cx, double cy, double area,
                                         double aspect)
{
    regular(p, n, cx, cy, 1, 2 * SCENE_PI * urand(), aspect);
    const double k = sqrt(area / poly_area(p, n));
    for (int i = 0; i < n; i++) {
        p[i].x = cx + (p[i].x - cx) * k;
        p[i].y = cy + (p[i].y - cy) * k;
    }
}

typedef struct {
    double cx, cy, area, perim;
} truth;

/* Draws the polygon p (n vertices) into s and appends its exact truth to t[*nt]. */
FC_SCENE_UNUSED static void draw_truth(scene *s, const pt *p, int n, const double *col,
                                       const double *bg, double cx, double cy, truth *t, int *nt)
{
    draw(s, p, n, col, bg);
    t[*nt].cx = cx;
    t[*nt].cy = cy;
    t[*nt].area = poly_area(p, n);
    t[*nt].perim = poly_perimeter(p, n);
    (*nt)++;
}

FC_SCENE_UNUSED static const fc_particle *nearest(const fc_image_result *r, double x, double y,
                                                  double *dist)
{
    const fc_particle *p = fc_image_result_particles(r), *best = NULL;
    double bd = 1e300;
    for (size_t i = 0; i < fc_image_result_count(r); i++) {
        double d = hypot(p[i].cx_px - x, p[i].cy_px - y);
        if (d < bd) {
            bd = d;
            best = &p[i];
        }
    }
    *dist = bd;
    return best;
}

FC_SCENE_UNUSED static fc_image_result *measure(const void *data, int w, int h, int ch, int bits,
                                                const fc_image_options *opt, fc_status *st,
                                                fc_error *err)
{
    fc_image_view v = {data, w, h, ch, bits, (size_t)w * ch * (size_t)(bits / 8)};
    fc_image_result *r = NULL;
    *st = fc_image_measure_view(&v, opt, &r, err);
    return r;
}

#endif

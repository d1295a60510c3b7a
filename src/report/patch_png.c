/* feedcov report: a picture of a deposited patch (like Fig. 3 of the paper), and PNG
 * through libpng. Drawing only; no numerics. GPL-3.0-or-later. */
#include "report_patch.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifdef FC_HAVE_PNG
#include <png.h>
#include <setjmp.h>
#endif
typedef struct canvas {
    unsigned w, h;
    unsigned char *px; /* RGB */
} canvas;

static void put(canvas *cv, long x, long y, const unsigned char *rgb)
{
    if (x < 0 || y < 0 || x >= (long)cv->w || y >= (long)cv->h)
        return;
    memcpy(cv->px + 3 * ((size_t)y * cv->w + (size_t)x), rgb, 3);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Even-odd scanline fill of a polygon given in pixel coordinates (y down). */
static void fill_polygon(canvas *cv, size_t n, const double *v, const unsigned char *rgb,
                         double *xs)
{
    double y0 = v[1], y1 = v[1];
    for (size_t i = 1; i < n; i++) {
        y0 = fmin(y0, v[2 * i + 1]);
        y1 = fmax(y1, v[2 * i + 1]);
    }
    long ya = (long)floor(y0), yb = (long)ceil(y1);
    if (ya < 0)
        ya = 0;
    if (yb > (long)cv->h)
        yb = (long)cv->h;
    for (long y = ya; y < yb; y++) {
        double yc = (double)y + 0.5;
        size_t k = 0;
        for (size_t i = 0, j = n - 1; i < n; j = i++) {
            double xi = v[2 * i], yi = v[2 * i + 1], xj = v[2 * j], yj = v[2 * j + 1];
            if ((yi > yc) != (yj > yc))
                xs[k++] = xi + (yc - yi) * (xj - xi) / (yj - yi);
        }
        qsort(xs, k, sizeof *xs, cmp_double);
        for (size_t i = 0; i + 1 < k; i += 2) {
            long xa = (long)ceil(xs[i] - 0.5), xb = (long)floor(xs[i + 1] - 0.5);
            for (long x = xa; x <= xb; x++)
                put(cv, x, y, rgb);
        }
    }
}

static void draw_line(canvas *cv, double x0, double y0, double x1, double y1,
                      const unsigned char *rgb)
{
    double len = hypot(x1 - x0, y1 - y0);
    int steps = (int)ceil(len * 2.0) + 1;
    for (int i = 0; i <= steps; i++) {
        double t = (double)i / steps;
        put(cv, (long)floor(x0 + t * (x1 - x0)), (long)floor(y0 + t * (y1 - y0)), rgb);
    }
}

static void draw_particle(canvas *cv, const fc_shape *s, double x, double y, double c, double sn,
                          double scale, const unsigned char *fill, const unsigned char *edge,
                          double *buf, double *xs)
{
    double r;
    if (fc_shape_is_disc(s, &r)) {
        double R = r * scale;
        long xa = (long)floor(x - R), xb = (long)ceil(x + R);
        long ya = (long)floor(y - R), yb = (long)ceil(y + R);
        for (long py = ya; py <= yb; py++)
            for (long px = xa; px <= xb; px++) {
                double dx = px + 0.5 - x, dy = py + 0.5 - y, d = hypot(dx, dy);
                if (d <= R)
                    put(cv, px, py, d > R - 1.0 ? edge : fill);
            }
        return;
    }
    const double *v;
    size_t n = fc_shape_vertices(s, &v);
    for (size_t i = 0; i < n; i++) { /* rotate, scale, flip y (image rows go down) */
        double bx = c * v[2 * i] - sn * v[2 * i + 1], by = sn * v[2 * i] + c * v[2 * i + 1];
        buf[2 * i] = x + scale * bx;
        buf[2 * i + 1] = y - scale * by;
    }
    fill_polygon(cv, n, buf, fill, xs);
    for (size_t i = 0; i < n; i++) {
        size_t j = (i + 1) % n;
        draw_line(cv, buf[2 * i], buf[2 * i + 1], buf[2 * j], buf[2 * j + 1], edge);
    }
}

fc_status fc_report_patch_draw(size_t ntypes, const fc_shape *const *shapes,
                               const fc_sim_particle *p, size_t n, double width, double height,
                               int highlight_sticking, unsigned px, fc_report_picture *pic,
                               fc_error *err)
{
    canvas cv;
    cv.w = px;
    cv.h = (unsigned)fmax(1.0, round(px * height / width));
    double scale = px / width;
    size_t maxv = 4;
    for (size_t t = 0; t < ntypes; t++) {
        const double *v;
        size_t k = fc_shape_vertices(shapes[t], &v);
        if (k > maxv)
            maxv = k;
    }
    pic->width = pic->height = 0;
    pic->rgb = NULL;
    cv.px = malloc((size_t)cv.w * cv.h * 3);
    double *buf = malloc(2 * maxv * sizeof *buf), *xs = malloc((maxv + 2) * sizeof *xs);
    if (!cv.px || !buf || !xs) {
        free(cv.px);
        free(buf);
        free(xs);
        return fc_error_set(err, FC_ENOMEM, "out of memory for a %ux%u picture", cv.w, cv.h);
    }
    memset(cv.px, 255, (size_t)cv.w * cv.h * 3);
    static const unsigned char red[3] = {214, 39, 40}, red_edge[3] = {120, 10, 10};
    static const unsigned char blue[3] = {90, 130, 210}, blue_edge[3] = {20, 40, 110};
    for (size_t i = 0; i < n; i++) { /* in drop order: later particles lie on top */
        int hi = highlight_sticking ? p[i].state != FC_SIM_COVERED : p[i].state == FC_SIM_FREE;
        const fc_shape *s = shapes[p[i].type];
        double R = fc_shape_radius(s);
        for (int a = -1; a <= 1; a++)
            for (int b = -1; b <= 1; b++) { /* periodic images that reach the picture */
                double x = p[i].x + a * width, y = p[i].y + b * height;
                if (x + R < 0 || x - R > width || y + R < 0 || y - R > height)
                    continue;
                draw_particle(&cv, s, x * scale, (height - y) * scale, p[i].c, p[i].s, scale,
                              hi ? red : blue, hi ? red_edge : blue_edge, buf, xs);
            }
    }
    free(buf);
    free(xs);
    pic->width = cv.w;
    pic->height = cv.h;
    pic->rgb = cv.px;
    return FC_OK;
}

void fc_report_picture_free(fc_report_picture *pic)
{
    if (!pic)
        return;
    free(pic->rgb);
    pic->rgb = NULL;
    pic->width = pic->height = 0;
}

#ifdef FC_HAVE_PNG

int fc_report_png_available(void)
{
    return 1;
}

fc_status fc_report_png_write(FILE *fp, const fc_report_picture *pic, fc_error *err)
{
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    png_bytep *rows = malloc(pic->height * sizeof *rows);
    if (!png || !info || !rows) {
        png_destroy_write_struct(&png, &info);
        free(rows);
        return fc_error_set(err, FC_ENOMEM, "out of memory");
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        free(rows);
        return fc_error_set(err, FC_EIO, "encoding failed");
    }
    png_init_io(png, fp);
    png_set_IHDR(png, info, pic->width, pic->height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (unsigned y = 0; y < pic->height; y++)
        rows[y] = pic->rgb + (size_t)y * pic->width * 3;
    png_write_image(png, rows);
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    free(rows);
    return FC_OK;
}

#else

int fc_report_png_available(void)
{
    return 0;
}

fc_status fc_report_png_write(FILE *fp, const fc_report_picture *pic, fc_error *err)
{
    (void)fp;
    (void)pic;
    return fc_error_set(err, FC_EUNSUPPORTED,
                        "this build has no PNG support (install libpng-dev and rebuild)");
}

#endif

/* feedcov report: plots of a fit with PLplot (PNG through its cairo driver, SVG).
 * GPL-3.0-or-later. */
#define _POSIX_C_SOURCE 200809L
#include "report_plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef FC_HAVE_PLPLOT
#include <plplot.h>

/* colour map 0: background, axes, then the series */
enum { C_BG, C_FG, C_BLUE, C_RED, C_GREEN, C_BAR, C_BAND_W, C_BAND_F, C_BAND_S, C_GREY, NCOL };
static const PLINT PAL_R[NCOL] = {255, 0, 31, 214, 44, 174, 215, 245, 160, 120};
static const PLINT PAL_G[NCOL] = {255, 0, 119, 39, 160, 199, 215, 160, 220, 120};
static const PLINT PAL_B[NCOL] = {255, 0, 180, 40, 44, 232, 215, 150, 160, 120};

static int has_device(const char *name)
{
    const char **menu = NULL, **dev = NULL;
    int n = 64;
    menu = malloc((size_t)n * sizeof *menu);
    dev = malloc((size_t)n * sizeof *dev);
    int found = 0;
    if (menu && dev) {
        plgFileDevs(&menu, &dev, &n);
        for (int i = 0; i < n; i++)
            if (strcmp(dev[i], name) == 0)
                found = 1;
    }
    free(menu);
    free(dev);
    return found;
}

int fc_report_plot_available(void)
{
    return has_device("pngcairo") && has_device("svgcairo");
}

/* A device is started only after its file is known to be writable: PLplot exits the
 * program when it cannot open its output. */
static fc_status begin(const char *dev, const char *path, fc_error *err)
{
    FILE *fp = fopen(path, "wb");
    if (!fp)
        return fc_error_set(err, FC_EIO, "cannot write %s", path);
    fclose(fp);
    plsdev(dev);
    plsfnam(path);
    plscmap0(PAL_R, PAL_G, PAL_B, NCOL);
    plspage(0.0, 0.0, 900, 600, 0, 0);
    plinit();
    plfont(1);
    plschr(0.0, 1.0);
    return FC_OK;
}

typedef void (*draw_fn)(const void *data);

/* Draws one picture in one format into path. */
static fc_status render(fc_plot_format fmt, const char *path, draw_fn draw, const void *data,
                        fc_error *err)
{
    static const char *const devs[FC_PLOT_NFORMATS] = {"pngcairo", "svgcairo"};
    if ((unsigned)fmt >= FC_PLOT_NFORMATS)
        return fc_error_set(err, FC_EINVAL, "unknown plot format %d", (int)fmt);
    fc_status st = begin(devs[fmt], path, err);
    if (st != FC_OK)
        return st;
    draw(data);
    plend();
    return FC_OK;
}

static double lognormal_pdf(double x, double mu, double sigma)
{
    if (!(x > 0.0))
        return 0.0;
    double z = (log(x) - mu) / sigma;
    return exp(-0.5 * z * z) / (x * sigma * 2.5066282746310002); /* sqrt(2 pi) */
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void draw_hist(const void *data)
{
    const fc_plot_hist *h = data;
    /* range: from the shift (0 for areas, 1 for shape factors) to the 99.5th percentile */
    double *s = malloc(h->n * sizeof *s);
    if (!s)
        return;
    memcpy(s, h->x, h->n * sizeof *s);
    qsort(s, h->n, sizeof *s, cmp_double);
    double lo = h->shift, hi = s[(size_t)floor(0.995 * (double)(h->n - 1))];
    free(s);
    if (!(hi > lo))
        hi = lo + 1.0;
    hi = lo + 1.05 * (hi - lo);
    size_t nb = (size_t)ceil(sqrt((double)h->n));
    nb = nb < 10 ? 10 : nb > 60 ? 60 : nb;
    double width = (hi - lo) / (double)nb, sw = 0.0;
    double *bins = calloc(nb, sizeof *bins);
    if (!bins)
        return;
    for (size_t i = 0; i < h->n; i++) {
        double w = h->w ? h->w[i] : 1.0;
        sw += w;
        long b = (long)floor((h->x[i] - lo) / width);
        if (b >= 0 && (size_t)b < nb)
            bins[b] += w;
    }
    double ymax = 0.0;
    for (size_t b = 0; b < nb; b++) {
        bins[b] /= sw * width;
        ymax = fmax(ymax, bins[b]);
    }
    enum { NPTS = 400 };
    PLFLT px[NPTS], py[NPTS];
    for (int i = 0; i < NPTS; i++) {
        px[i] = lo + (hi - lo) * (i + 0.5) / NPTS;
        py[i] = lognormal_pdf(px[i] - h->shift, h->mu, h->sigma);
        ymax = fmax(ymax, py[i]);
    }
    plcol0(C_FG);
    plenv(lo, hi, 0.0, 1.1 * ymax, 0, 0);
    for (size_t b = 0; b < nb; b++) {
        PLFLT x0 = lo + width * (double)b, x1 = x0 + width;
        PLFLT rx[4] = {x0, x1, x1, x0}, ry[4] = {0, 0, bins[b], bins[b]};
        plcol0(C_BAR);
        plfill(4, rx, ry);
        plcol0(C_BLUE);
        plwidth(0.5);
        PLFLT ox[5] = {x0, x0, x1, x1, x0}, oy[5] = {0, bins[b], bins[b], 0, 0};
        plline(5, ox, oy);
    }
    plcol0(C_RED);
    plwidth(2.5);
    plline(NPTS, px, py);
    plwidth(1.0);
    plcol0(C_FG);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    pllab(h->xlabel, "probability density", h->title);
    PLINT opts[2] = {PL_LEGEND_COLOR_BOX, PL_LEGEND_LINE};
    PLINT tcol[2] = {C_FG, C_FG}, bcol[2] = {C_BAR, 0}, bpat[2] = {0, 0};
    PLFLT bscale[2] = {0.8, 0}, bw[2] = {1, 0};
    PLINT lcol[2] = {0, C_RED}, lsty[2] = {1, 1};
    PLFLT lw[2] = {0, 2.5};
    char hist_label[64];
    snprintf(hist_label, sizeof hist_label, "sample (%zu particles)", h->n);
    const char *text[2] = {hist_label, h->fit_label};
    PLFLT lw_out, lh_out;
    pllegend(&lw_out, &lh_out, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             PL_POSITION_RIGHT | PL_POSITION_TOP | PL_POSITION_INSIDE, 0.02, 0.02, 0.08, C_BG, C_FG,
             1, 0, 0, 2, opts, 1.0, 0.9, 2.0, 0.0, tcol, text, bcol, bpat, bscale, bw, lcol, lsty,
             lw, NULL, NULL, NULL, NULL);
    free(bins);
}

typedef struct cov_data {
    const fc_plot_curve *c;
    size_t nc;
    const fc_plot_optimum *o;
    const char *title;
} cov_data;

static void hband(double x0, double x1, double y0, double y1, PLINT col)
{
    PLFLT rx[4] = {x0, x1, x1, x0}, ry[4] = {y0, y0, y1, y1};
    plcol0(col);
    plfill(4, rx, ry);
}

/* The region between lo(x) and hi(x), as quadrilaterals between neighbouring points (a
 * single polygon of hundreds of vertices is fine for cairo but not for every device). */
static void curve_band(size_t n, const double *x, const double *lo, const double *hi, PLINT col)
{
    plcol0(col);
    for (size_t i = 0; i + 1 < n; i++) {
        PLFLT qx[4] = {x[i], x[i + 1], x[i + 1], x[i]};
        PLFLT qy[4] = {lo[i], lo[i + 1], hi[i + 1], hi[i]};
        plfill(4, qx, qy);
    }
}

static void draw_cov(const void *data)
{
    const cov_data *d = data;
    const fc_plot_optimum *o = d->o;
    double xmax = d->c[0].omega[d->c[0].n - 1], ymax = 0.0;
    for (size_t k = 0; k < d->nc; k++)
        for (size_t i = 0; i < d->c[k].n; i++)
            ymax = fmax(ymax, fmax(d->c[k].rho_free[i], d->c[k].rho_stick[i]));
    ymax = fmax(ymax, o->stick_ci[1]);
    plcol0(C_FG);
    plenv(0.0, xmax, 0.0, 1.1 * ymax, 0, 0);
    /* bootstrap intervals: omega_opt (vertical band), the curves (pointwise bands) */
    hband(o->omega_ci[0], o->omega_ci[1], 0.0, 1.1 * ymax, C_BAND_W);
    const fc_plot_curve *c0 = &d->c[0];
    if (c0->free_lo && c0->free_hi)
        curve_band(c0->n, c0->omega, c0->free_lo, c0->free_hi, C_BAND_F);
    if (c0->stick_lo && c0->stick_hi)
        curve_band(c0->n, c0->omega, c0->stick_lo, c0->stick_hi, C_BAND_S);
    static const PLINT cols[3] = {C_BLUE, C_RED, C_GREEN};
    static const PLINT styles[3] = {1, 2, 3};
    for (size_t k = 0; k < d->nc && k < 3; k++) {
        plcol0(cols[k]);
        pllsty(styles[k]);
        plwidth(k == 0 ? 2.5 : 1.8);
        plline((PLINT)d->c[k].n, (const PLFLT *)d->c[k].omega, (const PLFLT *)d->c[k].rho_free);
        plline((PLINT)d->c[k].n, (const PLFLT *)d->c[k].omega, (const PLFLT *)d->c[k].rho_stick);
    }
    pllsty(1);
    plwidth(1.0);
    /* the optimum */
    plcol0(C_FG);
    PLFLT vx[2] = {o->omega_opt, o->omega_opt}, vy[2] = {0.0, o->free_max};
    pllsty(2);
    plline(2, vx, vy);
    pllsty(1);
    PLFLT mx[1] = {o->omega_opt}, my[1] = {o->free_max};
    plpoin(1, mx, my, 17);
    char lab[160];
    snprintf(lab, sizeof lab, "#gw#dopt#u = %.4f [%.4f, %.4f]", o->omega_opt, o->omega_ci[0],
             o->omega_ci[1]);
    plptex(o->omega_opt + 0.02 * xmax, o->free_max + 0.13 * ymax, 1.0, 0.0, 0.0, lab);
    snprintf(lab, sizeof lab, "#gr#dfree#u#umax#d = %.4f [%.4f, %.4f]", o->free_max, o->free_ci[0],
             o->free_ci[1]);
    plptex(o->omega_opt + 0.02 * xmax, o->free_max + 0.04 * ymax, 1.0, 0.0, 0.0, lab);
    snprintf(lab, sizeof lab, "#gr#dstick#u#umax#d = %.4f [%.4f, %.4f]", o->stick_max,
             o->stick_ci[0], o->stick_ci[1]);
    plptex(0.98 * xmax, o->stick_ci[1] + 0.02 * ymax, 1.0, 0.0, 1.0, lab);
    plcol0(C_FG);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    pllab("deposition ratio #gw (particle area / plane area)", "coverage fraction of the plane",
          d->title);
    PLINT opts[4], tcol[4], lcol[4], lsty[4], bcol[4], bpat[4];
    PLFLT lw[4], bsc[4], bw[4];
    const char *text[4];
    size_t nl = d->nc < 3 ? d->nc : 3;
    for (size_t k = 0; k < nl; k++) {
        opts[k] = PL_LEGEND_LINE;
        tcol[k] = C_FG;
        lcol[k] = cols[k];
        lsty[k] = styles[k];
        lw[k] = k == 0 ? 2.5 : 1.8;
        bcol[k] = bpat[k] = 0;
        bsc[k] = bw[k] = 0;
        text[k] = d->c[k].label;
    }
    opts[nl] = PL_LEGEND_COLOR_BOX;
    tcol[nl] = C_FG;
    bcol[nl] = C_BAND_W;
    bpat[nl] = 0;
    bsc[nl] = 0.8;
    bw[nl] = 1;
    lcol[nl] = lsty[nl] = 0;
    lw[nl] = 0;
    text[nl] = "bootstrap intervals (bands)";
    PLFLT lw_out, lh_out;
    pllegend(&lw_out, &lh_out, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             PL_POSITION_RIGHT | PL_POSITION_INSIDE, 0.02, 0.12, 0.08, C_BG, C_FG, 1, 0, 0,
             (PLINT)nl + 1, opts, 1.0, 0.8, 2.0, 0.0, tcol, text, bcol, bpat, bsc, bw, lcol, lsty,
             lw, NULL, NULL, NULL, NULL);
}

fc_status fc_report_plot_histogram(fc_plot_format fmt, const char *path, const fc_plot_hist *h,
                                   fc_error *err)
{
    return render(fmt, path, draw_hist, h, err);
}

fc_status fc_report_plot_coverage(fc_plot_format fmt, const char *path, const fc_plot_curve *c,
                                  size_t nc, const fc_plot_optimum *opt, const char *title,
                                  fc_error *err)
{
    cov_data d = {c, nc, opt, title};
    return render(fmt, path, draw_cov, &d, err);
}

/* Several samples' histograms overlaid as step outlines on common bins. */
typedef struct hists_data {
    const fc_plot_hist *h;
    size_t nh;
    const char *xlabel, *title;
} hists_data;

static void draw_hists(const void *data)
{
    const hists_data *d = data;
    static const PLINT cols[4] = {C_BLUE, C_RED, C_GREEN, C_GREY};
    double lo = d->h[0].shift, hi = lo;
    size_t nmin = d->h[0].n;
    for (size_t k = 0; k < d->nh; k++) {
        const fc_plot_hist *h = &d->h[k];
        double *s = malloc(h->n * sizeof *s);
        if (!s)
            return;
        memcpy(s, h->x, h->n * sizeof *s);
        qsort(s, h->n, sizeof *s, cmp_double);
        hi = fmax(hi, s[(size_t)floor(0.995 * (double)(h->n - 1))]);
        free(s);
        nmin = h->n < nmin ? h->n : nmin;
    }
    if (!(hi > lo))
        hi = lo + 1.0;
    hi = lo + 1.05 * (hi - lo);
    size_t nb = (size_t)ceil(sqrt((double)nmin));
    nb = nb < 10 ? 10 : nb > 50 ? 50 : nb;
    double width = (hi - lo) / (double)nb, ymax = 0.0;
    double *bins = calloc(nb * d->nh, sizeof *bins);
    if (!bins)
        return;
    for (size_t k = 0; k < d->nh; k++) {
        const fc_plot_hist *h = &d->h[k];
        double sw = 0.0, *b = bins + k * nb;
        for (size_t i = 0; i < h->n; i++) {
            double w = h->w ? h->w[i] : 1.0;
            sw += w;
            long j = (long)floor((h->x[i] - lo) / width);
            if (j >= 0 && (size_t)j < nb)
                b[j] += w;
        }
        for (size_t j = 0; j < nb; j++) {
            b[j] /= sw * width;
            ymax = fmax(ymax, b[j]);
        }
    }
    plcol0(C_FG);
    plenv(lo, hi, 0.0, 1.15 * ymax, 0, 0);
    PLFLT *sx = malloc((2 * nb + 2) * sizeof *sx), *sy = malloc((2 * nb + 2) * sizeof *sy);
    if (sx && sy) {
        for (size_t k = 0; k < d->nh; k++) {
            const double *b = bins + k * nb;
            size_t m = 0;
            sx[m] = lo;
            sy[m++] = 0.0;
            for (size_t j = 0; j < nb; j++) {
                sx[m] = lo + width * (double)j;
                sy[m++] = b[j];
                sx[m] = lo + width * (double)(j + 1);
                sy[m++] = b[j];
            }
            sx[m] = hi;
            sy[m++] = 0.0;
            plcol0(cols[k % 4]);
            pllsty((PLINT)(k / 4 % 8) + 1);
            plwidth(2.0);
            plline((PLINT)m, sx, sy);
        }
    }
    pllsty(1);
    plwidth(1.0);
    plcol0(C_FG);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    pllab(d->xlabel, "probability density", d->title);
    enum { MAXL = 16 };
    PLINT opts[MAXL], tcol[MAXL], lcol[MAXL], lsty[MAXL];
    PLFLT lw[MAXL];
    const char *text[MAXL];
    PLINT nl = (PLINT)(d->nh < MAXL ? d->nh : MAXL);
    for (PLINT k = 0; k < nl; k++) {
        opts[k] = PL_LEGEND_LINE;
        tcol[k] = C_FG;
        lcol[k] = cols[k % 4];
        lsty[k] = k / 4 % 8 + 1;
        lw[k] = 2.0;
        text[k] = d->h[k].fit_label;
    }
    PLFLT lw_out, lh_out;
    pllegend(&lw_out, &lh_out, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             PL_POSITION_RIGHT | PL_POSITION_TOP | PL_POSITION_INSIDE, 0.02, 0.02, 0.08, C_BG, C_FG,
             1, 0, 0, nl, opts, 1.0, 0.9, 2.0, 0.0, tcol, text, NULL, NULL, NULL, NULL, lcol, lsty,
             lw, NULL, NULL, NULL, NULL);
    free(sx);
    free(sy);
    free(bins);
}

fc_status fc_report_plot_histograms(fc_plot_format fmt, const char *path, const fc_plot_hist *h,
                                    size_t nh, const char *xlabel, const char *title, fc_error *err)
{
    if (nh == 0)
        return fc_error_set(err, FC_EINVAL, "no histogram to draw");
    hists_data d = {h, nh, xlabel, title};
    return render(fmt, path, draw_hists, &d, err);
}

#else /* no PLplot */

int fc_report_plot_available(void)
{
    return 0;
}

static fc_status not_built(fc_error *err)
{
    return fc_error_set(err, FC_EUNSUPPORTED, "plots are not in this build (PLplot was not found)");
}

fc_status fc_report_plot_histogram(fc_plot_format fmt, const char *path, const fc_plot_hist *h,
                                   fc_error *err)
{
    (void)fmt;
    (void)path;
    (void)h;
    return not_built(err);
}

fc_status fc_report_plot_coverage(fc_plot_format fmt, const char *path, const fc_plot_curve *c,
                                  size_t nc, const fc_plot_optimum *opt, const char *title,
                                  fc_error *err)
{
    (void)fmt;
    (void)path;
    (void)c;
    (void)nc;
    (void)opt;
    (void)title;
    return not_built(err);
}

fc_status fc_report_plot_histograms(fc_plot_format fmt, const char *path, const fc_plot_hist *h,
                                    size_t nh, const char *xlabel, const char *title, fc_error *err)
{
    (void)fmt;
    (void)path;
    (void)h;
    (void)nh;
    (void)xlabel;
    (void)title;
    return not_built(err);
}

#endif

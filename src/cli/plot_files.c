/* feedcov command line: a plot of the report module as base.png and base.svg, both whole
 * or neither. GPL-3.0-or-later. */
#define _POSIX_C_SOURCE 200809L
#include "plot.h"

#include <stdio.h>
#include <string.h>

#include "cli.h"

#if defined(FC_HAVE_PLPLOT) && defined(__SANITIZE_ADDRESS__)
/* LeakSanitizer builds: PLplot's cairo driver leaves fontconfig's caches and libltdl's
 * driver handles allocated to the end of the process (third-party, once per run). This
 * hook of the sanitizer runtime suppresses exactly those reports. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void)
{
    return "leak:libfontconfig.so\nleak:libltdl.so\n";
}
/* ... without the table of suppressions used at exit (LSAN_OPTIONS still overrides). */
const char *__lsan_default_options(void);
const char *__lsan_default_options(void)
{
    return "print_suppressions=0";
}
#endif

int fc_plot_available(void)
{
    return fc_report_plot_available();
}

/* One picture of the report module, drawn in one format into a file. */
typedef struct picture {
    fc_status (*draw)(const struct picture *p, fc_plot_format fmt, const char *path, fc_error *err);
    const fc_plot_hist *h;
    size_t n;
    const fc_plot_curve *c;
    const fc_plot_optimum *opt;
    const char *xlabel, *title;
} picture;

/* Draws the same picture to base.png and base.svg through temporary files renamed into
 * place. */
static int render(const char *base, const picture *pic, char *msg, size_t len)
{
    static const char *const exts[FC_PLOT_NFORMATS] = {"png", "svg"};
    char path[FC_PLOT_NFORMATS][4096], tmp[FC_PLOT_NFORMATS][4200];
    int slot[FC_PLOT_NFORMATS] = {-1, -1}, ok = 1;
    for (int k = 0; k < FC_PLOT_NFORMATS && ok; k++) {
        snprintf(path[k], sizeof path[k], "%s.%s", base, exts[k]);
        snprintf(tmp[k], sizeof tmp[k], "%s.tmp.%s", base, exts[k]);
        /* registered for removal on a signal before PLplot creates it */
        slot[k] = fc_cli_tmp_register(tmp[k], 0);
        fc_error err = {{0}};
        if (slot[k] < 0) {
            snprintf(msg, len, "cannot write %s", path[k]);
            ok = 0;
        } else if (pic->draw(pic, (fc_plot_format)k, tmp[k], &err) != FC_OK) {
            snprintf(msg, len, "%s", err.msg);
            ok = 0;
        }
    }
    fc_cli_critical_enter(); /* both renamed into place, or both removed */
    for (int k = 0; k < FC_PLOT_NFORMATS && ok; k++) {
        if (rename(tmp[k], path[k]) != 0) {
            snprintf(msg, len, "cannot write %s", path[k]);
            ok = 0;
        }
    }
    for (int k = 0; k < FC_PLOT_NFORMATS; k++) {
        if (!ok && slot[k] >= 0)
            remove(tmp[k]);
        fc_cli_tmp_forget(slot[k]);
    }
    fc_cli_critical_leave();
    return ok;
}

static fc_status draw_histogram(const picture *p, fc_plot_format fmt, const char *path,
                                fc_error *err)
{
    return fc_report_plot_histogram(fmt, path, p->h, err);
}

static fc_status draw_coverage(const picture *p, fc_plot_format fmt, const char *path,
                               fc_error *err)
{
    return fc_report_plot_coverage(fmt, path, p->c, p->n, p->opt, p->title, err);
}

static fc_status draw_histograms(const picture *p, fc_plot_format fmt, const char *path,
                                 fc_error *err)
{
    return fc_report_plot_histograms(fmt, path, p->h, p->n, p->xlabel, p->title, err);
}

int fc_plot_histogram(const char *base, const fc_plot_hist *h, char *msg, size_t msg_len)
{
    picture p = {draw_histogram, h, 1, NULL, NULL, NULL, NULL};
    return render(base, &p, msg, msg_len);
}

int fc_plot_coverage(const char *base, const fc_plot_curve *c, size_t nc,
                     const fc_plot_optimum *opt, const char *title, char *msg, size_t msg_len)
{
    picture p = {draw_coverage, NULL, nc, c, opt, NULL, title};
    return render(base, &p, msg, msg_len);
}

int fc_plot_histograms(const char *base, const fc_plot_hist *h, size_t nh, const char *xlabel,
                       const char *title, char *msg, size_t msg_len)
{
    picture p = {draw_histograms, h, nh, NULL, NULL, xlabel, title};
    return render(base, &p, msg, msg_len);
}

/* feedcov belt: the self-contained HTML page. GPL-3.0-or-later. */
#include "belt_html.h"

#include <math.h>
#include <string.h>

/* The plot's frame in SVG user units. */
#define PW 760.0
#define PH 220.0
#define ML 64.0
#define MR 16.0
#define MT 14.0
#define MB 34.0

static void put_escaped(FILE *fp, const char *s)
{
    for (; s && *s; s++) {
        if (*s == '<')
            fputs("&lt;", fp);
        else if (*s == '>')
            fputs("&gt;", fp);
        else if (*s == '&')
            fputs("&amp;", fp);
        else if (*s == '"')
            fputs("&quot;", fp);
        else
            fputc(*s, fp);
    }
}

/* A round step for about 5 ticks over [0, top]. */
static double tick_step(double top)
{
    const double raw = top / 5, p = pow(10, floor(log10(raw))), m = raw / p;
    return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

typedef struct axes {
    size_t n;
    double ymax;
} axes;

static double X(const axes *ax, size_t i)
{
    return ML + (ax->n > 1 ? (double)i / (double)(ax->n - 1) : 0.5) * (PW - ML - MR);
}
static double Y(const axes *ax, double v)
{
    return MT + (1 - v / ax->ymax) * (PH - MT - MB);
}

static void frame_axes(FILE *fp, const axes *ax, const char *ylabel)
{
    fprintf(fp, "<rect x='%g' y='%g' width='%g' height='%g' fill='none' stroke='#888'/>\n", ML, MT,
            PW - ML - MR, PH - MT - MB);
    const double st = tick_step(ax->ymax);
    for (double v = 0; v <= ax->ymax * 1.0001; v += st)
        fprintf(fp,
                "<line x1='%g' x2='%g' y1='%.1f' y2='%.1f' stroke='#ddd'/><text x='%g' y='%.1f' "
                "text-anchor='end' font-size='11'>%g</text>\n",
                ML, PW - MR, Y(ax, v), Y(ax, v), ML - 4, Y(ax, v) + 4, v);
    const size_t every = ax->n > 12 ? (ax->n + 11) / 12 : 1;
    for (size_t i = 0; i < ax->n; i += every)
        fprintf(fp, "<text x='%.1f' y='%g' text-anchor='middle' font-size='11'>%zu</text>\n",
                X(ax, i), PH - MB + 14, i + 1);
    fprintf(fp, "<text x='%g' y='%g' text-anchor='middle' font-size='12'>frame</text>\n",
            (ML + PW - MR) / 2, PH - 4);
    fprintf(fp,
            "<text x='14' y='%g' font-size='12' transform='rotate(-90 14 %g)' "
            "text-anchor='middle'>",
            (MT + PH - MB) / 2, (MT + PH - MB) / 2);
    put_escaped(fp, ylabel);
    fputs("</text>\n", fp);
}

static void hline(FILE *fp, const axes *ax, double v, const char *colour, const char *label)
{
    if (!(v >= 0 && v <= ax->ymax))
        return;
    fprintf(fp,
            "<line x1='%g' x2='%g' y1='%.1f' y2='%.1f' stroke='%s' stroke-dasharray='6 4'/>"
            "<text x='%g' y='%.1f' text-anchor='end' font-size='11' fill='%s'>%s</text>\n",
            ML, PW - MR, Y(ax, v), Y(ax, v), colour, PW - MR - 4, Y(ax, v) - 4, colour, label);
}

static void omega_plot(FILE *fp, const belt_html_input *in)
{
    axes ax = {in->n, 0};
    for (size_t i = 0; i < in->n; i++) {
        const double hi = in->rows[i].fig.omega_hi;
        ax.ymax = fmax(ax.ymax, isfinite(hi) ? hi : in->rows[i].fig.omega);
    }
    if (in->advice)
        ax.ymax = fmax(ax.ymax, in->advice->omega_opt);
    ax.ymax = ax.ymax > 0 ? 1.1 * ax.ymax : 1;
    fprintf(fp,
            "<svg viewBox='0 0 %g %g' width='%g' height='%g' role='img' "
            "aria-label='omega per frame'>\n",
            PW, PH, PW, PH);
    frame_axes(fp, &ax, "fed coverage omega");
    /* the interval band */
    fputs("<polygon fill='#9ecae1' fill-opacity='0.6' stroke='none' points='", fp);
    for (size_t i = 0; i < in->n; i++) {
        const double hi = in->rows[i].fig.omega_hi;
        fprintf(fp, "%.1f,%.1f ", X(&ax, i), Y(&ax, isfinite(hi) ? fmin(hi, ax.ymax) : ax.ymax));
    }
    for (size_t i = in->n; i-- > 0;)
        fprintf(fp, "%.1f,%.1f ", X(&ax, i), Y(&ax, in->rows[i].fig.omega_lo));
    fputs("'/>\n<polyline fill='none' stroke='#08519c' stroke-width='2' points='", fp);
    for (size_t i = 0; i < in->n; i++)
        fprintf(fp, "%.1f,%.1f ", X(&ax, i), Y(&ax, in->rows[i].fig.omega));
    fputs("'/>\n", fp);
    for (size_t i = 0; i < in->n; i++)
        fprintf(fp, "<circle cx='%.1f' cy='%.1f' r='3' fill='#08519c'/>\n", X(&ax, i),
                Y(&ax, in->rows[i].fig.omega));
    if (in->advice)
        hline(fp, &ax, in->advice->omega_opt, "#d94801", "omega_opt");
    fputs("</svg>\n", fp);
}

static void free_plot(FILE *fp, const belt_html_input *in)
{
    axes ax = {in->n, 0};
    for (size_t i = 0; i < in->n; i++)
        ax.ymax = fmax(ax.ymax, in->rows[i].fig.rho_free + 2 * in->rows[i].fig.rho_free_se);
    if (in->advice)
        ax.ymax = fmax(ax.ymax, fmax(in->advice->rho_free_max, in->advice->rho_free_predicted));
    ax.ymax = ax.ymax > 0 ? 1.1 * ax.ymax : 1;
    fprintf(fp,
            "<svg viewBox='0 0 %g %g' width='%g' height='%g' role='img' "
            "aria-label='rho_free per frame'>\n",
            PW, PH, PW, PH);
    frame_axes(fp, &ax, "free coverage rho_free");
    fputs("<polyline fill='none' stroke='#238b45' stroke-width='2' points='", fp);
    for (size_t i = 0; i < in->n; i++)
        fprintf(fp, "%.1f,%.1f ", X(&ax, i), Y(&ax, in->rows[i].fig.rho_free));
    fputs("'/>\n", fp);
    for (size_t i = 0; i < in->n; i++) {
        const fc_belt_frame *f = &in->rows[i].fig;
        fprintf(fp,
                "<line x1='%.1f' x2='%.1f' y1='%.1f' y2='%.1f' stroke='#238b45'/>"
                "<circle cx='%.1f' cy='%.1f' r='3' fill='#238b45'/>\n",
                X(&ax, i), X(&ax, i), Y(&ax, fmax(0, f->rho_free - 2 * f->rho_free_se)),
                Y(&ax, f->rho_free + 2 * f->rho_free_se), X(&ax, i), Y(&ax, f->rho_free));
    }
    if (in->advice) {
        hline(fp, &ax, in->advice->rho_free_max, "#d94801", "rho_free_max");
        hline(fp, &ax, in->advice->rho_free_predicted, "#6a51a3", "predicted at pooled omega");
    }
    fputs("</svg>\n", fp);
}

static void table(FILE *fp, const belt_html_input *in)
{
    fputs("<table><tr><th>#</th><th>frame</th><th>covered</th><th>omega</th><th>interval</th>"
          "<th>rho_free</th><th>free particles</th><th>free per ",
          fp);
    put_escaped(fp, in->area_unit);
    fputs("</th><th>components</th></tr>\n", fp);
    for (size_t i = 0; i <= in->n; i++) {
        const fc_belt_frame *f = i < in->n ? &in->rows[i].fig : in->pool;
        fputs(i < in->n ? "<tr>" : "<tr class='pool'>", fp);
        if (i < in->n) {
            fprintf(fp, "<td>%zu</td><td>", i + 1);
            put_escaped(fp, in->rows[i].name);
        } else
            fputs("<td></td><td>pooled", fp);
        fprintf(fp,
                "</td><td>%.4f</td><td>%.4f</td><td>[%.4f, %.4f]</td><td>%.4f</td><td>%.1f</td>"
                "<td>%.4g</td><td>%zu (%zu free, %zu cut)</td></tr>\n",
                f->covered, f->omega, f->omega_lo, f->omega_hi, f->rho_free, f->n_free,
                f->n_free_per_area, f->components, f->free_components, f->border_components);
    }
    fputs("</table>\n", fp);
}

void belt_html_write(FILE *fp, const belt_html_input *in)
{
    fputs("<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>\n"
          "<title>feedcov belt</title>\n<style>\n"
          "body{font-family:sans-serif;max-width:800px;margin:1.5em auto;color:#222}\n"
          "table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;"
          "padding:2px 6px;text-align:right;white-space:nowrap}td:nth-child(2){text-align:left}\n"
          "tr.pool td{font-weight:bold}.advice{font-size:1.15em;background:#fff5eb;"
          "border-left:4px solid #d94801;padding:.5em 1em}\n</style></head><body>\n"
          "<h1>Belt monitor</h1>\n",
          fp);
    const fc_belt_frame *p = in->pool;
    fprintf(fp,
            "<p>%zu frames. Pooled: covered %.4f, fed coverage omega = %.4f (%g %% interval "
            "%.4f to %.4f), free coverage rho_free = %.4f.</p>\n",
            in->n, p->covered, p->omega, 100 * in->level, p->omega_lo, p->omega_hi, p->rho_free);
    if (in->advice) {
        fputs("<p class='advice'>", fp);
        put_escaped(fp, in->advice_text);
        fputs(".</p>\n<p>Feed: ", fp);
        put_escaped(fp, in->feed_name);
        fprintf(fp,
                ". Predicted rho_free at the measured omega: %.4f (observed %.4f); the "
                "feed's optimum omega_opt = %.4f gives rho_free_max = %.4f.",
                in->advice->rho_free_predicted, in->advice->rho_free_observed,
                in->advice->omega_opt, in->advice->rho_free_max);
        if (isfinite(in->advice->free_per_s_now))
            fprintf(fp, " Free particles per second: %.4g now, %.4g at the optimum.",
                    in->advice->free_per_s_now, in->advice->free_per_s_opt);
        fputs("</p>\n", fp);
    } else {
        fputs("<p>No feed given (--feed or --report): no prediction or advice.</p>\n", fp);
    }
    fputs("<h2>Fed coverage per frame</h2>\n", fp);
    omega_plot(fp, in);
    fputs("<h2>Free coverage per frame</h2>\n", fp);
    free_plot(fp, in);
    fputs("<h2>Frames</h2>\n", fp);
    table(fp, in);
    fputs("<p>omega = -ln(1 - covered) (Boolean model); rho_free: convex components not cut "
          "by the frame, Miles-Lantuejoul weighted; bars: 2 standard errors. See "
          "docs/methods.md (Belt monitor).</p>\n</body></html>\n",
          fp);
}

/* feedcov report: the size distributions of analyze's page. GPL-3.0-or-later. */
#include "sizes_html.h"

#include <math.h>
#include <string.h>

#include "report_html.h"

static const cJSON *get(const cJSON *o, const char *key)
{
    return cJSON_GetObjectItemCaseSensitive(o, key);
}

static double val(const cJSON *o, const char *key)
{
    const cJSON *v = get(o, key);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static double item(const cJSON *a, int i)
{
    const cJSON *v = cJSON_GetArrayItem(a, i);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static const char *const MEASURE[2][2] = {{"eq_diameter", "equivalent circle diameter"},
                                          {"feret_min", "minimum Feret diameter"}};
static const char *const TYPE[3][2] = {
    {"Q0", "by number"}, {"Q2", "by projected area"}, {"Q3", "by volume (mass)"}};

/* The D-values' table: one row per measure and quantity type. */
static void put_table(FILE *fp, const cJSON *ms)
{
    fputs("<table><tr><th>size</th><th>distribution</th><th>D10 (mm)</th>"
          "<th>D50 (mm)</th><th>D90 (mm)</th></tr>\n",
          fp);
    for (int m = 0; m < 2; m++) {
        const cJSON *one = get(ms, MEASURE[m][0]);
        for (int t = 0; one && t < 3; t++) {
            const cJSON *q = get(one, TYPE[t][0]);
            if (!q)
                continue;
            fprintf(fp, "<tr><th>%s</th><td>%s, Q<sub>%c</sub></td>", MEASURE[m][1], TYPE[t][1],
                    TYPE[t][0][1]);
            static const char *const D[3] = {"D10", "D50", "D90"};
            for (int k = 0; k < 3; k++) {
                char key[16];
                snprintf(key, sizeof key, "%s_ci", D[k]);
                const cJSON *ci = get(q, key);
                fprintf(fp, "<td>%.3f <span class=ci>[%.3f, %.3f]</span></td>", val(q, D[k]),
                        item(ci, 0), item(ci, 1));
            }
            fputs("</tr>\n", fp);
        }
    }
    fputs("</table>\n", fp);
}

static void put_sieves(FILE *fp, const cJSON *s)
{
    const cJSON *a = get(s, "apertures_mm");
    const cJSON *q0 = get(s, "passing_Q0"), *q2 = get(s, "passing_Q2"), *q3 = get(s, "passing_Q3");
    const cJSON *m = get(s, "measure");
    fprintf(fp,
            "<h3>Sieves</h3>\n<p>The share of the sample passing each aperture (its %s below "
            "the aperture), and the fraction retained between it and the next smaller one.</p>\n"
            "<table class=figs><tr><th>aperture (mm)</th><th>passing by number</th><th>passing "
            "by area</th><th>passing by volume</th><th>fraction by volume</th></tr>\n",
            cJSON_IsString(m) && !strcmp(m->valuestring, "feret_min") ? "minimum Feret diameter"
                                                                      : "equivalent diameter");
    const int n = cJSON_GetArraySize(a);
    for (int i = 0; i < n; i++)
        fprintf(fp,
                "<tr><td>%g</td><td>%.1f %%</td><td>%.1f %%</td><td>%.1f %%</td><td>%.1f %%</td>"
                "</tr>\n",
                item(a, i), 100 * item(q0, i), 100 * item(q2, i), 100 * item(q3, i),
                100 * (item(q3, i) - (i ? item(q3, i - 1) : 0)));
    fprintf(fp, "<tr><td>&gt; %g</td><td colspan=3></td><td>%.1f %%</td></tr>\n</table>\n",
            item(a, n - 1), 100 * (1 - item(q3, n - 1)));
}

void fc_report_put_size_curves(FILE *fp, const fc_report_size_line *c, int nc, const char *caption)
{
    const double W = 560, L = 50, R = 150, T = 12, B = 36;
    const double H = fmax(300, T + 16 * nc + 8 + B); /* room for the legend */
    double lo = INFINITY, hi = 0;
    for (int k = 0; k < nc; k++) {
        const int n = cJSON_GetArraySize(c[k].percentiles);
        for (int i = 0; i < n; i++) {
            const double x = item(c[k].percentiles, i);
            if (x > 0) {
                lo = fmin(lo, x);
                hi = fmax(hi, x);
            }
        }
    }
    if (!(hi > lo))
        return;
    const double l0 = log10(lo) - 0.02, l1 = log10(hi) + 0.02;
#define XS(x) (L + (log10(x) - l0) / (l1 - l0) * (W - L - R))
#define YS(q) (T + (1 - (q)) * (H - T - B))
    fprintf(fp,
            "<figure><svg xmlns='http://www.w3.org/2000/svg' width='%.0f' height='%.0f' "
            "viewBox='0 0 %.0f %.0f' font-family='sans-serif' font-size='11'>\n"
            "<rect x='%.0f' y='%.0f' width='%.0f' height='%.0f' fill='none' stroke='#999'/>\n",
            W, H, W, H, L, T, W - L - R, H - T - B);
    for (int k = 0; k <= 4; k++)
        fprintf(fp,
                "<text x='%.0f' y='%.1f' text-anchor='end'>%d %%</text><line x1='%.0f' "
                "x2='%.0f' y1='%.1f' y2='%.1f' stroke='#eee'/>\n",
                L - 4, YS(k / 4.0) + 4, 25 * k, L, W - R, YS(k / 4.0), YS(k / 4.0));
    for (int e = (int)floor(l0); e <= (int)ceil(l1); e++)
        for (int m = 1; m < 10; m++) {
            const double x = m * pow(10, e);
            if (log10(x) < l0 || log10(x) > l1)
                continue;
            fprintf(fp, "<line x1='%.1f' x2='%.1f' y1='%.0f' y2='%.0f' stroke='#eee'/>\n", XS(x),
                    XS(x), T, H - B);
            if (m == 1 || m == 2 || m == 5)
                fprintf(fp, "<text x='%.1f' y='%.0f' text-anchor='middle'>%g</text>\n", XS(x),
                        H - B + 14, x);
        }
    fprintf(fp, "<text x='%.0f' y='%.0f' text-anchor='middle'>size (mm)</text>\n",
            0.5 * (L + W - R), H - 6);
    int legend = 0;
    for (int k = 0; k < nc; k++) {
        const cJSON *p = c[k].percentiles;
        const int n = cJSON_GetArraySize(p);
        if (n < 2)
            continue;
        const char *dash = c[k].dashed ? " stroke-dasharray='5 3'" : "";
        fprintf(fp, "<polyline fill='none' stroke='%s' stroke-width='1.6'%s points='", c[k].colour,
                dash);
        for (int i = 0; i < n; i++)
            fprintf(fp, "%.1f,%.1f ", XS(item(p, i)), YS(i / (double)(n - 1)));
        fputs("'/>\n", fp);
        const double y = T + 10 + 16 * legend++;
        fprintf(fp,
                "<line x1='%.0f' x2='%.0f' y1='%.0f' y2='%.0f' stroke='%s' "
                "stroke-width='1.6'%s/><text x='%.0f' y='%.0f'>",
                W - R + 8, W - R + 30, y, y, c[k].colour, dash, W - R + 34, y + 4);
        fc_report_put_escaped(fp, c[k].label);
        fputs("</text>\n", fp);
    }
#undef XS
#undef YS
    fprintf(fp, "</svg><figcaption>%s</figcaption></figure>\n", caption);
}

/* The cumulative curves Q0 and Q3 of both measures (their percentiles). */
static void put_curves(FILE *fp, const cJSON *ms)
{
    static const char *const colour[2] = {"#1f77b4", "#d62728"};
    fc_report_size_line c[4];
    char label[4][32];
    int nc = 0;
    for (int m = 0; m < 2; m++)
        for (int t = 0; t < 3; t += 2) {
            snprintf(label[nc], sizeof label[nc], "%s Q%c", m ? "min Feret" : "eq. diameter",
                     TYPE[t][0][1]);
            c[nc] =
                (fc_report_size_line){get(get(get(ms, MEASURE[m][0]), TYPE[t][0]), "percentiles"),
                                      colour[m], t != 0, label[nc]};
            nc++;
        }
    fc_report_put_size_curves(fp, c, nc,
                              "Cumulative size distributions: Q<sub>0</sub> by number (solid), "
                              "Q<sub>3</sub> by volume (dashed), of the equivalent circle "
                              "diameter and the minimum Feret diameter.");
}

void fc_report_put_sizes(FILE *fp, const cJSON *summary)
{
    const cJSON *sd = get(summary, "size_distribution");
    const cJSON *ms = get(sd, "measures");
    if (!ms)
        return;
    fprintf(fp,
            "<h2>Size distribution</h2>\n<p>D10, D50, D90: the sizes below which 10, 50 and "
            "90 %% of the sample lie, by number (Q<sub>0</sub>), projected area "
            "(Q<sub>2</sub>) and volume or mass (Q<sub>3</sub>, the size cubed; ISO "
            "9276-1), with %.0f %% bootstrap intervals from %.0f resamples; each particle "
            "weighted by its border-correction weight.</p>\n",
            100 * val(sd, "level"), val(sd, "bootstrap"));
    put_table(fp, ms);
    put_curves(fp, ms);
    const cJSON *s = get(sd, "sieves");
    if (s && cJSON_GetArraySize(get(s, "apertures_mm")) > 0)
        put_sieves(fp, s);
}

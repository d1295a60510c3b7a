/* feedcov report: the HTML page of feedcov compare. Everything comes from compare.json
 * (passed as the cJSON tree) and the plots in the comparison folder, embedded as data:
 * URIs. GPL-3.0-or-later. */
#include "report_html.h"
#include "sizes_html.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static double num(const cJSON *o, const char *key)
{
    const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(it) ? it->valuedouble : NAN;
}

static const cJSON *obj(const cJSON *o, const char *key)
{
    return cJSON_GetObjectItemCaseSensitive(o, key);
}

static void put_head(FILE *hf, const cJSON *batches)
{
    fputs("<!DOCTYPE html>\n<html lang=en>\n<head>\n<meta charset=utf-8>\n<title>feedcov batch "
          "comparison</title>\n<style>body{font-family:sans-serif;max-width:64em;margin:2em "
          "auto;padding:0 1em}th,td{padding:.25em .7em;border-bottom:1px solid "
          "#eee;text-align:left}td.n{text-align:right}.ci{color:#666;font-size:.9em}"
          "img{max-width:100%;border:1px solid #ddd}</style>\n</head>\n<body>\n<h1>Batch "
          "comparison</h1>\n<ul>\n",
          hf);
    const cJSON *o;
    cJSON_ArrayForEach(o, batches)
    {
        fputs("<li>", hf);
        fc_report_put_escaped(hf, cJSON_GetStringValue(obj(o, "verdict")));
        fputs("</li>\n", hf);
    }
    fputs("</ul>\n<table><tr><th>batch</th><th>particles</th><th>&omega;<sub>opt</sub> "
          "%</th><th>&rho;<sub>free</sub> max %</th><th>&rho;<sub>stick</sub> max "
          "%</th><th>free output at best</th><th>area KS p</th><th>shape KS p</th></tr>\n",
          hf);
}

/* The free output at the optimum: mass rate with a density, else particle rate. */
static void put_free_output(FILE *hf, const cJSON *o)
{
    const cJSON *at = obj(obj(o, "capacity"), "at_opt");
    int mass = obj(at, "free_kg_per_h") != NULL;
    const char *fk = mass ? "free_kg_per_h" : "free_particles_per_s";
    const cJSON *fci = obj(at, mass ? "free_kg_per_h_ci" : "free_particles_per_s_ci");
    if (at && cJSON_GetArraySize(fci) == 2)
        fprintf(hf, "<td class=n>%.1f %s <span class=ci>(%.1f&ndash;%.1f)</span></td>", num(at, fk),
                mass ? "kg/h" : "particles/s", cJSON_GetArrayItem(fci, 0)->valuedouble,
                cJSON_GetArrayItem(fci, 1)->valuedouble);
    else
        fputs("<td>no feeder given</td>", hf);
}

/* One batch's line of the table. */
static void put_batch_row(FILE *hf, const cJSON *o, int first)
{
    static const char *const names[3] = {"omega_opt", "rho_free_max", "rho_stick_max"};
    fputs("<tr><td>", hf);
    fc_report_put_escaped(hf, cJSON_GetStringValue(obj(o, "dir")));
    fprintf(hf, "</td><td class=n>%g</td>", num(o, "n_particles"));
    for (int k = 0; k < 3; k++) {
        char ck[64];
        snprintf(ck, sizeof ck, "%s_ci", names[k]);
        const cJSON *ci = obj(o, ck);
        fprintf(hf, "<td class=n>%.2f <span class=ci>(%.2f&ndash;%.2f)</span></td>",
                100 * num(o, names[k]), 100 * cJSON_GetArrayItem(ci, 0)->valuedouble,
                100 * cJSON_GetArrayItem(ci, 1)->valuedouble);
    }
    put_free_output(hf, o);
    if (first)
        fputs("<td class=n>reference</td><td class=n>reference</td></tr>\n", hf);
    else
        fprintf(hf, "<td class=n>%.3g</td><td class=n>%.3g</td></tr>\n",
                num(o, "area_ks_p_vs_first"), num(o, "shape_ks_p_vs_first"));
}

static const char *const SZ_MEASURE[2][2] = {{"eq_diameter", "equivalent circle diameter"},
                                             {"feret_min", "minimum Feret diameter"}};
static const char *const SZ_TYPE[3][2] = {
    {"Q0", "by number"}, {"Q2", "by projected area"}, {"Q3", "by volume"}};

/* One measure's Q0 (solid) and Q2 (dashed) curves of every batch overlaid. */
static void put_size_curves(FILE *hf, const cJSON *batches, int m)
{
    static const char *const colour[8] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                          "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
    fc_report_size_line c[32];
    char label[32][32];
    int nc = 0, i = 0;
    const cJSON *o;
    cJSON_ArrayForEach(o, batches)
    {
        const cJSON *mo = obj(obj(obj(o, "size_distribution"), "measures"), SZ_MEASURE[m][0]);
        for (int t = 0; mo && t < 2 && nc < 32; t++) {
            snprintf(label[nc], sizeof label[nc], "batch %d Q%c", i + 1, SZ_TYPE[t][0][1]);
            c[nc] = (fc_report_size_line){obj(obj(mo, SZ_TYPE[t][0]), "percentiles"), colour[i % 8],
                                          t, label[nc]};
            nc++;
        }
        i++;
    }
    char cap[300];
    snprintf(cap, sizeof cap,
             "Cumulative distributions of the %s of the batches: Q<sub>0</sub> by number "
             "(solid), Q<sub>2</sub> by projected area (dashed).",
             SZ_MEASURE[m][1]);
    fc_report_put_size_curves(hf, c, nc, cap);
}

/* One row of D10, D50, D90 with their intervals (a batch's, or with signs a difference). */
static void put_d_row(FILE *hf, const cJSON *q, int sign)
{
    static const char *const D[3] = {"D10", "D50", "D90"};
    for (int k = 0; k < 3; k++) {
        char key[16];
        snprintf(key, sizeof key, "%s_ci", D[k]);
        const cJSON *ci = obj(q, key);
        const cJSON *lo = cJSON_GetArrayItem(ci, 0), *hi = cJSON_GetArrayItem(ci, 1);
        const double v[3] = {num(q, D[k]), cJSON_IsNumber(lo) ? lo->valuedouble : NAN,
                             cJSON_IsNumber(hi) ? hi->valuedouble : NAN};
        if (sign)
            fprintf(hf, "<td class=n>%+.3f <span class=ci>[%+.3f, %+.3f]</span></td>", v[0], v[1],
                    v[2]);
        else
            fprintf(hf, "<td class=n>%.3f <span class=ci>[%.3f, %.3f]</span></td>", v[0], v[1],
                    v[2]);
    }
}

/* The table of the batches' D-values and of their differences from the first, each row
 * in its batch's unit. */
static void put_size_table(FILE *hf, const cJSON *batches)
{
    fputs("<table><tr><th>batch</th><th>size (unit)</th><th>distribution</th><th>D10</th>"
          "<th>D50</th><th>D90</th></tr>\n",
          hf);
    int i = 0;
    const cJSON *o;
    cJSON_ArrayForEach(o, batches)
    {
        const cJSON *ms = obj(obj(o, "size_distribution"), "measures");
        const cJSON *dm = obj(obj(o, "size_difference"), "measures");
        const char *unit = cJSON_GetStringValue(obj(obj(o, "size_distribution"), "unit"));
        for (int m = 0; m < 2; m++)
            for (int t = 0; t < 3; t++) {
                const cJSON *q = obj(obj(ms, SZ_MEASURE[m][0]), SZ_TYPE[t][0]);
                const cJSON *d = obj(obj(dm, SZ_MEASURE[m][0]), SZ_TYPE[t][0]);
                if (!q)
                    continue;
                fprintf(hf, "<tr><td>%d</td><td>%s (%s)</td><td>%s, Q<sub>%c</sub></td>", i + 1,
                        SZ_MEASURE[m][1], unit ? unit : "mm", SZ_TYPE[t][1], SZ_TYPE[t][0][1]);
                put_d_row(hf, q, 0);
                fputs("</tr>\n", hf);
                if (!d)
                    continue;
                fputs("<tr><td></td><td colspan=2>&nbsp;&nbsp;minus batch 1</td>", hf);
                put_d_row(hf, d, 1);
                fputs("</tr>\n", hf);
            }
        const char *note = cJSON_GetStringValue(obj(o, "size_note"));
        if (note) {
            fprintf(hf, "<tr><td>%d</td><td colspan=5>", i + 1);
            fc_report_put_escaped(hf, note);
            fputs("</td></tr>\n", hf);
        }
        i++;
    }
    fputs("</table>\n", hf);
}

/* The section "Size distributions": curves overlaid, D-values and differences. */
static void put_sizes(FILE *hf, const cJSON *cmp)
{
    const cJSON *batches = obj(cmp, "batches"), *o;
    fputs("<h2>Size distributions</h2>\n<ol>\n", hf);
    cJSON_ArrayForEach(o, batches)
    {
        fputs("<li>", hf);
        fc_report_put_escaped(hf, cJSON_GetStringValue(obj(o, "dir")));
        fputs("</li>\n", hf);
    }
    fprintf(hf,
            "</ol>\n<p>D10, D50, D90 (ISO 9276-1) with %g %% bootstrap intervals; each "
            "difference from batch 1 with the percentile interval of the paired resample "
            "differences.</p>\n",
            100 * num(cmp, "level"));
    int same = 1;
    cJSON_ArrayForEach(o, batches)
    {
        if (obj(o, "size_note"))
            same = 0;
    }
    for (int m = 0; same && m < 2; m++)
        put_size_curves(hf, batches, m);
    put_size_table(hf, batches);
}

int fc_report_compare_html(const char *dir, const cJSON *cmp, int have_plots, char *msg,
                           size_t msg_len)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/compare.html", dir);
    FILE *hf = fopen(path, "wb");
    if (!hf) {
        snprintf(msg, msg_len, "cannot write compare.html");
        return 0;
    }
    const cJSON *batches = obj(cmp, "batches"), *o;
    put_head(hf, batches);
    cJSON_ArrayForEach(o, batches)
    {
        put_batch_row(hf, o, o == cJSON_GetArrayItem(batches, 0));
    }
    const cJSON *ad = obj(cmp, "k_sample_anderson_darling");
    fprintf(hf,
            "</table>\n<p>k-sample Anderson-Darling (Scholz &amp; Stephens): area A2 = "
            "%.3f, p = %.3g; shape factor A2 = %.3f, p = %.3g (%llu permutations). "
            "Intervals: %g %% bootstrap percentiles, %llu resamples per batch.</p>\n",
            num(ad, "area"), num(ad, "area_p"), num(ad, "shape_factor"), num(ad, "shape_factor_p"),
            (unsigned long long)num(cmp, "permutations"), 100 * num(cmp, "level"),
            (unsigned long long)num(cmp, "bootstrap"));
    put_sizes(hf, cmp);
    static const char *const plots[3] = {"plots/coverage.png", "plots/area.png", "plots/shape.png"};
    int ok = 1;
    for (int q = 0; q < 3; q++) {
        if (!(have_plots & (1 << q)))
            continue;
        char pp[4200];
        snprintf(pp, sizeof pp, "%s/%s", dir, plots[q]);
        fprintf(hf, "<figure><img alt=\"%s\" src=\"", plots[q]);
        if (!fc_report_put_png(hf, pp)) {
            snprintf(msg, msg_len, "cannot read %s for the page", plots[q]);
            ok = 0;
        }
        fputs("\"></figure>\n", hf);
    }
    fputs("</body>\n</html>\n", hf);
    if (ferror(hf) && ok) {
        snprintf(msg, msg_len, "cannot write compare.html");
        ok = 0;
    }
    if (fclose(hf) != 0 && ok) {
        snprintf(msg, msg_len, "cannot write compare.html");
        ok = 0;
    }
    return ok;
}

/* feedcov report: the HTML page of feedcov compare. Everything comes from compare.json
 * (passed as the cJSON tree) and the plots in the comparison folder, embedded as data:
 * URIs. GPL-3.0-or-later. */
#include "report_html.h"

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

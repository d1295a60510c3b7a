/* feedcov report: the review of the segmentation in report.html: the panel of the figures
 * an edit moves, the particles' data, feedcov's predictor in WebAssembly and the page's
 * script (review.js), all inline, so that the page still works alone and offline.
 * GPL-3.0-or-later. */
#define _GNU_SOURCE
#include "report_html.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "feedcov/fit.h"
#include "report_wasm.h"

void fc_report_put_base64(FILE *fp, const unsigned char *b, size_t n)
{
    static const char tab[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (size_t i = 0; i < n; i += 3) {
        size_t got = n - i < 3 ? n - i : 3;
        unsigned v = (unsigned)b[i] << 16 | (got > 1 ? (unsigned)b[i + 1] << 8 : 0) |
                     (got > 2 ? b[i + 2] : 0);
        fputc(tab[v >> 18 & 63], fp);
        fputc(tab[v >> 12 & 63], fp);
        fputc(got > 1 ? tab[v >> 6 & 63] : '=', fp);
        fputc(got > 2 ? tab[v & 63] : '=', fp);
    }
}

/* A figure of the panel: its summary.json key ("capacity." for capacity.at_opt), how the
 * report prints it (the value times scale, digits decimals) and its unit. */
typedef struct review_row {
    const char *key, *label;
    double scale;
    int digits;
    const char *unit;
} review_row;

static const review_row ROWS[] = {
    {"n_particles", "particles", 1, 0, ""},
    {"omega_opt", "best feed rate &omega;<sub>opt</sub>", 100, 1, "%"},
    {"rho_free_max", "free coverage at best", 100, 2, "%"},
    {"rho_stick_max", "bottom layer, at most", 100, 2, "%"},
    {"rho_stick_at_opt", "bottom layer at the best feed rate", 100, 2, "%"},
    {"n_free_at_opt", "fed particles that come out free", 100, 1, "%"},
    {"mean_area_mm2", "mean particle area", 1, 2, "mm&sup2;"},
    {"capacity.feed_area_m2_per_s", "particle area fed", 1, 4, "m&sup2;/s"},
    {"capacity.feed_particles_per_s", "particles fed", 1, 0, "/s"},
    {"capacity.feed_kg_per_h", "mass fed", 1, 1, "kg/h"},
    {"capacity.free_particles_per_s", "free particles", 1, 0, "/s"},
    {"capacity.free_kg_per_h", "free mass", 1, 1, "kg/h"},
    {"capacity.stick_kg_per_h", "bottom-layer mass", 1, 1, "kg/h"},
    {"capacity.free_share_of_sorter_capacity", "free coverage / sorter capacity", 100, 1, "%"},
};

/* The summary's value of a row, or NULL when the report has none. */
static const cJSON *row_value(const cJSON *s, const char *key)
{
    if (strncmp(key, "capacity.", 9) == 0) {
        const cJSON *cap = cJSON_GetObjectItemCaseSensitive(s, "capacity");
        s = cJSON_GetObjectItemCaseSensitive(cap, "at_opt");
        key += 9;
    }
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(s, key);
    return cJSON_IsNumber(v) ? v : NULL;
}

static void put_style_and_panel(FILE *fp, const cJSON *s)
{
    fputs(
        "<style>\n"
        ".rvbox{position:relative;display:inline-block;max-width:100%}\n"
        ".rvbox img{display:block}\n"
        ".rvbox canvas{position:absolute;left:0;top:0;width:100%;height:100%;cursor:crosshair}\n"
        ".rvtip{position:absolute;display:none;background:#fffbe6;border:1px solid #aa8;"
        "padding:.2em .5em;font-size:.85em;pointer-events:none;max-width:28em;z-index:2}\n"
        "#fc-review{position:fixed;right:1em;bottom:1em;background:#fff;border:1px solid #888;"
        "border-radius:.4em;padding:.5em .8em;font-size:.85em;box-shadow:0 2px 8px #0003;"
        "z-index:3;max-width:30em}\n"
        "#fc-review summary{cursor:pointer}#fc-review table{margin:.3em 0}#fc-review td,#fc-review "
        "th{padding:.1em .5em}\n"
        "#fc-review td.now,#fc-review td.was{text-align:right;font-variant-numeric:tabular-nums}\n"
        "#fc-review tr.moved td.now{font-weight:bold;color:#a40}\n"
        "@media print{#fc-review{display:none}}\n"
        "</style>\n"
        "<div id=fc-review><details id=fc-review-more><summary><b>Review of the "
        "segmentation</b>: <span id=fc-review-count>loading</span></summary>\n"
        "Hover an overlay (below) to see a particle; click to reject or restore it.\n"
        "<table><tr><th></th><th>report</th><th>edited</th><th></th></tr>\n",
        fp);
    for (size_t i = 0; i < sizeof ROWS / sizeof ROWS[0]; i++) {
        const review_row *r = &ROWS[i];
        const cJSON *v = row_value(s, r->key);
        if (!v)
            continue;
        fprintf(fp,
                "<tr data-fig=\"%s\" data-scale=\"%g\" data-digits=\"%d\"><th>%s</th>"
                "<td class=was>%.*f</td><td class=now>&ndash;</td><td>%s</td></tr>\n",
                r->key, r->scale, r->digits, r->label, r->digits, v->valuedouble * r->scale,
                r->unit);
    }
    fputs("</table></details><button id=fc-review-export type=button>Export edits.json</button> "
          "<button id=fc-review-reset type=button>Restore all</button> "
          "<span id=fc-review-note></span></div>\n",
          fp);
}

/* JSON text inside <script>: "</" written "<\/" so that no string can end the element. */
static void put_json(FILE *fp, const char *t)
{
    for (; *t; t++) {
        if (t[0] == '<' && t[1] == '/') {
            fputs("<\\/", fp);
            t++;
        } else {
            fputc(*t, fp);
        }
    }
}

int fc_report_put_review(FILE *fp, const cJSON *summary, const cJSON *review)
{
    if (!review)
        return 1;
    if (fc_report_wasm_len == 0) {
        fputs("<!-- review -->\n<p>The overlays are not interactive: this build of feedcov has no "
              "WebAssembly predictor (build it with emscripten, see docs/cli.md).</p>\n"
              "<!-- /review -->\n",
              fp);
        return 1;
    }
    cJSON *data = cJSON_Duplicate(review, 1);
    cJSON *idx = data ? cJSON_AddObjectToObject(data, "figure_index") : NULL;
    if (!idx) {
        cJSON_Delete(data);
        return 0;
    }
    const char *keys[] = {"omega_opt",     "rho_free_max",   "rho_stick_max", "rho_stick_at_opt",
                          "n_free_at_opt", "n_stick_at_opt", "mean_area_mm2"};
    const int at[] = {FC_FIG_OMEGA_OPT, FC_FIG_FREE_MAX,   FC_FIG_STICK_MAX, FC_FIG_STICK_OPT,
                      FC_FIG_NFREE_OPT, FC_FIG_NSTICK_OPT, FC_FIG_MEAN_AREA};
    for (size_t i = 0; i < sizeof at / sizeof at[0]; i++)
        cJSON_AddNumberToObject(idx, keys[i], at[i]);
    char *text = cJSON_PrintUnformatted(data);
    cJSON_Delete(data);
    if (!text)
        return 0;
    fputs("<!-- review -->\n", fp); /* (tests/cli/golden.sh leaves out what is between) */
    put_style_and_panel(fp, summary);
    fputs("<script type=application/json id=fc-review-data>", fp);
    put_json(fp, text);
    free(text);
    fputs("</script>\n<script type=application/octet-stream id=fc-review-wasm>", fp);
    fc_report_put_base64(fp, fc_report_wasm, fc_report_wasm_len);
    fputs("</script>\n<script>\n", fp);
    fwrite(fc_report_review_js, 1, fc_report_review_js_len, fp);
    fputs("</script>\n<!-- /review -->\n", fp);
    return 1;
}

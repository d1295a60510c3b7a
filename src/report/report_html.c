/* feedcov report: the self-contained HTML report of feedcov analyze.
 * Everything comes from summary.json (passed as the cJSON tree) and the PNG files in
 * the report folder, embedded as data: URIs, so that the page can be mailed alone.
 * GPL-3.0-or-later. */
#define _GNU_SOURCE
#include "report_html.h"
#include "sizes_html.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void fc_report_put_escaped(FILE *fp, const char *s)
{
    for (; s && *s; s++) {
        switch (*s) {
        case '<':
            fputs("&lt;", fp);
            break;
        case '>':
            fputs("&gt;", fp);
            break;
        case '&':
            fputs("&amp;", fp);
            break;
        case '"':
            fputs("&quot;", fp);
            break;
        default:
            fputc(*s, fp);
        }
    }
}

int fc_report_put_png(FILE *fp, const char *path)
{
    static const char tab[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    FILE *in = fopen(path, "rb");
    if (!in)
        return 0;
    fputs("data:image/png;base64,", fp);
    unsigned char b[3];
    size_t got;
    while ((got = fread(b, 1, 3, in)) > 0) {
        unsigned v =
            (unsigned)b[0] << 16 | (got > 1 ? (unsigned)b[1] << 8 : 0) | (got > 2 ? b[2] : 0);
        fputc(tab[v >> 18 & 63], fp);
        fputc(tab[v >> 12 & 63], fp);
        fputc(got > 1 ? tab[v >> 6 & 63] : '=', fp);
        fputc(got > 2 ? tab[v & 63] : '=', fp);
    }
    fclose(in);
    return 1;
}

/* Embeds the file at dir/rel as a base64 data: URI; returns 0 if it cannot be read. */
static int put_png(FILE *fp, const char *dir, const char *rel)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, rel);
    return fc_report_put_png(fp, path);
}

static double num(const cJSON *o, const char *key)
{
    const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(it) ? it->valuedouble : NAN;
}

static const cJSON *obj(const cJSON *o, const char *key)
{
    return cJSON_GetObjectItemCaseSensitive(o, key);
}

/* A value and its interval, scaled (e.g. 100 for percent), with digits decimals. */
static void put_ci(FILE *fp, const cJSON *o, const char *key, double scale, int digits)
{
    char k[96];
    snprintf(k, sizeof k, "%s_ci", key);
    const cJSON *ci = obj(o, k);
    double v = num(o, key);
    if (isnan(v)) {
        fputs("&ndash;", fp);
        return;
    }
    fprintf(fp, "%.*f", digits, v * scale);
    if (cJSON_IsArray(ci) && cJSON_GetArraySize(ci) == 2 &&
        cJSON_GetArrayItem(ci, 0)->valuedouble != cJSON_GetArrayItem(ci, 1)->valuedouble)
        fprintf(fp, " <span class=ci>(%.*f &ndash; %.*f)</span>", digits,
                cJSON_GetArrayItem(ci, 0)->valuedouble * scale, digits,
                cJSON_GetArrayItem(ci, 1)->valuedouble * scale);
}

static void row(FILE *fp, const char *label, const cJSON *o, const char *key, double scale,
                int digits, const char *unit)
{
    if (!obj(o, key))
        return;
    fprintf(fp, "<tr><th>%s</th><td>", label);
    put_ci(fp, o, key, scale, digits);
    fprintf(fp, "</td><td>%s</td></tr>\n", unit);
}

static void capacity_table(FILE *fp, const cJSON *c, const char *title)
{
    if (!c)
        return;
    fprintf(fp, "<h3>%s</h3>\n<table class=figs>\n", title);
    row(fp, "deposition ratio &omega;", c, "omega", 100, 2, "% of belt area");
    row(fp, "particle area fed", c, "feed_area_m2_per_s", 1, 4, "m&sup2;/s");
    row(fp, "particles fed", c, "feed_particles_per_s", 1, 0, "particles/s");
    row(fp, "mass fed", c, "feed_kg_per_h", 1, 1, "kg/h");
    row(fp, "free coverage", c, "free_coverage", 100, 2, "% of belt area");
    row(fp, "free particles", c, "free_particles_per_s", 1, 0, "particles/s");
    row(fp, "free mass (sortable, nothing removed)", c, "free_kg_per_h", 1, 1, "kg/h");
    row(fp, "bottom-layer coverage (top layers removed)", c, "stick_coverage", 100, 2,
        "% of belt area");
    row(fp, "bottom-layer particles", c, "stick_particles_per_s", 1, 0, "particles/s");
    row(fp, "bottom-layer mass", c, "stick_kg_per_h", 1, 1, "kg/h");
    row(fp, "recirculated (removed top layers)", c, "recirculated_share", 100, 1,
        "% of the fed mass");
    row(fp, "free coverage / sorter capacity", c, "free_share_of_sorter_capacity", 100, 1, "%");
    row(fp, "bottom layer / sorter capacity", c, "stick_share_of_sorter_capacity", 100, 1, "%");
    fputs("</table>\n", fp);
}

static void fit_row(FILE *fp, const char *name, const cJSON *f)
{
    if (!f)
        return;
    fprintf(fp, "<tr><th>%s</th><td>", name);
    put_ci(fp, f, "mu", 1, 3);
    fputs("</td><td>", fp);
    put_ci(fp, f, "sigma", 1, 3);
    double ks = num(f, "ks_p"), ad = num(f, "ad_p");
    fprintf(fp, "</td><td>%.3f</td><td>%.3f</td><td>%s</td></tr>\n", ks, ad,
            ks < 0.05 || ad < 0.05 ? "<b>lognormal rejected at 5 %</b>"
                                   : "consistent with a lognormal");
}

/* An image's calibration target (summary.json images[].calibration), in the images table. */
static void put_calibration(FILE *fp, const cJSON *c)
{
    if (!c || cJSON_IsTrue(obj(c, "refused")))
        return;
    fprintf(fp,
            "; <b>units from %g %s</b>, %g corners: residual %.3f px rms (%.4f mm), "
            "tilt %.1f&deg;, pixel %.4g mm at the centre (%.4g to %.4g over the photo), area "
            "uncertainty %.2f%% at most, boards disagree by %.2f%%, %g particles left out at the "
            "boards",
            num(c, "boards"),
            cJSON_IsString(obj(c, "target")) && !strcmp(obj(c, "target")->valuestring, "aruco")
                ? "ArUco marker(s)"
                : "chessboard(s)",
            num(c, "corners"), num(c, "residual_rms_px"), num(c, "residual_rms_mm"),
            num(c, "tilt_deg"), num(c, "mm_per_px_centre"), num(c, "mm_per_px_min"),
            num(c, "mm_per_px_max"), 100 * num(c, "area_uncertainty_max"),
            100 * num(c, "board_disagreement"), num(c, "rejected_at_boards"));
    if (cJSON_IsTrue(obj(c, "lens_corrected"))) {
        const cJSON *f = obj(c, "camera_file");
        fputs(", lens undone with the camera file ", fp);
        fc_report_put_escaped(fp, cJSON_IsString(f) ? f->valuestring : "?");
        fprintf(fp, " (rms %.3f px)", num(c, "camera_rms_px"));
    }
}

/* The page's head and style sheet. */
static void put_head(FILE *fp)
{
    fputs("<!DOCTYPE html>\n<html lang=en>\n<head>\n<meta charset=utf-8>\n"
          "<title>feedcov feeder-capacity report</title>\n<style>\n"
          "body{font-family:sans-serif;max-width:60em;margin:2em auto;padding:0 1em;color:#222}\n"
          "h1{font-size:1.5em}h2{font-size:1.2em;border-bottom:1px solid #ccc;margin-top:2em}\n"
          "h3{font-size:1em}table{border-collapse:collapse;margin:.5em 0}\n"
          "th,td{padding:.25em .8em;border-bottom:1px solid "
          "#eee;text-align:left;vertical-align:top}\n"
          "table.figs td:nth-child(2){text-align:right;font-variant-numeric:tabular-nums}\n"
          ".ci{color:#666;font-size:.9em}.cards{display:flex;gap:1em;flex-wrap:wrap}\n"
          ".card{border:1px solid #ccc;border-radius:.4em;padding:.6em 1em;min-width:12em}\n"
          ".card .v{font-size:1.6em;font-weight:bold}.warn{background:#fff4d6;padding:.5em 1em}\n"
          "img{max-width:100%;border:1px solid #ddd}figure{margin:1em 0}\n"
          "figcaption{font-size:.9em;color:#555}\n"
          "@media print{h2{page-break-after:avoid}figure{page-break-inside:avoid}}\n"
          "</style>\n</head>\n<body>\n",
          fp);
}

/* The title line and the three cards of the optimum, with the sample's warnings. */
static void put_headline(FILE *fp, const cJSON *s)
{
    const cJSON *fit = obj(s, "fit"), *imgs = obj(s, "images");
    fprintf(fp, "<h1>Feeder-capacity report</h1>\n<p>%g particles measured", num(s, "n_particles"));
    fprintf(fp,
            " from %d %s; confidence level %g %% from %g bootstrap resamples (seed %g); "
            "feedcov %s, after Wen, Lohlefink &amp; Rem, <i>Powder Technology</i> 385 (2021) "
            "50&ndash;59.</p>\n",
            cJSON_GetArraySize(imgs),
            cJSON_GetArraySize(imgs) && obj(cJSON_GetArrayItem(imgs, 0), "table") ? "tables"
                                                                                  : "images",
            100 * num(s, "level"), num(s, "bootstrap"), num(s, "seed"),
            cJSON_GetStringValue(obj(s, "feedcov_version")));
    fputs("<div class=cards>\n<div class=card>best feed rate &omega;<sub>opt</sub><div class=v>",
          fp);
    fprintf(fp, "%.1f %%</div>", 100 * num(s, "omega_opt"));
    put_ci(fp, s, "omega_opt", 100, 1);
    fputs(" % of belt area covered by the particles fed</div>\n"
          "<div class=card>free coverage at best<div class=v>",
          fp);
    fprintf(fp, "%.2f %%</div>", 100 * num(s, "rho_free_max"));
    put_ci(fp, s, "rho_free_max", 100, 2);
    fputs(" % of the belt: particles no other touches</div>\n"
          "<div class=card>bottom layer, at most<div class=v>",
          fp);
    fprintf(fp, "%.2f %%</div>", 100 * num(s, "rho_stick_max"));
    put_ci(fp, s, "rho_stick_max", 100, 2);
    fputs(" % of the belt once the top layers are removed</div>\n</div>\n", fp);
    if (fit && cJSON_IsTrue(obj(fit, "too_small")))
        fprintf(fp,
                "<p class=warn>The sample is too small for 1 %% precision: about %g "
                "particles would be needed.</p>\n",
                num(fit, "n_needed"));
    if (cJSON_IsString(obj(s, "interval_warning"))) { /* too few particles for the intervals */
        fputs("<p class=warn>Bootstrap intervals: ", fp);
        fc_report_put_escaped(fp, cJSON_GetStringValue(obj(s, "interval_warning")));
        fputs(".</p>\n", fp);
    }
}

/* The images whose segmentation the convexity check doubts, named at the top of the page:
 * the figures below stand on their tables. */
static void put_segmentation_warnings(FILE *fp, const cJSON *imgs)
{
    const cJSON *im;
    int n = 0, k = 0;
    cJSON_ArrayForEach(im, imgs)
    {
        n++;
        k += cJSON_IsString(obj(im, "segmentation_warning"));
    }
    if (k == 0)
        return;
    fprintf(fp,
            "<p class=warn>The segmentation of %d of the %d images is doubtful, and the figures "
            "below stand on it (see their overlays):</p>\n<ul class=warn>\n",
            k, n);
    cJSON_ArrayForEach(im, imgs)
    {
        if (!cJSON_IsString(obj(im, "segmentation_warning")))
            continue;
        fputs("<li>", fp);
        fc_report_put_escaped(fp, cJSON_GetStringValue(obj(im, "path")));
        fputs(": ", fp);
        fc_report_put_escaped(fp, cJSON_GetStringValue(obj(im, "segmentation_warning")));
        fputs("</li>\n", fp);
    }
    fputs("</ul></div>\n", fp);
}

/* The feeder's capacity at the optimum and at the given omega, and the optimum's shares. */
static void put_capacity(FILE *fp, const cJSON *s)
{
    const cJSON *cap = obj(s, "capacity");
    fputs("<h2>Feeder capacity</h2>\n", fp);
    if (cap && obj(cap, "plane_rate_m2_per_s")) {
        fprintf(fp, "<p>Belt area passing the sorter: %.4g m&sup2;/s",
                num(cap, "plane_rate_m2_per_s"));
        if (obj(cap, "belt_width_m"))
            fprintf(fp, " (%.3g m wide at %.3g m/s)", num(cap, "belt_width_m"),
                    num(cap, "belt_speed_m_per_s"));
        if (obj(cap, "areal_density_kg_per_m2"))
            fprintf(fp, "; material %.4g kg per m&sup2; of particle area (%s)",
                    num(cap, "areal_density_kg_per_m2"),
                    cJSON_GetStringValue(obj(cap, "areal_density_from")));
        if (obj(cap, "sorter_capacity_coverage"))
            fprintf(fp, "; sorter capacity %.3g %% monolayer coverage",
                    100 * num(cap, "sorter_capacity_coverage"));
        fputs(".</p>\n", fp);
        capacity_table(fp, obj(cap, "at_opt"),
                       "At the feed rate that gives the most free particles");
        const cJSON *w = obj(cap, "at_omega");
        if (w) {
            char t[120];
            snprintf(t, sizeof t, "At the given feed rate, &omega; = %.3g %%",
                     100 * num(w, "omega"));
            capacity_table(fp, w, t);
        }
    } else {
        fputs("<p>No feeder was given (<code>--belt-width</code> and <code>--belt-speed</code>, or "
              "<code>--plane-rate</code>): fractions of the belt area only.</p>\n",
              fp);
    }
    fputs("<table class=figs>\n", fp);
    row(fp, "bottom layer at the best feed rate", s, "rho_stick_at_opt", 100, 2, "% of belt area");
    row(fp, "fed particles that come out free, at best", s, "n_free_at_opt", 100, 1, "%");
    row(fp, "fed particles in the bottom layer, at best", s, "n_stick_at_opt", 100, 1, "%");
    row(fp, "mean particle area", s, "mean_area_mm2", 1, 2, "mm&sup2;");
    fputs("</table>\n", fp);
}

/* The fits of area and shape, their correlation, and the three predictions. */
static void put_size_and_shape(FILE *fp, const cJSON *s)
{
    const cJSON *fit = obj(s, "fit"), *preds = obj(s, "predictions");
    fputs("<h2>Particle size and shape</h2>\n", fp);
    if (fit) {
        fputs("<table><tr><th></th><th>&mu;</th><th>&sigma;</th><th>KS p</th><th>AD "
              "p</th><th></th></tr>\n",
              fp);
        fit_row(fp, "ln A (A in mm&sup2;)", obj(fit, "area"));
        fit_row(fp, "ln(s &minus; 1), s = P/&radic;(4&pi;A)", obj(fit, "shape"));
        fputs("</table>\n", fp);
        fprintf(fp,
                "<p>Correlation of ln A and ln(s &minus; 1): Pearson %.3f (p = %.3g), "
                "Spearman %.3f (p = %.3g): %s.</p>\n",
                num(fit, "pearson"), num(fit, "pearson_p"), num(fit, "spearman"),
                num(fit, "spearman_p"),
                cJSON_IsTrue(obj(fit, "correlated"))
                    ? "<b>correlated</b>; the independent-lognormal prediction is then biased, "
                      "the empirical and correlated ones are not"
                    : "no evidence of correlation");
    }
    if (preds) {
        fputs("<table class=figs><tr><th>prediction from</th><th>&omega;<sub>opt</sub></th>"
              "<th>&rho;<sub>free</sub> max</th><th>&rho;<sub>stick</sub> max</th></tr>\n",
              fp);
        const char *names[3][2] = {{"empirical", "the measured particles"},
                                   {"lognormal", "fitted lognormals, independent"},
                                   {"correlated_lognormal", "fitted lognormals, correlated"}};
        for (int i = 0; i < 3; i++) {
            const cJSON *p = obj(preds, names[i][0]);
            if (p)
                fprintf(fp,
                        "<tr><th>%s</th><td>%.2f %%</td><td>%.3f %%</td><td>%.3f %%</td></tr>\n",
                        names[i][1], 100 * num(p, "omega_opt"), 100 * num(p, "rho_free_max"),
                        100 * num(p, "rho_stick_max"));
        }
        fputs("</table>\n", fp);
    }
}

/* The three plots, embedded; 0 with a message if one cannot be read. */
static int put_plots(FILE *fp, const char *dir, char *msg, size_t msg_len)
{
    const char *pl[3][2] = {
        {"plots/area.png", "Particle area: histogram and fitted lognormal density (cf. Fig. 5)"},
        {"plots/shape.png", "Shape factor: histogram and fitted density (cf. Fig. 6)"},
        {"plots/coverage.png",
         "Free and bottom-layer coverage against the deposition ratio, with the optimum and "
         "its interval (cf. Figs 7-10)"}};
    for (int i = 0; i < 3; i++) {
        fputs("<figure><img alt=\"", fp);
        fc_report_put_escaped(fp, pl[i][1]);
        fputs("\" src=\"", fp);
        if (!put_png(fp, dir, pl[i][0])) {
            snprintf(msg, msg_len, "cannot read %s for the report", pl[i][0]);
            return 0;
        }
        fputs("\"><figcaption>", fp);
        fc_report_put_escaped(fp, pl[i][1]);
        fputs("</figcaption></figure>\n", fp);
    }
    return 1;
}

/* One image's line of the table: what the measurement found and did. */
static void put_image_row(FILE *fp, const cJSON *im)
{
    const char *p = cJSON_GetStringValue(obj(im, "path"));
    if (!p) {
        fputs("<tr><td>", fp);
        fc_report_put_escaped(fp, cJSON_GetStringValue(obj(im, "table")));
        fputs("</td><td></td><td>measured elsewhere (table)</td></tr>\n", fp);
        return;
    }
    fputs("<tr><td>", fp);
    fc_report_put_escaped(fp, p);
    fprintf(fp, "</td><td>%g</td><td>", num(im, "particles"));
    if (obj(im, "message")) {
        fputs("<b>failed:</b> ", fp);
        fc_report_put_escaped(fp, cJSON_GetStringValue(obj(im, "message")));
    } else {
        fprintf(fp, "%s background, lighting ", cJSON_GetStringValue(obj(im, "background")));
        fc_report_put_escaped(fp, cJSON_GetStringValue(obj(im, "lighting")));
        fprintf(fp, "; threshold %.3f; %g blobs, %g split, %g too small, %g at the border",
                num(im, "threshold"), num(im, "blobs"), num(im, "split_blobs"),
                num(im, "rejected_small"), num(im, "rejected_border"));
        fprintf(fp,
                "; noise %.4f; outlines: %g blurred, %g noisy, %g corrected for curvature, "
                "%g located in the luma",
                num(im, "noise"), num(im, "blurred_edges"), num(im, "noisy_edges"),
                num(im, "curved_outlines"), num(im, "luma_edges"));
        if (obj(im, "ring_px")) {
            fprintf(fp, "; ring %g px (%s", num(im, "ring_px"),
                    cJSON_IsTrue(obj(im, "ring_automatic")) ? "automatic" : "given");
            if (num(im, "blur_sigma_median") > 0)
                fprintf(fp, "; blur sigma %.2f px median", num(im, "blur_sigma_median"));
            fputs(")", fp);
        }
        put_calibration(fp, obj(im, "calibration"));
        const cJSON *ed = obj(obj(im, "edits"), "rejected"), *id;
        if (cJSON_IsArray(ed)) { /* --edits */
            fprintf(fp, "; <b>%d particles rejected</b> by the edits (ids", cJSON_GetArraySize(ed));
            cJSON_ArrayForEach(id, ed)
            {
                fprintf(fp, " %g", id->valuedouble);
            }
            fputs(")", fp);
        }
        if (cJSON_IsString(obj(im, "segmentation_warning"))) {
            fputs("; <b>warning:</b> ", fp);
            fc_report_put_escaped(fp, cJSON_GetStringValue(obj(im, "segmentation_warning")));
        }
    }
    fputs("</td></tr>\n", fp);
}

/* The table of images (or tables) and their measurement. */
static void put_images(FILE *fp, const cJSON *imgs)
{
    fputs("<h2>Images</h2>\n<table><tr><th>image</th><th>particles</th><th>what ran</th></tr>\n",
          fp);
    const cJSON *im;
    cJSON_ArrayForEach(im, imgs)
    {
        put_image_row(fp, im);
    }
    fputs("</table>\n", fp);
}

/* Each image's overlay, embedded; 0 with a message if one cannot be read. */
static int put_overlays(FILE *fp, const char *dir, const cJSON *imgs, char *msg, size_t msg_len)
{
    const cJSON *im;
    cJSON_ArrayForEach(im, imgs)
    {
        const char *ov = cJSON_GetStringValue(obj(im, "overlay"));
        if (!ov)
            continue;
        fputs("<figure><img alt=\"overlay\" src=\"", fp);
        if (!put_png(fp, dir, ov)) {
            snprintf(msg, msg_len, "cannot read %s for the report", ov);
            return 0;
        }
        fputs("\"><figcaption>", fp);
        fc_report_put_escaped(fp, cJSON_GetStringValue(obj(im, "path")));
        fputs(": kept particles outlined in green with their number; red too small, orange cut "
              "by the border, magenta the cuts between touching particles.</figcaption></figure>\n",
              fp);
    }
    return 1;
}

/* What was not asked for, listed. */
static void put_left_out(FILE *fp, const cJSON *s)
{
    const cJSON *im;
    const cJSON *lo = obj(s, "left_out");
    if (cJSON_GetArraySize(lo) > 0) {
        fputs("<h2>Left out</h2>\n<ul>\n", fp);
        cJSON_ArrayForEach(im, lo)
        {
            fputs("<li>", fp);
            fc_report_put_escaped(fp, cJSON_GetStringValue(im));
            fputs("</li>\n", fp);
        }
        fputs("</ul>\n", fp);
    }
}

int fc_report_html(const char *dir, const cJSON *s, int have_plots, char *msg, size_t msg_len)
{
    return fc_report_html_review(dir, s, NULL, have_plots, msg, msg_len);
}

int fc_report_html_review(const char *dir, const cJSON *s, const cJSON *review, int have_plots,
                          char *msg, size_t msg_len)
{
    char path[4096], tmp[4200];
    snprintf(path, sizeof path, "%s/report.html", dir);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *fp = fopen(tmp, "wb");
    if (!fp) {
        snprintf(msg, msg_len, "cannot write report.html");
        return 0;
    }
    const cJSON *imgs = obj(s, "images");
    put_head(fp);
    put_headline(fp, s);
    put_segmentation_warnings(fp, imgs);
    put_capacity(fp, s);
    put_size_and_shape(fp, s);
    fc_report_put_sizes(fp, s);
    int ok = !have_plots || put_plots(fp, dir, msg, msg_len);
    if (ok) {
        put_images(fp, imgs);
        ok = put_overlays(fp, dir, imgs, msg, msg_len);
    }
    if (!ok) {
        fclose(fp);
        remove(tmp);
        return 0;
    }
    put_left_out(fp, s);
    if (!fc_report_put_review(fp, s, review)) {
        fclose(fp);
        remove(tmp);
        snprintf(msg, msg_len, "out of memory for the review");
        return 0;
    }
    fputs("<h2>How these figures are made</h2>\n<p>Free particles touch no other; the bottom "
          "layer (sticking particles) is what remains when the particles lying on others are "
          "removed. Coverages are fractions of the belt area; &omega; is the particle area fed "
          "per belt area. The predictions are eqs. 21 and 28 of the paper over the measured "
          "particles (area and convex-hull perimeter); intervals are bootstrap percentiles over "
          "resampled particles, so they show the sampling uncertainty of the sample, not the "
          "model's. Mass rates assume a constant mass per particle area.</p>\n"
          "</body>\n</html>\n",
          fp);
    ok = !ferror(fp);
    if (fclose(fp) != 0)
        ok = 0;
    if (!ok || rename(tmp, path) != 0) {
        remove(tmp);
        snprintf(msg, msg_len, "cannot write report.html");
        return 0;
    }
    return 1;
}

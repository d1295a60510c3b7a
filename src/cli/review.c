/* feedcov command line: the review of the segmentation (review.h): each image's particles
 * and the edits' verdict on them, the CSV comment and summary.json's record of the edits,
 * and the report page's data. GPL-3.0-or-later. */
#include "review.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "fmt.h"
#include "measure_run.h"

/* The numbers of a particle its table row is made of (fc_run_csv_rows), in the digest. */
enum { DIGEST_COLS = 7 };

/* Area and hull perimeter as the table writes them: on the tray plane, or px times the
 * scale (1 without one). */
static void table_values(const fc_particle *q, const fc_plane_particle *m, double mm, double *area,
                         double *perim)
{
    double s = mm > 0 ? mm : 1.0;
    *area = m ? m->area_mm2 : q->area_px * s * s;
    *perim = m ? m->hull_perimeter_mm : q->hull_perimeter_px * s;
}

int fc_review_image(const char *path, const fc_image_result *res, double mm, const fc_edits *edits,
                    fc_run_review *rv, char *msg, size_t msg_len)
{
    memset(rv, 0, sizeof *rv);
    fc_error err = {{0}};
    if (fc_edits_identify_file(path, &rv->id, &err) != FC_OK) {
        snprintf(msg, msg_len, "%s", err.msg);
        return FC_EXIT_READ;
    }
    size_t n = fc_image_result_count(res);
    const fc_particle *p = fc_image_result_particles(res);
    const fc_plane_particle *pl = fc_image_result_plane(res);
    const fc_image_report *r = fc_image_result_report(res);
    rv->width = r->width;
    rv->height = r->height;
    rv->id.particles = n;
    rv->v = malloc((n ? n : 1) * 3 * sizeof *rv->v);
    rv->bbox = malloc((n ? n : 1) * 4 * sizeof *rv->bbox);
    rv->keep = malloc(n ? n : 1);
    double *dig = malloc((n ? n : 1) * DIGEST_COLS * sizeof *dig);
    if (!rv->v || !rv->bbox || !rv->keep || !dig) {
        free(dig);
        fc_review_free(rv);
        snprintf(msg, msg_len, "%s: out of memory for the review", path);
        return FC_EXIT_INTERNAL;
    }
    for (size_t i = 0; i < n; i++) {
        const fc_particle *q = &p[i];
        double a, h;
        table_values(q, pl ? &pl[i] : NULL, mm, &a, &h);
        rv->v[3 * i] = a;
        rv->v[3 * i + 1] = h;
        rv->v[3 * i + 2] = q->weight;
        int box[4] = {q->bbox_x, q->bbox_y, q->bbox_w, q->bbox_h};
        memcpy(rv->bbox + 4 * i, box, sizeof box);
        double d[DIGEST_COLS] = {q->cx_px, q->cy_px, q->area_px, q->hull_perimeter_px,
                                 a,        h,        q->weight};
        memcpy(dig + DIGEST_COLS * i, d, sizeof d);
    }
    rv->id.segmentation = fc_edits_digest(dig, n * DIGEST_COLS);
    free(dig);
    if (fc_edits_apply(edits, &rv->id, rv->keep, &rv->rejected, &err) != FC_OK) {
        snprintf(msg, msg_len, "%s: %s", path, err.msg);
        fc_review_free(rv);
        return FC_EXIT_EDITS;
    }
    rv->have = 1;
    return 0;
}

void fc_review_free(fc_run_review *rv)
{
    free(rv->v);
    free(rv->bbox);
    free(rv->keep);
    memset(rv, 0, sizeof *rv);
}

void fc_review_csv_comment(FILE *csv, const char *path, const fc_run_review *rv,
                           const char *edits_path)
{
    if (!rv->have || rv->rejected == 0)
        return;
    fputs("# ", csv);
    for (const char *s = path; *s; s++) /* one line, whatever the path */
        fputc(*s == '\n' || *s == '\r' ? ' ' : *s, csv);
    fprintf(csv, ": edits: %zu of %zu particles rejected (ids", rv->rejected, rv->id.particles);
    for (size_t i = 0; i < rv->id.particles; i++)
        if (!rv->keep[i])
            fprintf(csv, " %zu", i + 1);
    fputs(") by ", csv);
    for (const char *s = edits_path ? edits_path : "?"; *s; s++)
        fputc(*s == '\n' || *s == '\r' ? ' ' : *s, csv);
    fputc('\n', csv);
}

int fc_review_read_edits(const char *cmd, const char *path, fc_edits **out)
{
    *out = NULL;
    if (!path)
        return -1;
    fc_error err = {{0}};
    fc_status st = fc_edits_read(path, out, &err);
    if (st != FC_OK)
        return fc_cli_fail(cmd, st, &err);
    return -1;
}

int fc_review_check_edits_ids(const char *cmd, const fc_edits *e, const fc_edits_identity *ids,
                              size_t n)
{
    fc_error err = {{0}};
    if (e && fc_edits_check_images(e, ids, n, &err) != FC_OK) {
        fc_cli_errorf(cmd, "%s", err.msg);
        return FC_EXIT_EDITS;
    }
    return 0;
}

int fc_review_check_edits(const char *cmd, const fc_edits *e, const fc_run_image *info, int n)
{
    if (!e)
        return 0;
    fc_edits_identity *ids = malloc(((size_t)n + 1) * sizeof *ids);
    if (!ids) {
        fc_cli_errorf(cmd, "out of memory");
        return FC_EXIT_INTERNAL;
    }
    size_t m = 0;
    for (int i = 0; i < n; i++)
        if (info[i].review.have)
            ids[m++] = info[i].review.id;
    int rc = fc_review_check_edits_ids(cmd, e, ids, m);
    free(ids);
    return rc;
}

cJSON *fc_review_json_edits(const fc_run_review *rv)
{
    if (!rv->have || rv->rejected == 0)
        return NULL;
    cJSON *o = cJSON_CreateObject();
    cJSON *ids = cJSON_AddArrayToObject(o, "rejected");
    for (size_t i = 0; i < rv->id.particles; i++)
        if (!rv->keep[i])
            cJSON_AddItemToArray(ids, cJSON_CreateNumber((double)(i + 1)));
    return o;
}

/* v as the shortest text that reads back exactly, the table's (fc_fmt_r): cJSON's own
 * printing may round to 15 digits within a relative 2^-52, and the page must compute with
 * the very doubles analyze reads back from particles.csv. */
static cJSON *exact_number(double v)
{
    char t[FC_FMT_MAX + 1];
    *fc_fmt_r(t, v) = '\0';
    return isfinite(v) ? cJSON_CreateRaw(t) : cJSON_CreateNull();
}

/* The page's record of one image: its identity and its particles as columns. */
static cJSON *page_image(const fc_run_review *rv, int overlay)
{
    char hex[9];
    size_t n = rv->id.particles;
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "overlay", overlay);
    cJSON_AddStringToObject(o, "name", rv->id.name);
    cJSON_AddNumberToObject(o, "bytes", (double)rv->id.bytes);
    snprintf(hex, sizeof hex, "%08x", rv->id.crc32);
    cJSON_AddStringToObject(o, "crc32", hex);
    snprintf(hex, sizeof hex, "%08x", rv->id.segmentation);
    cJSON_AddStringToObject(o, "segmentation", hex);
    cJSON_AddNumberToObject(o, "width", rv->width);
    cJSON_AddNumberToObject(o, "height", rv->height);
    const char *cols[3] = {"area", "perim", "weight"};
    for (int c = 0; c < 3; c++) {
        cJSON *a = cJSON_AddArrayToObject(o, cols[c]);
        for (size_t i = 0; i < n; i++)
            cJSON_AddItemToArray(a, exact_number(rv->v[3 * i + (size_t)c]));
    }
    cJSON *b = cJSON_AddArrayToObject(o, "bbox");
    for (size_t i = 0; i < 4 * n; i++)
        cJSON_AddItemToArray(b, cJSON_CreateNumber(rv->bbox[i]));
    cJSON *rej = cJSON_AddArrayToObject(o, "rejected");
    for (size_t i = 0; i < n; i++)
        if (!rv->keep[i])
            cJSON_AddItemToArray(rej, cJSON_CreateNumber((double)(i + 1)));
    return o;
}

cJSON *fc_review_page_data(const fc_run_image *info, int n, double omega, double plane_rate,
                           double density, double mass, double sorter)
{
    cJSON *root = cJSON_CreateObject();
    cJSON *imgs = cJSON_AddArrayToObject(root, "images");
    int overlay = 0;
    for (int i = 0; i < n; i++) {
        if (info[i].review.have && !info[i].overlay) { /* its particles are in the table */
            cJSON_Delete(root);                        /* but could not be shown: no review */
            return NULL;
        }
        if (!info[i].overlay)
            continue;
        if (info[i].review.have)
            cJSON_AddItemToArray(imgs, page_image(&info[i].review, overlay));
        overlay++; /* the page's overlays, in the order of the images */
    }
    if (cJSON_GetArraySize(imgs) == 0) {
        cJSON_Delete(root);
        return NULL;
    }
    cJSON_AddItemToObject(root, "omega", exact_number(omega));
    cJSON *f = cJSON_AddObjectToObject(root, "feeder");
    cJSON_AddItemToObject(f, "plane_rate", exact_number(plane_rate > 0 ? plane_rate : 0));
    cJSON_AddItemToObject(f, "density", exact_number(density > 0 ? density : 0));
    cJSON_AddItemToObject(f, "mass", exact_number(mass > 0 ? mass : 0));
    cJSON_AddItemToObject(f, "sorter", exact_number(sorter > 0 ? sorter : 0));
    return root;
}

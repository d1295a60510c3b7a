/* feedcov compare: the batches' size distributions and their differences.
 * GPL-3.0-or-later. */
#include "compare_sizes.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include "batch.h"
#include "feedcov/io.h"
#include "feedcov/sizes.h"

static const double PI = 3.14159265358979323846;
static const double P[3] = {0.1, 0.5, 0.9};
static const int R[3] = {0, 2, 3};
static const char *const D[3] = {"D10", "D50", "D90"};
static const char *const MEASURE[2] = {"eq_diameter", "feret_min"};
static const char *const TYPE[3] = {"Q0", "Q2", "Q3"};
enum { CURVE_POINTS = 101 };

/* "px" when the table's first line is feedcov measure's note of no scale, else "mm" (the
 * tables of analyze's report folders are calibrated: images need a scale there). */
static const char *table_unit(const char *path)
{
    char line[512] = "";
    FILE *fp = fopen(path, "rb");
    if (fp) {
        if (!fgets(line, sizeof line, fp))
            line[0] = '\0';
        fclose(fp);
    }
    return !strncmp(line, "# feedcov measure", 17) && strstr(line, "; scale none") ? "px" : "mm";
}

fc_status fc_cmp_sizes_read(const char *path, fc_cmp_sizes *s, fc_error *err)
{
    memset(s, 0, sizeof *s);
    const fc_csv_column spec[4] = {{"area", 1, 0.0, 1},
                                   {"eq_diameter", 0, 0.0, 1},
                                   {"feret_min", 0, 0.0, 1},
                                   {"weight", 0, 0.0, 0}};
    double *c[4] = {NULL, NULL, NULL, NULL};
    fc_status st = fc_csv_read(path, 4, spec, NULL, c, &s->n, err);
    if (st != FC_OK)
        return st;
    s->unit = table_unit(path);
    s->x[0] = c[1];
    s->x[1] = c[2];
    s->w = c[3];
    if (!s->x[0] && (s->x[0] = malloc(s->n * sizeof *s->x[0])) != NULL)
        for (size_t i = 0; i < s->n; i++) /* d = sqrt(4 A / pi), as analyze does */
            s->x[0][i] = sqrt(4 * c[0][i] / PI);
    if (!s->w && (s->w = malloc(s->n * sizeof *s->w)) != NULL)
        for (size_t i = 0; i < s->n; i++)
            s->w[i] = 1.0;
    free(c[0]);
    if (!s->x[0] || !s->w) {
        fc_cmp_sizes_free(s);
        return fc_error_set(err, FC_ENOMEM, "out of memory for %zu particles", s->n);
    }
    return FC_OK;
}

fc_status fc_cmp_sizes_compute(fc_cmp_sizes *s, size_t B, unsigned long seed, fc_error *err)
{
    for (int m = 0; m < 2; m++)
        for (int t = 0; s->x[m] && t < 3; t++) {
            s->boot[m][t] = malloc(3 * B * sizeof *s->boot[m][t]);
            if (!s->boot[m][t])
                return fc_error_set(err, FC_ENOMEM, "out of memory for %zu resamples", B);
            fc_status st = fc_size_quantiles(s->n, s->x[m], s->w, R[t], 3, P, s->d[m][t], err);
            if (st == FC_OK)
                st = fc_size_quantiles_boot(s->n, s->x[m], s->w, R[t], 3, P, B, seed, s->boot[m][t],
                                            err);
            if (st != FC_OK)
                return st;
        }
    return FC_OK;
}

void fc_cmp_sizes_free(fc_cmp_sizes *s)
{
    free(s->x[0]);
    free(s->x[1]);
    free(s->w);
    for (int m = 0; m < 2; m++)
        for (int t = 0; t < 3; t++)
            free(s->boot[m][t]);
    memset(s, 0, sizeof *s);
}

/* The percentile interval of v[0..B-1] (sorted in place) at level. */
static void interval(double *v, size_t B, double level, double ci[2])
{
    gsl_sort(v, 1, B);
    ci[0] = gsl_stats_quantile_from_sorted_data(v, 1, B, 0.5 * (1 - level));
    ci[1] = gsl_stats_quantile_from_sorted_data(v, 1, B, 0.5 * (1 + level));
}

/* The percentiles 0, 1, ..., 100 % of one curve (NULL if they cannot be had). */
static cJSON *curve(const fc_cmp_sizes *s, int m, int t)
{
    double p[CURVE_POINTS], q[CURVE_POINTS];
    for (int j = 0; j < CURVE_POINTS; j++)
        p[j] = j / (double)(CURVE_POINTS - 1);
    if (fc_size_quantiles(s->n, s->x[m], s->w, R[t], CURVE_POINTS, p, q, NULL) != FC_OK)
        return NULL;
    return cJSON_CreateDoubleArray(q, CURVE_POINTS);
}

cJSON *fc_cmp_sizes_json(const fc_cmp_sizes *s, size_t B, double level)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "unit", s->unit);
    cJSON *ms = cJSON_AddObjectToObject(o, "measures");
    double *v = malloc(B * sizeof *v);
    for (int m = 0; v && m < 2; m++) {
        if (!s->boot[m][0])
            continue;
        cJSON *mo = cJSON_AddObjectToObject(ms, MEASURE[m]);
        for (int t = 0; t < 3; t++) {
            cJSON *q = cJSON_AddObjectToObject(mo, TYPE[t]);
            for (int j = 0; j < 3; j++) {
                double ci[2];
                memcpy(v, s->boot[m][t] + (size_t)j * B, B * sizeof *v);
                interval(v, B, level, ci);
                fc_batch_add_ci(q, D[j], s->d[m][t][j], ci);
            }
            if (t < 2) /* the page overlays Q0 and Q2 */
                cJSON_AddItemToObject(q, "percentiles", curve(s, m, t));
        }
    }
    free(v);
    return o;
}

cJSON *fc_cmp_sizes_difference(const fc_cmp_sizes *s, const fc_cmp_sizes *s0, size_t B,
                               double level, char *note, size_t len)
{
    if (strcmp(s->unit, s0->unit) != 0) {
        snprintf(note, len,
                 "size distributions not compared: this batch's sizes are in %s, the first "
                 "batch's in %s",
                 s->unit, s0->unit);
        return NULL;
    }
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "unit", s->unit);
    cJSON *ms = cJSON_AddObjectToObject(o, "measures");
    double *v = malloc(B * sizeof *v);
    for (int m = 0; v && m < 2; m++) {
        if (!s->boot[m][0] || !s0->boot[m][0])
            continue;
        cJSON *mo = cJSON_AddObjectToObject(ms, MEASURE[m]);
        for (int t = 0; t < 3; t++) {
            cJSON *q = cJSON_AddObjectToObject(mo, TYPE[t]);
            for (int j = 0; j < 3; j++) {
                /* resample b of this batch against resample b of the first */
                const double *a = s->boot[m][t] + (size_t)j * B,
                             *a0 = s0->boot[m][t] + (size_t)j * B;
                for (size_t b = 0; b < B; b++)
                    v[b] = a[b] - a0[b];
                double ci[2];
                interval(v, B, level, ci);
                fc_batch_add_ci(q, D[j], s->d[m][t][j] - s0->d[m][t][j], ci);
            }
        }
    }
    free(v);
    return o;
}

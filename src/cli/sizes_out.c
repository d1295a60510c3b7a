/* feedcov command line: the size distributions of analyze's sample in summary.json.
 * GPL-3.0-or-later. */
#include "sizes_out.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "feedcov/io.h"

/* The percentiles of each curve in summary.json (0, 1, ..., 100 %), for its plot. */
#define CURVE_POINTS 101

static const double PI = 3.14159265358979323846;

int fc_sizes_parse_option(const char *cmd, const char *text, double *a, size_t *n)
{
    fc_error err = {{0}};
    if (fc_sieves_parse(text, a, n, &err) != FC_OK) {
        fc_cli_errorf(cmd, "--sieves: %s", err.msg);
        return FC_EXIT_INVALID;
    }
    return -1;
}

/* The sample's sizes: eq (equivalent circle diameters, from eq_diameter or else from
 * area), feret (minimum Feret diameters; NULL when a table lacks them) and weights. */
typedef struct sample {
    size_t n;
    double *eq, *feret, *w;
} sample;

static void sample_free(sample *s)
{
    free(s->eq);
    free(s->feret);
    free(s->w);
}

static int grow(double **p, size_t n)
{
    double *q = realloc(*p, (n ? n : 1) * sizeof *q);
    if (!q)
        return 0;
    *p = q;
    return 1;
}

/* One table appended; *all_feret cleared when it has no feret_min. */
static fc_status read_table(const char *path, sample *s, int *all_feret, fc_error *err)
{
    const fc_csv_column spec[4] = {{"area", 1, 0.0, 1},
                                   {"eq_diameter", 0, 0.0, 1},
                                   {"feret_min", 0, 0.0, 1},
                                   {"weight", 0, 0.0, 0}};
    double *c[4] = {NULL, NULL, NULL, NULL};
    size_t m = 0;
    fc_status st = fc_csv_read(path, 4, spec, NULL, c, &m, err);
    if (st != FC_OK)
        return st;
    if (!c[2])
        *all_feret = 0;
    const size_t n = s->n + m;
    if (!grow(&s->eq, n) || !grow(&s->feret, n) || !grow(&s->w, n)) {
        st = fc_error_set(err, FC_ENOMEM, "out of memory for %zu particles", n);
    } else {
        for (size_t i = 0; i < m; i++) {
            /* d = sqrt(4 A / pi) where the table has no eq_diameter */
            s->eq[s->n + i] = c[1] ? c[1][i] : sqrt(4 * c[0][i] / PI);
            s->feret[s->n + i] = c[2] ? c[2][i] : NAN;
            s->w[s->n + i] = c[3] ? c[3][i] : 1.0;
        }
        s->n = n;
    }
    for (int k = 0; k < 4; k++)
        free(c[k]);
    return st;
}

static cJSON *array(const double *v, size_t n)
{
    cJSON *a = cJSON_CreateArray();
    for (size_t i = 0; i < n; i++)
        cJSON_AddItemToArray(a, cJSON_CreateNumber(v[i]));
    return a;
}

/* One measure's Q0, Q2, Q3: D10, D50, D90 with their intervals, and its curves. */
static fc_status one_measure(cJSON *parent, const char *name, const double *x, const double *w,
                             size_t n, const fc_sizes_request *rq, fc_error *err)
{
    static const double P[3] = {0.1, 0.5, 0.9};
    static const char *const D[3] = {"D10", "D50", "D90"};
    static const int R[3] = {0, 2, 3};
    cJSON *m = cJSON_AddObjectToObject(parent, name);
    for (int k = 0; k < 3; k++) {
        double d[3], lo[3], hi[3], curve[CURVE_POINTS], p[CURVE_POINTS];
        fc_status st = fc_size_quantiles(n, x, w, R[k], 3, P, d, err);
        if (st == FC_OK)
            st = fc_size_quantiles_ci(n, x, w, R[k], 3, P, rq->bootstrap, rq->seed, rq->level, lo,
                                      hi, err);
        for (int j = 0; j < CURVE_POINTS; j++)
            p[j] = j / (double)(CURVE_POINTS - 1);
        if (st == FC_OK)
            st = fc_size_quantiles(n, x, w, R[k], CURVE_POINTS, p, curve, err);
        if (st != FC_OK)
            return st;
        char q[4] = {'Q', (char)('0' + R[k]), '\0', '\0'};
        cJSON *o = cJSON_AddObjectToObject(m, q);
        for (int j = 0; j < 3; j++) {
            cJSON_AddNumberToObject(o, D[j], d[j]);
            char key[16];
            snprintf(key, sizeof key, "%s_ci", D[j]);
            const double ci[2] = {lo[j], hi[j]};
            cJSON_AddItemToObject(o, key, array(ci, 2));
        }
        cJSON_AddItemToObject(o, "percentiles", array(curve, CURVE_POINTS));
    }
    return FC_OK;
}

/* The sieves' passing shares by number, area and volume, on measure x. */
static fc_status sieves(cJSON *root, const char *name, const double *x, const double *w, size_t n,
                        const fc_sizes_request *rq, fc_error *err)
{
    cJSON *s = cJSON_AddObjectToObject(root, "sieves");
    cJSON_AddStringToObject(s, "measure", name);
    cJSON_AddItemToObject(s, "apertures_mm", array(rq->sieves, rq->nsieves));
    static const int R[3] = {0, 2, 3};
    static const char *const K[3] = {"passing_Q0", "passing_Q2", "passing_Q3"};
    for (int k = 0; k < 3; k++) {
        double pass[FC_SIEVES_MAX];
        fc_status st = fc_size_passing(n, x, w, R[k], rq->nsieves, rq->sieves, pass, err);
        if (st != FC_OK)
            return st;
        cJSON_AddItemToObject(s, K[k], array(pass, rq->nsieves));
    }
    return FC_OK;
}

fc_status fc_sizes_json(const fc_sizes_request *rq, cJSON **out, fc_error *err)
{
    *out = NULL;
    sample s = {0, NULL, NULL, NULL};
    int all_feret = 1;
    fc_status st = FC_OK;
    for (int t = 0; st == FC_OK && t < rq->ntables; t++)
        st = read_table(rq->tables[t], &s, &all_feret, err);
    cJSON *root = cJSON_CreateObject();
    if (st == FC_OK) {
        cJSON_AddStringToObject(root, "unit", "mm");
        cJSON_AddNumberToObject(root, "n_particles", (double)s.n);
        cJSON_AddNumberToObject(root, "bootstrap", (double)rq->bootstrap);
        cJSON_AddNumberToObject(root, "level", rq->level);
        cJSON *ms = cJSON_AddObjectToObject(root, "measures");
        st = one_measure(ms, "eq_diameter", s.eq, s.w, s.n, rq, err);
        if (st == FC_OK && all_feret)
            st = one_measure(ms, "feret_min", s.feret, s.w, s.n, rq, err);
        if (st == FC_OK && rq->nsieves > 0)
            st = all_feret ? sieves(root, "feret_min", s.feret, s.w, s.n, rq, err)
                           : sieves(root, "eq_diameter", s.eq, s.w, s.n, rq, err);
    }
    sample_free(&s);
    if (st != FC_OK) {
        cJSON_Delete(root);
        return st;
    }
    *out = root;
    return FC_OK;
}

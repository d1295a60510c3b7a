/* feedcov: the report page's predictor. feedcov's own library (the empirical feed, eqs.
 * 20-30 of the paper, the capacity model), compiled to WebAssembly with emscripten and
 * embedded in report.html, so that the figures the page shows after an edit are those
 * `feedcov analyze --edits` computes. This file is the module's interface only: it does no
 * numerics of its own beyond what cmd_analyze.c does around the library (the areal density
 * from a sample mass, the capacity point at the optimum). GPL-3.0-or-later.
 *
 * The page owns the module's memory: it allocates the particle arrays with fcw_alloc,
 * frees them with fcw_free. One call at a time (the module has one message buffer). */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>

#include "feedcov/capacity.h"
#include "feedcov/fit.h"
#include <gsl/gsl_errno.h>

#include "feedcov/status.h"
#include "predictor.h"

/* The layout of fcw_figures' output. */
enum {
    FCW_FIGS = 0,               /* fc_fit_figures' FC_FIG_COUNT figures */
    FCW_DENSITY = FC_FIG_COUNT, /* the areal density used, kg/m^2 (0: none) */
    FCW_TOTAL_AREA,             /* the particles' total area, mm^2 */
    FCW_CAPACITY,               /* FC_CAP_COUNT figures at the optimum, NaN: none */
    FCW_OUT_COUNT = FCW_CAPACITY + FC_CAP_COUNT
};

static fc_error last;

double *fcw_alloc(size_t n)
{
    return malloc((n ? n : 1) * sizeof(double));
}

void fcw_free(void *p)
{
    free(p);
}

/* The message of the last failed call. */
const char *fcw_message(void)
{
    return last.msg;
}

size_t fcw_out_count(void)
{
    return FCW_OUT_COUNT;
}

size_t fcw_capacity_offset(void)
{
    return FCW_CAPACITY;
}

/* The summary.json key of capacity figure i (fc_capacity_key), or NULL. */
const char *fcw_capacity_key(int i)
{
    return i >= 0 && i < FC_CAP_COUNT ? fc_capacity_key((fc_capacity_figure)i) : NULL;
}

/* The figures of the n particles (area in mm^2, hull perimeter in mm, weight) as analyze
 * computes them for summary.json: fc_fit_figures with the default options, the point ones at
 * omega; the capacity at the optimum for a feeder of plane_rate m^2/s (<= 0: none), density
 * kg/m^2 (> 0), else sample mass kg over the particles' total area (> 0), and the sorter's
 * capacity (0: none). out: FCW_OUT_COUNT doubles. Returns an fc_status (message:
 * fcw_message). */
int fcw_figures(size_t n, const double *area, const double *perim, const double *weight,
                double omega, double plane_rate, double density, double mass, double sorter,
                double *out)
{
    gsl_set_error_handler_off(); /* the module is the program: as feedcov's main does */
    fc_fit_options fo;
    fc_fit_options_default(&fo);
    fc_status st = fc_fit_figures(n, area, perim, weight, &fo, omega, out + FCW_FIGS, &last);
    if (st != FC_OK)
        return st;
    /* cmd_analyze.c: the total measured area and the density from a sample mass */
    double total = 0;
    for (size_t i = 0; i < n; i++)
        total += area[i];
    double d = density > 0 ? density : mass > 0 ? mass / (total * 1e-6) : 0;
    out[FCW_DENSITY] = d;
    out[FCW_TOTAL_AREA] = total;
    /* cmd_analyze.c, capacity_at: the capacity at the optimum */
    fc_capacity_feeder feeder = {plane_rate, d > 0 ? d : 0.0, sorter > 0 ? sorter : 0.0};
    const double *q = out + FCW_FIGS;
    fc_capacity_point pt = {q[FC_FIG_OMEGA_OPT], q[FC_FIG_FREE_MAX],   q[FC_FIG_STICK_OPT],
                            q[FC_FIG_NFREE_OPT], q[FC_FIG_NSTICK_OPT], q[FC_FIG_MEAN_AREA]};
    for (int w = 0; w < FC_CAP_COUNT; w++)
        out[FCW_CAPACITY + w] =
            plane_rate > 0 && fc_capacity_applies(&feeder, (fc_capacity_figure)w)
                ? fc_capacity_value(&feeder, &pt, (fc_capacity_figure)w)
                : NAN;
    return FC_OK;
}

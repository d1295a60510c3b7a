/* libFuzzer harness: the mixture table (feedcov predict --mixture, feedcov simulate
 * --mixture: columns k, area, perimeter), then the predictor on what it accepts, the
 * per-type outputs, and the ellipse polygons feedcov simulate makes of the first types.
 * Aborts on a broken invariant. GPL-3.0-or-later. */
#define _GNU_SOURCE
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "feedcov/feed.h"
#include "feedcov/io.h"
#include "feedcov/predict.h"
#include "feedcov/simulate.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* a and b agree to rel relative (or both are below tiny). */
static int close_to(double a, double b, double rel)
{
    return fabs(a - b) <= rel * fmax(fabs(a), fabs(b)) + 1e-300;
}

static void check_feed(const fc_feed *f, size_t n, const double *area, const double *perim)
{
    fc_prediction p;
    fc_error err;
    if (fc_predict(f, NULL, &p, &err) != FC_OK)
        return;
    if (!isfinite(p.omega_opt) || !(p.omega_opt > 0) || !(p.rho_free_max >= 0) ||
        !(p.rho_free_max <= p.rho_stick_max * (1 + 1e-12)) || !(p.rho_stick_max <= 1 + 1e-12))
        abort(); /* a prediction that breaks its invariants is a bug */
    /* the per-type values sum to the totals (predict.h) */
    double *pf = malloc(n * sizeof *pf), *ps = malloc(n * sizeof *ps), *pn = malloc(n * sizeof *pn);
    if (pf && ps && pn && fc_predict_types_at(f, p.omega_opt, pf, ps, pn, &err) == FC_OK) {
        double sf = 0, ss = 0, sn = 0;
        for (size_t i = 0; i < n; i++) {
            if (!(pf[i] >= 0) || !(ps[i] >= 0) || !(pn[i] >= 0))
                abort();
            sf += pf[i];
            ss += ps[i];
            sn += pn[i];
        }
        if (!close_to(sf, p.rho_free_max, 1e-9) || !close_to(ss, p.at_opt.rho_stick, 1e-9) ||
            !close_to(sn, p.at_opt.n_free, 1e-9))
            abort();
    }
    free(pf);
    free(ps);
    free(pn);
    /* feedcov simulate --mixture: each type as the ellipse polygon of its area and shape
     * factor, whose own area must be that area */
    for (size_t i = 0; i < n && i < 4; i++) {
        double s = perim[i] / sqrt(4.0 * M_PI * area[i]);
        fc_shape *sh;
        if (fc_shape_matched(area[i], s, 16, &sh, &err) != FC_OK)
            continue;
        if (!close_to(fc_shape_area(sh), area[i], 1e-9) || !(fc_shape_radius(sh) > 0))
            abort();
        fc_shape_free(sh);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int once;
    if (!once) {
        gsl_set_error_handler_off();
        once = 1;
    }
    if (size == 0)
        return 0;
    FILE *fp = fmemopen((void *)data, size, "rb");
    if (!fp)
        return 0;
    /* the specification of cmd_predict.c and cmd_simulate.c */
    fc_csv_column spec[3] = {{"k", 1, 0.0, 0}, {"area", 1, 0.0, 1}, {"perimeter", 1, 0.0, 1}};
    double *col[3];
    size_t n;
    fc_error err;
    fc_csv_options opt;
    fc_csv_options_default(&opt);
    opt.max_rows = 10000;
    opt.max_line = 1 << 16;
    fc_status st = fc_csv_read_stream(fp, "fuzz", 3, spec, &opt, col, &n, &err);
    fclose(fp);
    if (st != FC_OK)
        return 0;
    if (memchr(data, 0, size))
        abort(); /* a NUL byte anywhere must refuse the table (it would hide text) */
    fc_feed *f;
    if (fc_feed_mixture(n, col[0], col[1], col[2], NULL, &f, &err) == FC_OK) {
        if (fc_feed_ntypes(f) != n)
            abort();
        check_feed(f, n, col[1], col[2]);
        fc_feed_free(f);
    }
    for (int i = 0; i < 3; i++)
        free(col[i]);
    return 0;
}

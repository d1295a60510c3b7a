/* libFuzzer harness: the particle-table reader, then the predictor on what it accepts.
 * GPL-3.0-or-later. */
#define _POSIX_C_SOURCE 200809L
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

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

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
    fc_csv_column spec[3] = {
        {"area", 1, 0.0, 1}, {"hull_perimeter", 1, 0.0, 1}, {"weight", 0, 0.0, 0}};
    double *col[3];
    size_t n;
    fc_error err;
    fc_csv_options opt;
    fc_csv_options_default(&opt);
    opt.max_rows = 100000;
    opt.max_line = 1 << 16;
    fc_status st = fc_csv_read_stream(fp, "fuzz", 3, spec, &opt, col, &n, &err);
    fclose(fp);
    if (st != FC_OK)
        return 0;
    if (memchr(data, 0, size))
        abort(); /* a NUL byte anywhere must refuse the table (it would hide text) */
    fc_feed *f;
    if (fc_feed_empirical(n, col[0], col[1], col[2], NULL, &f, &err) == FC_OK) {
        fc_prediction p;
        if (fc_predict(f, NULL, &p, &err) == FC_OK &&
            (!isfinite(p.omega_opt) || !(p.rho_free_max >= 0) ||
             !(p.rho_free_max <= p.rho_stick_max * (1 + 1e-12))))
            abort(); /* a prediction that breaks its invariants is a bug */
        fc_feed_free(f);
    }
    for (int i = 0; i < 3; i++)
        free(col[i]);
    return 0;
}

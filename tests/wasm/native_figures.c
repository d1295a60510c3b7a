/* feedcov test: the report page's predictor interface (src/wasm/predictor.c) compiled
 * natively against the library: fcw_figures of one particle table, every output as %.17g on
 * its own line, for tests/wasm/figures.mjs to compare the WebAssembly build with, bit for bit.
 * Usage: native_figures TABLE.csv OMEGA PLANE_RATE MASS SORTER. GPL-3.0-or-later. */
#include <stdio.h>
#include <stdlib.h>

#include <gsl/gsl_errno.h>

#include "feedcov/io.h"
#include "predictor.h"

int main(int argc, char **argv)
{
    if (argc != 6) {
        fputs("usage: native_figures TABLE.csv OMEGA PLANE_RATE MASS SORTER\n", stderr);
        return 2;
    }
    gsl_set_error_handler_off();
    fc_csv_column spec[3] = {
        {"area", 1, 0.0, 1}, {"hull_perimeter", 1, 0.0, 1}, {"weight", 0, 0.0, 0}};
    double *c[3];
    size_t n;
    fc_error err = {{0}};
    if (fc_csv_read(argv[1], 3, spec, NULL, c, &n, &err) != FC_OK) {
        fprintf(stderr, "native_figures: %s\n", err.msg);
        return 1;
    }
    double *w = c[2];
    if (!w) {
        w = malloc(n * sizeof *w);
        for (size_t i = 0; w && i < n; i++)
            w[i] = 1.0;
    }
    size_t m = fcw_out_count();
    double *out = malloc(m * sizeof *out);
    int st = w && out ? fcw_figures(n, c[0], c[1], w, atof(argv[2]), atof(argv[3]), 0,
                                    atof(argv[4]), atof(argv[5]), out)
                      : FC_ENOMEM;
    if (st != FC_OK)
        fprintf(stderr, "native_figures: %s\n", fcw_message());
    for (size_t i = 0; st == FC_OK && i < m; i++)
        printf("%.17g\n", out[i]);
    if (w != c[2])
        free(w);
    free(c[0]);
    free(c[1]);
    free(c[2]);
    free(out);
    return st == FC_OK ? 0 : 1;
}

/* feedcov: the interface of the report page's predictor (predictor.c), compiled to
 * WebAssembly for the page and natively for its test (tests/wasm). GPL-3.0-or-later. */
#ifndef FEEDCOV_WASM_PREDICTOR_H
#define FEEDCOV_WASM_PREDICTOR_H

#include <stddef.h>

double *fcw_alloc(size_t n);
void fcw_free(void *p);
const char *fcw_message(void);
size_t fcw_out_count(void);
size_t fcw_capacity_offset(void);
const char *fcw_capacity_key(int i);
int fcw_figures(size_t n, const double *area, const double *perim, const double *weight,
                double omega, double plane_rate, double density, double mass, double sorter,
                double *out);

#endif

/* feedcov report: what the build embeds in the report library for the review of report.html
 * (src/wasm/blob.cmake): feedcov's predictor compiled to WebAssembly (length 0 when the
 * build had no emscripten) and the page's script. Read-only. GPL-3.0-or-later. */
#ifndef FEEDCOV_REPORT_WASM_H
#define FEEDCOV_REPORT_WASM_H

#include <stddef.h>

extern const unsigned char fc_report_wasm[];
extern const size_t fc_report_wasm_len;
extern const unsigned char fc_report_review_js[];
extern const size_t fc_report_review_js_len;

#endif

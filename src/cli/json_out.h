/* feedcov command line: the JSON of fits and predictions, shared by fit and analyze.
 * GPL-3.0-or-later. */
#ifndef FEEDCOV_JSON_OUT_H
#define FEEDCOV_JSON_OUT_H

#include <cjson/cJSON.h>

#include "feedcov/fit.h"

/* [v[0], v[1]]. */
cJSON *fc_json_pair(const double v[2]);

/* {"of": of (left out when NULL), "mu", "sigma", "mu_ci", "sigma_ci", "ks", "ks_p", "ad",
 * "ad_p"} of a lognormal fit. */
cJSON *fc_json_lognormal_fit(const fc_lognormal_fit *f, const char *of);

/* {"omega_opt", "rho_free_max", "rho_stick_max"}. */
cJSON *fc_json_prediction(const fc_fit_prediction *p);

#endif

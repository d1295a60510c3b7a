/* feedcov command line: the JSON of fits and predictions (json_out.h). GPL-3.0-or-later. */
#include "json_out.h"

cJSON *fc_json_pair(const double v[2])
{
    return cJSON_CreateDoubleArray(v, 2);
}

cJSON *fc_json_lognormal_fit(const fc_lognormal_fit *f, const char *of)
{
    cJSON *o = cJSON_CreateObject();
    if (of)
        cJSON_AddStringToObject(o, "of", of);
    cJSON_AddNumberToObject(o, "mu", f->mu);
    cJSON_AddNumberToObject(o, "sigma", f->sigma);
    cJSON_AddItemToObject(o, "mu_ci", fc_json_pair(f->mu_ci));
    cJSON_AddItemToObject(o, "sigma_ci", fc_json_pair(f->sigma_ci));
    cJSON_AddNumberToObject(o, "ks", f->ks);
    cJSON_AddNumberToObject(o, "ks_p", f->ks_p);
    cJSON_AddNumberToObject(o, "ad", f->ad);
    cJSON_AddNumberToObject(o, "ad_p", f->ad_p);
    cJSON_AddNumberToObject(o, "ks_resamples", (double)f->ks_resamples);
    cJSON_AddNumberToObject(o, "ad_resamples", (double)f->ad_resamples);
    return o;
}

cJSON *fc_json_prediction(const fc_fit_prediction *p)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "omega_opt", p->omega_opt);
    cJSON_AddNumberToObject(o, "rho_free_max", p->rho_free_max);
    cJSON_AddNumberToObject(o, "rho_stick_max", p->rho_stick_max);
    return o;
}

/* feedcov: the belt monitor, the belt against its feed (include/feedcov/belt.h).
 * GPL-3.0-or-later. */
#include <math.h>

#include "feedcov/belt.h"
#include "feedcov/predict.h"

fc_status fc_belt_advise(const fc_feed *feed, double omega, double rho_free_observed,
                         const fc_capacity_feeder *feeder, fc_belt_advice *out, fc_error *err)
{
    if (!feed || !out)
        return fc_error_set(err, FC_EINVAL, "fc_belt_advise: NULL argument");
    if (!(omega > 0) || !isfinite(omega))
        return fc_error_set(err, FC_EINVAL, "belt: omega %g is not finite and > 0", omega);
    if (!(rho_free_observed >= 0) || !isfinite(rho_free_observed))
        return fc_error_set(err, FC_EINVAL, "belt: observed rho_free %g is not >= 0",
                            rho_free_observed);
    if (feeder) {
        fc_status st = fc_capacity_feeder_check(feeder, err);
        if (st != FC_OK)
            return st;
    }
    fc_point now;
    fc_status st = fc_predict_at(feed, omega, &now, err); /* eqs. 21, 28 */
    if (st != FC_OK)
        return st;
    fc_prediction best;
    st = fc_predict(feed, NULL, &best, err); /* omega_opt, rho_free_max (eq. 23) */
    if (st != FC_OK)
        return st;
    fc_belt_advice a;
    a.omega = omega;
    a.rho_free_observed = rho_free_observed;
    a.rho_free_predicted = now.rho_free;
    a.n_free_predicted = now.n_free;
    a.omega_opt = best.omega_opt;
    a.rho_free_max = best.rho_free_max;
    /* at a fixed belt speed omega is proportional to the feed rate */
    a.feed_change = best.omega_opt / omega - 1;
    a.rho_free_gain = now.rho_free > 0 ? best.rho_free_max / now.rho_free - 1 : INFINITY;
    a.free_per_s_now = a.free_per_s_opt = NAN;
    if (feeder && fc_feed_get_kind(feed) != FC_FEED_IDENTICAL) {
        const double abar = fc_feed_mean_area(feed);
        fc_capacity_point pn = {omega, now.rho_free, now.rho_stick, now.n_free, now.n_stick, abar};
        fc_capacity_point po = {best.omega_opt,     best.at_opt.rho_free, best.at_opt.rho_stick,
                                best.at_opt.n_free, best.at_opt.n_stick,  abar};
        a.free_per_s_now = fc_capacity_value(feeder, &pn, FC_CAP_FREE_PARTICLES);
        a.free_per_s_opt = fc_capacity_value(feeder, &po, FC_CAP_FREE_PARTICLES);
    }
    *out = a;
    return FC_OK;
}

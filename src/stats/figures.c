/* feedcov: the figures of a sample (fc_fit_figures, fit.h): the optimum of eqs. 21 and 28,
 * the point at a given omega and the mean area, from the empirical feed of the particles.
 * The one implementation analyze's report, its bootstrap (bootstrap.c) and the report
 * page's WebAssembly predictor (src/wasm) compute them with. GPL-3.0-or-later. */
#include "feedcov/feed.h"
#include "feedcov/predict.h"

#include "stats_impl.h"

fc_status fc_feed_figures(const fc_feed *f, const fc_fit_options *opt, double omega, double *q,
                          fc_error *err)
{
    fc_prediction p;
    fc_point at = {0};
    fc_status st = fc_predict(f, &opt->predict, &p, err);
    if (st == FC_OK)
        st = fc_predict_at(f, omega, &at, err);
    if (st != FC_OK)
        return st;
    q[FC_FIG_OMEGA_OPT] = p.omega_opt;
    q[FC_FIG_FREE_MAX] = p.rho_free_max;
    q[FC_FIG_STICK_MAX] = p.rho_stick_max;
    q[FC_FIG_STICK_OPT] = p.at_opt.rho_stick;
    q[FC_FIG_NFREE_OPT] = p.at_opt.n_free;
    q[FC_FIG_NSTICK_OPT] = p.at_opt.n_stick;
    q[FC_FIG_FREE_W] = at.rho_free;
    q[FC_FIG_STICK_W] = at.rho_stick;
    q[FC_FIG_NFREE_W] = at.n_free;
    q[FC_FIG_NSTICK_W] = at.n_stick;
    q[FC_FIG_MEAN_AREA] = fc_feed_mean_area(f);
    return FC_OK;
}

fc_status fc_fit_figures(size_t n, const double *area, const double *hull_perimeter,
                         const double *weight, const fc_fit_options *opt_in, double omega,
                         double fig[FC_FIG_COUNT], fc_error *err)
{
    fc_fit_options opt;
    fc_status st = fc_fit_options_take(opt_in, &opt, err);
    if (st != FC_OK)
        return st;
    if (!fig)
        return fc_error_set(err, FC_EINVAL, "fc_fit_figures: NULL argument");
    fc_feed *f = NULL;
    st = fc_feed_empirical(n, area, hull_perimeter, weight, &opt.feed, &f, err);
    if (st == FC_OK)
        st = fc_feed_figures(f, &opt, omega, fig, err);
    fc_feed_free(f);
    return st;
}

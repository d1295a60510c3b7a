/* feedcov: the fit options: their defaults, their check, and a caller's options taken by
 * their size (fit.h; stats_impl.h). In a file of their own so that the figures
 * (figures.c) build without the fits, also into the page's WebAssembly predictor.
 * GPL-3.0-or-later. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "stats_impl.h"

void fc_fit_options_default(fc_fit_options *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->size = sizeof *opt;
    opt->level = 0.95;
    opt->gof_resamples = 999;
    opt->bootstrap = 200;
    opt->seed = 1;
    opt->precision = 0.01;
    opt->copula_nodes = 48;
    fc_feed_options_default(&opt->feed);
    fc_predict_options_default(&opt->predict);
    opt->gof_stop = 20;
    opt->threads = 1;
}

static fc_status check_options(const fc_fit_options *o, fc_error *err)
{
    if (!(o->level > 0.0 && o->level < 1.0))
        return fc_error_set(err, FC_EINVAL, "confidence level %g is invalid: it must be in (0, 1)",
                            o->level);
    if (!(o->precision > 0.0 && isfinite(o->precision)))
        return fc_error_set(err, FC_EINVAL, "precision %g is invalid: it must be > 0",
                            o->precision);
    if (o->copula_nodes < 2 || o->copula_nodes > 200)
        return fc_error_set(err, FC_EINVAL, "%zu copula nodes: give 2 to 200", o->copula_nodes);
    if (o->threads < 1 || o->threads > 1024)
        return fc_error_set(err, FC_EINVAL, "threads = %u is invalid: give 1 to 1024", o->threads);
    return FC_OK;
}

fc_status fc_fit_options_take(const fc_fit_options *opt, fc_fit_options *o, fc_error *err)
{
    fc_fit_options_default(o);
    if (opt) {
        /* the first layout with a size ends with threads; later ones may add fields */
        const size_t least = offsetof(fc_fit_options, threads) + sizeof(unsigned);
        if (opt->size < least || opt->size > ((size_t)1 << 16))
            return fc_error_set(err, FC_EINVAL,
                                "fc_fit_options.size %zu is not a size this library knows (fill "
                                "the options with fc_fit_options_default)",
                                opt->size);
        memcpy(o, opt, opt->size < sizeof *o ? opt->size : sizeof *o);
        o->size = sizeof *o;
    }
    return check_options(o, err);
}

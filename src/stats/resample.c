/* feedcov: random streams and the bootstrap's particle resampler
 * (include/feedcov/resample.h). GPL-3.0-or-later. */
#include "feedcov/resample.h"

#include <stdlib.h>

#include "stats_impl.h"

fc_status fc_stream_new(unsigned long seed, fc_stream **out, fc_error *err)
{
    /* allocated here, not by gsl_rng_alloc, which reports a failed malloc through the
     * GSL error handler */
    *out = NULL;
    fc_stream *s = malloc(sizeof *s);
    if (!s)
        return fc_error_set(err, FC_ENOMEM, "out of memory for a random stream");
    s->rng.type = gsl_rng_mt19937;
    s->rng.state = calloc(1, s->rng.type->size);
    if (!s->rng.state) {
        free(s);
        return fc_error_set(err, FC_ENOMEM, "out of memory for a random stream");
    }
    gsl_rng_set(&s->rng, seed);
    *out = s;
    return FC_OK;
}

void fc_stream_free(fc_stream *s)
{
    if (!s)
        return;
    free(s->rng.state);
    free(s);
}

fc_status fc_resample_rng(gsl_rng *rng, size_t n, const double *area, const double *perim,
                          const double *weight, double *ra, double *rp, double *rw, fc_error *err)
{
    if ((double)n > FC_STREAM_MAX_N)
        return fc_error_set(err, FC_ELIMIT, "bootstrap: %zu particles: at most 2^32", n);
    for (int tries = 0; tries <= 1000; tries++) {
        double sw = 0;
        for (size_t i = 0; i < n; i++) {
            size_t j = (size_t)gsl_rng_uniform_int(rng, (unsigned long)n);
            ra[i] = area[j];
            rp[i] = perim[j];
            if (rw) {
                rw[i] = weight[j];
                sw += rw[i];
            }
        }
        if (!rw || sw > 0.0)
            return FC_OK;
    }
    return fc_error_set(err, FC_ENUMERIC,
                        "bootstrap: resamples keep drawing only particles of weight 0");
}

fc_status fc_resample(fc_stream *stream, size_t n, const double *area, const double *perim,
                      const double *weight, double *ra, double *rp, double *rw, fc_error *err)
{
    if (n < 1 || (weight && !rw))
        return fc_error_set(err, FC_EINVAL, "resample: %zu particles%s", n,
                            n < 1 ? "" : ", weights but no array for them");
    return fc_resample_rng(&stream->rng, n, area, perim, weight, ra, rp, weight ? rw : NULL, err);
}

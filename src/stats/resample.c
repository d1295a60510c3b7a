/* feedcov: random streams and the bootstrap's particle resampler
 * (include/feedcov/resample.h), and the module's per-resample streams (stats_impl.h).
 * GPL-3.0-or-later. */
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

static fc_status resample_rng(gsl_rng *rng, size_t n, const double *area, const double *perim,
                              const double *weight, double *ra, double *rp, double *rw,
                              fc_error *err)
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
    return resample_rng(&stream->rng, n, area, perim, weight, ra, rp, weight ? rw : NULL, err);
}

/* ---- per-resample streams ----------------------------------------------------------- */

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static void xo_set(void *state, unsigned long seed)
{
    uint64_t x = seed;
    fc_xoshiro *r = state;
    for (int i = 0; i < 4; i++)
        r->s[i] = splitmix64(&x);
}

static unsigned long xo_get(void *state)
{
    return (unsigned long)(fc_xoshiro_next(state) >> 32);
}

static double xo_get_double(void *state)
{
    return (double)(fc_xoshiro_next(state) >> 11) * 0x1.0p-53;
}

/* xoshiro256** (Blackman & Vigna 2018) as a GSL generator of 32-bit outputs. */
static const gsl_rng_type xoshiro_type = {
    "feedcov-xoshiro256**", 0xFFFFFFFFul, 0, sizeof(fc_xoshiro), xo_set, xo_get, xo_get_double};

gsl_rng *fc_task_rng_alloc(void)
{
    /* not gsl_rng_alloc, which reports a failed malloc through the GSL error handler */
    gsl_rng *r = malloc(sizeof *r);
    if (!r)
        return NULL;
    r->type = &xoshiro_type;
    r->state = calloc(1, sizeof(fc_xoshiro));
    if (!r->state) {
        free(r);
        return NULL;
    }
    return r;
}

void fc_task_rng_seed(gsl_rng *r, unsigned long seed, unsigned long stream, uint64_t index)
{
    /* three splitmix64 steps mix the seed, the stream and the index into the state */
    uint64_t x = (uint64_t)seed;
    uint64_t h = splitmix64(&x);
    x = h ^ ((uint64_t)stream * 0xD1B54A32D192ED03ull + 0x2545F4914F6CDD1Dull);
    h = splitmix64(&x);
    x = h ^ (index * 0x9FB21C651E98DF25ull + 0x5851F42D4C957F2Dull);
    fc_xoshiro *s = r->state;
    for (int i = 0; i < 4; i++)
        s->s[i] = splitmix64(&x);
}

fc_status fc_boot_counts(gsl_rng *r, unsigned long seed, size_t index, size_t n,
                         const double *weight, uint32_t *count, fc_error *err)
{
    if ((double)n > FC_STREAM_MAX_N - 1.0)
        return fc_error_set(err, FC_ELIMIT, "bootstrap: %zu particles: fewer than 2^32", n);
    fc_task_rng_seed(r, seed, 3, index);
    for (int tries = 0; tries <= 1000; tries++) {
        for (size_t j = 0; j < n; j++)
            count[j] = 0;
        int any = !weight;
        for (size_t i = 0; i < n; i++) {
            size_t j = fc_task_uniform_index(r, n);
            count[j]++;
            any = any || weight[j] > 0.0;
        }
        if (any)
            return FC_OK;
    }
    return fc_error_set(err, FC_ENUMERIC,
                        "bootstrap: resamples keep drawing only particles of weight 0");
}

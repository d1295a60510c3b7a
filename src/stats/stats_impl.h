/* feedcov: what the statistics module's files share (not installed). GPL-3.0-or-later. */
#ifndef FEEDCOV_STATS_IMPL_H
#define FEEDCOV_STATS_IMPL_H

#include <stddef.h>
#include <stdint.h>

#include <gsl/gsl_rng.h>

#include "feedcov/fit.h"
#include "feedcov/resample.h"

struct fc_stream {
    gsl_rng rng;
};

/* The most items a draw from an MT19937 stream can index: gsl_rng_uniform_int (and
 * gsl_ran_shuffle through it) calls the GSL error handler for more. */
#define FC_STREAM_MAX_N 4294967296.0

/* ---- one random stream per resample (resample.c) -------------------------------------
 * Resample b of task stream s under seed S draws from its own xoshiro256** generator,
 * seeded by splitmix64 from (S, s, b) as the simulator seeds its replicas, so that a
 * resample's numbers depend on nothing but (S, s, b): not on the thread that draws it nor
 * on the order of the resamples. The generator is a gsl_rng of a type of the module's own
 * (32-bit outputs, the upper half of each 64-bit one), so GSL's samplers take it. */
typedef struct fc_xoshiro {
    uint64_t s[4];
} fc_xoshiro;

/* A generator of that type (malloc'd; gsl_rng_free frees it), or NULL. */
gsl_rng *fc_task_rng_alloc(void);

/* Reseeds r (from fc_task_rng_alloc) for resample `index` of `stream` under `seed`. */
void fc_task_rng_seed(gsl_rng *r, unsigned long seed, unsigned long stream, uint64_t index);

static inline uint64_t fc_xoshiro_next(fc_xoshiro *x)
{
    uint64_t *s = x->s;
    uint64_t r = s[1] * 5;
    r = ((r << 7) | (r >> 57)) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = (s[3] << 45) | (s[3] >> 19);
    return r;
}

/* Uniform on (0, 1): (k + 1/2) / 2^52 for 52 random bits k, exact, never 0 or 1, so that
 * -log of it is a standard exponential > 0 (the sorted normals' partial sums increase). */
static inline double fc_task_u01_open(gsl_rng *r)
{
    return ((double)(fc_xoshiro_next((fc_xoshiro *)r->state) >> 12) + 0.5) * 0x1.0p-52;
}

/* Uniform integer in [0, n), n <= 2^32, without bias (Lemire's multiply-and-reject). */
static inline size_t fc_task_uniform_index(gsl_rng *r, uint64_t n)
{
    fc_xoshiro *x = (fc_xoshiro *)r->state;
    uint64_t m = (fc_xoshiro_next(x) >> 32) * n;
    if ((uint32_t)m < n) {
        uint32_t t = (uint32_t)((UINT64_C(0x100000000) - n) % n);
        while ((uint32_t)m < t)
            m = (fc_xoshiro_next(x) >> 32) * n;
    }
    return (size_t)(m >> 32);
}

/* Resample `index` of the bootstrap (stream 3) as multiplicities: count[j] the times
 * particle j of n was drawn (n uniform draws with replacement from that resample's own
 * stream), drawn again while every particle drawn has weight 0 (weight NULL: equal
 * weights), at most 1000 times: then FC_ENUMERIC. */
fc_status fc_boot_counts(gsl_rng *r, unsigned long seed, size_t index, size_t n,
                         const double *weight, uint32_t *count, fc_error *err);

/* ---- the figures of a feed (figures.c) ------------------------------------------------ */

/* q[0..FC_FIG_COUNT) of feed f (fc_fit_figures), the point ones at omega. */
fc_status fc_feed_figures(const fc_feed *f, const fc_fit_options *opt, double omega, double *q,
                          fc_error *err);

/* ---- fit options (fit_options.c) ---------------------------------------------------------------
 */

/* *o from the caller's opt (NULL: the defaults): the fields its size covers, the defaults
 * for the rest; FC_EINVAL for a size this library does not know, or a bad value. */
fc_status fc_fit_options_take(const fc_fit_options *opt, fc_fit_options *o, fc_error *err);

/* ---- tasks on threads (parallel.c) ----------------------------------------------------- */

/* Task i of 0..n-1 on worker w (0 <= w < threads; each worker runs one task at a time,
 * so per-worker scratch indexed by w needs no lock). */
typedef fc_status (*fc_task_fn)(void *ctx, unsigned worker, size_t task, fc_error *err);

/* Called, under the runner's lock and in any order, when task i has finished: returns the
 * number of tasks still wanted (n, or fewer when the results so far decide the answer:
 * tasks from that index on are no longer started). NULL: all n are wanted. */
typedef size_t (*fc_task_done_fn)(void *ctx, size_t task);

/* Runs the tasks 0..n-1 on up to `threads` threads (the calling thread among them),
 * started in increasing order. Whatever the thread count, each task runs the same
 * computation, so a caller whose tasks depend only on their index and whose done function
 * looks at the tasks in index order gets the same results for any thread count. The first
 * failing task (lowest index) decides the status and the message. Threads that cannot be
 * started leave their share to the others. */
fc_status fc_tasks_run(size_t n, unsigned threads, fc_task_fn run, fc_task_done_fn done, void *ctx,
                       fc_error *err);

/* Thread CPU time in seconds (CLOCK_THREAD_CPUTIME_ID), for the bootstrap's record. */
double fc_thread_seconds(void);

/* ---- goodness of fit (gof.c) ------------------------------------------------------------ */

/* Weighted moments of y (w NULL: equal weights): sum w, n_eff = (sum w)^2 / sum w^2, the
 * mean and the maximum-likelihood variance sum w (y - mean)^2 / sum w. */
typedef struct fc_wmoments {
    double sw, neff, mean, var;
} fc_wmoments;
fc_wmoments fc_moments(size_t n, const double *y, const double *w);

/* A standardised value and its weight (the weights sum to 1). */
typedef struct fc_zw {
    double z, w;
} fc_zw;

/* KS distance and AD statistic of the normal fit to the n logarithms y (weights w, NULL:
 * equal; sw their sum): moments into *m, the standardised values into work (n entries),
 * sorted unless `sorted` says y is in increasing order already, and their statistics
 * against the standard normal. */
void fc_gof_fit_logs(size_t n, const double *y, const double *w, double sw, fc_zw *work,
                     fc_wmoments *m, double *ks, double *ad, int sorted);

/* The parametric-bootstrap p-values of out->ks and out->ad (see fit.h), on opt->threads
 * threads with sequential stopping after opt->gof_stop exceedances; sets ks_p, ad_p,
 * ks_resamples, ad_resamples. */
fc_status fc_gof_pvalues(size_t n, const double *w, double sw, const fc_fit_options *opt,
                         unsigned long stream, fc_lognormal_fit *out, fc_error *err);

/* ---- the bootstrap of the prediction (bootstrap.c) -------------------------------------- */

/* Percentile interval of v[0..b) at level (sorts v). */
void fc_percentile_ci(double *v, size_t b, double level, double ci[2]);

/* Fills out->resamples, the intervals, steps and sample size of fc_fit_sample from
 * opt->bootstrap resamples; out->n and out->empirical are set. */
fc_status fc_fit_bootstrap_prediction(size_t n, const double *area, const double *perim,
                                      const double *weight, const fc_fit_options *opt,
                                      fc_fit_result *out, fc_error *err);

#endif

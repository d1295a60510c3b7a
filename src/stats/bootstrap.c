/* feedcov: the bootstrap of the empirical prediction: its intervals, their record as the
 * resamples grow, and the pointwise band of the curves (fit.h). Resample b is drawn from
 * its own stream (stats_impl.h) as multiplicities of the original particles, so the
 * resamples run on any number of threads with the same results. Also the bootstrap of every
 * figure of a sample (fc_fit_bootstrap_figures, for analyze and compare) from the same
 * resamples. GPL-3.0-or-later. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include "stats_impl.h"

void fc_percentile_ci(double *v, size_t b, double level, double ci[2])
{
    gsl_sort(v, 1, b);
    double a = 1.0 - level;
    ci[0] = gsl_stats_quantile_from_sorted_data(v, 1, b, a / 2.0);
    ci[1] = gsl_stats_quantile_from_sorted_data(v, 1, b, 1.0 - a / 2.0);
}

/* What a worker needs for one resample. */
typedef struct boot_scratch {
    gsl_rng *rng;
    uint32_t *count;
    double *ra, *rp, *rk;
} boot_scratch;

typedef struct boot_ctx {
    size_t n;
    const double *area, *perim, *weight;
    double wscale; /* weights times this (a power of 2) keep count * w <= 1e300 */
    const fc_fit_options *opt;
    boot_scratch *ws;
    unsigned nt;
    /* fc_fit_sample: the three outputs and the CPU time of each resample */
    double *bo, *bf, *bs, *secs;
    /* fc_fit_bootstrap_curves: m points, values [j * B + b] */
    size_t B, m;
    const double *omega;
    fc_point *pt; /* m per worker */
    double *vf, *vs;
    /* fc_fit_bootstrap_figures: the figures at omega_w, [b * FC_FIG_COUNT + k] */
    double omega_w;
    double *figs;
} boot_ctx;

static void scratch_free(boot_ctx *c)
{
    for (unsigned t = 0; c->ws && t < c->nt; t++) {
        gsl_rng_free(c->ws[t].rng);
        free(c->ws[t].count);
        free(c->ws[t].ra);
        free(c->ws[t].rp);
        free(c->ws[t].rk);
    }
    free(c->ws);
    free(c->pt);
    c->ws = NULL;
    c->pt = NULL;
}

static int scratch_alloc(boot_ctx *c, unsigned threads, size_t tasks)
{
    c->nt = threads < tasks ? threads : (unsigned)tasks;
    if (c->nt < 1)
        c->nt = 1;
    c->ws = calloc(c->nt, sizeof *c->ws);
    if (!c->ws)
        return 0;
    size_t n = c->n;
    for (unsigned t = 0; t < c->nt; t++) {
        boot_scratch *s = &c->ws[t];
        s->rng = fc_task_rng_alloc();
        s->count = malloc(n * sizeof *s->count);
        s->ra = malloc(n * sizeof *s->ra);
        s->rp = malloc(n * sizeof *s->rp);
        s->rk = malloc(n * sizeof *s->rk);
        if (!s->rng || !s->count || !s->ra || !s->rp || !s->rk)
            return 0;
    }
    if (c->m) {
        c->pt = malloc(c->nt * c->m * sizeof *c->pt);
        if (!c->pt)
            return 0;
    }
    double wmax = 0;
    for (size_t i = 0; c->weight && i < n; i++)
        wmax = fmax(wmax, c->weight[i]);
    c->wscale = wmax > 1e290 ? 0x1.0p-40 : 1.0;
    return 1;
}

/* The feed of resample b: the particles drawn, each weighted by the times it was drawn
 * (times its own weight), the same feed as the resample's copies of the particles. */
static fc_status resample_feed(boot_ctx *c, unsigned worker, size_t b, fc_feed **feed,
                               fc_error *err)
{
    boot_scratch *s = &c->ws[worker];
    fc_status st = fc_boot_counts(s->rng, c->opt->seed, b, c->n, c->weight, s->count, err);
    if (st != FC_OK)
        return st;
    size_t k = 0;
    for (size_t j = 0; j < c->n; j++) {
        if (!s->count[j])
            continue;
        s->ra[k] = c->area[j];
        s->rp[k] = c->perim[j];
        s->rk[k] = (double)s->count[j] * (c->weight ? c->weight[j] * c->wscale : 1.0);
        k++;
    }
    return fc_feed_empirical(k, s->ra, s->rp, s->rk, &c->opt->feed, feed, err);
}

static fc_status predict_task(void *vctx, unsigned worker, size_t b, fc_error *err)
{
    boot_ctx *c = vctx;
    double t0 = fc_thread_seconds();
    fc_feed *feed = NULL;
    fc_status st = resample_feed(c, worker, b, &feed, err);
    fc_prediction pr;
    if (st == FC_OK)
        st = fc_predict(feed, &c->opt->predict, &pr, err);
    fc_feed_free(feed);
    if (st != FC_OK)
        return st;
    c->bo[b] = pr.omega_opt;
    c->bf[b] = pr.rho_free_max;
    c->bs[b] = pr.rho_stick_max;
    c->secs[b] = fc_thread_seconds() - t0;
    return FC_OK;
}

static double rel_half(const double ci[2], double est)
{
    return est != 0.0 ? 0.5 * (ci[1] - ci[0]) / fabs(est) : 0.0;
}

/* The record of the intervals after 25, 50, 100, ... resamples and at the end. */
static void record_steps(const boot_ctx *c, size_t B, double level, double *tmp, fc_fit_result *out)
{
    double secs = 0.0;
    size_t next = 25;
    for (size_t b = 0; b < B; b++) {
        secs += c->secs[b];
        size_t done_b = b + 1;
        if ((done_b == next || done_b == B) && out->nsteps < FC_FIT_MAX_STEPS) {
            fc_fit_step *sp = &out->steps[out->nsteps++];
            sp->resamples = done_b;
            sp->seconds = secs;
            memcpy(tmp, c->bo, done_b * sizeof *tmp);
            fc_percentile_ci(tmp, done_b, level, sp->omega_opt_ci);
            memcpy(tmp, c->bf, done_b * sizeof *tmp);
            fc_percentile_ci(tmp, done_b, level, sp->rho_free_max_ci);
            memcpy(tmp, c->bs, done_b * sizeof *tmp);
            fc_percentile_ci(tmp, done_b, level, sp->rho_stick_max_ci);
        }
        if (done_b == next)
            next *= 2;
    }
}

fc_status fc_fit_bootstrap_prediction(size_t n, const double *area, const double *perim,
                                      const double *weight, const fc_fit_options *opt,
                                      fc_fit_result *out, fc_error *err)
{
    size_t B = opt->bootstrap;
    out->resamples = B;
    out->omega_opt_ci[0] = out->omega_opt_ci[1] = out->empirical.omega_opt;
    out->rho_free_max_ci[0] = out->rho_free_max_ci[1] = out->empirical.rho_free_max;
    out->rho_stick_max_ci[0] = out->rho_stick_max_ci[1] = out->empirical.rho_stick_max;
    if (B == 0)
        return FC_OK;
    boot_ctx c;
    memset(&c, 0, sizeof c);
    c.n = n;
    c.area = area;
    c.perim = perim;
    c.weight = weight;
    c.opt = opt;
    c.bo = malloc(B * sizeof *c.bo);
    c.bf = malloc(B * sizeof *c.bf);
    c.bs = malloc(B * sizeof *c.bs);
    c.secs = malloc(B * sizeof *c.secs);
    double *tmp = malloc(B * sizeof *tmp);
    fc_status st = FC_OK;
    if (!c.bo || !c.bf || !c.bs || !c.secs || !tmp || !scratch_alloc(&c, opt->threads, B))
        st = fc_error_set(err, FC_ENOMEM, "out of memory for the bootstrap");
    if (st == FC_OK)
        st = fc_tasks_run(B, c.nt, predict_task, NULL, &c, err);
    if (st == FC_OK) {
        record_steps(&c, B, opt->level, tmp, out);
        const fc_fit_step *last = &out->steps[out->nsteps - 1];
        memcpy(out->omega_opt_ci, last->omega_opt_ci, sizeof out->omega_opt_ci);
        memcpy(out->rho_free_max_ci, last->rho_free_max_ci, sizeof out->rho_free_max_ci);
        memcpy(out->rho_stick_max_ci, last->rho_stick_max_ci, sizeof out->rho_stick_max_ci);
        double h = fmax(rel_half(out->omega_opt_ci, out->empirical.omega_opt),
                        fmax(rel_half(out->rho_free_max_ci, out->empirical.rho_free_max),
                             rel_half(out->rho_stick_max_ci, out->empirical.rho_stick_max)));
        out->rel_half_width = h;
        double need = ceil((double)n * (h / opt->precision) * (h / opt->precision));
        out->n_needed = need >= 1e18 ? (size_t)1e18 : (size_t)need;
        out->too_small = out->n_needed > n;
    }
    scratch_free(&c);
    free(c.bo);
    free(c.bf);
    free(c.bs);
    free(c.secs);
    free(tmp);
    return st;
}

static fc_status curve_task(void *vctx, unsigned worker, size_t b, fc_error *err)
{
    boot_ctx *c = vctx;
    fc_feed *feed = NULL;
    fc_point *pt = c->pt + (size_t)worker * c->m;
    fc_status st = resample_feed(c, worker, b, &feed, err);
    if (st == FC_OK)
        st = fc_predict_curve(feed, c->m, c->omega, pt, err);
    fc_feed_free(feed);
    if (st != FC_OK)
        return st;
    for (size_t j = 0; j < c->m; j++) {
        c->vf[j * c->B + b] = pt[j].rho_free;
        c->vs[j * c->B + b] = pt[j].rho_stick;
    }
    return FC_OK;
}

fc_status fc_fit_bootstrap_curves(size_t n, const double *area, const double *hull_perimeter,
                                  const double *weight, const fc_fit_options *opt_in,
                                  size_t resamples, size_t m, const double *omega, double *free_lo,
                                  double *free_hi, double *stick_lo, double *stick_hi,
                                  fc_error *err)
{
    fc_fit_options opt;
    fc_status st = fc_fit_options_take(opt_in, &opt, err);
    if (st != FC_OK)
        return st;
    if (!area || !hull_perimeter || !omega || !free_lo || !free_hi || !stick_lo || !stick_hi)
        return fc_error_set(err, FC_EINVAL, "fc_fit_bootstrap_curves: NULL argument");
    if (n < 1 || resamples < 2 || m < 1)
        return fc_error_set(err, FC_EINVAL,
                            "bootstrap curves: %zu particles, %zu resamples, %zu points: give at "
                            "least 1, 2, 1",
                            n, resamples, m);
    if ((double)resamples * (double)m > 5e7)
        return fc_error_set(err, FC_ELIMIT,
                            "bootstrap curves: %zu resamples x %zu points exceed 5e7 values",
                            resamples, m);
    boot_ctx c;
    memset(&c, 0, sizeof c);
    c.n = n;
    c.area = area;
    c.perim = hull_perimeter;
    c.weight = weight;
    c.opt = &opt;
    c.B = resamples;
    c.m = m;
    c.omega = omega;
    c.vf = malloc(resamples * m * sizeof *c.vf);
    c.vs = malloc(resamples * m * sizeof *c.vs);
    if (!c.vf || !c.vs || !scratch_alloc(&c, opt.threads, resamples))
        st = fc_error_set(err, FC_ENOMEM, "out of memory for the bootstrap curves");
    if (st == FC_OK)
        st = fc_tasks_run(resamples, c.nt, curve_task, NULL, &c, err);
    for (size_t j = 0; st == FC_OK && j < m; j++) {
        double ci[2];
        fc_percentile_ci(c.vf + j * resamples, resamples, opt.level, ci);
        free_lo[j] = ci[0];
        free_hi[j] = ci[1];
        fc_percentile_ci(c.vs + j * resamples, resamples, opt.level, ci);
        stick_lo[j] = ci[0];
        stick_hi[j] = ci[1];
    }
    scratch_free(&c);
    free(c.vf);
    free(c.vs);
    return st;
}

static fc_status figures_task(void *vctx, unsigned worker, size_t b, fc_error *err)
{
    boot_ctx *c = vctx;
    fc_feed *feed = NULL;
    fc_status st = resample_feed(c, worker, b, &feed, err);
    if (st == FC_OK)
        st = fc_feed_figures(feed, c->opt, c->omega_w, c->figs + b * FC_FIG_COUNT, err);
    fc_feed_free(feed);
    return st;
}

fc_status fc_fit_bootstrap_figures(size_t n, const double *area, const double *hull_perimeter,
                                   const double *weight, const fc_fit_options *opt_in,
                                   size_t resamples, double omega, double *figs, fc_error *err)
{
    fc_fit_options opt;
    fc_status st = fc_fit_options_take(opt_in, &opt, err);
    if (st != FC_OK)
        return st;
    if (!area || !hull_perimeter || !figs)
        return fc_error_set(err, FC_EINVAL, "fc_fit_bootstrap_figures: NULL argument");
    if (n < 1 || resamples < 1)
        return fc_error_set(err, FC_EINVAL,
                            "bootstrap figures: %zu particles, %zu resamples: give at least 1, 1",
                            n, resamples);
    /* the point estimate first: a bad particle is named once, not by every resample */
    double q[FC_FIG_COUNT];
    st = fc_fit_figures(n, area, hull_perimeter, weight, &opt, omega, q, err);
    if (st != FC_OK)
        return st;
    boot_ctx c;
    memset(&c, 0, sizeof c);
    c.n = n;
    c.area = area;
    c.perim = hull_perimeter;
    c.weight = weight;
    c.opt = &opt;
    c.omega_w = omega;
    c.figs = figs;
    if (!scratch_alloc(&c, opt.threads, resamples))
        st = fc_error_set(err, FC_ENOMEM, "out of memory for the bootstrap");
    if (st == FC_OK)
        st = fc_tasks_run(resamples, c.nt, figures_task, NULL, &c, err);
    scratch_free(&c);
    return st;
}

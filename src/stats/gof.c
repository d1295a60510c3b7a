/* feedcov: goodness of fit of a lognormal: the KS and AD statistics with estimated
 * parameters and their parametric-bootstrap p-values, stopped sequentially (Besag &
 * Clifford 1991) (stats_impl.h, fit.h). GPL-3.0-or-later. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_sf_erf.h>

#include "stats_impl.h"

fc_wmoments fc_moments(size_t n, const double *y, const double *w)
{
    fc_wmoments m = {0, 0, 0, 0};
    /* in units of the largest weight: sum w^2 overflows from w ~ 1e154 (weights go to
     * 1e300), and n_eff, the mean and the variance do not depend on the unit */
    double wmax = 0;
    for (size_t i = 0; w && i < n; i++)
        if (w[i] > wmax)
            wmax = w[i];
    const double unit = w && wmax > 0 ? 1.0 / wmax : 1.0;
    double su = 0, su2 = 0, s = 0;
    for (size_t i = 0; i < n; i++) {
        double ui = w ? w[i] * unit : 1.0;
        su += ui;
        su2 += ui * ui;
        s += ui * y[i];
    }
    m.sw = w && wmax > 0 ? su * wmax : su;
    m.mean = s / su;
    m.neff = su * su / su2;
    /* two-pass variance, sum w (y - mean)^2 / sum w */
    double v = 0;
    for (size_t i = 0; i < n; i++) {
        double d = y[i] - m.mean;
        v += (w ? w[i] * unit : 1.0) * d * d;
    }
    m.var = v / su;
    return m;
}

static int cmp_zw(const void *a, const void *b)
{
    double x = ((const fc_zw *)a)->z, y = ((const fc_zw *)b)->z;
    return (x > y) - (x < y);
}

/* ln Phi(z), accurate in both tails. */
static double log_phi(double z)
{
    gsl_sf_result r; /* the _e form: no error-handler call (none arises for finite z) */
    gsl_sf_log_erfc_e(-z / M_SQRT2, &r);
    return r.val - M_LN2;
}

/* Beyond this |z| the smaller tail Phi(-|z|) = erfc(|z| / sqrt 2) / 2 < 1e-148 is taken
 * through log erfc; below it erfc itself keeps full relative precision. */
#define FC_TAIL_Z 26.0

/* u = Phi(z), ln u and ln(1 - u), each to full relative precision: the smaller tail
 * directly, the other through log1p, which is accurate there. */
static void phi_logs(double z, double *u, double *lu, double *l1u)
{
    if (z < 0.0) {
        if (z > -FC_TAIL_Z) {
            *u = 0.5 * erfc(-z * M_SQRT1_2);
            *lu = log(*u);
        } else {
            *lu = log_phi(z);
            *u = exp(*lu);
        }
        *l1u = log1p(-*u);
    } else {
        double q;
        if (z < FC_TAIL_Z) {
            q = 0.5 * erfc(z * M_SQRT1_2);
            *l1u = log(q);
        } else {
            *l1u = log_phi(-z);
            q = exp(*l1u);
        }
        *u = 1.0 - q;
        *lu = log1p(-q);
    }
}

/* KS distance and AD A^2 of the standardised values z[i] (weights w[i], summing to 1,
 * sorted by z) against the standard normal. Between consecutive values the weighted
 * empirical distribution F_n is a constant c, and
 *   int (c - u)^2 / (u (1 - u)) du = [c^2 ln u - (1 - c)^2 ln(1 - u) - u],
 * summed exactly over the intervals [0, u_1], ..., [u_n, 1] (u_i = Phi(z_i)); with equal
 * weights this is the usual -n - sum (2i-1)/n [ln u_i + ln(1 - u_{n+1-i})]. */
static void gof_stats(size_t n, const fc_zw *p, double neff, double *ks, double *ad)
{
    double a = 0.0, d = 0.0, c = 0.0;
    double u_prev = 0.0, lu_prev = 0.0, l1u_prev = 0.0;
    for (size_t i = 0; i <= n; i++) {
        int last = i == n;
        double u = 1.0, lu = 0.0, l1u = 0.0;
        if (!last)
            phi_logs(p[i].z, &u, &lu, &l1u);
        /* interval [u_prev, u] on which F_n = cc; at u = 0 (c = 0) and u = 1 (c = 1) the
         * antiderivative's limits are 0 and -1 */
        double cc = last ? 1.0 : c;
        double g_right = last ? -1.0 : cc * cc * lu - (1 - cc) * (1 - cc) * l1u - u;
        double g_left = i == 0 ? 0.0 : cc * cc * lu_prev - (1 - cc) * (1 - cc) * l1u_prev - u_prev;
        a += g_right - g_left;
        if (last)
            break;
        /* KS: F_n jumps at z_i (once for a run of ties) */
        if (i == 0 || p[i].z != p[i - 1].z)
            d = fmax(d, fabs(u - c));
        c = fmin(1.0, c + p[i].w);
        if (i + 1 == n || p[i + 1].z != p[i].z)
            d = fmax(d, fabs(c - u));
        u_prev = u;
        lu_prev = lu;
        l1u_prev = l1u;
    }
    *ks = d;
    *ad = neff * fmax(a, 0.0);
}

void fc_gof_fit_logs(size_t n, const double *y, const double *w, double sw, fc_zw *work,
                     fc_wmoments *m, double *ks, double *ad, int sorted)
{
    *m = fc_moments(n, y, w);
    double sd = sqrt(m->var);
    for (size_t i = 0; i < n; i++) {
        work[i].z = (y[i] - m->mean) / sd;
        work[i].w = (w ? w[i] : 1.0) / sw;
    }
    if (!sorted)
        qsort(work, n, sizeof *work, cmp_zw);
    gof_stats(n, work, m->neff, ks, ad);
}

/* ---- the parametric bootstrap, one task per resample ---------------------------------- */

enum { GE_KS = 1, GE_AD = 2 };

typedef struct gof_ctx {
    size_t n;
    const double *w;
    double sw, ks_obs, ad_obs;
    unsigned long seed, stream;
    size_t m, h;          /* most resamples; exceedances that stop (0: never) */
    gsl_rng **rng;        /* per worker */
    double **yb, **wb;    /* per worker */
    fc_zw **work;         /* per worker */
    unsigned char *flags; /* per resample: GE_*, written by its task */
    unsigned char *done;  /* per resample: finished (read and written under the lock) */
    size_t prefix;        /* resamples 0..prefix-1 are done and counted */
    size_t g_ks, g_ad;    /* exceedances among them */
    size_t l_ks, l_ad;    /* resamples at the h-th exceedance (0: not reached) */
} gof_ctx;

/* Resample b: n standard normals drawn already sorted (the statistics are invariant under
 * y -> a + b y, so they are the null distribution for any mu and sigma): with S_i the
 * partial sums of n + 1 standard exponentials, S_i / S_{n+1} (i = 1..n) are the order
 * statistics of n uniforms, and y_(i) = Phi^-1(S_i / S_{n+1}) (the upper half from the
 * upper tail, 1 - U = (S_{n+1} - S_i) / S_{n+1}, without cancellation). Under the null
 * the values do not depend on the weights, so the weights go with the order statistics in
 * a random permutation. */
static fc_status gof_task(void *vctx, unsigned worker, size_t b, fc_error *err)
{
    (void)err;
    gof_ctx *c = vctx;
    gsl_rng *r = c->rng[worker];
    double *yb = c->yb[worker], *wb = c->wb ? c->wb[worker] : NULL;
    const size_t n = c->n;
    fc_task_rng_seed(r, c->seed, c->stream, b);
    double S = 0.0;
    for (size_t i = 0; i < n; i++) {
        S -= log(fc_task_u01_open(r));
        yb[i] = S;
    }
    const double total = S - log(fc_task_u01_open(r));
    for (size_t i = 0; i < n; i++) {
        double u = yb[i] / total;
        yb[i] =
            u <= 0.5 ? gsl_cdf_ugaussian_Pinv(u) : -gsl_cdf_ugaussian_Pinv((total - yb[i]) / total);
    }
    if (wb) {
        memcpy(wb, c->w, n * sizeof *wb);
        gsl_ran_shuffle(r, wb, n, sizeof *wb);
    }
    fc_wmoments mm;
    double ks, ad;
    fc_gof_fit_logs(n, yb, wb, c->sw, c->work[worker], &mm, &ks, &ad, 1);
    c->flags[b] = (unsigned char)((ks >= c->ks_obs ? GE_KS : 0) | (ad >= c->ad_obs ? GE_AD : 0));
    return FC_OK;
}

/* Besag & Clifford (1991): resamples are taken in order until the h-th resampled statistic
 * >= the observed one (at resample l: p = h / l) or until all m are taken (with g
 * exceedances: p = (g + 1) / (m + 1)). Counted here in index order, whatever order the
 * threads finish in. */
static size_t gof_done(void *vctx, size_t b)
{
    gof_ctx *c = vctx;
    c->done[b] = 1;
    while (c->prefix < c->m && c->done[c->prefix]) {
        unsigned char f = c->flags[c->prefix++];
        c->g_ks += (f & GE_KS) != 0;
        c->g_ad += (f & GE_AD) != 0;
        if (c->h && !c->l_ks && c->g_ks == c->h)
            c->l_ks = c->prefix;
        if (c->h && !c->l_ad && c->g_ad == c->h)
            c->l_ad = c->prefix;
    }
    return c->l_ks && c->l_ad ? c->prefix : c->m;
}

static double sequential_p(size_t h, size_t l, size_t g, size_t m, size_t *used)
{
    *used = l ? l : m;
    return l ? (double)h / (double)l : (1.0 + (double)g) / (1.0 + (double)m);
}

fc_status fc_gof_pvalues(size_t n, const double *w, double sw, const fc_fit_options *opt,
                         unsigned long stream, fc_lognormal_fit *out, fc_error *err)
{
    gof_ctx c;
    memset(&c, 0, sizeof c);
    c.n = n;
    c.w = w;
    c.sw = sw;
    c.ks_obs = out->ks;
    c.ad_obs = out->ad;
    c.seed = opt->seed;
    c.stream = stream;
    c.m = opt->gof_resamples;
    c.h = opt->gof_stop;
    out->ks_p = out->ad_p = 1.0;
    out->ks_resamples = out->ad_resamples = 0;
    if (c.m == 0)
        return FC_OK;
    unsigned nt = opt->threads < c.m ? opt->threads : (unsigned)c.m;
    c.rng = calloc(nt, sizeof *c.rng);
    c.yb = calloc(nt, sizeof *c.yb);
    c.wb = w ? calloc(nt, sizeof *c.wb) : NULL;
    c.work = calloc(nt, sizeof *c.work);
    c.flags = calloc(c.m, 1);
    c.done = calloc(c.m, 1);
    int ok = c.rng && c.yb && (!w || c.wb) && c.work && c.flags && c.done;
    for (unsigned t = 0; ok && t < nt; t++) {
        c.rng[t] = fc_task_rng_alloc();
        c.yb[t] = malloc(n * sizeof **c.yb);
        if (w)
            c.wb[t] = malloc(n * sizeof **c.wb);
        c.work[t] = malloc(n * sizeof **c.work);
        ok = c.rng[t] && c.yb[t] && (!w || c.wb[t]) && c.work[t];
    }
    fc_status st = ok ? fc_tasks_run(c.m, nt, gof_task, gof_done, &c, err)
                      : fc_error_set(err, FC_ENOMEM,
                                     "out of memory for the goodness-of-fit "
                                     "resamples of %zu values",
                                     n);
    if (st == FC_OK) {
        out->ks_p = sequential_p(c.h, c.l_ks, c.g_ks, c.m, &out->ks_resamples);
        out->ad_p = sequential_p(c.h, c.l_ad, c.g_ad, c.m, &out->ad_resamples);
    }
    for (unsigned t = 0; t < nt; t++) {
        if (c.rng)
            gsl_rng_free(c.rng[t]);
        if (c.yb)
            free(c.yb[t]);
        if (c.wb)
            free(c.wb[t]);
        if (c.work)
            free(c.work[t]);
    }
    free(c.rng);
    free(c.yb);
    free(c.wb);
    free(c.work);
    free(c.flags);
    free(c.done);
    return st;
}

/* feedcov: free and sticking coverage, eqs. 20-30 of Wen, Lohlefink, Rem (2021).
 * GPL-3.0-or-later. */
#include "feedcov/predict.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include "feed_impl.h"
#include "options.h"
#include "sum.h"
#include "tilted.h"

void fc_predict_options_default(fc_predict_options *opt)
{
    opt->size = sizeof *opt;
    opt->omega_rtol = 1e-13;
    opt->exact = 0;
}

/* Exponents beyond this give subnormal exp(-y); the terms that are multiplied by omega
 * afterwards are then formed in log space so that no subnormal is scaled up. */
#define FC_Y_SUBNORMAL 700.0

static double flush_tiny(double x)
{
    return fabs(x) < DBL_MIN ? 0.0 : x;
}

/* 1 - exp(-y) without cancellation for small y. */
static double one_minus_exp(double y, double e)
{
    return y < 0.5 ? -expm1(-y) : 1.0 - e;
}

/* Every output at omega, summing exactly over the nodes (eqs. 21, 28; counts 16, 26). */
static void eval_exact(const fc_feed *f, double omega, fc_point *p)
{
    fc_bsum free_a = FC_BSUM_INIT, stick = FC_BSUM_INIT, nfree = FC_BSUM_INIT,
            nstick = FC_BSUM_INIT;
    fc_ksum free_tail = {0, 0};
    double lomega = log(omega);
    for (size_t j = 0; j < f->n; j++) {
        double y = omega * f->c[j];
        double e = exp(-y);
        double om = one_minus_exp(y, e);
        double v = fc_feed_v(f, j);
        if (y < FC_Y_SUBNORMAL)
            fc_bsum_add(&free_a, f->w[j] * e);
        else if (f->w[j] > 0.0)
            fc_ksum_add(&free_tail, exp(lomega + log(f->w[j]) - y));
        fc_bsum_add(&stick, f->w[j] * om / f->c[j]); /* eq. 27 */
        fc_bsum_add(&nfree, v * e);
        fc_bsum_add(&nstick, y > 0.0 ? v * (om / y) : v);
    }
    p->omega = omega;
    p->rho_free = flush_tiny(omega * fc_bsum_value(&free_a) + fc_ksum_value(&free_tail));
    p->rho_stick = flush_tiny(fc_bsum_value(&stick));
    p->n_free = flush_tiny(fc_bsum_value(&nfree));
    p->n_stick = flush_tiny(fc_bsum_value(&nstick));
}

/* Identical particles: eqs. 22 and 29 in closed form. */
static void eval_identical(double c, double omega, fc_point *p)
{
    double y = omega * c;
    double e = exp(-y);
    double om = one_minus_exp(y, e);
    p->omega = omega;
    p->rho_free = flush_tiny(y < FC_Y_SUBNORMAL ? omega * e : exp(log(omega) - y)); /* eq. 22 */
    p->rho_stick = om / c;                                                          /* eq. 29 */
    p->n_free = flush_tiny(e);
    p->n_stick = y > 0.0 ? om / y : 1.0;
}

/* d rho_free / d omega = sum w exp(-omega c) (1 - omega c), from the compressed form when
 * it is exact enough, else summed over the nodes. Also returns E = rho_free / omega. */
static double free_slope(const fc_feed *f, int exact, double omega, double *E)
{
    double e_val, d_val;
    if (!exact && f->lt && fc_laplace_eval(f->lt, omega, &e_val, &d_val) == 0) {
        if (E)
            *E = e_val;
        return e_val - omega * d_val;
    }
    fc_bsum h = FC_BSUM_INIT, ee = FC_BSUM_INIT;
    for (size_t j = 0; j < f->n; j++) {
        double y = omega * f->c[j];
        double t = f->w[j] * exp(-y);
        fc_bsum_add(&ee, t);
        fc_bsum_add(&h, t * (1.0 - y));
    }
    if (E)
        *E = fc_bsum_value(&ee);
    return fc_bsum_value(&h);
}

typedef struct slope_ctx {
    const fc_feed *f;
    int exact;
    int bad; /* set when the slope was not finite at a point the root finder asked for */
} slope_ctx;

static double slope_fn(double omega, void *params)
{
    const slope_ctx *ctx = params;
    return free_slope(ctx->f, ctx->exact, omega, NULL);
}

/* The slope as the root finder sees it: GSL's Brent solver reports a non-finite value
 * through the caller's GSL error handler (abort by default), so such a value is replaced
 * by 0 and flagged, and the search fails with the message it always gave. */
static double slope_fn_guarded(double omega, void *params)
{
    slope_ctx *ctx = params;
    double v = free_slope(ctx->f, ctx->exact, omega, NULL);
    if (!isfinite(v)) {
        ctx->bad = 1;
        return 0.0;
    }
    return v;
}

/* A Brent solver allocated here, not by gsl_root_fsolver_alloc, which reports a failed
 * malloc through the GSL error handler; gsl_root_fsolver_free frees it. */
static gsl_root_fsolver *brent_alloc(void)
{
    gsl_root_fsolver *s = malloc(sizeof *s);
    if (!s)
        return NULL;
    s->type = gsl_root_fsolver_brent;
    s->function = NULL;
    s->state = malloc(s->type->size);
    if (!s->state) {
        free(s);
        return NULL;
    }
    return s;
}

/* Grid step in ln(omega) for the sign scan of the slope. Each type contributes a bump
 * omega exp(-omega c_i) whose width in ln(omega) is about 2.5 (between its half
 * maxima); two maxima of a sum of such bumps cannot lie closer than that, so a step of
 * 0.25 cannot step over a maximum. */
#define FC_SCAN_STEP 0.25

static fc_status check_feed_omega(const fc_feed *f, double omega, fc_error *err)
{
    if (!f)
        return fc_error_set(err, FC_EINVAL, "feed is NULL");
    if (!isfinite(omega) || omega < 0.0)
        return fc_error_set(err, FC_EINVAL,
                            "omega = %g is invalid: the deposition ratio must be finite and >= 0",
                            omega);
    return FC_OK;
}

fc_status fc_predict_at(const fc_feed *f, double omega, fc_point *out, fc_error *err)
{
    fc_status st = check_feed_omega(f, omega, err);
    if (st != FC_OK)
        return st;
    if (!out)
        return fc_error_set(err, FC_EINVAL, "fc_predict_at: out is NULL");
    if (f->kind == FC_FEED_IDENTICAL) {
        eval_identical(f->c[0], omega, out);
        return FC_OK;
    }
    eval_exact(f, omega, out);
    /* A lognormal feed's fixed nodes give rho_free / omega and n_free to an absolute
     * accuracy of about quad_eps; where they are small, follow the integrand instead. */
    if (f->kind == FC_FEED_LOGNORMAL && omega > 0.0 &&
        (out->rho_free < 1e-2 * omega || out->n_free < 1e-2)) {
        out->rho_free = flush_tiny(exp(log(omega) + fc_tilted_log_integral(f, omega, 1)));
        out->n_free = flush_tiny(exp(fc_tilted_log_integral(f, omega, 0)));
    }
    return FC_OK;
}

fc_status fc_predict_curve(const fc_feed *f, size_t n, const double *omega, fc_point *out,
                           fc_error *err)
{
    if (!f || (n > 0 && (!omega || !out)))
        return fc_error_set(err, FC_EINVAL, "fc_predict_curve: NULL argument");
    for (size_t i = 0; i < n; i++) {
        fc_status st = fc_predict_at(f, omega[i], &out[i], err);
        if (st != FC_OK) {
            fc_error_set(err, st, "omega[%zu] = %g is invalid: it must be finite and >= 0", i,
                         omega[i]);
            return st;
        }
    }
    return FC_OK;
}

/* The root of rho_free's slope in [a, b] (ha > 0 > hb, both finite: a valid bracket) by
 * Brent's method, to the relative tolerance rtol. */
static fc_status brent_root(gsl_root_fsolver *solver, gsl_function *F, const slope_ctx *ctx,
                            double a, double b, double rtol, double *root, fc_error *err)
{
    gsl_root_fsolver_set(solver, F, a, b);
    int status = GSL_CONTINUE;
    for (int it = 0; it < 300 && status == GSL_CONTINUE; it++) {
        status = gsl_root_fsolver_iterate(solver);
        if (ctx->bad)
            status = GSL_EBADFUNC;
        if (status != GSL_SUCCESS)
            break;
        status = gsl_root_test_interval(gsl_root_fsolver_x_lower(solver),
                                        gsl_root_fsolver_x_upper(solver), 0.0, rtol);
    }
    if (status != GSL_SUCCESS)
        return fc_error_set(err, FC_ENUMERIC,
                            "the search for omega_opt in [%g, %g] did not converge", a, b);
    *root = gsl_root_fsolver_root(solver);
    return FC_OK;
}

/* The maxima of rho_free in [lo, hi]: the slope's sign changes from + to - on a grid of
 * steps FC_SCAN_STEP in ln omega, each refined by brent_root; the highest maximum in
 * *best_w, their number in *nmax (0: none found). */
static fc_status scan_maxima(const fc_feed *f, const fc_predict_options *opt, double lo, double hi,
                             double *best_w, int *nmax, fc_error *err)
{
    double xlo = log(lo), xhi = log(hi);
    int nstep = (int)ceil((xhi - xlo) / FC_SCAN_STEP);
    if (nstep < 1)
        nstep = 1;
    slope_ctx ctx = {f, opt->exact, 0};
    gsl_function F = {slope_fn_guarded, &ctx};
    gsl_root_fsolver *solver = brent_alloc();
    if (!solver)
        return fc_error_set(err, FC_ENOMEM, "out of memory for the root finder");
    double best_val = -1.0;
    *best_w = hi;
    *nmax = 0;
    double a = lo, ha = slope_fn(lo, &ctx);
    fc_status st = FC_OK;
    for (int i = 1; i <= nstep && st == FC_OK; i++) {
        double b = i == nstep ? hi : exp(xlo + (xhi - xlo) * i / nstep);
        double hb = slope_fn(b, &ctx);
        if (ha > 0.0 && hb <= 0.0) {
            double root = b;
            if (hb != 0.0)
                st = brent_root(solver, &F, &ctx, a, b, opt->omega_rtol, &root, err);
            if (st != FC_OK)
                break;
            double E;
            free_slope(f, opt->exact, root, &E);
            double val = root * E;
            (*nmax)++;
            if (val > best_val) {
                best_val = val;
                *best_w = root;
            }
        }
        a = b;
        ha = hb;
    }
    gsl_root_fsolver_free(solver);
    return st;
}

/* omega_opt of a feed whose overlap coefficients differ (eq. 22: the maximum of
 * rho_free), and the number of local maxima found. */
static fc_status omega_opt_spread(const fc_feed *f, const fc_predict_options *opt,
                                  fc_prediction *out, fc_error *err)
{
    /* rho_free' = sum w e^{-omega c}(1 - omega c) is > 0 below 1 / mean_W(c) (Jensen
     * on the tilted mean) and < 0 above 1 / min c: the maxima lie in between. */
    double lo = 1.0 / f->c_wmean, hi = 1.0 / f->c_min;
    if (lo > hi) { /* equal up to rounding */
        double t = lo;
        lo = hi;
        hi = t;
    }
    double best_w = hi;
    int nmax = 0;
    fc_status st = scan_maxima(f, opt, lo, hi, &best_w, &nmax, err);
    if (st != FC_OK)
        return st;
    if (nmax == 0 && hi - lo <= opt->omega_rtol * hi) {
        /* the bracket is within the tolerance (one type carries nearly all the weight:
         * c_wmean rounds to c_min), so that the slope's sign is lost in rounding */
        best_w = 0.5 * (lo + hi);
        nmax = 1;
    }
    if (nmax == 0)
        return fc_error_set(err, FC_ENUMERIC,
                            "no maximum of rho_free found in [%g, %g]: the feed's overlap "
                            "coefficients are degenerate",
                            lo, hi);
    out->omega_opt = best_w;
    out->n_local_maxima = nmax;
    return FC_OK;
}

fc_status fc_predict(const fc_feed *f, const fc_predict_options *opt, fc_prediction *out,
                     fc_error *err)
{
    if (!f || !out)
        return fc_error_set(err, FC_EINVAL, "fc_predict: NULL argument");
    fc_predict_options dflt;
    fc_predict_options_default(&dflt);
    if (opt) {
        fc_status st =
            fc_options_take(&dflt, sizeof dflt, opt, FC_OPTIONS_LEAST(fc_predict_options, exact),
                            "fc_predict_options", err);
        if (st != FC_OK)
            return st;
    }
    opt = &dflt;
    if (!(opt->omega_rtol >= 1e-16 && opt->omega_rtol <= 1e-2))
        return fc_error_set(err, FC_EINVAL, "omega_rtol %g outside [1e-16, 1e-2]", opt->omega_rtol);
    out->rho_stick_max = f->rho_stick_max;
    out->n_local_maxima = 1;
    fc_status st = FC_OK;
    if (f->kind == FC_FEED_IDENTICAL || f->c_min == f->c_max) {
        /* Eq. 23: omega_opt = 1 / (2 (1 + s^2)) = 1 / c. */
        out->omega_opt = 1.0 / f->c_min;
    } else if (f->c_max - f->c_min <= 1e-6 * f->c_min) {
        /* Nearly identical types, c_j = cbar (1 + e_j) with sum w e = 0, |e| <= 1e-6:
         * ln rho_free = ln omega - omega cbar + (omega cbar)^2 V / 2 + O(e^3), V = sum w e^2,
         * so omega_opt = (1 + V + ...) / cbar, and 1 / cbar is within V <= 1e-12 of it. The
         * slope's sign is lost in rounding there, so the scan could not be used. */
        out->omega_opt = 1.0 / f->c_wmean;
    } else {
        st = omega_opt_spread(f, opt, out, err);
    }
    if (st == FC_OK)
        st = fc_predict_at(f, out->omega_opt, &out->at_opt, err);
    if (st != FC_OK)
        return st;
    out->rho_free_max = out->at_opt.rho_free;
    return FC_OK;
}

fc_status fc_predict_finite(const fc_feed *f, double plane_area, double count, fc_point *out,
                            fc_error *err)
{
    if (!f || !out)
        return fc_error_set(err, FC_EINVAL, "fc_predict_finite: NULL argument");
    if (!isfinite(plane_area) || !(plane_area > 0.0))
        return fc_error_set(err, FC_EINVAL, "plane area %g is invalid: it must be finite and > 0",
                            plane_area);
    if (!isfinite(count) || count < 1.0 || count != floor(count) || count > 1e18)
        return fc_error_set(err, FC_EINVAL,
                            "particle count %g is invalid: it must be a whole number in [1, 1e18]",
                            count);
    double omega = count * f->mean_area / plane_area; /* eq. 19 */
    if (!isfinite(omega))
        return fc_error_set(err, FC_EINVAL, "deposition ratio count * Abar / plane_area overflows");
    fc_bsum rf = FC_BSUM_INIT, rs = FC_BSUM_INIT, nf = FC_BSUM_INIT, ns = FC_BSUM_INIT;
    for (size_t j = 0; j < f->n; j++) {
        /* Eq. 14: p_i = (A_i + Abar + P_i Pbar / 2 pi) / A_plane = omega c_i / M. */
        double p = omega * f->c[j] / count;
        double q_free, q_stick; /* (1-p)^(M-1) (eq. 15) and (1-(1-p)^M)/(p M) (eq. 26 / M) */
        if (p >= 1.0) {
            q_free = count == 1.0 ? 1.0 : 0.0;
            q_stick = 1.0 / count;
        } else {
            double l = log1p(-p);
            q_free = exp((count - 1.0) * l);
            q_stick = p > 0.0 ? -expm1(count * l) / (p * count) : 1.0;
        }
        fc_bsum_add(&rf, f->w[j] * q_free);
        fc_bsum_add(&rs, f->w[j] * q_stick);
        fc_bsum_add(&nf, fc_feed_v(f, j) * q_free);
        fc_bsum_add(&ns, fc_feed_v(f, j) * q_stick);
    }
    out->omega = omega;
    out->rho_free = flush_tiny(omega * fc_bsum_value(&rf));
    out->rho_stick = flush_tiny(omega * fc_bsum_value(&rs));
    out->n_free = flush_tiny(fc_bsum_value(&nf));
    out->n_stick = flush_tiny(fc_bsum_value(&ns));
    return FC_OK;
}

fc_status fc_predict_types_at(const fc_feed *f, double omega, double *rho_free_i,
                              double *rho_stick_i, double *n_free_i, fc_error *err)
{
    fc_status st = check_feed_omega(f, omega, err);
    if (st != FC_OK)
        return st;
    if (f->kind == FC_FEED_LOGNORMAL)
        return fc_error_set(err, FC_EUNSUPPORTED,
                            "a lognormal feed has no discrete types to report");
    double lomega = log(omega);
    for (size_t j = 0; j < f->n; j++) {
        double y = omega * f->c[j];
        double e = exp(-y);
        if (rho_free_i) /* eq. 20 */
            rho_free_i[j] =
                flush_tiny(y < FC_Y_SUBNORMAL || !(f->w[j] > 0.0) ? omega * f->w[j] * e
                                                                  : exp(lomega + log(f->w[j]) - y));
        if (rho_stick_i) /* eq. 27 */
            rho_stick_i[j] = flush_tiny(f->w[j] * one_minus_exp(y, e) / f->c[j]);
        if (n_free_i)
            n_free_i[j] = flush_tiny(fc_feed_v(f, j) * e);
    }
    return FC_OK;
}

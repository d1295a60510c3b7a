/* feedcov: feeds (identical, mixture, lognormal, empirical). GPL-3.0-or-later. */
#include "feedcov/feed.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_math.h>

#include "alloc.h"
#include "feed_impl.h"
#include "options.h"
#include "sum.h"

void fc_feed_options_default(fc_feed_options *opt)
{
    opt->size = sizeof *opt;
    opt->k_sum_tol = 1e-6;
    opt->circle_tol = 1e-9;
    opt->quad_eps = 1e-12;
    opt->compress_min = 256;
    opt->compress_bits = 4;
    opt->compress_order = 16;
}

/* uniform: all number weights equal (no v array). */
static fc_feed *feed_alloc(fc_feed_kind kind, size_t n, int uniform)
{
    fc_feed *f = calloc(1, sizeof *f);
    if (!f)
        return NULL;
    f->kind = kind;
    f->n = n;
    f->c = fc_alloc_doubles(n);
    f->w = fc_alloc_doubles(n);
    f->v = uniform ? NULL : fc_alloc_doubles(n);
    f->v_uniform = 1.0 / (double)n;
    if (!f->c || !f->w || (!uniform && !f->v)) {
        fc_feed_free(f);
        return NULL;
    }
    return f;
}

void fc_feed_free(fc_feed *f)
{
    if (!f)
        return;
    free(f->c);
    free(f->w);
    free(f->v);
    fc_laplace_free(f->lt);
    free(f);
}

/* Derived sums over the nodes and, for large feeds, the compressed form. */
static fc_status feed_finish(fc_feed *f, const fc_feed_options *opt, fc_error *err)
{
    fc_bsum stick = FC_BSUM_INIT, cw = FC_BSUM_INIT;
    double cmin = INFINITY, cmax = 0.0;
    for (size_t j = 0; j < f->n; j++) {
        fc_bsum_add(&stick, f->w[j] / f->c[j]);
        fc_bsum_add(&cw, f->w[j] * f->c[j]);
        if (f->w[j] > 0.0) {
            cmin = f->c[j] < cmin ? f->c[j] : cmin;
            cmax = f->c[j] > cmax ? f->c[j] : cmax;
        }
    }
    f->rho_stick_max = fc_bsum_value(&stick); /* eq. 30, generalised: sum k_i A_i / (Abar c_i) */
    f->c_wmean = fc_bsum_value(&cw);
    f->c_min = cmin;
    f->c_max = cmax;
    if (!(cmin >= 1.0) || !isfinite(cmax) || !isfinite(f->c_wmean))
        return fc_error_set(err, FC_ENUMERIC,
                            "feed: overlap coefficients out of range (c from %g to %g)", cmin,
                            cmax);
    if (opt->compress_min > 0 && f->n > opt->compress_min) {
        f->lt = fc_laplace_build(f->n, f->c, f->w, opt->compress_bits, opt->compress_order);
        if (!f->lt)
            return fc_error_set(err, FC_ENOMEM, "feed: out of memory compressing %zu types", f->n);
    }
    return FC_OK;
}

static fc_status check_options(const fc_feed_options *o, fc_error *err)
{
    if (!(o->k_sum_tol >= 0.0 && o->k_sum_tol < 1.0))
        return fc_error_set(err, FC_EINVAL, "feed options: k_sum_tol %g outside [0, 1)",
                            o->k_sum_tol);
    if (!(o->circle_tol >= 0.0 && o->circle_tol < 0.01))
        return fc_error_set(err, FC_EINVAL, "feed options: circle_tol %g outside [0, 0.01)",
                            o->circle_tol);
    if (!(o->quad_eps >= 1e-16 && o->quad_eps <= 1e-2))
        return fc_error_set(err, FC_EINVAL, "feed options: quad_eps %g outside [1e-16, 1e-2]",
                            o->quad_eps);
    if (o->compress_bits < 1 || o->compress_bits > 20 || o->compress_order < 2 ||
        o->compress_order > 30)
        return fc_error_set(err, FC_EINVAL,
                            "feed options: compress_bits %d (1..20) or compress_order %d (2..30) "
                            "out of range",
                            o->compress_bits, o->compress_order);
    return FC_OK;
}

/* The caller's options (NULL: the defaults) into *o, checked. */
static fc_status take_options(const fc_feed_options *opt, fc_feed_options *o, fc_error *err)
{
    fc_feed_options_default(o);
    if (opt) {
        fc_status st =
            fc_options_take(o, sizeof *o, opt, FC_OPTIONS_LEAST(fc_feed_options, compress_order),
                            "fc_feed_options", err);
        if (st != FC_OK)
            return st;
    }
    return check_options(o, err);
}

fc_status fc_feed_identical(double s, fc_feed **out, fc_error *err)
{
    if (!out)
        return fc_error_set(err, FC_EINVAL, "fc_feed_identical: out is NULL");
    *out = NULL;
    if (!isfinite(s) || s < 1.0)
        return fc_error_set(err, FC_EINVAL,
                            "shape factor %.15g is invalid: it must be a finite number >= 1 "
                            "(1 is a circle)",
                            s);
    if (s > 1e150)
        return fc_error_set(err, FC_EINVAL, "shape factor %g is too large (at most 1e150)", s);
    fc_feed *f = feed_alloc(FC_FEED_IDENTICAL, 1, 1);
    if (!f)
        return fc_error_set(err, FC_ENOMEM, "out of memory");
    f->s = s;
    f->c[0] = 2.0 * (1.0 + s * s); /* eq. 22: c = 1 + 1 + P^2 / (2 pi A) = 2 (1 + s^2) */
    f->w[0] = 1.0;
    f->mean_area = 1.0;
    f->mean_perimeter = s * sqrt(4.0 * M_PI);
    f->mean_s = s;
    fc_feed_options o;
    fc_feed_options_default(&o);
    fc_status st = feed_finish(f, &o, err);
    if (st != FC_OK) {
        fc_feed_free(f);
        return st;
    }
    *out = f;
    return FC_OK;
}

/* Validates one (area, perimeter) pair and returns the perimeter to use (raised to the
 * circle's where it falls short of it within tolerance), or NAN after setting err. */
static double checked_perimeter(const char *what, size_t i, double area, double perim,
                                double circle_tol, fc_error *err)
{
    if (!isfinite(area) || !(area > 0.0)) {
        fc_error_set(err, FC_EINVAL, "%s %zu: area %g is invalid: it must be finite and > 0", what,
                     i, area);
        return NAN;
    }
    if (area > 1e250 || area < 1e-250) {
        fc_error_set(err, FC_EINVAL, "%s %zu: area %g is outside [1e-250, 1e250]", what, i, area);
        return NAN;
    }
    double circ = sqrt(4.0 * M_PI * area);
    if (!isfinite(perim) || perim < circ * (1.0 - circle_tol)) {
        fc_error_set(err, FC_EINVAL,
                     "%s %zu: perimeter %.17g is below that of a circle of area %.17g (%.17g): "
                     "shape factor %.9g < 1",
                     what, i, perim, area, circ, perim / circ);
        return NAN;
    }
    if (perim > circ * 1e150) {
        fc_error_set(err, FC_EINVAL,
                     "%s %zu: perimeter %g exceeds 1e150 times that of a circle of area %g", what,
                     i, perim, area);
        return NAN;
    }
    return perim < circ ? circ : perim;
}

/* Shared by mixtures and empirical samples: number weights k (NULL: all equal) divided
 * by ksum, areas A and perimeters P, validated here (messages name `what` and the index). */
static fc_status build_discrete(fc_feed *f, const char *what, const double *k, double ksum,
                                const double *area, const double *perim, const fc_feed_options *o,
                                fc_error *err)
{
    const size_t n = f->n;
    const double kinv = 1.0 / ksum;
    /* Pass 1: validate, and eq. 13: Abar, Pbar (the perimeter raised to the circle's within
     * tolerance is stored in c for pass 2). */
    fc_bsum sa = FC_BSUM_INIT, sp = FC_BSUM_INIT, sas = FC_BSUM_INIT;
    for (size_t i = 0; i < n; i++) {
        double a = area[i], p = perim[i];
        double circ = sqrt(4.0 * M_PI * a);
        if (!(a >= 1e-250 && a <= 1e250 && p >= circ && p <= 1e150 * circ)) {
            p = checked_perimeter(what, i + 1, a, p, o->circle_tol, err);
            if (isnan(p))
                return FC_EINVAL;
        }
        double ki = k ? k[i] * kinv : f->v_uniform;
        f->c[i] = p;
        if (f->v)
            f->v[i] = ki;
        fc_bsum_add(&sa, ki * a);
        fc_bsum_add(&sp, ki * p);
        fc_bsum_add(&sas, ki * p * circ); /* k A s * 4 pi, as s = P / sqrt(4 pi A) */
    }
    double abar = fc_bsum_value(&sa), pbar = fc_bsum_value(&sp);
    if (!(abar > 0.0) || !isfinite(abar) || !isfinite(pbar))
        return fc_error_set(err, FC_ENUMERIC, "mean area %g or perimeter %g out of range", abar,
                            pbar);
    f->mean_area = abar;
    f->mean_perimeter = pbar;
    f->mean_s = fc_bsum_value(&sas) / (4.0 * M_PI * abar);
    /* Pass 2, eq. 20: c_i = 1 + A_i / Abar + P_i Pbar / (2 pi Abar); w_i = k_i A_i / Abar. */
    const double q = pbar / (2.0 * M_PI * abar), ainv = 1.0 / abar;
    for (size_t i = 0; i < n; i++) {
        double a = area[i] * ainv;
        double ki = k ? k[i] * kinv : f->v_uniform;
        f->c[i] = 1.0 + a + f->c[i] * q;
        f->w[i] = ki * a;
    }
    return feed_finish(f, o, err);
}

fc_status fc_feed_mixture(size_t n, const double *k, const double *area, const double *perimeter,
                          const fc_feed_options *opt, fc_feed **out, fc_error *err)
{
    if (!out)
        return fc_error_set(err, FC_EINVAL, "fc_feed_mixture: out is NULL");
    *out = NULL;
    fc_feed_options tmp;
    const fc_feed_options *o = &tmp;
    fc_status st = take_options(opt, &tmp, err);
    if (st != FC_OK)
        return st;
    if (n == 0 || !k || !area || !perimeter)
        return fc_error_set(err, FC_EINVAL, "mixture: no types given");
    fc_ksum ks = {0, 0};
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(k[i]) || k[i] < 0.0)
            return fc_error_set(err, FC_EINVAL,
                                "mixture type %zu: number fraction k = %g is invalid: it must be "
                                "finite and >= 0",
                                i + 1, k[i]);
        fc_ksum_add(&ks, k[i]);
    }
    double ksum = fc_ksum_value(&ks);
    if (!(fabs(ksum - 1.0) <= o->k_sum_tol))
        return fc_error_set(err, FC_EINVAL,
                            "mixture: number fractions k sum to %.17g, not 1 (tolerance %g)", ksum,
                            o->k_sum_tol);
    fc_feed *f = feed_alloc(FC_FEED_MIXTURE, n, 0);
    if (!f)
        return fc_error_set(err, FC_ENOMEM, "mixture: out of memory for %zu types", n);
    st = build_discrete(f, "mixture type", k, ksum, area, perimeter, o, err);
    if (st != FC_OK) {
        fc_feed_free(f);
        return st;
    }
    *out = f;
    return FC_OK;
}

fc_status fc_feed_empirical(size_t n, const double *area, const double *hull_perimeter,
                            const double *weight, const fc_feed_options *opt, fc_feed **out,
                            fc_error *err)
{
    if (!out)
        return fc_error_set(err, FC_EINVAL, "fc_feed_empirical: out is NULL");
    *out = NULL;
    fc_feed_options tmp;
    const fc_feed_options *o = &tmp;
    fc_status st = take_options(opt, &tmp, err);
    if (st != FC_OK)
        return st;
    if (n == 0 || !area || !hull_perimeter)
        return fc_error_set(err, FC_EINVAL, "particle sample is empty");
    fc_ksum ws = {0, 0};
    if (weight) {
        for (size_t i = 0; i < n; i++) {
            if (!isfinite(weight[i]) || weight[i] < 0.0 || weight[i] > 1e300)
                return fc_error_set(err, FC_EINVAL,
                                    "particle %zu: weight %g is invalid: it must be in [0, "
                                    "1e300]",
                                    i + 1, weight[i]);
            fc_ksum_add(&ws, weight[i]);
        }
    }
    double wsum = weight ? fc_ksum_value(&ws) : (double)n;
    if (!(wsum > 0.0) || !isfinite(wsum))
        return fc_error_set(err, FC_EINVAL, "particle sample: the weights sum to %g", wsum);
    fc_feed *f = feed_alloc(FC_FEED_EMPIRICAL, n, weight == NULL);
    if (!f)
        return fc_error_set(err, FC_ENOMEM, "particle sample: out of memory for %zu particles", n);
    st = build_discrete(f, "particle", weight, wsum, area, hull_perimeter, o, err);
    if (st != FC_OK) {
        fc_feed_free(f);
        return st;
    }
    *out = f;
    return FC_OK;
}

/* Trapezoidal rule for E[g(Z)], Z ~ N(0,1), with step h and nodes in [zlo, zhi].
 * For g analytic and bounded by G in the strip |Im z| < d the error is at most about
 * 2 G e^(d^2/2) / (e^(2 pi d / h) - 1); the step below makes that eps. Returns the node
 * count, or 0 on a bad argument. */
static double trapezoid_step(double sigma, double strip_scale, double eps)
{
    double L = log(2.0 / eps);
    double d = sqrt(2.0 * L); /* best strip for a Gaussian alone */
    if (sigma > 0.0) {
        double dmax = strip_scale / sigma;
        if (dmax < d)
            d = dmax;
    }
    return 2.0 * M_PI * d / (L + 0.5 * d * d);
}

static size_t trapezoid_nodes(double sigma, double strip_scale, double eps, double zlo, double zhi,
                              double **z, double **wt)
{
    *z = *wt = NULL;
    size_t m;
    double h = 0.0;
    if (sigma == 0.0) {
        m = 1;
    } else {
        h = trapezoid_step(sigma, strip_scale, eps);
        m = (size_t)ceil((zhi - zlo) / h) + 1;
    }
    *z = malloc(m * sizeof(double));
    *wt = malloc(m * sizeof(double));
    if (!*z || !*wt) {
        free(*z);
        free(*wt);
        *z = *wt = NULL;
        return 0;
    }
    if (m == 1) {
        (*z)[0] = 0.0;
        (*wt)[0] = 1.0;
        return 1;
    }
    /* Nodes on the lattice k h (symmetric about 0), covering [zlo, zhi]. */
    long k0 = (long)floor(zlo / h), k1 = (long)ceil(zhi / h);
    m = (size_t)(k1 - k0 + 1);
    double *zz = realloc(*z, m * sizeof(double)), *ww = realloc(*wt, m * sizeof(double));
    if (!zz || !ww) {
        free(zz ? zz : *z);
        free(ww ? ww : *wt);
        *z = *wt = NULL;
        return 0;
    }
    *z = zz;
    *wt = ww;
    fc_ksum s = {0, 0};
    for (size_t i = 0; i < m; i++) {
        double zi = (double)(k0 + (long)i) * h;
        zz[i] = zi;
        ww[i] = h * exp(-0.5 * zi * zi) / sqrt(2.0 * M_PI);
        fc_ksum_add(&s, ww[i]);
    }
    double tot = fc_ksum_value(&s);
    for (size_t i = 0; i < m; i++)
        ww[i] /= tot;
    return m;
}

/* The lognormal parameters within the ranges where the nodes and the mean area are finite. */
static fc_status check_lognormal(double mu_a, double sigma_a, double mu_s, double sigma_s,
                                 fc_error *err)
{
    if (!isfinite(mu_a) || fabs(mu_a) > 690.0)
        return fc_error_set(
            err, FC_EINVAL,
            "lognormal area: mu_A = %g is invalid: it must be finite, |mu_A| <= 690", mu_a);
    if (!isfinite(sigma_a) || sigma_a < 0.0 || sigma_a > 8.0)
        return fc_error_set(err, FC_EINVAL,
                            "lognormal area: sigma_A = %g is invalid: it must be in [0, 8]",
                            sigma_a);
    if (!isfinite(mu_s) || mu_s > 50.0 || mu_s < -690.0)
        return fc_error_set(err, FC_EINVAL,
                            "lognormal shape: mu_s = %g is invalid: it must be in [-690, 50]",
                            mu_s);
    if (!isfinite(sigma_s) || sigma_s < 0.0 || sigma_s > 8.0)
        return fc_error_set(err, FC_EINVAL,
                            "lognormal shape: sigma_s = %g is invalid: it must be in [0, 8]",
                            sigma_s);
    if (mu_a + 0.5 * sigma_a * sigma_a > 700.0)
        return fc_error_set(err, FC_EINVAL, "lognormal area: mean area exp(%g) overflows",
                            mu_a + 0.5 * sigma_a * sigma_a);
    return FC_OK;
}

/* The nodes of the product grid (area nodes za, wa, shape nodes s, ws): c = 1 + a + kappa s
 * sqrt(a) with the area-measure weight w and the number-measure weight v. */
static void lognormal_nodes(fc_feed *f, double sigma_a, double kappa, size_t na, const double *za,
                            const double *wa, size_t ns, const double *s, const double *ws)
{
    /* Number measure: a = exp(-sigma^2/2 + sigma z), weight phi(z); area measure: weight
     * phi(z) a, normalised (E[a] = 1). */
    fc_ksum aw = {0, 0};
    for (size_t i = 0; i < na; i++)
        fc_ksum_add(&aw, wa[i] * exp(-0.5 * sigma_a * sigma_a + sigma_a * za[i]));
    double awsum = fc_ksum_value(&aw);
    size_t j = 0;
    for (size_t i = 0; i < na; i++) {
        double a = exp(-0.5 * sigma_a * sigma_a + sigma_a * za[i]);
        double kra = kappa * sqrt(a);
        double wai = wa[i] * a / awsum;
        for (size_t k = 0; k < ns; k++, j++) {
            f->c[j] = 1.0 + a + kra * s[k];
            f->w[j] = wai * ws[k];
            f->v[j] = wa[i] * ws[k];
        }
    }
}

fc_status fc_feed_lognormal(double mu_a, double sigma_a, double mu_s, double sigma_s,
                            const fc_feed_options *opt, fc_feed **out, fc_error *err)
{
    if (!out)
        return fc_error_set(err, FC_EINVAL, "fc_feed_lognormal: out is NULL");
    *out = NULL;
    fc_feed_options tmp;
    const fc_feed_options *o = &tmp;
    fc_status st = take_options(opt, &tmp, err);
    if (st != FC_OK)
        return st;
    st = check_lognormal(mu_a, sigma_a, mu_s, sigma_s, err);
    if (st != FC_OK)
        return st;
    /* With a = A / Abar, Abar = exp(mu_A + sigma_A^2/2), s = 1 + t:
     *   c = 1 + a + P Pbar / (2 pi Abar) = 1 + a + kappa s sqrt(a),
     *   kappa = 2 E[s] E[sqrt(a)] = 2 (1 + exp(mu_s + sigma_s^2/2)) exp(-sigma_A^2/8).
     * mu_A drops out: the fractions are scale free. */
    double sbar = 1.0 + exp(mu_s + 0.5 * sigma_s * sigma_s);
    double kappa = 2.0 * sbar * exp(-sigma_a * sigma_a / 8.0);
    /* Tails: P(|Z| > zmax) <= eps / 4. */
    double zmax = gsl_cdf_ugaussian_Qinv(o->quad_eps / 8.0);
    /* Strips of analyticity in which Re c >= 1 (so |exp(-omega c)| <= 1, |1/c| <= 1):
     * arg a <= pi/2 and arg s <= arg t <= pi/4, i.e. |Im z_a| < pi/(2 sigma_A),
     * |Im z_s| < pi/(4 sigma_s). Half the error target for each dimension. */
    double *za, *wa, *zs, *ws;
    size_t na =
        trapezoid_nodes(sigma_a, M_PI / 2.0, 0.5 * o->quad_eps, -zmax, zmax + sigma_a, &za, &wa);
    size_t ns = trapezoid_nodes(sigma_s, M_PI / 4.0, 0.5 * o->quad_eps, -zmax, zmax, &zs, &ws);
    if (na == 0 || ns == 0 || na > SIZE_MAX / ns) {
        free(za);
        free(wa);
        free(zs);
        free(ws);
        return fc_error_set(err, FC_ENOMEM, "lognormal: out of memory for quadrature nodes");
    }
    fc_feed *f = feed_alloc(FC_FEED_LOGNORMAL, na * ns, 0);
    if (!f) {
        free(za);
        free(wa);
        free(zs);
        free(ws);
        return fc_error_set(err, FC_ENOMEM, "lognormal: out of memory for %zu nodes", na * ns);
    }
    fc_ksum ss = {0, 0};
    for (size_t k = 0; k < ns; k++) {
        zs[k] = 1.0 + exp(mu_s + sigma_s * zs[k]); /* from here on zs holds s */
        fc_ksum_add(&ss, ws[k] * zs[k]);
    }
    lognormal_nodes(f, sigma_a, kappa, na, za, wa, ns, zs, ws);
    free(za);
    free(wa);
    free(zs);
    free(ws);
    f->ln_sa = sigma_a;
    f->ln_ms = mu_s;
    f->ln_ss = sigma_s;
    f->ln_kappa = kappa;
    f->ln_eps = o->quad_eps;
    f->mean_area = exp(mu_a + 0.5 * sigma_a * sigma_a);
    f->mean_perimeter = sqrt(4.0 * M_PI) * sbar * exp(0.5 * mu_a + sigma_a * sigma_a / 8.0);
    f->mean_s = fc_ksum_value(&ss); /* s is independent of A: area weighting changes nothing */
    st = feed_finish(f, o, err);
    if (st != FC_OK) {
        fc_feed_free(f);
        return st;
    }
    *out = f;
    return FC_OK;
}

fc_feed_kind fc_feed_get_kind(const fc_feed *f)
{
    return f->kind;
}

size_t fc_feed_ntypes(const fc_feed *f)
{
    return f->n;
}

double fc_feed_mean_area(const fc_feed *f)
{
    return f->mean_area;
}

double fc_feed_mean_perimeter(const fc_feed *f)
{
    return f->mean_perimeter;
}

double fc_feed_mean_shape_factor(const fc_feed *f)
{
    return f->mean_s;
}

const char *fc_feed_kind_name(fc_feed_kind kind)
{
    switch (kind) {
    case FC_FEED_IDENTICAL:
        return "identical";
    case FC_FEED_MIXTURE:
        return "mixture";
    case FC_FEED_LOGNORMAL:
        return "lognormal";
    case FC_FEED_EMPIRICAL:
        return "empirical";
    }
    return "unknown";
}

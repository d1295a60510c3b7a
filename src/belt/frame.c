/* feedcov: the belt monitor, one frame (include/feedcov/belt.h). GPL-3.0-or-later. */
#include <math.h>
#include <stddef.h>

#include <gsl/gsl_cdf.h>

#include "belt_impl.h"

#define PI 3.14159265358979323846

/* Steps of the covariance integral over r in [0, 2 R_max] (trapezoidal; the integrand is
 * smooth but for a kink at each 2 R_i, which 400 steps resolve to well under 1 %). */
#define COV_STEPS 400

void fc_belt_options_default(fc_belt_options *opt)
{
    if (!opt)
        return;
    opt->solidity_min = 0.97;
    opt->level = 0.95;
}

/* The set covariance of a disc of radius R: the area of its intersection with itself moved
 * by r, 2 R^2 acos(r / 2R) - (r / 2) sqrt(4 R^2 - r^2) for r < 2R (Chiu et al., eq. for the
 * disc's set covariance), 0 beyond. */
static double disc_covariance(double R, double r)
{
    if (r >= 2 * R)
        return 0;
    return 2 * R * R * acos(r / (2 * R)) - 0.5 * r * sqrt(4 * R * R - r * r);
}

static int is_free(const fc_belt_blob *b, const fc_belt_options *o)
{
    return b->weight > 0 && b->solidity >= o->solidity_min;
}

/* The particles the covariance integral takes: the free components (or, with none, every
 * component not cut by the frame), each of number weight k_i = weight_i exp(omega c_i), c_i =
 * (A_i + Abar + P_i Pbar / 2 pi) / Abar (eq. 15), Abar and Pbar the k-weighted means, found by
 * fixed-point iteration from the weights alone. Returns Abar (0: no component) and sets
 * *use_free. */
static double feed_means(size_t n, const fc_belt_blob *b, const fc_belt_options *o, double omega,
                         int *use_free, double *pbar_out)
{
    size_t nf = 0;
    for (size_t i = 0; i < n; i++)
        nf += is_free(&b[i], o);
    *use_free = nf > 0;
    double abar = 0, pbar = 0;
    for (int it = 0; it < 20; it++) {
        double sk = 0, ska = 0, skp = 0;
        for (size_t i = 0; i < n; i++) {
            if (b[i].weight <= 0 || (*use_free && !is_free(&b[i], o)))
                continue;
            const double P = b[i].perimeter > 0 ? b[i].perimeter : 2 * sqrt(PI * b[i].area);
            double k = b[i].weight;
            if (*use_free && it > 0)
                k *= exp(omega * (b[i].area + abar + P * pbar / (2 * PI)) / abar);
            sk += k;
            ska += k * b[i].area;
            skp += k * P;
        }
        if (!(sk > 0))
            return 0;
        const double a1 = ska / sk, p1 = skp / sk;
        const int done = it > 0 && fabs(a1 - abar) <= 1e-9 * a1;
        abar = a1;
        pbar = p1;
        if (done || !*use_free)
            break;
    }
    *pbar_out = pbar;
    return abar;
}

/* (1 / F) int (exp(g(h)) - 1 - g(h)) dh over the plane, g(r) = lambda E[gamma(r)] for the
 * particles as discs of the components' areas (weights as feed_means), lambda = omega / Abar:
 * the variance of the vacant fraction over q^2. */
static double vacancy_rel_var(size_t n, const fc_belt_blob *b, const fc_belt_options *o,
                              double omega, double abar, double pbar, int use_free, double F)
{
    double sk = 0, rmax = 0;
    for (size_t i = 0; i < n; i++) {
        if (b[i].weight <= 0 || (use_free && !is_free(&b[i], o)))
            continue;
        const double R = sqrt(b[i].area / PI);
        rmax = R > rmax ? R : rmax;
    }
    if (!(rmax > 0))
        return 0;
    const double lambda = omega / abar, dr = 2 * rmax / COV_STEPS;
    double integral = 0;
    for (int s = 0; s <= COV_STEPS; s++) {
        const double r = s * dr;
        double g = 0;
        sk = 0;
        for (size_t i = 0; i < n; i++) {
            if (b[i].weight <= 0 || (use_free && !is_free(&b[i], o)))
                continue;
            const double P = b[i].perimeter > 0 ? b[i].perimeter : 2 * sqrt(PI * b[i].area);
            const double k =
                b[i].weight *
                (use_free ? exp(omega * (b[i].area + abar + P * pbar / (2 * PI)) / abar) : 1.0);
            sk += k;
            g += k * disc_covariance(sqrt(b[i].area / PI), r);
        }
        g = lambda * g / sk;
        /* exp(g) - 1 - g without cancellation for small g */
        const double f = g < 1e-4 ? g * g / 2 * (1 + g / 3) : expm1(g) - g;
        integral += (s == 0 || s == COV_STEPS ? 0.5 : 1.0) * f * 2 * PI * r;
    }
    return integral * dr / F;
}

static fc_status check_options(const fc_belt_options *o, fc_error *err)
{
    if (!(o->solidity_min > 0 && o->solidity_min <= 1))
        return fc_error_set(err, FC_EINVAL, "belt: solidity threshold %g is outside (0, 1]",
                            o->solidity_min);
    if (!(o->level > 0 && o->level < 1))
        return fc_error_set(err, FC_EINVAL, "belt: level %g is outside (0, 1)", o->level);
    return FC_OK;
}

void fc_belt_interval(fc_belt_frame *f, double level)
{
    const double z = gsl_cdf_ugaussian_Pinv(0.5 + level / 2), q = 1 - f->covered;
    const double lo = f->covered - z * q * f->omega_se, hi = f->covered + z * q * f->omega_se;
    f->omega_lo = lo > 0 ? -log1p(-lo) : 0;
    f->omega_hi = hi < 1 ? -log1p(-hi) : INFINITY;
}

fc_status fc_belt_frame_compute(double frame_area, double covered, size_t n,
                                const fc_belt_blob *blobs, const fc_belt_options *opt,
                                fc_belt_frame *out, fc_error *err)
{
    fc_belt_options o;
    fc_belt_options_default(&o);
    if (opt)
        o = *opt;
    if (!out || (n > 0 && !blobs))
        return fc_error_set(err, FC_EINVAL, "fc_belt_frame_compute: NULL argument");
    fc_status st = check_options(&o, err);
    if (st != FC_OK)
        return st;
    if (!(frame_area > 0) || !isfinite(frame_area))
        return fc_error_set(err, FC_EINVAL, "belt: frame area %g is not > 0", frame_area);
    if (!(covered >= 0) || covered > 1)
        return fc_error_set(err, FC_EINVAL, "belt: covered fraction %g is outside [0, 1]", covered);
    if (covered >= 1)
        return fc_error_set(err, FC_EINVAL,
                            "belt: the frame is covered whole: omega cannot be read (over-fed "
                            "far beyond any optimum)");
    for (size_t i = 0; i < n; i++)
        if (!(blobs[i].area > 0) || !isfinite(blobs[i].area) || !(blobs[i].weight >= 0) ||
            !isfinite(blobs[i].weight) || !(blobs[i].solidity > 0 && blobs[i].solidity <= 1) ||
            !(blobs[i].perimeter >= 0) || !isfinite(blobs[i].perimeter))
            return fc_error_set(err, FC_EINVAL,
                                "belt: component %zu: area %g, perimeter %g, solidity %g, weight "
                                "%g (give area > 0, perimeter >= 0, solidity in (0, 1], weight "
                                ">= 0)",
                                i, blobs[i].area, blobs[i].perimeter, blobs[i].solidity,
                                blobs[i].weight);
    fc_belt_frame f = {0};
    f.frame_area = frame_area;
    f.covered = covered;
    f.omega = -log1p(-covered);
    f.components = n;
    double s_a = 0, s_a2 = 0, s_w = 0;
    for (size_t i = 0; i < n; i++) {
        if (blobs[i].weight <= 0) {
            f.border_components++;
            continue;
        }
        if (!is_free(&blobs[i], &o))
            continue;
        f.free_components++;
        const double wa = blobs[i].weight * blobs[i].area;
        s_a += wa;
        s_a2 += wa * wa;
        s_w += blobs[i].weight;
    }
    f.rho_free = s_a / frame_area;
    f.rho_free_se = sqrt(s_a2) / frame_area;
    f.n_free = s_w;
    f.n_free_per_area = s_w / frame_area;
    int use_free = 0;
    double pbar = 0;
    const double abar = feed_means(n, blobs, &o, f.omega, &use_free, &pbar);
    f.mean_area = use_free ? abar : 0;
    const double rv =
        abar > 0 ? vacancy_rel_var(n, blobs, &o, f.omega, abar, pbar, use_free, frame_area) : 0;
    f.omega_se = sqrt(rv);
    fc_belt_interval(&f, o.level);
    *out = f;
    return FC_OK;
}

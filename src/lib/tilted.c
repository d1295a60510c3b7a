/* feedcov: lognormal integrals of exp(-omega c) with relative accuracy at any omega.
 * GPL-3.0-or-later.
 *
 * The feed's fixed quadrature nodes integrate exp(-omega c) to an absolute accuracy of
 * about quad_eps. Far beyond omega_opt the integral is tiny and made by the lower tails
 * of A and s, which fixed nodes do not reach. Here the integrand is followed instead:
 * with z1, z2 the normal variates of ln A and ln(s - 1), a = A / Abar = exp(-sA^2/2 + sA z1),
 * s = 1 + exp(mu_s + ss z2) and c = 1 + a + kappa s sqrt(a) (eq. 20),
 *   L(z) = -|z|^2 / 2 + p ln a - omega c(z)      (p = 1 area-weighted, 0 number-weighted)
 * is strongly concave (its Hessian is at most -I: c is a sum of exponentials of linear
 * functions of z), so it has one maximum m, found by Newton's method, and
 *   L(z) <= L(m) - |z - m|^2 / 2.
 * The trapezoidal rule on a lattice through m, with steps from the curvature at m and
 * the strip of analyticity (arg a <= pi/2, arg s <= pi/4, as for the fixed nodes), is
 * summed outwards until the terms fall below e^-LCUT of the peak: a relative accuracy
 * whatever the size of the result. */
#include <float.h>
#include <math.h>

#include <gsl/gsl_math.h>

#include "feed_impl.h"
#include "sum.h"
#include "tilted.h"

typedef struct tparams {
    double sa, ms, ss, kappa, omega, p;
} tparams;

/* L and its gradient and Hessian at z. */
static double tl(const tparams *t, const double z[2], double g[2], double H[3])
{
    double la = -0.5 * t->sa * t->sa + t->sa * z[0];
    double a = exp(la), ra = exp(0.5 * la);
    double tt = t->ss > 0.0 || z[1] == 0.0 ? exp(t->ms + t->ss * z[1]) : exp(t->ms);
    double s = 1.0 + tt;
    double ks = t->kappa * s * ra;
    double c = 1.0 + a + ks;
    double L = -0.5 * (z[0] * z[0] + z[1] * z[1]) + t->p * la - t->omega * c;
    if (g) {
        g[0] = -z[0] + t->p * t->sa - t->omega * t->sa * (a + 0.5 * ks);
        g[1] = -z[1] - t->omega * t->kappa * ra * t->ss * tt;
        H[0] = -1.0 - t->omega * t->sa * t->sa * (a + 0.25 * ks);
        H[1] = -t->omega * t->kappa * ra * t->ss * tt * 0.5 * t->sa;
        H[2] = -1.0 - t->omega * t->kappa * ra * t->ss * t->ss * tt;
    }
    return L;
}

/* Newton's method with backtracking for the maximum of a strongly concave L. */
static double tmode(const tparams *t, double z[2], double H[3])
{
    double g[2];
    double L = tl(t, z, g, H);
    for (int it = 0; it < 200; it++) {
        double det = H[0] * H[2] - H[1] * H[1];
        double d0 = -(H[2] * g[0] - H[1] * g[1]) / det;
        double d1 = -(H[0] * g[1] - H[1] * g[0]) / det;
        double step = 1.0;
        double zn[2], gn[2], Hn[3], Ln = -INFINITY;
        for (int bt = 0; bt < 60; bt++) {
            zn[0] = z[0] + step * d0;
            zn[1] = z[1] + step * d1;
            Ln = tl(t, zn, gn, Hn);
            if (Ln >= L - 1e-15 * fabs(L))
                break;
            step *= 0.5;
        }
        double moved = fabs(zn[0] - z[0]) + fabs(zn[1] - z[1]);
        z[0] = zn[0];
        z[1] = zn[1];
        g[0] = gn[0];
        g[1] = gn[1];
        H[0] = Hn[0];
        H[1] = Hn[1];
        H[2] = Hn[2];
        L = Ln;
        if (moved < 1e-13 * (1.0 + fabs(z[0]) + fabs(z[1])))
            break;
    }
    return L;
}

/* Trapezoid step for curvature k in a strip of half-width at most dmax (see feed.c). */
static double tstep(double k, double dmax, double lg)
{
    double d = sqrt(2.0 * lg / k);
    if (dmax < d)
        d = dmax;
    return 2.0 * M_PI * d / (lg + 0.5 * k * d * d);
}

#define LCUT 46.0 /* terms below e^-46 = 1e-20 of the peak are dropped */

/* Sum over one row z1 = fixed of exp(L - Lpeak), marching both ways in z2 from the
 * lattice point nearest the row's own maximum. */
static double trow(const tparams *t, double z1, double m2, double h2, double Lpeak, double *rowmax)
{
    double best = -INFINITY;
    if (t->ss == 0.0) {
        double z[2] = {z1, 0.0};
        best = tl(t, z, NULL, NULL);
        *rowmax = best;
        return exp(best - Lpeak);
    }
    /* The row's maximum: a few Newton steps in z2 (1-D, strongly concave). */
    double zr[2] = {z1, m2}, g[2], H[3];
    for (int it = 0; it < 100; it++) {
        tl(t, zr, g, H);
        double d = -g[1] / H[2];
        zr[1] += d;
        if (fabs(d) < 1e-12 * (1.0 + fabs(zr[1])))
            break;
    }
    long k0 = lround((zr[1] - m2) / h2);
    fc_bsum sum = FC_BSUM_INIT;
    for (int dir = 0; dir < 2; dir++) {
        for (long k = dir == 0 ? k0 : k0 - 1;; k += dir == 0 ? 1 : -1) {
            double z[2] = {z1, m2 + (double)k * h2};
            double L = tl(t, z, NULL, NULL);
            if (L > best)
                best = L;
            fc_bsum_add(&sum, exp(L - Lpeak));
            if (L < Lpeak - LCUT && (dir == 0 ? z[1] > zr[1] : z[1] < zr[1]))
                break;
        }
    }
    *rowmax = best;
    return fc_bsum_value(&sum);
}

double fc_tilted_log_integral(const struct fc_feed *f, double omega, int area_weighted)
{
    tparams t = {f->ln_sa, f->ln_ms, f->ln_ss, f->ln_kappa, omega, area_weighted ? 1.0 : 0.0};
    double lg = log(2.0 / f->ln_eps);
    double m[2] = {area_weighted ? t.sa : 0.0, 0.0}, H[3];
    if (t.sa == 0.0 && t.ss == 0.0) {
        double z[2] = {0.0, 0.0};
        return tl(&t, z, NULL, NULL);
    }
    double Lpeak = tmode(&t, m, H);
    if (t.sa == 0.0)
        m[0] = 0.0;
    if (t.ss == 0.0)
        m[1] = 0.0;
    Lpeak = tl(&t, m, NULL, H);
    double h1 = t.sa > 0.0 ? tstep(-H[0], M_PI / (2.0 * t.sa), lg) : 0.0;
    double h2 = t.ss > 0.0 ? tstep(-H[2], M_PI / (4.0 * t.ss), lg) : 0.0;
    fc_bsum total = FC_BSUM_INIT;
    if (t.sa == 0.0) {
        double rm;
        fc_bsum_add(&total, trow(&t, 0.0, m[1], h2, Lpeak, &rm));
    } else {
        double m2 = m[1];
        for (int dir = 0; dir < 2; dir++) {
            for (long k = dir == 0 ? 0 : -1;; k += dir == 0 ? 1 : -1) {
                double rm;
                double r = trow(&t, m[0] + (double)k * h1, m2, h2, Lpeak, &rm);
                fc_bsum_add(&total, r);
                if (rm < Lpeak - LCUT)
                    break;
            }
        }
    }
    double w =
        (t.sa > 0.0 ? h1 / sqrt(2.0 * M_PI) : 1.0) * (t.ss > 0.0 ? h2 / sqrt(2.0 * M_PI) : 1.0);
    return Lpeak + log(fc_bsum_value(&total) * w);
}

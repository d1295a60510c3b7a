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
 * whatever the size of the result. The terms are formed from L(z) - L(m) computed as
 * such (with expm1, not as a difference of two values of L): at a large omega, L is
 * about -omega (c >= 1), and its rounding would swamp the differences (at omega = 1e20
 * they were lost below 2^-52 x 1e20 = 2e4, the sums came out NaN, and beyond that the
 * walk did not stop). Newton's method starts where the exponential terms of omega c are
 * of order one, not at the prior's centre, so that it converges at any omega. */
#include <float.h>
#include <math.h>
#include <stdlib.h>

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
        g[0] = -z[0] + t->p * t->sa - t->omega * (t->sa * (a + 0.5 * ks));
        g[1] = -z[1] - t->omega * (t->kappa * ra * t->ss * tt);
        H[0] = -1.0 - t->omega * (t->sa * t->sa * (a + 0.25 * ks));
        H[1] = -t->omega * (t->kappa * ra * t->ss * tt * 0.5 * t->sa);
        H[2] = -1.0 - t->omega * (t->kappa * ra * t->ss * t->ss * tt);
    }
    return L;
}

/* The terms of L at a point m, from which L(z) - L(m) is formed without cancellation. */
typedef struct tref {
    double z[2];
    double wa;  /* omega a(m) */
    double wr;  /* omega kappa sqrt(a(m)) */
    double wrt; /* omega kappa sqrt(a(m)) tt(m) */
} tref;

static tref tref_at(const tparams *t, const double m[2])
{
    double la = -0.5 * t->sa * t->sa + t->sa * m[0];
    double tt = t->ss > 0.0 || m[1] == 0.0 ? exp(t->ms + t->ss * m[1]) : exp(t->ms);
    tref r = {{m[0], m[1]}, t->omega * exp(la), t->omega * (t->kappa * exp(0.5 * la)), 0.0};
    r.wrt = t->omega * (t->kappa * exp(0.5 * la) * tt);
    return r;
}

/* L(z) - L(m): with u = z - m, a(z) - a(m) = a(m) expm1(sa u0), sqrt(a) s - sqrt(a(m)) s(m)
 * = sqrt(a(m)) (expm1(sa u0 / 2) + tt(m) expm1(sa u0 / 2 + ss u1)). */
static double tdiff(const tparams *t, const tref *r, const double z[2])
{
    double u0 = z[0] - r->z[0], u1 = z[1] - r->z[1];
    double quad = -0.5 * (u0 * (z[0] + r->z[0]) + u1 * (z[1] + r->z[1]));
    double e = r->wa * expm1(t->sa * u0) + r->wr * expm1(0.5 * t->sa * u0) +
               r->wrt * expm1(0.5 * t->sa * u0 + t->ss * u1);
    return quad + t->p * t->sa * u0 - e;
}

/* A starting point for Newton's method: where omega a and omega kappa sqrt(a) s are at
 * most about 1 (and, without spread in area, omega kappa ss tt), else the prior's centre. */
static void tstart(const tparams *t, double z[2])
{
    if (t->sa > 0.0) {
        double s0 = 1.0 + exp(t->ms);
        double la = fmin(-log(t->omega), -2.0 * (log(t->omega) + log(t->kappa * s0)));
        double z0 = (la + 0.5 * t->sa * t->sa) / t->sa;
        if (z0 < z[0])
            z[0] = z0;
    } else if (t->ss > 0.0) {
        double z1 = -(log(t->omega) + log(t->kappa * t->ss) + t->ms) / t->ss;
        if (z1 < z[1])
            z[1] = z1;
    }
}

/* Newton's method with backtracking for the maximum of a strongly concave L. A step is
 * taken when L does not decrease, judged by L(zn) - L(z) formed as such (tdiff): L itself
 * is about -omega, and its rounding at a large omega would accept any step. */
static void tmode(const tparams *t, double z[2], double H[3])
{
    double g[2];
    tl(t, z, g, H);
    for (int it = 0; it < 200; it++) {
        double det = H[0] * H[2] - H[1] * H[1];
        double d0 = -(H[2] * g[0] - H[1] * g[1]) / det;
        double d1 = -(H[0] * g[1] - H[1] * g[0]) / det;
        if (!isfinite(d0) || !isfinite(d1))
            break;
        tref r = tref_at(t, z);
        double tol = 1e-14 * (1.0 + z[0] * z[0] + z[1] * z[1]);
        double step = 1.0;
        double zn[2], gn[2], Hn[3];
        int found = 0;
        for (int bt = 0; bt < 80 && !found; bt++) {
            zn[0] = z[0] + step * d0;
            zn[1] = z[1] + step * d1;
            double D = tdiff(t, &r, zn);
            tl(t, zn, gn, Hn);
            found = D >= -tol && isfinite(gn[0]) && isfinite(gn[1]) && isfinite(Hn[0]) &&
                    isfinite(Hn[1]) && isfinite(Hn[2]);
            step *= 0.5;
        }
        if (!found)
            break; /* no better point along the Newton direction: at the maximum */
        double moved = fabs(zn[0] - z[0]) + fabs(zn[1] - z[1]);
        z[0] = zn[0];
        z[1] = zn[1];
        g[0] = gn[0];
        g[1] = gn[1];
        H[0] = Hn[0];
        H[1] = Hn[1];
        H[2] = Hn[2];
        if (moved < 1e-13 * (1.0 + fabs(z[0]) + fabs(z[1])))
            break;
    }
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
#define TMAX_STEPS 1000000L

/* Sum over one row z1 = fixed of exp(L - L(m)), marching both ways in z2 from the
 * lattice point nearest the row's own maximum; *rowmax is the row's largest L - L(m). */
static double trow(const tparams *t, const tref *r, double z1, double h2, double *rowmax)
{
    const double m2 = r->z[1];
    double best = -INFINITY;
    if (t->ss == 0.0) {
        double z[2] = {z1, 0.0};
        best = tdiff(t, r, z);
        *rowmax = best;
        return exp(best);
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
    if (!isfinite(zr[1]))
        zr[1] = m2;
    long k0 = lround((zr[1] - m2) / h2);
    fc_bsum sum = FC_BSUM_INIT;
    for (int dir = 0; dir < 2; dir++) {
        for (long k = dir == 0 ? k0 : k0 - 1;; k += dir == 0 ? 1 : -1) {
            double z[2] = {z1, m2 + (double)k * h2};
            double D = tdiff(t, r, z);
            if (D > best)
                best = D;
            fc_bsum_add(&sum, exp(D));
            if (!(D >= -LCUT) && (dir == 0 ? z[1] > zr[1] : z[1] < zr[1]))
                break;
            if (labs(k - k0) > TMAX_STEPS)
                break; /* a safeguard: the terms fall off like a Gaussian's long before */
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
    tstart(&t, m);
    tmode(&t, m, H);
    if (t.sa == 0.0)
        m[0] = 0.0;
    if (t.ss == 0.0)
        m[1] = 0.0;
    double Lpeak = tl(&t, m, NULL, H);
    tref r = tref_at(&t, m);
    double h1 = t.sa > 0.0 ? tstep(-H[0], M_PI / (2.0 * t.sa), lg) : 0.0;
    double h2 = t.ss > 0.0 ? tstep(-H[2], M_PI / (4.0 * t.ss), lg) : 0.0;
    if (!isfinite(Lpeak) || !isfinite(m[0]) || !isfinite(m[1]) || !(t.sa == 0.0 || h1 > 0.0) ||
        !(t.ss == 0.0 || h2 > 0.0) || !isfinite(h1) || !isfinite(h2))
        return Lpeak < 0.0 ? -INFINITY : NAN; /* -inf: omega c overflows (omega near DBL_MAX) */
    fc_bsum total = FC_BSUM_INIT;
    if (t.sa == 0.0) {
        double rm;
        fc_bsum_add(&total, trow(&t, &r, 0.0, h2, &rm));
    } else {
        for (int dir = 0; dir < 2; dir++) {
            for (long k = dir == 0 ? 0 : -1;; k += dir == 0 ? 1 : -1) {
                double rm;
                fc_bsum_add(&total, trow(&t, &r, m[0] + (double)k * h1, h2, &rm));
                if (!(rm >= -LCUT) || labs(k) > TMAX_STEPS)
                    break;
            }
        }
    }
    double w =
        (t.sa > 0.0 ? h1 / sqrt(2.0 * M_PI) : 1.0) * (t.ss > 0.0 ? h2 / sqrt(2.0 * M_PI) : 1.0);
    return Lpeak + log(fc_bsum_value(&total) * w);
}

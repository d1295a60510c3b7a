/* feedcov: lognormal feeds against nested adaptive quadrature (GSL QAGI in the original
 * variables ln A and ln(s - 1), not the trapezoidal nodes of the library), and against
 * the identical-particle closed form for sigma = 0 and 1e-9. GPL-3.0-or-later. */
#include <float.h>
#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include "feedcov/feed.h"
#include "feedcov/predict.h"
#include "testutil.h"
#include "tilted.h"

typedef struct lnref {
    double mu_a, sig_a, mu_s, sig_s;
    double abar, pbar;
    double omega;
    int what; /* 0: A e^{-wc}, 1: A (1-e^{-wc})/c, 2: e^{-wc}, 3: A e^{-wc}(1 - wc), 4: A/c */
    double x; /* current ln A in the inner integral */
    gsl_integration_workspace *wi, *wo;
} lnref;

static double normal_pdf(double x, double mu, double sig)
{
    double z = (x - mu) / sig;
    return exp(-0.5 * z * z) / (sig * sqrt(2 * M_PI));
}

static double inner_fn(double y, void *p)
{
    lnref *r = p;
    double A = exp(r->x), s = 1 + exp(y);
    double P = s * sqrt(4 * M_PI * A);
    double c = 1 + A / r->abar + P * r->pbar / (2 * M_PI * r->abar); /* eq. 20 */
    double wc = r->omega * c, g;
    switch (r->what) {
    case 0:
        g = A * exp(-wc);
        break;
    case 1:
        g = A * -expm1(-wc) / c;
        break;
    case 2:
        g = exp(-wc);
        break;
    case 3:
        g = A * exp(-wc) * (1 - wc);
        break;
    default:
        g = A / c;
        break;
    }
    return normal_pdf(y, r->mu_s, r->sig_s) * g;
}

static double outer_fn(double x, void *p)
{
    lnref *r = p;
    r->x = x;
    gsl_function F = {inner_fn, r};
    double res, abserr;
    gsl_integration_qag(&F, r->mu_s - 12 * r->sig_s, r->mu_s + 12 * r->sig_s, 1e-300, 1e-12, 200,
                        GSL_INTEG_GAUSS61, r->wi, &res, &abserr);
    return normal_pdf(x, r->mu_a, r->sig_a) * res;
}

static double ref_integral(lnref *r, int what, double omega)
{
    r->what = what;
    r->omega = omega;
    gsl_function F = {outer_fn, r};
    double res, abserr;
    gsl_integration_qag(&F, r->mu_a - 12 * r->sig_a, r->mu_a + r->sig_a * r->sig_a + 12 * r->sig_a,
                        1e-300, 1e-12, 200, GSL_INTEG_GAUSS61, r->wo, &res, &abserr);
    return res;
}

/* ln of E[A/Abar exp(-omega c)] (what 0) or E[exp(-omega c)] (what 2) in the normal
 * variates z1 = (ln A - mu_A)/sigma_A, z2 = (ln(s-1) - mu_s)/sigma_s: the log-integrand is
 * 1-strongly concave, so after a grid search for its peak m, the box m +- 12 holds all
 * but e^-72 of the integral; nested adaptive quadrature (GSL QAG, 61 points) over it. */
typedef struct boxref {
    lnref *r;
    int what;
    double z1, lpeak;
    gsl_integration_workspace *wi;
    double m2;
} boxref;

static double box_logf(const boxref *b, double z1, double z2)
{
    const lnref *r = b->r;
    double A = exp(r->mu_a + r->sig_a * z1), s = 1 + exp(r->mu_s + r->sig_s * z2);
    double P = s * sqrt(4 * M_PI * A);
    double c = 1 + A / r->abar + P * r->pbar / (2 * M_PI * r->abar);
    return -0.5 * (z1 * z1 + z2 * z2) - log(2 * M_PI) + (b->what == 0 ? log(A / r->abar) : 0) -
           r->omega * c;
}

static double box_inner(double z2, void *p)
{
    boxref *b = p;
    return exp(box_logf(b, b->z1, z2) - b->lpeak);
}

static double box_outer(double z1, void *p)
{
    boxref *b = p;
    b->z1 = z1;
    gsl_function F = {box_inner, b};
    double res, abserr;
    gsl_integration_qag(&F, b->m2 - 12, b->m2 + 12, 0, 1e-13, 200, GSL_INTEG_GAUSS61, b->wi, &res,
                        &abserr);
    return res;
}

static double ref_log_tail(lnref *r, int what, double omega)
{
    boxref b = {r, what, 0, -INFINITY, r->wi, 0};
    r->omega = omega;
    double m1 = 0;
    for (double z1 = -40; z1 <= 40; z1 += 0.25)
        for (double z2 = -40; z2 <= 40; z2 += 0.25) {
            double l = box_logf(&b, z1, z2);
            if (l > b.lpeak) {
                b.lpeak = l;
                m1 = z1;
                b.m2 = z2;
            }
        }
    gsl_function F = {box_outer, &b};
    double res, abserr;
    gsl_integration_qag(&F, m1 - 12, m1 + 12, 0, 1e-13, 200, GSL_INTEG_GAUSS61, r->wo, &res,
                        &abserr);
    return b.lpeak + log(res);
}

static void check_lognormal(double mu_a, double sig_a, double mu_s, double sig_s, double tol)
{
    lnref r = {mu_a, sig_a, mu_s, sig_s, 0, 0, 0, 0, 0, NULL, NULL};
    r.wi = gsl_integration_workspace_alloc(1000);
    r.wo = gsl_integration_workspace_alloc(1000);
    r.abar = exp(mu_a + sig_a * sig_a / 2);
    r.pbar =
        sqrt(4 * M_PI) * (1 + exp(mu_s + sig_s * sig_s / 2)) * exp(mu_a / 2 + sig_a * sig_a / 8);
    fc_feed *f;
    fc_error err;
    fc_status st = fc_feed_lognormal(mu_a, sig_a, mu_s, sig_s, NULL, &f, &err);
    CHECK(st == FC_OK, "lognormal (%g,%g,%g,%g) accepted", mu_a, sig_a, mu_s, sig_s);
    if (st != FC_OK)
        return;
    char what[160];
    fc_prediction pr;
    CHECK_OK(fc_predict(f, NULL, &pr, &err));
    /* omega_opt: the reference slope must change sign across omega_opt (1 -+ 1e-11). */
    double wref = pr.omega_opt;
    double slo = ref_integral(&r, 3, wref * (1 - 1e-11)),
           shi = ref_integral(&r, 3, wref * (1 + 1e-11));
    CHECK(slo > 0 && shi < 0,
          "LN(%g,%g,%g,%g): reference slope changes sign within 1e-11 of omega_opt (%.3g, %.3g)",
          mu_a, sig_a, mu_s, sig_s, slo, shi);
    snprintf(what, sizeof what, "LN(%g,%g,%g,%g) rho_free_max", mu_a, sig_a, mu_s, sig_s);
    CHECK_REL(pr.rho_free_max, wref * ref_integral(&r, 0, wref) / r.abar, tol, what);
    snprintf(what, sizeof what, "LN(%g,%g,%g,%g) rho_stick_max", mu_a, sig_a, mu_s, sig_s);
    CHECK_REL(pr.rho_stick_max, ref_integral(&r, 4, 0) / r.abar, tol, what);
    const double oms[] = {1e-12, 1e-4, 0.05, pr.omega_opt, 0.5, 3.0, 30.0, 1e3};
    for (size_t i = 0; i < sizeof oms / sizeof oms[0]; i++) {
        double om = oms[i];
        fc_point p;
        CHECK_OK(fc_predict_at(f, om, &p, &err));
        /* rho_free and n_free: relative accuracy however small they are (the reference
         * follows the peak of the integrand). */
        double rf = exp(log(om) + ref_log_tail(&r, 0, om)), nf = exp(ref_log_tail(&r, 2, om));
        snprintf(what, sizeof what, "LN(%g,%g,%g,%g) rho_free(%g)", mu_a, sig_a, mu_s, sig_s, om);
        CHECK_REL(p.rho_free, rf, tol, what);
        snprintf(what, sizeof what, "LN(%g,%g,%g,%g) rho_stick(%g)", mu_a, sig_a, mu_s, sig_s, om);
        CHECK_REL(p.rho_stick, ref_integral(&r, 1, om) / r.abar, tol, what);
        snprintf(what, sizeof what, "LN(%g,%g,%g,%g) n_free(%g)", mu_a, sig_a, mu_s, sig_s, om);
        CHECK_REL(p.n_free, nf, tol, what);
    }
    fc_feed_free(f);
    gsl_integration_workspace_free(r.wi);
    gsl_integration_workspace_free(r.wo);
}

static void check_degenerate(double sig, double mu_s)
{
    /* sigma_A = sigma_s = sig (0 or 1e-9): identical particles of s = 1 + exp(mu_s). */
    double s = 1 + exp(mu_s);
    fc_feed *f, *g;
    fc_error err;
    fc_status st = fc_feed_lognormal(2.0, sig, mu_s, sig, NULL, &f, &err);
    CHECK(st == FC_OK, "LN sigma=%g mu_s=%g ok", sig, mu_s);
    if (st != FC_OK)
        return;
    CHECK_OK(fc_feed_identical(s, &g, &err));
    fc_prediction a, b;
    CHECK(fc_predict(f, NULL, &a, &err) == FC_OK, "LN sigma=%g mu_s=%g predicted", sig, mu_s);
    CHECK(fc_predict(g, NULL, &b, &err) == FC_OK, "identical s=%g predicted", s);
    char what[96];
    snprintf(what, sizeof what, "sigma=%g mu_s=%g omega_opt = identical", sig, mu_s);
    CHECK_REL(a.omega_opt, b.omega_opt, 1e-9, what);
    snprintf(what, sizeof what, "sigma=%g mu_s=%g rho_free_max = identical", sig, mu_s);
    CHECK_REL(a.rho_free_max, b.rho_free_max, 1e-9, what);
    snprintf(what, sizeof what, "sigma=%g mu_s=%g rho_stick_max = identical", sig, mu_s);
    CHECK_REL(a.rho_stick_max, b.rho_stick_max, 1e-9, what);
    snprintf(what, sizeof what, "sigma=%g mu_s=%g rho_stick_at_opt = identical", sig, mu_s);
    CHECK_REL(a.at_opt.rho_stick, b.at_opt.rho_stick, 1e-9, what);
    for (double om = 1e-12; om <= 1e8; om *= 100) {
        fc_point x, y;
        CHECK_OK(fc_predict_at(f, om, &x, &err));
        CHECK_OK(fc_predict_at(g, om, &y, &err));
        snprintf(what, sizeof what, "sigma=%g rho_stick(%g) = identical", sig, om);
        CHECK_REL(x.rho_stick, y.rho_stick, 1e-9, what);
        snprintf(what, sizeof what, "sigma=%g n_stick(%g) = identical", sig, om);
        CHECK_REL(x.n_stick, y.n_stick, 1e-9, what);
        if (y.rho_free > 1e-250) {
            snprintf(what, sizeof what, "sigma=%g rho_free(%g) = identical", sig, om);
            CHECK_REL(x.rho_free, y.rho_free, 1e-9, what);
        }
    }
    fc_feed_free(f);
    fc_feed_free(g);
}

static void test_extremes(void)
{
    /* Invariants across sigma in [0, 4] and omega in [1e-12, 1e8]. */
    const double sigs[] = {0, 1e-9, 0.3, 1, 2, 4};
    int bad = 0, nonfinite = 0, nonmono = 0, total = 0;
    for (size_t i = 0; i < 6; i++)
        for (size_t j = 0; j < 6; j++) {
            fc_feed *f;
            fc_error err;
            if (fc_feed_lognormal(0, sigs[i], -2.1, sigs[j], NULL, &f, &err) != FC_OK) {
                bad++;
                continue;
            }
            fc_prediction pr;
            if (fc_predict(f, NULL, &pr, &err) != FC_OK || !isfinite(pr.omega_opt) ||
                !(pr.rho_free_max > 0) || !(pr.rho_stick_max < 0.25 + 1e-15))
                bad++;
            double prev = 0;
            for (double lw = -12; lw <= 8.0001; lw += 0.25) {
                double om = pow(10, lw);
                fc_point p;
                CHECK_OK(fc_predict_at(f, om, &p, &err));
                total++;
                if (!isfinite(p.rho_free) || !isfinite(p.rho_stick) || !isfinite(p.n_free) ||
                    !isfinite(p.n_stick))
                    nonfinite++;
                if (!(p.rho_free <= om && p.rho_free <= p.rho_stick * (1 + 1e-14) &&
                      p.rho_stick <= pr.rho_stick_max * (1 + 1e-14) && p.rho_free >= 0 &&
                      p.rho_free <= pr.rho_free_max * (1 + 1e-12))) {
                    bad++;
                    printf("  sigma (%g, %g) omega %g: rho_free %.17g rho_stick %.17g max %.17g "
                           "%.17g\n",
                           sigs[i], sigs[j], om, p.rho_free, p.rho_stick, pr.rho_free_max,
                           pr.rho_stick_max);
                }
                if (p.rho_stick < prev)
                    nonmono++;
                prev = p.rho_stick;
            }
            fc_feed_free(f);
        }
    CHECK(nonfinite == 0, "sigma 0..4 x omega 1e-12..1e8: %d non-finite of %d", nonfinite, total);
    CHECK(bad == 0, "sigma 0..4 x omega grid: %d points break the inequalities", bad);
    CHECK(nonmono == 0, "sigma 0..4: rho_stick monotone (%d decreases)", nonmono);
}

/* omega from 1e8 to near DBL_MAX (issue 7: --omega 1e20 gave NaN, 1e23 and beyond did
 * not return): every output finite and in range, and the tilted integrals, in logs,
 * within their bounds: ln E[exp(-omega c)] <= -omega (c >= 1), >= -omega E[c] (Jensen),
 * and falling at least as fast as -omega. */
static void test_huge_omega(void)
{
    const double sigs[] = {0, 1e-9, 0.3, 1, 2, 4};
    int nonfinite = 0, range = 0, bounds = 0, total = 0;
    for (size_t i = 0; i < 6; i++)
        for (size_t j = 0; j < 6; j++) {
            fc_feed *f;
            fc_error err;
            if (fc_feed_lognormal(0, sigs[i], -2.1, sigs[j], NULL, &f, &err) != FC_OK) {
                range++;
                continue;
            }
            double abar = fc_feed_mean_area(f), pbar = fc_feed_mean_perimeter(f);
            double mean_c = 2.0 + pbar * pbar / (2.0 * M_PI * abar);
            double prev_w = 0, prev_l[2] = {0, 0}, prev_nstick = INFINITY;
            for (double lw = 8; lw <= 308.01; lw += 7.5) {
                double om = lw > 308 ? DBL_MAX / 4 : pow(10, lw);
                fc_point p;
                total++;
                if (fc_predict_at(f, om, &p, &err) != FC_OK || !isfinite(p.rho_free) ||
                    !isfinite(p.rho_stick) || !isfinite(p.n_free) || !isfinite(p.n_stick)) {
                    nonfinite++;
                    continue;
                }
                if (!(p.rho_free >= 0 && p.n_free >= 0 && p.n_stick >= 0 &&
                      p.rho_free <= p.rho_stick && p.n_stick <= prev_nstick && p.rho_stick > 0 &&
                      p.rho_stick <= 0.25))
                    range++;
                prev_nstick = p.n_stick;
                if (om > 1e300)
                    continue;
                for (int aw = 0; aw < 2; aw++) {
                    double l = fc_tilted_log_integral(f, om, aw);
                    int ok = isfinite(l) && l <= -om * (1 - 1e-15) &&
                             (aw || l >= -om * mean_c * (1 + 1e-9)) &&
                             (prev_w == 0 || l <= prev_l[aw] - (om - prev_w) * (1 - 1e-12));
                    if (!ok) {
                        bounds++;
                        printf("  sigma (%g, %g) omega %g %s: ln integral %.17g\n", sigs[i],
                               sigs[j], om, aw ? "area-weighted" : "number-weighted", l);
                    }
                    prev_l[aw] = l;
                }
                prev_w = om;
            }
            fc_feed_free(f);
        }
    CHECK(nonfinite == 0, "omega 1e8..DBL_MAX/4: %d of %d points not computed or not finite",
          nonfinite, total);
    CHECK(range == 0, "omega 1e8..DBL_MAX/4: %d points out of range", range);
    CHECK(bounds == 0, "omega 1e8..1e300: %d tilted integrals outside their bounds", bounds);
}

static void test_bad_input(void)
{
    fc_feed *f;
    fc_error err;
    CHECK(fc_feed_lognormal(3.9, -0.1, -2.1, 0.6, NULL, &f, &err) == FC_EINVAL &&
              strstr(err.msg, "sigma_A = -0.1"),
          "negative sigma_A refused: %s", err.msg);
    CHECK(fc_feed_lognormal(3.9, 0.6, -2.1, NAN, NULL, &f, &err) == FC_EINVAL &&
              strstr(err.msg, "sigma_s"),
          "NaN sigma_s refused: %s", err.msg);
    CHECK(fc_feed_lognormal(INFINITY, 0.6, -2.1, 0.6, NULL, &f, &err) == FC_EINVAL,
          "infinite mu_A refused");
    CHECK(fc_feed_lognormal(3.9, 9, -2.1, 0.6, NULL, &f, &err) == FC_EINVAL, "sigma_A 9 refused");
}

int main(int argc, char **argv)
{
    (void)argv;
    fc_test_verbose = argc > 1;
    gsl_set_error_handler_off();
    setvbuf(stdout, NULL, _IONBF, 0);
    check_lognormal(3.9, 0.6, -2.1, 0.62, 1e-11); /* the paper's HDPE sample */
    check_lognormal(0.0, 0.1, -2.1, 0.1, 1e-11);
    check_lognormal(1.0, 1.5, 0.5, 0.3, 1e-11);
    check_lognormal(0.0, 4.0, -2.1, 0.62, 1e-11);
    check_lognormal(0.0, 0.6, -1.0, 4.0, 1e-11);
    check_lognormal(0.0, 4.0, -1.0, 4.0, 1e-11);
    check_degenerate(0.0, -2.1);
    check_degenerate(1e-9, -2.1);
    check_degenerate(0.0, 3.9); /* s = 50.4 */
    check_degenerate(1e-9, 3.9);
    check_degenerate(1e-9, -600); /* s = 1 to the last digit */
    test_extremes();
    test_huge_omega();
    test_bad_input();
    return fc_test_summary("test_lognormal");
}

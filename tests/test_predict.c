/* feedcov: predictor tests for identical and mixture feeds, against references computed
 * another way: pairwise overlap probabilities (eqs. 11-12) in long double, brute-force
 * geometric sums (eq. 26), long-double bisection for omega_opt. GPL-3.0-or-later. */
#include <float.h>
#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_errno.h>

#include "feedcov/feed.h"
#include "feedcov/predict.h"
#include "testutil.h"

#define PI_L 3.141592653589793238462643383279502884L

/* Reference mixture in long double: c_i from the pairwise probabilities of eq. 12,
 * p_i A_plane = sum_j k_j (A_i + A_j + P_i P_j / 2 pi), divided by Abar. */
typedef struct ref_mix {
    int n;
    long double k[64], A[64], P[64], c[64], w[64];
    long double abar;
} ref_mix;

static void ref_init(ref_mix *r, int n, const double *k, const double *A, const double *P)
{
    long double ks = 0;
    r->n = n;
    for (int i = 0; i < n; i++)
        ks += k[i];
    r->abar = 0;
    for (int i = 0; i < n; i++) {
        r->k[i] = k[i] / ks;
        r->A[i] = A[i];
        r->P[i] = P[i];
        r->abar += r->k[i] * r->A[i];
    }
    for (int i = 0; i < n; i++) {
        long double s = 0;
        for (int j = 0; j < n; j++)
            s += r->k[j] * (r->A[i] + r->A[j] + r->P[i] * r->P[j] / (2 * PI_L));
        r->c[i] = s / r->abar;
        r->w[i] = r->k[i] * r->A[i] / r->abar;
    }
}

static long double ref_free(const ref_mix *r, long double om)
{
    long double s = 0;
    for (int i = 0; i < r->n; i++)
        s += r->w[i] * om * expl(-om * r->c[i]);
    return s;
}

static long double ref_slope(const ref_mix *r, long double om)
{
    long double s = 0;
    for (int i = 0; i < r->n; i++)
        s += r->w[i] * expl(-om * r->c[i]) * (1 - om * r->c[i]);
    return s;
}

static long double ref_stick(const ref_mix *r, long double om)
{
    long double s = 0;
    for (int i = 0; i < r->n; i++)
        s += r->w[i] * -expm1l(-om * r->c[i]) / r->c[i];
    return s;
}

static long double ref_nfree(const ref_mix *r, long double om)
{
    long double s = 0;
    for (int i = 0; i < r->n; i++)
        s += r->k[i] * expl(-om * r->c[i]);
    return s;
}

/* Global maximum of rho_free: dense scan in log omega, then bisection on the slope. */
static long double ref_omega_opt(const ref_mix *r, int *nmax)
{
    long double cmin = r->c[0], cmax = r->c[0];
    for (int i = 0; i < r->n; i++) {
        if (r->w[i] <= 0)
            continue;
        if (r->c[i] < cmin)
            cmin = r->c[i];
        if (r->c[i] > cmax)
            cmax = r->c[i];
    }
    long double lo = logl(0.01L / cmax), hi = logl(10.0L / cmin);
    int N = 20000;
    long double best = 0, bestv = -1;
    *nmax = 0;
    long double xa = lo, sa = ref_slope(r, expl(lo));
    for (int i = 1; i <= N; i++) {
        long double xb = lo + (hi - lo) * i / N;
        long double sb = ref_slope(r, expl(xb));
        if (sa > 0 && sb <= 0) {
            long double a = expl(xa), b = expl(xb);
            for (int it = 0; it < 200; it++) {
                long double m = 0.5L * (a + b);
                if (ref_slope(r, m) > 0)
                    a = m;
                else
                    b = m;
            }
            long double root = 0.5L * (a + b);
            long double v = ref_free(r, root);
            (*nmax)++;
            if (v > bestv) {
                bestv = v;
                best = root;
            }
        }
        xa = xb;
        sa = sb;
    }
    return best;
}

static void check_mixture(const char *name, int n, const double *k, const double *A,
                          const double *P, double tol)
{
    fc_feed *f;
    fc_error err;
    fc_status st = fc_feed_mixture((size_t)n, k, A, P, NULL, &f, &err);
    CHECK(st == FC_OK, "%s: mixture accepted (%s)", name, st == FC_OK ? "" : err.msg);
    if (st != FC_OK)
        return;
    ref_mix r;
    ref_init(&r, n, k, A, P);
    int nmax;
    long double wopt = ref_omega_opt(&r, &nmax);
    fc_prediction pr;
    st = fc_predict(f, NULL, &pr, &err);
    CHECK(st == FC_OK, "%s: predict ok", name);
    char what[160];
    snprintf(what, sizeof what, "%s omega_opt", name);
    CHECK_REL(pr.omega_opt, (double)wopt, 1e-12, what);
    snprintf(what, sizeof what, "%s rho_free_max", name);
    CHECK_REL(pr.rho_free_max, (double)ref_free(&r, wopt), tol, what);
    snprintf(what, sizeof what, "%s rho_stick_at_opt", name);
    CHECK_REL(pr.at_opt.rho_stick, (double)ref_stick(&r, wopt), tol, what);
    long double smax = 0;
    for (int i = 0; i < n; i++)
        smax += r.w[i] / r.c[i];
    snprintf(what, sizeof what, "%s rho_stick_max", name);
    CHECK_REL(pr.rho_stick_max, (double)smax, tol, what);
    CHECK(pr.n_local_maxima == nmax, "%s: %d local maxima (reference %d)", name, pr.n_local_maxima,
          nmax);
    const double oms[] = {1e-12, 1e-6, 0.01, 0.3, 1.0, 7.0};
    for (size_t i = 0; i < sizeof oms / sizeof oms[0]; i++) {
        fc_point p;
        CHECK_OK(fc_predict_at(f, oms[i], &p, &err));
        snprintf(what, sizeof what, "%s rho_free(%g)", name, oms[i]);
        CHECK_REL(p.rho_free, (double)ref_free(&r, oms[i]), tol, what);
        snprintf(what, sizeof what, "%s rho_stick(%g)", name, oms[i]);
        CHECK_REL(p.rho_stick, (double)ref_stick(&r, oms[i]), tol, what);
        snprintf(what, sizeof what, "%s n_free(%g)", name, oms[i]);
        CHECK_REL(p.n_free, (double)ref_nfree(&r, oms[i]), tol, what);
    }
    fc_feed_free(f);
}

static void test_identical_closed_forms(void)
{
    /* eqs. 22, 23, 29, 30 against the general code path (a mixture of two equal types). */
    const double shapes[] = {1.0, 1.0000001, 1.1283791670955126, 1.2, 2.0, 10.0, 50.0};
    for (size_t i = 0; i < sizeof shapes / sizeof shapes[0]; i++) {
        double s = shapes[i];
        double A = 3.0, P = s * sqrt(4 * M_PI * A);
        double k[2] = {0.5, 0.5}, a[2] = {A, A}, p[2] = {P, P};
        fc_feed *f, *g;
        fc_error err;
        CHECK(fc_feed_identical(s, &f, &err) == FC_OK, "identical s=%g accepted", s);
        CHECK(fc_feed_mixture(2, k, a, p, NULL, &g, &err) == FC_OK, "mixture s=%g accepted", s);
        fc_prediction pf, pg;
        CHECK_OK(fc_predict(f, NULL, &pf, &err));
        CHECK_OK(fc_predict(g, NULL, &pg, &err));
        double c = 2 * (1 + s * s);
        char what[96];
        snprintf(what, sizeof what, "identical s=%g omega_opt = 1/(2(1+s^2)) (eq. 23)", s);
        CHECK_REL(pf.omega_opt, 1 / c, 1e-15, what);
        CHECK_REL(pg.omega_opt, 1 / c, 1e-12, what);
        snprintf(what, sizeof what, "identical s=%g rho_free_max = e^-1/(2(1+s^2)) (eq. 23)", s);
        CHECK_REL(pf.rho_free_max, exp(-1.0) / c, 1e-15, what);
        CHECK_REL(pg.rho_free_max, exp(-1.0) / c, 1e-14, what);
        snprintf(what, sizeof what, "identical s=%g rho_stick_max = 1/(2(1+s^2)) (eq. 30)", s);
        CHECK_REL(pg.rho_stick_max, 1 / c, 1e-15, what);
        snprintf(what, sizeof what, "identical s=%g rho_stick_max / rho_free_max = e", s);
        CHECK_REL(pf.rho_stick_max / pf.rho_free_max, exp(1.0), 1e-15, what);
        for (double om = 1e-12; om <= 1e8; om *= 10) {
            fc_point x, y;
            CHECK_OK(fc_predict_at(f, om, &x, &err));
            CHECK_OK(fc_predict_at(g, om, &y, &err));
            long double ref_free = om * expl(-(long double)om * c);
            long double ref_stick = -expm1l(-(long double)om * c) / c;
            snprintf(what, sizeof what, "identical s=%g rho_free(%g) eq. 22", s, om);
            CHECK_REL(x.rho_free, (double)ref_free, 1e-13, what);
            CHECK_REL(y.rho_free, (double)ref_free, 1e-13, what);
            snprintf(what, sizeof what, "identical s=%g rho_stick(%g) eq. 29", s, om);
            CHECK_REL(x.rho_stick, (double)ref_stick, 1e-14, what);
            CHECK_REL(y.rho_stick, (double)ref_stick, 1e-14, what);
        }
        fc_feed_free(f);
        fc_feed_free(g);
    }
}

static void test_paper_numbers(void)
{
    /* Section 2.2 and Figs 7-8: the paper's printed (rounded) values. */
    struct {
        const char *name;
        double s, free_max, omega_opt, stick_max, tol;
    } cases[] = {
        {"circle", 1.0, 0.092, 0.25, 0.25, 0.005},
        {"1:2 rectangle (Fig. 7, 8)", 6.0 / sqrt(8 * M_PI), 0.075, 0.21, 0.205, 0.005},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        fc_feed *f;
        fc_error err;
        CHECK_OK(fc_feed_identical(cases[i].s, &f, &err));
        fc_prediction p;
        CHECK_OK(fc_predict(f, NULL, &p, &err));
        CHECK(fabs(p.rho_free_max - cases[i].free_max) <= cases[i].tol,
              "%s: rho_free_max %.5f vs paper %.3f", cases[i].name, p.rho_free_max,
              cases[i].free_max);
        CHECK(fabs(p.omega_opt - cases[i].omega_opt) <= cases[i].tol,
              "%s: omega_opt %.5f vs paper %.3f", cases[i].name, p.omega_opt, cases[i].omega_opt);
        CHECK(fabs(p.rho_stick_max - cases[i].stick_max) <= cases[i].tol,
              "%s: rho_stick_max %.5f vs paper %.3f", cases[i].name, p.rho_stick_max,
              cases[i].stick_max);
        fc_feed_free(f);
    }
    /* The regular triangle: s = sqrt(3 sqrt(3) / pi) = 1.2861, not the paper's 1.65 (which
     * is s^2 = 1.654); with s = 1.2861 rho_free_max is 6.93 %, with 1.65 it is the paper's 5 %. */
    double s_tri = 3.0 / sqrt(4 * M_PI * sqrt(3.0) / 4.0);
    CHECK_REL(s_tri * s_tri, 3 * sqrt(3.0) / M_PI, 1e-15, "triangle s^2 = 3 sqrt 3 / pi");
    fc_feed *f;
    fc_error err;
    CHECK_OK(fc_feed_identical(s_tri, &f, &err));
    fc_prediction p;
    CHECK_OK(fc_predict(f, NULL, &p, &err));
    CHECK(fabs(p.rho_free_max - 0.0693) < 5e-5, "triangle rho_free_max %.5f (6.93 %%)",
          p.rho_free_max);
    fc_feed_free(f);
    CHECK_OK(fc_feed_identical(1.65, &f, &err));
    CHECK_OK(fc_predict(f, NULL, &p, &err));
    CHECK(fabs(p.rho_free_max - 0.05) < 0.001, "s = 1.65 gives the paper's 5 %%: %.5f",
          p.rho_free_max);
    fc_feed_free(f);
}

static void test_paper_mixture(void)
{
    /* Sect. 2.5, Figs 9-10: S1 40x80, S2 60x120, k 0.8:0.2. */
    double k[2] = {0.8, 0.2}, A[2] = {3200, 7200}, P[2] = {240, 360};
    check_mixture("paper S1/S2 mixture", 2, k, A, P, 1e-13);
    fc_feed *f;
    fc_error err;
    CHECK_OK(fc_feed_mixture(2, k, A, P, NULL, &f, &err));
    double rf[2], rs[2], nf[2];
    fc_prediction pr;
    CHECK_OK(fc_predict(f, NULL, &pr, &err));
    CHECK(fc_predict_types_at(f, pr.omega_opt, rf, rs, nf, &err) == FC_OK, "per-type ok");
    CHECK_REL(rf[0] + rf[1], pr.rho_free_max, 1e-15, "per-type rho_free sums to the total");
    CHECK_REL(rs[0] + rs[1], pr.at_opt.rho_stick, 1e-15, "per-type rho_stick sums to the total");
    CHECK_REL(nf[0] + nf[1], pr.at_opt.n_free, 1e-15, "per-type n_free sums to the total");
    /* Same shape factor, bigger particles: S2 particles are less often free. */
    CHECK(nf[1] / 0.2 < nf[0] / 0.8, "S2 free less often than S1 (%.4f < %.4f)", nf[1] / 0.2,
          nf[0] / 0.8);
    fc_feed_free(f);
}

static void test_random_mixtures(void)
{
    fc_test_rng_state = 12345;
    for (int trial = 0; trial < 60; trial++) {
        int n = 1 + (int)(fc_test_uniform() * 40);
        double k[64], A[64], P[64];
        double ksum = 0;
        for (int i = 0; i < n; i++) {
            k[i] = fc_test_uniform() + 1e-3;
            ksum += k[i];
        }
        for (int i = 0; i < n; i++) {
            k[i] /= ksum;
            /* areas spanning up to 1e12, shape factors 1..50 */
            double span = trial < 20 ? 2 : (trial < 40 ? 6 : 12);
            A[i] = pow(10.0, span * (fc_test_uniform() - 0.5));
            double s = trial % 3 == 0 ? 1.0 : 1.0 + 49.0 * pow(fc_test_uniform(), 3.0);
            P[i] = s * sqrt(4 * M_PI * A[i]);
        }
        if (trial % 5 == 4) /* weights down to 1e-300 */
            for (int i = 0; i < n; i += 2)
                k[i] = pow(10.0, -300.0 * fc_test_uniform());
        char name[64];
        snprintf(name, sizeof name, "random mixture %d (n=%d)", trial, n);
        /* The k need not sum exactly to 1 after the tiny weights: renormalise here. */
        ksum = 0;
        for (int i = 0; i < n; i++)
            ksum += k[i];
        for (int i = 0; i < n; i++)
            k[i] /= ksum;
        check_mixture(name, n, k, A, P, 1e-11);
    }
}

static void test_bimodal(void)
{
    /* Few huge particles holding most of the area, many small ones: two maxima. */
    double k[2] = {1 - 1e-4, 1e-4}, A[2] = {100, 1e7};
    double P[2] = {sqrt(4 * M_PI * A[0]), sqrt(4 * M_PI * A[1])};
    check_mixture("bimodal mixture", 2, k, A, P, 1e-12);
    fc_feed *f;
    fc_error err;
    CHECK_OK(fc_feed_mixture(2, k, A, P, NULL, &f, &err));
    fc_prediction p;
    CHECK_OK(fc_predict(f, NULL, &p, &err));
    CHECK(p.n_local_maxima == 2, "bimodal: two local maxima found (%d)", p.n_local_maxima);
    fc_feed_free(f);
}

static void test_invariants(void)
{
    /* No NaN or Inf; rho_free <= omega, rho_free <= rho_stick <= rho_stick_max, rho_stick
     * monotone; small omega without cancellation: rho_stick / omega -> 1, rho_free / omega -> 1. */
    double k[3] = {0.5, 0.3, 0.2}, A[3] = {1e-6, 1.0, 1e6}, P[3];
    double s[3] = {1.0, 3.0, 50.0};
    for (int i = 0; i < 3; i++)
        P[i] = s[i] * sqrt(4 * M_PI * A[i]);
    fc_feed *f;
    fc_error err;
    CHECK_OK(fc_feed_mixture(3, k, A, P, NULL, &f, &err));
    fc_prediction pr;
    CHECK_OK(fc_predict(f, NULL, &pr, &err));
    int bad = 0, nonmono = 0, nonfinite = 0;
    double prev = 0;
    for (double lw = -12; lw <= 8.0001; lw += 0.05) {
        double om = pow(10.0, lw);
        fc_point p;
        CHECK_OK(fc_predict_at(f, om, &p, &err));
        if (!isfinite(p.rho_free) || !isfinite(p.rho_stick) || !isfinite(p.n_free) ||
            !isfinite(p.n_stick))
            nonfinite++;
        if (!(p.rho_free <= om && p.rho_free <= p.rho_stick && p.rho_stick <= pr.rho_stick_max &&
              p.n_free <= p.n_stick && p.n_stick <= 1.0 && p.rho_free >= 0))
            bad++;
        if (p.rho_stick < prev)
            nonmono++;
        prev = p.rho_stick;
    }
    CHECK(nonfinite == 0, "omega grid 1e-12..1e8: %d non-finite outputs", nonfinite);
    CHECK(bad == 0, "omega grid: %d points break rho_free <= omega, <= rho_stick <= max", bad);
    CHECK(nonmono == 0, "omega grid: rho_stick monotone (%d decreases)", nonmono);
    fc_point p;
    CHECK_OK(fc_predict_at(f, 1e-12, &p, &err));
    /* To first order in omega: rho_stick = omega (1 - omega mean_W(c) / 2), rho_free =
     * omega (1 - omega mean_W(c)); a cancelling 1 - exp(-omega c) would lose ~4 digits here. */
    ref_mix r;
    ref_init(&r, 3, k, A, P);
    long double cw = 0;
    for (int i = 0; i < 3; i++)
        cw += r.w[i] * r.c[i];
    CHECK_REL(p.rho_stick / 1e-12, (double)(1 - 1e-12L * cw / 2), 1e-14,
              "rho_stick(1e-12) / 1e-12 = 1 - omega mean_W(c) / 2");
    CHECK_REL(p.rho_free / 1e-12, (double)(1 - 1e-12L * cw), 1e-14,
              "rho_free(1e-12) / 1e-12 = 1 - omega mean_W(c)");
    CHECK(fabs(p.n_stick - 1.0) < 1e-8 && p.n_stick < 1.0, "n_stick(1e-12) just below 1: %.17g",
          p.n_stick);
    CHECK_OK(fc_predict_at(f, 0.0, &p, &err));
    CHECK(p.rho_free == 0 && p.rho_stick == 0 && p.n_free == 1 && p.n_stick == 1,
          "omega = 0: nothing covered, every particle free");
    CHECK_OK(fc_predict_at(f, 1e8, &p, &err));
    CHECK(p.rho_free == 0 && fc_close(p.rho_stick, pr.rho_stick_max, 1e-14),
          "omega = 1e8: rho_free underflows to exactly 0, rho_stick at its limit");
    /* A rho_free far below 1 but above DBL_MIN stays accurate (no subnormal scaled up). */
    fc_feed *g;
    CHECK_OK(fc_feed_identical(1.0, &g, &err));
    CHECK_OK(fc_predict_at(g, 176.0, &p, &err)); /* 176 exp(-704) ~ 1e-304 */
    CHECK_REL(p.rho_free, (double)(176.0L * expl(-704.0L)), 1e-13, "rho_free(176), ~1e-304");
    fc_feed_free(g);
    fc_feed_free(f);
}

static void test_finite_plane(void)
{
    /* Eqs. 15 and 26 with the plane's M and area, against brute-force products and sums. */
    double k[2] = {0.8, 0.2}, A[2] = {3200, 7200}, P[2] = {240, 360};
    fc_feed *f;
    fc_error err;
    CHECK_OK(fc_feed_mixture(2, k, A, P, NULL, &f, &err));
    ref_mix r;
    ref_init(&r, 2, k, A, P);
    const double counts[] = {1, 2, 10, 100, 1000};
    const double planes[] = {1e5, 1e6, 4e7};
    for (size_t ic = 0; ic < 5; ic++)
        for (size_t ip = 0; ip < 3; ip++) {
            double M = counts[ic], Ap = planes[ip];
            long double rf = 0, rs = 0, nf = 0;
            for (int i = 0; i < 2; i++) {
                long double pi = 0;
                for (int j = 0; j < 2; j++)
                    pi += r.k[j] * (r.A[i] + r.A[j] + r.P[i] * r.P[j] / (2 * PI_L)) / Ap;
                if (pi > 1)
                    pi = 1;
                long double q = 1, geo = 0; /* (1-p)^(M-1) and sum_{m=1}^{M} (1-p)^(m-1) */
                for (int m = 1; m <= (int)M; m++) {
                    geo += q;
                    if (m < (int)M)
                        q *= 1 - pi;
                }
                rf += M * r.k[i] * q * r.A[i] / Ap; /* eq. 17 */
                rs += r.k[i] * geo * r.A[i] / Ap;   /* eq. 26-27 */
                nf += r.k[i] * q;
            }
            fc_point p;
            CHECK(fc_predict_finite(f, Ap, M, &p, &err) == FC_OK, "finite M=%g A=%g ok", M, Ap);
            char what[96];
            snprintf(what, sizeof what, "finite M=%g A=%g rho_free", M, Ap);
            CHECK_REL(p.rho_free, (double)rf, 1e-12, what);
            snprintf(what, sizeof what, "finite M=%g A=%g rho_stick", M, Ap);
            CHECK_REL(p.rho_stick, (double)rs, 1e-12, what);
            snprintf(what, sizeof what, "finite M=%g A=%g n_free", M, Ap);
            CHECK_REL(p.n_free, (double)nf, 1e-12, what);
        }
    /* A large plane tends to the exponential form. */
    fc_point big, inf;
    CHECK_OK(fc_predict_finite(f, 4000.0 * 1e9 / 0.2, 1e9, &big, &err));
    CHECK_OK(fc_predict_at(f, big.omega, &inf, &err));
    CHECK_REL(big.rho_free, inf.rho_free, 1e-6, "finite plane M=1e9 -> infinite-plane rho_free");
    CHECK(fc_predict_finite(f, 0.0, 10, &big, &err) == FC_EINVAL, "plane area 0 refused");
    CHECK(fc_predict_finite(f, 1e6, 0.5, &big, &err) == FC_EINVAL, "count 0.5 refused");
    fc_feed_free(f);
}

static void test_bad_input(void)
{
    fc_feed *f = (fc_feed *)1;
    fc_error err;
    double k[2] = {0.5, 0.4}, A[2] = {1, 1}, P[2] = {4, 4};
    CHECK(fc_feed_mixture(2, k, A, P, NULL, &f, &err) == FC_EINVAL && f == NULL &&
              strstr(err.msg, "sum to 0.9"),
          "k summing to 0.9 refused: %s", err.msg);
    k[1] = 0.5;
    A[1] = -1;
    CHECK(fc_feed_mixture(2, k, A, P, NULL, &f, &err) == FC_EINVAL && strstr(err.msg, "type 2"),
          "negative area refused, names type 2: %s", err.msg);
    A[1] = 1;
    P[0] = 3.5; /* circle of area 1 has P = 3.5449 */
    CHECK(fc_feed_mixture(2, k, A, P, NULL, &f, &err) == FC_EINVAL &&
              strstr(err.msg, "below that of a circle"),
          "perimeter below the circle's refused: %s", err.msg);
    P[0] = sqrt(4 * M_PI) * (1 - 1e-12);
    CHECK(fc_feed_mixture(2, k, A, P, NULL, &f, &err) == FC_OK,
          "perimeter 1e-12 below the circle's taken as a circle");
    fc_feed_free(f);
    P[0] = NAN;
    CHECK(fc_feed_mixture(2, k, A, P, NULL, &f, &err) == FC_EINVAL, "NaN perimeter refused");
    CHECK(fc_feed_identical(0.99, &f, &err) == FC_EINVAL && strstr(err.msg, "0.99"),
          "s < 1 refused: %s", err.msg);
    CHECK(fc_feed_identical(NAN, &f, &err) == FC_EINVAL, "s NaN refused");
    CHECK(fc_feed_identical(INFINITY, &f, &err) == FC_EINVAL, "s Inf refused");
    CHECK_OK(fc_feed_identical(1.0, &f, &err));
    fc_point p;
    CHECK(fc_predict_at(f, -0.1, &p, &err) == FC_EINVAL && strstr(err.msg, "-0.1"),
          "omega < 0 refused: %s", err.msg);
    CHECK(fc_predict_at(f, NAN, &p, &err) == FC_EINVAL, "omega NaN refused");
    CHECK(fc_predict_at(f, INFINITY, &p, &err) == FC_EINVAL, "omega Inf refused");
    fc_feed_free(f);
    fc_feed_free(NULL);
}

/* One particle carrying nearly all the weight (1e300 against 1): the weighted mean of c
 * rounds to its c, and the optimum is that particle's own, 1 / c (was "no maximum found"). */
static void test_dominant_weight(void)
{
    const double A[4] = {100, 120, 130, 140}, P[4] = {40, 45, 47, 49}, w[4] = {1e300, 1, 1, 1};
    fc_feed *f = NULL, *g = NULL;
    fc_error err;
    CHECK_OK(fc_feed_empirical(4, A, P, w, NULL, &f, &err));
    CHECK_OK(fc_feed_empirical(1, A, P, NULL, NULL, &g, &err));
    fc_prediction pf, pg;
    fc_status st = fc_predict(f, NULL, &pf, &err);
    CHECK(st == FC_OK, "dominant weight: predicted (%s)", st == FC_OK ? "ok" : err.msg);
    CHECK_OK(fc_predict(g, NULL, &pg, &err));
    if (st == FC_OK)
        CHECK(fc_close(pf.omega_opt, pg.omega_opt, 1e-9) &&
                  fc_close(pf.rho_free_max, pg.rho_free_max, 1e-9),
              "dominant weight: omega_opt %.15g vs %.15g alone", pf.omega_opt, pg.omega_opt);
    fc_feed_free(f);
    fc_feed_free(g);
}

int main(int argc, char **argv)
{
    (void)argv;
    fc_test_verbose = argc > 1;
    gsl_set_error_handler_off();
    test_identical_closed_forms();
    test_paper_numbers();
    test_paper_mixture();
    test_random_mixtures();
    test_bimodal();
    test_invariants();
    test_finite_plane();
    test_bad_input();
    test_dominant_weight();
    return fc_test_summary("test_predict");
}

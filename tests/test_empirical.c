/* feedcov: empirical (measured) samples: the compressed sums against brute-force long
 * double sums over every particle, weights against duplicated particles, 1 and 10^7
 * particles. GPL-3.0-or-later. */
#include <float.h>
#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_errno.h>

#include "feedcov/feed.h"
#include "feedcov/predict.h"
#include "testutil.h"

#define PI_L 3.141592653589793238462643383279502884L

/* Brute-force reference over n particles, in long double. */
typedef struct ref_emp {
    size_t n;
    long double *c, *w, *k;
} ref_emp;

static void ref_build(ref_emp *r, size_t n, const double *A, const double *P, const double *wt)
{
    r->n = n;
    r->c = malloc(n * sizeof(long double));
    r->w = malloc(n * sizeof(long double));
    r->k = malloc(n * sizeof(long double));
    long double ws = 0, abar = 0, pbar = 0;
    for (size_t i = 0; i < n; i++)
        ws += wt ? wt[i] : 1;
    for (size_t i = 0; i < n; i++) {
        r->k[i] = (wt ? wt[i] : 1) / ws;
        abar += r->k[i] * A[i];
        pbar += r->k[i] * P[i];
    }
    for (size_t i = 0; i < n; i++) {
        r->c[i] = 1 + A[i] / abar + P[i] * pbar / (2 * PI_L * abar);
        r->w[i] = r->k[i] * A[i] / abar;
    }
}

static void ref_free_mem(ref_emp *r)
{
    free(r->c);
    free(r->w);
    free(r->k);
}

static long double ref_sum(const ref_emp *r, long double om, int what)
{
    long double s = 0;
    for (size_t i = 0; i < r->n; i++) {
        long double y = om * r->c[i];
        switch (what) {
        case 0:
            s += r->w[i] * om * expl(-y);
            break;
        case 1:
            s += r->w[i] * -expm1l(-y) / r->c[i];
            break;
        case 2:
            s += r->k[i] * expl(-y);
            break;
        case 3:
            s += r->w[i] * expl(-y) * (1 - y);
            break;
        default:
            s += r->w[i] / r->c[i];
        }
    }
    return s;
}

static void sample(size_t n, double *A, double *P, double sig_a, double sig_s)
{
    for (size_t i = 0; i < n; i++) {
        /* Box-Muller pairs for lognormal area and shape factor. */
        double u1 = fc_test_uniform() + 1e-300, u2 = fc_test_uniform();
        double z1 = sqrt(-2 * log(u1)) * cos(2 * M_PI * u2);
        double z2 = sqrt(-2 * log(u1)) * sin(2 * M_PI * u2);
        A[i] = exp(3.9 + sig_a * z1);
        double s = 1 + exp(-2.1 + sig_s * z2);
        P[i] = s * sqrt(4 * M_PI * A[i]);
    }
}

static void check_sample(const char *name, size_t n, const double *A, const double *P,
                         const double *wt, double tol)
{
    fc_feed *f, *g;
    fc_error err;
    fc_feed_options o;
    fc_feed_options_default(&o);
    CHECK(fc_feed_empirical(n, A, P, wt, &o, &f, &err) == FC_OK, "%s accepted", name);
    o.compress_min = 0;
    CHECK_OK(fc_feed_empirical(n, A, P, wt, &o, &g, &err));
    ref_emp r;
    ref_build(&r, n, A, P, wt);
    fc_prediction pc, px;
    CHECK_OK(fc_predict(f, NULL, &pc, &err));
    CHECK_OK(fc_predict(g, NULL, &px, &err));
    /* Reference omega_opt: long-double bisection on the slope near the library's value. */
    long double lo = pc.omega_opt * 0.95L, hi = pc.omega_opt * 1.05L;
    CHECK(ref_sum(&r, lo, 3) > 0 && ref_sum(&r, hi, 3) < 0, "%s: slope brackets omega_opt", name);
    for (int it = 0; it < 64; it++) {
        long double m = 0.5L * (lo + hi);
        if (ref_sum(&r, m, 3) > 0)
            lo = m;
        else
            hi = m;
    }
    double wref = (double)(0.5L * (lo + hi));
    char what[128];
    snprintf(what, sizeof what, "%s omega_opt (compressed)", name);
    CHECK_REL(pc.omega_opt, wref, 1e-12, what);
    snprintf(what, sizeof what, "%s omega_opt (exact sums)", name);
    CHECK_REL(px.omega_opt, wref, 1e-12, what);
    snprintf(what, sizeof what, "%s rho_free_max", name);
    CHECK_REL(pc.rho_free_max, (double)ref_sum(&r, wref, 0), tol, what);
    snprintf(what, sizeof what, "%s rho_stick_at_opt", name);
    CHECK_REL(pc.at_opt.rho_stick, (double)ref_sum(&r, wref, 1), tol, what);
    snprintf(what, sizeof what, "%s n_free_at_opt", name);
    CHECK_REL(pc.at_opt.n_free, (double)ref_sum(&r, wref, 2), tol, what);
    snprintf(what, sizeof what, "%s rho_stick_max", name);
    CHECK_REL(pc.rho_stick_max, (double)ref_sum(&r, 0, 4), tol, what);
    const double oms[] = {1e-12, 0.01, 0.5, 4.0, 100.0};
    for (int i = 0; i < 5; i++) {
        fc_point p;
        CHECK_OK(fc_predict_at(f, oms[i], &p, &err));
        snprintf(what, sizeof what, "%s rho_free(%g)", name, oms[i]);
        CHECK_REL(p.rho_free, (double)ref_sum(&r, oms[i], 0), tol, what);
        snprintf(what, sizeof what, "%s rho_stick(%g)", name, oms[i]);
        CHECK_REL(p.rho_stick, (double)ref_sum(&r, oms[i], 1), tol, what);
    }
    ref_free_mem(&r);
    fc_feed_free(f);
    fc_feed_free(g);
}

static void test_weights_equal_duplicates(void)
{
    /* Integer weights must give exactly what duplicating the particles gives. */
    enum { N = 500 };
    double A[N], P[N], wt[N];
    double A2[4 * N], P2[4 * N];
    fc_test_rng_state = 7;
    sample(N, A, P, 0.6, 0.62);
    size_t m = 0;
    for (size_t i = 0; i < N; i++) {
        wt[i] = (double)(1 + i % 4);
        for (int d = 0; d < (int)wt[i]; d++) {
            A2[m] = A[i];
            P2[m] = P[i];
            m++;
        }
    }
    fc_feed *f, *g;
    fc_error err;
    CHECK_OK(fc_feed_empirical(N, A, P, wt, NULL, &f, &err));
    CHECK_OK(fc_feed_empirical(m, A2, P2, NULL, NULL, &g, &err));
    fc_prediction a, b;
    CHECK_OK(fc_predict(f, NULL, &a, &err));
    CHECK_OK(fc_predict(g, NULL, &b, &err));
    CHECK_REL(a.omega_opt, b.omega_opt, 1e-12, "weights = duplicates: omega_opt");
    CHECK_REL(a.rho_free_max, b.rho_free_max, 1e-13, "weights = duplicates: rho_free_max");
    CHECK_REL(a.rho_stick_max, b.rho_stick_max, 1e-13, "weights = duplicates: rho_stick_max");
    fc_feed_free(f);
    fc_feed_free(g);
}

static void test_one_particle(void)
{
    double A = 12.5, P = 1.3 * sqrt(4 * M_PI * 12.5);
    fc_feed *f, *g;
    fc_error err;
    CHECK(fc_feed_empirical(1, &A, &P, NULL, NULL, &f, &err) == FC_OK, "one particle accepted");
    CHECK_OK(fc_feed_identical(1.3, &g, &err));
    fc_prediction a, b;
    CHECK_OK(fc_predict(f, NULL, &a, &err));
    CHECK_OK(fc_predict(g, NULL, &b, &err));
    CHECK_REL(a.omega_opt, b.omega_opt, 1e-15, "one particle = identical: omega_opt");
    CHECK_REL(a.rho_free_max, b.rho_free_max, 1e-15, "one particle = identical: rho_free_max");
    CHECK_REL(a.rho_stick_max, b.rho_stick_max, 1e-15, "one particle = identical: rho_stick_max");
    fc_feed_free(f);
    fc_feed_free(g);
}

static void test_ten_million(void)
{
    size_t n = 10000000;
    double *A = malloc(n * sizeof *A), *P = malloc(n * sizeof *P);
    CHECK(A && P, "10^7 particles: memory");
    if (!A || !P) {
        free(A);
        free(P);
        return;
    }
    fc_test_rng_state = 99;
    sample(n, A, P, 1.0, 0.8);
    fc_feed *f, *g;
    fc_error err;
    CHECK(fc_feed_empirical(n, A, P, NULL, NULL, &f, &err) == FC_OK, "10^7 particles accepted");
    fc_prediction pr;
    CHECK(fc_predict(f, NULL, &pr, &err) == FC_OK, "10^7 particles predicted");
    CHECK(isfinite(pr.omega_opt) && pr.rho_free_max > 0 && pr.rho_free_max < pr.rho_stick_max,
          "10^7 particles: finite, ordered outputs");
    /* The first 10^5 particles, a subsample, must land within a few percent. */
    CHECK_OK(fc_feed_empirical(100000, A, P, NULL, NULL, &g, &err));
    fc_prediction ps;
    CHECK_OK(fc_predict(g, NULL, &ps, &err));
    CHECK(fabs(ps.rho_free_max / pr.rho_free_max - 1) < 0.02,
          "10^5 subsample close to 10^7: %.6f vs %.6f", ps.rho_free_max, pr.rho_free_max);
    /* Exact sums agree with the compressed search. */
    fc_predict_options po;
    fc_predict_options_default(&po);
    po.exact = 1;
    fc_prediction pe;
    CHECK_OK(fc_predict(f, &po, &pe, &err));
    CHECK_REL(pe.omega_opt, pr.omega_opt, 1e-12, "10^7 particles: exact = compressed omega_opt");
    CHECK_REL(pe.rho_free_max, pr.rho_free_max, 1e-14, "10^7 particles: rho_free_max");
    fc_feed_free(f);
    fc_feed_free(g);
    free(A);
    free(P);
}

static void test_bad_input(void)
{
    double A[3] = {1, 2, 3}, P[3] = {4, 6, 7}, w[3] = {1, -1, 1};
    fc_feed *f;
    fc_error err;
    CHECK(fc_feed_empirical(3, A, P, w, NULL, &f, &err) == FC_EINVAL &&
              strstr(err.msg, "particle 2"),
          "negative weight refused, names particle 2: %s", err.msg);
    w[1] = 0;
    w[0] = 0;
    w[2] = 0;
    CHECK(fc_feed_empirical(3, A, P, w, NULL, &f, &err) == FC_EINVAL, "all-zero weights refused");
    A[2] = 0;
    CHECK(fc_feed_empirical(3, A, P, NULL, NULL, &f, &err) == FC_EINVAL &&
              strstr(err.msg, "particle 3"),
          "zero area refused: %s", err.msg);
    CHECK(fc_feed_empirical(0, A, P, NULL, NULL, &f, &err) == FC_EINVAL, "empty sample refused");
}

int main(int argc, char **argv)
{
    fc_test_verbose = argc > 1 && strcmp(argv[1], "-v") == 0;
    int big = argc > 1 && strcmp(argv[argc - 1], "--big") == 0;
    gsl_set_error_handler_off();
    fc_test_rng_state = 2021;
    const size_t sizes[] = {2, 10, 300, 5000, 100000};
    const double sig[][2] = {{0.6, 0.62}, {2.0, 1.0}, {0.05, 0.05}, {4.0, 2.0}};
    for (size_t i = 0; i < 5; i++)
        for (size_t j = 0; j < 4; j++) {
            size_t n = sizes[i];
            double *A = malloc(n * sizeof *A), *P = malloc(n * sizeof *P);
            double *wt = malloc(n * sizeof *wt);
            sample(n, A, P, sig[j][0], sig[j][1]);
            for (size_t q = 0; q < n; q++)
                wt[q] = 0.5 + fc_test_uniform();
            char name[96];
            snprintf(name, sizeof name, "sample n=%zu sigma=(%g,%g)", n, sig[j][0], sig[j][1]);
            check_sample(name, n, A, P, NULL, 1e-11);
            snprintf(name, sizeof name, "weighted sample n=%zu sigma=(%g,%g)", n, sig[j][0],
                     sig[j][1]);
            check_sample(name, n, A, P, wt, 1e-11);
            free(A);
            free(P);
            free(wt);
        }
    test_weights_equal_duplicates();
    test_one_particle();
    test_bad_input();
    if (big)
        test_ten_million();
    return fc_test_summary("test_empirical");
}

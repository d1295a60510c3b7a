/* feedcov tests: the belt monitor (include/feedcov/belt.h): omega from the covered fraction,
 * its sampling error against a Monte Carlo of discs dropped on a torus, rho_free, pooling,
 * the advice against the identical-particle optimum (eq. 22), every error path.
 * GPL-3.0-or-later. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "feedcov/belt.h"
#include "feedcov/capacity.h"
#include "feedcov/feed.h"
#include "feedcov/predict.h"
#include "testutil.h"

/* splitmix64: the Monte Carlo's own random stream */
static uint64_t mc_state = 12345;
static double mc_uniform(void)
{
    uint64_t z = (mc_state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return (double)((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}

/* The vacant fraction of a G x G grid of pixel centres on the unit torus after m discs of
 * radius r dropped uniformly at random. */
static double vacancy_once(int G, size_t m, double r, unsigned char *cov)
{
    memset(cov, 0, (size_t)G * G);
    for (size_t i = 0; i < m; i++) {
        const double cx = mc_uniform(), cy = mc_uniform();
        const int x0 = (int)floor((cx - r) * G), x1 = (int)ceil((cx + r) * G);
        const int y0 = (int)floor((cy - r) * G), y1 = (int)ceil((cy + r) * G);
        for (int y = y0; y <= y1; y++)
            for (int x = x0; x <= x1; x++) {
                const double px = (x + 0.5) / G, py = (y + 0.5) / G;
                if ((px - cx) * (px - cx) + (py - cy) * (py - cy) <= r * r)
                    cov[(size_t)((y % G + G) % G) * G + (size_t)((x % G + G) % G)] = 1;
            }
    }
    size_t n = 0;
    for (size_t i = 0; i < (size_t)G * G; i++)
        n += cov[i];
    return 1 - (double)n / ((double)G * G);
}

/* omega_se of m discs of radius r covering omega = m pi r^2 of the unit torus, against the
 * spread of -ln(vacancy) over Monte Carlo placements. */
static void omega_se_matches_monte_carlo(size_t m, double omega)
{
    const double r = sqrt(omega / (m * M_PI));
    const int G = 384, R = 400;
    unsigned char *cov = malloc((size_t)G * G);
    double s = 0, s2 = 0;
    for (int k = 0; k < R; k++) {
        const double w = -log(vacancy_once(G, m, r, cov));
        s += w;
        s2 += w * w;
    }
    free(cov);
    const double mean = s / R, sd = sqrt((s2 - R * mean * mean) / (R - 1));
    /* the frame as the library sees it: every particle free, of area pi r^2 */
    fc_belt_blob *b = malloc(m * sizeof *b);
    for (size_t i = 0; i < m; i++)
        b[i] = (fc_belt_blob){M_PI * r * r, 2 * M_PI * r, 1.0, 1.0};
    fc_belt_frame f;
    fc_error err;
    CHECK_OK(fc_belt_frame_compute(1.0, 1 - exp(-omega), m, b, NULL, &f, &err));
    free(b);
    /* the sd of R normal samples is known to about 1 / sqrt(2 R) = 3.5 %; the grid of
     * 384^2 pixel centres adds a little variance of its own */
    CHECK(fc_close(f.omega_se, sd, 0.12),
          "omega_se_matches_monte_carlo: m %zu omega %g: omega_se %.5f, Monte Carlo sd %.5f", m,
          omega, f.omega_se, sd);
    CHECK(fc_close(mean, omega, 0.03), "Monte Carlo mean omega %.4f against %.4f", mean, omega);
}

static void omega_is_minus_log_vacancy(void)
{
    fc_belt_blob b[3] = {{100, 0, 1.0, 1.2}, {50, 0, 0.9, 1.1}, {80, 0, 1.0, 0}};
    fc_belt_frame f;
    fc_error err;
    CHECK_OK(fc_belt_frame_compute(1e4, 0.25, 3, b, NULL, &f, &err));
    CHECK(fc_close(f.omega, -log(0.75), 1e-15), "omega %.17g", f.omega);
    /* free: the first only (the second is below 0.97, the third cut by the frame) */
    CHECK(fc_close(f.rho_free, 1.2 * 100 / 1e4, 1e-15), "rho_free %.17g", f.rho_free);
    CHECK(fc_close(f.n_free, 1.2, 1e-15) && fc_close(f.n_free_per_area, 1.2e-4, 1e-15),
          "n_free %.17g", f.n_free);
    CHECK(f.free_components == 1 && f.border_components == 1 && f.components == 3,
          "counts %zu %zu %zu", f.free_components, f.border_components, f.components);
    CHECK(fc_close(f.rho_free_se, 1.2 * 100 / 1e4, 1e-15), "rho_free_se %.17g", f.rho_free_se);
    CHECK(f.omega_lo < f.omega && f.omega < f.omega_hi, "interval [%g, %g]", f.omega_lo,
          f.omega_hi);
    /* the interval from the covered fraction's: covered +- z q se */
    const double z = 1.959963984540054, q = 0.75;
    CHECK(fc_close(f.omega_hi, -log(1 - (0.25 + z * q * f.omega_se)), 1e-12), "omega_hi %.17g",
          f.omega_hi);
    /* the free particle's selection undone: alone, the mean area is its own */
    CHECK(fc_close(f.mean_area, 100, 1e-12), "mean_area %.17g", f.mean_area);
    fc_belt_options o;
    fc_belt_options_default(&o);
    o.solidity_min = 0.85;
    CHECK_OK(fc_belt_frame_compute(1e4, 0.25, 3, b, &o, &f, &err));
    CHECK(fc_close(f.rho_free, (120 + 55) / 1e4, 1e-15) && f.free_components == 2,
          "solidity 0.85: rho_free %.17g", f.rho_free);
    CHECK_OK(fc_belt_frame_compute(1e4, 0, 0, NULL, NULL, &f, &err));
    CHECK(f.omega == 0 && f.rho_free == 0 && f.omega_se == 0, "an empty frame: omega %g", f.omega);
}

static void pool_weights_frames_by_area(void)
{
    fc_belt_frame a = {0}, b = {0}, p;
    a.frame_area = 1;
    a.covered = 0.2;
    a.omega_se = 0.01;
    a.rho_free = 0.1;
    a.rho_free_se = 0.01;
    a.n_free = 10;
    b.frame_area = 3;
    b.covered = 0.4;
    b.omega_se = 0.02;
    b.rho_free = 0.05;
    b.rho_free_se = 0.004;
    b.n_free = 20;
    fc_belt_frame fr[2] = {a, b};
    fc_error err;
    CHECK_OK(fc_belt_pool(2, fr, NULL, &p, &err));
    CHECK(fc_close(p.covered, (0.2 + 3 * 0.4) / 4, 1e-15), "pooled covered %.17g", p.covered);
    CHECK(fc_close(p.omega, -log(1 - 0.35), 1e-15), "pooled omega %.17g", p.omega);
    const double vv = (0.8 * 0.8 * 1e-4 + 9 * 0.6 * 0.6 * 4e-4) / 16;
    CHECK(fc_close(p.omega_se, sqrt(vv) / 0.65, 1e-12), "pooled omega_se %.17g", p.omega_se);
    CHECK(fc_close(p.rho_free, (0.1 + 0.15) / 4, 1e-15), "pooled rho_free %.17g", p.rho_free);
    CHECK(fc_close(p.n_free_per_area, 30.0 / 4, 1e-15), "pooled n_free per area %.17g",
          p.n_free_per_area);
    CHECK(fc_belt_pool(0, fr, NULL, &p, &err) == FC_EINVAL, "no frames: %s", err.msg);
}

static void advice_reaches_the_identical_optimum(void)
{
    /* identical particles: c = 2 + 2 s^2, omega_opt = 1 / c, rho_free_max = 1 / (e c)
     * (eqs. 22, 23) */
    const double s = 1.2, c = 2 + 2 * s * s;
    fc_feed *feed = NULL;
    fc_error err;
    CHECK_OK(fc_feed_identical(s, &feed, &err));
    fc_belt_advice ad;
    CHECK_OK(fc_belt_advise(feed, 0.41, 0.05, NULL, &ad, &err));
    CHECK(fc_close(ad.omega_opt, 1 / c, 1e-9), "omega_opt %.12g against %.12g", ad.omega_opt,
          1 / c);
    CHECK(fc_close(ad.rho_free_max, 1 / (M_E * c), 1e-9), "rho_free_max %.12g", ad.rho_free_max);
    CHECK(fc_close(ad.rho_free_predicted, 0.41 * exp(-0.41 * c), 1e-12), "rho_free predicted %.12g",
          ad.rho_free_predicted);
    CHECK(fc_close(ad.feed_change, 1 / (c * 0.41) - 1, 1e-9), "feed change %.12g", ad.feed_change);
    CHECK(isnan(ad.free_per_s_now), "no feeder: no rate");
    fc_feed_free(feed);
    /* a mixture with sizes: free particles per second = n_free omega Q / Abar */
    double k[2] = {0.5, 0.5}, area[2] = {10, 40}, per[2] = {12, 24};
    CHECK_OK(fc_feed_mixture(2, k, area, per, NULL, &feed, &err));
    fc_capacity_feeder fd = {0.5 * 2.0, 0, 0};
    CHECK_OK(fc_belt_advise(feed, 0.3, 0.05, &fd, &ad, &err));
    fc_point pt;
    CHECK_OK(fc_predict_at(feed, 0.3, &pt, &err));
    CHECK(fc_close(ad.free_per_s_now, pt.n_free * 0.3 * 1.0 / (25e-6), 1e-12), "free per s %.12g",
          ad.free_per_s_now);
    CHECK(ad.free_per_s_opt > ad.free_per_s_now || ad.omega_opt < 0.3, "at the optimum more");
    CHECK(fc_belt_advise(feed, 0, 0.05, NULL, &ad, &err) == FC_EINVAL, "omega 0: %s", err.msg);
    CHECK(fc_belt_advise(feed, 0.2, -1, NULL, &ad, &err) == FC_EINVAL, "rho < 0: %s", err.msg);
    fd.plane_rate = -1;
    CHECK(fc_belt_advise(feed, 0.2, 0.01, &fd, &ad, &err) == FC_EINVAL, "bad feeder: %s", err.msg);
    fc_feed_free(feed);
}

static void bad_frames_are_refused(void)
{
    fc_belt_blob b = {100, 0, 1.0, 1.0};
    fc_belt_frame f;
    fc_error err;
    CHECK(fc_belt_frame_compute(1e4, 1.0, 1, &b, NULL, &f, &err) == FC_EINVAL &&
              strstr(err.msg, "covered whole"),
          "covered whole: %s", err.msg);
    CHECK(fc_belt_frame_compute(1e4, -0.1, 1, &b, NULL, &f, &err) == FC_EINVAL, "covered < 0: %s",
          err.msg);
    CHECK(fc_belt_frame_compute(0, 0.1, 1, &b, NULL, &f, &err) == FC_EINVAL, "area 0: %s", err.msg);
    CHECK(fc_belt_frame_compute(1e4, 0.1, 1, NULL, NULL, &f, &err) == FC_EINVAL, "NULL blobs");
    b.area = 0;
    CHECK(fc_belt_frame_compute(1e4, 0.1, 1, &b, NULL, &f, &err) == FC_EINVAL &&
              strstr(err.msg, "component 0"),
          "blob area 0: %s", err.msg);
    b.area = 1;
    b.solidity = 1.5;
    CHECK(fc_belt_frame_compute(1e4, 0.1, 1, &b, NULL, &f, &err) == FC_EINVAL, "solidity 1.5");
    fc_belt_options o;
    fc_belt_options_default(&o);
    o.level = 1;
    b.solidity = 1;
    CHECK(fc_belt_frame_compute(1e4, 0.1, 1, &b, &o, &f, &err) == FC_EINVAL, "level 1: %s",
          err.msg);
}

int main(void)
{
    omega_is_minus_log_vacancy();
    pool_weights_frames_by_area();
    advice_reaches_the_identical_optimum();
    bad_frames_are_refused();
    omega_se_matches_monte_carlo(300, 0.3);
    omega_se_matches_monte_carlo(200, 1.0);
    omega_se_matches_monte_carlo(1000, 0.1);
    return fc_test_summary("test_belt");
}

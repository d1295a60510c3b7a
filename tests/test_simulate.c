/* Tests of the Monte Carlo deposition (simulate.c): agreement with the predictor within
 * 3 standard errors at every grid point (identical rectangles, discs, the paper's
 * two-type mixture), the standard errors against the spread of independent runs, the
 * grid engine against an all-pairs brute force, reproducibility across thread counts,
 * and every error path. Fixed seeds throughout. GPL-3.0-or-later. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "feedcov/feed.h"
#include "feedcov/predict.h"
#include "feedcov/simulate.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int failures = 0;

static void check(int ok, const char *name, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static void check(int ok, const char *name, const char *fmt, ...)
{
    va_list ap;
    printf("%s %s: ", ok ? "PASS" : "FAIL", name);
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
    printf("\n");
    if (!ok)
        failures++;
}

/* A library call the test relies on: its status must be FC_OK (never ignored). */
#define CHECK_OK(call)                                                                             \
    do {                                                                                           \
        fc_status st_ok_ = (call);                                                                 \
        check(st_ok_ == FC_OK, #call, "%s", fc_strerror(st_ok_));                                  \
    } while (0)

/* The predictor's feed for the simulated shapes: their own areas and (hull) perimeters. */
static fc_feed *feed_for(size_t n, const fc_shape *const *s, const double *k)
{
    double a[8], p[8], kk[8];
    for (size_t i = 0; i < n; i++) {
        a[i] = fc_shape_area(s[i]);
        p[i] = fc_shape_hull_perimeter(s[i]);
        kk[i] = k ? k[i] : 1.0 / (double)n;
    }
    fc_feed *f = NULL;
    fc_error err;
    if (fc_feed_mixture(n, kk, a, p, NULL, &f, &err) != FC_OK)
        printf("feed: %s\n", err.msg);
    return f;
}

/* Simulation against fc_predict_at (infinite plane) and fc_predict_finite (the exact
 * expectation on the simulated torus) at every grid point, totals and per type. */
static void agree_with_predictor(const char *name, size_t n, const fc_shape *const *s,
                                 const double *k, size_t drops, size_t replicas, uint64_t seed)
{
    fc_simulate_options o;
    fc_simulate_options_default(&o);
    o.drops = drops;
    o.replicas = replicas;
    o.npoints = 10;
    o.omega_max = 1.0;
    o.seed = seed;
    o.threads = 2;
    fc_sim_result *r = NULL;
    fc_error err;
    fc_status st = fc_simulate(n, s, k, &o, &r, &err);
    char label[200];
    snprintf(label, sizeof label, "%s_simulation_runs", name);
    check(st == FC_OK, label, "status %d (%s)", (int)st, st ? err.msg : "ok");
    if (st != FC_OK)
        return;
    fc_feed *f = feed_for(n, s, k);
    double aplane = r->plane_width * r->plane_height;
    double worst_inf = 0.0, worst_fin = 0.0, worst_type = 0.0;
    for (size_t g = 0; g < r->npoints; g++) {
        fc_point pi, pf;
        CHECK_OK(fc_predict_at(f, r->omega[g], &pi, &err));
        CHECK_OK(fc_predict_finite(f, aplane, (double)r->count[g], &pf, &err));
        double zf = (r->rho_free[g] - pi.rho_free) / r->rho_free_se[g];
        double zs = (r->rho_stick[g] - pi.rho_stick) / r->rho_stick_se[g];
        double zff = (r->rho_free[g] - pf.rho_free) / r->rho_free_se[g];
        double zfs = (r->rho_stick[g] - pf.rho_stick) / r->rho_stick_se[g];
        printf("  %s omega %.3f  free %.6f +- %.6f (eq. 21: %.6f, z %+.2f)  stick %.6f +- %.6f "
               "(eq. 28: %.6f, z %+.2f)\n",
               name, r->omega[g], r->rho_free[g], r->rho_free_se[g], pi.rho_free, zf,
               r->rho_stick[g], r->rho_stick_se[g], pi.rho_stick, zs);
        worst_inf = fmax(worst_inf, fmax(fabs(zf), fabs(zs)));
        worst_fin = fmax(worst_fin, fmax(fabs(zff), fabs(zfs)));
        if (n > 1) {
            double tf[8], ts[8];
            CHECK_OK(fc_predict_types_at(f, r->omega[g], tf, ts, NULL, &err));
            for (size_t t = 0; t < n; t++) {
                size_t i = t * r->npoints + g;
                double z1 = (r->type_rho_free[i] - tf[t]) / r->type_rho_free_se[i];
                double z2 = (r->type_rho_stick[i] - ts[t]) / r->type_rho_stick_se[i];
                worst_type = fmax(worst_type, fmax(fabs(z1), fabs(z2)));
            }
        }
    }
    snprintf(label, sizeof label, "%s_agrees_with_eqs_21_28_within_3_se_at_every_omega", name);
    check(worst_inf < 3.0, label, "largest |z| %.3f over %zu points, expected < 3", worst_inf,
          r->npoints);
    snprintf(label, sizeof label, "%s_agrees_with_finite_plane_prediction_within_3_se", name);
    check(worst_fin < 3.0, label, "largest |z| %.3f, expected < 3", worst_fin);
    if (n > 1) {
        snprintf(label, sizeof label, "%s_per_type_agrees_with_eqs_20_27_within_3_se", name);
        check(worst_type < 3.0, label, "largest |z| %.3f, expected < 3", worst_type);
    }
    fc_feed_free(f);
    fc_sim_result_free(r);
}

/* The reported standard error against the spread of the means of K independent runs. */
static void standard_errors_match_spread(const fc_shape *const *s)
{
    enum { K = 12 };
    fc_simulate_options o;
    fc_simulate_options_default(&o);
    o.drops = 10000;
    o.replicas = 8;
    o.npoints = 5;
    o.threads = 2;
    double mean[K][5], se[K][5];
    for (int kk = 0; kk < K; kk++) {
        o.seed = 1000 + (uint64_t)kk;
        fc_sim_result *r = NULL;
        fc_error err;
        if (fc_simulate(1, s, NULL, &o, &r, &err) != FC_OK) {
            check(0, "standard_error_runs", "%s", err.msg);
            return;
        }
        for (int g = 0; g < 5; g++) {
            mean[kk][g] = r->rho_free[g];
            se[kk][g] = r->rho_free_se[g];
        }
        fc_sim_result_free(r);
    }
    /* sd of K means over the rms reported se: for K - 1 = 11 degrees of freedom the
     * ratio lies in [0.49, 1.73] with probability 0.999 (chi-square quantiles). */
    for (int g = 0; g < 5; g++) {
        double m = 0.0, v = 0.0, s2 = 0.0;
        for (int kk = 0; kk < K; kk++)
            m += mean[kk][g] / K;
        for (int kk = 0; kk < K; kk++) {
            v += (mean[kk][g] - m) * (mean[kk][g] - m) / (K - 1);
            s2 += se[kk][g] * se[kk][g] / K;
        }
        double ratio = sqrt(v) / sqrt(s2);
        char label[120];
        snprintf(label, sizeof label, "standard_error_matches_spread_of_runs_point_%d", g);
        check(ratio > 0.49 && ratio < 1.73, label,
              "sd of %d run means / rms se = %.3f, expected in [0.49, 1.73]", K, ratio);
    }
}

/* All-pairs reference on the torus (every periodic image) for a small patch. */
static void engine_matches_brute_force(const char *name, size_t n, const fc_shape *const *s,
                                       const double *k, size_t drops, uint64_t seed)
{
    fc_simulate_options o;
    fc_simulate_options_default(&o);
    o.drops = drops;
    o.seed = seed;
    fc_sim_particle *p = NULL;
    double w, h;
    fc_error err;
    char label[200];
    fc_status st = fc_simulate_patch(n, s, k, &o, drops, &p, &w, &h, &err);
    snprintf(label, sizeof label, "%s_patch_runs", name);
    check(st == FC_OK, label, "status %d (%s)", (int)st, st ? err.msg : "ok");
    if (st != FC_OK)
        return;
    unsigned char *covered = calloc(drops, 1), *touched = calloc(drops, 1);
    for (size_t j = 1; j < drops; j++)
        for (size_t i = 0; i < j; i++) {
            int ov = 0;
            for (int a = -1; a <= 1 && !ov; a++)
                for (int b = -1; b <= 1 && !ov; b++)
                    ov =
                        fc_shape_overlap(s[p[i].type], p[i].x, p[i].y, p[i].c, p[i].s, s[p[j].type],
                                         p[j].x + a * w, p[j].y + b * h, p[j].c, p[j].s) == 1;
            if (ov) {
                covered[j] = 1;
                touched[i] = 1;
            }
        }
    size_t bad = 0, nfree = 0, nstick = 0;
    for (size_t i = 0; i < drops; i++) {
        unsigned ref = covered[i] ? FC_SIM_COVERED : (touched[i] ? FC_SIM_STICKING : FC_SIM_FREE);
        bad += p[i].state != ref;
        nfree += ref == FC_SIM_FREE;
        nstick += ref != FC_SIM_COVERED;
    }
    snprintf(label, sizeof label, "%s_grid_engine_matches_all_pairs_reference", name);
    check(bad == 0, label, "%zu of %zu particle states differ (reference: %zu free, %zu sticking)",
          bad, drops, nfree, nstick);
    /* The patch is replica 0: its free and sticking area is the simulation's. */
    o.npoints = 1;
    o.replicas = 1;
    fc_sim_result *r = NULL;
    if (fc_simulate(n, s, k, &o, &r, &err) == FC_OK) {
        double af = 0.0, as = 0.0;
        size_t *cf = calloc(n, sizeof *cf), *cs = calloc(n, sizeof *cs);
        for (size_t i = 0; i < drops; i++) {
            cf[p[i].type] += p[i].state == FC_SIM_FREE;
            cs[p[i].type] += p[i].state != FC_SIM_COVERED;
        }
        for (size_t t = 0; t < n; t++) {
            af += (double)cf[t] * fc_shape_area(s[t]) / (w * h);
            as += (double)cs[t] * fc_shape_area(s[t]) / (w * h);
        }
        snprintf(label, sizeof label, "%s_patch_equals_replica_0", name);
        check(fabs(af - r->rep_rho_free[0]) < 1e-15 && fabs(as - r->rep_rho_stick[0]) < 1e-15,
              label, "patch free %.17g stick %.17g, simulation free %.17g stick %.17g", af, as,
              r->rep_rho_free[0], r->rep_rho_stick[0]);
        free(cf);
        free(cs);
        fc_sim_result_free(r);
    }
    free(covered);
    free(touched);
    free(p);
}

static void same_results_for_any_thread_count(const fc_shape *const *s, const double *k)
{
    fc_simulate_options o;
    fc_simulate_options_default(&o);
    o.drops = 5000;
    o.replicas = 5;
    o.npoints = 7;
    o.seed = 77;
    fc_sim_result *r[3] = {NULL, NULL, NULL};
    fc_error err;
    unsigned th[3] = {1, 2, 3};
    for (int i = 0; i < 3; i++) {
        o.threads = th[i];
        CHECK_OK(fc_simulate(2, s, k, &o, &r[i], &err));
    }
    int same = r[0] && r[1] && r[2];
    for (int i = 1; i < 3 && same; i++)
        same = !memcmp(r[0]->rep_rho_free, r[i]->rep_rho_free, 5 * 7 * sizeof(double)) &&
               !memcmp(r[0]->rep_rho_stick, r[i]->rep_rho_stick, 5 * 7 * sizeof(double)) &&
               !memcmp(r[0]->type_rho_free, r[i]->type_rho_free, 2 * 7 * sizeof(double)) &&
               r[0]->pair_tests == r[i]->pair_tests;
    check(same, "results_bit_identical_for_1_2_3_threads", "identical %d", same);
    o.threads = 1;
    fc_sim_result *again = NULL, *other = NULL;
    CHECK_OK(fc_simulate(2, s, k, &o, &again, &err));
    o.seed = 78;
    CHECK_OK(fc_simulate(2, s, k, &o, &other, &err));
    check(again && !memcmp(again->rep_rho_free, r[0]->rep_rho_free, 35 * sizeof(double)),
          "same_seed_gives_same_numbers", "rho_free[0] %.17g vs %.17g",
          again ? again->rep_rho_free[0] : -1.0, r[0] ? r[0]->rep_rho_free[0] : -1.0);
    check(other && memcmp(other->rep_rho_free, r[0]->rep_rho_free, 35 * sizeof(double)) != 0,
          "different_seed_gives_different_numbers", "rho_free[0] %.17g vs %.17g",
          other ? other->rep_rho_free[0] : -1.0, r[0] ? r[0]->rep_rho_free[0] : -1.0);
    /* Replicas are independent streams: no two replicas of one run coincide. */
    int distinct = 1;
    for (int a = 0; a < 5 && r[0]; a++)
        for (int b = a + 1; b < 5; b++)
            distinct &= r[0]->rep_rho_stick[a * 7 + 6] != r[0]->rep_rho_stick[b * 7 + 6];
    check(distinct, "replicas_are_distinct", "distinct %d", distinct);
    for (int i = 0; i < 3; i++)
        fc_sim_result_free(r[i]);
    fc_sim_result_free(again);
    fc_sim_result_free(other);
}

static void expect_status(const char *name, fc_status want, size_t n, const fc_shape *const *s,
                          const double *k, const fc_simulate_options *o)
{
    fc_sim_result *r = (fc_sim_result *)&failures;
    fc_error err = {{0}};
    fc_status st = fc_simulate(n, s, k, o, &r, &err);
    check(st == want && r == NULL && err.msg[0], name, "status %d, expected %d; message: %s",
          (int)st, (int)want, err.msg);
    fc_sim_result_free(st == FC_OK ? r : NULL);
}

static void errors_are_reported(const fc_shape *const *s)
{
    fc_simulate_options d, o;
    fc_simulate_options_default(&d);
    d.drops = 1000;
    d.replicas = 2;
    o = d;
    o.omega_max = 0.0;
    expect_status("zero_omega_max_is_rejected", FC_EINVAL, 1, s, NULL, &o);
    o.omega_max = -1.0;
    expect_status("negative_omega_max_is_rejected", FC_EINVAL, 1, s, NULL, &o);
    o.omega_max = NAN;
    expect_status("nan_omega_max_is_rejected", FC_EINVAL, 1, s, NULL, &o);
    o = d;
    o.npoints = 0;
    expect_status("empty_omega_grid_is_rejected", FC_EINVAL, 1, s, NULL, &o);
    o = d;
    o.drops = 0;
    expect_status("zero_drops_is_rejected", FC_EINVAL, 1, s, NULL, &o);
    o = d;
    o.drops = 5;
    o.npoints = 5;
    expect_status("plane_too_small_is_rejected", FC_EINVAL, 1, s, NULL, &o);
    o = d;
    o.drops = 2000000000;
    expect_status("too_many_drops_is_a_limit", FC_ELIMIT, 1, s, NULL, &o);
    o = d;
    o.replicas = 0;
    expect_status("zero_replicas_is_rejected", FC_EINVAL, 1, s, NULL, &o);
    o = d;
    o.threads = 0;
    expect_status("zero_threads_is_rejected", FC_EINVAL, 1, s, NULL, &o);
    o = d;
    o.aspect = 0.0;
    expect_status("zero_aspect_is_rejected", FC_EINVAL, 1, s, NULL, &o);
    double kneg[2] = {1.0, -0.5}, kzero[2] = {0.0, 0.0};
    expect_status("negative_fraction_is_rejected", FC_EINVAL, 2, s, kneg, &d);
    expect_status("all_zero_fractions_are_rejected", FC_EINVAL, 2, s, kzero, &d);
    expect_status("no_shapes_is_rejected", FC_EINVAL, 0, s, NULL, &d);
    const fc_shape *nul[1] = {NULL};
    expect_status("null_shape_is_rejected", FC_EINVAL, 1, nul, NULL, &d);
    fc_sim_particle *p = NULL;
    fc_error err = {{0}};
    fc_status st = fc_simulate_patch(1, s, NULL, &d, 0, &p, NULL, NULL, &err);
    check(st == FC_EINVAL && !p, "empty_patch_is_rejected", "status %d: %s", (int)st, err.msg);
    st = fc_simulate_patch(1, s, NULL, &d, d.drops + 1, &p, NULL, NULL, &err);
    check(st == FC_EINVAL && !p, "patch_beyond_drops_is_rejected", "status %d: %s", (int)st,
          err.msg);
    fc_sim_result_free(NULL);
}

/* Sampled lognormal feeds: exact area and shape factor at sigma = 0, the right
 * distribution otherwise, errors. */
static void lognormal_samples(void)
{
    enum { N = 2000 };
    static fc_shape *sh[N];
    fc_error err = {{0}};
    fc_status st = fc_shapes_lognormal(2.0, 0.0, -1.5, 0.0, 50, 64, 3, sh, &err);
    double worst_a = 0.0, worst_s = 0.0;
    for (int i = 0; st == FC_OK && i < 50; i++) {
        double a = fc_shape_area(sh[i]), p = fc_shape_perimeter(sh[i]);
        worst_a = fmax(worst_a, fabs(a / exp(2.0) - 1.0));
        worst_s = fmax(worst_s, fabs(p / sqrt(4.0 * M_PI * a) / (1.0 + exp(-1.5)) - 1.0));
        fc_shape_free(sh[i]);
    }
    check(st == FC_OK && worst_a < 1e-12 && worst_s < 1e-10,
          "lognormal_sample_with_zero_sigma_has_exact_area_and_shape_factor",
          "largest relative error: area %.2e, shape factor %.2e", worst_a, worst_s);
    st = fc_shapes_lognormal(3.9, 0.6, -2.1, 0.62, N, 64, 5, sh, &err);
    double m1 = 0, v1 = 0, m2 = 0, v2 = 0;
    int bad = 0;
    for (int i = 0; st == FC_OK && i < N; i++) {
        double a = fc_shape_area(sh[i]), p = fc_shape_hull_perimeter(sh[i]);
        double s = p / sqrt(4.0 * M_PI * a);
        bad += !(s >= 1.0) || !fc_shape_is_convex(sh[i]);
        double la = log(a), ls = log(fmax(s - 1.0, 1e-300));
        m1 += la / N;
        v1 += la * la / N;
        m2 += ls / N;
        v2 += ls * ls / N;
        fc_shape_free(sh[i]);
    }
    v1 = sqrt(v1 - m1 * m1);
    v2 = sqrt(v2 - m2 * m2);
    check(st == FC_OK && bad == 0 && fabs(m1 - 3.9) < 4.0 * 0.6 / sqrt(N) &&
              fabs(v1 - 0.6) < 4.0 * 0.6 / sqrt(2.0 * N),
          "lognormal_sample_areas_follow_the_distribution",
          "mean ln A %.4f (3.9), sd %.4f (0.6), %d bad shapes", m1, v1, bad);
    /* (s - 1 below the 64-gon's 4e-4 would give a disc: 9 sd below the mean, never here) */
    check(st == FC_OK && fabs(m2 + 2.1) < 4.0 * 0.62 / sqrt(N) &&
              fabs(v2 - 0.62) < 4.0 * 0.62 / sqrt(2.0 * N),
          "lognormal_sample_shape_factors_follow_the_distribution",
          "mean ln(s-1) %.4f (-2.1), sd %.4f (0.62)", m2, v2);
    fc_shape *m = NULL;
    st = fc_shape_matched(2.0, 1.3, 64, &m, &err);
    double ms = m ? fc_shape_perimeter(m) / sqrt(4.0 * M_PI * fc_shape_area(m)) : 0.0;
    check(st == FC_OK && m && fabs(fc_shape_area(m) - 2.0) < 1e-14 && fabs(ms - 1.3) < 1e-12,
          "matched_shape_has_the_area_and_shape_factor_asked", "area %.15g, s %.15g",
          m ? fc_shape_area(m) : 0.0, ms);
    fc_shape_free(m);
    st = fc_shape_matched(2.0, 0.99, 64, &m, &err);
    check(st == FC_EINVAL && !m, "matched_shape_factor_below_one_is_rejected", "status %d: %s",
          (int)st, err.msg);
    st = fc_shape_matched(-1.0, 1.2, 64, &m, &err);
    check(st == FC_EINVAL && !m, "matched_negative_area_is_rejected", "status %d: %s", (int)st,
          err.msg);
    st = fc_shape_matched(1.0, 1.0, 64, &m, &err);
    check(st == FC_OK && m && fc_shape_is_disc(m, NULL), "matched_shape_factor_one_is_a_disc",
          "status %d", (int)st);
    fc_shape_free(m);
    fc_shape *one[1] = {NULL};
    st = fc_shapes_lognormal(1.0, -0.1, 0.0, 0.1, 1, 64, 1, one, &err);
    check(st == FC_EINVAL && !one[0], "lognormal_negative_sigma_is_rejected", "status %d: %s",
          (int)st, err.msg);
    st = fc_shapes_lognormal(1.0, 0.1, 0.0, 0.1, 0, 64, 1, one, &err);
    check(st == FC_EINVAL, "lognormal_zero_particles_is_rejected", "status %d: %s", (int)st,
          err.msg);
}

/* Positions and orientations uniform (chi-square over 16 bins each; the 0.999 quantile
 * for 15 degrees of freedom is 37.7), and type fractions as asked. */
static void drops_are_uniform(const fc_shape *const *s, const double *k)
{
    enum { M = 64000, B = 16 };
    fc_simulate_options o;
    fc_simulate_options_default(&o);
    o.drops = M;
    o.seed = 31;
    fc_sim_particle *p = NULL;
    double w, h;
    fc_error err;
    if (fc_simulate_patch(2, s, k, &o, M, &p, &w, &h, &err) != FC_OK) {
        check(0, "uniform_patch_runs", "%s", err.msg);
        return;
    }
    double hx[B] = {0}, hy[B] = {0}, ha[B] = {0}, n0 = 0;
    for (size_t i = 0; i < M; i++) {
        hx[(int)(p[i].x / w * B) % B]++;
        hy[(int)(p[i].y / h * B) % B]++;
        double t = atan2(p[i].s, p[i].c) + M_PI;
        ha[(int)(t / (2.0 * M_PI) * B) % B]++;
        n0 += p[i].type == 0;
    }
    double cx = 0, cy = 0, ca = 0, e = (double)M / B;
    for (int b = 0; b < B; b++) {
        cx += (hx[b] - e) * (hx[b] - e) / e;
        cy += (hy[b] - e) * (hy[b] - e) / e;
        ca += (ha[b] - e) * (ha[b] - e) / e;
    }
    check(cx < 37.7 && cy < 37.7, "positions_are_uniform", "chi2 x %.1f, y %.1f (15 dof)", cx, cy);
    check(ca < 37.7, "orientations_are_uniform", "chi2 %.1f (15 dof)", ca);
    double f0 = n0 / M, sd = sqrt(k[0] * (1 - k[0]) / M);
    check(fabs(f0 - k[0]) < 4 * sd, "type_fractions_are_as_asked", "type 0 fraction %.4f (%.4f)",
          f0, k[0]);
    double norm = 0;
    for (size_t i = 0; i < M; i++)
        norm = fmax(norm, fabs(p[i].c * p[i].c + p[i].s * p[i].s - 1.0));
    check(norm < 1e-15, "orientations_are_unit_vectors", "largest |c^2 + s^2 - 1| %.2e", norm);
    free(p);
}

/* A long thin torus and a dilute feed: the cell grid is capped and the answer unchanged.
 * (Written first with 16 replicas, where seed 99 gave z = -3.4 at omega = 0.02; 512
 * replicas of seed 5 give z = +1.2 and +1.0 there, so that was a fluctuation of the mean
 * of 16; 128 replicas make the check less sensitive to the heavy tails of a 16-replica
 * standard error. The seed was not changed.) */
static void thin_dilute_plane_agrees(const fc_shape *const *s)
{
    fc_simulate_options o;
    fc_simulate_options_default(&o);
    o.drops = 20000;
    o.replicas = 128;
    o.npoints = 2;
    o.omega_max = 0.02;
    o.aspect = 40.0;
    o.seed = 99;
    o.threads = 2;
    fc_sim_result *r = NULL;
    fc_error err;
    fc_status st = fc_simulate(1, s, NULL, &o, &r, &err);
    if (st != FC_OK) {
        check(0, "thin_dilute_plane_runs", "%s", err.msg);
        return;
    }
    fc_feed *f = feed_for(1, s, NULL);
    fc_point pf;
    CHECK_OK(
        fc_predict_finite(f, r->plane_width * r->plane_height, (double)r->count[1], &pf, &err));
    double z1 = (r->rho_free[1] - pf.rho_free) / r->rho_free_se[1];
    double z2 = (r->rho_stick[1] - pf.rho_stick) / r->rho_stick_se[1];
    check(fabs(z1) < 3.0 && fabs(z2) < 3.0 && r->plane_width > 30.0 * r->plane_height,
          "thin_dilute_plane_agrees_with_finite_prediction",
          "plane %.4g x %.4g, z free %.2f, z stick %.2f", r->plane_width, r->plane_height, z1, z2);
    fc_feed_free(f);
    fc_sim_result_free(r);
}

int main(void)
{
    fc_error err;
    fc_shape *rect, *disc, *s1, *s2, *lshape, *ell, *tri;
    CHECK_OK(fc_shape_rect(1.0, 2.0, &rect, &err)); /* the paper's 1:2 rectangles, s = 1.197 */
    CHECK_OK(fc_shape_disc(1.0, &disc, &err));
    CHECK_OK(fc_shape_rect(40.0, 80.0, &s1, &err)); /* the paper's S1 and S2 (sect. 2.5) */
    CHECK_OK(fc_shape_rect(60.0, 120.0, &s2, &err));
    double L[] = {0, 0, 2, 0, 2, 1, 1, 1, 1, 2, 0, 2};
    CHECK_OK(fc_shape_outline(6, L, 0, &lshape, &err));
    CHECK_OK(fc_shape_ellipse(1.6, 0.8, 24, &ell, &err));
    CHECK_OK(fc_shape_regular(3, 0.7, &tri, &err));

    const fc_shape *one_rect[1] = {rect}, *one_disc[1] = {disc}, *paper[2] = {s1, s2};
    const double kpaper[2] = {0.8, 0.2};
    agree_with_predictor("identical_rectangles_1x2", 1, one_rect, NULL, 20000, 16, 11);
    agree_with_predictor("identical_discs", 1, one_disc, NULL, 20000, 16, 12);
    agree_with_predictor("paper_mixture_S1_S2_0.8_0.2", 2, paper, kpaper, 20000, 16, 13);
    const fc_shape *ellt[1] = {ell};
    agree_with_predictor("identical_ellipses_24gon", 1, ellt, NULL, 20000, 16, 14);

    standard_errors_match_spread(one_rect);

    engine_matches_brute_force("rectangles", 1, one_rect, NULL, 600, 5);
    const fc_shape *mix[4] = {lshape, disc, ell, tri};
    const double kmix[4] = {0.4, 0.2, 0.2, 0.2};
    engine_matches_brute_force("lshape_disc_ellipse_triangle", 4, mix, kmix, 600, 6);

    same_results_for_any_thread_count(paper, kpaper);
    errors_are_reported(paper);
    lognormal_samples();
    drops_are_uniform(paper, kpaper);
    thin_dilute_plane_agrees(one_rect);

    fc_shape_free(rect);
    fc_shape_free(disc);
    fc_shape_free(s1);
    fc_shape_free(s2);
    fc_shape_free(lshape);
    fc_shape_free(ell);
    fc_shape_free(tri);
    printf("%s: %d failure(s)\n", failures ? "FAIL" : "PASS", failures);
    return failures ? 1 : 0;
}

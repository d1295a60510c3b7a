/* feedcov: the size member of the public options structs (fc_feed_options,
 * fc_predict_options, fc_simulate_options, fc_csv_options): set by the _default
 * functions, a size the library does not know refused with a message naming the struct,
 * an older caller's smaller struct and a newer caller's larger one taken as far as each
 * goes. GPL-3.0-or-later. */
#define _POSIX_C_SOURCE 200809L
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "feedcov/feed.h"
#include "feedcov/io.h"
#include "feedcov/predict.h"
#include "feedcov/simulate.h"
#include "testutil.h"

/* st is FC_EINVAL and the message names the struct's size */
static void check_refused(const char *what, fc_status st, const fc_error *err, const char *name)
{
    char want[96];
    snprintf(want, sizeof want, "%s.size", name);
    CHECK(st == FC_EINVAL && strstr(err->msg, want) && strstr(err->msg, "_default"),
          "%s: status %d, message '%s' (want FC_EINVAL naming %s)", what, (int)st, err->msg, want);
}

static void defaults_set_the_size(void)
{
    fc_feed_options f;
    fc_predict_options p;
    fc_simulate_options s;
    fc_csv_options c;
    memset(&f, 0xab, sizeof f);
    memset(&p, 0xab, sizeof p);
    memset(&s, 0xab, sizeof s);
    memset(&c, 0xab, sizeof c);
    fc_feed_options_default(&f);
    fc_predict_options_default(&p);
    fc_simulate_options_default(&s);
    fc_csv_options_default(&c);
    CHECK(f.size == sizeof f, "fc_feed_options_default: size %zu, want %zu", f.size, sizeof f);
    CHECK(p.size == sizeof p, "fc_predict_options_default: size %zu, want %zu", p.size, sizeof p);
    CHECK(s.size == sizeof s, "fc_simulate_options_default: size %zu, want %zu", s.size, sizeof s);
    CHECK(c.size == sizeof c, "fc_csv_options_default: size %zu, want %zu", c.size, sizeof c);
}

/* A newer caller: the struct followed by options this library does not know, which are
 * ignored. */
typedef struct newer_feed {
    fc_feed_options o;
    double later[4];
} newer_feed;
typedef struct newer_predict {
    fc_predict_options o;
    double later[4];
} newer_predict;
typedef struct newer_simulate {
    fc_simulate_options o;
    double later[4];
} newer_simulate;
typedef struct newer_csv {
    fc_csv_options o;
    double later[4];
} newer_csv;

static void feed_options_size(void)
{
    const double k[2] = {0.8, 0.2}, a[2] = {3200, 7200}, p[2] = {240, 360};
    fc_error err = {{0}};
    fc_feed *f = NULL, *g = NULL;
    fc_feed_options o;
    fc_feed_options_default(&o);
    o.size = 0;
    check_refused("fc_feed_mixture, size 0", fc_feed_mixture(2, k, a, p, &o, &f, &err), &err,
                  "fc_feed_options");
    CHECK(f == NULL, "refused options leave no feed");
    o.size = offsetof(fc_feed_options, compress_order); /* short of the last member */
    check_refused("fc_feed_lognormal, size short of the struct",
                  fc_feed_lognormal(3.9, 0.6, -2.1, 0.62, &o, &f, &err), &err, "fc_feed_options");
    o.size = (size_t)1 << 20;
    check_refused("fc_feed_empirical, size 1 MiB", fc_feed_empirical(2, a, p, NULL, &o, &f, &err),
                  &err, "fc_feed_options");
    /* a newer caller's options, with a value of its own: taken, the value used */
    newer_feed nf;
    fc_feed_options_default(&nf.o);
    nf.o.size = sizeof nf;
    nf.o.k_sum_tol = 0.25;
    const double k2[2] = {0.8, 0.3}; /* sums to 1.1: within 0.25 only */
    CHECK_OK(fc_feed_mixture(2, k2, a, p, &nf.o, &f, &err));
    CHECK(fc_feed_mixture(2, k2, a, p, NULL, &g, &err) == FC_EINVAL,
          "the default tolerance refuses k summing to 1.1 (the newer struct's value was used)");
    fc_feed_free(f);
    fc_feed_free(g);
}

static void predict_options_size(void)
{
    fc_error err = {{0}};
    fc_feed *f = NULL;
    CHECK_OK(fc_feed_identical(1.2, &f, &err));
    fc_prediction ref, pr;
    CHECK_OK(fc_predict(f, NULL, &ref, &err));
    fc_predict_options o;
    fc_predict_options_default(&o);
    o.size = 1;
    check_refused("fc_predict, size 1", fc_predict(f, &o, &pr, &err), &err, "fc_predict_options");
    newer_predict np;
    fc_predict_options_default(&np.o);
    np.o.size = sizeof np;
    np.o.omega_rtol = 0.5; /* outside [1e-16, 1e-2]: the newer struct's value is checked */
    CHECK(fc_predict(f, &np.o, &pr, &err) == FC_EINVAL && strstr(err.msg, "omega_rtol"),
          "a newer caller's omega_rtol is taken and checked: '%s'", err.msg);
    np.o.omega_rtol = 1e-13;
    CHECK_OK(fc_predict(f, &np.o, &pr, &err));
    CHECK(pr.omega_opt == ref.omega_opt, "newer options: omega_opt %.17g, default %.17g",
          pr.omega_opt, ref.omega_opt);
    fc_feed_free(f);
}

static void simulate_options_size(void)
{
    fc_error err = {{0}};
    fc_shape *disc = NULL;
    CHECK_OK(fc_shape_disc(1.0, &disc, &err));
    const fc_shape *one[1] = {disc};
    fc_simulate_options o;
    fc_simulate_options_default(&o);
    o.drops = 200;
    o.replicas = 2;
    o.npoints = 2;
    fc_sim_result *ref = NULL, *res = NULL;
    CHECK_OK(fc_simulate(1, one, NULL, &o, &ref, &err));
    fc_simulate_options bad = o;
    bad.size = 0;
    check_refused("fc_simulate, size 0", fc_simulate(1, one, NULL, &bad, &res, &err), &err,
                  "fc_simulate_options");
    CHECK(res == NULL, "refused options leave no result");
    fc_sim_particle *pp = NULL;
    double w, h;
    check_refused("fc_simulate_patch, size 0",
                  fc_simulate_patch(1, one, NULL, &bad, 10, &pp, &w, &h, &err), &err,
                  "fc_simulate_options");
    newer_simulate ns;
    ns.o = o;
    ns.o.size = sizeof ns;
    memset(ns.later, 0xff, sizeof ns.later);
    CHECK_OK(fc_simulate(1, one, NULL, &ns.o, &res, &err));
    int same = ref && res && res->npoints == ref->npoints && res->pair_tests == ref->pair_tests;
    for (size_t g = 0; same && g < ref->npoints; g++)
        same = res->rho_free[g] == ref->rho_free[g] && res->rho_stick[g] == ref->rho_stick[g];
    CHECK(same, "a newer caller's options give the same simulation");
    CHECK_OK(fc_simulate_patch(1, one, NULL, &ns.o, 10, &pp, &w, &h, &err));
    free(pp);
    fc_sim_result_free(ref);
    fc_sim_result_free(res);
    fc_shape_free(disc);
}

static void csv_options_size(void)
{
    static const char text[] = "area,hull_perimeter\n10,12\n20,17\n30,21\n";
    const fc_csv_column spec[2] = {{"area", 1, 0.0, 1}, {"hull_perimeter", 1, 0.0, 1}};
    double *col[2] = {NULL, NULL};
    size_t n = 0;
    fc_error err = {{0}};
    fc_csv_options o;
    fc_csv_options_default(&o);
    o.size = sizeof o - 1;
    FILE *fp = fmemopen((void *)text, sizeof text - 1, "rb");
    CHECK(fp != NULL, "fmemopen");
    if (!fp)
        return;
    check_refused("fc_csv_read_stream, size one short",
                  fc_csv_read_stream(fp, "t.csv", 2, spec, &o, col, &n, &err), &err,
                  "fc_csv_options");
    fclose(fp);
    newer_csv nc;
    fc_csv_options_default(&nc.o);
    nc.o.size = sizeof nc;
    nc.o.max_rows = 2; /* the newer struct's limit applies: 3 rows are too many */
    fp = fmemopen((void *)text, sizeof text - 1, "rb");
    fc_status st = fp ? fc_csv_read_stream(fp, "t.csv", 2, spec, &nc.o, col, &n, &err) : FC_EIO;
    CHECK(st == FC_ELIMIT, "a newer caller's max_rows 2 applies to 3 rows: status %d '%s'", (int)st,
          err.msg);
    if (fp)
        fclose(fp);
    nc.o.max_rows = 3;
    fp = fmemopen((void *)text, sizeof text - 1, "rb");
    st = fp ? fc_csv_read_stream(fp, "t.csv", 2, spec, &nc.o, col, &n, &err) : FC_EIO;
    CHECK(st == FC_OK && n == 3 && col[0] && col[0][2] == 30.0,
          "newer options read the table: status %d, %zu rows", (int)st, n);
    if (fp)
        fclose(fp);
    free(col[0]);
    free(col[1]);
}

int main(int argc, char **argv)
{
    (void)argv;
    fc_test_verbose = argc > 1;
    defaults_set_the_size();
    feed_options_size();
    predict_options_size();
    simulate_options_size();
    csv_options_size();
    return fc_test_summary("test_options");
}

/* feedcov: error against run time of the predictor's numerical choices.
 *   bench_predict            lognormal quadrature tolerance and empirical compression
 * Prints Markdown tables (the README's). Not a test: timings depend on the machine.
 * GPL-3.0-or-later. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_math.h>

#include "feedcov/feed.h"
#include "feedcov/predict.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t); /* CPU time: stable on a shared machine */
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static double rel(double a, double b)
{
    return b == 0 ? fabs(a) : fabs(a - b) / fabs(b);
}

static double maxrel(const fc_prediction *p, const fc_prediction *r)
{
    double e = rel(p->omega_opt, r->omega_opt);
    double x[] = {rel(p->rho_free_max, r->rho_free_max), rel(p->rho_stick_max, r->rho_stick_max),
                  rel(p->at_opt.rho_stick, r->at_opt.rho_stick),
                  rel(p->at_opt.n_free, r->at_opt.n_free),
                  rel(p->at_opt.n_stick, r->at_opt.n_stick)};
    for (int i = 0; i < 5; i++)
        if (x[i] > e)
            e = x[i];
    return e;
}

/* Median time of `reps` full lognormal predictions (build the feed, then fc_predict). */
static double time_lognormal(const double p[4], const fc_feed_options *o, int reps,
                             fc_prediction *out, size_t *nodes)
{
    double *t = malloc(reps * sizeof *t);
    for (int r = 0; r < reps; r++) {
        double t0 = now();
        fc_feed *f;
        fc_error err;
        if (fc_feed_lognormal(p[0], p[1], p[2], p[3], o, &f, &err) != FC_OK ||
            fc_predict(f, NULL, out, &err) != FC_OK) {
            fprintf(stderr, "bench: %s\n", err.msg);
            exit(1);
        }
        *nodes = fc_feed_ntypes(f);
        fc_feed_free(f);
        t[r] = now() - t0;
    }
    for (int i = 1; i < reps; i++) /* insertion sort for the median */
        for (int j = i; j > 0 && t[j] < t[j - 1]; j--) {
            double s = t[j];
            t[j] = t[j - 1];
            t[j - 1] = s;
        }
    double m = t[reps / 2];
    free(t);
    return m;
}

static void bench_lognormal(void)
{
    const double cases[][4] = {{3.9, 0.6, -2.1, 0.62}, {0.0, 2.0, -1.0, 1.0}, {0, 4.0, -2.1, 4.0}};
    const char *names[] = {"HDPE (3.9, 0.6, -2.1, 0.62)", "wide (0, 2, -1, 1)",
                           "extreme (0, 4, -2.1, 4)"};
    const double eps[] = {1e-4, 1e-6, 1e-8, 1e-10, 1e-12, 1e-14};
    printf("### Lognormal feeds: quadrature tolerance against run time\n\n");
    printf("Full prediction (feed build + omega_opt + every output at it), CPU time, median of "
           "repeats.\n"
           "Error: largest relative error of omega_opt, rho_free_max, rho_stick_max,\n"
           "rho_stick_at_opt, n_free_at_opt, n_stick_at_opt against quad_eps = 1e-16.\n\n");
    printf("| feed | quad_eps | nodes | time (us) | max rel. error |\n|---|---|---|---|---|\n");
    for (int c = 0; c < 3; c++) {
        fc_feed_options o;
        fc_feed_options_default(&o);
        o.quad_eps = 1e-16;
        fc_prediction ref;
        size_t nodes;
        time_lognormal(cases[c], &o, 3, &ref, &nodes);
        for (int e = 0; e < 6; e++) {
            o.quad_eps = eps[e];
            fc_prediction p;
            int reps = c == 2 ? 21 : 201;
            double t = time_lognormal(cases[c], &o, reps, &p, &nodes);
            printf("| %s | %.0e%s | %zu | %.1f | %.1e |\n", names[c], eps[e],
                   eps[e] == 1e-12 ? " (default)" : "", nodes, 1e6 * t, maxrel(&p, &ref));
        }
    }
    printf("\n");
}

static void bench_empirical(size_t n)
{
    double *A = malloc(n * sizeof *A), *P = malloc(n * sizeof *P);
    unsigned long long st = 42;
    for (size_t i = 0; i < n; i++) {
        double u[2];
        for (int k = 0; k < 2; k++) {
            st = st * 6364136223846793005ull + 1442695040888963407ull;
            u[k] = ((st >> 11) + 0.5) * 0x1.0p-53;
        }
        double z1 = sqrt(-2 * log(u[0])) * cos(2 * M_PI * u[1]);
        double z2 = sqrt(-2 * log(u[0])) * sin(2 * M_PI * u[1]);
        A[i] = exp(3.9 + 0.6 * z1);
        P[i] = (1 + exp(-2.1 + 0.62 * z2)) * sqrt(4 * M_PI * A[i]);
    }
    printf("### Empirical sample of %zu particles: compression against exact sums\n\n", n);
    printf("Full prediction (feed build + omega_opt + every output at it), CPU time, best of 5.\n"
           "Error: largest relative error of the outputs against exact sums over every\n"
           "particle at every step (no compression).\n\n");
    printf("| method | time (ms) | max rel. error |\n|---|---|---|\n");
    struct {
        const char *name;
        size_t cmin;
        int bits, order;
    } cfg[] = {{"exact sums", 0, 4, 16},
               {"compressed, 4 bits, order 8", 1, 4, 8},
               {"compressed, 6 bits, order 12", 1, 6, 12},
               {"compressed, 3 bits, order 24", 1, 3, 24},
               {"compressed, 4 bits, order 16 (default)", 1, 4, 16}};
    fc_prediction ref;
    for (int c = 0; c < 5; c++) {
        fc_feed_options o;
        fc_feed_options_default(&o);
        o.compress_min = cfg[c].cmin;
        o.compress_bits = cfg[c].bits;
        o.compress_order = cfg[c].order;
        double best = 1e30;
        fc_prediction p;
        for (int r = 0; r < 5; r++) {
            double t0 = now();
            fc_feed *f;
            fc_error err;
            if (fc_feed_empirical(n, A, P, NULL, &o, &f, &err) != FC_OK ||
                fc_predict(f, NULL, &p, &err) != FC_OK) {
                fprintf(stderr, "bench: %s\n", err.msg);
                exit(1);
            }
            fc_feed_free(f);
            double t = now() - t0;
            if (t < best)
                best = t;
        }
        if (c == 0)
            ref = p;
        printf("| %s | %.1f | %.1e |\n", cfg[c].name, 1e3 * best, maxrel(&p, &ref));
    }
    printf("\n");
    free(A);
    free(P);
}

int main(int argc, char **argv)
{
    gsl_set_error_handler_off();
    size_t n = argc > 1 ? (size_t)strtoull(argv[1], NULL, 10) : 1000000;
    bench_lognormal();
    bench_empirical(n);
    return 0;
}

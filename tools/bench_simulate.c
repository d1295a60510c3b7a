/* feedcov: benchmark of the Monte Carlo deposition (issue 5). Not a test: prints
 * Markdown tables of drops per second per core, cost per drop against plane size,
 * thread scaling, and standard error against run time for the paper's Fig. 7 case
 * (identical 1:2 rectangles). Usage: bench_simulate [--quick]. GPL-3.0-or-later. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "feedcov/feed.h"
#include "feedcov/predict.h"
#include "feedcov/simulate.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* CPU seconds of the process (all threads). */
static double cpu_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double last_cpu; /* CPU seconds of the last run() */

/* Runs one simulation; returns seconds (negative on error). */
static double run(const fc_shape *const *s, size_t drops, size_t replicas, unsigned threads,
                  double omega_max, size_t npoints, uint64_t seed, fc_sim_result **keep)
{
    fc_simulate_options o;
    fc_simulate_options_default(&o);
    o.drops = drops;
    o.replicas = replicas;
    o.threads = threads;
    o.omega_max = omega_max;
    o.npoints = npoints;
    o.seed = seed;
    fc_sim_result *r = NULL;
    fc_error err;
    double t0 = now(), c0 = cpu_now();
    if (fc_simulate(1, s, NULL, &o, &r, &err) != FC_OK) {
        fprintf(stderr, "bench_simulate: %s\n", err.msg);
        return -1.0;
    }
    double dt = now() - t0;
    last_cpu = cpu_now() - c0;
    if (keep)
        *keep = r;
    else
        fc_sim_result_free(r);
    return dt;
}

int main(int argc, char **argv)
{
    int quick = argc > 1 && strcmp(argv[1], "--quick") == 0;
    fc_shape *rect;
    fc_error err;
    fc_shape_rect(1.0, 2.0, &rect, &err);
    const fc_shape *s[1] = {rect};
    char cpu[256] = "unknown";
    FILE *ci = fopen("/proc/cpuinfo", "r");
    if (ci) {
        char line[512];
        while (fgets(line, sizeof line, ci))
            if (strncmp(line, "model name", 10) == 0) {
                char *c = strchr(line, ':');
                if (c) {
                    snprintf(cpu, sizeof cpu, "%s", c + 2);
                    cpu[strcspn(cpu, "\n")] = '\0';
                }
                break;
            }
        fclose(ci);
    }
    double load[3] = {0, 0, 0};
    FILE *la = fopen("/proc/loadavg", "r");
    if (la) {
        if (fscanf(la, "%lf %lf %lf", &load[0], &load[1], &load[2]) != 3)
            load[0] = -1;
        fclose(la);
    }
    printf("machine: %s, load average at start %.2f (1 min)\n"
           "Timings are the best of 3 runs (wall clock); other processes on the machine slow "
           "them.\n\n",
           cpu, load[0]);

    /* 1. Drops per second, one core, rectangles 1x2 up to omega = 1. */
    size_t d1 = quick ? 200000 : 1000000;
    double best = 1e30, best_cpu = 1e30;
    for (int rep = 0; rep < 3; rep++) {
        double t = run(s, d1, 2, 1, 1.0, 20, 1 + (uint64_t)rep, NULL);
        if (t < 0)
            return 1;
        best = fmin(best, t);
        best_cpu = fmin(best_cpu, last_cpu);
    }
    printf("## Drops per second, one core (rectangles 1x2, omega 0 to 1, %zu drops x 2 replicas, "
           "best of 3)\n\n",
           d1);
    printf("| drops/s per core (wall) | ns per drop (wall) | drops per CPU second | ns CPU per "
           "drop |\n|---:|---:|---:|---:|\n| %.3g | %.0f | %.3g | %.0f |\n\n",
           2.0 * (double)d1 / best, 1e9 * best / (2.0 * (double)d1), 2.0 * (double)d1 / best_cpu,
           1e9 * best_cpu / (2.0 * (double)d1));

    /* 2. Cost per drop against the number of particles (plane size). */
    printf("## Cost per drop against particles per replica (one core, omega 0 to 1)\n\n");
    printf("| particles per replica | replicas | seconds | ns per drop (wall) | ns CPU per drop | "
           "exact tests per drop |\n");
    printf("|---:|---:|---:|---:|---:|---:|\n");
    size_t sizes[4] = {10000, 100000, 1000000, 10000000};
    for (int i = 0; i < (quick ? 3 : 4); i++) {
        size_t reps = sizes[i] >= 2000000 ? 1 : 2000000 / sizes[i];
        fc_sim_result *r = NULL;
        double t = 1e30, tc = 1e30;
        for (int rep = 0; rep < 3; rep++) {
            fc_sim_result_free(r);
            r = NULL;
            double ti = run(s, sizes[i], reps, 1, 1.0, 20, 7, &r);
            if (ti < 0)
                return 1;
            t = fmin(t, ti);
            tc = fmin(tc, last_cpu);
        }
        double drops = (double)sizes[i] * (double)reps;
        printf("| %zu | %zu | %.3f | %.0f | %.0f | %.2f |\n", sizes[i], reps, t, 1e9 * t / drops,
               1e9 * tc / drops, (double)r->pair_tests / drops);
        fc_sim_result_free(r);
    }
    printf("\n");

    /* 3. Thread scaling. */
    size_t d3 = quick ? 200000 : 1000000;
    double t1 = 1e30, t2 = 1e30, cpu1 = 0, cpu2 = 0;
    for (int rep = 0; rep < 3; rep++) {
        double a1 = run(s, d3, 4, 1, 1.0, 20, 3, NULL);
        double a1c = last_cpu;
        double a2 = run(s, d3, 4, 2, 1.0, 20, 3, NULL);
        double a2c = last_cpu;
        if (a1 < 0 || a2 < 0)
            return 1;
        if (a1 < t1) {
            t1 = a1;
            cpu1 = a1c;
        }
        if (a2 < t2) {
            t2 = a2;
            cpu2 = a2c;
        }
    }
    printf("## Thread scaling (%zu drops x 4 replicas)\n\n", d3);
    printf("| threads | seconds | drops/s | speed-up | CPU seconds | ns CPU per drop |\n"
           "|---:|---:|---:|---:|---:|---:|\n");
    printf("| 1 | %.3f | %.3g | 1.00 | %.3f | %.0f |\n| 2 | %.3f | %.3g | %.2f | %.3f | %.0f "
           "|\n\n",
           t1, 4.0 * d3 / t1, cpu1, 1e9 * cpu1 / (4.0 * d3), t2, 4.0 * d3 / t2, t1 / t2, cpu2,
           1e9 * cpu2 / (4.0 * d3));

    /* 4. Standard error against run time, Fig. 7 (identical 1:2 rectangles): rho_free at
     * the predicted omega_opt = 1 / (2 (1 + s^2)) (eq. 23). */
    fc_feed *f;
    double k = 1.0, a = 2.0, p = 6.0;
    fc_feed_mixture(1, &k, &a, &p, NULL, &f, &err);
    fc_prediction pr;
    fc_predict(f, NULL, &pr, &err);
    printf("## Standard error of rho_free at omega_opt = %.5f against run time (Fig. 7: "
           "identical 1:2 rectangles, predicted rho_free_max = %.6f; 2 threads)\n\n",
           pr.omega_opt, pr.rho_free_max);
    printf("| particles per replica | replicas | drops | seconds | rho_free | standard error | "
           "se x sqrt(drops) |\n|---:|---:|---:|---:|---:|---:|---:|\n");
    size_t per = quick ? 100000 : 1000000;
    size_t reps_list[4] = {4, 8, 16, 32};
    double var_pool = 0.0, dof = 0.0, rate = 0.0;
    int nrows = quick ? 2 : 4;
    for (int i = 0; i < nrows; i++) {
        fc_sim_result *r = NULL;
        /* omega grid {omega_opt, 2 omega_opt}: point 0 is omega_opt */
        double t = run(s, per, reps_list[i], 2, 2.0 * pr.omega_opt, 2, 100 + (uint64_t)i, &r);
        if (t < 0)
            return 1;
        double drops = (double)per * (double)reps_list[i];
        double sig = r->rho_free_se[0] * sqrt(drops);
        printf("| %zu | %zu | %.3g | %.2f | %.6f | %.2e | %.4f |\n", per, reps_list[i], drops, t,
               r->rho_free[0], r->rho_free_se[0], sig);
        /* pooled per-drop variance: se^2 drops has R - 1 degrees of freedom */
        var_pool += (double)(reps_list[i] - 1) * sig * sig;
        dof += (double)(reps_list[i] - 1);
        rate += drops / t / nrows;
        fc_sim_result_free(r);
    }
    /* The run to reach a standard error e: drops = (sigma1 / e)^2 (drops counted up to
     * 2 omega_opt here; the cost per drop does not depend on the grid). */
    double sigma1 = sqrt(var_pool / dof);
    printf("\nPooled se x sqrt(drops) = %.4f (%.0f degrees of freedom).\n", sigma1, dof);
    double need = (sigma1 / 1e-4) * (sigma1 / 1e-4);
    double need95 = (1.96 * sigma1 / 1e-4) * (1.96 * sigma1 / 1e-4);
    printf("To resolve rho_free_max to 1e-4 absolute: standard error 1e-4 needs about %.3g "
           "drops (%.2g s on 2 cores at %.3g drops/s); a 95%% interval of +-1e-4 needs %.3g "
           "drops (%.2g s).\n",
           need, need / rate, rate, need95, need95 / rate);
    fc_feed_free(f);
    fc_shape_free(rect);
    return 0;
}

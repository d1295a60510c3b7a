/* feedcov tests: a tiny harness. Each check prints one PASS/FAIL line with the observed
 * and expected values; main returns non-zero if any failed. GPL-3.0-or-later. */
#ifndef FEEDCOV_TESTUTIL_H
#define FEEDCOV_TESTUTIL_H

#include <math.h>

#include <gsl/gsl_math.h> /* M_PI */
#include <stdio.h>
#include <string.h>

#if defined(__has_include)
#if __has_include("feedcov/status.h") /* not for test_fmt, which is built without the library */
#include "feedcov/status.h"
#define FC_TEST_HAVE_STATUS 1
#endif
#endif

#if defined(__GNUC__)
#define FC_TEST_UNUSED __attribute__((unused))
#else
#define FC_TEST_UNUSED
#endif

static int fc_test_passed, fc_test_failed;
static int fc_test_verbose = 0;

#define CHECK(cond, ...)                                                                           \
    do {                                                                                           \
        if (cond) {                                                                                \
            fc_test_passed++;                                                                      \
            if (fc_test_verbose) {                                                                 \
                printf("PASS ");                                                                   \
                printf(__VA_ARGS__);                                                               \
                printf("\n");                                                                      \
            }                                                                                      \
        } else {                                                                                   \
            fc_test_failed++;                                                                      \
            printf("FAIL %s:%d: ", __FILE__, __LINE__);                                            \
            printf(__VA_ARGS__);                                                                   \
            printf("\n");                                                                          \
        }                                                                                          \
    } while (0)

/* |obs - exp| <= rtol * |exp| (or both exactly equal). */
FC_TEST_UNUSED static int fc_close(double obs, double expv, double rtol)
{
    if (obs == expv)
        return 1;
    if (!isfinite(obs) || !isfinite(expv))
        return 0;
    return fabs(obs - expv) <= rtol * fabs(expv);
}

#ifdef FC_TEST_HAVE_STATUS
/* A library call the test relies on: its status must be FC_OK (never ignored). */
#define CHECK_OK(call)                                                                             \
    do {                                                                                           \
        fc_status st_ok_ = (call);                                                                 \
        CHECK(st_ok_ == FC_OK, "%s: %s", #call, fc_strerror(st_ok_));                              \
    } while (0)
#endif

#define CHECK_REL(obs, expv, rtol, what)                                                           \
    do {                                                                                           \
        double o_ = (obs), e_ = (expv);                                                            \
        CHECK(fc_close(o_, e_, (rtol)), "%s: %.17g vs %.17g (rel %.3g, tol %.3g)", (what), o_, e_, \
              e_ != 0 ? fabs(o_ - e_) / fabs(e_) : fabs(o_), (double)(rtol));                      \
    } while (0)

static int fc_test_summary(const char *name)
{
    printf("%s: %d passed, %d failed\n", name, fc_test_passed, fc_test_failed);
    return fc_test_failed ? 1 : 0;
}

/* splitmix64: deterministic test randomness. */
static unsigned long long fc_test_rng_state = 0x9E3779B97F4A7C15ull;
FC_TEST_UNUSED static unsigned long long fc_test_rand64(void)
{
    unsigned long long z = (fc_test_rng_state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
FC_TEST_UNUSED static double fc_test_uniform(void)
{
    return (double)(fc_test_rand64() >> 11) * 0x1.0p-53;
}

#endif

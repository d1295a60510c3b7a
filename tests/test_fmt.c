/* feedcov tests: the CLI's number formatting (src/cli/fmt.h) against snprintf, which is
 * what it replaces: every value must come out byte for byte as printf writes it.
 * GPL-3.0-or-later. */
#include <float.h>
#include <stdint.h>
#include <stdlib.h>

#include "fmt.h"
#include "testutil.h"

static long compared;
static int mismatches; /* the first few are printed */

static void one(double v, int prec, int general)
{
    char want[512], got[FC_FMT_MAX + 1];
    snprintf(want, sizeof want, general ? "%.*g" : "%.*f", prec, v);
    char *e = general ? fc_fmt_g(got, v, prec) : fc_fmt_f(got, v, prec);
    *e = '\0';
    compared++;
    if (strcmp(want, got) != 0 && mismatches++ < 10)
        printf("  %s %a prec %d: printf \"%s\", fc_fmt \"%s\"\n", general ? "g" : "f", v, prec,
               want, got);
}

static const int PRECS[] = {0, 1, 2, 4, 6, 9, 15, 16, 17, 20};
#define NPREC (int)(sizeof PRECS / sizeof PRECS[0])

static void all_formats(double v)
{
    for (int i = 0; i < NPREC; i++) {
        one(v, PRECS[i], 0);
        one(v, PRECS[i], 1);
    }
}

static double from_bits(uint64_t b)
{
    double v;
    memcpy(&v, &b, sizeof v);
    return v;
}

int main(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    /* the special values */
    const double special[] = {0.0,     -0.0,     NAN,       -NAN,     INFINITY,     -INFINITY,
                              DBL_MIN, -DBL_MIN, DBL_MAX,   -DBL_MAX, DBL_TRUE_MIN, 1.0,
                              -1.0,    0.5,      1e-5,      9.99995,  0.00005,      1e15,
                              1e16,    1e17,     123456789, 0.1,      2.5};
    for (size_t i = 0; i < sizeof special / sizeof special[0]; i++)
        all_formats(special[i]);
    int m0 = mismatches;
    CHECK(m0 == 0, "special values (0, -0, nan, inf, extremes): %d mismatches", m0);

    /* ties: i / 2^m has a finite binary expansion, so at precisions near m its decimal
     * expansion ends in a 5 exactly where printf must round half to even */
    for (int m = 1; m <= 24; m++)
        for (int k = 0; k < 400; k++) {
            double v = (double)(fc_test_rand64() % 200000) / (double)(1u << m);
            all_formats(v);
            all_formats(-v);
        }
    int m1 = mismatches - m0;
    CHECK(m1 == 0, "exact binary fractions i/2^m, m = 1..24 (ties): %d mismatches", m1);

    /* the table's values: areas, lengths, ratios, coordinates from 1e-3 to 1e7 */
    for (int k = 0; k < 60000; k++) {
        double v = exp(log(1e-3) + fc_test_uniform() * (log(1e7) - log(1e-3)));
        all_formats(v);
    }
    int m2 = mismatches - m0 - m1;
    CHECK(m2 == 0, "60000 values log-uniform over 1e-3..1e7: %d mismatches", m2);

    /* any double: random bit patterns (every exponent, subnormals, nan payloads) */
    for (int k = 0; k < 40000; k++)
        all_formats(from_bits(fc_test_rand64()));
    int m3 = mismatches - m0 - m1 - m2;
    CHECK(m3 == 0, "40000 random bit patterns: %d mismatches", m3);

    /* the shortest round trip: strtod reads it back as the same double, and no shortest
     * exact %g text (the fewest digits, %.{d}g) is shorter; the specials as %g writes them */
    {
        int bad_back = 0, not_short = 0;
        for (int k = 0; k < 100000; k++) {
            double v = k < 50000 ? exp(log(1e-9) + fc_test_uniform() * (log(1e9) - log(1e-9)))
                                 : from_bits(fc_test_rand64());
            if (!isfinite(v))
                continue;
            char got[FC_FMT_MAX + 1], g[400];
            *fc_fmt_r(got, v) = '\0';
            if (strtod(got, NULL) != v && bad_back++ < 5)
                printf("  r %a: \"%s\" reads back as %a\n", v, got, strtod(got, NULL));
            for (int d = 1; d <= 17; d++) {
                snprintf(g, sizeof g, "%.*g", d, v);
                if (strtod(g, NULL) == v)
                    break;
            }
            if (strlen(g) < strlen(got) && not_short++ < 5)
                printf("  r %a: \"%s\" but \"%s\" reads back too\n", v, got, g);
        }
        CHECK(bad_back == 0, "fc_fmt_r: 100000 values read back exactly: %d do not", bad_back);
        CHECK(not_short == 0, "fc_fmt_r: no shortest %%g text is shorter: %d are", not_short);
        const double sp[] = {NAN, -NAN, INFINITY, -INFINITY};
        int sm = 0;
        for (int i = 0; i < 4; i++) {
            char want[32], got[FC_FMT_MAX + 1];
            snprintf(want, sizeof want, "%g", sp[i]);
            *fc_fmt_r(got, sp[i]) = '\0';
            sm += strcmp(want, got) != 0;
        }
        CHECK(sm == 0, "fc_fmt_r: nan and inf as %%g writes them: %d differ", sm);
    }

    /* an out-of-range precision writes "?" */
    char b[FC_FMT_MAX + 1];
    *fc_fmt_f(b, 1.0, 21) = '\0';
    CHECK(strcmp(b, "?") == 0, "precision 21 refused: \"%s\"", b);
    *fc_fmt_g(b, 1.0, -1) = '\0';
    CHECK(strcmp(b, "?") == 0, "precision -1 refused: \"%s\"", b);

    printf("compared %ld formatted values\n", compared);
    return fc_test_summary("test_fmt");
}

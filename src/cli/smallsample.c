/* feedcov command line: samples too small for a bootstrap interval. GPL-3.0-or-later. */
#include "smallsample.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct particle {
    double a, p, w;
} particle;

static int cmp_particle(const void *x, const void *y)
{
    const particle *u = x, *v = y;
    if (u->a != v->a)
        return u->a < v->a ? -1 : 1;
    if (u->p != v->p)
        return u->p < v->p ? -1 : 1;
    if (u->w != v->w)
        return u->w < v->w ? -1 : 1;
    return 0;
}

int fc_boot_too_small(size_t n, const double *area, const double *perim, const double *weight,
                      double level, char *note, size_t len)
{
    /* distinct particles of positive weight: stop counting at the threshold */
    size_t m = 0;
    particle *v = malloc((n ? n : 1) * sizeof *v);
    size_t k = 0;
    if (v) {
        for (size_t i = 0; i < n; i++)
            if (!weight || weight[i] > 0)
                v[k++] = (particle){area[i], perim[i], weight ? weight[i] : 1.0};
        qsort(v, k, sizeof *v, cmp_particle);
        for (size_t i = 0; i < k; i++)
            if (i == 0 || cmp_particle(&v[i - 1], &v[i]) != 0)
                m++;
        free(v);
    } else { /* out of memory: count the rows, an upper bound */
        m = n;
    }
    if (m >= FC_BOOT_MIN_DISTINCT)
        return 0;
    /* at most C(n + m - 1, n) = C(n + m - 1, m - 1) distinct resamples */
    double c = 1;
    for (size_t j = 1; j + 1 <= m; j++)
        c = c * (double)(n + j) / (double)j;
    snprintf(note, len,
             "%zu distinct particle%s: at most %.0f distinct resample%s; the %g %% intervals are "
             "not meaningful below %d distinct particles",
             m, m == 1 ? "" : "s", floor(c + 0.5), c < 1.5 ? "" : "s", 100 * level,
             FC_BOOT_MIN_DISTINCT);
    return 1;
}

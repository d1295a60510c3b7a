/* feedcov: a list of sieve apertures parsed (include/feedcov/sizes.h). GPL-3.0-or-later. */
#include "feedcov/sizes.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

fc_status fc_sieves_parse(const char *text, double *a, size_t *n, fc_error *err)
{
    *n = 0;
    size_t m = 0;
    if (!text || !*text)
        return fc_error_set(err, FC_EINVAL, "no sieve apertures given (e.g. 1,2,4,8)");
    const char *s = text;
    for (;;) {
        while (*s == ' ')
            s++;
        const size_t k = m + 1;
        if (m == FC_SIEVES_MAX)
            return fc_error_set(err, FC_EINVAL, "more than %d sieves", FC_SIEVES_MAX);
        char *end = NULL;
        errno = 0;
        const double v = (*s == '\0' || *s == ',') ? NAN : strtod(s, &end);
        if (isnan(v) || end == s) {
            const size_t len = strcspn(s, ",");
            return fc_error_set(err, FC_EINVAL, "sieve %zu ('%.*s') is not a number", k,
                                (int)(len > 40 ? 40 : len), s);
        }
        if (errno == ERANGE || !(v > 0) || !isfinite(v))
            return fc_error_set(err, FC_EINVAL, "sieve %zu is %g: apertures must be > 0 and finite",
                                k, v);
        if (m > 0 && !(v > a[m - 1]))
            return fc_error_set(err, FC_EINVAL,
                                "sieve %zu (%g) is not larger than the one before it (%g): give "
                                "the apertures increasing",
                                k, v, a[m - 1]);
        a[m++] = v;
        s = end;
        while (*s == ' ')
            s++;
        if (*s == '\0') {
            *n = m;
            return FC_OK;
        }
        if (*s != ',')
            return fc_error_set(err, FC_EINVAL, "sieve %zu: '%c' after the number, not a comma", k,
                                *s);
        s++;
    }
}

/* libFuzzer harness: the sieve list (feedcov analyze --sieves, fc_sieves_parse), then the
 * size distribution on what it accepts. Input: the first line is the sieve list; the
 * rest, numbers separated by white space, are the sizes (those > 0 and finite kept).
 * Aborts on a broken invariant: 1..FC_SIEVES_MAX apertures, positive, finite, strictly
 * increasing; the shares passing them in [0, 1] and not decreasing; D10 <= D50 <= D90
 * within the sizes' range. GPL-3.0-or-later. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "feedcov/sizes.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    char *rest = strchr(text, '\n');
    if (rest)
        *rest++ = '\0';
    double a[FC_SIEVES_MAX];
    size_t n = 0;
    fc_error err;
    if (fc_sieves_parse(text, a, &n, &err) != FC_OK) {
        if (n != 0 || !err.msg[0])
            abort();
        free(text);
        return 0;
    }
    if (n < 1 || n > FC_SIEVES_MAX)
        abort();
    for (size_t k = 0; k < n; k++)
        if (!(a[k] > 0) || !isfinite(a[k]) || (k > 0 && !(a[k] > a[k - 1])))
            abort();
    double x[256];
    size_t m = 0;
    for (char *s = rest; s && *s && m < 256;) {
        char *end;
        const double v = strtod(s, &end);
        if (end == s) {
            s++;
            continue;
        }
        if (v > 0 && isfinite(v))
            x[m++] = v;
        s = end;
    }
    if (m == 0) {
        free(text);
        return 0;
    }
    double pass[FC_SIEVES_MAX], d[3], lo = x[0], hi = x[0];
    const double p[3] = {0.1, 0.5, 0.9};
    for (size_t i = 0; i < m; i++)
        lo = fmin(lo, x[i]), hi = fmax(hi, x[i]);
    for (int r = 0; r <= 3; r++) {
        if (fc_size_passing(m, x, NULL, r, n, a, pass, &err) != FC_OK)
            continue; /* x^r of the sizes may underflow to a total of 0 */
        for (size_t k = 0; k < n; k++)
            if (!(pass[k] >= 0 && pass[k] <= 1) || (k > 0 && pass[k] < pass[k - 1]))
                abort();
        if (fc_size_quantiles(m, x, NULL, r, 3, p, d, &err) != FC_OK)
            abort(); /* passing accepted the same sample */
        if (!(lo <= d[0] && d[0] <= d[1] && d[1] <= d[2] && d[2] <= hi))
            abort();
    }
    free(text);
    return 0;
}

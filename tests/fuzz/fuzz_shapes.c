/* libFuzzer harness: particle outlines (fc_shape_outline, with and without the hull), the
 * exact overlap test on them, and a small deposition. The input's bytes are read as
 * doubles: two outlines of up to 24 vertices each. GPL-3.0-or-later. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "feedcov/simulate.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Next double of the input, or 0 when it runs out. */
static double take(const uint8_t **p, size_t *left)
{
    double v = 0.0;
    if (*left >= sizeof v) {
        memcpy(&v, *p, sizeof v);
        *p += sizeof v;
        *left -= sizeof v;
    }
    return v;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 3)
        return 0;
    size_t n[2] = {3 + data[0] % 22, 3 + data[1] % 22};
    int hull = data[2] & 1;
    const uint8_t *p = data + 3;
    size_t left = size - 3;
    fc_shape *s[2] = {NULL, NULL};
    fc_error err;
    for (int k = 0; k < 2; k++) {
        double xy[48];
        for (size_t i = 0; i < 2 * n[k]; i++)
            xy[i] = take(&p, &left);
        if (fc_shape_outline(n[k], xy, hull, &s[k], &err) != FC_OK)
            s[k] = NULL;
    }
    if (s[0] && s[1]) {
        double ra = fc_shape_radius(s[0]), rb = fc_shape_radius(s[1]);
        if (isfinite(ra) && isfinite(rb) && ra < 1e100 && rb < 1e100) {
            for (int t = 0; t < 16; t++) {
                double ang = t * 0.7, d = (ra + rb) * (t % 5) / 4.0;
                double c = cos(ang), sn = sin(ang);
                int a = fc_shape_overlap(s[0], 0.0, 0.0, 1.0, 0.0, s[1], d * c, d * sn, c, sn);
                int b = fc_shape_overlap(s[1], d * c, d * sn, c, sn, s[0], 0.0, 0.0, 1.0, 0.0);
                if (a < 0 || b < 0)
                    abort(); /* out of memory cannot happen for 24-vertex outlines */
            }
            fc_simulate_options o;
            fc_simulate_options_default(&o);
            o.drops = 64;
            o.omega_max = 0.05;
            fc_sim_particle *pp = NULL;
            const fc_shape *const sh[2] = {s[0], s[1]};
            if (fc_simulate_patch(2, sh, NULL, &o, o.drops, &pp, NULL, NULL, &err) == FC_OK)
                free(pp);
        }
    }
    fc_shape_free(s[0]);
    fc_shape_free(s[1]);
    return 0;
}

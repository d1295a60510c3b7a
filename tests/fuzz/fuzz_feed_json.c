/* libFuzzer harness: feed descriptions in JSON, then the predictor on what is accepted.
 * GPL-3.0-or-later. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "feedcov/feed.h"
#include "feedcov/io.h"
#include "feedcov/predict.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int once;
    if (!once) {
        gsl_set_error_handler_off();
        once = 1;
    }
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    fc_feed *f;
    fc_error err;
    char name[64];
    if (fc_feed_parse_json(text, "fuzz", NULL, &f, name, sizeof name, &err) == FC_OK) {
        fc_prediction p;
        if (fc_predict(f, NULL, &p, &err) == FC_OK) { /* p is only defined on success */
            if (!isfinite(p.omega_opt) || !(p.rho_free_max >= 0) ||
                !(p.rho_free_max <= p.rho_stick_max * (1 + 1e-12)))
                abort();
            /* a valid feed at a finite omega >= 0: fc_predict_at must succeed, finitely */
            fc_point q;
            if (fc_predict_at(f, 3.0 * p.omega_opt, &q, &err) != FC_OK || !isfinite(q.rho_free) ||
                !isfinite(q.rho_stick))
                abort();
        }
        fc_feed_free(f);
    }
    free(text);
    return 0;
}

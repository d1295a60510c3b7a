/* libFuzzer harness: edits.json (feedcov/edits.h), then what is accepted applied to an image
 * of the identity of its first entry: every id it rejects is one the image has, each
 * rejected once, and the counts agree. GPL-3.0-or-later. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../../src/io/edits_impl.h"
#include "feedcov/edits.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fc_edits *e = NULL;
    fc_error err;
    /* not NUL-terminated: the parser takes the length */
    if (fc_edits_parse((const char *)data, size, "fuzz", &e, &err) != FC_OK)
        return 0;
    if (fc_edits_image_count(e) > 0) {
        fc_edits_identity id = e->img[0].id;
        if (id.particles <= 100000) {
            unsigned char *keep = malloc(id.particles ? id.particles : 1);
            size_t rej = 0;
            if (keep && fc_edits_apply(e, &id, keep, &rej, &err) == FC_OK) {
                size_t zeros = 0;
                for (size_t i = 0; i < id.particles; i++)
                    zeros += keep[i] == 0;
                if (zeros != rej || rej != e->img[0].nreject)
                    abort();
            }
            free(keep);
        }
        if (fc_edits_check_images(e, &id, 1, &err) == FC_OK && fc_edits_image_count(e) != 1)
            abort(); /* entries are of distinct images: one identity matches one entry */
    }
    fc_edits_free(e);
    return 0;
}

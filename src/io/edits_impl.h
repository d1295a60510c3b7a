/* feedcov: the parsed edits (edits.c, edits_apply.c; not installed). GPL-3.0-or-later. */
#ifndef FEEDCOV_EDITS_IMPL_H
#define FEEDCOV_EDITS_IMPL_H

#include <stddef.h>

#include "feedcov/edits.h"

typedef struct fc_edits_image {
    fc_edits_identity id; /* the image and segmentation the edits were made on */
    size_t *reject;       /* the particle ids rejected, increasing, each once */
    size_t nreject;
} fc_edits_image;

struct fc_edits {
    fc_edits_image *img;
    size_t n;
};

#endif

/* feedcov: corrections of the segmentation (edits.json): the particles a user rejected in
 * the report page, and the identity of the image and of its segmentation they were made on,
 * so that they are applied only to the same particles.
 *
 * Copyright (C) 2026 the feedcov authors. GPL-3.0-or-later.
 *
 * The file (written by report.html's review, see docs/cli.md):
 *   {"feedcov_edits": 1,
 *    "images": [{"name": "photo.jpg", "bytes": 123456, "crc32": "89abcdef",
 *                "particles": 57, "segmentation": "01234567",
 *                "edits": [{"action": "reject", "particle": 12}, ...]}, ...]}
 * name is the image's file name without its folder, bytes and crc32 (hex, zlib's CRC-32)
 * those of the file, particles the number the measurement found and segmentation the
 * CRC-32 of their measurement (fc_edits_digest), particle a particle's id (1-based, the id
 * of particles.csv and of the overlay). The only action of this version is "reject".
 *
 * Ownership: an fc_edits is made by fc_edits_parse or fc_edits_read and freed by
 * fc_edits_free (NULL is harmless). Threads: an fc_edits is read-only after parsing; any
 * number of threads may apply it at once. Nothing here keeps global state. */
#ifndef FEEDCOV_EDITS_H
#define FEEDCOV_EDITS_H

#include <stddef.h>
#include <stdint.h>

#include "feedcov/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct fc_edits fc_edits;

/* What identifies an image and its segmentation. */
typedef struct fc_edits_identity {
    char name[256];        /* the file name without its folder */
    uint64_t bytes;        /* the file's size */
    uint32_t crc32;        /* the file's CRC-32 */
    size_t particles;      /* the particles the measurement found */
    uint32_t segmentation; /* fc_edits_digest of their measurement */
} fc_edits_identity;

/* Parses the edits.json text (len bytes; need not be NUL-terminated); name is used in
 * messages. The caller frees *out with fc_edits_free. Errors: FC_EFORMAT naming the key
 * and the entry (not JSON, a missing or mistyped key, an unknown action, a particle id
 * below 1, two entries for one image), FC_ELIMIT (more than 16 MiB of text), FC_ENOMEM. */
fc_status fc_edits_parse(const char *text, size_t len, const char *name, fc_edits **out,
                         fc_error *err);

/* The same from the file at path. Errors: FC_EIO, and those of fc_edits_parse. */
fc_status fc_edits_read(const char *path, fc_edits **out, fc_error *err);

void fc_edits_free(fc_edits *e);

/* The number of image entries in e. */
size_t fc_edits_image_count(const fc_edits *e);

/* The name, size and CRC-32 of the file at path into id (particles and segmentation are
 * left to the caller). Errors: FC_EIO. */
fc_status fc_edits_identify_file(const char *path, fc_edits_identity *id, fc_error *err);

/* The CRC-32 of the n doubles v (their IEEE bytes, little-endian): the segmentation's
 * digest, over the numbers every particle's measurement is made of. */
uint32_t fc_edits_digest(const double *v, size_t n);

/* Applies e to the image id: keep[0..id->particles) is set to 1, then to 0 for each
 * particle e rejects on this image; *rejected (may be NULL) counts them. An image e has
 * no entry for is left as it is. Errors: FC_EINVAL, with one line naming the image, when
 * e's entry of this name is for another file (size or CRC-32) or another segmentation
 * (particle count or digest: other options) or names a particle the image does not have. */
fc_status fc_edits_apply(const fc_edits *e, const fc_edits_identity *id, unsigned char *keep,
                         size_t *rejected, fc_error *err);

/* Checks that every entry of e is for one of the n images ids (by name, size and CRC-32).
 * Errors: FC_EINVAL naming the first entry that is not, and why. */
fc_status fc_edits_check_images(const fc_edits *e, const fc_edits_identity *ids, size_t n,
                                fc_error *err);

#ifdef __cplusplus
}
#endif

#endif

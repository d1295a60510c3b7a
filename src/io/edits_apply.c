/* feedcov: the edits of edits.json matched to an image and its segmentation, and applied:
 * which particles are kept (edits.h). GPL-3.0-or-later. */
#include "feedcov/edits.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

#include <zlib.h>

#include "edits_impl.h"

fc_status fc_edits_identify_file(const char *path, fc_edits_identity *id, fc_error *err)
{
    if (!path || !id)
        return fc_error_set(err, FC_EINVAL, "fc_edits_identify_file: NULL argument");
    memset(id, 0, sizeof *id);
    const char *b = strrchr(path, '/');
    snprintf(id->name, sizeof id->name, "%s", b ? b + 1 : path);
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return fc_error_set(err, FC_EIO, "%s: cannot open: %s", path, strerror(errno));
    unsigned char buf[1 << 16];
    uLong crc = crc32(0L, Z_NULL, 0);
    size_t got;
    while ((got = fread(buf, 1, sizeof buf, fp)) > 0) {
        crc = crc32(crc, buf, (uInt)got);
        id->bytes += got;
    }
    int bad = ferror(fp);
    fclose(fp);
    if (bad)
        return fc_error_set(err, FC_EIO, "%s: read error", path);
    id->crc32 = (uint32_t)crc;
    return FC_OK;
}

uint32_t fc_edits_digest(const double *v, size_t n)
{
    uLong crc = crc32(0L, Z_NULL, 0);
    for (size_t i = 0; i < n; i++) {
        uint64_t u;
        memcpy(&u, &v[i], sizeof u);
        unsigned char b[8];
        for (int k = 0; k < 8; k++)
            b[k] = (unsigned char)(u >> (8 * k));
        crc = crc32(crc, b, 8);
    }
    return (uint32_t)crc;
}

static const fc_edits_image *entry_named(const fc_edits *e, const fc_edits_identity *id)
{
    for (size_t i = 0; e && i < e->n; i++) {
        const fc_edits_identity *a = &e->img[i].id;
        if (strcmp(a->name, id->name) == 0 && a->bytes == id->bytes && a->crc32 == id->crc32)
            return &e->img[i];
    }
    return NULL;
}

fc_status fc_edits_apply(const fc_edits *e, const fc_edits_identity *id, unsigned char *keep,
                         size_t *rejected, fc_error *err)
{
    if (!id || (!keep && id->particles))
        return fc_error_set(err, FC_EINVAL, "fc_edits_apply: NULL argument");
    if (rejected)
        *rejected = 0;
    if (id->particles)
        memset(keep, 1, id->particles);
    /* the entry for this very file (fc_edits_check_images: every entry is for an input) */
    const fc_edits_image *im = entry_named(e, id);
    if (!im)
        return FC_OK;
    if (im->id.particles != id->particles || im->id.segmentation != id->segmentation)
        return fc_error_set(err, FC_EINVAL,
                            "edits for %s were made on another segmentation (%zu particles, "
                            "digest %08x; now %zu, %08x): other measurement options?",
                            id->name, im->id.particles, im->id.segmentation, id->particles,
                            id->segmentation);
    for (size_t k = 0; k < im->nreject; k++) {
        size_t p = im->reject[k];
        if (p > id->particles)
            return fc_error_set(err, FC_EINVAL, "edits for %s reject particle %zu of %zu", id->name,
                                p, id->particles);
        keep[p - 1] = 0;
    }
    if (rejected)
        *rejected = im->nreject;
    return FC_OK;
}

fc_status fc_edits_check_images(const fc_edits *e, const fc_edits_identity *ids, size_t n,
                                fc_error *err)
{
    for (size_t i = 0; e && i < e->n; i++) {
        const fc_edits_identity *a = &e->img[i].id;
        int named = 0, same = 0;
        for (size_t j = 0; j < n && !same; j++) {
            if (strcmp(a->name, ids[j].name) != 0)
                continue;
            named = 1;
            same = a->bytes == ids[j].bytes && a->crc32 == ids[j].crc32;
        }
        if (!same)
            return fc_error_set(err, FC_EINVAL,
                                named ? "edits for %s were made on another file of that name "
                                        "(%llu bytes, CRC-32 %08x)"
                                      : "edits for %s: no such image among the inputs "
                                        "(%llu bytes, CRC-32 %08x)",
                                a->name, (unsigned long long)a->bytes, a->crc32);
    }
    return FC_OK;
}

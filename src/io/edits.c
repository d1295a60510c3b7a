/* feedcov: edits.json, the corrections of the segmentation made in the report page, parsed
 * (cJSON) into the images they are for and the particles they reject (edits.h).
 * GPL-3.0-or-later. */
#include "feedcov/edits.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "edits_impl.h"

#define FC_EDITS_MAX_BYTES (16u << 20)

void fc_edits_free(fc_edits *e)
{
    if (!e)
        return;
    for (size_t i = 0; i < e->n; i++)
        free(e->img[i].reject);
    free(e->img);
    free(e);
}

size_t fc_edits_image_count(const fc_edits *e)
{
    return e ? e->n : 0;
}

/* A whole number in [lo, hi] from item, or FC_EFORMAT naming key. */
static fc_status whole(const cJSON *item, const char *key, double lo, double hi, double *v,
                       const char *name, size_t entry, fc_error *err)
{
    if (!cJSON_IsNumber(item) || !(item->valuedouble >= lo && item->valuedouble <= hi) ||
        item->valuedouble != floor(item->valuedouble)) {
        return fc_error_set(err, FC_EFORMAT, "%s: images[%zu].%s: %s", name, entry, key,
                            item ? "not a whole number in range" : "missing");
    }
    *v = item->valuedouble;
    return FC_OK;
}

/* A CRC-32 in hex (8 digits) from item, or FC_EFORMAT naming key. */
static fc_status hex32(const cJSON *item, const char *key, uint32_t *v, const char *name,
                       size_t entry, fc_error *err)
{
    const char *s = cJSON_GetStringValue(item);
    unsigned long u = 0;
    int ok = s && strlen(s) == 8 && strspn(s, "0123456789abcdefABCDEF") == 8;
    if (ok)
        u = strtoul(s, NULL, 16);
    if (!ok)
        return fc_error_set(err, FC_EFORMAT, "%s: images[%zu].%s: %s", name, entry, key,
                            item ? "not 8 hexadecimal digits" : "missing");
    *v = (uint32_t)u;
    return FC_OK;
}

static int cmp_size(const void *a, const void *b)
{
    size_t x = *(const size_t *)a, y = *(const size_t *)b;
    return x < y ? -1 : x > y;
}

/* The edits of one image entry: the particles rejected, sorted, each once. */
static fc_status parse_edits(const cJSON *list, fc_edits_image *im, const char *name, size_t entry,
                             fc_error *err)
{
    if (!cJSON_IsArray(list))
        return fc_error_set(err, FC_EFORMAT, "%s: images[%zu].edits: %s", name, entry,
                            list ? "not an array" : "missing");
    size_t m = (size_t)cJSON_GetArraySize(list);
    im->reject = malloc((m ? m : 1) * sizeof *im->reject);
    if (!im->reject)
        return fc_error_set(err, FC_ENOMEM, "%s: out of memory", name);
    size_t k = 0;
    const cJSON *ed;
    cJSON_ArrayForEach(ed, list)
    {
        const char *action = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(ed, "action"));
        if (!cJSON_IsObject(ed) || !action)
            return fc_error_set(err, FC_EFORMAT, "%s: images[%zu].edits[%zu]: no \"action\"", name,
                                entry, k);
        if (strcmp(action, "reject") != 0)
            return fc_error_set(err, FC_EFORMAT,
                                "%s: images[%zu].edits[%zu]: action \"%.40s\" is not one this "
                                "version applies (reject)",
                                name, entry, k, action);
        const cJSON *p = cJSON_GetObjectItemCaseSensitive(ed, "particle");
        if (!cJSON_IsNumber(p) || !(p->valuedouble >= 1 && p->valuedouble <= 1e15) ||
            p->valuedouble != floor(p->valuedouble))
            return fc_error_set(err, FC_EFORMAT, "%s: images[%zu].edits[%zu].particle: %s", name,
                                entry, k,
                                p ? "not a particle id (a whole number >= 1)" : "missing");
        im->reject[k++] = (size_t)p->valuedouble;
    }
    qsort(im->reject, k, sizeof *im->reject, cmp_size);
    size_t u = 0;
    for (size_t i = 0; i < k; i++)
        if (u == 0 || im->reject[u - 1] != im->reject[i])
            im->reject[u++] = im->reject[i];
    im->nreject = u;
    return FC_OK;
}

static fc_status parse_image(const cJSON *o, fc_edits_image *im, const char *name, size_t entry,
                             fc_error *err)
{
    if (!cJSON_IsObject(o))
        return fc_error_set(err, FC_EFORMAT, "%s: images[%zu]: not an object", name, entry);
    const char *nm = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(o, "name"));
    if (!nm || !*nm || strlen(nm) >= sizeof im->id.name || strchr(nm, '/'))
        return fc_error_set(err, FC_EFORMAT, "%s: images[%zu].name: %s", name, entry,
                            nm ? "not a file name (without folder, under 256 bytes)" : "missing");
    memcpy(im->id.name, nm, strlen(nm) + 1);
    double bytes = 0, parts = 0;
    fc_status st = whole(cJSON_GetObjectItemCaseSensitive(o, "bytes"), "bytes", 0,
                         9007199254740992.0, &bytes, name, entry, err);
    if (st == FC_OK)
        st = whole(cJSON_GetObjectItemCaseSensitive(o, "particles"), "particles", 0, 1e15, &parts,
                   name, entry, err);
    if (st == FC_OK)
        st = hex32(cJSON_GetObjectItemCaseSensitive(o, "crc32"), "crc32", &im->id.crc32, name,
                   entry, err);
    if (st == FC_OK)
        st = hex32(cJSON_GetObjectItemCaseSensitive(o, "segmentation"), "segmentation",
                   &im->id.segmentation, name, entry, err);
    if (st != FC_OK)
        return st;
    im->id.bytes = (uint64_t)bytes;
    im->id.particles = (size_t)parts;
    return parse_edits(cJSON_GetObjectItemCaseSensitive(o, "edits"), im, name, entry, err);
}

static fc_status parse_tree(const cJSON *root, const char *name, fc_edits *e, fc_error *err)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(root, "feedcov_edits");
    if (!cJSON_IsObject(root) || !cJSON_IsNumber(v))
        return fc_error_set(err, FC_EFORMAT, "%s: not an edits file (no \"feedcov_edits\")", name);
    if (v->valuedouble != 1)
        return fc_error_set(err, FC_EFORMAT, "%s: feedcov_edits %g: this version reads version 1",
                            name, v->valuedouble);
    const cJSON *imgs = cJSON_GetObjectItemCaseSensitive(root, "images");
    if (!cJSON_IsArray(imgs))
        return fc_error_set(err, FC_EFORMAT, "%s: images: %s", name,
                            imgs ? "not an array" : "missing");
    size_t m = (size_t)cJSON_GetArraySize(imgs);
    e->img = calloc(m ? m : 1, sizeof *e->img);
    if (!e->img)
        return fc_error_set(err, FC_ENOMEM, "%s: out of memory", name);
    const cJSON *o;
    cJSON_ArrayForEach(o, imgs)
    {
        fc_status st = parse_image(o, &e->img[e->n], name, e->n, err);
        e->n++; /* its arrays are freed with the others */
        if (st != FC_OK)
            return st;
        for (size_t j = 0; j + 1 < e->n; j++) {
            const fc_edits_identity *a = &e->img[j].id, *b = &e->img[e->n - 1].id;
            if (strcmp(a->name, b->name) == 0 && a->bytes == b->bytes && a->crc32 == b->crc32)
                return fc_error_set(err, FC_EFORMAT, "%s: images[%zu] and images[%zu]: one image",
                                    name, j, e->n - 1);
        }
    }
    return FC_OK;
}

fc_status fc_edits_parse(const char *text, size_t len, const char *name, fc_edits **out,
                         fc_error *err)
{
    if (!out)
        return fc_error_set(err, FC_EINVAL, "fc_edits_parse: NULL argument");
    *out = NULL;
    name = name ? name : "edits";
    if (!text)
        return fc_error_set(err, FC_EINVAL, "fc_edits_parse: NULL argument");
    if (len > FC_EDITS_MAX_BYTES)
        return fc_error_set(err, FC_ELIMIT, "%s: larger than %u bytes", name, FC_EDITS_MAX_BYTES);
    const char *end = NULL;
    cJSON *root = cJSON_ParseWithLengthOpts(text, len, &end, 0);
    if (!root)
        return fc_error_set(err, FC_EFORMAT, "%s: not JSON (at byte %td)", name,
                            end && end >= text ? end - text : (ptrdiff_t)0);
    fc_edits *e = calloc(1, sizeof *e);
    fc_status st = e ? parse_tree(root, name, e, err)
                     : fc_error_set(err, FC_ENOMEM, "%s: out of memory", name);
    cJSON_Delete(root);
    if (st != FC_OK) {
        fc_edits_free(e);
        return st;
    }
    *out = e;
    return FC_OK;
}

fc_status fc_edits_read(const char *path, fc_edits **out, fc_error *err)
{
    if (!path || !out)
        return fc_error_set(err, FC_EINVAL, "fc_edits_read: NULL argument");
    *out = NULL;
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return fc_error_set(err, FC_EIO, "%s: cannot open: %s", path, strerror(errno));
    size_t cap = 4096, len = 0;
    char *buf = malloc(cap);
    fc_status st = FC_OK;
    while (buf && st == FC_OK) {
        if (len == cap) {
            char *nb = cap > FC_EDITS_MAX_BYTES ? NULL : realloc(buf, cap * 2);
            if (!nb) {
                st = cap > FC_EDITS_MAX_BYTES
                         ? fc_error_set(err, FC_ELIMIT, "%s: larger than %u bytes", path,
                                        FC_EDITS_MAX_BYTES)
                         : fc_error_set(err, FC_ENOMEM, "%s: out of memory", path);
                break;
            }
            buf = nb;
            cap *= 2;
        }
        size_t got = fread(buf + len, 1, cap - len, fp);
        len += got;
        if (got == 0) {
            if (ferror(fp))
                st = fc_error_set(err, FC_EIO, "%s: read error: %s", path, strerror(errno));
            break;
        }
    }
    fclose(fp);
    if (!buf)
        return fc_error_set(err, FC_ENOMEM, "%s: out of memory", path);
    if (st == FC_OK)
        st = fc_edits_parse(buf, len, path, out, err);
    free(buf);
    return st;
}

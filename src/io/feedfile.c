/* feedcov: feed descriptions in JSON (cJSON). GPL-3.0-or-later. */
#include "feedcov/io.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#define FC_JSON_MAX_BYTES (64u << 20)

static fc_status slurp(const char *path, char **text, fc_error *err)
{
    *text = NULL;
    const char *shown = strcmp(path, "-") == 0 ? "standard input" : path;
    FILE *fp = strcmp(path, "-") == 0 ? stdin : fopen(path, "rb");
    if (!fp)
        return fc_error_set(err, FC_EIO, "%s: cannot open: %s", path, strerror(errno));
    size_t cap = 4096, len = 0;
    char *buf = malloc(cap);
    fc_status st = FC_OK;
    while (buf) {
        if (cap - len < 2) {
            if (cap >= FC_JSON_MAX_BYTES) {
                st = fc_error_set(err, FC_ELIMIT, "%s: larger than %u bytes", shown,
                                  FC_JSON_MAX_BYTES);
                break;
            }
            char *nb = realloc(buf, cap * 2);
            if (!nb) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = nb;
            cap *= 2;
        }
        size_t got = fread(buf + len, 1, cap - len - 1, fp);
        len += got;
        if (got == 0) {
            if (ferror(fp))
                st = fc_error_set(err, FC_EIO, "%s: read error: %s", shown, strerror(errno));
            break;
        }
    }
    if (fp != stdin)
        fclose(fp);
    if (!buf)
        return fc_error_set(err, FC_ENOMEM, "%s: out of memory", shown);
    if (st != FC_OK) {
        free(buf);
        return st;
    }
    buf[len] = '\0';
    if (memchr(buf, '\0', len)) {
        free(buf);
        return fc_error_set(err, FC_EFORMAT, "%s: not a JSON text (NUL byte)", shown);
    }
    *text = buf;
    return FC_OK;
}

/* FC_EFORMAT if a key appears twice in obj (cJSON keeps both and reads the first: a
 * second "kind" or "shape_factor" would be silently ignored). */
static fc_status check_unique_keys(const cJSON *obj, const char *where, const char *path,
                                   fc_error *err)
{
    for (const cJSON *a = obj ? obj->child : NULL; a; a = a->next)
        for (const cJSON *b = a->next; b; b = b->next)
            if (a->string && b->string && strcmp(a->string, b->string) == 0)
                return fc_error_set(err, FC_EFORMAT, "%s: %s: key \"%.40s\" appears twice", path,
                                    where, a->string);
    return FC_OK;
}

/* Prefixes err's message with the file name. Returns st. */
static fc_status in_file(fc_status st, const char *path, fc_error *err)
{
    if (st == FC_OK || !err)
        return st;
    char inner[FC_ERROR_MAX];
    snprintf(inner, sizeof inner, "%s", err->msg);
    return fc_error_set(err, st, "%s: %s", path, inner);
}

/* A finite number at obj[key], or an error naming the file and key. */
static fc_status get_number(const cJSON *obj, const char *key, const char *where, const char *path,
                            double *out, fc_error *err)
{
    const cJSON *it = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (!it)
        return fc_error_set(err, FC_EFORMAT, "%s: %s: key \"%s\" is missing", path, where, key);
    if (!cJSON_IsNumber(it) || !isfinite(it->valuedouble))
        return fc_error_set(err, FC_EFORMAT, "%s: %s: \"%s\" must be a finite number", path, where,
                            key);
    *out = it->valuedouble;
    return FC_OK;
}

static fc_status read_mixture(const cJSON *root, const char *path, const fc_feed_options *opt,
                              fc_feed **out, fc_error *err)
{
    const cJSON *types = cJSON_GetObjectItemCaseSensitive(root, "types");
    if (!cJSON_IsArray(types) || cJSON_GetArraySize(types) == 0)
        return fc_error_set(err, FC_EFORMAT, "%s: a mixture needs a non-empty array \"types\"",
                            path);
    size_t n = (size_t)cJSON_GetArraySize(types);
    double *buf = malloc(3 * n * sizeof *buf);
    if (!buf)
        return fc_error_set(err, FC_ENOMEM, "%s: out of memory", path);
    double *k = buf, *a = buf + n, *p = buf + 2 * n;
    fc_status st = FC_OK;
    size_t i = 0;
    const cJSON *t;
    cJSON_ArrayForEach(t, types)
    {
        char where[48];
        snprintf(where, sizeof where, "types[%zu]", i);
        if (!cJSON_IsObject(t)) {
            st = fc_error_set(err, FC_EFORMAT, "%s: %s must be an object", path, where);
            break;
        }
        if ((st = check_unique_keys(t, where, path, err)) != FC_OK ||
            (st = get_number(t, "k", where, path, &k[i], err)) != FC_OK ||
            (st = get_number(t, "area", where, path, &a[i], err)) != FC_OK ||
            (st = get_number(t, "perimeter", where, path, &p[i], err)) != FC_OK)
            break;
        i++;
    }
    if (st == FC_OK)
        st = in_file(fc_feed_mixture(n, k, a, p, opt, out, err), path, err);
    free(buf);
    return st;
}

fc_status fc_feed_read_json(const char *path, const fc_feed_options *feed_opt, fc_feed **out,
                            char *name, size_t name_len, fc_error *err)
{
    if (!path || !out)
        return fc_error_set(err, FC_EINVAL, "fc_feed_read_json: NULL argument");
    *out = NULL;
    char *text;
    fc_status st = slurp(path, &text, err);
    if (st != FC_OK)
        return st;
    st = fc_feed_parse_json(text, strcmp(path, "-") == 0 ? "standard input" : path, feed_opt, out,
                            name, name_len, err);
    free(text);
    return st;
}

fc_status fc_feed_parse_json(const char *text, const char *path, const fc_feed_options *feed_opt,
                             fc_feed **out, char *name, size_t name_len, fc_error *err)
{
    if (!text || !path || !out)
        return fc_error_set(err, FC_EINVAL, "fc_feed_parse_json: NULL argument");
    *out = NULL;
    fc_status st = FC_OK;
    const char *at = NULL;
    cJSON *root = cJSON_ParseWithOpts(text, &at, 1);
    if (!root) {
        long off = at && at >= text ? (long)(at - text) : -1;
        return fc_error_set(err, FC_EFORMAT, "%s: not valid JSON (near byte %ld)", path, off);
    }
    if (!cJSON_IsObject(root)) {
        cJSON_Delete(root);
        return fc_error_set(err, FC_EFORMAT, "%s: the top level must be a JSON object", path);
    }
    st = check_unique_keys(root, "top level", path, err);
    const cJSON *kind = cJSON_GetObjectItemCaseSensitive(root, "kind");
    const cJSON *area = cJSON_GetObjectItemCaseSensitive(root, "area");
    const cJSON *shape = cJSON_GetObjectItemCaseSensitive(root, "shape");
    const char *k = cJSON_IsString(kind) ? kind->valuestring : NULL;
    if (st != FC_OK) {
        /* reported */
    } else if (kind && !k) {
        st = fc_error_set(err, FC_EFORMAT, "%s: \"kind\" must be a string", path);
    } else if (!k && cJSON_IsObject(area) && cJSON_IsObject(shape)) {
        k = "lognormal"; /* the output of feedcov fit */
    }
    if (st == FC_OK && !k)
        st = fc_error_set(err, FC_EFORMAT,
                          "%s: not a feedcov feed: no \"kind\" (identical, mixture, lognormal)",
                          path);
    if (st == FC_OK) {
        if (strcmp(k, "identical") == 0) {
            double s = 0;
            st = get_number(root, "shape_factor", "identical feed", path, &s, err);
            if (st == FC_OK)
                st = in_file(fc_feed_identical(s, out, err), path, err);
        } else if (strcmp(k, "mixture") == 0) {
            st = read_mixture(root, path, feed_opt, out, err);
        } else if (strcmp(k, "lognormal") == 0) {
            double ma = 0, sa = 0, ms = 0, ss = 0;
            if (!cJSON_IsObject(area) || !cJSON_IsObject(shape))
                st =
                    fc_error_set(err, FC_EFORMAT,
                                 "%s: a lognormal feed needs objects \"area\" and \"shape\"", path);
            if (st == FC_OK && (st = check_unique_keys(area, "area", path, err)) == FC_OK &&
                (st = check_unique_keys(shape, "shape", path, err)) == FC_OK &&
                (st = get_number(area, "mu", "area", path, &ma, err)) == FC_OK &&
                (st = get_number(area, "sigma", "area", path, &sa, err)) == FC_OK &&
                (st = get_number(shape, "mu", "shape", path, &ms, err)) == FC_OK &&
                (st = get_number(shape, "sigma", "shape", path, &ss, err)) == FC_OK)
                st = in_file(fc_feed_lognormal(ma, sa, ms, ss, feed_opt, out, err), path, err);
        } else {
            st = fc_error_set(err, FC_EFORMAT,
                              "%s: unknown feed kind \"%.40s\" (identical, mixture, lognormal)",
                              path, k);
        }
    }
    if (st == FC_OK && name && name_len > 0) {
        const cJSON *nm = cJSON_GetObjectItemCaseSensitive(root, "name");
        snprintf(name, name_len, "%s", cJSON_IsString(nm) ? nm->valuestring : path);
    }
    cJSON_Delete(root);
    return st;
}

/* feedcov image front end: the camera file (JSON, docs/cli.md), written and read in one
 * place (cJSON). GPL-3.0-or-later. */
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <cjson/cJSON.h>

#include "feedcov/image.h"

namespace
{

const char *const FORMAT = "feedcov-camera";
const int VERSION = 1;
const size_t MAX_FILE = 1 << 20;

/* The number at key of o into *v, finite and in [lo, hi]; else a message in why. */
bool number(const cJSON *o, const char *key, double lo, double hi, double *v, std::string &why)
{
    const cJSON *n = cJSON_GetObjectItemCaseSensitive(o, key);
    if (!cJSON_IsNumber(n)) {
        why = std::string("'") + key + "' is missing or not a number";
        return false;
    }
    if (!std::isfinite(n->valuedouble) || n->valuedouble < lo || n->valuedouble > hi) {
        char b[160];
        std::snprintf(b, sizeof b, "'%s' = %g is outside [%g, %g]", key, n->valuedouble, lo, hi);
        why = b;
        return false;
    }
    *v = n->valuedouble;
    return true;
}

bool integer(const cJSON *o, const char *key, int lo, int hi, int *v, std::string &why)
{
    double d;
    if (!number(o, key, lo, hi, &d, why))
        return false;
    if (d != std::floor(d)) {
        why = std::string("'") + key + "' is not an integer";
        return false;
    }
    *v = (int)d;
    return true;
}

/* The fields of a parsed camera file into c, or why not. */
bool fields(const cJSON *root, fc_image_camera &c, std::string &why)
{
    if (!cJSON_IsObject(root)) {
        why = "not a JSON object";
        return false;
    }
    const cJSON *f = cJSON_GetObjectItemCaseSensitive(root, "format");
    if (!cJSON_IsString(f) || std::strcmp(f->valuestring, FORMAT) != 0) {
        why = "'format' is not \"feedcov-camera\"";
        return false;
    }
    int version = 0;
    if (!integer(root, "version", 1, 1000, &version, why))
        return false;
    if (version != VERSION) {
        why = "version " + std::to_string(version) + " is not one this program reads (1)";
        return false;
    }
    const cJSON *K = cJSON_GetObjectItemCaseSensitive(root, "camera_matrix");
    const cJSON *D = cJSON_GetObjectItemCaseSensitive(root, "distortion");
    if (!cJSON_IsObject(K) || !cJSON_IsObject(D)) {
        why = "'camera_matrix' or 'distortion' is missing or not an object";
        return false;
    }
    const double big = 1e7, lim = 1e3;
    return integer(root, "width", 1, 1 << 20, &c.width, why) &&
           integer(root, "height", 1, 1 << 20, &c.height, why) &&
           number(K, "fx", 1e-3, big, &c.fx, why) && number(K, "fy", 1e-3, big, &c.fy, why) &&
           number(K, "cx", -big, big, &c.cx, why) && number(K, "cy", -big, big, &c.cy, why) &&
           number(D, "k1", -lim, lim, &c.k1, why) && number(D, "k2", -lim, lim, &c.k2, why) &&
           number(D, "p1", -lim, lim, &c.p1, why) && number(D, "p2", -lim, lim, &c.p2, why) &&
           number(D, "k3", -lim, lim, &c.k3, why) &&
           number(root, "rms_px", 0, big, &c.rms_px, why) &&
           integer(root, "views", 0, 1 << 30, &c.views, why);
}

/* Adds key = v to o with 17 significant digits, so that the file reads back exactly
 * (cJSON prints 15 where they round-trip within its tolerance). */
cJSON *exact(cJSON *o, const char *key, double v)
{
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return cJSON_AddRawToObject(o, key, b);
}

} // namespace

extern "C" fc_status fc_image_camera_to_json(const fc_image_camera *c, char **json, fc_error *err)
{
    if (!c || !json)
        return fc_error_set(err, FC_EINVAL, "fc_image_camera_to_json: NULL argument");
    *json = nullptr;
    cJSON *root = cJSON_CreateObject();
    cJSON *K = cJSON_CreateObject(), *D = cJSON_CreateObject();
    if (!root || !K || !D) {
        cJSON_Delete(root);
        cJSON_Delete(K);
        cJSON_Delete(D);
        return fc_error_set(err, FC_ENOMEM, "camera file: out of memory");
    }
    bool ok = cJSON_AddStringToObject(root, "format", FORMAT) &&
              cJSON_AddNumberToObject(root, "version", VERSION) &&
              cJSON_AddNumberToObject(root, "width", c->width) &&
              cJSON_AddNumberToObject(root, "height", c->height);
    ok = ok && exact(K, "fx", c->fx) && exact(K, "fy", c->fy) && exact(K, "cx", c->cx) &&
         exact(K, "cy", c->cy);
    ok = ok && cJSON_AddItemToObject(root, "camera_matrix", K);
    if (!ok)
        cJSON_Delete(K);
    ok = ok && exact(D, "k1", c->k1) && exact(D, "k2", c->k2) && exact(D, "p1", c->p1) &&
         exact(D, "p2", c->p2) && exact(D, "k3", c->k3);
    const bool dk = ok && cJSON_AddItemToObject(root, "distortion", D);
    if (!dk)
        cJSON_Delete(D);
    ok = dk && exact(root, "rms_px", c->rms_px) && cJSON_AddNumberToObject(root, "views", c->views);
    char *text = ok ? cJSON_Print(root) : nullptr;
    cJSON_Delete(root);
    if (!text)
        return fc_error_set(err, FC_ENOMEM, "camera file: out of memory");
    /* cJSON's allocator is malloc unless hooks are set (they are not) */
    *json = text;
    return FC_OK;
}

extern "C" fc_status fc_image_camera_parse(const char *text, size_t len, const char *name,
                                           fc_image_camera *cam, fc_error *err)
{
    if ((!text && len) || !cam)
        return fc_error_set(err, FC_EINVAL, "fc_image_camera_parse: NULL argument");
    if (!name)
        name = "camera file";
    const char *end = nullptr;
    cJSON *root = cJSON_ParseWithLengthOpts(text ? text : "", len, &end, 0);
    if (!root) {
        const size_t at = end && text && end >= text ? (size_t)(end - text) : 0;
        return fc_error_set(err, FC_EFORMAT, "%s: not valid JSON (near byte %zu)", name, at);
    }
    fc_image_camera c{};
    std::string why;
    bool ok = false;
    try {
        ok = fields(root, c, why);
    } catch (...) { /* std::string out of memory */
        cJSON_Delete(root);
        return fc_error_set(err, FC_ENOMEM, "%s: out of memory", name);
    }
    cJSON_Delete(root);
    if (!ok)
        return fc_error_set(err, FC_EFORMAT, "%s: not a camera file: %s", name, why.c_str());
    *cam = c;
    return FC_OK;
}

extern "C" fc_status fc_image_camera_read(const char *path, fc_image_camera *cam, fc_error *err)
{
    if (!path || !cam)
        return fc_error_set(err, FC_EINVAL, "fc_image_camera_read: NULL argument");
    FILE *fp = std::fopen(path, "rb");
    if (!fp)
        return fc_error_set(err, FC_EIO, "%s: cannot open: %s", path, std::strerror(errno));
    std::string buf;
    char chunk[4096];
    size_t got;
    try {
        while ((got = std::fread(chunk, 1, sizeof chunk, fp)) > 0 && buf.size() <= MAX_FILE)
            buf.append(chunk, got);
    } catch (...) {
        std::fclose(fp);
        return fc_error_set(err, FC_ENOMEM, "%s: out of memory", path);
    }
    const bool bad = std::ferror(fp) != 0;
    std::fclose(fp);
    if (bad)
        return fc_error_set(err, FC_EIO, "%s: read error", path);
    if (buf.size() > MAX_FILE)
        return fc_error_set(err, FC_ELIMIT, "%s: over 1 MiB, not a camera file", path);
    return fc_image_camera_parse(buf.data(), buf.size(), path, cam, err);
}

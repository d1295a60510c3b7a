/* libFuzzer harness: the camera file (fc_image_camera_parse), and what is accepted written
 * and read back to the same values. GPL-3.0-or-later. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "feedcov/image.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fc_image_camera c, back;
    fc_error err;
    /* not NUL-terminated: the parser must keep to size */
    if (fc_image_camera_parse((const char *)data, size, "fuzz", &c, &err) != FC_OK) {
        if (!err.msg[0])
            abort(); /* every refusal has a message */
        return 0;
    }
    if (!(c.width > 0 && c.height > 0 && c.fx > 0 && c.fy > 0 && isfinite(c.cx) && isfinite(c.k1) &&
          isfinite(c.k3) && c.rms_px >= 0 && c.views >= 0))
        abort();
    char *json = NULL;
    if (fc_image_camera_to_json(&c, &json, &err) != FC_OK)
        return 0; /* out of memory */
    if (fc_image_camera_parse(json, strlen(json), "again", &back, &err) != FC_OK ||
        back.width != c.width || back.height != c.height || back.fx != c.fx || back.fy != c.fy ||
        back.cx != c.cx || back.cy != c.cy || back.k1 != c.k1 || back.k2 != c.k2 ||
        back.p1 != c.p1 || back.p2 != c.p2 || back.k3 != c.k3 || back.rms_px != c.rms_px ||
        back.views != c.views)
        abort();
    free(json);
    return 0;
}

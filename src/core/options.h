/* feedcov: taking a caller's options struct, which may come from another version of the
 * headers (private). GPL-3.0-or-later. */
#ifndef FEEDCOV_OPTIONS_H
#define FEEDCOV_OPTIONS_H

#include <stddef.h>
#include <string.h>

#include "feedcov/status.h"

/* The public options structs (fc_feed_options, fc_predict_options, fc_simulate_options,
 * fc_csv_options) begin with size_t size, sizeof the struct as the caller was compiled,
 * set by their _default function; options added in later versions go at the end.
 * dst holds the library's defaults (dst_size bytes); src is the caller's struct. Copies
 * min(src's size, dst_size) bytes, so a caller built against an older header keeps the
 * defaults of the options it does not know and a newer one's extra options are ignored,
 * and sets dst's size to dst_size. A size below least (the struct's size when it got its
 * size member) or above 64 KiB is refused with FC_EINVAL naming the struct: not filled
 * by its _default function. */
static inline fc_status fc_options_take(void *dst, size_t dst_size, const void *src, size_t least,
                                        const char *name, fc_error *err)
{
    size_t size;
    memcpy(&size, src, sizeof size);
    if (size < least || size > ((size_t)1 << 16))
        return fc_error_set(err, FC_EINVAL,
                            "%s.size %zu is not a size this library knows (fill the options "
                            "with %s_default)",
                            name, size, name);
    memcpy(dst, src, size < dst_size ? size : dst_size);
    memcpy(dst, &dst_size, sizeof dst_size);
    return FC_OK;
}

/* The size of a struct up to and including its member m (no trailing padding). */
#define FC_OPTIONS_LEAST(type, m) (offsetof(type, m) + sizeof(((type *)0)->m))

#endif

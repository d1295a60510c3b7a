/* feedcov image front end: the interface of the video reader module libfeedcov_video
 * (video_module.cpp), which video.cpp loads with dlopen. Internal. GPL-3.0-or-later. */
#ifndef FEEDCOV_IMAGE_VIDEO_MODULE_H
#define FEEDCOV_IMAGE_VIDEO_MODULE_H

#include <stddef.h>

/* A decoded frame, valid until the next call on its reader. */
typedef struct fc_video_frame {
    const void *data;
    int width, height, channels, depth_bits;
    size_t stride;
    unsigned long index; /* 0-based, in the file */
} fc_video_frame;

#define FC_VIDEO_MODULE_NAME "libfeedcov_video.so"

#ifdef __cplusplus
extern "C" {
#endif
/* A reader of the video at path, or NULL with a message in msg. */
typedef void *(*fc_video_open_fn)(const char *path, char *msg, size_t len);
/* Skips skip frames and decodes the next: 1 and *out, 0 at the end, -1 and msg on error. */
typedef int (*fc_video_next_fn)(void *reader, unsigned long skip, fc_video_frame *out, char *msg,
                                size_t len);
typedef void (*fc_video_close_fn)(void *reader);
#ifdef __cplusplus
}
#endif

#endif

/* feedcov image front end: the video reader module, libfeedcov_video (OpenCV videoio),
 * loaded by video.cpp only when a video is opened: videoio links about 200 shared libraries
 * (codecs, GStreamer), whose loading would otherwise slow every start of the program.
 * GPL-3.0-or-later. */
#include <cstdio>
#include <new>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "video_module.h"

namespace
{
struct reader {
    cv::VideoCapture cap;
    cv::Mat frame;
    unsigned long next = 0;
};
} // namespace

extern "C" {

__attribute__((visibility("default"))) void *fc_video_module_open(const char *path, char *msg,
                                                                  size_t len)
{
    try {
        reader *r = new reader();
        /* files through FFmpeg, image sequences (img/%03d.png) through videoio's image
         * reader: no camera backend is tried (they probe USB devices, and leak doing so) */
        if ((!r->cap.open(path, cv::CAP_FFMPEG) || !r->cap.isOpened()) &&
            (!r->cap.open(path, cv::CAP_IMAGES) || !r->cap.isOpened())) {
            delete r;
            std::snprintf(msg, len, "%s: cannot be opened as a video", path);
            return nullptr;
        }
        return r;
    } catch (const cv::Exception &e) {
        std::snprintf(msg, len, "%s: cannot be opened as a video (%s)", path, e.what());
    } catch (...) {
        std::snprintf(msg, len, "%s: cannot be opened as a video", path);
    }
    return nullptr;
}

__attribute__((visibility("default"))) int
fc_video_module_next(void *h, unsigned long skip, fc_video_frame *out, char *msg, size_t len)
{
    reader *r = static_cast<reader *>(h);
    try {
        for (unsigned long i = 0; i < skip; i++, r->next++)
            if (!r->cap.grab())
                return 0;
        if (!r->cap.read(r->frame) || r->frame.empty())
            return 0;
        if (r->frame.depth() != CV_8U && r->frame.depth() != CV_16U) {
            std::snprintf(msg, len, "frame %lu: samples of depth %d (not 8 or 16 bit)", r->next,
                          r->frame.depth());
            return -1;
        }
        out->data = r->frame.data;
        out->width = r->frame.cols;
        out->height = r->frame.rows;
        out->channels = r->frame.channels();
        out->depth_bits = r->frame.depth() == CV_16U ? 16 : 8;
        out->stride = r->frame.step;
        out->index = r->next++;
        return 1;
    } catch (const cv::Exception &e) {
        std::snprintf(msg, len, "frame %lu cannot be decoded (%s)", r->next, e.what());
    } catch (...) {
        std::snprintf(msg, len, "frame %lu cannot be decoded", r->next);
    }
    return -1;
}

__attribute__((visibility("default"))) void fc_video_module_close(void *h)
{
    delete static_cast<reader *>(h);
}

} /* extern "C" */

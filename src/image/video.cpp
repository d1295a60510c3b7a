/* feedcov image front end: belt frames from a video file, with OpenCV's videoio
 * (include/feedcov/image.h, fc_image_video_*). GPL-3.0-or-later. */
#include <cstring>
#include <new>
#include <string>

#include <opencv2/core.hpp>
#ifdef FC_HAVE_VIDEOIO
#include <opencv2/videoio.hpp>
#endif

#include "belt_frame.hpp"
#include "image_impl.hpp"
#include "kernel/parallel.hpp"

struct fc_image_video {
#ifdef FC_HAVE_VIDEOIO
    cv::VideoCapture cap;
#endif
    std::string path;
    unsigned long next = 0; /* index of the next frame in the file */
};

extern "C" {

fc_status fc_image_video_open(const char *path, fc_image_video **out, fc_error *err)
{
    if (!path || !out)
        return fc_error_set(err, FC_EINVAL, "fc_image_video_open: NULL argument");
    *out = nullptr;
#ifdef FC_HAVE_VIDEOIO
    try {
        fc_image_video *v = new fc_image_video();
        v->path = path;
        if (!v->cap.open(path, cv::CAP_ANY) || !v->cap.isOpened()) {
            delete v;
            return fc_error_set(err, FC_EIO, "%s: cannot be opened as a video", path);
        }
        *out = v;
        return FC_OK;
    } catch (const std::bad_alloc &) {
        return fc_error_set(err, FC_ENOMEM, "%s: out of memory", path);
    } catch (const cv::Exception &e) {
        return fc_error_set(err, FC_EIO, "%s: cannot be opened as a video (%s)", path, e.what());
    } catch (...) {
        return fc_error_set(err, FC_EINTERNAL, "%s: unexpected error", path);
    }
#else
    return fc_error_set(err, FC_EUNSUPPORTED, "%s: this build reads no video (no OpenCV videoio)",
                        path);
#endif
}

fc_status fc_image_video_next(fc_image_video *v, unsigned long skip, const fc_image_options *opt,
                              fc_image_frame **out, unsigned long *index, fc_error *err)
{
    if (!v || !out)
        return fc_error_set(err, FC_EINVAL, "fc_image_video_next: NULL argument");
    *out = nullptr;
#ifdef FC_HAVE_VIDEOIO
    fc_image_frame *f = nullptr;
    try {
        fc_image_options o;
        fc_img::take_image_options(opt, o);
        fc_img::thread_budget budget(fc_img::threads_for(o));
        for (unsigned long i = 0; i < skip; i++, v->next++)
            if (!v->cap.grab())
                return FC_OK;
        cv::Mat m;
        if (!v->cap.read(m) || m.empty())
            return FC_OK;
        const unsigned long at = v->next++;
        if ((unsigned long long)m.cols * (unsigned long long)m.rows > o.max_pixels)
            return fc_error_set(err, FC_ELIMIT, "%s frame %lu: %d x %d pixels exceeds the limit",
                                v->path.c_str(), at, m.cols, m.rows);
        f = fc_img::new_frame();
        fc_img::measure_frame(m, o, fc_img::chroma_sampling{}, *f);
        if (index)
            *index = at;
        *out = f;
        return FC_OK;
    } catch (const fc_img::failure &e) {
        fc_image_frame_free(f);
        return fc_error_set(err, e.status, "%s: %s", v->path.c_str(), e.msg.c_str());
    } catch (const std::bad_alloc &) {
        fc_image_frame_free(f);
        return fc_error_set(err, FC_ENOMEM, "%s: out of memory", v->path.c_str());
    } catch (const cv::Exception &e) {
        fc_image_frame_free(f);
        return fc_error_set(err, FC_EFORMAT, "%s: a frame cannot be decoded (%s)", v->path.c_str(),
                            e.what());
    } catch (...) {
        fc_image_frame_free(f);
        return fc_error_set(err, FC_EINTERNAL, "%s: unexpected error", v->path.c_str());
    }
#else
    (void)skip;
    (void)opt;
    (void)index;
    return fc_error_set(err, FC_EUNSUPPORTED, "%s: this build reads no video (no OpenCV videoio)",
                        v->path.c_str());
#endif
}

void fc_image_video_close(fc_image_video *v)
{
    delete v;
}

} /* extern "C" */

/* feedcov image front end: belt frames from a video file (include/feedcov/image.h,
 * fc_image_video_*). The frames are decoded by the module libfeedcov_video (OpenCV
 * videoio, video_module.cpp), loaded from beside this library when a video is first opened,
 * so that programs that read no video do not load videoio's libraries; then measured as
 * belt frames. GPL-3.0-or-later. */
#include <dlfcn.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <new>
#include <string>

#include "feedcov/image.h"
#include "video_module.h"

struct fc_image_video {
    void *lib = nullptr, *reader = nullptr;
    fc_video_next_fn next = nullptr;
    fc_video_close_fn close = nullptr;
    std::string path;
};

namespace
{

/* The module, beside this library (dladdr), else on the loader's path. */
void *load_module(std::string &why)
{
    Dl_info info;
    if (dladdr(reinterpret_cast<void *>(&fc_image_video_open), &info) && info.dli_fname) {
        std::string dir = info.dli_fname;
        const size_t slash = dir.rfind('/');
        dir = slash == std::string::npos ? std::string(".") : dir.substr(0, slash);
        if (void *h = dlopen((dir + "/" FC_VIDEO_MODULE_NAME).c_str(),
                             RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE))
            return h;
    }
    void *h = dlopen(FC_VIDEO_MODULE_NAME, RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
    if (!h) {
        const char *e = dlerror();
        why = e ? e : FC_VIDEO_MODULE_NAME " not found";
    }
    return h;
}

} // namespace

extern "C" {

fc_status fc_image_video_open(const char *path, fc_image_video **out, fc_error *err)
{
    if (!path || !out)
        return fc_error_set(err, FC_EINVAL, "fc_image_video_open: NULL argument");
    *out = nullptr;
    /* a file that is not there is told before videoio is asked (which would try its
     * camera backends too); a name with % is an image sequence (img/%03d.png) */
    if (!std::strchr(path, '%')) {
        std::FILE *fp = std::fopen(path, "rb");
        if (!fp)
            return fc_error_set(err, FC_EIO, "%s: cannot open: %s", path, std::strerror(errno));
        std::fclose(fp);
    }
    fc_image_video *v = new (std::nothrow) fc_image_video();
    if (!v)
        return fc_error_set(err, FC_ENOMEM, "%s: out of memory", path);
    std::string why;
    v->lib = load_module(why);
    if (!v->lib) {
        delete v;
        return fc_error_set(err, FC_EUNSUPPORTED, "%s: this build reads no video (%s)", path,
                            why.c_str());
    }
    auto open = reinterpret_cast<fc_video_open_fn>(dlsym(v->lib, "fc_video_module_open"));
    v->next = reinterpret_cast<fc_video_next_fn>(dlsym(v->lib, "fc_video_module_next"));
    v->close = reinterpret_cast<fc_video_close_fn>(dlsym(v->lib, "fc_video_module_close"));
    char msg[FC_ERROR_MAX] = "";
    if (!open || !v->next || !v->close) {
        dlclose(v->lib);
        delete v;
        return fc_error_set(err, FC_EUNSUPPORTED, "%s: the video module is not this version's",
                            path);
    }
    v->reader = open(path, msg, sizeof msg);
    if (!v->reader) {
        dlclose(v->lib);
        delete v;
        return fc_error_set(err, FC_EIO, "%s", msg);
    }
    v->path = path;
    *out = v;
    return FC_OK;
}

fc_status fc_image_video_next(fc_image_video *v, unsigned long skip, const fc_image_options *opt,
                              fc_image_frame **out, unsigned long *index, fc_error *err)
{
    if (!v || !out)
        return fc_error_set(err, FC_EINVAL, "fc_image_video_next: NULL argument");
    *out = nullptr;
    fc_video_frame f;
    char msg[FC_ERROR_MAX] = "";
    const int got = v->next(v->reader, skip, &f, msg, sizeof msg);
    if (got < 0)
        return fc_error_set(err, FC_EFORMAT, "%s: %s", v->path.c_str(), msg);
    if (got == 0)
        return FC_OK;
    const fc_image_view view = {f.data, f.width, f.height, f.channels, f.depth_bits, f.stride};
    fc_error e2;
    const fc_status st = fc_image_frame_measure_view(&view, opt, out, &e2);
    if (st != FC_OK)
        return fc_error_set(err, st, "%s frame %lu: %s", v->path.c_str(), f.index, e2.msg);
    if (index)
        *index = f.index;
    return FC_OK;
}

void fc_image_video_close(fc_image_video *v)
{
    if (!v)
        return;
    if (v->reader)
        v->close(v->reader);
    if (v->lib)
        dlclose(v->lib);
    delete v;
}

} /* extern "C" */

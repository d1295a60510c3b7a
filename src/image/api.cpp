/* feedcov image front end: the C API (include/feedcov/image.h): options, measuring a
 * file or a view, the result's accessors. No exception leaves it. GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <new>
#include <string>
#include <thread>

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>

#include "kernel/parallel.hpp"
#include "calib/calib.hpp"
#include "image_impl.hpp"
#include "result.hpp"

using fc_img::failure;

namespace
{

double seconds_since(int64 t0)
{
    return (double)(cv::getTickCount() - t0) / cv::getTickFrequency();
}

void check_aruco(const fc_image_target &t)
{
    if (t.dictionary < 0 || t.dictionary > 20)
        throw failure{FC_EINVAL, "ArUco dictionary " + std::to_string(t.dictionary) +
                                     " is outside OpenCV's predefined 0..20"};
    if (!(t.square_mm > 0) || !std::isfinite(t.square_mm) || t.square_mm > 1e6)
        throw failure{FC_EINVAL, "ArUco marker side " + std::to_string(t.square_mm) +
                                     " mm must be > 0 (and at most 1e6)"};
    if (std::isnan(t.border_mm) || t.border_mm > 1e6)
        throw failure{FC_EINVAL, "ArUco marker margin " + std::to_string(t.border_mm) +
                                     " mm must be at most 1e6 (negative: one cell)"};
    if (t.boards < 0 || t.boards > 8)
        throw failure{FC_EINVAL,
                      "ArUco markers expected " + std::to_string(t.boards) + " is outside 0..8"};
}

void check_target(const fc_image_target &t)
{
    if (t.kind == FC_IMAGE_TARGET_NONE)
        return;
    if (t.kind == FC_IMAGE_TARGET_ARUCO) {
        check_aruco(t);
        return;
    }
    if (t.kind != FC_IMAGE_TARGET_CHESSBOARD)
        throw failure{FC_EINVAL, "unknown calibration target kind " + std::to_string((int)t.kind)};
    if (t.cols < 2 || t.cols > 64 || t.rows < 2 || t.rows > 64)
        throw failure{FC_EINVAL, "chessboard " + std::to_string(t.cols) + "x" +
                                     std::to_string(t.rows) +
                                     ": inner corners per row and column must be 2..64"};
    if (!(t.square_mm > 0) || !std::isfinite(t.square_mm) || t.square_mm > 1e6)
        throw failure{FC_EINVAL, "chessboard square " + std::to_string(t.square_mm) +
                                     " mm must be > 0 (and at most 1e6)"};
    if (std::isnan(t.border_mm) || t.border_mm > 1e6)
        throw failure{FC_EINVAL, "chessboard border " + std::to_string(t.border_mm) +
                                     " mm must be at most 1e6 (negative: one square)"};
    if (t.boards < 0 || t.boards > 8)
        throw failure{FC_EINVAL,
                      "chessboards expected " + std::to_string(t.boards) + " is outside 0..8"};
}

void check_options(const fc_image_options &o)
{
    if (o.max_pixels == 0)
        throw failure{FC_EINVAL, "max_pixels is 0"};
    if (!(o.threshold < 1.8) || std::isnan(o.threshold) || o.threshold == 0)
        throw failure{FC_EINVAL,
                      "threshold " + std::to_string(o.threshold) +
                          " is outside (0, 1.8) (a fraction of full scale; negative: automatic)"};
    if (!(o.min_area_px >= 1) || !std::isfinite(o.min_area_px))
        throw failure{FC_EINVAL,
                      "minimum area " + std::to_string(o.min_area_px) + " px must be >= 1"};
    if (o.ring_px < 0 || o.ring_px > 8)
        throw failure{FC_EINVAL, "ring width " + std::to_string(o.ring_px) +
                                     " px is outside 1..8 (0: automatic)"};
    if (o.threads < 0 || o.threads > 1024)
        throw failure{FC_EINVAL, "threads " + std::to_string(o.threads) + " is outside 0..1024"};
    if ((unsigned)o.background > 2u || (unsigned)o.lighting > 2u || (unsigned)o.faint > 2u ||
        (unsigned)o.texture > 2u || (unsigned)o.grow > 2u || (unsigned)o.shadows > 2u ||
        (unsigned)o.split > 2u || (unsigned)o.pile > 2u || (unsigned)o.edge_select > 2u ||
        (unsigned)o.luma_edges > 2u)
        throw failure{FC_EINVAL, "unknown stage switch value"};
    check_target(o.target);
    if (const fc_image_camera *c = o.camera)
        if (c->width <= 0 || c->height <= 0 || !(c->fx > 0) || !(c->fy > 0) ||
            !std::isfinite(c->fx) || !std::isfinite(c->fy) || !std::isfinite(c->cx) ||
            !std::isfinite(c->cy) || !std::isfinite(c->k1) || !std::isfinite(c->k2) ||
            !std::isfinite(c->p1) || !std::isfinite(c->p2) || !std::isfinite(c->k3))
            throw failure{FC_EINVAL, "camera: a size, focal length or distortion coefficient "
                                     "is not a positive or finite number"};
}

/* o from the caller's opt (NULL: the defaults): the fields its size covers, the
 * defaults for any added since; then checked. */
void take_options(const fc_image_options *opt, fc_image_options &o)
{
    fc_image_options_default(&o);
    if (!opt)
        return;
    const size_t least = offsetof(fc_image_options, want_outlines) + sizeof(int);
    if (opt->size < least || opt->size > ((size_t)1 << 16))
        throw failure{FC_EINVAL, "fc_image_options.size " + std::to_string(opt->size) +
                                     " is not a size this library knows (fill the options "
                                     "with fc_image_options_default)"};
    std::memcpy(&o, opt, std::min(opt->size, sizeof o));
    o.size = sizeof o;
    check_options(o);
}

/* The threads a measurement with options o runs on: o.threads, or every core. */
int threads_of(const fc_image_options &o)
{
    return o.threads > 0 ? o.threads : std::max(1, (int)std::thread::hardware_concurrency());
}

fc_status fail(fc_error *err, fc_status st, const std::string &msg)
{
    return fc_error_set(err, st, "%s", msg.c_str());
}

/* Measures m with options o (taken by take_options, on the caller's thread budget). */
fc_status measure_mat(const cv::Mat &m, const fc_image_options &o, fc_image_result **out,
                      fc_error *err, double decode_s, bool owned,
                      fc_img::chroma_sampling chroma = {})
{
    fc_image_result *res = new fc_image_result();
    std::memset(&res->rep, 0, sizeof res->rep);
    try {
        fc_img::run(m, o, *res, o.want_overlay != 0, chroma);
        res->rep.seconds_decode = decode_s;
        if (o.want_overlay)
            res->image = owned ? m : m.clone();
    } catch (...) {
        delete res;
        throw;
    }
    *out = res;
    (void)err;
    return FC_OK;
}

} // namespace

namespace fc_img
{
void take_image_options(const fc_image_options *opt, fc_image_options &o)
{
    take_options(opt, o);
}
int threads_for(const fc_image_options &o)
{
    return threads_of(o);
}
} // namespace fc_img

extern "C" {

fc_status fc_image_setup(unsigned flags, int opencv_threads, fc_error *err)
{
    if (flags & ~(FC_IMAGE_SETUP_QUIET | FC_IMAGE_SETUP_HUGE_PAGES))
        return fc_error_set(err, FC_EINVAL, "fc_image_setup: unknown flags 0x%x", flags);
    if (opencv_threads < 0 || opencv_threads > 1024)
        return fc_error_set(err, FC_EINVAL, "fc_image_setup: threads %d is outside 0..1024",
                            opencv_threads);
    try {
        if (flags & FC_IMAGE_SETUP_QUIET)
            cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
        if (flags & FC_IMAGE_SETUP_HUGE_PAGES)
            fc_img::use_huge_pages();
        if (opencv_threads > 0)
            cv::setNumThreads(opencv_threads);
    } catch (...) {
        return fc_error_set(err, FC_EINTERNAL, "fc_image_setup: OpenCV failed");
    }
    return FC_OK;
}

void fc_image_options_default(fc_image_options *opt)
{
    if (!opt)
        return;
    std::memset(opt, 0, sizeof *opt);
    opt->size = sizeof *opt;
    opt->max_pixels = 250000000ull;
    opt->threshold = -1;
    opt->min_area_px = 20;
    opt->background = FC_IMAGE_AUTO;
    opt->lighting = FC_IMAGE_AUTO;
    opt->faint = FC_IMAGE_AUTO;
    opt->texture = FC_IMAGE_AUTO;
    opt->grow = FC_IMAGE_AUTO;
    opt->shadows = FC_IMAGE_AUTO;
    opt->split = FC_IMAGE_AUTO;
    opt->edge_select = FC_IMAGE_AUTO;
    opt->luma_edges = FC_IMAGE_AUTO;
    opt->pile = FC_IMAGE_OFF;
    opt->keep_border = 0;
    opt->subpixel = 1;
    opt->curvature = 1;
    opt->ring_px = 0;
    opt->threads = 0;
    opt->want_overlay = 0;
    opt->want_outlines = 0;
    opt->target.kind = FC_IMAGE_TARGET_NONE;
    opt->target.border_mm = -1;
    opt->target.boards = 0;
    opt->target.dictionary = 0;
    opt->camera = nullptr;
}

fc_status fc_image_measure_file(const char *path, const fc_image_options *opt,
                                fc_image_result **out, fc_error *err)
{
    if (!path || !out)
        return fc_error_set(err, FC_EINVAL, "fc_image_measure_file: NULL argument");
    *out = nullptr;
    try {
        fc_image_options o;
        take_options(opt, o);
        fc_img::thread_budget budget(threads_of(o));
        int64 t0 = cv::getTickCount();
        cv::Mat m;
        fc_img::chroma_sampling chroma;
        {
            fc_img::file_bytes f(path);
            m = fc_img::decode(f.view(), path, o.max_pixels, o.threads, &chroma);
        }
        if (o.target.kind != FC_IMAGE_TARGET_NONE)
            fc_img::lens::check_size(o.camera, m.cols, m.rows, path);
        double dec = seconds_since(t0);
        return measure_mat(m, o, out, err, dec, true, chroma);
    } catch (const failure &f) {
        return fail(err, f.status, f.msg);
    } catch (const std::bad_alloc &) {
        return fc_error_set(err, FC_ENOMEM, "%s: out of memory", path);
    } catch (const cv::Exception &e) {
        return fc_error_set(err, FC_EINTERNAL, "%s: OpenCV error: %s", path, e.what());
    } catch (...) {
        return fc_error_set(err, FC_EINTERNAL, "%s: unexpected error", path);
    }
}

fc_status fc_image_measure_view(const fc_image_view *v, const fc_image_options *opt,
                                fc_image_result **out, fc_error *err)
{
    if (!v || !out || !v->data)
        return fc_error_set(err, FC_EINVAL, "fc_image_measure_view: NULL argument");
    *out = nullptr;
    if (v->width <= 0 || v->height <= 0)
        return fc_error_set(err, FC_EINVAL, "image view: size %d x %d is not positive", v->width,
                            v->height);
    if (v->channels != 1 && v->channels != 3 && v->channels != 4)
        return fc_error_set(err, FC_EINVAL, "image view: %d channels (give 1, 3 or 4)",
                            v->channels);
    if (v->depth_bits != 8 && v->depth_bits != 16)
        return fc_error_set(err, FC_EINVAL, "image view: %d bits per sample (give 8 or 16)",
                            v->depth_bits);
    size_t rowb = (size_t)v->width * v->channels * (v->depth_bits / 8);
    if (v->stride < rowb)
        return fc_error_set(err, FC_EINVAL, "image view: stride %zu is below the row size %zu",
                            v->stride, rowb);
    if (v->stride % (size_t)(v->depth_bits / 8))
        return fc_error_set(err, FC_EINVAL,
                            "image view: stride %zu is not a multiple of the %d-byte sample",
                            v->stride, v->depth_bits / 8);
    try {
        fc_image_options o;
        take_options(opt, o);
        fc_img::thread_budget budget(threads_of(o));
        const unsigned long long maxpx = o.max_pixels;
        if ((unsigned long long)v->width * (unsigned long long)v->height > maxpx)
            return fc_error_set(err, FC_ELIMIT,
                                "image view: %d x %d pixels exceeds the limit of %llu", v->width,
                                v->height, maxpx);
        int type = CV_MAKETYPE(v->depth_bits == 16 ? CV_16U : CV_8U, v->channels);
        cv::Mat m(v->height, v->width, type, const_cast<void *>(v->data), v->stride);
        return measure_mat(m, o, out, err, 0.0, false);
    } catch (const failure &f) {
        return fail(err, f.status, f.msg);
    } catch (const std::bad_alloc &) {
        return fc_error_set(err, FC_ENOMEM, "image view: out of memory");
    } catch (const cv::Exception &e) {
        return fc_error_set(err, FC_EINTERNAL, "image view: OpenCV error: %s", e.what());
    } catch (...) {
        return fc_error_set(err, FC_EINTERNAL, "image view: unexpected error");
    }
}

size_t fc_image_result_count(const fc_image_result *res)
{
    return res ? res->particles.size() : 0;
}

const fc_particle *fc_image_result_particles(const fc_image_result *res)
{
    return res && !res->particles.empty() ? res->particles.data() : nullptr;
}

size_t fc_image_result_outline(const fc_image_result *res, size_t i, const double **xy)
{
    if (xy)
        *xy = nullptr;
    if (!res || i >= res->outlines.size() || res->outlines[i].empty())
        return 0;
    if (xy)
        *xy = res->outlines[i].data();
    return res->outlines[i].size() / 2;
}

const fc_plane_particle *fc_image_result_plane(const fc_image_result *res)
{
    return res && !res->plane.empty() ? res->plane.data() : nullptr;
}

size_t fc_image_result_outline_mm(const fc_image_result *res, size_t i, const double **xy)
{
    if (xy)
        *xy = nullptr;
    if (!res || i >= res->outlines_mm.size() || res->outlines_mm[i].empty())
        return 0;
    if (xy)
        *xy = res->outlines_mm[i].data();
    return res->outlines_mm[i].size() / 2;
}

const fc_image_report *fc_image_result_report(const fc_image_result *res)
{
    return res ? &res->rep : nullptr;
}

void fc_image_result_free(fc_image_result *res)
{
    delete res;
}

} /* extern "C" */

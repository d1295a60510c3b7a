/* feedcov image front end: JPEG decoding with libjpeg, its messages kept, not printed.
 * GPL-3.0-or-later.
 *
 * OpenCV's JPEG reader lets libjpeg print its warnings on standard error and measures
 * whatever a damaged file decodes to ("Corrupt JPEG data: bad Huffman code", the rest of
 * the picture grey). Here libjpeg (libjpeg-turbo, as OpenCV uses it) runs with an error
 * manager that keeps the message: an error or a warning about damaged data becomes
 * FC_EFORMAT with libjpeg's own words; warnings about metadata (an unknown JFIF revision
 * or Adobe transform code, a bad ICC profile marker) are ignored. The settings are
 * OpenCV's for IMREAD_UNCHANGED (libjpeg's defaults, BGR out for three components, grey
 * for one), so the pixels are the same as cv::imdecode's (tested); four-component files
 * (CMYK, YCCK) are left to OpenCV. */
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string>

#include <jpeglib.h>

#include <jerror.h>

#include "image_impl.hpp"

namespace fc_img
{

namespace
{

struct error_mgr {
    jpeg_error_mgr pub;
    std::jmp_buf jump;
    char message[JMSG_LENGTH_MAX];
    int bad_warning; /* a warning that the data are damaged */
};

extern "C" void on_error(j_common_ptr c)
{
    error_mgr *e = reinterpret_cast<error_mgr *>(c->err);
    (*c->err->format_message)(c, e->message);
    std::longjmp(e->jump, 1);
}

extern "C" void on_message(j_common_ptr c, int level)
{
    error_mgr *e = reinterpret_cast<error_mgr *>(c->err);
    if (level >= 0)
        return; /* trace messages */
    int code = c->err->msg_code;
    /* metadata, not pixels; extraneous bytes before a marker, on the other hand, are what
     * damaged entropy-coded data leave when the decoder has lost its place */
    if (code == JWRN_JFIF_MAJOR || code == JWRN_ADOBE_XFORM || code == JWRN_BOGUS_ICC)
        return;
    if (!e->bad_warning)
        (*c->err->format_message)(c, e->message);
    e->bad_warning = 1;
}

extern "C" void no_output(j_common_ptr) {}

/* The decoding proper: only trivially destructible locals between setjmp and longjmp.
 * Returns 0 on success, -1 if the file is one to leave to OpenCV, 1 on an error (the
 * message in e->message). out is allocated by the callback once the size is known. */
int run(const unsigned char *data, size_t n, error_mgr *e,
        unsigned char *(*alloc)(void *ctx, int w, int h, int ch, size_t *step), void *ctx)
{
    jpeg_decompress_struct d;
    d.err = jpeg_std_error(&e->pub);
    e->pub.error_exit = on_error;
    e->pub.emit_message = on_message;
    e->pub.output_message = no_output;
    e->bad_warning = 0;
    e->message[0] = '\0';
    if (setjmp(e->jump)) {
        jpeg_destroy_decompress(&d);
        return 1;
    }
    jpeg_create_decompress(&d);
    jpeg_mem_src(&d, data, (unsigned long)n);
    jpeg_read_header(&d, TRUE);
    if (d.num_components != 1 && d.num_components != 3) {
        jpeg_destroy_decompress(&d);
        return -1;
    }
    d.out_color_space = d.num_components == 3 ? JCS_EXT_BGR : JCS_GRAYSCALE;
    jpeg_start_decompress(&d);
    size_t step = 0;
    unsigned char *px =
        alloc(ctx, (int)d.output_width, (int)d.output_height, d.output_components, &step);
    if (!px) {
        jpeg_destroy_decompress(&d);
        return -1;
    }
    while (d.output_scanline < d.output_height) {
        JSAMPROW row = px + step * d.output_scanline;
        jpeg_read_scanlines(&d, &row, 1);
    }
    jpeg_finish_decompress(&d);
    jpeg_destroy_decompress(&d);
    return e->bad_warning ? 1 : 0;
}

struct target {
    cv::Mat m;
};

unsigned char *allocate(void *ctx, int w, int h, int ch, size_t *step)
{
    target *t = static_cast<target *>(ctx);
    try {
        t->m.create(h, w, ch == 3 ? CV_8UC3 : CV_8UC1);
    } catch (...) {
        return nullptr;
    }
    *step = t->m.step;
    return t->m.data;
}

} // namespace

cv::Mat decode_jpeg(const unsigned char *data, size_t n, const std::string &name)
{
    error_mgr e;
    target t;
    int rc = run(data, n, &e, allocate, &t);
    if (rc < 0)
        return cv::Mat();
    if (rc > 0)
        throw failure{FC_EFORMAT, name + ": corrupt JPEG: " + e.message};
    return t.m;
}

} // namespace fc_img

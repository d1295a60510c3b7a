/* feedcov image front end: PNG reading and writing with libpng, its messages kept, not
 * printed. GPL-3.0-or-later.
 *
 * Why not OpenCV's imgcodecs: linking it loads about 120 more shared libraries (GDAL,
 * GDCM, OpenEXR, ...) at every start of the program (what that costs: docs/performance.md);
 * and libpng prints its own lines on standard error through it. The settings are OpenCV's for
 * IMREAD_UNCHANGED, so the pixels are the same as cv::imdecode's (tested in test_codecs): 8 or 16
 * bits (16-bit samples in host order), BGR order; grey stays one channel and palette images become
 * BGR; an alpha channel (RGBA, grey+alpha, or a tRNS chunk on an RGB or palette image)
 * gives four channels, BGRA, grey+alpha expanded to BGRA; 1, 2 and 4-bit grey expanded to
 * 8 bits; interlaced images de-interlaced. No gamma or colour-profile conversion. */
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <png.h>

#include "image_impl.hpp"

namespace fc_img
{

namespace
{

struct io {
    const unsigned char *data;
    size_t n, at;
    std::vector<unsigned char> *out;
    char message[200];
};

extern "C" void on_png_error(png_structp p, png_const_charp msg)
{
    io *s = static_cast<io *>(png_get_error_ptr(p));
    std::snprintf(s->message, sizeof s->message, "%s", msg ? msg : "unknown error");
    png_longjmp(p, 1);
}

/* Warnings are about ancillary chunks (a known-incorrect sRGB profile, a bad text chunk):
 * the pixels are not affected, and nothing is printed. */
extern "C" void on_png_warning(png_structp, png_const_charp) {}

extern "C" void read_mem(png_structp p, png_bytep dst, size_t len)
{
    io *s = static_cast<io *>(png_get_io_ptr(p));
    if (len > s->n - s->at)
        png_error(p, "the data end early");
    std::memcpy(dst, s->data + s->at, len);
    s->at += len;
}

extern "C" void write_mem(png_structp p, png_bytep src, size_t len)
{
    io *s = static_cast<io *>(png_get_io_ptr(p));
    bool ok = true;
    try {
        s->out->insert(s->out->end(), src, src + len);
    } catch (...) {
        ok = false; /* png_error longjmps: not from inside the handler */
    }
    if (!ok)
        png_error(p, "out of memory");
}

extern "C" void flush_mem(png_structp) {}

/* The image's type as OpenCV's IMREAD_UNCHANGED gives it. */
int mat_type(int depth, int colour, bool trns)
{
    int ch = 1;
    if (colour == PNG_COLOR_TYPE_RGB || colour == PNG_COLOR_TYPE_PALETTE)
        ch = trns ? 4 : 3;
    else if (colour == PNG_COLOR_TYPE_GRAY_ALPHA || colour == PNG_COLOR_TYPE_RGB_ALPHA)
        ch = 4;
    return CV_MAKETYPE(depth == 16 ? CV_16U : CV_8U, ch);
}

/* The decoding proper: no local with a destructor between setjmp and longjmp (rows and m
 * belong to the caller). Returns 0 on success, 1 on an error (the message in s->message),
 * 2 if the image is too large to allocate. */
int read_png(io *s, cv::Mat &m, std::vector<png_bytep> &rows)
{
    png_structp p = png_create_read_struct(PNG_LIBPNG_VER_STRING, s, on_png_error, on_png_warning);
    if (!p)
        return 2;
    png_infop info = png_create_info_struct(p);
    if (!info) {
        png_destroy_read_struct(&p, nullptr, nullptr);
        return 2;
    }
    if (setjmp(png_jmpbuf(p))) {
        png_destroy_read_struct(&p, &info, nullptr);
        return 1;
    }
    png_set_read_fn(p, s, read_mem);
    /* the caller has checked every chunk's CRC; the limits are the caller's too */
    png_set_user_limits(p, 0x7fffffff, 0x7fffffff);
    png_read_info(p, info);
    png_uint_32 w = 0, h = 0;
    int depth = 0, colour = 0;
    png_get_IHDR(p, info, &w, &h, &depth, &colour, nullptr, nullptr, nullptr);
    png_bytep trans = nullptr;
    int ntrans = 0;
    png_color_16p tv = nullptr;
    if (colour == PNG_COLOR_TYPE_RGB || colour == PNG_COLOR_TYPE_PALETTE)
        png_get_tRNS(p, info, &trans, &ntrans, &tv);
    int type = mat_type(depth, colour, ntrans > 0);
    int ch = CV_MAT_CN(type);
    if (depth == 16)
        png_set_swap(p); /* to host order (little-endian machines) */
    if (ch < 4)
        png_set_strip_alpha(p);
    else
        png_set_tRNS_to_alpha(p);
    if (colour == PNG_COLOR_TYPE_PALETTE)
        png_set_palette_to_rgb(p);
    if ((colour & PNG_COLOR_MASK_COLOR) == 0 && depth < 8)
        png_set_expand_gray_1_2_4_to_8(p);
    if (colour & PNG_COLOR_MASK_COLOR)
        png_set_bgr(p);
    else if (ch > 1)
        png_set_gray_to_rgb(p);
    png_set_interlace_handling(p);
    png_read_update_info(p, info);
    bool ok = true;
    try {
        m.create((int)h, (int)w, type);
        rows.resize(h);
        for (png_uint_32 y = 0; y < h; y++)
            rows[y] = m.ptr((int)y);
    } catch (...) {
        ok = false;
    }
    if (!ok || png_get_rowbytes(p, info) != m.elemSize() * w) {
        png_destroy_read_struct(&p, &info, nullptr);
        if (ok)
            std::snprintf(s->message, sizeof s->message, "unexpected row size");
        return ok ? 1 : 2;
    }
    png_read_image(p, rows.data());
    png_read_end(p, nullptr);
    png_destroy_read_struct(&p, &info, nullptr);
    return 0;
}

int write_png(io *s, const cv::Mat &m, std::vector<png_bytep> &rows)
{
    png_structp p = png_create_write_struct(PNG_LIBPNG_VER_STRING, s, on_png_error, on_png_warning);
    if (!p)
        return 2;
    png_infop info = png_create_info_struct(p);
    if (!info) {
        png_destroy_write_struct(&p, nullptr);
        return 2;
    }
    if (setjmp(png_jmpbuf(p))) {
        png_destroy_write_struct(&p, &info);
        return 1;
    }
    png_set_write_fn(p, s, write_mem, flush_mem);
    int ch = m.channels();
    int colour = ch == 1   ? PNG_COLOR_TYPE_GRAY
                 : ch == 3 ? PNG_COLOR_TYPE_RGB
                           : PNG_COLOR_TYPE_RGB_ALPHA;
    png_set_IHDR(p, info, (png_uint_32)m.cols, (png_uint_32)m.rows, m.depth() == CV_16U ? 16 : 8,
                 colour, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    /* fast: an overlay of a 24-megapixel photo is written in a fraction of a second */
    png_set_compression_level(p, 1);
    png_set_filter(p, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    png_write_info(p, info);
    if (ch > 1)
        png_set_bgr(p);
    if (m.depth() == CV_16U)
        png_set_swap(p);
    png_write_image(p, rows.data());
    png_write_end(p, info);
    png_destroy_write_struct(&p, &info);
    return 0;
}

} // namespace

cv::Mat decode_png(const unsigned char *data, size_t n, const std::string &name)
{
    io s{data, n, 0, nullptr, {0}};
    cv::Mat m;
    std::vector<png_bytep> rows;
    int rc = read_png(&s, m, rows);
    if (rc == 2)
        throw failure{FC_ENOMEM, name + ": out of memory decoding the PNG"};
    if (rc == 1)
        throw failure{FC_EFORMAT, name + ": corrupt PNG: " + s.message};
    return m;
}

std::vector<unsigned char> encode_png(const cv::Mat &m)
{
    if ((m.depth() != CV_8U && m.depth() != CV_16U) ||
        (m.channels() != 1 && m.channels() != 3 && m.channels() != 4) || m.empty())
        throw failure{FC_EINVAL, "PNG: only non-empty 8- or 16-bit grey, BGR or BGRA images"};
    std::vector<unsigned char> out;
    io s{nullptr, 0, 0, &out, {0}};
    std::vector<png_bytep> rows((size_t)m.rows);
    for (int y = 0; y < m.rows; y++)
        rows[(size_t)y] = const_cast<png_bytep>(m.ptr(y));
    int rc = write_png(&s, m, rows);
    if (rc == 2)
        throw failure{FC_ENOMEM, "PNG: out of memory"};
    if (rc == 1)
        throw failure{FC_EINTERNAL, std::string("PNG encoding failed: ") + s.message};
    return out;
}

} // namespace fc_img

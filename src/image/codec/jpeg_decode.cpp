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
 * for one, BGR from CMYK and YCCK files by OpenCV's formula), so the pixels are the same as
 * cv::imdecode's (tested). */
#include <algorithm>
#include <atomic>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <jpeglib.h>

#include <jerror.h>

#include "kernel/parallel.hpp"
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
    int components;  /* the file's colour components, once its header is read */
};

extern "C" void jpeg_on_error(j_common_ptr c)
{
    error_mgr *e = reinterpret_cast<error_mgr *>(c->err);
    (*c->err->format_message)(c, e->message);
    std::longjmp(e->jump, 1);
}

extern "C" void jpeg_on_message(j_common_ptr c, int level)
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

extern "C" void jpeg_no_output(j_common_ptr) {}

/* Where the decoded rows go: begin() is told the size once the header is read and
 * returns 0 to refuse it; row(y) gives the buffer for output row y; rows from `stop` on
 * are not decoded (the data after them is still there for the upsampling context); rows
 * before `from` are skipped (jpeg_skip_scanlines: entropy-decoded only). */
struct sink {
    int (*begin)(void *ctx, int w, int h, int ch);
    unsigned char *(*row)(void *ctx, unsigned y);
    void *ctx;
    unsigned stop;
    unsigned from;
};

/* CMYK as libjpeg gives it for Adobe files (inverted: 0 is full ink) to BGR, as OpenCV
 * does it: each colour is k - (255 - ink) k / 256, rounded down. */
void cmyk_to_bgr(const unsigned char *cmyk, unsigned char *bgr, unsigned w)
{
    for (unsigned x = 0; x < w; x++, cmyk += 4, bgr += 3) {
        int k = cmyk[3];
        bgr[0] = (unsigned char)(k - ((255 - cmyk[2]) * k >> 8));
        bgr[1] = (unsigned char)(k - ((255 - cmyk[1]) * k >> 8));
        bgr[2] = (unsigned char)(k - ((255 - cmyk[0]) * k >> 8));
    }
}

/* d's errors and warnings into e, kept, not printed (before setjmp and
 * jpeg_create_decompress). */
void keep_messages(jpeg_decompress_struct &d, error_mgr &e)
{
    d.err = jpeg_std_error(&e.pub);
    e.pub.error_exit = jpeg_on_error;
    e.pub.emit_message = jpeg_on_message;
    e.pub.output_message = jpeg_no_output;
    e.bad_warning = 0;
    e.components = 0;
    e.message[0] = '\0';
}

/* Reads the header of the JPEG data and gives the decompressor to f (which must not
 * call libjpeg in a way that can fail: an error there would jump past its frame); false
 * if the header could not be read, f not called. */
template <typename F> bool with_header(const unsigned char *data, size_t n, F &&f)
{
    error_mgr e;
    jpeg_decompress_struct d;
    keep_messages(d, e);
    if (setjmp(e.jump)) {
        jpeg_destroy_decompress(&d);
        return false;
    }
    jpeg_create_decompress(&d);
    jpeg_mem_src(&d, data, (unsigned long)n);
    jpeg_read_header(&d, TRUE);
    f(d);
    jpeg_destroy_decompress(&d);
    return true;
}

/* The decoding proper: only trivially destructible locals between setjmp and longjmp.
 * Returns 0 on success, 1 on an error (the message in e->message), -1 if the file has a
 * number of components this reader does not handle (in e->components), -2 if the sink
 * refused the image (out of memory, or a band of another width). */
int run(const unsigned char *data, size_t n, error_mgr *e, const sink *k)
{
    jpeg_decompress_struct d;
    keep_messages(d, *e);
    if (setjmp(e->jump)) {
        jpeg_destroy_decompress(&d);
        return 1;
    }
    jpeg_create_decompress(&d);
    jpeg_mem_src(&d, data, (unsigned long)n);
    jpeg_read_header(&d, TRUE);
    e->components = d.num_components;
    if (d.num_components != 1 && d.num_components != 3 && d.num_components != 4) {
        jpeg_destroy_decompress(&d);
        return -1;
    }
    const bool cmyk = d.num_components == 4;
    d.out_color_space = cmyk ? JCS_CMYK : d.num_components == 3 ? JCS_EXT_BGR : JCS_GRAYSCALE;
    jpeg_start_decompress(&d);
    if (!k->begin(k->ctx, (int)d.output_width, (int)d.output_height,
                  cmyk ? 3 : d.output_components)) {
        jpeg_destroy_decompress(&d);
        return -2;
    }
    /* a CMYK row is decoded into libjpeg's own memory (freed with d), then converted */
    JSAMPARRAY scratch =
        cmyk ? (*d.mem->alloc_sarray)((j_common_ptr)&d, JPOOL_IMAGE, d.output_width * 4, 1)
             : nullptr;
    unsigned stop = k->stop < d.output_height ? k->stop : d.output_height;
    if (k->from > 0 && k->from < stop)
        jpeg_skip_scanlines(&d, k->from);
    while (d.output_scanline < stop) {
        JSAMPROW row = k->row(k->ctx, d.output_scanline);
        if (cmyk) {
            jpeg_read_scanlines(&d, scratch, 1);
            cmyk_to_bgr(scratch[0], row, d.output_width);
        } else {
            jpeg_read_scanlines(&d, &row, 1);
        }
    }
    if (stop == d.output_height)
        jpeg_finish_decompress(&d);
    else
        jpeg_abort_decompress(&d);
    jpeg_destroy_decompress(&d);
    return e->bad_warning ? 1 : 0;
}

/* A whole image into a new Mat. */
struct whole {
    cv::Mat m;
    static int begin(void *ctx, int w, int h, int ch)
    {
        try {
            static_cast<whole *>(ctx)->m.create(h, w, ch == 3 ? CV_8UC3 : CV_8UC1);
        } catch (...) {
            return 0;
        }
        return 1;
    }
    static unsigned char *row(void *ctx, unsigned y)
    {
        return static_cast<whole *>(ctx)->m.ptr((int)y);
    }
};

/* A band: its first `skip` rows (its upper neighbour's) into a scratch row, the next
 * rows straight into the image at row `to`. */
struct band {
    cv::Mat *out;
    unsigned skip, to;
    std::vector<unsigned char> scratch;
    static int begin(void *ctx, int w, int, int ch)
    {
        band *b = static_cast<band *>(ctx);
        if (w != b->out->cols || ch != b->out->channels())
            return 0;
        try {
            b->scratch.resize((size_t)w * (size_t)ch);
        } catch (...) {
            return 0;
        }
        return 1;
    }
    static unsigned char *row(void *ctx, unsigned y)
    {
        band *b = static_cast<band *>(ctx);
        return y < b->skip ? b->scratch.data() : b->out->ptr((int)(b->to + y - b->skip));
    }
};

} // namespace

cv::Mat decode_jpeg(const unsigned char *data, size_t n, const std::string &name)
{
    error_mgr e;
    whole t;
    sink k{whole::begin, whole::row, &t, ~0u, 0};
    int rc = run(data, n, &e, &k);
    if (rc == -2)
        throw failure{FC_ENOMEM, name + ": out of memory decoding the JPEG"};
    if (rc < 0)
        throw failure{FC_EUNSUPPORTED, name + ": JPEG with " + std::to_string(e.components) +
                                           " colour components: only grey, colour and CMYK"};
    if (rc > 0)
        throw failure{FC_EFORMAT, name + ": corrupt JPEG: " + e.message};
    return t.m;
}

chroma_sampling jpeg_chroma_sampling(const unsigned char *data, size_t n)
{
    chroma_sampling cs;
    with_header(data, n, [&](jpeg_decompress_struct &d) {
        /* libjpeg's reading of the colour space: YCbCr from the JFIF marker, an Adobe
         * transform of 1 or the component ids; RGB files (Adobe transform 0, ids 'R' 'G'
         * 'B') have no luma to take apart */
        if (d.num_components == 3 && d.jpeg_color_space == JCS_YCbCr) {
            const jpeg_component_info *c = d.comp_info;
            const int ch = c[1].h_samp_factor < c[2].h_samp_factor ? c[1].h_samp_factor
                                                                   : c[2].h_samp_factor,
                      cv_ = c[1].v_samp_factor < c[2].v_samp_factor ? c[1].v_samp_factor
                                                                    : c[2].v_samp_factor;
            if (ch > 0 && cv_ > 0) {
                cs.h = c[0].h_samp_factor > ch ? c[0].h_samp_factor / ch : 1;
                cs.v = c[0].v_samp_factor > cv_ ? c[0].v_samp_factor / cv_ : 1;
            }
        }
    });
    return cs;
}

bool decode_jpeg_band(const unsigned char *data, size_t n, cv::Mat &out, unsigned skip,
                      unsigned rows, unsigned to, unsigned from)
{
    error_mgr e;
    band b{&out, skip, to, {}};
    sink k{band::begin, band::row, &b, skip + rows, from};
    try {
        return run(data, n, &e, &k) == 0;
    } catch (...) {
        return false;
    }
}

cv::Mat decode_jpeg_split(const unsigned char *data, size_t n, int threads)
{
    if (threads < 2)
        return cv::Mat();
    /* the header: a single sequential scan, grey or YCbCr colour */
    unsigned W = 0, H = 0, mcu_h = 8, ch = 0;
    bool ok = false;
    const bool read = with_header(data, n, [&](jpeg_decompress_struct &d) {
        ok = !d.progressive_mode && !jpeg_has_multiple_scans(&d) &&
             (d.num_components == 1 || d.num_components == 3);
        W = d.image_width;
        H = d.image_height;
        mcu_h = 8 * (unsigned)d.max_v_samp_factor;
        ch = (unsigned)d.num_components;
    });
    if (!read || !ok)
        return cv::Mat();
    /* part k decodes rows [s_k, s_k+1) after skipping s_k rows, which costs about F of
     * decoding them (the entropy decoding without the inverse DCT, upsampling and colour
     * conversion; F as measured by feedcov_bench_jpeg_skip, see docs/performance.md);
     * equal parts: s_k+1 = s_1 + (1 - F) s_k (on two cores the cut is at 1 / (2 - F)) */
    const double F = 0.53;
    /* each part decodes two MCU rows before its own for the upsampling's context (their
     * output dropped), as the restart bands do: its rows are then those of a serial
     * decode. Parts of fewer than twice that many rows are not worth it: fewer parts */
    const unsigned context = 2 * mcu_h;
    std::vector<unsigned> at;
    for (int parts = std::min(threads, 8); parts >= 2 && at.empty(); parts--) {
        std::vector<double> cut(1, 0.0);
        for (int k = 0; k < parts; k++)
            cut.push_back(1.0 + (1 - F) * cut.back());
        at.assign((size_t)parts + 1, H);
        for (int k = 0; k < parts; k++) /* whole MCU rows */
            at[(size_t)k] = (unsigned)(cut[(size_t)k] / cut.back() * H / mcu_h) * mcu_h;
        for (int k = 1; k <= parts && !at.empty(); k++)
            if (at[(size_t)k] < at[(size_t)k - 1] + 2 * context)
                at.clear();
    }
    if (at.empty())
        return cv::Mat();
    const int parts = (int)at.size() - 1;
    cv::Mat out;
    try {
        out.create((int)H, (int)W, ch == 3 ? CV_8UC3 : CV_8UC1);
    } catch (...) {
        return cv::Mat();
    }
    std::atomic<bool> all{true};
    parallel_ranges(cv::Range(0, parts), [&](const cv::Range &r) {
        for (int k = r.start; k < r.end && all; k++) {
            const unsigned a = at[(size_t)k], e = at[(size_t)k + 1];
            if (!decode_jpeg_band(data, n, out, a, e - a, a, a > context ? a - context : 0))
                all = false;
        }
    });
    if (!all)
        return cv::Mat();
    return out;
}

} // namespace fc_img

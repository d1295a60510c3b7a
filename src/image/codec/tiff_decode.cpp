/* feedcov image front end: TIFF decoding with libtiff, its messages kept, not printed.
 * GPL-3.0-or-later.
 *
 * TIFF was read through OpenCV's imgcodecs, which lets libtiff's complaints go to its log
 * and returns whatever a damaged strip decodes to. Here libtiff reads the first image
 * (directory) of the file from memory, mapped read-only, with error and warning handlers
 * of this file's own (per handle: nothing global, nothing printed): an error, or a
 * warning while the pixels are read (save a few notes on old but readable forms), becomes
 * FC_EFORMAT with libtiff's words; messages while the directory is read (unknown tags,
 * odd metadata) are ignored if it can be read.
 *
 * The pixels are those of OpenCV 4.6's cv::imdecode(buf, IMREAD_UNCHANGED) (tested, see
 * tests/test_tiff.cpp), the same decisions being taken:
 *  - 8-bit output: samples of 1 or 8 bits, and the deeper files OpenCV brings down to 8
 *    bits (neither grey nor RGB, or of 2 samples). libtiff's TIFFReadRGBAStrip/Tile
 *    convert them to RGBA (palette looked up, min-is-white inverted, YCbCr, JPEG, CMYK and
 *    CIELab to RGB, unassociated alpha premultiplied, the picture mirrored as its
 *    orientation says); that becomes BGR or BGRA for files of 3 or 4 channels (a palette
 *    of 8 bits: 3), or grey by OpenCV's luminance weights for grey (an alpha dropped)
 *    and 1-bit palette files. Files stored bottom-up have their strips placed from the
 *    bottom, and the orientations 5 to 8 are transposed, as OpenCV does.
 *  - 16-bit output: grey or RGB(A) of 10 to 16 bits (1, 3 or 4 samples), read as stored
 *    with TIFFReadEncodedStrip/Tile: RGB to BGR, alpha as it is, 10 to 14 bits unpacked
 *    and scaled to 16 bits, a grey with extra samples reduced by the luminance weights,
 *    the orientation applied in full.
 * Where OpenCV 4.6 gets the pixels wrong it is not followed: 16-bit planes stored
 * separately are put together (OpenCV reads the first plane as if interleaved), 16-bit
 * min-is-white is inverted (OpenCV returns the stored values, though its 8-bit path
 * inverts), and uncompressed tiles are read (libtiff 4.5 refuses to convert them to RGBA
 * when, as in OpenCV, the file is read rather than mapped).
 * Anything else is FC_EUNSUPPORTED, as OpenCV returns no 8- or 16-bit unsigned image for
 * it: floating point, signed samples, samples of other than 1, 8, 10, 12, 14 or 16 bits
 * (4-bit palettes included: OpenCV 4.6 refuses them), HDR LogLuv, more than 4 samples,
 * 2 channels that are not grey and alpha, what libtiff cannot convert to RGBA. */
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <vector>

/* no int64/uint64 of libtiff's (deprecated), which clash with OpenCV's */
#ifndef TIFF_DISABLE_DEPRECATED
#define TIFF_DISABLE_DEPRECATED
#endif
#include <tiffio.h>

#include "image_impl.hpp"

namespace fc_img
{

namespace
{

/* libtiff's messages for one file. */
struct messages {
    std::string tiff_name; /* the module name libtiff gives some messages: not repeated */
    bool reading = false;  /* the directory has been read: messages concern the pixels */
    std::string opening;   /* the first error while opening (reported if that fails) */
    std::string opening_w; /* the first warning then (reported if there is no error) */
    std::string first;     /* the first error, or warning while reading the pixels */
};

/* libtiff's format and arguments (a printf format: checked as one) */
__attribute__((format(printf, 4, 0))) void keep(std::string &to, const messages *m,
                                                const char *module, const char *fmt, va_list ap)
{
    if (!to.empty())
        return;
    char text[256] = "";
    if (fmt)
        std::vsnprintf(text, sizeof text, fmt, ap);
    for (char *c = text; *c; c++)
        if ((unsigned char)*c < ' ')
            *c = ' '; /* one line */
    const size_t len = module ? std::strlen(module) : 0;
    if (len && m->tiff_name != module &&
        !(std::strncmp(text, module, len) == 0 && text[len] == ':'))
        to = std::string(module) + ": ";
    to += text;
    if (to.empty())
        to = "unspecified libtiff error";
}

extern "C" __attribute__((format(printf, 4, 0))) int
on_error(TIFF *, void *user, const char *module, const char *fmt, va_list ap)
{
    messages *m = static_cast<messages *>(user);
    keep(m->reading ? m->first : m->opening, m, module, fmt, ap);
    return 1; /* handled: not passed on to the global handlers, which print */
}

/* Warnings while the pixels are read that say nothing about them: a palette of 8-bit
 * values in 16-bit fields; readable old forms ("Old-style LZW codes, convert file"); the
 * old JPEG compression and its subsampling guesses. */
bool harmless(const char *fmt)
{
    static const char *const notes[] = {"Assuming 8-bit colormap", "convert file", "old-style JPEG",
                                        "assuming subsampling inside JPEG data is correct"};
    for (const char *n : notes)
        if (fmt && std::strstr(fmt, n))
            return true;
    return false;
}

extern "C" __attribute__((format(printf, 4, 0))) int
on_warning(TIFF *, void *user, const char *module, const char *fmt, va_list ap)
{
    messages *m = static_cast<messages *>(user);
    if (!m->reading)
        keep(m->opening_w, m, module, fmt, ap);
    else if (!harmless(fmt))
        keep(m->first, m, module, fmt, ap);
    return 1;
}

/* The file in memory, read-only; also mapped, so that libtiff reads strips in place. */
struct source {
    const unsigned char *data;
    size_t n, pos;
};

extern "C" tmsize_t src_read(thandle_t h, void *buf, tmsize_t len)
{
    source *s = static_cast<source *>(h);
    size_t left = s->n - s->pos;
    size_t k = len < 0 ? 0 : (size_t)len < left ? (size_t)len : left;
    if (k)
        std::memcpy(buf, s->data + s->pos, k);
    s->pos += k;
    return (tmsize_t)k;
}

extern "C" tmsize_t src_write(thandle_t, void *, tmsize_t)
{
    return 0;
}

extern "C" toff_t src_seek(thandle_t h, toff_t off, int whence)
{
    source *s = static_cast<source *>(h);
    toff_t base = whence == SEEK_CUR ? s->pos : whence == SEEK_END ? s->n : 0;
    toff_t to = base + off; /* off is unsigned: a backward move wraps around */
    s->pos = to > s->n ? s->n : (size_t)to;
    return s->pos;
}

extern "C" int src_close(thandle_t)
{
    return 0;
}

extern "C" toff_t src_size(thandle_t h)
{
    return static_cast<source *>(h)->n;
}

extern "C" int src_map(thandle_t h, void **base, toff_t *size)
{
    source *s = static_cast<source *>(h);
    /* libtiff maps files read-only (PROT_READ) itself, so it never writes there */
    *base = const_cast<unsigned char *>(s->data);
    *size = s->n;
    return 1;
}

extern "C" void src_unmap(thandle_t, void *, toff_t) {}

struct closer {
    void operator()(TIFF *t) const
    {
        TIFFClose(t);
    }
};

/* One file being decoded: the handle, its messages and the checks between calls. */
struct reader {
    const std::string &name;
    messages msg;
    source src;
    std::unique_ptr<TIFF, closer> tif;

    [[noreturn]] void corrupt(const std::string &what) const
    {
        throw failure{FC_EFORMAT, name + ": corrupt TIFF: " + what};
    }
    [[noreturn]] void unsupported(const std::string &what) const
    {
        throw failure{FC_EUNSUPPORTED, name + ": unsupported TIFF: " + what};
    }
    /* libtiff has complained */
    void no_message() const
    {
        if (!msg.first.empty())
            corrupt(msg.first);
    }
    /* after each libtiff call that reads the strip or tile at x, y: ok is its verdict */
    void check(bool ok, bool tiled, uint32_t x, uint32_t y) const
    {
        no_message();
        if (ok)
            return;
        /* libtiff says nothing of a tile cut off by the end of a mapped file */
        TIFF *t = tif.get();
        const uint16_t planes =
            field<uint16_t>(TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG) == PLANARCONFIG_SEPARATE
                ? field<uint16_t>(TIFFTAG_SAMPLESPERPIXEL, 1)
                : 1;
        uint32_t k = 0;
        for (uint16_t p = 0; p < planes; p++) {
            k = tiled ? TIFFComputeTile(t, x, y, 0, p) : TIFFComputeStrip(t, y, p);
            const uint64_t at = TIFFGetStrileOffset(t, k), len = TIFFGetStrileByteCount(t, k);
            if (at > src.n || len > src.n - at)
                corrupt(std::string(tiled ? "tile " : "strip ") + std::to_string(k) +
                        " extends past the end of the file (truncated file?)");
        }
        corrupt(std::string("cannot read ") + (tiled ? "tile " : "strip ") + std::to_string(k));
    }
    template <class T> T field(ttag_t tag, T fallback) const
    {
        T v = fallback;
        return TIFFGetField(tif.get(), tag, &v) ? v : fallback;
    }
};

/* OpenCV's luminance weights (of 1 << 14, rounded) applied to samples R, G, B. */
unsigned luma(unsigned r, unsigned g, unsigned b)
{
    return (r * 4899 + g * 9617 + b * 1868 + (1u << 13)) >> 14;
}

/* The size of a strip or tile, its rows clamped to the image: tile_w x tile_h. */
struct blocks {
    bool tiled;
    uint32_t tw, th;
};

blocks layout(const reader &r, uint32_t w, uint32_t h)
{
    blocks b;
    b.tiled = TIFFIsTiled(r.tif.get()) != 0;
    if (b.tiled) {
        if (!TIFFGetField(r.tif.get(), TIFFTAG_TILEWIDTH, &b.tw) ||
            !TIFFGetField(r.tif.get(), TIFFTAG_TILELENGTH, &b.th) || b.tw == 0 || b.th == 0)
            r.corrupt("tiled image without a tile size");
    } else {
        /* defaulted: the value libtiff works with, also when it has cut a single
         * uncompressed strip into several for reading, or the tag is missing */
        b.tw = w;
        b.th = 0;
        TIFFGetFieldDefaulted(r.tif.get(), TIFFTAG_ROWSPERSTRIP, &b.th);
        if (b.th == 0 || b.th > h)
            b.th = h; /* the same strips: the last one is cut to the image anyway */
    }
    return b;
}

/* 8-bit output through libtiff's RGBA conversion; out has 1, 3 or 4 channels. */
void read_rgba(reader &r, cv::Mat &out)
{
    TIFF *tif = r.tif.get();
    /* what libtiff cannot convert (TIFFRGBAImageBegin finds more than ...OK) */
    char emsg[1024] = "";
    TIFFRGBAImage probe;
    if (!TIFFRGBAImageOK(tif, emsg) || !TIFFRGBAImageBegin(&probe, tif, 1, emsg))
        r.unsupported(emsg);
    TIFFRGBAImageEnd(&probe);
    r.no_message();
    const uint32_t w = (uint32_t)out.cols, h = (uint32_t)out.rows;
    const blocks b = layout(r, w, h);
    if ((uint64_t)b.tw * b.th * 4 >= (1ull << 30))
        r.unsupported("strip or tile of " + std::to_string(b.tw) + " x " + std::to_string(b.th) +
                      " pixels");
    /* OpenCV puts the strips of a file stored bottom-up from the bottom (libtiff turns
     * each strip's rows over itself) */
    uint16_t orient = r.field<uint16_t>(TIFFTAG_ORIENTATION, ORIENTATION_TOPLEFT);
    const bool up = orient == ORIENTATION_BOTRIGHT || orient == ORIENTATION_RIGHTBOT ||
                    orient == ORIENTATION_BOTLEFT || orient == ORIENTATION_LEFTBOT;
    std::vector<uint32_t> raster((size_t)b.tw * b.th);
    const int ch = out.channels();
    for (uint32_t y = 0; y < h; y += b.th) {
        const uint32_t rows = h - y < b.th ? h - y : b.th;
        const uint32_t top = up ? h - y - rows : y;
        for (uint32_t x = 0; x < w; x += b.tw) {
            const uint32_t cols = w - x < b.tw ? w - x : b.tw;
            /* the raster is bottom-up; a tile's always has th rows, an edge tile's image
             * rows being its last ones */
            const uint32_t *base = raster.data();
            if (b.tiled) {
                r.check(TIFFReadRGBATileExt(tif, x, y, raster.data(), 1) != 0, true, x, y);
                base += (size_t)(b.th - rows) * b.tw;
            } else {
                r.check(TIFFReadRGBAStripExt(tif, y, raster.data(), 1) != 0, false, x, y);
            }
            for (uint32_t i = 0; i < rows; i++) {
                const uint32_t *px = base + (size_t)i * b.tw;
                unsigned char *o = out.ptr((int)(top + rows - 1 - i)) + (size_t)x * ch;
                for (uint32_t k = 0; k < cols; k++, o += ch) {
                    const uint32_t p = px[k];
                    const unsigned R = TIFFGetR(p), G = TIFFGetG(p), B = TIFFGetB(p);
                    if (ch == 1) {
                        o[0] = (unsigned char)luma(R, G, B);
                        continue;
                    }
                    o[0] = (unsigned char)B;
                    o[1] = (unsigned char)G;
                    o[2] = (unsigned char)R;
                    if (ch == 4)
                        o[3] = (unsigned char)TIFFGetA(p);
                }
            }
        }
    }
}

/* Sample i (bits wide, 10 to 16, most significant bit first) of a row of n bytes. */
unsigned packed(const unsigned char *row, size_t n, size_t i, unsigned bits)
{
    const size_t bit = i * bits, at = bit / 8;
    uint32_t v = 0;
    for (size_t k = 0; k < 3; k++)
        v = v << 8 | (at + k < n ? row[at + k] : 0u);
    return (v >> (24 - bit % 8 - bits)) & ((1u << bits) - 1);
}

/* 16-bit output from the samples as stored: grey or RGB(A), 10 to 16 bits. */
void read_samples(reader &r, cv::Mat &out, unsigned bits, unsigned spp, bool min_is_white)
{
    TIFF *tif = r.tif.get();
    const uint32_t w = (uint32_t)out.cols, h = (uint32_t)out.rows;
    const blocks b = layout(r, w, h);
    const bool separate = spp > 1 && r.field<uint16_t>(TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG) ==
                                         PLANARCONFIG_SEPARATE;
    const unsigned planes = separate ? spp : 1, per_plane = separate ? 1 : spp;
    /* bytes of a row of a strip or tile in each plane */
    const size_t row_bytes = ((size_t)b.tw * per_plane * bits + 7) / 8;
    if ((uint64_t)row_bytes * b.th * planes >= (1ull << 30))
        r.unsupported("strip or tile of " + std::to_string(b.tw) + " x " + std::to_string(b.th) +
                      " pixels");
    const size_t plane_bytes = row_bytes * b.th;
    std::vector<unsigned char> buf(plane_bytes * planes);
    std::vector<uint16_t> row((size_t)b.tw * spp); /* one row's samples, interleaved */
    const int ch = out.channels();
    const unsigned shift = 16 - bits, top = (1u << bits) - 1;
    for (uint32_t y = 0; y < h; y += b.th) {
        const uint32_t rows = h - y < b.th ? h - y : b.th;
        for (uint32_t x = 0; x < w; x += b.tw) {
            const uint32_t cols = w - x < b.tw ? w - x : b.tw;
            for (unsigned p = 0; p < planes; p++) {
                unsigned char *to = buf.data() + p * plane_bytes;
                tmsize_t got;
                if (b.tiled)
                    got = TIFFReadEncodedTile(tif, TIFFComputeTile(tif, x, y, 0, (uint16_t)p), to,
                                              (tmsize_t)plane_bytes);
                else
                    got = TIFFReadEncodedStrip(tif, TIFFComputeStrip(tif, y, (uint16_t)p), to,
                                               (tmsize_t)plane_bytes);
                r.check(got >= 0, b.tiled, x, y);
            }
            for (uint32_t i = 0; i < rows; i++) {
                uint16_t *o = out.ptr<uint16_t>((int)(y + i)) + (size_t)x * ch;
                if (bits == 16 && spp == 1 && !min_is_white) { /* as stored */
                    std::memcpy(o, buf.data() + i * row_bytes, 2 * (size_t)cols);
                    continue;
                }
                for (unsigned p = 0; p < planes; p++) {
                    const unsigned char *src = buf.data() + p * plane_bytes + i * row_bytes;
                    const size_t n = (size_t)cols * per_plane;
                    if (bits == 16 && !separate) {
                        std::memcpy(row.data(), src, 2 * n); /* libtiff has swapped them */
                        continue;
                    }
                    for (size_t k = 0; k < n; k++) {
                        unsigned v;
                        if (bits == 16) {
                            uint16_t s;
                            std::memcpy(&s, src + 2 * k, 2);
                            v = s;
                        } else {
                            v = packed(src, row_bytes, k, bits);
                        }
                        row[separate ? k * spp + p : k] = (uint16_t)v;
                    }
                }
                const uint16_t *s = row.data();
                for (uint32_t k = 0; k < cols; k++, o += ch, s += spp) {
                    if (ch == 1) {
                        unsigned v = spp >= 3 ? luma(s[0], s[1], s[2]) : s[0];
                        if (min_is_white)
                            v = top - v;
                        o[0] = (uint16_t)(v << shift);
                        continue;
                    }
                    o[0] = (uint16_t)(s[2] << shift);
                    o[1] = (uint16_t)(s[1] << shift);
                    o[2] = (uint16_t)(s[0] << shift);
                    if (ch == 4)
                        o[3] = (uint16_t)(s[3] << shift);
                }
            }
        }
    }
}

/* The Orientation tag applied as OpenCV applies it: in full to the samples as stored;
 * after libtiff's RGBA reading, which has mirrored the rows and columns, only the
 * transposition (and the rest of a half turn) of the orientations 5 to 8. */
void orient(cv::Mat &m, uint16_t o, bool rgba)
{
    cv::Mat t;
    if (rgba) {
        if (o == ORIENTATION_RIGHTTOP || o == ORIENTATION_LEFTBOT)
            cv::flip(m, m, -1);
        if (o >= ORIENTATION_LEFTTOP && o <= ORIENTATION_LEFTBOT) {
            cv::transpose(m, t);
            m = t;
        }
        return;
    }
    switch (o) {
    case ORIENTATION_TOPRIGHT:
        cv::flip(m, m, 1);
        break;
    case ORIENTATION_BOTRIGHT:
        cv::flip(m, m, -1);
        break;
    case ORIENTATION_BOTLEFT:
        cv::flip(m, m, 0);
        break;
    case ORIENTATION_LEFTTOP:
    case ORIENTATION_RIGHTTOP:
    case ORIENTATION_RIGHTBOT:
    case ORIENTATION_LEFTBOT:
        cv::transpose(m, t);
        m = t;
        if (o != ORIENTATION_LEFTTOP)
            cv::flip(m, m, o == ORIENTATION_RIGHTTOP ? 1 : o == ORIENTATION_RIGHTBOT ? -1 : 0);
        break;
    default:
        break;
    }
}

} // namespace

cv::Mat decode_tiff(const unsigned char *data, size_t n, const std::string &name)
{
    reader r{name, {}, {data, n, 0}, nullptr};
    r.msg.tiff_name = name;
    TIFFOpenOptions *opts = TIFFOpenOptionsAlloc();
    if (!opts)
        throw failure{FC_ENOMEM, name + ": out of memory"};
    TIFFOpenOptionsSetErrorHandlerExtR(opts, on_error, &r.msg);
    TIFFOpenOptionsSetWarningHandlerExtR(opts, on_warning, &r.msg);
    r.tif.reset(TIFFClientOpenExt(name.c_str(), "r", &r.src, src_read, src_write, src_seek,
                                  src_close, src_size, src_map, src_unmap, opts));
    TIFFOpenOptionsFree(opts);
    if (!r.tif)
        r.corrupt(!r.msg.opening.empty()     ? r.msg.opening
                  : !r.msg.opening_w.empty() ? r.msg.opening_w
                                             : "cannot read the header");
    r.msg.reading = true;
    TIFF *tif = r.tif.get();

    uint32_t w = 0, h = 0;
    uint16_t photometric = 0;
    if (!TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &w) || !TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &h) ||
        !TIFFGetField(tif, TIFFTAG_PHOTOMETRIC, &photometric))
        r.corrupt("no image width, height or photometric interpretation");
    if (w == 0 || h == 0 || w >= (1u << 31) || h >= (1u << 31))
        r.corrupt("image of " + std::to_string(w) + " x " + std::to_string(h) + " pixels");
    const bool grey =
        photometric == PHOTOMETRIC_MINISWHITE || photometric == PHOTOMETRIC_MINISBLACK;
    const bool palette = photometric == PHOTOMETRIC_PALETTE;
    /* the defaults OpenCV assumes when the tags are missing */
    uint16_t bits = r.field<uint16_t>(TIFFTAG_BITSPERSAMPLE, 1);
    const uint16_t spp = r.field<uint16_t>(TIFFTAG_SAMPLESPERPIXEL, grey ? 1 : 3);
    const uint16_t format = r.field<uint16_t>(TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_UINT);
    if (photometric == PHOTOMETRIC_LOGLUV && spp == 3)
        r.unsupported("LogLuv high dynamic range (floating point)");
    if (spp < 1 || spp > 4)
        r.unsupported(std::to_string(spp) + " samples a pixel");
    /* deeper than 8 bits is kept only for grey and RGB of 1, 3 or 4 samples */
    if (bits > 8 && (photometric > PHOTOMETRIC_RGB || (spp != 1 && spp != 3 && spp != 4)))
        bits = 8;
    const bool deep = bits == 10 || bits == 12 || bits == 14 || bits == 16;
    if (!(bits == 1 || bits == 8 || deep))
        r.unsupported(std::to_string(bits) + "-bit samples" +
                      (format == SAMPLEFORMAT_IEEEFP ? " (floating point)" : ""));
    if (format != SAMPLEFORMAT_UINT)
        r.unsupported(format == SAMPLEFORMAT_INT ? "signed samples" : "samples not unsigned");

    int channels = grey ? 1 : spp;
    if (palette && bits != 1)
        channels = 3;
    if (!deep && channels == 2)
        r.unsupported("two channels that are not grey and alpha");
    cv::Mat out;
    try {
        out.create((int)h, (int)w, CV_MAKETYPE(deep ? CV_16U : CV_8U, channels));
        if (deep)
            read_samples(r, out, bits, spp, photometric == PHOTOMETRIC_MINISWHITE);
        else
            read_rgba(r, out);
        orient(out, r.field<uint16_t>(TIFFTAG_ORIENTATION, ORIENTATION_TOPLEFT), !deep);
    } catch (const std::bad_alloc &) {
        throw failure{FC_ENOMEM, name + ": out of memory decoding the TIFF"};
    } catch (const cv::Exception &) {
        throw failure{FC_ENOMEM, name + ": out of memory decoding the TIFF"};
    }
    return out;
}

} // namespace fc_img

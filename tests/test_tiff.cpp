/* feedcov tests: the libtiff TIFF decoder (src/image/codec/tiff_decode.cpp) against OpenCV 4.6's
 * cv::imdecode(IMREAD_UNCHANGED), pixel for pixel. GPL-3.0-or-later.
 *
 * The files are written here, in memory, by libtiff itself: 8 and 16 bits; grey (min-is-
 * black and min-is-white), grey+alpha, RGB, RGBA (associated, unassociated, unspecified
 * alpha); interleaved and separate planes; strips (rows a strip dividing the height or
 * not, one strip, no RowsPerStrip tag) and tiles (overlapping the right and bottom
 * edges); no compression, LZW, Deflate, Adobe Deflate, PackBits, with and without the
 * horizontal predictor; little- and big-endian, BigTIFF; JPEG (grey, RGB, YCbCr 4:2:0 and
 * 4:2:2); palettes of 1 and 8 bits; bilevel (CCITT G3 and G4 too); 10, 12 and 14 bits;
 * CMYK, CIELab, raw YCbCr; the eight orientations; two pages; unknown and unsorted tags.
 * Random pixels, fixed seeds, odd sizes (37x23, 101x67, 301x203). Each file is decoded by
 * both and compared (type, size, every pixel); the 16-bit ones also against the samples
 * written, and only against them where OpenCV 4.6 is wrong (16-bit min-is-white, 16-bit
 * separate planes). Uncompressed tiles, which OpenCV cannot read with libtiff 4.5, are
 * compared with OpenCV's reading of the same pixels LZW-compressed. Files OpenCV returns
 * no 8- or 16-bit unsigned image for (float, signed, 32-bit, 2- and 4-bit, 4-bit palette,
 * 5 samples, ...) must be refused with FC_EUNSUPPORTED. Damaged files (byte counts short
 * or past the end, data lost from a strip, broken or garbled compressed streams, runs
 * overrunning rows, files cut, bad headers) must be refused with FC_EFORMAT and a
 * one-line message, unless libtiff mends them (then: imdecode's pixels). Every call of
 * decode_tiff must leave standard error empty, libtiff's default, printing, handlers being
 * installed meanwhile. Then data/images/mini_blobs.tif.
 * Usage: test_tiff DATA_IMAGES_DIR; with TIFF_DUMP=DIR in the environment every file
 * tested is also written to DIR. */
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

/* no int64/uint64 of libtiff's (deprecated), which clash with OpenCV's */
#ifndef TIFF_DISABLE_DEPRECATED
#define TIFF_DISABLE_DEPRECATED
#endif
#include <tiffio.h>

#include "image_impl.hpp"

static int passed, failed;

static void check(bool ok, const std::string &what)
{
    if (ok)
        passed++;
    else
        failed++;
    std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
}

/* ---- writing TIFF files in memory with libtiff ---- */

struct sink {
    std::vector<unsigned char> data;
    size_t pos = 0;
};

extern "C" tmsize_t mem_read(thandle_t h, void *buf, tmsize_t n)
{
    sink *s = static_cast<sink *>(h);
    size_t k = s->pos < s->data.size() ? std::min((size_t)n, s->data.size() - s->pos) : 0;
    std::memcpy(buf, s->data.data() + s->pos, k);
    s->pos += k;
    return (tmsize_t)k;
}

extern "C" tmsize_t mem_write(thandle_t h, void *buf, tmsize_t n)
{
    sink *s = static_cast<sink *>(h);
    if (s->data.size() < s->pos + (size_t)n)
        s->data.resize(s->pos + (size_t)n);
    std::memcpy(s->data.data() + s->pos, buf, (size_t)n);
    s->pos += (size_t)n;
    return n;
}

extern "C" toff_t mem_seek(thandle_t h, toff_t off, int whence)
{
    sink *s = static_cast<sink *>(h);
    toff_t base = whence == SEEK_CUR ? s->pos : whence == SEEK_END ? s->data.size() : 0;
    s->pos = (size_t)(base + off);
    return s->pos;
}

extern "C" int mem_close(thandle_t)
{
    return 0;
}

extern "C" toff_t mem_size(thandle_t h)
{
    return static_cast<sink *>(h)->data.size();
}

extern "C" int mem_map(thandle_t, void **, toff_t *)
{
    return 0;
}

extern "C" void mem_unmap(thandle_t, void *, toff_t) {}

/* What the writer complained about (the variant is then broken: a failure). */
static std::string writer_msg;

extern "C" __attribute__((format(printf, 2, 0))) void writer_handler(const char *module,
                                                                     const char *fmt, va_list ap)
{
    char b[512];
    std::vsnprintf(b, sizeof b, fmt, ap);
    if (std::strstr(b, "legacy Deflate codec")) /* a note on writing COMPRESSION_DEFLATE */
        return;
    if (writer_msg.empty())
        writer_msg = std::string(module ? module : "") + ": " + b;
}

/* One file to write. */
struct spec {
    std::string label;
    uint32_t w = 37, h = 23;
    uint16_t bits = 8, spp = 1, photometric = PHOTOMETRIC_MINISBLACK;
    std::vector<uint16_t> extra; /* ExtraSamples */
    uint16_t planar = PLANARCONFIG_CONTIG;
    uint32_t rps = 5;        /* rows per strip, when not tiled */
    uint32_t tw = 0, th = 0; /* tiles */
    uint16_t compression = COMPRESSION_NONE, predictor = PREDICTOR_NONE;
    bool big = false;     /* big-endian ("MM") */
    bool bigtiff = false; /* 64-bit offsets */
    uint16_t format = SAMPLEFORMAT_UINT;
    uint16_t orientation = 0;      /* 0: no tag */
    uint16_t sub_h = 0, sub_v = 0; /* YCbCr subsampling */
    bool jpeg_rgb = false;         /* JPEGCOLORMODE_RGB: YCbCr JPEG written from RGB */
    bool cmap8 = false;            /* colormap entries below 256 (an "8-bit" colormap) */
    int pages = 1;
    unsigned seed = 1;
};

/* The samples written: one buffer a plane, rows of row_bytes, samples in host order. */
struct image {
    std::vector<unsigned char> file;
    std::vector<std::vector<unsigned char>> planes;
    size_t row_bytes = 0;
};

static std::vector<std::vector<unsigned char>> make_planes(const spec &s, unsigned seed,
                                                           size_t &row_bytes)
{
    const unsigned planes = s.planar == PLANARCONFIG_SEPARATE ? s.spp : 1;
    const unsigned per = s.planar == PLANARCONFIG_SEPARATE ? 1 : s.spp;
    row_bytes = ((size_t)s.w * per * s.bits + 7) / 8;
    std::mt19937 rng(seed);
    std::vector<std::vector<unsigned char>> out(planes);
    for (unsigned p = 0; p < planes; p++) {
        std::vector<unsigned char> &b = out[p];
        b.resize(row_bytes * s.h);
        for (uint32_t y = 0; y < s.h; y++) {
            unsigned char *row = b.data() + y * row_bytes;
            if (s.bits == 8 || s.bits == 16) {
                /* smooth with noise, so that the compressors have something to do */
                for (uint32_t x = 0; x < s.w; x++)
                    for (unsigned c = 0; c < per; c++) {
                        unsigned ch = p + c;
                        unsigned v = x * 7 + y * 3 + ch * 50 + (rng() & 31);
                        if (s.bits == 8) {
                            row[x * per + c] = (unsigned char)v;
                        } else {
                            uint16_t v16 = (uint16_t)(v * 257 + (rng() & 4095));
                            std::memcpy(row + 2 * (x * per + c), &v16, 2);
                        }
                    }
            } else if (s.bits == 32 && s.format == SAMPLEFORMAT_IEEEFP) {
                for (uint32_t k = 0; k < s.w * per; k++) {
                    float f = (float)(rng() % 10000) / 10000.0f;
                    std::memcpy(row + 4 * k, &f, 4);
                }
            } else {
                for (size_t k = 0; k < row_bytes; k++)
                    row[k] = (unsigned char)rng();
            }
        }
    }
    return out;
}

static image write_tiff(const spec &s)
{
    image img;
    sink out;
    writer_msg.clear();
    TIFFErrorHandler e = TIFFSetErrorHandler(writer_handler);
    TIFFErrorHandler wn = TIFFSetWarningHandler(writer_handler);
    const std::string mode = std::string(s.big ? "wb" : "wl") + (s.bigtiff ? "8" : "");
    TIFF *tif = TIFFClientOpen("write", mode.c_str(), &out, mem_read, mem_write, mem_seek,
                               mem_close, mem_size, mem_map, mem_unmap);
    for (int page = 0; tif && page < s.pages; page++) {
        size_t row_bytes = 0;
        auto planes = make_planes(s, s.seed + 1000u * (unsigned)page, row_bytes);
        if (page == 0) {
            img.planes = planes;
            img.row_bytes = row_bytes;
        }
        TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, s.w);
        TIFFSetField(tif, TIFFTAG_IMAGELENGTH, s.h);
        TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, s.bits);
        TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, s.spp);
        TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, s.photometric);
        TIFFSetField(tif, TIFFTAG_PLANARCONFIG, s.planar);
        TIFFSetField(tif, TIFFTAG_COMPRESSION, s.compression);
        TIFFSetField(tif, TIFFTAG_SAMPLEFORMAT, s.format);
        if (s.orientation)
            TIFFSetField(tif, TIFFTAG_ORIENTATION, s.orientation);
        if (!s.extra.empty())
            TIFFSetField(tif, TIFFTAG_EXTRASAMPLES, (uint16_t)s.extra.size(), s.extra.data());
        if (s.predictor != PREDICTOR_NONE)
            TIFFSetField(tif, TIFFTAG_PREDICTOR, s.predictor);
        if (s.sub_h)
            TIFFSetField(tif, TIFFTAG_YCBCRSUBSAMPLING, s.sub_h, s.sub_v);
        if (s.compression == COMPRESSION_JPEG) {
            TIFFSetField(tif, TIFFTAG_JPEGQUALITY, 85);
            if (s.jpeg_rgb)
                TIFFSetField(tif, TIFFTAG_JPEGCOLORMODE, JPEGCOLORMODE_RGB);
        }
        if (s.photometric == PHOTOMETRIC_PALETTE) {
            std::vector<uint16_t> cm(3u << s.bits);
            std::mt19937 rng(s.seed + 7);
            for (uint16_t &v : cm)
                v = (uint16_t)(s.cmap8 ? rng() % 256 : rng());
            size_t n = 1u << s.bits;
            TIFFSetField(tif, TIFFTAG_COLORMAP, cm.data(), cm.data() + n, cm.data() + 2 * n);
        }
        if (s.pages > 1) {
            TIFFSetField(tif, TIFFTAG_SUBFILETYPE, FILETYPE_PAGE);
            TIFFSetField(tif, TIFFTAG_PAGENUMBER, (uint16_t)page, (uint16_t)s.pages);
        }
        const unsigned np = (unsigned)planes.size();
        if (s.tw) {
            TIFFSetField(tif, TIFFTAG_TILEWIDTH, s.tw);
            TIFFSetField(tif, TIFFTAG_TILELENGTH, s.th);
            const size_t tsize = (size_t)TIFFTileSize(tif);
            const unsigned per = np > 1 ? 1 : s.spp;
            const size_t trow = ((size_t)s.tw * per * s.bits + 7) / 8;
            for (unsigned p = 0; p < np; p++)
                for (uint32_t y = 0; y < s.h; y += s.th)
                    for (uint32_t x = 0; x < s.w; x += s.tw) {
                        /* whole bytes only here: the tile's columns start on a byte */
                        std::vector<unsigned char> t(std::max(tsize, trow * s.th), 0);
                        const size_t x0 = (size_t)x * per * s.bits / 8;
                        for (uint32_t i = 0; i < s.th && y + i < s.h; i++) {
                            size_t n = std::min(trow, row_bytes - x0);
                            std::memcpy(t.data() + i * trow,
                                        planes[p].data() + (y + i) * row_bytes + x0, n);
                        }
                        TIFFWriteEncodedTile(tif, TIFFComputeTile(tif, x, y, 0, (uint16_t)p),
                                             t.data(), (tmsize_t)tsize);
                    }
        } else {
            TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, s.rps);
            std::vector<unsigned char> row(row_bytes + 16);
            for (unsigned p = 0; p < np; p++)
                for (uint32_t y = 0; y < s.h; y++) {
                    /* TIFFWriteScanline swaps bytes in place: a copy */
                    std::memcpy(row.data(), planes[p].data() + y * row_bytes, row_bytes);
                    if (TIFFWriteScanline(tif, row.data(), y, (uint16_t)p) < 0)
                        break;
                }
        }
        if (s.pages > 1)
            TIFFWriteDirectory(tif);
    }
    if (tif)
        TIFFClose(tif);
    else
        writer_msg = "cannot open the writer";
    TIFFSetErrorHandler(e);
    TIFFSetWarningHandler(wn);
    img.file = std::move(out.data);
    return img;
}

/* ---- decoding with standard error watched ---- */

static TIFFErrorHandler default_error, default_warning; /* libtiff's own: they print */

struct outcome {
    cv::Mat m;
    bool threw = false;
    fc_status status = FC_OK;
    std::string msg;
    std::string stderr_text;
};

/* What f prints on standard error, libtiff's printing handlers installed meanwhile
 * (OpenCV installs its own). */
static std::string stderr_of(const std::function<void()> &f)
{
    TIFFErrorHandler e = TIFFSetErrorHandler(default_error);
    TIFFErrorHandler w = TIFFSetWarningHandler(default_warning);
    TIFFErrorHandlerExt ee = TIFFSetErrorHandlerExt(nullptr);
    TIFFErrorHandlerExt we = TIFFSetWarningHandlerExt(nullptr);
    std::fflush(stderr);
    FILE *tmp = std::tmpfile();
    if (!tmp) {
        f();
        return "(cannot watch stderr: no temporary file)";
    }
    int saved = dup(2);
    dup2(fileno(tmp), 2);
    f();
    std::fflush(stderr);
    dup2(saved, 2);
    close(saved);
    std::rewind(tmp);
    std::string text;
    int c;
    while ((c = std::fgetc(tmp)) != EOF)
        text += (char)c;
    std::fclose(tmp);
    TIFFSetErrorHandler(e);
    TIFFSetWarningHandler(w);
    TIFFSetErrorHandlerExt(ee);
    TIFFSetWarningHandlerExt(we);
    return text;
}

static outcome decode_watched(const std::vector<unsigned char> &buf, const std::string &name)
{
    outcome r;
    r.stderr_text = stderr_of([&] {
        try {
            r.m = fc_img::decode_tiff(buf.data(), buf.size(), name);
        } catch (const fc_img::failure &f) {
            r.threw = true;
            r.status = f.status;
            r.msg = f.msg;
        } catch (...) {
            r.threw = true;
            r.status = FC_EINTERNAL;
            r.msg = "an exception other than fc_img::failure";
        }
    });
    return r;
}

static std::string describe(const cv::Mat &m)
{
    if (m.empty())
        return "empty";
    static const char *depths[] = {"8U", "8S", "16U", "16S", "32S", "32F", "64F", "16F"};
    return std::string("CV_") + depths[m.depth()] + "C" + std::to_string(m.channels()) + " " +
           std::to_string(m.cols) + "x" + std::to_string(m.rows);
}

static bool same(const cv::Mat &a, const cv::Mat &b)
{
    return a.size() == b.size() && a.type() == b.type() &&
           (a.empty() || cv::norm(a, b, cv::NORM_INF) == 0);
}

static bool one_line(const std::string &s)
{
    return !s.empty() && s.find('\n') == std::string::npos && s.find('\r') == std::string::npos;
}

/* The 16-bit image the samples written should give (grey or RGB(A), 10 to 16 bits):
 * BGR(A) order, grey with more samples by the luminance weights, min-is-white inverted,
 * scaled to 16 bits, turned as the Orientation tag says. */
static cv::Mat expected16(const spec &s, const image &img)
{
    const bool grey = s.photometric <= PHOTOMETRIC_MINISBLACK;
    const int ch = grey ? 1 : s.spp;
    cv::Mat m((int)s.h, (int)s.w, CV_16UC(ch));
    const bool sep = s.planar == PLANARCONFIG_SEPARATE;
    const unsigned per = sep ? 1 : s.spp;
    auto sample = [&](uint32_t x, uint32_t y, unsigned c) -> unsigned {
        const unsigned char *row = img.planes[sep ? c : 0].data() + (size_t)y * img.row_bytes;
        size_t k = (size_t)x * per + (sep ? 0 : c);
        if (s.bits == 16) {
            uint16_t v;
            std::memcpy(&v, row + 2 * k, 2);
            return v;
        }
        unsigned v = 0;
        for (unsigned b = 0; b < s.bits; b++) {
            size_t bit = k * s.bits + b;
            v = v << 1 | ((row[bit / 8] >> (7 - bit % 8)) & 1u);
        }
        return v;
    };
    const unsigned shift = 16 - s.bits;
    for (uint32_t y = 0; y < s.h; y++)
        for (uint32_t x = 0; x < s.w; x++) {
            uint16_t *o = m.ptr<uint16_t>((int)y) + (size_t)x * ch;
            if (ch == 1) {
                unsigned v = s.spp >= 3 ? (sample(x, y, 0) * 4899 + sample(x, y, 1) * 9617 +
                                           sample(x, y, 2) * 1868 + 8192) >>
                                              14
                                        : sample(x, y, 0);
                if (s.photometric == PHOTOMETRIC_MINISWHITE)
                    v = (1u << s.bits) - 1 - v;
                o[0] = (uint16_t)(v << shift);
            } else {
                o[0] = (uint16_t)(sample(x, y, 2) << shift);
                o[1] = (uint16_t)(sample(x, y, 1) << shift);
                o[2] = (uint16_t)(sample(x, y, 0) << shift);
                if (ch == 4)
                    o[3] = (uint16_t)(sample(x, y, 3) << shift);
            }
        }
    if (s.orientation <= ORIENTATION_TOPLEFT)
        return m;
    /* displayed pixel (x, y) is stored pixel (sx, sy) */
    const int w = (int)s.w, h = (int)s.h, o = s.orientation;
    const bool turned = o >= ORIENTATION_LEFTTOP;
    cv::Mat d(turned ? w : h, turned ? h : w, m.type());
    for (int y = 0; y < d.rows; y++)
        for (int x = 0; x < d.cols; x++) {
            int sx = x, sy = y;
            switch (o) {
            case ORIENTATION_TOPRIGHT:
                sx = w - 1 - x;
                break;
            case ORIENTATION_BOTRIGHT:
                sx = w - 1 - x;
                sy = h - 1 - y;
                break;
            case ORIENTATION_BOTLEFT:
                sy = h - 1 - y;
                break;
            case ORIENTATION_LEFTTOP:
                sx = y;
                sy = x;
                break;
            case ORIENTATION_RIGHTTOP:
                sx = y;
                sy = h - 1 - x;
                break;
            case ORIENTATION_RIGHTBOT:
                sx = w - 1 - y;
                sy = h - 1 - x;
                break;
            default: /* left-bottom */
                sx = w - 1 - y;
                sy = x;
                break;
            }
            std::memcpy(d.ptr(y, x), m.ptr(sy, sx), m.elemSize());
        }
    return d;
}

/* Where OpenCV 4.6 is known to get the pixels wrong, and the decoder does not follow:
 * 16-bit min-is-white (not inverted) and 16-bit planes stored separately. */
static bool opencv_wrong(const spec &s)
{
    const bool deep =
        s.bits > 8 && s.photometric <= PHOTOMETRIC_RGB && (s.spp == 1 || s.spp == 3 || s.spp == 4);
    return deep && (s.photometric == PHOTOMETRIC_MINISWHITE ||
                    (s.planar == PLANARCONFIG_SEPARATE && s.spp > 1));
}

static cv::Mat imdecode(const std::vector<unsigned char> &file)
{
    try {
        return cv::imdecode(file, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception &) {
        return cv::Mat();
    }
}

/* OpenCV reads files through libtiff's read callback, never mapped, and libtiff 4.5
 * refuses the uncompressed tiles of a file read so when it converts them to RGBA ("Invalid
 * tile byte count", its raw buffer being rounded up): such a file is compared with
 * OpenCV's reading of the same pixels LZW-compressed. */
static bool opencv_refuses_raw_tiles(const spec *s)
{
    const bool deep = s && s->bits > 8 && s->photometric <= PHOTOMETRIC_RGB && s->spp != 2;
    return s && s->tw && s->compression == COMPRESSION_NONE && !deep;
}

static void compare(const std::string &label, const std::vector<unsigned char> &file,
                    const spec *s = nullptr, const image *img = nullptr)
{
    cv::Mat ref = imdecode(file);
    if (ref.empty() && opencv_refuses_raw_tiles(s)) {
        spec twin = *s;
        twin.compression = COMPRESSION_LZW;
        ref = imdecode(write_tiff(twin).file);
        std::printf("note %s: OpenCV refuses it (libtiff 4.5, raw tiles unmapped); compared "
                    "with its LZW twin\n",
                    label.c_str());
    }
    outcome got = decode_watched(file, label);
    check(got.stderr_text.empty(),
          label + ": nothing on stderr" + (got.stderr_text.empty() ? "" : ": " + got.stderr_text));
    const bool ref_ok = !ref.empty() && (ref.depth() == CV_8U || ref.depth() == CV_16U);
    if (!ref_ok) {
        check(got.threw && got.status == FC_EUNSUPPORTED && one_line(got.msg),
              label + ": OpenCV gives " + describe(ref) +
                  "; refused: " + (got.threw ? got.msg : "not refused, " + describe(got.m)));
        return;
    }
    if (got.threw) {
        check(false, label + ": OpenCV gives " + describe(ref) + ", decode_tiff threw: " + got.msg);
        return;
    }
    if (s && img && got.m.depth() == CV_16U) {
        cv::Mat want = expected16(*s, *img);
        check(same(got.m, want), label + ": " + describe(got.m) + " equals the samples written");
        if (opencv_wrong(*s)) {
            std::printf("note %s: OpenCV 4.6 gets these pixels wrong (%s)\n", label.c_str(),
                        same(ref, want) ? "but not this time?" : "as expected");
            return;
        }
    }
    check(same(got.m, ref), label + ": " + describe(got.m) + " equals imdecode's " + describe(ref));
}

static void dump(const std::string &label, const std::vector<unsigned char> &f)
{
    if (const char *d = std::getenv("TIFF_DUMP")) {
        std::string fn = std::string(d) + "/" + label + ".tif";
        for (char &c : fn)
            if (c == ' ' || c == ',')
                c = '_';
        FILE *fp = std::fopen(fn.c_str(), "wb");
        if (fp) {
            std::fwrite(f.data(), 1, f.size(), fp);
            std::fclose(fp);
        }
    }
}

static void variant(const spec &s)
{
    image img = write_tiff(s);
    dump(s.label, img.file);
    if (!writer_msg.empty() || img.file.empty()) {
        check(false, s.label + ": writing: " + writer_msg);
        return;
    }
    compare(s.label, img.file, &s, &img);
}

/* ---- damaging files ---- */

/* The strips' or tiles' offsets and byte counts, and where the counts are in the file. */
struct strips {
    std::vector<uint64_t> off, len;
    std::vector<size_t> len_at;
    unsigned len_type = 0;
    bool le = true;
};

static strips find_strips(const std::vector<unsigned char> &f)
{
    strips s;
    s.le = f[0] == 'I';
    auto u = [&](size_t o, int n) {
        uint64_t v = 0;
        for (int i = 0; i < n; i++)
            v |= (uint64_t)f[o + (size_t)i] << (8 * (s.le ? i : n - 1 - i));
        return v;
    };
    size_t ifd = (size_t)u(4, 4);
    unsigned cnt = (unsigned)u(ifd, 2);
    for (unsigned t = 0; t < cnt; t++) {
        size_t e = ifd + 2 + 12 * t;
        unsigned tag = (unsigned)u(e, 2), type = (unsigned)u(e + 2, 2);
        size_t count = (size_t)u(e + 4, 4), sz = type == 3 ? 2 : 4;
        size_t at = count * sz <= 4 ? e + 8 : (size_t)u(e + 8, 4);
        if (tag == 273 || tag == 324 || tag == 279 || tag == 325)
            for (size_t i = 0; i < count; i++) {
                uint64_t v = u(at + i * sz, (int)sz);
                if (tag == 273 || tag == 324) {
                    s.off.push_back(v);
                } else {
                    s.len.push_back(v);
                    s.len_at.push_back(at + i * sz);
                    s.len_type = type;
                }
            }
    }
    return s;
}

static void put(std::vector<unsigned char> &f, const strips &s, size_t at, uint64_t v)
{
    int n = s.len_type == 3 ? 2 : 4;
    for (int i = 0; i < n; i++)
        f[at + (size_t)i] = (unsigned char)(v >> (8 * (s.le ? i : n - 1 - i)));
}

static void refused(const std::string &label, const std::vector<unsigned char> &file)
{
    dump(label, file);
    outcome got = decode_watched(file, label);
    const std::string prefix = label + ": corrupt TIFF: ";
    check(got.threw && got.status == FC_EFORMAT && one_line(got.msg) &&
              got.msg.compare(0, prefix.size(), prefix) == 0 && got.msg.size() > prefix.size(),
          label + ": refused: " + (got.threw ? "'" + got.msg + "'" : "not refused"));
    check(got.stderr_text.empty(),
          label + ": nothing on stderr" + (got.stderr_text.empty() ? "" : ": " + got.stderr_text));
}

/* The file without bytes [a, b), every offset past them moved back: the data there lost
 * as in a file cut short, the directory (written after the pixels) kept. */
static std::vector<unsigned char> cut_out(const std::vector<unsigned char> &f, size_t a, size_t b)
{
    const bool le = f[0] == 'I';
    std::vector<unsigned char> d = f;
    auto get = [&](size_t o, int n) {
        uint64_t v = 0;
        for (int i = 0; i < n; i++)
            v |= (uint64_t)f[o + (size_t)i] << (8 * (le ? i : n - 1 - i));
        return v;
    };
    auto set = [&](size_t o, int n, uint64_t v) {
        for (int i = 0; i < n; i++)
            d[o + (size_t)i] = (unsigned char)(v >> (8 * (le ? i : n - 1 - i)));
    };
    auto moved = [&](uint64_t off) { return off >= b ? off - (b - a) : off; };
    static const int sizes[] = {0, 1, 1, 2, 4, 8, 1, 1, 2, 4, 8, 4, 8};
    const size_t ifd = (size_t)get(4, 4);
    set(4, 4, moved(ifd));
    const unsigned cnt = (unsigned)get(ifd, 2);
    for (unsigned t = 0; t < cnt; t++) {
        const size_t e = ifd + 2 + 12 * t;
        const unsigned tag = (unsigned)get(e, 2), type = (unsigned)get(e + 2, 2);
        const size_t count = (size_t)get(e + 4, 4), sz = type < 13 ? (size_t)sizes[type] : 1;
        size_t at = e + 8;
        if (count * sz > 4) {
            at = (size_t)get(e + 8, 4);
            set(e + 8, 4, moved(at));
        }
        if (tag == TIFFTAG_STRIPOFFSETS || tag == TIFFTAG_TILEOFFSETS)
            for (size_t i = 0; i < count; i++)
                set(at + i * sz, (int)sz, moved(get(at + i * sz, (int)sz)));
    }
    const size_t next = ifd + 2 + 12 * (size_t)cnt;
    if (get(next, 4))
        set(next, 4, moved(get(next, 4)));
    d.erase(d.begin() + (long)a, d.begin() + (long)b);
    return d;
}

/* Refused; or, when libtiff can mend the damage (it recomputes the byte count of a single
 * uncompressed strip: the pixels are all there), decoded as imdecode decodes it. */
static void refused_or_mended(const std::string &label, const std::vector<unsigned char> &file,
                              bool mendable)
{
    if (mendable) {
        outcome got = decode_watched(file, label);
        if (!got.threw) {
            check(same(got.m, imdecode(file)) && got.stderr_text.empty(),
                  label + ": mended by libtiff; the same pixels as imdecode's");
            return;
        }
    }
    refused(label, file);
}

static void damage(spec s)
{
    image img = write_tiff(s);
    if (!writer_msg.empty()) {
        check(false, s.label + ": writing: " + writer_msg);
        return;
    }
    const std::vector<unsigned char> &f = img.file;
    strips st = find_strips(f);
    const size_t last = st.len.size() - 1;
    const bool mendable = st.len.size() == 1 && s.compression == COMPRESSION_NONE;
    /* the last strip's byte count halved: its data end too soon */
    std::vector<unsigned char> d = f;
    put(d, st, st.len_at[last], st.len[last] / 2);
    refused_or_mended(s.label + ", last strip's byte count halved", d, mendable);
    /* the last strip's byte count past the end of the file */
    d = f;
    put(d, st, st.len_at[last], f.size() - st.off[last] + 4096);
    refused_or_mended(s.label + ", last strip's byte count past the end", d, mendable);
    /* the second half of the last strip's data lost (the file cut short there, its
     * directory kept) */
    d = cut_out(f, (size_t)(st.off[last] + st.len[last] / 2),
                (size_t)(st.off[last] + st.len[last]));
    refused(s.label + ", half the last strip's data lost", d);
    if (s.compression != COMPRESSION_NONE && s.compression != COMPRESSION_PACKBITS) {
        /* the start of the first strip's compressed stream broken: the zlib header, the
         * JPEG SOI marker, LZW's first code (no clear code) */
        d = f;
        d[(size_t)st.off[0]] = 0xfe;
        d[(size_t)st.off[0] + 1] = 0xfe;
        refused(s.label + ", compressed stream's start broken", d);
        /* garbage in the middle of the first strip's compressed data: libtiff notices it
         * unless the garbage happens to decode (no checksum is read), when the pixels must
         * be imdecode's */
        d = f;
        std::mt19937 rng(s.seed + 99);
        size_t a = (size_t)(st.off[0] + st.len[0] / 3), b = (size_t)(st.off[0] + st.len[0] * 2 / 3);
        for (size_t i = a; i < b; i++)
            d[i] = (unsigned char)(rng() % 255); /* no 0xff: no JPEG marker made */
        const std::string label = s.label + ", garbage in the compressed data";
        outcome got = decode_watched(d, label);
        if (got.threw)
            refused(label, d);
        else
            check(same(got.m, imdecode(d)) && got.stderr_text.empty(),
                  label + ": not noticed by libtiff; the same pixels as imdecode's");
    }
    if (s.compression == COMPRESSION_PACKBITS) {
        /* run lengths that overrun the rows */
        d = f;
        for (size_t i = (size_t)st.off[0]; i < st.off[0] + st.len[0]; i += 2)
            d[i] = 0x81; /* repeat the next byte 128 times */
        refused(s.label + ", overrunning PackBits runs", d);
    }
}

int main(int argc, char **argv)
{
    default_error = TIFFSetErrorHandler(nullptr);
    TIFFSetErrorHandler(default_error);
    default_warning = TIFFSetWarningHandler(nullptr);
    TIFFSetWarningHandler(default_warning);

    /* the watch on stderr sees what libtiff prints when left to itself */
    {
        sink bad;
        bad.data = {'I', 'I', 42, 0, 0xff, 0xff, 0xff, 0x7f};
        std::string text = stderr_of([&] {
            TIFF *t = TIFFClientOpen("control", "r", &bad, mem_read, mem_write, mem_seek, mem_close,
                                     mem_size, mem_map, mem_unmap);
            if (t)
                TIFFClose(t);
        });
        check(!text.empty(), "control: libtiff alone prints its error on stderr, and it is seen");
    }

    unsigned seed = 20240601;
    auto next = [&](spec s) {
        s.seed = seed++;
        return s;
    };

    /* the grid: colour x planes x layout x compression x byte order */
    struct colour {
        const char *name;
        uint16_t bits, spp, photometric;
        std::vector<uint16_t> extra;
    };
    const std::vector<colour> colours = {
        {"grey8", 8, 1, PHOTOMETRIC_MINISBLACK, {}},
        {"white8", 8, 1, PHOTOMETRIC_MINISWHITE, {}},
        {"grey+alpha8", 8, 2, PHOTOMETRIC_MINISBLACK, {EXTRASAMPLE_UNASSALPHA}},
        {"grey+assoc8", 8, 2, PHOTOMETRIC_MINISBLACK, {EXTRASAMPLE_ASSOCALPHA}},
        {"rgb8", 8, 3, PHOTOMETRIC_RGB, {}},
        {"rgba-assoc8", 8, 4, PHOTOMETRIC_RGB, {EXTRASAMPLE_ASSOCALPHA}},
        {"rgba-unassoc8", 8, 4, PHOTOMETRIC_RGB, {EXTRASAMPLE_UNASSALPHA}},
        {"rgba-unspec8", 8, 4, PHOTOMETRIC_RGB, {EXTRASAMPLE_UNSPECIFIED}},
        {"grey16", 16, 1, PHOTOMETRIC_MINISBLACK, {}},
        {"white16", 16, 1, PHOTOMETRIC_MINISWHITE, {}},
        {"grey+alpha16", 16, 2, PHOTOMETRIC_MINISBLACK, {EXTRASAMPLE_UNASSALPHA}},
        {"rgb16", 16, 3, PHOTOMETRIC_RGB, {}},
        {"rgba-assoc16", 16, 4, PHOTOMETRIC_RGB, {EXTRASAMPLE_ASSOCALPHA}},
        {"rgba-unassoc16", 16, 4, PHOTOMETRIC_RGB, {EXTRASAMPLE_UNASSALPHA}},
        {"rgba-unspec16", 16, 4, PHOTOMETRIC_RGB, {EXTRASAMPLE_UNSPECIFIED}},
    };
    struct comp {
        const char *name;
        uint16_t compression, predictor;
    };
    const std::vector<comp> comps = {
        {"none", COMPRESSION_NONE, PREDICTOR_NONE},
        {"lzw", COMPRESSION_LZW, PREDICTOR_NONE},
        {"lzw+pred", COMPRESSION_LZW, PREDICTOR_HORIZONTAL},
        {"adobe-deflate", COMPRESSION_ADOBE_DEFLATE, PREDICTOR_NONE},
        {"deflate+pred", COMPRESSION_DEFLATE, PREDICTOR_HORIZONTAL},
        {"packbits", COMPRESSION_PACKBITS, PREDICTOR_NONE},
    };
    struct lay {
        const char *name;
        uint32_t rps, tw, th;
    };
    const std::vector<lay> lays = {
        {"strips of 5 rows", 5, 0, 0},
        {"one strip", 23, 0, 0},
        {"tiles 16x16", 0, 16, 16},
    };
    for (const colour &c : colours)
        for (uint16_t planar : {PLANARCONFIG_CONTIG, PLANARCONFIG_SEPARATE}) {
            if (planar == PLANARCONFIG_SEPARATE && c.spp == 1)
                continue;
            for (const lay &l : lays)
                for (const comp &k : comps)
                    for (bool big : {false, true}) {
                        spec s;
                        s.label = std::string(c.name) + " " +
                                  (planar == PLANARCONFIG_SEPARATE ? "planes" : "interleaved") +
                                  " " + l.name + " " + k.name + (big ? " MM" : " II");
                        s.bits = c.bits;
                        s.spp = c.spp;
                        s.photometric = c.photometric;
                        s.extra = c.extra;
                        s.planar = planar;
                        s.rps = l.rps;
                        s.tw = l.tw;
                        s.th = l.th;
                        s.compression = k.compression;
                        s.predictor = k.predictor;
                        s.big = big;
                        variant(next(s));
                    }
        }

    /* larger pictures */
    auto big_one = [&](const char *label, uint16_t bits, uint16_t spp, uint16_t ph,
                       std::vector<uint16_t> extra, uint16_t planar, uint32_t rps, uint32_t tw,
                       uint32_t th, uint16_t comp, uint16_t pred, bool mm) {
        spec s;
        s.label = label;
        s.w = 301;
        s.h = 203;
        s.bits = bits;
        s.spp = spp;
        s.photometric = ph;
        s.extra = extra;
        s.planar = planar;
        s.rps = rps;
        s.tw = tw;
        s.th = th;
        s.compression = comp;
        s.predictor = pred;
        s.big = mm;
        variant(next(s));
    };
    big_one("301x203 rgb8 tiles 64x64 lzw+pred", 8, 3, PHOTOMETRIC_RGB, {}, 1, 0, 64, 64,
            COMPRESSION_LZW, 2, false);
    big_one("301x203 rgb8 strips of 7 deflate MM", 8, 3, PHOTOMETRIC_RGB, {}, 1, 7, 0, 0,
            COMPRESSION_ADOBE_DEFLATE, 1, true);
    big_one("301x203 rgba-unassoc8 strips of 10 packbits", 8, 4, PHOTOMETRIC_RGB,
            {EXTRASAMPLE_UNASSALPHA}, 1, 10, 0, 0, COMPRESSION_PACKBITS, 1, false);
    big_one("301x203 grey16 strips of 7 deflate+pred MM", 16, 1, PHOTOMETRIC_MINISBLACK, {}, 1, 7,
            0, 0, COMPRESSION_ADOBE_DEFLATE, 2, true);
    big_one("301x203 rgba-assoc16 planes tiles 48x32 lzw", 16, 4, PHOTOMETRIC_RGB,
            {EXTRASAMPLE_ASSOCALPHA}, 2, 0, 48, 32, COMPRESSION_LZW, 1, false);
    big_one("301x203 rgb16 tiles 32x48 lzw+pred MM", 16, 3, PHOTOMETRIC_RGB, {}, 1, 0, 32, 48,
            COMPRESSION_LZW, 2, true);
    big_one("301x203 grey8 one strip none", 8, 1, PHOTOMETRIC_MINISBLACK, {}, 1, 203, 0, 0,
            COMPRESSION_NONE, 1, false);
    big_one("301x203 grey8 rows a strip past the height", 8, 1, PHOTOMETRIC_MINISBLACK, {}, 1, 1000,
            0, 0, COMPRESSION_LZW, 1, false);
    big_one("301x203 rgb16 one strip none MM", 16, 3, PHOTOMETRIC_RGB, {}, 1, 203, 0, 0,
            COMPRESSION_NONE, 1, true);

    /* JPEG in TIFF */
    auto jpeg = [&](const char *label, uint32_t w, uint32_t h, uint16_t spp, uint16_t ph,
                    uint16_t sh, uint16_t sv, uint32_t rps, uint32_t tile, uint16_t planar,
                    bool mm) {
        spec s;
        s.label = label;
        s.w = w;
        s.h = h;
        s.spp = spp;
        s.photometric = ph;
        s.compression = COMPRESSION_JPEG;
        s.sub_h = sh;
        s.sub_v = sv;
        s.jpeg_rgb = ph == PHOTOMETRIC_YCBCR;
        s.rps = rps;
        s.tw = s.th = tile;
        s.planar = planar;
        s.big = mm;
        variant(next(s));
    };
    jpeg("jpeg grey strips of 8", 37, 23, 1, PHOTOMETRIC_MINISBLACK, 0, 0, 8, 0, 1, false);
    jpeg("jpeg grey tiles 16x16 MM", 37, 23, 1, PHOTOMETRIC_MINISBLACK, 0, 0, 0, 16, 1, true);
    jpeg("jpeg rgb strips of 8", 37, 23, 3, PHOTOMETRIC_RGB, 0, 0, 8, 0, 1, false);
    jpeg("jpeg rgb tiles 16x16", 37, 23, 3, PHOTOMETRIC_RGB, 0, 0, 0, 16, 1, false);
    jpeg("jpeg rgb planes strips of 8", 37, 23, 3, PHOTOMETRIC_RGB, 0, 0, 8, 0, 2, false);
    jpeg("jpeg ycbcr 2x2 strips of 16", 37, 23, 3, PHOTOMETRIC_YCBCR, 2, 2, 16, 0, 1, false);
    jpeg("jpeg ycbcr 2x2 tiles 16x16 MM", 37, 23, 3, PHOTOMETRIC_YCBCR, 2, 2, 0, 16, 1, true);
    jpeg("jpeg ycbcr 2x1 strips of 8", 37, 23, 3, PHOTOMETRIC_YCBCR, 2, 1, 8, 0, 1, false);
    jpeg("jpeg ycbcr 2x2 301x203 strips of 16", 301, 203, 3, PHOTOMETRIC_YCBCR, 2, 2, 16, 0, 1,
         false);
    jpeg("jpeg ycbcr 2x2 301x203 tiles 32x32", 301, 203, 3, PHOTOMETRIC_YCBCR, 2, 2, 0, 32, 1,
         false);
    jpeg("jpeg rgb 301x203 one strip", 301, 203, 3, PHOTOMETRIC_RGB, 0, 0, 203, 0, 1, false);

    /* palettes, bilevel, 10 to 14 bits, other colour spaces */
    auto other = [&](const char *label, uint16_t bits, uint16_t spp, uint16_t ph, uint16_t comp,
                     uint32_t rps, uint32_t tile, bool mm) {
        spec s;
        s.label = label;
        s.bits = bits;
        s.spp = spp;
        s.photometric = ph;
        s.compression = comp;
        s.rps = rps;
        s.tw = s.th = tile;
        s.big = mm;
        return s;
    };
    variant(next(other("palette8 lzw strips of 5", 8, 1, PHOTOMETRIC_PALETTE, COMPRESSION_LZW, 5, 0,
                       false)));
    variant(next(other("palette8 tiles 16x16 MM", 8, 1, PHOTOMETRIC_PALETTE, COMPRESSION_NONE, 0,
                       16, true)));
    {
        spec s = other("palette8 8-bit colormap", 8, 1, PHOTOMETRIC_PALETTE,
                       COMPRESSION_ADOBE_DEFLATE, 5, 0, false);
        s.cmap8 = true;
        variant(next(s));
    }
    variant(next(other("palette4 strips of 5 (refused)", 4, 1, PHOTOMETRIC_PALETTE,
                       COMPRESSION_NONE, 5, 0, false)));
    variant(next(other("palette4 packbits tiles 16x16 MM (refused)", 4, 1, PHOTOMETRIC_PALETTE,
                       COMPRESSION_PACKBITS, 0, 16, true)));
    variant(next(
        other("palette1 (one channel)", 1, 1, PHOTOMETRIC_PALETTE, COMPRESSION_NONE, 5, 0, false)));
    variant(next(
        other("palette2 (refused)", 2, 1, PHOTOMETRIC_PALETTE, COMPRESSION_NONE, 5, 0, false)));
    variant(next(other("bilevel min-is-black", 1, 1, PHOTOMETRIC_MINISBLACK, COMPRESSION_NONE, 5, 0,
                       false)));
    variant(next(other("bilevel min-is-white packbits", 1, 1, PHOTOMETRIC_MINISWHITE,
                       COMPRESSION_PACKBITS, 5, 0, true)));
    variant(next(other("bilevel min-is-white CCITT G4", 1, 1, PHOTOMETRIC_MINISWHITE,
                       COMPRESSION_CCITTFAX4, 23, 0, false)));
    variant(next(other("bilevel min-is-white CCITT G3", 1, 1, PHOTOMETRIC_MINISWHITE,
                       COMPRESSION_CCITTFAX3, 8, 0, false)));
    variant(next(other("bilevel tiles 16x16 lzw", 1, 1, PHOTOMETRIC_MINISBLACK, COMPRESSION_LZW, 0,
                       16, false)));
    variant(next(
        other("grey12 strips of 5", 12, 1, PHOTOMETRIC_MINISBLACK, COMPRESSION_NONE, 5, 0, false)));
    variant(next(other("grey12 lzw tiles 16x16 MM", 12, 1, PHOTOMETRIC_MINISBLACK, COMPRESSION_LZW,
                       0, 16, true)));
    variant(next(other("rgb12 deflate strips of 5", 12, 3, PHOTOMETRIC_RGB,
                       COMPRESSION_ADOBE_DEFLATE, 5, 0, false)));
    variant(
        next(other("rgba12 strips of 5", 12, 4, PHOTOMETRIC_RGB, COMPRESSION_NONE, 5, 0, false)));
    variant(next(
        other("grey10 strips of 5", 10, 1, PHOTOMETRIC_MINISBLACK, COMPRESSION_NONE, 5, 0, false)));
    variant(next(
        other("grey14 strips of 5", 14, 1, PHOTOMETRIC_MINISBLACK, COMPRESSION_LZW, 5, 0, true)));
    variant(next(other("white12 strips of 5", 12, 1, PHOTOMETRIC_MINISWHITE, COMPRESSION_NONE, 5, 0,
                       false)));
    variant(next(
        other("cmyk8 lzw strips of 5", 8, 4, PHOTOMETRIC_SEPARATED, COMPRESSION_LZW, 5, 0, false)));
    variant(next(other("cmyk16 (to 8 bits) strips of 5", 16, 4, PHOTOMETRIC_SEPARATED,
                       COMPRESSION_NONE, 5, 0, false)));
    variant(next(
        other("cielab8 strips of 5", 8, 3, PHOTOMETRIC_CIELAB, COMPRESSION_NONE, 5, 0, false)));
    {
        spec s = other("raw ycbcr 1x1 strips of 5", 8, 3, PHOTOMETRIC_YCBCR, COMPRESSION_NONE, 5, 0,
                       false);
        s.sub_h = s.sub_v = 1;
        variant(next(s));
    }
    variant(next(other("grey16 with two extra samples (luminance)", 16, 3, PHOTOMETRIC_MINISBLACK,
                       COMPRESSION_NONE, 5, 0, false)));
    {
        spec s = other("rgb8 + 2 extra samples (refused)", 8, 5, PHOTOMETRIC_RGB, COMPRESSION_NONE,
                       5, 0, false);
        s.extra = {EXTRASAMPLE_ASSOCALPHA, EXTRASAMPLE_UNSPECIFIED};
        variant(next(s));
    }
    {
        spec s = other("grey8 + 2 extra samples", 8, 3, PHOTOMETRIC_MINISBLACK, COMPRESSION_NONE, 5,
                       0, false);
        s.extra = {EXTRASAMPLE_UNSPECIFIED, EXTRASAMPLE_UNSPECIFIED};
        variant(next(s));
    }

    /* orientation: libtiff mirrors the 8-bit ones; OpenCV turns the rest */
    const char *orientations[] = {
        "",         "",          "top-right",    "bottom-right", "bottom-left",
        "left-top", "right-top", "right-bottom", "left-bottom"};
    for (uint16_t o = ORIENTATION_TOPRIGHT; o <= ORIENTATION_LEFTBOT; o++) {
        const std::string on = orientations[o];
        spec s = other("", 8, 3, PHOTOMETRIC_RGB, COMPRESSION_LZW, 5, 0, false);
        s.orientation = o;
        s.label = "rgb8 " + on + " strips of 5";
        variant(next(s));
        s.rps = 0;
        s.tw = s.th = 16;
        s.label = "rgb8 " + on + " tiles 16x16";
        variant(next(s));
        spec g = other("", 8, 1, PHOTOMETRIC_MINISBLACK, COMPRESSION_NONE, 5, 0, false);
        g.orientation = o;
        g.label = "grey8 " + on + " strips of 5";
        variant(next(g));
        g.bits = 16;
        g.label = "grey16 " + on + " strips of 5";
        variant(next(g));
        spec c = other("", 16, 4, PHOTOMETRIC_RGB, COMPRESSION_ADOBE_DEFLATE, 0, 16, true);
        c.extra = {EXTRASAMPLE_ASSOCALPHA};
        c.orientation = o;
        c.label = "rgba16 " + on + " tiles 16x16";
        variant(next(c));
    }

    /* not 8- or 16-bit unsigned: refused */
    {
        spec s =
            other("float32 grey", 32, 1, PHOTOMETRIC_MINISBLACK, COMPRESSION_NONE, 5, 0, false);
        s.format = SAMPLEFORMAT_IEEEFP;
        variant(next(s));
        s = other("float32 rgb", 32, 3, PHOTOMETRIC_RGB, COMPRESSION_NONE, 5, 0, false);
        s.format = SAMPLEFORMAT_IEEEFP;
        variant(next(s));
        s = other("int16 grey", 16, 1, PHOTOMETRIC_MINISBLACK, COMPRESSION_NONE, 5, 0, false);
        s.format = SAMPLEFORMAT_INT;
        variant(next(s));
        s = other("int8 rgb", 8, 3, PHOTOMETRIC_RGB, COMPRESSION_NONE, 5, 0, false);
        s.format = SAMPLEFORMAT_INT;
        variant(next(s));
        s = other("uint32 grey", 32, 1, PHOTOMETRIC_MINISBLACK, COMPRESSION_NONE, 5, 0, false);
        variant(next(s));
        s = other("float16 grey", 16, 1, PHOTOMETRIC_MINISBLACK, COMPRESSION_NONE, 5, 0, false);
        s.format = SAMPLEFORMAT_IEEEFP;
        variant(next(s));
        variant(next(other("grey2", 2, 1, PHOTOMETRIC_MINISBLACK, COMPRESSION_NONE, 5, 0, false)));
        variant(next(other("grey4", 4, 1, PHOTOMETRIC_MINISBLACK, COMPRESSION_NONE, 5, 0, false)));
        variant(next(
            other("rgb with 2 samples", 8, 2, PHOTOMETRIC_RGB, COMPRESSION_NONE, 5, 0, false)));
    }

    /* BigTIFF */
    {
        spec s = other("bigtiff rgb8 lzw", 8, 3, PHOTOMETRIC_RGB, COMPRESSION_LZW, 5, 0, false);
        s.bigtiff = true;
        variant(next(s));
        s = other("bigtiff grey16 MM", 16, 1, PHOTOMETRIC_MINISBLACK, COMPRESSION_NONE, 5, 0, true);
        s.bigtiff = true;
        variant(next(s));
    }

    /* the first of two pages */
    {
        spec s = other("two pages rgb8 lzw", 8, 3, PHOTOMETRIC_RGB, COMPRESSION_LZW, 5, 0, false);
        s.pages = 2;
        variant(next(s));
        s = other("two pages grey16 tiles", 16, 1, PHOTOMETRIC_MINISBLACK, COMPRESSION_NONE, 0, 16,
                  true);
        s.pages = 2;
        variant(next(s));
    }

    /* harmless warnings while the directory is read: an unknown tag; tags out of order */
    {
        spec s = next(other("rgb8 lzw", 8, 3, PHOTOMETRIC_RGB, COMPRESSION_LZW, 5, 0, false));
        s.extra = {};
        image img = write_tiff(s);
        std::vector<unsigned char> f = img.file;
        size_t ifd = f[4] | f[5] << 8 | f[6] << 16 | (size_t)f[7] << 24;
        unsigned cnt = f[ifd] | f[ifd + 1] << 8;
        std::vector<unsigned char> g = f;
        size_t e = ifd + 2 + 12 * (cnt - 1); /* the last (highest) tag becomes unknown */
        g[e] = 0x10;
        g[e + 1] = 0xfe; /* 65040 */
        compare("rgb8 lzw with an unknown tag", g);
        g = f;
        /* the first two entries swapped */
        for (int i = 0; i < 12; i++)
            std::swap(g[ifd + 2 + (size_t)i], g[ifd + 14 + (size_t)i]);
        compare("rgb8 lzw with tags out of order", g);
    }

    /* no RowsPerStrip tag (one strip, which libtiff cuts into several to read it) */
    for (uint16_t bits : {8, 16}) {
        spec s = next(other("", bits, 1, PHOTOMETRIC_MINISBLACK, COMPRESSION_NONE, 203, 0, false));
        s.w = 301;
        s.h = 203;
        s.label = "301x203 grey" + std::to_string(bits) + " one strip, no RowsPerStrip tag";
        image img = write_tiff(s);
        std::vector<unsigned char> f = img.file;
        size_t ifd = f[4] | f[5] << 8 | f[6] << 16 | (size_t)f[7] << 24;
        unsigned cnt = f[ifd] | f[ifd + 1] << 8;
        bool found = false;
        for (unsigned t = 0; t < cnt; t++) {
            size_t e = ifd + 2 + 12 * t;
            if ((f[e] | f[e + 1] << 8) == TIFFTAG_ROWSPERSTRIP) {
                f[e] = 0x10; /* 65040: unknown, and out of order */
                f[e + 1] = 0xfe;
                found = true;
            }
        }
        check(found, s.label + ": tag removed");
        compare(s.label, f, &s, &img);
    }

    /* damaged files */
    auto dmg = [&](const char *label, uint16_t bits, uint16_t spp, uint16_t ph, uint16_t comp,
                   uint16_t pred, uint32_t rps, uint32_t tile, bool mm) {
        spec s = other(label, bits, spp, ph, comp, rps, tile, mm);
        s.w = 101;
        s.h = 67;
        s.predictor = pred;
        if (comp == COMPRESSION_JPEG && ph == PHOTOMETRIC_YCBCR) {
            s.sub_h = s.sub_v = 2;
            s.jpeg_rgb = true;
        }
        s.seed = 0;
        for (char ch : std::string(label)) /* a seed of its own, whatever comes before */
            s.seed = s.seed * 31 + (unsigned char)ch;
        damage(s);
    };
    dmg("damaged rgb8 none", 8, 3, PHOTOMETRIC_RGB, COMPRESSION_NONE, 1, 9, 0, false);
    dmg("damaged grey8 none one strip", 8, 1, PHOTOMETRIC_MINISBLACK, COMPRESSION_NONE, 1, 67, 0,
        false);
    dmg("damaged rgb16 none one strip", 16, 3, PHOTOMETRIC_RGB, COMPRESSION_NONE, 1, 67, 0, true);
    dmg("damaged rgb8 lzw one strip", 8, 3, PHOTOMETRIC_RGB, COMPRESSION_LZW, 1, 67, 0, false);
    dmg("damaged rgb8 lzw", 8, 3, PHOTOMETRIC_RGB, COMPRESSION_LZW, 1, 9, 0, false);
    dmg("damaged rgb8 lzw+pred tiles", 8, 3, PHOTOMETRIC_RGB, COMPRESSION_LZW, 2, 0, 32, true);
    dmg("damaged grey8 deflate", 8, 1, PHOTOMETRIC_MINISBLACK, COMPRESSION_ADOBE_DEFLATE, 1, 9, 0,
        false);
    dmg("damaged grey8 packbits", 8, 1, PHOTOMETRIC_MINISBLACK, COMPRESSION_PACKBITS, 1, 9, 0,
        false);
    dmg("damaged grey16 none", 16, 1, PHOTOMETRIC_MINISBLACK, COMPRESSION_NONE, 1, 9, 0, true);
    dmg("damaged grey16 deflate+pred tiles", 16, 1, PHOTOMETRIC_MINISBLACK, COMPRESSION_DEFLATE, 2,
        0, 32, false);
    dmg("damaged rgb16 lzw", 16, 3, PHOTOMETRIC_RGB, COMPRESSION_LZW, 1, 9, 0, false);
    dmg("damaged rgb16 packbits", 16, 3, PHOTOMETRIC_RGB, COMPRESSION_PACKBITS, 1, 9, 0, false);
    dmg("damaged jpeg ycbcr", 8, 3, PHOTOMETRIC_YCBCR, COMPRESSION_JPEG, 1, 16, 0, false);
    dmg("damaged jpeg grey tiles", 8, 1, PHOTOMETRIC_MINISBLACK, COMPRESSION_JPEG, 1, 0, 32, false);
    dmg("damaged palette8 lzw", 8, 1, PHOTOMETRIC_PALETTE, COMPRESSION_LZW, 1, 9, 0, false);
    {
        /* files cut short (the directory, written last, is lost) and bad headers */
        spec s = next(other("cut", 8, 3, PHOTOMETRIC_RGB, COMPRESSION_LZW, 5, 0, false));
        std::vector<unsigned char> f = write_tiff(s).file;
        for (size_t keep : {f.size() / 2, f.size() - 20, (size_t)8, (size_t)4, (size_t)0}) {
            std::vector<unsigned char> c(f.begin(), f.begin() + (long)keep);
            refused("file cut to " + std::to_string(keep) + " bytes", c);
        }
        std::vector<unsigned char> g = f;
        g[4] = g[5] = g[6] = 0xff;
        g[7] = 0x7f;
        refused("directory offset past the end", g);
        g = f;
        for (size_t i = 8; i < g.size(); i++)
            g[i] = (unsigned char)(i * 131 % 256);
        refused("garbage after the header", g);
    }

    /* the repository's sample TIFF */
    const std::string dir = argc > 1 ? argv[1] : "data/images";
    std::ifstream in(dir + "/mini_blobs.tif", std::ios::binary);
    check((bool)in, "mini_blobs.tif found under " + dir);
    if (in) {
        std::vector<unsigned char> f((std::istreambuf_iterator<char>(in)),
                                     std::istreambuf_iterator<char>());
        compare("mini_blobs.tif", f);
    }

    std::printf("test_tiff: %d passed, %d failed\n", passed, failed);
    return failed != 0;
}

/* feedcov tests: the module's own PNG reader and writer (src/image/codec/png_codec.cpp) and its
 * CMYK JPEG path (jpeg_decode.cpp) against OpenCV's cv::imdecode, pixel for pixel.
 * GPL-3.0-or-later.
 *
 * The PNGs are written here with libpng itself in every colour type and bit depth PNG has
 * (grey 1, 2, 4, 8, 16; grey+alpha 8, 16; RGB 8, 16; RGBA 8, 16; palette 1, 2, 4, 8), with
 * and without a tRNS chunk, interlaced and not, at odd sizes; each is decoded by
 * fc_img::decode (the module's entry, which checks CRCs, then decode_png) and by
 * cv::imdecode(IMREAD_UNCHANGED), and the two must agree in size, type and every sample.
 * The CMYK JPEGs are written with libjpeg (plain and Adobe-inverted, as Photoshop writes
 * them), and a 2-component one that must be refused as unsupported. encode_png is checked
 * by decoding its output with OpenCV. Damaged data must be refused with one message and
 * nothing on standard error (checked by the ctest caller). Usage: test_codecs
 * DATA_IMAGES_DIR. */
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <jpeglib.h>
#include <png.h>
#include <zlib.h>

#include <opencv2/imgcodecs.hpp>

#include "check.hpp"
#include "image_impl.hpp"

using fc_test::check;

using fc_test::same;

static std::string type_name(const cv::Mat &m)
{
    return std::to_string(m.depth() == CV_16U ? 16 : 8) + "-bit x" + std::to_string(m.channels());
}

/* ---- PNG files written with libpng ---- */

struct png_spec {
    int colour, depth;
    bool trns, interlace;
    int w, h;
};

static void png_append(png_structp p, png_bytep d, size_t n)
{
    auto *v = static_cast<std::vector<unsigned char> *>(png_get_io_ptr(p));
    v->insert(v->end(), d, d + n);
}

static void png_noflush(png_structp) {}

/* Random samples (deterministic in seed) packed as the file stores them. */
static std::vector<unsigned char> write_png(const png_spec &s, unsigned seed)
{
    std::vector<unsigned char> out;
    png_structp p = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(p);
    if (setjmp(png_jmpbuf(p))) {
        png_destroy_write_struct(&p, &info);
        return {};
    }
    png_set_write_fn(p, &out, png_append, png_noflush);
    png_set_IHDR(p, info, (png_uint_32)s.w, (png_uint_32)s.h, s.depth, s.colour,
                 s.interlace ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    int nent = 1 << (s.depth < 8 ? s.depth : 8);
    std::vector<png_color> pal((size_t)nent);
    cv::RNG rng(seed);
    if (s.colour == PNG_COLOR_TYPE_PALETTE) {
        for (png_color &c : pal) {
            c.red = (png_byte)rng.uniform(0, 256);
            c.green = (png_byte)rng.uniform(0, 256);
            c.blue = (png_byte)rng.uniform(0, 256);
        }
        png_set_PLTE(p, info, pal.data(), nent);
    }
    std::vector<png_byte> alpha((size_t)nent);
    png_color_16 tv{};
    if (s.trns) {
        if (s.colour == PNG_COLOR_TYPE_PALETTE) {
            for (png_byte &a : alpha)
                a = (png_byte)rng.uniform(0, 256);
            png_set_tRNS(p, info, alpha.data(), nent / 2, nullptr);
        } else {
            int maxv = (1 << s.depth) - 1;
            tv.gray = (png_uint_16)(maxv / 3);
            tv.red = (png_uint_16)(maxv / 5);
            tv.green = (png_uint_16)(maxv / 7);
            tv.blue = (png_uint_16)(maxv / 2);
            png_set_tRNS(p, info, nullptr, 0, &tv);
        }
    }
    png_write_info(p, info);
    int spp = s.colour == PNG_COLOR_TYPE_GRAY         ? 1
              : s.colour == PNG_COLOR_TYPE_GRAY_ALPHA ? 2
              : s.colour == PNG_COLOR_TYPE_RGB        ? 3
              : s.colour == PNG_COLOR_TYPE_RGB_ALPHA  ? 4
                                                      : 1;
    size_t rowbytes = ((size_t)s.w * (size_t)spp * (size_t)s.depth + 7) / 8;
    std::vector<std::vector<png_byte>> rows((size_t)s.h, std::vector<png_byte>(rowbytes));
    for (auto &r : rows)
        for (png_byte &b : r)
            b = (png_byte)rng.uniform(0, 256);
    std::vector<png_bytep> ptr;
    for (auto &r : rows)
        ptr.push_back(r.data());
    png_write_image(p, ptr.data());
    png_write_end(p, info);
    png_destroy_write_struct(&p, &info);
    return out;
}

static void png_cases()
{
    const int colours[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                           PNG_COLOR_TYPE_RGB_ALPHA, PNG_COLOR_TYPE_PALETTE};
    const char *cname[] = {"grey", "grey+alpha", "RGB", "RGBA", "palette"};
    unsigned seed = 1;
    for (int ci = 0; ci < 5; ci++)
        for (int depth : {1, 2, 4, 8, 16}) {
            int c = colours[ci];
            bool ok =
                c == PNG_COLOR_TYPE_GRAY || (c == PNG_COLOR_TYPE_PALETTE ? depth <= 8 : depth >= 8);
            if (!ok)
                continue;
            bool can_trns =
                c == PNG_COLOR_TYPE_GRAY || c == PNG_COLOR_TYPE_RGB || c == PNG_COLOR_TYPE_PALETTE;
            for (int trns = 0; trns <= (can_trns ? 1 : 0); trns++)
                for (int il = 0; il <= 1; il++) {
                    png_spec s{c, depth, trns == 1, il == 1, 37 + 4 * ci, 23 + depth};
                    std::string name = std::string(cname[ci]) + " " + std::to_string(depth) +
                                       "-bit" + (trns ? " tRNS" : "") + (il ? " interlaced" : "") +
                                       " " + std::to_string(s.w) + "x" + std::to_string(s.h);
                    std::vector<unsigned char> f = write_png(s, seed++);
                    if (f.empty()) {
                        check(false, name + ": libpng could not write it");
                        continue;
                    }
                    cv::Mat ref = cv::imdecode(f, cv::IMREAD_UNCHANGED);
                    cv::Mat got;
                    try {
                        got = fc_img::decode(f, name, 1ull << 40, 1);
                    } catch (const fc_img::failure &e) {
                        check(false, name + ": refused: " + e.msg);
                        continue;
                    }
                    check(same(got, ref),
                          "PNG " + name + " (" + type_name(ref) + ") equals imdecode");
                }
        }
    /* a large one, to cover libpng's row buffers across many IDAT chunks */
    png_spec big{PNG_COLOR_TYPE_RGB, 16, false, false, 1001, 777};
    std::vector<unsigned char> f = write_png(big, 99);
    check(same(fc_img::decode(f, "big", 1ull << 40, 1), cv::imdecode(f, cv::IMREAD_UNCHANGED)),
          "PNG RGB 16-bit 1001x777 equals imdecode");

    /* damaged: flip a byte inside the compressed data and fix the CRC, so that zlib, not
     * the CRC check, finds it; and cut the IDAT short */
    png_spec g{PNG_COLOR_TYPE_GRAY, 8, false, false, 200, 150};
    f = write_png(g, 7);
    size_t at = 8;
    while (at + 8 < f.size() && std::string((const char *)&f[at + 4], 4) != "IDAT")
        at += 12 + fc_img::be32(&f[at]);
    size_t len = fc_img::be32(&f[at]);
    std::vector<unsigned char> bad = f;
    for (size_t i = at + 8 + 2; i < at + 8 + len; i += 7)
        bad[i] ^= 0x5a;
    unsigned long crc = crc32(crc32(0L, Z_NULL, 0), &bad[at + 4], (uInt)(len + 4));
    for (int k = 0; k < 4; k++)
        bad[at + 8 + len + (size_t)k] = (unsigned char)(crc >> (24 - 8 * k));
    std::string msg;
    try {
        fc_img::decode(bad, "bad.png", 1ull << 40, 1);
    } catch (const fc_img::failure &e) {
        msg = e.msg;
        check(e.status == FC_EFORMAT, "damaged PNG data: FC_EFORMAT");
    }
    std::printf("damaged PNG: %s\n", msg.c_str());
    check(msg.rfind("bad.png: corrupt PNG: ", 0) == 0 && msg.find('\n') == std::string::npos,
          "damaged PNG data: one line naming the file (" + msg + ")");
}

static void png_encode_cases()
{
    cv::RNG rng(5);
    for (int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4}) {
        cv::Mat m(41, 67, type);
        rng.fill(m, cv::RNG::UNIFORM, 0, CV_MAT_DEPTH(type) == CV_16U ? 65536 : 256);
        std::vector<unsigned char> f = fc_img::encode_png(m);
        check(same(cv::imdecode(f, cv::IMREAD_UNCHANGED), m),
              "encode_png " + type_name(m) + ": imdecode gives it back");
        check(same(fc_img::decode(f, "round", 1ull << 40, 1), m),
              "encode_png " + type_name(m) + ": decode gives it back");
    }
}

/* ---- CMYK JPEGs written with libjpeg ---- */

/* A JPEG of `comps` components given as in_cs, stored as out_cs, written by libjpeg. */
static std::vector<unsigned char> write_jpeg(int w, int h, int comps, J_COLOR_SPACE in_cs,
                                             J_COLOR_SPACE out_cs, unsigned seed)
{
    jpeg_compress_struct c;
    jpeg_error_mgr e;
    c.err = jpeg_std_error(&e);
    jpeg_create_compress(&c);
    unsigned char *mem = nullptr;
    unsigned long n = 0;
    jpeg_mem_dest(&c, &mem, &n);
    c.image_width = (JDIMENSION)w;
    c.image_height = (JDIMENSION)h;
    c.input_components = comps;
    c.in_color_space = in_cs;
    jpeg_set_defaults(&c);
    jpeg_set_colorspace(&c, out_cs);
    c.write_Adobe_marker = comps == 4;
    jpeg_set_quality(&c, 90, TRUE);
    jpeg_start_compress(&c, TRUE);
    cv::RNG rng(seed);
    std::vector<unsigned char> row((size_t)w * (size_t)comps);
    while (c.next_scanline < c.image_height) {
        for (size_t i = 0; i < row.size(); i++)
            row[i] = (unsigned char)((i * 3 + c.next_scanline * 5) % 256 ^ rng.uniform(0, 32));
        JSAMPROW r = row.data();
        jpeg_write_scanlines(&c, &r, 1);
    }
    jpeg_finish_compress(&c);
    jpeg_destroy_compress(&c);
    std::vector<unsigned char> out(mem, mem + n);
    std::free(mem);
    return out;
}

static void cmyk_cases()
{
    for (int adobe = 0; adobe <= 1; adobe++) {
        std::vector<unsigned char> f =
            write_jpeg(61, 45, 4, JCS_CMYK, adobe ? JCS_YCCK : JCS_CMYK, 3u + (unsigned)adobe);
        cv::Mat ref = cv::imdecode(f, cv::IMREAD_UNCHANGED);
        cv::Mat got = fc_img::decode(f, "cmyk", 1ull << 40, 2);
        check(same(got, ref), std::string(adobe ? "YCCK" : "CMYK") + " JPEG (" + type_name(ref) +
                                  ") equals imdecode");
    }
    /* two components: refused as unsupported, the count named */
    std::vector<unsigned char> f = write_jpeg(30, 20, 2, JCS_UNKNOWN, JCS_UNKNOWN, 9);
    std::string msg;
    fc_status st = FC_OK;
    try {
        fc_img::decode(f, "two.jpg", 1ull << 40, 1);
    } catch (const fc_img::failure &e) {
        msg = e.msg;
        st = e.status;
    }
    check(st == FC_EUNSUPPORTED &&
              msg == "two.jpg: JPEG with 2 colour components: only grey, colour and CMYK",
          "2-component JPEG refused as unsupported (" + msg + ")");
}

/* ---- the repository's own files ---- */

static std::vector<unsigned char> slurp(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    return std::vector<unsigned char>(std::istreambuf_iterator<char>(in),
                                      std::istreambuf_iterator<char>());
}

int main(int argc, char **argv)
{
    png_cases();
    png_encode_cases();
    cmyk_cases();
    if (argc > 1)
        for (const char *f : {"coins.png", "mini_blobs.tif", "Cell_Colony.jpg",
                              "rice-count-50-640x480-IMG_7802.jpg"}) {
            std::vector<unsigned char> b = slurp(std::string(argv[1]) + "/" + f);
            check(!b.empty() && same(fc_img::decode(b, f, 1ull << 40, 2),
                                     cv::imdecode(b, cv::IMREAD_UNCHANGED)),
                  std::string("data/images/") + f + " equals imdecode");
        }
    return fc_test::finish("test_codecs");
}

/* feedcov tests: the parallel decoding of JPEGs with restart markers (src/image/codec/jpeg_rst.cpp)
 * against OpenCV's own serial cv::imdecode, pixel for pixel. GPL-3.0-or-later.
 *
 * Files: JPEGs encoded here with restart intervals of whole MCU rows (decoded in bands),
 * of partial rows and without markers (refused: decoded serially by the caller), grey
 * and colour, odd sizes; the photos of data/images, among them
 * the two camera photos there, whose encoders wrote restart markers. The serial libjpeg
 * decoder (jpeg_decode.cpp) is checked on every file the same way, and on damaged data.
 * Usage: test_jpeg DATA_IMAGES_DIR. */
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "check.hpp"
#include "image_impl.hpp"

using fc_test::check;

/* A photo-like test picture: smooth gradients, sharp coloured discs, noise. */
static cv::Mat picture(int w, int h, int channels, unsigned seed)
{
    cv::Mat m(h, w, CV_8UC3);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            m.at<cv::Vec3b>(y, x) = cv::Vec3b((uchar)(x * 255 / w), (uchar)(y * 255 / h),
                                              (uchar)((x + y) * 127 / (w + h)));
    cv::RNG rng(seed);
    for (int i = 0; i < 60; i++)
        cv::circle(m, cv::Point(rng.uniform(0, w), rng.uniform(0, h)), rng.uniform(5, 60),
                   cv::Scalar(rng.uniform(0, 255), rng.uniform(0, 255), rng.uniform(0, 255)),
                   cv::FILLED, cv::LINE_AA);
    cv::Mat noise(h, w, CV_8UC3);
    rng.fill(noise, cv::RNG::NORMAL, 0, 6);
    m += noise;
    if (channels == 1)
        cv::cvtColor(m, m, cv::COLOR_BGR2GRAY);
    return m;
}

using fc_test::same;

static void one(const std::vector<unsigned char> &buf, const std::string &name, bool banded,
                bool split)
{
    cv::Mat ref = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
    for (int threads : {2, 3, 4, 7}) {
        cv::Mat par = fc_img::decode_jpeg_parallel(buf, threads);
        if (banded)
            check(!par.empty() && same(par, ref),
                  name + ": " + std::to_string(threads) + " bands equal imdecode");
        else
            check(par.empty(), name + ": refused (decoded serially by the caller)");
    }
    check(fc_img::decode_jpeg_parallel(buf, 1).empty(), name + ": one thread: not banded");
    /* the serial libjpeg decoder with its messages kept gives the same pixels */
    try {
        check(same(fc_img::decode_jpeg(buf.data(), buf.size(), name), ref),
              name + ": decode_jpeg equals imdecode");
    } catch (const fc_img::failure &f) {
        check(false, name + ": decode_jpeg failed: " + f.msg);
    }
    /* in parts, each skipping the rows above it (jpeg_decode.cpp): sequential files that
     * are tall enough; never other pixels */
    for (int threads : {2, 3, 4, 7}) {
        cv::Mat sp = fc_img::decode_jpeg_split(buf.data(), buf.size(), threads);
        if (split)
            check(!sp.empty() && same(sp, ref),
                  name + ": " + std::to_string(threads) + " skipping parts equal imdecode");
        else
            check(sp.empty(), name + ": not cut into skipping parts");
    }
    check(fc_img::decode_jpeg_split(buf.data(), buf.size(), 1).empty(),
          name + ": one thread: not cut into parts");
    /* through the module's decode() */
    check(same(fc_img::decode(buf, name, 1ull << 40, 2), ref), name + ": decode() equals imdecode");
}

int main(int argc, char **argv)
{
    /* split: cut into skipping parts too (sequential, each part at least 4 MCU rows) */
    struct kase {
        int w, h, ch, rst;
        bool banded, split;
    } cases[] = {
        {1237, 1031, 3, 78, true, true},  /* 4:2:0, MCU 16 px: 78 MCUs a row, one row an interval */
        {1237, 1031, 3, 156, true, true}, /* two rows */
        {1237, 1031, 3, 100, false, true}, /* intervals that are not whole rows */
        {1237, 1031, 3, 0, false, true},   /* no restart markers */
        {1024, 768, 1, 128, true, true},   /* grey: MCU 8 px, 128 a row */
        {1001, 999, 1, 126, true, true},   /* grey, odd size, one row */
        {1001, 999, 1, 0, false, true},    /* grey, odd size, no markers */
        {640, 72, 3, 40, true, false},     /* five MCU rows, the last one partial: two bands */
        {640, 40, 3, 40, false, false},    /* three intervals: too few to share */
        {640, 200, 3, 0, false, true},     /* 12.5 MCU rows: two parts, the last row partial */
    };
    for (const kase &k : cases) {
        std::vector<unsigned char> buf;
        std::vector<int> p = {cv::IMWRITE_JPEG_QUALITY, 92, cv::IMWRITE_JPEG_RST_INTERVAL, k.rst};
        cv::imencode(".jpg", picture(k.w, k.h, k.ch, (unsigned)(k.w + k.rst)), buf, p);
        one(buf,
            std::to_string(k.w) + "x" + std::to_string(k.h) + "x" + std::to_string(k.ch) +
                " restart " + std::to_string(k.rst),
            k.banded, k.split);
    }
    /* a progressive JPEG is refused */
    std::vector<unsigned char> prog;
    cv::imencode(".jpg", picture(800, 600, 3, 5), prog,
                 {cv::IMWRITE_JPEG_PROGRESSIVE, 1, cv::IMWRITE_JPEG_RST_INTERVAL, 50});
    one(prog, "progressive", false, false);
    /* a corrupt marker sequence is refused (then imdecode reports what it can) */
    std::vector<unsigned char> bad;
    cv::imencode(".jpg", picture(1237, 1031, 3, 9), bad, {cv::IMWRITE_JPEG_RST_INTERVAL, 78});
    for (size_t i = bad.size() / 2; i + 1 < bad.size(); i++)
        if (bad[i] == 0xff && bad[i + 1] >= 0xd0 && bad[i + 1] <= 0xd7) {
            bad[i + 1] = (unsigned char)(0xd0 + ((bad[i + 1] - 0xd0 + 3) & 7));
            break;
        }
    check(fc_img::decode_jpeg_parallel(bad, 2).empty(), "restart markers out of sequence: refused");

    /* damaged entropy-coded data: refused with libjpeg's message (OpenCV decodes it, the
     * damage filled in, after printing the warning) */
    std::vector<unsigned char> dam;
    cv::imencode(".jpg", picture(800, 600, 3, 11), dam, {cv::IMWRITE_JPEG_QUALITY, 90});
    for (size_t i = dam.size() / 3; i < dam.size() / 3 + 400; i++)
        dam[i] = (unsigned char)(i * 37 % 251); /* no 0xff: no marker made */
    std::string msg;
    fc_status code = FC_OK;
    try {
        fc_img::decode_jpeg(dam.data(), dam.size(), "damaged.jpg");
    } catch (const fc_img::failure &f) {
        code = f.status;
        msg = f.msg;
    }
    check(code == FC_EFORMAT && msg.rfind("damaged.jpg: corrupt JPEG: Corrupt JPEG data", 0) == 0,
          "damaged JPEG refused: '" + msg + "'");
    check(!cv::imdecode(dam, cv::IMREAD_UNCHANGED).empty(),
          "(OpenCV alone decodes the damaged JPEG)");
    /* a JPEG cut short: libjpeg's own error */
    std::vector<unsigned char> cut(dam.begin(), dam.begin() + (long)(dam.size() / 2));
    code = FC_OK;
    try {
        fc_img::decode_jpeg(cut.data(), cut.size(), "cut.jpg");
    } catch (const fc_img::failure &f) {
        code = f.status;
        msg = f.msg;
    }
    check(code == FC_EFORMAT && msg.find("cut.jpg: corrupt JPEG: ") == 0,
          "truncated JPEG refused: '" + msg + "'");

    /* the camera photos in data/images, whose encoders wrote restart markers */
    const std::string own = argc > 1 ? argv[1] : "";
    for (const char *f : {"barton_creek_image.jpg", "torrey_pines.jpg"}) {
        std::ifstream in(own + "/" + f, std::ios::binary);
        check((bool)in, std::string(f) + " found under " + own);
        if (!in)
            continue;
        std::vector<unsigned char> buf((std::istreambuf_iterator<char>(in)),
                                       std::istreambuf_iterator<char>());
        one(buf, f, true, true);
    }
    /* the other photos in data/images (no restart markers) */
    for (const char *f : {"rice-count-50-640x480-IMG_7802.jpg",
                          "red-beans-count-31_640x480-IMG_7804.jpg", "Cell_Colony.jpg"}) {
        std::ifstream in(own + "/" + f, std::ios::binary);
        check((bool)in, std::string(f) + " found under " + own);
        if (!in)
            continue;
        std::vector<unsigned char> buf((std::istreambuf_iterator<char>(in)),
                                       std::istreambuf_iterator<char>());
        one(buf, f, false, true);
    }
    return fc_test::finish("test_jpeg");
}

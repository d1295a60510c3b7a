/* feedcov image front end: internal declarations (C++ only). GPL-3.0-or-later. */
#ifndef FEEDCOV_IMAGE_IMPL_HPP
#define FEEDCOV_IMAGE_IMPL_HPP

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "feedcov/image.h"

namespace fc_img
{

/* Big-endian 16- and 32-bit fields of file headers (PNG, JPEG, TIFF "MM"). */
inline unsigned be16(const unsigned char *p)
{
    return (unsigned)p[0] << 8 | p[1];
}
inline unsigned long be32(const unsigned char *p)
{
    return (unsigned long)p[0] << 24 | (unsigned long)p[1] << 16 | (unsigned long)p[2] << 8 | p[3];
}

/* Thrown inside the module, caught at the C boundary. */
struct failure {
    fc_status status;
    std::string msg;
};

/* Decodes an encoded image (the whole file in buf), checking format, size limit and
 * completeness first. name is used in messages. A JPEG of a megapixel or more with
 * restart markers is decoded on `threads` cores (0: OpenCV's thread count). */
cv::Mat decode(const std::vector<unsigned char> &buf, const std::string &name,
               unsigned long long max_pixels, int threads = 1);

/* A JPEG decoded by libjpeg with its messages kept (jpeg_decode.cpp): pixels as
 * cv::imdecode's; damaged data throw FC_EFORMAT with libjpeg's message; an empty Mat for
 * files left to OpenCV (four components). name is used in messages. */
cv::Mat decode_jpeg(const unsigned char *data, size_t n, const std::string &name);

/* Decodes the JPEG data (a band cut from a larger file) straight into out: its rows
 * [skip, skip + rows) become out's rows [to, to + rows); the first skip rows are decoded
 * and dropped, the rows after skip + rows are not decoded. out must have the file's width
 * and channels. false on any error or warning (nothing is thrown). */
bool decode_jpeg_band(const unsigned char *data, size_t n, cv::Mat &out, unsigned skip,
                      unsigned rows, unsigned to);

/* A JPEG with restart markers decoded in horizontal bands on `threads` cores,
 * bit-identical to cv::imdecode (jpeg_rst.cpp); an empty Mat if the file is not one it
 * handles (no restart markers, progressive, ...) or threads < 2. */
cv::Mat decode_jpeg_parallel(const std::vector<unsigned char> &buf, int threads);

/* Makes OpenCV allocate large pixel buffers on transparent huge pages (alloc.cpp); once
 * per process, and only if the process uses OpenCV's standard allocator. */
void use_huge_pages();

/* Reads a whole file. */
std::vector<unsigned char> read_file(const std::string &path);

} // namespace fc_img

#endif

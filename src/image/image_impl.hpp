/* feedcov image front end: internal declarations (C++ only). GPL-3.0-or-later. */
#ifndef FEEDCOV_IMAGE_IMPL_HPP
#define FEEDCOV_IMAGE_IMPL_HPP

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "feedcov/image.h"

namespace fc_img
{

/* Thrown inside the module, caught at the C boundary. */
struct failure {
    fc_status status;
    std::string msg;
};

/* Decodes an encoded image (the whole file in buf), checking format, size limit and
 * completeness first. name is used in messages. */
cv::Mat decode(const std::vector<unsigned char> &buf, const std::string &name,
               unsigned long long max_pixels);

/* Makes OpenCV allocate large pixel buffers on transparent huge pages (alloc.cpp); once
 * per process, and only if the process uses OpenCV's standard allocator. */
void use_huge_pages();

/* Reads a whole file. */
std::vector<unsigned char> read_file(const std::string &path);

} // namespace fc_img

#endif

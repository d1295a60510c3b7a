/* feedcov image front end: belt frames, the declarations of belt_frame.cpp. Internal
 * (C++ only). GPL-3.0-or-later. */
#ifndef FEEDCOV_IMAGE_BELT_FRAME_HPP
#define FEEDCOV_IMAGE_BELT_FRAME_HPP

#include <opencv2/core.hpp>

#include "feedcov/image.h"
#include "image_impl.hpp"

namespace fc_img
{

/* A new, empty frame (throws std::bad_alloc); freed with fc_image_frame_free. */
fc_image_frame *new_frame();

/* Measures the decoded image img (8 or 16 bit; 1, 3 or 4 channels) as a belt frame into f
 * with options o (taken and checked). Throws failure, std::bad_alloc, cv::Exception. */
void measure_frame(const cv::Mat &img, const fc_image_options &o, chroma_sampling chroma,
                   fc_image_frame &f);

} // namespace fc_img

#endif

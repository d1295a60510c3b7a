/* feedcov image front end: the result of one image's measurement, as the C API hands it
 * out (fc_image_result is opaque in include/feedcov/image.h). Internal (C++ only).
 * GPL-3.0-or-later. */
#ifndef FEEDCOV_IMAGE_RESULT_HPP
#define FEEDCOV_IMAGE_RESULT_HPP

#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "feedcov/image.h"
#include "image_impl.hpp"

struct fc_image_result {
    std::vector<fc_particle> particles;
    fc_image_report rep;
    /* overlay data (want_overlay) */
    cv::Mat image;
    std::vector<std::vector<cv::Point2f>> hulls;
    std::vector<std::vector<cv::Point>> small, border;
    std::vector<std::pair<cv::Point, cv::Point>> cuts;
    /* want_outlines: per particle, x0 y0 x1 y1 ... in image pixel coordinates */
    std::vector<std::vector<double>> outlines;
    /* with a calibration target: per particle on the tray plane, and (want_outlines) its
     * outline in mm */
    std::vector<fc_plane_particle> plane;
    /* the boards found: the regions painted over and their inner corners (px, overlay) */
    std::vector<std::vector<cv::Point2f>> board_regions, board_corners;
    std::vector<std::vector<double>> outlines_mm;
};

namespace fc_img
{

/* Runs the pipeline on a decoded image (8 or 16 bit; 1, 3 or 4 channels) into res
 * (pipeline.cpp): keep_image keeps what the overlay needs; chroma: the JPEG's chroma
 * sampling. Throws failure, std::bad_alloc, cv::Exception. */
void run(const cv::Mat &img_in, const fc_image_options &o, fc_image_result &res, bool keep_image,
         chroma_sampling chroma);

} // namespace fc_img

#endif

/* feedcov image front end: the watershed by flooding from markers (flood.cpp). Internal
 * (C++ only). GPL-3.0-or-later. */
#ifndef FEEDCOV_IMAGE_KERNEL_FLOOD_HPP
#define FEEDCOV_IMAGE_KERNEL_FLOOD_HPP

#include <opencv2/core.hpp>

namespace fc_img
{

/* Floods labels (CV_32S: the markers' labels > 0, 0 elsewhere) over the pixels allowed
 * (CV_8U, non-zero) in order of elevation (CV_8U, same size): every allowed pixel
 * 4-connected to a marker through allowed pixels gets a label. Reentrant. */
void flood_from_markers(const cv::Mat &elev, const cv::Mat &allowed, cv::Mat &labels);

} // namespace fc_img

#endif

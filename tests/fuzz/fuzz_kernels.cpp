/* feedcov fuzzing: the image module's own kernels against the OpenCV functions they
 * replace, on masks made from the input. GPL-3.0-or-later.
 *
 * Input: byte 0 the mask's height (2 to 129 rows), byte 1 its width (1 to 128), byte 2
 * the number of bands (2 to 9), then the pixels, one bit each, the bytes repeated to fill
 * the mask (and byte 3's low bit chooses a 0/255 mask of every pixel or of every other
 * row, to make long blobs). fc_img::outer_contours with bands of as few as 2 rows and no
 * size limit must give cv::findContours' contours point for point and in order;
 * fc_img::chamfer3 on the mask (own) and its complement's odd columns (other) must give
 * cv::distanceTransform's floats. Any difference aborts. */
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "image_impl.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 5)
        return 0;
    /* the bands are traced one after another: the result does not depend on the threads,
     * and the fuzzer runs ten times faster */
    static const bool serial = (cv::setNumThreads(1), true);
    (void)serial;
    const int h = 2 + data[0] % 128, w = 1 + data[1] % 128, bands = 2 + data[2] % 8;
    const bool striped = data[3] & 1;
    const uint8_t *bits = data + 4;
    const size_t nbits = (size - 4) * 8;
    cv::Mat m(h, w, CV_8U);
    size_t k = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++, k++) {
            bool on = (bits[(k % nbits) / 8] >> (k % 8)) & 1;
            if (striped && (y & 1))
                on = on || (x % 7 != 0);
            m.at<uint8_t>(y, x) = on ? 255 : 0;
        }
    std::vector<std::vector<cv::Point>> ref, got;
    cv::findContours(m, ref, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    fc_img::outer_contours(m, got, bands, 0, 2);
    if (got != ref)
        std::abort();

    cv::Mat other(h, w, CV_8U);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            other.at<uint8_t>(y, x) = (!m.at<uint8_t>(y, x) && (x & 1)) ? 255 : 0;
    std::vector<float> a((size_t)w * h), b((size_t)w * h), c((size_t)w * h);
    std::vector<int> temp((size_t)3 * (w + 2) * (h + 2) + 3 * (size_t)w);
    float *out[3] = {a.data(), b.data(), c.data()};
    fc_img::chamfer3(m.ptr<uint8_t>(), other.ptr<uint8_t>(), m.step, w, h, out, temp.data());
    cv::Mat ra, rb, rc;
    cv::distanceTransform(~m, ra, cv::DIST_L2, cv::DIST_MASK_3);
    cv::distanceTransform(~other, rb, cv::DIST_L2, cv::DIST_MASK_3);
    cv::distanceTransform(m, rc, cv::DIST_L2, cv::DIST_MASK_3);
    if (cv::norm(ra, cv::Mat(h, w, CV_32F, a.data()), cv::NORM_INF) != 0 ||
        cv::norm(rb, cv::Mat(h, w, CV_32F, b.data()), cv::NORM_INF) != 0 ||
        cv::norm(rc, cv::Mat(h, w, CV_32F, c.data()), cv::NORM_INF) != 0)
        std::abort();
    return 0;
}

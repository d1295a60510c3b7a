/* feedcov image front end: the overlay PNG (fc_image_overlay_png). GPL-3.0-or-later. */
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "image_impl.hpp"
#include "result.hpp"

using fc_img::failure;

extern "C" {

fc_status fc_image_overlay_png(const fc_image_result *res, unsigned char **png, size_t *len,
                               fc_error *err)
{
    if (!res || !png || !len)
        return fc_error_set(err, FC_EINVAL, "fc_image_overlay_png: NULL argument");
    *png = nullptr;
    *len = 0;
    if (res->image.empty())
        return fc_error_set(err, FC_EINVAL, "overlay: the image was measured without want_overlay");
    try {
        cv::Mat o;
        const cv::Mat &im = res->image;
        if (im.depth() == CV_16U)
            im.convertTo(o, CV_8U, 1.0 / 257.0);
        else
            o = im.clone();
        if (o.channels() == 1)
            cv::cvtColor(o, o, cv::COLOR_GRAY2BGR);
        else if (o.channels() == 4)
            cv::cvtColor(o, o, cv::COLOR_BGRA2BGR);
        int th = std::max(1, o.cols / 2000);
        cv::drawContours(o, res->small, -1, cv::Scalar(0, 0, 255), th);
        cv::drawContours(o, res->border, -1, cv::Scalar(0, 165, 255), th);
        for (const auto &c : res->cuts)
            cv::line(o, c.first, c.second, cv::Scalar(255, 0, 255), th);
        /* the calibration boards: the region painted over (blue) and their corners */
        for (size_t k = 0; k < res->board_regions.size(); k++) {
            std::vector<cv::Point> q;
            for (const cv::Point2f &p : res->board_regions[k])
                q.push_back(cv::Point((int)std::lround((p.x - 0.5) * 16),
                                      (int)std::lround((p.y - 0.5) * 16)));
            cv::polylines(o, std::vector<std::vector<cv::Point>>(1, q), true,
                          cv::Scalar(255, 80, 0), th, cv::LINE_AA, 4);
            for (const cv::Point2f &p : res->board_corners[k])
                cv::circle(o,
                           cv::Point((int)std::lround((p.x - 0.5) * 16),
                                     (int)std::lround((p.y - 0.5) * 16)),
                           3 * 16, cv::Scalar(255, 80, 0), th, cv::LINE_AA, 4);
        }
        double fs = std::max(0.3, o.cols / 3000.0);
        for (size_t i = 0; i < res->hulls.size(); i++) {
            std::vector<cv::Point> h;
            for (const cv::Point2f &q : res->hulls[i])
                h.push_back(cv::Point((int)std::lround((q.x - 0.5) * 16),
                                      (int)std::lround((q.y - 0.5) * 16)));
            if (h.size() >= 2)
                cv::polylines(o, std::vector<std::vector<cv::Point>>(1, h), true,
                              cv::Scalar(0, 200, 0), th, cv::LINE_AA, 4);
            const fc_particle &p = res->particles[i];
            cv::putText(o, std::to_string(i + 1), cv::Point((int)p.cx_px - 4, (int)p.cy_px + 4),
                        cv::FONT_HERSHEY_SIMPLEX, fs, cv::Scalar(255, 255, 0), th, cv::LINE_AA);
        }
        std::vector<unsigned char> buf = fc_img::encode_png(o);
        unsigned char *b = (unsigned char *)std::malloc(buf.size());
        if (!b)
            return fc_error_set(err, FC_ENOMEM, "overlay: out of memory");
        std::memcpy(b, buf.data(), buf.size());
        *png = b;
        *len = buf.size();
        return FC_OK;
    } catch (const std::bad_alloc &) {
        return fc_error_set(err, FC_ENOMEM, "overlay: out of memory");
    } catch (const failure &f) {
        return fc_error_set(err, f.status, "overlay: %s", f.msg.c_str());
    } catch (const cv::Exception &e) {
        return fc_error_set(err, FC_EINTERNAL, "overlay: OpenCV error: %s", e.what());
    } catch (...) {
        return fc_error_set(err, FC_EINTERNAL, "overlay: unexpected error");
    }
}

} /* extern "C" */

/* feedcov image front end: the thresholded mask. GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>
#include <vector>
#include <cstdint>
#include "kernel/parallel.hpp"
#include "segment/segment.hpp"

namespace fc_img
{

namespace
{

/* The thresholded mask: distance from the background > t (full resolution). */
template <typename T>
void make_mask_t(const cv::Mat &img, const background &bg, double t, double scale, cv::Mat &mask)
{
    const int ch = img.channels();
    const double t2 = t * t;
    std::vector<float> lut, lut01;
    if (!bg.surface && sizeof(T) == 1) {
        lut.resize(256 * 3);
        for (int k = 0; k < ch; k++)
            for (int v = 0; v < 256; v++) {
                double d = v * scale - bg.c[k];
                lut[(size_t)k * 256 + v] = (float)(d * d);
            }
        if (ch == 3) {
            lut01.resize(256 * 256);
            for (int a = 0; a < 256; a++)
                for (int b = 0; b < 256; b++)
                    lut01[(size_t)a << 8 | (size_t)b] = lut[(size_t)a] + lut[256 + (size_t)b];
        }
    }
    parallel_ranges(cv::Range(0, img.rows), [&](const cv::Range &r) {
        std::vector<double> brow((size_t)img.cols * ch);
        for (int y = r.start; y < r.end; y++) {
            const T *row = img.ptr<T>(y);
            unsigned char *m = mask.ptr<unsigned char>(y);
            if (bg.surface) {
                for (int x = 0; x < img.cols; x++) {
                    double b[3];
                    bg.at(x + 0.5, y + 0.5, b);
                    for (int k = 0; k < ch; k++)
                        brow[(size_t)x * ch + k] = b[k];
                }
            }
            if (!lut.empty()) {
                /* constant background, 8 bit: squared differences from a table, the first
                 * two channels' sum from a table of pairs (the same float additions) */
                const float *L = lut.data(), *L01 = lut01.data();
                const float t2f = (float)t2;
                if (ch == 1)
                    for (int x = 0; x < img.cols; x++)
                        m[x] = L[row[x]] > t2f ? 255 : 0;
                else
                    for (int x = 0; x < img.cols; x++) {
                        const T *v = row + (size_t)x * 3;
                        m[x] = L01[(size_t)v[0] << 8 | v[1]] + L[512 + v[2]] > t2f ? 255 : 0;
                    }
                continue;
            }
            for (int x = 0; x < img.cols; x++) {
                double q = 0;
                for (int k = 0; k < ch; k++) {
                    double b = bg.surface ? brow[(size_t)x * ch + k] : bg.c[k];
                    double v = row[(size_t)x * ch + k] * scale - b;
                    q += v * v;
                }
                m[x] = q > t2 ? 255 : 0;
            }
        }
    });
}

} // namespace

void make_mask(const cv::Mat &img, const background &bg, double t, double scale, cv::Mat &mask)
{
    if (img.depth() == CV_16U)
        make_mask_t<uint16_t>(img, bg, t, scale, mask);
    else
        make_mask_t<uint8_t>(img, bg, t, scale, mask);
}

} // namespace fc_img

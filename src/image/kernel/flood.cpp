/* feedcov image front end: the watershed by flooding from markers. GPL-3.0-or-later.
 *
 * Meyer's flooding (F. Meyer, "Topographic distance and watershed lines", Signal
 * Processing 38 (1994) 113-125): the marked pixels are the sources; the unlabelled pixel
 * of lowest elevation next to a labelled one is labelled next, with that neighbour's
 * label, first come first served on a level (a queue per level of the 8-bit elevation,
 * and a pixel never enters below the level being flooded). OpenCV's cv::watershed floods
 * by the colour difference between neighbours, not by a given elevation, which is what a
 * relief made of gaps and edges needs. Regions are 4-connected and tile what is allowed;
 * no watershed line is drawn. */
#include <algorithm>
#include <vector>

#include "kernel/flood.hpp"

namespace fc_img
{

void flood_from_markers(const cv::Mat &elev, const cv::Mat &allowed, cv::Mat &labels)
{
    CV_Assert(elev.type() == CV_8U && allowed.type() == CV_8U && labels.type() == CV_32S);
    CV_Assert(elev.size() == allowed.size() && elev.size() == labels.size());
    CV_Assert(elev.isContinuous() && allowed.isContinuous() && labels.isContinuous());
    const int W = elev.cols, H = elev.rows;
    const unsigned char *E = elev.ptr<unsigned char>(), *A = allowed.ptr<unsigned char>();
    int *L = labels.ptr<int>();
    /* a queued pixel carries its label here until it is taken */
    std::vector<int> pending((size_t)W * H, 0);
    std::vector<std::vector<int>> q(256);
    auto visit = [&](int j, int lab, int level) {
        if (!A[j] || L[j] != 0 || pending[(size_t)j] != 0)
            return;
        pending[(size_t)j] = lab;
        q[(size_t)std::max<int>(E[j], level)].push_back(j);
    };
    auto push_neighbours = [&](int i, int lab, int level) {
        const int x = i % W, y = i / W;
        if (x + 1 < W)
            visit(i + 1, lab, level);
        if (x > 0)
            visit(i - 1, lab, level);
        if (y + 1 < H)
            visit(i + W, lab, level);
        if (y > 0)
            visit(i - W, lab, level);
    };
    for (int i = 0; i < W * H; i++)
        if (L[i] > 0)
            push_neighbours(i, L[i], 0);
    for (int level = 0; level < 256; level++) {
        auto &ql = q[(size_t)level];
        for (size_t k = 0; k < ql.size(); k++) { /* ql grows while it is read */
            const int i = ql[k];
            L[i] = pending[(size_t)i];
            push_neighbours(i, L[i], level);
        }
        std::vector<int>().swap(ql);
    }
}

} // namespace fc_img

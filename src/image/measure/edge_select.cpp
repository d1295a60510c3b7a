/* feedcov image front end: boundary points chosen by their neighbours' coverage. GPL-3.0-or-later.
 */
#include <algorithm>
#include <cmath>
#include <vector>
#include "measure/measure.hpp"

namespace fc_img
{

/* Keeps the boundary points of the pixels that an edge crosses well inside: those whose
 * coverage lies in (0.1, 0.9). Choosing them by their own coverage would bias them: noise
 * that lifts a pixel just outside the edge above 0.1 also moves its point outward, and
 * the hull takes the outermost points (the hull perimeter of tools/accuracy.sh's 3 %
 * noise scene read +0.115 % so, -0.033 % with this choice; ellipses alone +0.30 %).
 * So the coverage a pixel is tested by is predicted from its neighbours instead, which
 * its own noise does not move: the mean depth of the edge
 * below its centre, from the points of the pixels within 2 px (coverage in (0.1, 0.9),
 * normals within 37 degrees), put through edge_coverage. A pixel with fewer than two
 * such neighbours is tested by its own coverage. On entry pts holds the candidates and
 * S.nrm, S.cval, S.pix their normals, coverages and pixels (index y * w + x in the
 * w x h region at origin). */
void select_points(scratch &S, int w, int h, cv::Point origin, std::vector<cv::Point2f> &pts)
{
    const size_t n = pts.size();
    int *idx = scratch::sized(S.at, (size_t)w * h);
    std::fill(idx, idx + (size_t)w * h, -1);
    for (size_t i = 0; i < n; i++)
        idx[S.pix[i]] = (int)i;
    S.kept.clear();
    for (size_t i = 0; i < n; i++) {
        const int xi = S.pix[i] % w, yi = S.pix[i] / w;
        const cv::Point2f nv = S.nrm[i];
        const double cx = origin.x + xi + 0.5, cy = origin.y + yi + 0.5; /* image frame */
        double sum = 0;
        int cnt = 0;
        for (int yy = std::max(yi - 2, 0); yy <= std::min(yi + 2, h - 1); yy++)
            for (int xx = std::max(xi - 2, 0); xx <= std::min(xi + 2, w - 1); xx++) {
                const int j = idx[yy * w + xx];
                if (j < 0 || (size_t)j == i || !(S.cval[j] > 0.1f && S.cval[j] < 0.9f))
                    continue;
                const cv::Point2f nj = S.nrm[j];
                const double dot = (double)nv.x * nj.x + (double)nv.y * nj.y;
                if (dot < 0.8)
                    continue;
                /* along the bisector m of the two normals, the point's offset from the
                 * centre is the edge's depth below the centre times cos(angle / 2) = m.n,
                 * on a circular arc to second order (the offset along n alone falls short
                 * by t^2 / 2R at a tangential distance t) */
                const double mx = nv.x + nj.x, my = nv.y + nj.y; /* 2 cos(angle / 2) m */
                sum += 2 * (mx * (pts[j].x - cx) + my * (pts[j].y - cy)) / (mx * mx + my * my);
                cnt++;
            }
        double c = S.cval[i];
        if (cnt >= 2) {
            const double a = std::max(std::fabs(nv.x), std::fabs(nv.y)),
                         b = std::min(std::fabs(nv.x), std::fabs(nv.y));
            c = edge_coverage(sum / cnt, a, b);
        }
        if (c > 0.1 && c < 0.9)
            S.kept.push_back(pts[i]);
    }
    pts.swap(S.kept);
}

} // namespace fc_img

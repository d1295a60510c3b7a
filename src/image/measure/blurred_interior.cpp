/* feedcov image front end: the blurred interior's colour shortfall. GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>
#include <vector>
#include "image_impl.hpp"
#include "measure/measure.hpp"

namespace fc_img
{

/* On a blurred outline the pixels the particle's own colour is taken from (those at
 * least thr inside the mask) are themselves blurred: a pixel at depth z inside the edge
 * holds the fraction Phi(z / s) of that colour, s^2 = sigma^2 + 1/12 (the blur and the
 * pixel's box), so the measured colour lies short of it by the mean of Phi over those
 * pixels, m, the contrast D with it, and every coverage (I - B) . u / D reads 1 / m too
 * high. Returns m, the depth z of each pixel centre taken in the convex hull h: the least
 * of its signed distances to the sides' lines (inward positive), which inside a convex
 * polygon is the distance to its boundary, every line lying at least that far. The
 * pixels are those of the w x h frame at (ox, oy) with din[i] >= thr (own[i] != 0 where
 * all_own), as measure_part takes the colour from, din the chamfer distance inside the
 * mask, own the mask. Where 0.94 din - 1 - 2.5 s exceeds ZMAX s, Phi is 1 to within 3e-7
 * and the sides are not scanned (the chamfer distance is within 5 % of the Euclidean, the
 * mask's edge within 1 px of its pixels' centres, and the 0.5 level within 2.5 s inside
 * it); for the others, only the sides whose rows come within ZMAX s of the pixel's: a
 * nearer side's segment, hence its rows, would lie within that distance. */
double blurred_interior(const std::vector<cv::Point2f> &h, double s, const unsigned char *own,
                        const float *din, float thr, bool all_own, int w, int hh, double ox,
                        double oy)
{
    const double ZMAX = 5.0;
    const size_t n = h.size();
    if (n < 3 || !(s > 0))
        return 1.0;
    double a2 = 0;
    for (size_t i = 0; i < n; i++)
        a2 += (double)h[i].x * h[(i + 1) % n].y - (double)h[(i + 1) % n].x * h[i].y;
    const double sg = a2 >= 0 ? 1.0 : -1.0;
    struct side {
        double ax, ay, ex, ey, y0, y1;
    };
    thread_local std::vector<side> sides;
    sides.clear();
    for (size_t i = 0; i < n; i++) {
        const cv::Point2d a = h[i], b = h[(i + 1) % n];
        const double ex = b.x - a.x, ey = b.y - a.y, L = std::sqrt(ex * ex + ey * ey);
        if (L > 1e-9)
            sides.push_back({a.x, a.y, ex / L, ey / L, std::min(a.y, b.y), std::max(a.y, b.y)});
    }
    const double R = ZMAX * s, is = 1 / s, slack = 1 + 2.5 * s;
    thread_local std::vector<const side *> near;
    double sum = 0;
    size_t cnt = 0;
    for (int y = 0; y < hh; y++) {
        const double py = oy + y + 0.5;
        near.clear();
        for (const side &q : sides)
            if (q.y0 - R <= py && py <= q.y1 + R)
                near.push_back(&q);
        for (int x = 0; x < w; x++) {
            const size_t i = (size_t)y * w + x;
            if (!(all_own ? own[i] != 0 : din[i] >= thr))
                continue;
            cnt++;
            if (0.94 * din[i] - slack > R) {
                sum += 1;
                continue;
            }
            const double px = ox + x + 0.5;
            double z = R;
            for (const side *q : near)
                z = std::min(z, sg * (q->ex * (py - q->ay) - q->ey * (px - q->ax)));
            sum += z < R ? phi_table(z * is) : 1.0; /* as above: 1 within 3e-7 */
        }
    }
    return cnt ? sum / (double)cnt : 1.0;
}

} // namespace fc_img

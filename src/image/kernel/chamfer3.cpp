/* feedcov image front end: the fused 3x3 chamfer distance transform. GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>
#include <vector>
#include <climits>
#include "image_impl.hpp"

namespace fc_img
{

namespace
{

/* The three masks' planes side by side in one loop, each pass in two steps: the minimum
 * over the row already done (above in the forward pass, below in the backward one), a
 * loop without dependencies that the compiler vectorises, then the scan along the row,
 * whose chain of dependent minima is one addition and one minimum per pixel. The minima
 * are those of OpenCV's loops (it skips the backward minimum where a value is already at
 * most HV, where the minimum cannot lower it): the same integers. */
inline void rowmin(const int *up, int *t, int w, int HV, int DG)
{
    for (int x = 0; x < w; x++) {
        int m = up[x - 1] + DG, u = up[x] + HV, v = up[x + 1] + DG;
        m = m < u ? m : u;
        t[x] = m < v ? m : v;
    }
}

template <bool OTHER>
void chamfer3_run(const unsigned char *own, const unsigned char *other, size_t step, int w, int h,
                  float *out[3], int *temp)
{
    const int HV = cvRound(0.955f * (1 << 16)), DG = cvRound(1.3693f * (1 << 16));
    const int INF = INT_MAX >> 2;
    const float scale = 1.f / (1 << 16);
    const int tw = w + 2, th = h + 2;
    const size_t plane = (size_t)tw * th;
    int *T[3] = {temp, temp + plane, temp + 2 * plane};
    const int nk = 3;
    for (int k = 0; k < nk; k++) {
        if (!OTHER && k == 1)
            continue;
        for (int x = 0; x < tw; x++)
            T[k][x] = T[k][(size_t)(th - 1) * tw + x] = INF;
    }
    for (int y = 0; y < h; y++) {
        const unsigned char *o = own + (size_t)y * step;
        const unsigned char *q = OTHER ? other + (size_t)y * step : o;
        const size_t r = (size_t)(y + 1) * tw + 1;
        int *a = T[0] + r, *b = T[1] + r, *c = T[2] + r;
        for (int k = 0; k < nk; k++) {
            if (!OTHER && k == 1)
                continue;
            int *t = T[k] + r;
            t[-1] = t[w] = INF;
            rowmin(t - tw, t, w, HV, DG);
        }
        /* the left neighbours' values; OpenCV caps a forward value at INF (INT_MAX / 4),
         * which a mask without feature pixels shows */
        int la = INF, lb = INF, lc = INF;
        for (int x = 0; x < w; x++) {
            int u = la + HV;
            u = a[x] < u ? a[x] : u;
            la = o[x] ? 0 : (u < INF ? u : INF);
            a[x] = la;
            if (OTHER) {
                u = lb + HV;
                u = b[x] < u ? b[x] : u;
                lb = q[x] ? 0 : (u < INF ? u : INF);
                b[x] = lb;
            }
            u = lc + HV;
            u = c[x] < u ? c[x] : u;
            lc = o[x] ? (u < INF ? u : INF) : 0;
            c[x] = lc;
        }
    }
    int *B[3] = {temp + 3 * plane, temp + 3 * plane + w, temp + 3 * plane + 2 * (size_t)w};
    for (int y = h - 1; y >= 0; y--) {
        const size_t r = (size_t)(y + 1) * tw + 1;
        for (int k = 0; k < nk; k++)
            if (OTHER || k != 1)
                rowmin(T[k] + r + tw, B[k], w, HV, DG);
        int *a = T[0] + r, *b = T[1] + r, *c = T[2] + r;
        int ra = INF, rb = INF, rc = INF; /* the right neighbours' values */
        for (int x = w - 1; x >= 0; x--) {
            int m = a[x] < B[0][x] ? a[x] : B[0][x], u = ra + HV;
            ra = a[x] = m < u ? m : u;
            if (OTHER) {
                m = b[x] < B[1][x] ? b[x] : B[1][x];
                u = rb + HV;
                rb = b[x] = m < u ? m : u;
            }
            m = c[x] < B[2][x] ? c[x] : B[2][x];
            u = rc + HV;
            rc = c[x] = m < u ? m : u;
        }
        for (int k = 0; k < nk; k++) {
            if (!OTHER && k == 1)
                continue;
            const int *t = T[k] + r;
            float *d = out[k] + (size_t)y * w;
            for (int x = 0; x < w; x++)
                d[x] = (float)(t[x] * scale);
        }
    }
}

} // namespace

/* OpenCV's 3x3 chamfer distance transform (distanceTransform(DIST_L2, DIST_MASK_3): the
 * weights 0.955 and 1.3693 in 16.16 fixed point, two passes, forward values capped at
 * INT_MAX / 4, the same arithmetic, so the same floats; tested against it in test_kernels
 * and fuzz_kernels) of up to three masks of one size at once, in the caller's buffers:
 * out[k][y * w + x] is the distance from pixel (x, y) to the nearest pixel of class k.
 * Class 0: own != 0; class 1: other != 0 (skipped if other is null); class 2: own == 0.
 * own and other are w x h bytes, rows `step` bytes apart; temp holds
 * 3 (w + 2) (h + 2) + 3 w ints. Fusing the three saves two thirds of the passes' overhead
 * and the allocations of cv::distanceTransform, which took a third of the per-particle
 * time. */
void chamfer3(const unsigned char *own, const unsigned char *other, size_t step, int w, int h,
              float *out[3], int *temp)
{
    if (other)
        chamfer3_run<true>(own, other, step, w, h, out, temp);
    else
        chamfer3_run<false>(own, other, step, w, h, out, temp);
}

} // namespace fc_img

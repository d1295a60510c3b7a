/* feedcov image front end: the sub-pixel measurement of one particle. GPL-3.0-or-later.
 *
 * A part's frame (its box grown by the ring and a band), the masks and distances in it,
 * its own colour and local background, the coverage of every pixel, the boundary points
 * and moments, then the hull and its corrections: each step one function below,
 * measure_part runs them in order. */
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "image_impl.hpp"
#include "measure/measure.hpp"

namespace fc_img
{

namespace
{

/* Coverage-weighted sums over a part's pixels. */
struct moments {
    double area = 0, sx = 0, sy = 0, mxx = 0, myy = 0, mxy = 0, m0 = 0;
};

/* The part's frame: the ROI (its box grown by the ring and a band for the local
 * background, within the image) and what is computed over it, in the thread's scratch. */
struct frame {
    cv::Rect roi;
    int w = 0, h = 0, ch = 1;
    size_t npx = 0;
    cv::Mat own;    /* 255 on the part's pixels */
    cv::Mat others; /* 255 on the other blobs' pixels, cut where this blob was split */
    bool any_other = false;
    cv::Mat dOwn, dOth, dIn; /* distances to the part, to the other blobs, inside the part */
    cv::Mat f;               /* the pixels as floats, fractions of full scale */
    cv::Mat wgt, cov, covA;  /* per pixel: weight in the part, edge coverage, area coverage */
    double wsum = 0;         /* the weights' sum: the part's pixels and its share of the ring */
};

/* The particle's own colour and the coverage that measures against it. */
struct colours {
    float fg_thr = 0;        /* the own colour's pixels: at least fg_thr inside the mask, */
    bool fg_all_own = false; /* or all of it */
    double fg[3] = {0, 0, 0};
    double off[3] = {0, 0, 0};           /* the local background's departure from the model */
    double D = 0;                        /* the contrast the coverage noise is relative to */
    double contrast = 0;                 /* the own colour's distance from the local background */
    double uD[3] = {0, 0, 0}, base = 0;  /* edge coverage: I . uD - base */
    double uA[3] = {0, 0, 0}, baseA = 0; /* area coverage (the colour's) */
    bool luma = false;
    bool chroma = false; /* the coverage from the colour orthogonal to the tray's */
};

/* Plain pixel counts and pixel centres (fc_image_options.subpixel 0). */
void pixel_moments(const frame &F, moments &m, std::vector<cv::Point2f> &pts)
{
    for (int y = 0; y < F.h; y++)
        for (int x = 0; x < F.w; x++)
            if (F.own.at<unsigned char>(y, x)) {
                double px = F.roi.x + x + 0.5, py = F.roi.y + y + 0.5;
                m.area += 1;
                m.sx += px;
                m.sy += py;
                m.mxx += px * px;
                m.myy += py * py;
                m.mxy += px * py;
                pts.push_back(cv::Point2f((float)px, (float)py));
            }
    m.m0 = m.area;
}

/* The other blobs' pixels (the mask's, not this particle's), cut where this blob was
 * split; then the distances to this particle, to the other blobs and inside this
 * particle. */
void masks_and_distances(const measure_ctx &c, const part &p, scratch &S, frame &F)
{
    const int w = F.w, h = F.h;
    const size_t npx = F.npx;
    F.others = cv::Mat(h, w, CV_8U, scratch::sized(S.others, npx));
    unsigned char seen = 0; /* masks hold 0 and 255: m & ~o, vectorised */
    for (int y = 0; y < h; y++) {
        const unsigned char *m = c.mask->ptr<unsigned char>(F.roi.y + y) + F.roi.x;
        const unsigned char *o = F.own.ptr<unsigned char>(y);
        unsigned char *t = F.others.ptr<unsigned char>(y);
        for (int x = 0; x < w; x++) {
            t[x] = (unsigned char)(m[x] & ~o[x]);
            seen |= t[x];
        }
    }
    F.any_other = seen != 0;
    if (p.blob >= 0) {
        for (const auto &cut : (*c.blob_cuts)[(size_t)p.blob])
            cv::line(F.others, cut.first - F.roi.tl(), cut.second - F.roi.tl(), cv::Scalar(0), 1,
                     cv::LINE_4);
        F.any_other = cv::countNonZero(F.others) > 0;
    }
    F.dOwn = cv::Mat(h, w, CV_32F, scratch::sized(S.dOwn, npx));
    F.dOth = cv::Mat(h, w, CV_32F, scratch::sized(S.dOth, npx));
    F.dIn = cv::Mat(h, w, CV_32F, scratch::sized(S.dIn, npx));
    float *outs[3] = {F.dOwn.ptr<float>(), F.dOth.ptr<float>(), F.dIn.ptr<float>()};
    chamfer3(F.own.ptr<unsigned char>(), F.any_other ? F.others.ptr<unsigned char>() : nullptr,
             F.own.step, w, h, outs,
             scratch::sized(S.temp, (size_t)3 * (w + 2) * (h + 2) + 3 * (size_t)w));
}

/* The particle's own colour: the mean over pixels at least 2.5 px inside the mask (up to
 * 4 px for large particles; 1.5 px, or all of it, for small ones). */
void own_colour(const frame &F, colours &K)
{
    const size_t npx = F.npx;
    const int ch = F.ch;
    const float *din = F.dIn.ptr<float>();
    float maxIn = 0;
    for (size_t i = 0; i < npx; i++)
        maxIn = std::max(maxIn, din[i]);
    float thr = (float)std::max(2.5, std::min(0.5 * (double)maxIn, 4.0));
    size_t n_thr = 0, n_15 = 0; /* pixels at least thr and 1.5 inside, in one pass */
    for (size_t i = 0; i < npx; i++) {
        n_thr += din[i] >= thr;
        n_15 += din[i] >= 1.5f;
    }
    if (n_thr < 5) {
        thr = 1.5f;
        n_thr = n_15;
    }
    const bool all_own = n_thr == 0;
    K.fg_thr = thr;
    K.fg_all_own = all_own;
    int nin = 0;
    for (int y = 0; y < F.h; y++) {
        const float *di = F.dIn.ptr<float>(y);
        const unsigned char *o = F.own.ptr<unsigned char>(y);
        for (int x = 0; x < F.w; x++)
            if (all_own ? o[x] != 0 : di[x] >= thr) {
                const float *v = F.f.ptr<float>(y) + (size_t)x * ch;
                for (int k = 0; k < ch; k++)
                    K.fg[k] += v[k];
                nin++;
            }
    }
    for (int k = 0; k < ch; k++)
        K.fg[k] /= std::max(nin, 1);
}

/* The local background: the mean departure from the background model over a band beyond
 * the ring (r+1 < distance <= r+3.5 px, away from other blobs), so that the quantised
 * median, shading and lighting residues do not bias the coverage. */
void local_background(const measure_ctx &c, const frame &F, colours &K)
{
    const int ch = F.ch, r = c.ring;
    double *off = K.off;
    int nband = 0;
    for (int y = 0; y < F.h; y++) {
        const float *v = F.f.ptr<float>(y);
        const float *dO = F.dOwn.ptr<float>(y);
        const float *dT = F.any_other ? F.dOth.ptr<float>(y) : nullptr;
        for (int x = 0; x < F.w; x++) {
            if (!(dO[x] > r + 1.0f && dO[x] <= r + 3.5f) || (dT && dT[x] <= 2.5f))
                continue;
            if (c.bg->surface) {
                double b[3];
                c.bg->at(F.roi.x + x + 0.5, F.roi.y + y + 0.5, b);
                for (int k = 0; k < ch; k++)
                    off[k] += v[(size_t)x * ch + k] - b[k];
            } else { /* the constant is taken off once, below */
                for (int k = 0; k < ch; k++)
                    off[k] += v[(size_t)x * ch + k];
            }
            nband++;
        }
    }
    if (nband >= 8)
        for (int k = 0; k < ch; k++)
            off[k] = off[k] / nband - (c.bg->surface ? 0.0 : c.bg->c[k]);
    else
        off[0] = off[1] = off[2] = 0;
}

/* The coverage's direction and scale. A pixel's coverage is (I - B) . u / D: its colour
 * minus the local background projected on the unit direction u from the background to
 * the own colour, over that colour's distance D, with one division per particle, not
 * per pixel.
 * A JPEG with subsampled chroma (4:2:0) blurs the colour edges: its chroma is upsampled
 * from half resolution, while the luma keeps the full one. The edges are then located in
 * the luma's coverage (I - B) . w / (F - B) . w, w the luma weights; area and moments
 * still come from the colour coverage, whose sum a blur does not change and whose noise
 * is lower (uA, baseA). Only where the luma contrast is at least a quarter of the colour
 * distance (a flake that differs from the background in hue alone has none). */
void coverage_direction(const measure_ctx &c, const part &p, colours &K, int ch, bool chroma)
{
    double bgc[3];
    c.bg->at(p.box.x + p.box.width / 2.0, p.box.y + p.box.height / 2.0, bgc);
    for (int k = 0; k < ch; k++)
        bgc[k] += K.off[k];
    double u[3] = {0, 0, 0}, D = 0;
    for (int k = 0; k < ch; k++)
        D += (K.fg[k] - bgc[k]) * (K.fg[k] - bgc[k]);
    D = std::sqrt(D);
    K.contrast = D;
    if (!(D > 1e-9))
        D = std::max(c.threshold, 1e-6);
    for (int k = 0; k < ch; k++)
        u[k] = (K.fg[k] - bgc[k]) / D;
    for (int k = 0; k < 3; k++)
        K.uD[k] = u[k] / D;
    for (int k = 0; k < 3; k++)
        K.uA[k] = K.uD[k];
    K.luma = false;
    if (c.luma && ch == 3) {
        const double lw[3] = {0.114, 0.587, 0.299}; /* B, G, R (JPEG's YCbCr) */
        double dY = 0;
        for (int k = 0; k < 3; k++)
            dY += lw[k] * (K.fg[k] - bgc[k]);
        if (std::fabs(dY) >= 0.25 * D) {
            K.luma = true;
            for (int k = 0; k < 3; k++)
                K.uD[k] = lw[k] / dY;
            D = std::fabs(dY);
        }
    }
    K.chroma = false;
    if (ch == 3 && chroma) {
        /* In a cast shadow the tray is k T: the colour orthogonal to T does not see it. The
         * coverage is then (I - T) . w / (F - T) . w with w the own colour's difference
         * from T orthogonal to T: exact at an edge on the shadowed tray too, where the
         * plain coverage reads the shadow as part covered. Only where that difference is
         * a good part of the contrast and well above the noise. */
        const double tt = bgc[0] * bgc[0] + bgc[1] * bgc[1] + bgc[2] * bgc[2];
        double dv[3], dd = 0, dp = 0;
        for (int k = 0; k < 3; k++)
            dd += (K.fg[k] - bgc[k]) * bgc[k];
        for (int k = 0; k < 3; k++) {
            dv[k] = K.fg[k] - bgc[k] - (tt > 0 ? dd / tt : 0) * bgc[k];
            dp += dv[k] * dv[k];
        }
        const double Dp = std::sqrt(dp);
        if (Dp >= 0.3 * K.contrast && Dp >= 5 * c.noise) {
            K.chroma = true;
            K.luma = false;
            for (int k = 0; k < 3; k++)
                K.uD[k] = K.uA[k] = dv[k] / dp;
            D = Dp;
        }
    }
    K.D = D;
    K.base = K.baseA = 0;
    if (!c.bg->surface)
        for (int k = 0; k < ch; k++) {
            K.base += (c.bg->c[k] + K.off[k]) * K.uD[k];
            K.baseA += (c.bg->c[k] + K.off[k]) * K.uA[k];
        }
}

/* Every pixel's coverage (cov: the edges', covA: the area's, the same array unless the
 * edges come from the luma) and weight in the particle: 1 own, ring pixels nearer to it
 * than to any other blob, 0.5 on ties. */
void coverage_maps(const measure_ctx &c, const colours &K, scratch &S, frame &F)
{
    const int w = F.w, h = F.h, ch = F.ch, r = c.ring;
    const size_t npx = F.npx;
    F.covA = K.luma ? cv::Mat(h, w, CV_32F, scratch::sized(S.covA, npx)) : F.cov;
    const double *uD = K.uD, *uA = K.uA, base = K.base, baseA = K.baseA;
    for (int y = 0; y < h; y++) {
        float *wr = F.wgt.ptr<float>(y), *cr = F.cov.ptr<float>(y), *ca = F.covA.ptr<float>(y);
        const float *v = F.f.ptr<float>(y);
        const unsigned char *o = F.own.ptr<unsigned char>(y), *ot = F.others.ptr<unsigned char>(y);
        const float *dO = F.dOwn.ptr<float>(y);
        const float *dT = F.any_other ? F.dOth.ptr<float>(y) : nullptr;
        if (!c.bg->surface) { /* a uniform background: (I - B) . u / D = I . u / D - B . u / D */
            if (ch == 3) {
                for (int x = 0; x < w; x++)
                    cr[x] = (float)(v[3 * x] * uD[0] + v[3 * x + 1] * uD[1] + v[3 * x + 2] * uD[2] -
                                    base);
                if (K.luma)
                    for (int x = 0; x < w; x++)
                        ca[x] = (float)(v[3 * x] * uA[0] + v[3 * x + 1] * uA[1] +
                                        v[3 * x + 2] * uA[2] - baseA);
            } else
                for (int x = 0; x < w; x++)
                    cr[x] = (float)(v[x] * uD[0] - base);
        } else {
            for (int x = 0; x < w; x++) {
                double b[3];
                c.bg->at(F.roi.x + x + 0.5, F.roi.y + y + 0.5, b);
                double s = 0, sa = 0; /* sa: the colour coverage, needed with luma only */
                for (int k = 0; k < ch; k++) {
                    const double dv = v[(size_t)x * ch + k] - b[k] - K.off[k];
                    s += dv * uD[k];
                    if (K.luma)
                        sa += dv * uA[k];
                }
                cr[x] = (float)s;
                if (K.luma)
                    ca[x] = (float)sa;
            }
        }
        for (int x = 0; x < w; x++) {
            float ww = 0;
            if (o[x])
                ww = 1;
            else if (!ot[x] && dO[x] <= r + 0.01f) {
                float dt = dT ? dT[x] : 1e9f;
                ww = dO[x] < dt - 0.01f ? 1.f : (dO[x] <= dt + 0.01f ? 0.5f : 0.f);
            }
            wr[x] = ww;
            F.wsum += ww;
        }
    }
}

/* Whether the coverage c is flat at (x, y): the slope of its 3 x 3 means across the pixel
 * below 0.1 per px (a cast shadow's ramp; a blurred edge slopes more steeply towards the
 * particle, 0.22 at coverage 0.3 for a blur of 1.5 px). */
bool flat(const cv::Mat &c, int x, int y)
{
    const double FLAT = 0.1;
    const int w = c.cols, h = c.rows;
    auto mean3 = [&](int cx, int cy) {
        double s = 0;
        int n = 0;
        for (int yy = std::max(cy - 1, 0); yy <= std::min(cy + 1, h - 1); yy++)
            for (int xx = std::max(cx - 1, 0); xx <= std::min(cx + 1, w - 1); xx++) {
                s += c.at<float>(yy, xx);
                n++;
            }
        return s / n;
    };
    const int x0 = std::max(x - 1, 0), x1 = std::min(x + 1, w - 1), y0 = std::max(y - 1, 0),
              y1 = std::min(y + 1, h - 1);
    if (x1 == x0 || y1 == y0)
        return false;
    const double gx = (mean3(x1, y) - mean3(x0, y)) / (x1 - x0),
                 gy = (mean3(x, y1) - mean3(x, y0)) / (y1 - y0);
    return gx * gx + gy * gy < FLAT * FLAT;
}

/* Whether pixel (x, y) of the frame has a shadow's colour: the tray's there darkened, I =
 * k T with k in [0.2, 0.95] and, in colour, I within the shadow tolerance (plus the noise
 * of one unsmoothed pixel) of the line through T. A particle's rim lighter than the tray
 * or of another hue is no shadow. */
bool shadow_coloured(const measure_ctx &c, const frame &F, const colours &K, int x, int y)
{
    double t[3];
    c.bg->at(F.roi.x + x + 0.5, F.roi.y + y + 0.5, t);
    for (int k = 0; k < F.ch; k++)
        t[k] += K.off[k];
    double kk, r;
    shadow_of(F.f.ptr<float>(y) + (size_t)x * F.ch, t, F.ch, kk, r);
    return kk >= 0.2 && kk <= 0.95 && r <= c.shadow_eps + 2 * std::sqrt(3.0) * c.noise;
}

/* Whether a cast shadow lies beside the particle: at least 8 % of its pixels within 6 px
 * of its edge and those within r + 3.5 px outside it (away from other blobs) on a plateau
 * of coverage between 0.12 and 0.8 (neither tray nor particle; the blob holds its shadow
 * where the threshold took it in; a blurred edge's tail is not flat) in a shadow's colour
 * (shadow_coloured). */
bool shadow_plateau(const measure_ctx &c, const frame &F, const colours &K)
{
    const int r = c.ring;
    size_t n = 0, shade = 0;
    for (int y = 0; y < F.h; y++) {
        const float *dO = F.dOwn.ptr<float>(y), *ca = F.covA.ptr<float>(y);
        const float *dT = F.any_other ? F.dOth.ptr<float>(y) : nullptr;
        const unsigned char *o = F.own.ptr<unsigned char>(y);
        const float *di = F.dIn.ptr<float>(y);
        for (int x = 0; x < F.w; x++) {
            if (!((o[x] && di[x] < 6.0f) || (!o[x] && dO[x] <= r + 3.5f)) || (dT && dT[x] <= 2.5f))
                continue;
            n++;
            shade += ca[x] > 0.12f && ca[x] < 0.8f && flat(F.covA, x, y) &&
                     shadow_coloured(c, F, K, x, y);
        }
    }
    return n > 0 && shade >= 0.08 * n;
}

/* The coverage against a local background field (cast shadows, uneven trays): B(x) the
 * mean colour of the background-like pixels within about 2 px (Gaussian weights), those
 * whose coverage against the tray is below 0.8 on a gentle slope (a shadow's penumbra is
 * wide, a particle's edge steep) outside the particle's core (most of the 5 x 5 pixels
 * round them below 0.8); then every pixel's coverage
 * (I - B(x)) . (F - B(x)) / |F - B(x)|^2, in the luma where the edges are located there.
 * A pixel at the particle's edge beside its shadow is measured against the shadow, one in
 * the shadow reads 0. Where no background-like pixel is near, the tray's model stays. */
void field_coverage(const frame &F, const colours &K, const double *tray)
{
    const int w = F.w, h = F.h, ch = F.ch;
    /* the particle's core: coverage 0.8 and more; a background-like pixel has fewer than
     * half of its 5 x 5 neighbours there */
    cv::Mat core = F.covA >= 0.8f, share;
    cv::boxFilter(core, share, CV_32F, cv::Size(5, 5), cv::Point(-1, -1), true,
                  cv::BORDER_REPLICATE);
    cv::Mat bgm = cv::Mat::zeros(h, w, CV_32F);
    for (int y = 0; y < h; y++) {
        const float *cr = F.covA.ptr<float>(y), *sh = share.ptr<float>(y);
        float *b = bgm.ptr<float>(y);
        for (int x = 0; x < w; x++) {
            if (!(cr[x] < 0.8f) || sh[x] >= 0.5f * 255)
                continue;
            if (flat(F.covA, x, y))
                b[x] = 1.f;
        }
    }
    /* the background-like pixels' colours, smoothed over about a pixel where they are
     * (den > 0.3), then carried to every other pixel from the nearest such one: at the
     * particle's edge beside its shadow, the shadow's colour next to it, not an average
     * that reaches the lit tray beyond */
    cv::Mat den;
    std::vector<cv::Mat> planes;
    cv::split(F.f, planes);
    cv::GaussianBlur(bgm, den, cv::Size(0, 0), 1.0, 1.0, cv::BORDER_REPLICATE);
    std::vector<cv::Mat> nb((size_t)ch);
    for (int k = 0; k < ch; k++) {
        cv::Mat t = planes[(size_t)k].mul(bgm);
        cv::GaussianBlur(t, nb[(size_t)k], cv::Size(0, 0), 1.0, 1.0, cv::BORDER_REPLICATE);
    }
    cv::Mat known = den > 0.3f, far, lab;
    if (cv::countNonZero(known) == 0)
        return;
    cv::distanceTransform(~known, far, lab, cv::DIST_L2, 3, cv::DIST_LABEL_PIXEL);
    /* the label of each known pixel: its colour */
    std::vector<cv::Vec3f> col(1, cv::Vec3f(0, 0, 0));
    {
        std::vector<int> seen;
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++)
                if (known.at<unsigned char>(y, x)) {
                    const int l = lab.at<int>(y, x);
                    if ((int)col.size() <= l)
                        col.resize((size_t)l + 1);
                    cv::Vec3f c3(0, 0, 0);
                    for (int k = 0; k < ch; k++)
                        c3[k] = nb[(size_t)k].at<float>(y, x) / den.at<float>(y, x);
                    col[(size_t)l] = c3;
                }
    }
    const double lw[3] = {0.114, 0.587, 0.299};
    for (int y = 0; y < h; y++) {
        const float *v = F.f.ptr<float>(y);
        cv::Mat cov = F.cov, covA = F.covA; /* headers: the data are the frame's */
        float *cr = cov.ptr<float>(y), *ca = covA.ptr<float>(y);
        for (int x = 0; x < w; x++) {
            double b[3];
            const int l = lab.at<int>(y, x);
            for (int k = 0; k < ch; k++)
                b[k] = l > 0 && l < (int)col.size() ? col[(size_t)l][k] : tray[k];
            double num_a = 0, den_a = 0;
            for (int k = 0; k < ch; k++) {
                const double d = K.fg[k] - b[k];
                num_a += (v[(size_t)x * ch + k] - b[k]) * d;
                den_a += d * d;
            }
            const float a = den_a > 1e-12 ? (float)(num_a / den_a) : ca[x];
            if (K.luma) {
                double yi = 0, yb = 0, yf = 0;
                for (int k = 0; k < 3; k++) {
                    yi += lw[k] * v[(size_t)x * 3 + k];
                    yb += lw[k] * b[k];
                    yf += lw[k] * K.fg[k];
                }
                ca[x] = a;
                cr[x] = std::fabs(yf - yb) > 1e-9 ? (float)((yi - yb) / (yf - yb)) : cr[x];
            } else {
                ca[x] = a;
                cr[x] = a;
            }
        }
    }
}

/* What the edge pixels give besides the boundary points (S.pts) and the 0.5 crossings
 * between pixel centres (S.half): the count of edge pixels on a slope. */
struct edges {
    double nedge_sloped = 0;
};

/* The area and moments from the area coverage, and a boundary point from every edge
 * pixel: for a straight edge with unit outward normal n (from the coverage gradient), a
 * pixel's coverage c is a known function of the signed distance of its centre from the
 * edge, inverted here (exact for the box-filtered half-plane). Where noisy, the
 * candidates (coverage in (0.02, 0.98)) keep their normals, coverages and pixels in S for
 * select_points; else the edge pixels are those with coverage in (0.1, 0.9). */
void edge_points(const frame &F, scratch &S, bool noisy, moments &m, edges &E)
{
    const int w = F.w, h = F.h;
    const cv::Mat &cov = F.cov, &covA = F.covA, &wgt = F.wgt;
    std::vector<cv::Point2f> &pts = S.pts, &half = S.half;
    half.clear();
    S.nrm.clear();
    S.cval.clear();
    S.pix.clear();
    const double CLO = noisy ? 0.02 : 0.1;
    auto cv_at = [&](int yy,
                     int xx) { /* replicated border */
                               return (double)cov.at<float>(std::min(std::max(yy, 0), h - 1),
                                                            std::min(std::max(xx, 0), w - 1));
    };
    for (int y = 0; y < h; y++) {
        const float *wr = wgt.ptr<float>(y), *cr = cov.ptr<float>(y), *ca = covA.ptr<float>(y);
        for (int x = 0; x < w; x++) {
            if (wr[x] == 0)
                continue;
            double px = F.roi.x + x + 0.5, py = F.roi.y + y + 0.5;
            m.area += wr[x] * ca[x];
            double cc = std::min(std::max((double)ca[x], 0.0), 1.0) * wr[x];
            m.m0 += cc;
            m.sx += cc * px;
            m.sy += cc * py;
            m.mxx += cc * px * px;
            m.myy += cc * py * py;
            m.mxy += cc * px * py;
            double cv_ = cr[x];
            if (x + 1 < w && wr[x + 1] > 0) {
                double a = cv_, bb = cr[x + 1];
                if ((a - 0.5) * (bb - 0.5) < 0)
                    half.push_back(cv::Point2f((float)(px + (0.5 - a) / (bb - a)), (float)py));
            }
            if (y + 1 < h && wgt.at<float>(y + 1, x) > 0) {
                double a = cv_, bb = cov.at<float>(y + 1, x);
                if ((a - 0.5) * (bb - 0.5) < 0)
                    half.push_back(cv::Point2f((float)px, (float)(py + (0.5 - a) / (bb - a))));
            }
            if (cv_ > CLO && cv_ < 1 - CLO) {
                /* 3x3 Sobel (8 x the derivative), only where it is needed (edge pixels) */
                double gx = (cv_at(y - 1, x + 1) + 2 * cv_at(y, x + 1) + cv_at(y + 1, x + 1) -
                             cv_at(y - 1, x - 1) - 2 * cv_at(y, x - 1) - cv_at(y + 1, x - 1)) /
                            8,
                       gy = (cv_at(y + 1, x - 1) + 2 * cv_at(y + 1, x) + cv_at(y + 1, x + 1) -
                             cv_at(y - 1, x - 1) - 2 * cv_at(y - 1, x) - cv_at(y - 1, x + 1)) /
                            8;
                /* sqrt, not hypot: coverages are small numbers, no overflow */
                double gn = std::sqrt(gx * gx + gy * gy);
                /* edge pixels for the edge width: not those that noise alone takes out of
                 * (0.1, 0.9) where the coverage is flat */
                if (cv_ > 0.1 && cv_ < 0.9 && gn > 0.05)
                    E.nedge_sloped += wr[x];
                if (gn > 0.2) {
                    double nx = -gx / gn, ny = -gy / gn;
                    double a = std::max(std::fabs(nx), std::fabs(ny));
                    double b = std::min(std::fabs(nx), std::fabs(ny));
                    double depth = edge_depth(cv_, a, b); /* centre's depth inside */
                    pts.push_back(cv::Point2f((float)(px + depth * nx), (float)(py + depth * ny)));
                    if (noisy) {
                        S.nrm.push_back(cv::Point2f((float)nx, (float)ny));
                        S.cval.push_back((float)cv_);
                        S.pix.push_back(y * w + x);
                    }
                }
            }
        }
    }
}

/* A box-filtered (sharp) edge has about one pixel with 0.1 < c < 0.9 per pixel of
 * outline; a blurred one more. Only pixels on a slope are counted: noise alone puts flat
 * pixels into (0.1, 0.9). Where the edge is blurred the box model does not hold, and the
 * 0.5 level (interpolated between pixel centres) is used instead: a symmetric blur leaves
 * it on a straight edge. The hull of the crossings is needed only if the edge can be
 * blurred: its perimeter is at least that of the polygon of the crossings extreme in 8
 * directions (inscribed in it), so a count of edge pixels up to 1.6 times that polygon's
 * perimeter says "sharp" without the hull. Where blurred, swaps the crossings into
 * S.pts and returns true, sigma the blur estimated from the edge width (the width of the
 * band 0.1 < c < 0.9 is 2.563 sigma for a Gaussian-blurred box-filtered edge, variance
 * sigma^2 + 1/12). */
bool blurred_edge(scratch &S, double nedge_sloped, double &sigma)
{
    std::vector<cv::Point2f> &half = S.half;
    if (!(half.size() >= 3 && nedge_sloped > 1.6 * (1 - 1e-9) * inscribed_perimeter(half)))
        return false;
    std::vector<cv::Point2f> hh;
    cv::convexHull(half, hh, false, true);
    double p0 = hull_perimeter(hh);
    if (!(p0 > 0 && nedge_sloped / p0 > 1.6))
        return false;
    double se = nedge_sloped / p0 / 2.563;
    sigma = std::sqrt(std::max(se * se - 1.0 / 12, 0.0));
    S.pts.swap(half);
    return true;
}

/* The sub-pixel hull's corrections: corners restored (sharpen_corners; checked against
 * the pixels on sharp edges that are not noisy), the blurred interior's area factor, and
 * the curvature corrections of sharp and of blurred smooth outlines. */
void correct_hull(const measure_ctx &c, const frame &F, const colours &K, scratch &S,
                  double blur_sigma, double noise_c, part_flags &fl, double &area, fc_particle &out,
                  std::vector<cv::Point2f> &hull)
{
    const bool blurred = fl.blurred, noisy = fl.noisy;
    /* a trial build that checked noisy ones too rejected true corners there */
    const cov_view view{S.cov.data(), S.wgt.data(), F.w, F.h, (double)F.roi.x, (double)F.roi.y};
    bool restored = false;
    hull = sharpen_corners(hull, S.pts, blur_sigma, noisy || blurred ? nullptr : &view, noise_c,
                           restored);
    /* the own colour of a blurred particle, taken from pixels the blur reaches, lies short
     * of the true one by the factor m (blurred_interior), and the coverage sum reads 1 / m
     * too high. The area is multiplied by m; the outline, located at the coverage's 0.5
     * level with the same colour, keeps the law its blurred-curvature factor was fitted
     * with. */
    if (blurred && blur_sigma > 0 && hull.size() >= 3) {
        const double m =
            blurred_interior(hull, std::sqrt(blur_sigma * blur_sigma + 1.0 / 12), S.own.data(),
                             S.dIn.data(), K.fg_thr, K.fg_all_own, F.w, F.h, F.roi.x, F.roi.y);
        area *= m;
        out.area_px = area;
    }
    /* not on blurred outlines (the 0.5 level moves inward by another law, below) nor on
     * noisy ones (noise adds turning to the hull) */
    if (c.curvature && !noisy && !blurred) {
        size_t moved = 0;
        hull = curvature_correct(hull, FC_IMAGE_CURVATURE_BETA, moved);
        fl.curved = moved > 0;
    }
    /* A blur of sigma moves the 0.5 level of a curved edge inward by about sigma^2 k / 2
     * (k its curvature), and the hull's perimeter by sigma^2 / 2 times the integral of k^2
     * over the outline. So a smooth outline (no corner restored) is offset outward as a
     * whole, by F J pi sigma^2 / P, which adds 2 F J pi^2 sigma^2 / P to its perimeter, J
     * the integral of k^2 of the ellipse of the particle's moments relative to a circle's
     * (ellipse_k2). The factor F = K - C sigma (FC_IMAGE_BLUR_CURVATURE_K, _C) is fitted on
     * blurred ellipses of 0.7 to 1.5 px and at least 3 sigma in equivalent radius
     * (tools/curvature_fit.sh) and applied where it was fitted. An outline with restored
     * corners is left as it is: its curvature lies in the corners. */
    if (c.curvature && blurred && !restored && hull.size() >= 3 && blur_sigma > 0 && area > 0) {
        const double P0 = hull_perimeter(hull), s2 = blur_sigma * blur_sigma,
                     factor = FC_IMAGE_BLUR_CURVATURE_K - FC_IMAGE_BLUR_CURVATURE_C * blur_sigma;
        if (P0 > 0 && factor > 0 && area >= PI * 9 * s2) { /* R >= 3 sigma: as fitted */
            hull = offset_hull(hull, factor * ellipse_k2(out.aspect_ratio) * PI * s2 / P0);
            fl.curved = true;
        }
    }
}

/* A closed polygon's area and centroid (the shoelace formula). */
void traced_measure(const std::vector<cv::Point2f> &q, double &area, double &cx, double &cy)
{
    double a = 0, sx = 0, sy = 0;
    for (size_t i = 0, n = q.size(); i < n; i++) {
        const cv::Point2f &u = q[i], &v = q[(i + 1) % n];
        const double x = (double)u.x * v.y - (double)v.x * u.y;
        a += x;
        sx += (u.x + v.x) * x;
        sy += (u.y + v.y) * x;
    }
    area = std::fabs(a) / 2;
    if (a != 0) {
        cx = sx / (3 * a);
        cy = sy / (3 * a);
    }
}

/* The sub-pixel path: coverage, area, moments and boundary points; fills fl's blurred and
 * noisy flags, the blur sigma and the coverage noise. */
void subpixel_measure(const measure_ctx &c, const part &p, scratch &S, frame &F, colours &K,
                      moments &m, part_flags &fl, double &blur_sigma, double &noise_c,
                      std::vector<double> *outline)
{
    masks_and_distances(c, p, S, F);
    F.wgt = cv::Mat(F.h, F.w, CV_32F, scratch::sized(S.wgt, F.npx));
    F.cov = cv::Mat(F.h, F.w, CV_32F, scratch::sized(S.cov, F.npx));
    /* in the scratch buffer: a cv::Mat of another size would be allocated afresh for
     * every particle, and from 128 kB on by mmap, page by page */
    F.f = cv::Mat(F.h, F.w, CV_32FC(F.ch), scratch::sized(S.fbuf, F.npx * (size_t)F.ch));
    (*c.img)(F.roi).convertTo(F.f, CV_32F, c.scale);
    own_colour(F, K);
    local_background(c, F, K);
    coverage_direction(c, p, K, F.ch, false);
    coverage_maps(c, K, S, F);
    /* a cast shadow in the blob: measured by the colour the shadow does not change, or
     * against the shadow */
    if (c.shadows && shadow_plateau(c, F, K)) {
        if (F.ch == 3) {
            coverage_direction(c, p, K, F.ch, true);
            if (K.chroma)
                coverage_maps(c, K, S, F);
        }
        if (!K.chroma) {
            double tray[3];
            c.bg->at(p.box.x + p.box.width / 2.0, p.box.y + p.box.height / 2.0, tray);
            for (int k = 0; k < F.ch; k++)
                tray[k] += K.off[k];
            field_coverage(F, K, tray);
            fl.field = true;
        }
        fl.traced = trace_outline(F.covA, F.own, F.dIn, cv::Point2d(F.roi.x, F.roi.y), S.traced);
    }
    fl.luma = K.luma;
    fl.chroma = K.chroma;
    if (outline && fl.traced)
        *outline = keep_outline(S.traced, cv::Point2f(0, 0));
    else if (outline) { /* the 0.5 level of this particle's own coverage */
        cv::Mat g = cv::Mat::zeros(F.h, F.w, CV_32F);
        F.cov.copyTo(g, F.wgt > 0);
        *outline = keep_outline(iso_outline(g), cv::Point2f(F.roi.x + 0.5f, F.roi.y + 0.5f));
    }
    /* the coverage noise: the background's noise over this particle's contrast D. Above
     * NOISY the boundary points are chosen by their neighbours (select_points) from the
     * candidates with coverage in (0.02, 0.98); below, by their own coverage in (0.1,
     * 0.9) (the 1 % noise scenes of tools/accuracy.sh have a coverage noise of about 0.02
     * and no measurable bias from it; the 3 % one 0.06) */
    const double NOISY = 0.03;
    noise_c = c.noise / K.D;
    bool noisy =
        c.edge_select == FC_IMAGE_ON || (c.edge_select == FC_IMAGE_AUTO && noise_c > NOISY);
    edges E;
    edge_points(F, S, noisy, m, E);
    fl.blurred = blurred_edge(S, E.nedge_sloped, blur_sigma);
    fl.sigma = blur_sigma;
    noisy = noisy && !fl.blurred; /* the 0.5 level replaced the points */
    if (noisy)
        select_points(S, F.w, F.h, F.roi.tl(), S.pts);
    fl.noisy = noisy;
    if (S.pts.size() < 3) {
        S.pts.clear();
        for (int y = 0; y < F.h; y++)
            for (int x = 0; x < F.w; x++)
                if (F.own.at<unsigned char>(y, x))
                    for (int k = 0; k < 4; k++)
                        S.pts.push_back(cv::Point2f((float)(F.roi.x + x + (k & 1)),
                                                    (float)(F.roi.y + y + (k >> 1))));
    }
}

/* The centroid and aspect ratio from the moments, and the area (the coverage's, else the
 * pixels' m0). */
double moment_figures(moments &m, fc_particle &out)
{
    if (!(m.m0 > 0))
        m.m0 = 1e-12;
    double cx = m.sx / m.m0, cy = m.sy / m.m0;
    out.cx_px = cx;
    out.cy_px = cy;
    double area = m.area;
    if (!(area > 0))
        area = m.m0;
    out.area_px = area;
    double vxx = m.mxx / m.m0 - cx * cx, vyy = m.myy / m.m0 - cy * cy, vxy = m.mxy / m.m0 - cx * cy;
    double tr = vxx + vyy,
           det = std::sqrt(std::max(0.0, (vxx - vyy) * (vxx - vyy) / 4 + vxy * vxy));
    double l1 = tr / 2 + det, l2 = tr / 2 - det;
    out.aspect_ratio = l2 > 1e-12 ? std::sqrt(l1 / l2) : 1.0;
    return area;
}

/* The hull's figures: perimeter (at least the circle's of the area), area (at least the
 * particle's), solidity, Feret diameters; the equivalent diameter, the shape factor, the
 * Miles-Lantuejoul weight; whether the particle is degenerate. */
void hull_figures(const measure_ctx &c, const part &p, const frame &F, const colours &K,
                  double area, const std::vector<cv::Point2f> &hull, fc_particle &out,
                  part_flags &fl)
{
    const int W = c.img->cols, H = c.img->rows, r = c.ring;
    double P = hull.size() >= 2 ? hull_perimeter(hull) : 0;
    double Ph = std::sqrt(4 * PI * area);
    fl.raised = false;
    if (!(P >= Ph)) {
        P = Ph;
        fl.raised = true;
    }
    out.hull_perimeter_px = P;
    /* the hull contains the particle: where the boundary points' hull encloses less than
     * the coverage area (noise; within 1 % on clean scenes) the area is its least area */
    out.hull_area_px = hull.size() >= 3 ? hull_area(hull) : 0;
    fl.hull_raised = false;
    if (out.hull_area_px < area && area > 0) {
        out.hull_area_px = area;
        fl.hull_raised = true;
    }
    out.solidity = out.hull_area_px > 0 ? area / out.hull_area_px : 1.0;
    feret(hull, out.feret_max_px, out.feret_min_px);
    out.eq_diameter_px = std::sqrt(4 * area / PI);
    out.shape_factor = P / Ph;
    /* Miles-Lantuejoul: the kept zone is the box grown by the ring on every side */
    double zw = p.box.width + 2.0 * r - 1, zh = p.box.height + 2.0 * r - 1;
    out.weight = p.border ? 0.0 : ((double)W * H) / ((W - zw) * (H - zh));
    const double v[] = {
        out.cx_px,          out.cy_px,        out.area_px,      out.hull_perimeter_px,
        out.hull_area_px,   out.solidity,     out.feret_max_px, out.feret_min_px,
        out.eq_diameter_px, out.aspect_ratio, out.shape_factor, out.weight};
    for (double x : v)
        fl.degenerate = fl.degenerate || !std::isfinite(x);
    fl.degenerate = fl.degenerate || !(area > 0) ||
                    (c.subpixel &&
                     (K.contrast < 0.5 * c.threshold || area < 0.25 * p.npx || area > 2 * F.wsum));
}

} // namespace

void measure_part(const measure_ctx &c, const part &p, fc_particle &out,
                  std::vector<cv::Point2f> &hull, part_flags &fl, std::vector<double> *outline)
{
    fl = part_flags{false, false, false, false, false, false, false, false, false, false, 0.0};
    const cv::Mat &img = *c.img;
    const int W = img.cols, H = img.rows;
    const int r = c.ring;
    const int margin = r + 4; /* the ring, then a band for the local background */
    frame F;
    F.roi = cv::Rect(p.box.x - margin, p.box.y - margin, p.box.width + 2 * margin,
                     p.box.height + 2 * margin);
    F.roi &= cv::Rect(0, 0, W, H);
    F.w = F.roi.width;
    F.h = F.roi.height;
    F.ch = img.channels();
    F.npx = (size_t)F.w * F.h;
    thread_local scratch S;
    struct trim_at_exit {
        ~trim_at_exit()
        {
            S.trim();
        }
    } trim_after;
    F.own = cv::Mat(F.h, F.w, CV_8U, scratch::sized(S.own, F.npx));
    F.own.setTo(0);
    p.mask.copyTo(F.own(cv::Rect(p.box.x - F.roi.x, p.box.y - F.roi.y, p.box.width, p.box.height)));

    std::memset(&out, 0, sizeof out);
    double noise_c = 0;    /* the coverage noise: background noise / contrast (sub-pixel) */
    double blur_sigma = 0; /* estimated from the edge width where the edge is blurred */
    out.bbox_x = p.box.x;
    out.bbox_y = p.box.y;
    out.bbox_w = p.box.width;
    out.bbox_h = p.box.height;
    out.split = p.split;
    out.border = p.border;

    S.pts.clear();
    colours K;
    moments m;
    if (!c.subpixel) {
        pixel_moments(F, m, S.pts);
        if (outline) {
            cv::Mat g;
            F.own.convertTo(g, CV_32F, 1.0 / 255);
            *outline = keep_outline(iso_outline(g), cv::Point2f(F.roi.x + 0.5f, F.roi.y + 0.5f));
        }
    } else {
        subpixel_measure(c, p, S, F, K, m, fl, blur_sigma, noise_c, outline);
    }
    double area = moment_figures(m, out);
    if (fl.traced) { /* the traced outline's own area, centroid and hull */
        traced_measure(S.traced, area, out.cx_px, out.cy_px);
        out.area_px = area;
        cv::convexHull(S.traced, hull, false, true);
    } else {
        cv::convexHull(S.pts, hull, false, true);
        if (c.subpixel)
            correct_hull(c, F, K, S, blur_sigma, noise_c, fl, area, out, hull);
    }
    hull_figures(c, p, F, K, area, hull, out, fl);
}

} // namespace fc_img

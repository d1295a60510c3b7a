/* feedcov image front end: the sub-pixel measurement of one particle. GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>
#include <vector>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include "image_impl.hpp"
#include "measure/measure.hpp"

namespace fc_img
{

/* Measures one part: coverage area, centroid, moments, sub-pixel hull. */
void measure_part(const measure_ctx &c, const part &p, fc_particle &out,
                  std::vector<cv::Point2f> &hull, part_flags &fl, std::vector<double> *outline)
{
    bool &raised = fl.raised, &blurred = fl.blurred, &noisy = fl.noisy;
    fl = part_flags{false, false, false, false, false, 0.0};
    const cv::Mat &img = *c.img;
    const int W = img.cols, H = img.rows, ch = img.channels();
    const int r = c.ring;
    const int margin = r + 4; /* the ring, then a band for the local background */
    cv::Rect roi(p.box.x - margin, p.box.y - margin, p.box.width + 2 * margin,
                 p.box.height + 2 * margin);
    roi &= cv::Rect(0, 0, W, H);
    const int w = roi.width, h = roi.height;
    thread_local scratch S;
    struct trim_at_exit {
        ~trim_at_exit()
        {
            S.trim();
        }
    } trim_after;
    const size_t npx = (size_t)w * h;
    cv::Mat own(h, w, CV_8U, scratch::sized(S.own, npx));
    own.setTo(0);
    p.mask.copyTo(own(cv::Rect(p.box.x - roi.x, p.box.y - roi.y, p.box.width, p.box.height)));

    std::memset(&out, 0, sizeof out);
    blurred = false;
    noisy = false;
    double noise_c = 0;    /* the coverage noise: background noise / contrast (sub-pixel) */
    double blur_sigma = 0; /* estimated from the edge width where the edge is blurred */
    out.bbox_x = p.box.x;
    out.bbox_y = p.box.y;
    out.bbox_w = p.box.width;
    out.bbox_h = p.box.height;
    out.split = p.split;
    out.border = p.border;

    std::vector<cv::Point2f> &pts = S.pts; /* boundary points */
    pts.clear();
    float fg_thr = 0;        /* the own colour's pixels: at least fg_thr inside the mask, */
    bool fg_all_own = false; /* or all of it */
    double area = 0, sx = 0, sy = 0, mxx = 0, myy = 0, mxy = 0, m0 = 0;
    if (!c.subpixel) {
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++)
                if (own.at<unsigned char>(y, x)) {
                    double px = roi.x + x + 0.5, py = roi.y + y + 0.5;
                    area += 1;
                    sx += px;
                    sy += py;
                    mxx += px * px;
                    myy += py * py;
                    mxy += px * py;
                    pts.push_back(cv::Point2f((float)px, (float)py));
                }
        m0 = area;
        if (outline) {
            cv::Mat g;
            own.convertTo(g, CV_32F, 1.0 / 255);
            *outline = keep_outline(iso_outline(g), cv::Point2f(roi.x + 0.5f, roi.y + 0.5f));
        }
    } else {
        /* the other blobs' pixels (the mask's, not this particle's), cut where this blob
         * was split */
        cv::Mat others(h, w, CV_8U, scratch::sized(S.others, npx));
        unsigned char seen = 0; /* masks hold 0 and 255: m & ~o, vectorised */
        for (int y = 0; y < h; y++) {
            const unsigned char *m = c.mask->ptr<unsigned char>(roi.y + y) + roi.x;
            const unsigned char *o = own.ptr<unsigned char>(y);
            unsigned char *t = others.ptr<unsigned char>(y);
            for (int x = 0; x < w; x++) {
                t[x] = (unsigned char)(m[x] & ~o[x]);
                seen |= t[x];
            }
        }
        bool anyOther = seen != 0;
        if (p.blob >= 0) {
            for (const auto &cut : (*c.blob_cuts)[(size_t)p.blob])
                cv::line(others, cut.first - roi.tl(), cut.second - roi.tl(), cv::Scalar(0), 1,
                         cv::LINE_4);
            anyOther = cv::countNonZero(others) > 0;
        }
        /* distances to this particle, to the other blobs, and inside this particle */
        cv::Mat dOwn(h, w, CV_32F, scratch::sized(S.dOwn, npx)),
            dOth(h, w, CV_32F, scratch::sized(S.dOth, npx)),
            dIn(h, w, CV_32F, scratch::sized(S.dIn, npx));
        {
            float *outs[3] = {dOwn.ptr<float>(), dOth.ptr<float>(), dIn.ptr<float>()};
            chamfer3(own.ptr<unsigned char>(), anyOther ? others.ptr<unsigned char>() : nullptr,
                     own.step, w, h, outs,
                     scratch::sized(S.temp, (size_t)3 * (w + 2) * (h + 2) + 3 * (size_t)w));
        }
        /* per-pixel weight in this particle: 1 own, ring pixels nearer to it than to any
         * other blob, 0.5 on ties */
        cv::Mat wgt(h, w, CV_32F, scratch::sized(S.wgt, npx)),
            cov(h, w, CV_32F, scratch::sized(S.cov, npx));
        /* in the scratch buffer: a cv::Mat of another size would be allocated afresh for
         * every particle, and from 128 kB on by mmap, page by page */
        cv::Mat f(h, w, CV_32FC(ch), scratch::sized(S.fbuf, npx * (size_t)ch));
        img(roi).convertTo(f, CV_32F, c.scale);
        /* the particle's own colour: mean over pixels at least 2.5 px inside the mask
         * (1.5 px, or all of it, for small particles) */
        const float *din = dIn.ptr<float>();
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
        fg_thr = thr;
        fg_all_own = all_own;
        double fg[3] = {0, 0, 0}, bgc[3];
        int nin = 0;
        for (int y = 0; y < h; y++) {
            const float *di = dIn.ptr<float>(y);
            const unsigned char *o = own.ptr<unsigned char>(y);
            for (int x = 0; x < w; x++)
                if (all_own ? o[x] != 0 : di[x] >= thr) {
                    const float *v = f.ptr<float>(y) + (size_t)x * ch;
                    for (int k = 0; k < ch; k++)
                        fg[k] += v[k];
                    nin++;
                }
        }
        for (int k = 0; k < ch; k++)
            fg[k] /= std::max(nin, 1);
        /* local background: the mean departure from the background model over a band
         * beyond the ring (r+1 < distance <= r+3.5 px, away from other blobs), so that the
         * quantised median, shading and lighting residues do not bias the coverage */
        double off[3] = {0, 0, 0};
        int nband = 0;
        for (int y = 0; y < h; y++) {
            const float *v = f.ptr<float>(y);
            const float *dO = dOwn.ptr<float>(y);
            const float *dT = anyOther ? dOth.ptr<float>(y) : nullptr;
            for (int x = 0; x < w; x++) {
                if (!(dO[x] > r + 1.0f && dO[x] <= r + 3.5f) || (dT && dT[x] <= 2.5f))
                    continue;
                if (c.bg->surface) {
                    double b[3];
                    c.bg->at(roi.x + x + 0.5, roi.y + y + 0.5, b);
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
        c.bg->at(p.box.x + p.box.width / 2.0, p.box.y + p.box.height / 2.0, bgc);
        for (int k = 0; k < ch; k++)
            bgc[k] += off[k];
        double u[3] = {0, 0, 0}, D = 0;
        for (int k = 0; k < ch; k++)
            D += (fg[k] - bgc[k]) * (fg[k] - bgc[k]);
        D = std::sqrt(D);
        if (!(D > 1e-9))
            D = std::max(c.threshold, 1e-6);
        for (int k = 0; k < ch; k++)
            u[k] = (fg[k] - bgc[k]) / D;
        /* the coverage (I - B) . u / D, with one division per particle, not per pixel */
        double uD[3] = {u[0] / D, u[1] / D, u[2] / D}, base = 0;
        /* A JPEG with subsampled chroma (4:2:0) blurs the colour edges: its chroma is
         * upsampled from half resolution, while the luma keeps the full one. The edges
         * are then located in the luma's coverage (I - B) . w / (F - B) . w, w the luma
         * weights; area and moments still come from the colour coverage, whose sum a blur
         * does not change and whose noise is lower (uA, baseA). Only where the luma
         * contrast is at least a quarter of the colour distance (a flake that differs
         * from the background in hue alone has none): 0.1 to 0.3 gave the same figures
         * on colour JPEG scenes (feedcov_synth --colour, 4:2:0; trial builds). The 24 Mpx bench's
         * ellipses read +0.21 % in hull perimeter from the colour coverage, +0.04 % so. */
        double uA[3] = {uD[0], uD[1], uD[2]}, baseA = 0; /* the colour coverage */
        bool luma = false;
        if (c.luma && ch == 3) {
            const double lw[3] = {0.114, 0.587, 0.299}; /* B, G, R (JPEG's YCbCr) */
            double dY = 0;
            for (int k = 0; k < 3; k++)
                dY += lw[k] * (fg[k] - bgc[k]);
            if (std::fabs(dY) >= 0.25 * D) {
                luma = true;
                for (int k = 0; k < 3; k++)
                    uD[k] = lw[k] / dY;
                D = std::fabs(dY); /* the contrast the coverage noise is relative to */
            }
        }
        fl.luma = luma;
        if (!c.bg->surface)
            for (int k = 0; k < ch; k++) {
                base += (c.bg->c[k] + off[k]) * uD[k];
                baseA += (c.bg->c[k] + off[k]) * uA[k];
            }
        /* the colour coverage: its own array only where the edges come from the luma */
        cv::Mat covA = luma ? cv::Mat(h, w, CV_32F, scratch::sized(S.covA, npx)) : cov;
        for (int y = 0; y < h; y++) {
            float *wr = wgt.ptr<float>(y), *cr = cov.ptr<float>(y), *ca = covA.ptr<float>(y);
            const float *v = f.ptr<float>(y);
            const unsigned char *o = own.ptr<unsigned char>(y), *ot = others.ptr<unsigned char>(y);
            const float *dO = dOwn.ptr<float>(y);
            const float *dT = anyOther ? dOth.ptr<float>(y) : nullptr;
            if (!c.bg->surface) { /* a uniform background: (I - B) . u / D = I . u / D - B . u / D
                                   */
                if (ch == 3) {
                    for (int x = 0; x < w; x++)
                        cr[x] = (float)(v[3 * x] * uD[0] + v[3 * x + 1] * uD[1] +
                                        v[3 * x + 2] * uD[2] - base);
                    if (luma)
                        for (int x = 0; x < w; x++)
                            ca[x] = (float)(v[3 * x] * uA[0] + v[3 * x + 1] * uA[1] +
                                            v[3 * x + 2] * uA[2] - baseA);
                } else
                    for (int x = 0; x < w; x++)
                        cr[x] = (float)(v[x] * uD[0] - base);
            } else {
                for (int x = 0; x < w; x++) {
                    double b[3];
                    c.bg->at(roi.x + x + 0.5, roi.y + y + 0.5, b);
                    double s = 0, sa = 0; /* sa: the colour coverage, needed with luma only */
                    for (int k = 0; k < ch; k++) {
                        const double dv = v[(size_t)x * ch + k] - b[k] - off[k];
                        s += dv * uD[k];
                        if (luma)
                            sa += dv * uA[k];
                    }
                    cr[x] = (float)s;
                    if (luma)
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
            }
        }
        if (outline) { /* the 0.5 level of this particle's own coverage */
            cv::Mat g = cv::Mat::zeros(h, w, CV_32F);
            cov.copyTo(g, wgt > 0);
            *outline = keep_outline(iso_outline(g), cv::Point2f(roi.x + 0.5f, roi.y + 0.5f));
        }
        std::vector<cv::Point2f> &half = S.half; /* 0.5 crossings */
        half.clear();
        S.nrm.clear();
        S.cval.clear();
        S.pix.clear();
        /* the coverage noise: the background's noise over this particle's contrast D.
         * Above NOISY the boundary points are chosen by their neighbours (select_points)
         * from the candidates with coverage in (0.02, 0.98); below, by their own coverage
         * in (0.1, 0.9) (the 1 % noise scenes of tools/accuracy.sh have a coverage noise
         * of about 0.02 and no measurable bias from it; the 3 % one 0.06) */
        const double NOISY = 0.03;
        noise_c = c.noise / D;
        noisy = c.edge_select == FC_IMAGE_ON || (c.edge_select == FC_IMAGE_AUTO && noise_c > NOISY);
        const double CLO = noisy ? 0.02 : 0.1;
        double nedge_sloped = 0; /* edge pixels (coverage in (0.1, 0.9)) on a slope */
        /* coverage gradient (Sobel: 8 x the derivative) */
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
                double px = roi.x + x + 0.5, py = roi.y + y + 0.5;
                area += wr[x] * ca[x];
                double cc = std::min(std::max((double)ca[x], 0.0), 1.0) * wr[x];
                m0 += cc;
                sx += cc * px;
                sy += cc * py;
                mxx += cc * px * px;
                myy += cc * py * py;
                mxy += cc * px * py;
                /* a boundary point from every edge pixel: for a straight edge with unit
                 * outward normal n (from the coverage gradient), a pixel's coverage c is a
                 * known function of the signed distance of its centre from the edge,
                 * inverted here (exact for the box-filtered half-plane) */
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
                    /* 3x3 Sobel, only where it is needed (edge pixels) */
                    double gx = (cv_at(y - 1, x + 1) + 2 * cv_at(y, x + 1) + cv_at(y + 1, x + 1) -
                                 cv_at(y - 1, x - 1) - 2 * cv_at(y, x - 1) - cv_at(y + 1, x - 1)) /
                                8,
                           gy = (cv_at(y + 1, x - 1) + 2 * cv_at(y + 1, x) + cv_at(y + 1, x + 1) -
                                 cv_at(y - 1, x - 1) - 2 * cv_at(y - 1, x) - cv_at(y - 1, x + 1)) /
                                8;
                    /* sqrt, not hypot (3 % of the run): coverages are small numbers, no overflow */
                    double gn = std::sqrt(gx * gx + gy * gy);
                    /* edge pixels for the edge width: not those that noise alone takes
                     * out of (0.1, 0.9) where the coverage is flat */
                    if (cv_ > 0.1 && cv_ < 0.9 && gn > 0.05)
                        nedge_sloped += wr[x];
                    if (gn > 0.2) {
                        double nx = -gx / gn, ny = -gy / gn;
                        double a = std::max(std::fabs(nx), std::fabs(ny));
                        double b = std::min(std::fabs(nx), std::fabs(ny));
                        double depth = edge_depth(cv_, a, b); /* centre's depth inside */
                        pts.push_back(
                            cv::Point2f((float)(px + depth * nx), (float)(py + depth * ny)));
                        if (noisy) {
                            S.nrm.push_back(cv::Point2f((float)nx, (float)ny));
                            S.cval.push_back((float)cv_);
                            S.pix.push_back(y * w + x);
                        }
                    }
                }
            }
        }
        /* A box-filtered (sharp) edge has about one pixel with 0.1 < c < 0.9 per pixel of
         * outline; a blurred one more. Only pixels on a slope are counted: noise alone
         * puts flat pixels into (0.1, 0.9) (at 3 % noise, a fifth of the particles of
         * tools/accuracy.sh's noise scene counted as blurred). Where the edge is
         * blurred the box model does not hold, and the 0.5
         * level (interpolated between pixel centres) is used instead: a symmetric blur
         * leaves it on a straight edge. */
        /* the hull of the crossings is needed only if the edge can be blurred: its
         * perimeter is at least that of the polygon of the crossings extreme in 8
         * directions (inscribed in it), so a count of edge pixels up to 1.6 times that
         * polygon's perimeter says "sharp" without the hull (the same verdict: most
         * particles; the hull was a ninth of the per-particle time) */
        if (half.size() >= 3 && nedge_sloped > 1.6 * (1 - 1e-9) * inscribed_perimeter(half)) {
            std::vector<cv::Point2f> hh;
            cv::convexHull(half, hh, false, true);
            double p0 = hull_perimeter(hh);
            if (p0 > 0 && nedge_sloped / p0 > 1.6) {
                /* edge pixels per pixel of outline = the width of the band 0.1 < c < 0.9,
                 * 2.563 sigma for a Gaussian-blurred box-filtered edge (variance
                 * sigma^2 + 1/12) */
                double se = nedge_sloped / p0 / 2.563;
                blur_sigma = std::sqrt(std::max(se * se - 1.0 / 12, 0.0));
                pts.swap(half);
                blurred = true;
                fl.sigma = blur_sigma;
            }
        }
        noisy = noisy && !blurred; /* the 0.5 level replaced the points */
        if (noisy)
            select_points(S, w, h, roi.tl(), pts);
        if (pts.size() < 3) {
            pts.clear();
            for (int y = 0; y < h; y++)
                for (int x = 0; x < w; x++)
                    if (own.at<unsigned char>(y, x))
                        for (int k = 0; k < 4; k++)
                            pts.push_back(cv::Point2f((float)(roi.x + x + (k & 1)),
                                                      (float)(roi.y + y + (k >> 1))));
        }
    }
    if (!(m0 > 0))
        m0 = 1e-12;
    double cx = sx / m0, cy = sy / m0;
    out.cx_px = cx;
    out.cy_px = cy;
    if (!(area > 0))
        area = m0;
    out.area_px = area;
    double vxx = mxx / m0 - cx * cx, vyy = myy / m0 - cy * cy, vxy = mxy / m0 - cx * cy;
    double tr = vxx + vyy,
           det = std::sqrt(std::max(0.0, (vxx - vyy) * (vxx - vyy) / 4 + vxy * vxy));
    double l1 = tr / 2 + det, l2 = tr / 2 - det;
    out.aspect_ratio = l2 > 1e-12 ? std::sqrt(l1 / l2) : 1.0;
    cv::convexHull(pts, hull, false, true);
    if (c.subpixel) {
        /* the corners are checked against the pixels on sharp edges that are not noisy (a
         * trial build that checked noisy ones too rejected true corners there: -0.34 %
         * against -0.20 % on the polygons of tools/accuracy.sh's 3 % noise scene) */
        const cov_view view{S.cov.data(), S.wgt.data(), w, h, (double)roi.x, (double)roi.y};
        bool restored = false;
        hull = sharpen_corners(hull, pts, blur_sigma, noisy || blurred ? nullptr : &view, noise_c,
                               restored);
        /* the own colour of a blurred particle, taken from pixels the blur reaches, lies
         * short of the true one by the factor m (blurred_interior), and the coverage sum
         * reads 1 / m too high: +0.51 % at 100-500 px^2 and +3.3 % below 100 px^2 at 1 px
         * (ring 3), +0.78 % at 500-2000 px^2 at 1.7 px (ring 6) before this correction.
         * The area is multiplied by m; the outline, located at the coverage's 0.5 level with
         * the same colour, keeps the law its blurred-curvature factor was fitted with. */
        if (blurred && blur_sigma > 0 && hull.size() >= 3) {
            const double m =
                blurred_interior(hull, std::sqrt(blur_sigma * blur_sigma + 1.0 / 12), S.own.data(),
                                 S.dIn.data(), fg_thr, fg_all_own, w, h, roi.x, roi.y);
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
         * (k its curvature), and the hull's perimeter by sigma^2 / 2 times the integral of
         * k^2 over the outline, which is 4 pi^2 / P for a circle and not much more for a
         * smooth convex outline. Curvature estimated vertex by vertex is too noisy on the
         * 0.5 level's hull (a trial of that over-corrected 500-2000 px^2 ellipses by
         * +0.27 %); so a smooth outline (no corner restored) is offset outward as a whole,
         * by F J pi sigma^2 / P, which adds 2 F J pi^2 sigma^2 / P to its perimeter, J the
         * integral of k^2 of the ellipse of the particle's moments relative to a circle's
         * (ellipse_k2: 1 to 3 for aspect ratios 1 to 3). The factor
         * F = K - C sigma (FC_IMAGE_BLUR_CURVATURE_K, _C) is fitted on blurred ellipses of
         * 0.7 to 1.5 px and at least 3 sigma in equivalent radius, as the sharp
         * correction's beta is (tools/curvature_fit.sh); it takes in the hull's chords
         * across the crossings too (F is 1 for the 0.5 level alone), and is applied where
         * it was fitted. An outline with restored corners is left as it is: its curvature
         * lies in the corners, which the restoration made sharp. */
        if (c.curvature && blurred && !restored && hull.size() >= 3 && blur_sigma > 0 && area > 0) {
            const double P0 = hull_perimeter(hull), s2 = blur_sigma * blur_sigma,
                         factor =
                             FC_IMAGE_BLUR_CURVATURE_K - FC_IMAGE_BLUR_CURVATURE_C * blur_sigma;
            if (P0 > 0 && factor > 0 && area >= PI * 9 * s2) { /* R >= 3 sigma: as fitted */
                hull = offset_hull(hull, factor * ellipse_k2(out.aspect_ratio) * PI * s2 / P0);
                fl.curved = true;
            }
        }
    }
    double P = hull.size() >= 2 ? hull_perimeter(hull) : 0;
    double Ph = std::sqrt(4 * PI * area);
    raised = false;
    if (!(P >= Ph)) {
        P = Ph;
        raised = true;
    }
    out.hull_perimeter_px = P;
    out.hull_area_px = hull.size() >= 3 ? hull_area(hull) : 0;
    out.solidity = out.hull_area_px > 0 ? area / out.hull_area_px : 1.0;
    feret(hull, out.feret_max_px, out.feret_min_px);
    out.eq_diameter_px = std::sqrt(4 * area / PI);
    out.shape_factor = P / Ph;
    /* Miles-Lantuejoul: the kept zone is the box grown by the ring on every side */
    double zw = p.box.width + 2.0 * r - 1, zh = p.box.height + 2.0 * r - 1;
    out.weight = p.border ? 0.0 : ((double)W * H) / ((W - zw) * (H - zh));
}

} // namespace fc_img

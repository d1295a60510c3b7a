/* feedcov image front end: a belt frame, its covered fraction and its connected components
 * (include/feedcov/image.h, fc_image_frame_*). GPL-3.0-or-later.
 *
 * The background, noise and mask come from the measurement's own stages (segment/); then
 * every pixel's coverage in linear light (two passes), summed over the frame (the covered
 * fraction), and the components at its 0.5 level with their areas, digital solidity and
 * edge weights. */
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>
#include <numeric>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "belt_frame.hpp"
#include "image_impl.hpp"
#include "kernel/parallel.hpp"
#include "segment/segment.hpp"

struct fc_image_frame {
    fc_image_frame_report rep;
    std::vector<fc_particle> comps;
};

namespace fc_img
{

namespace
{

double seconds_since(int64 t0)
{
    return (double)(cv::getTickCount() - t0) / cv::getTickFrequency();
}

/* The interior: pixels at least INTERIOR px (chessboard distance) inside the mask (first
 * pass) or inside the half-covered pixels (second pass): 2 sigma or more inside the edge for
 * a camera's blur of sigma <= 1.5 px, where a pixel is covered to 0.98 and more. The edge
 * band: pixels within BAND px (Euclidean) of the nearest interior pixel, INTERIOR + 3 sigma
 * + 0.5 px: the blur's tail outside the edge. */
const int INTERIOR = 3;
const double BAND = 8.0;

/* sRGB-encoded value (0..1) to linear light (IEC 61966-2-1). Light mixes linearly: an edge
 * pixel a fraction c covered has the radiance c P + (1 - c) B, not its encoded value. */
double srgb_linear(double v)
{
    v = std::min(1.0, std::max(0.0, v));
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

/* img (8 or 16 bit, 1 or 3 channels) as float linear light, full scale 1. */
cv::Mat linear_image(const cv::Mat &img)
{
    const int ch = img.channels();
    cv::Mat out(img.rows, img.cols, CV_MAKETYPE(CV_32F, ch));
    if (img.depth() == CV_8U) {
        float lut[256];
        for (int v = 0; v < 256; v++)
            lut[v] = (float)srgb_linear(v / 255.0);
        parallel_ranges(cv::Range(0, img.rows), [&](const cv::Range &r) {
            for (int y = r.start; y < r.end; y++) {
                const unsigned char *s = img.ptr<unsigned char>(y);
                float *d = out.ptr<float>(y);
                for (int i = 0; i < img.cols * ch; i++)
                    d[i] = lut[s[i]];
            }
        });
    } else {
        std::vector<float> lut(65536);
        for (int v = 0; v < 65536; v++)
            lut[(size_t)v] = (float)srgb_linear(v / 65535.0);
        parallel_ranges(cv::Range(0, img.rows), [&](const cv::Range &r) {
            for (int y = r.start; y < r.end; y++) {
                const unsigned short *s = img.ptr<unsigned short>(y);
                float *d = out.ptr<float>(y);
                for (int i = 0; i < img.cols * ch; i++)
                    d[i] = lut[s[i]];
            }
        });
    }
    return out;
}

/* The mask as the pipeline makes it (pipeline.cpp, stage 3): the threshold's, the faint
 * particles added; not the textured particles' filling, which on a belt fills the clusters
 * of separate particles whole, the belt between them too. */
cv::Mat frame_mask(const cv::Mat &img, const fc_image_options &o, double scale, background &bg,
                   double &t)
{
    fc_image_report tmp;
    std::memset(&tmp, 0, sizeof tmp);
    double dmax = 0;
    t = estimate_background(img, scale, o, tmp, bg, dmax);
    /* The automatic threshold: the background's noise floor, not half Otsu's threshold as
     * for a tray: a belt carries particles of every colour, dark ones among them, which
     * Otsu's split between the belt and the bright majority would lose; the mask need only
     * keep the belt's noise out, since the edges are measured by their coverage. */
    if (o.threshold < 0)
        t = tmp.noise_floor;
    cv::Mat mask(img.rows, img.cols, CV_8U);
    make_mask(img, bg, t, scale, mask);
    if (o.faint != FC_IMAGE_OFF) {
        double tw = 0;
        add_weak_particles(img, cv::Mat(), bg, scale, t, mask, tw);
    }
    return mask;
}

/* The background's colour in linear light at pixel (x, y): once for the frame where the
 * background is one colour, else from its surface at the pixel. */
struct linear_background {
    const background &bg;
    double flat[3] = {0, 0, 0};

    explicit linear_background(const background &b) : bg(b)
    {
        if (!bg.surface) {
            bg.at(0.5, 0.5, flat);
            for (int k = 0; k < bg.ch; k++)
                flat[k] = srgb_linear(flat[k]);
        }
    }
    void at(int x, int y, int ch, double B[3]) const
    {
        if (!bg.surface) {
            for (int k = 0; k < ch; k++)
                B[k] = flat[k];
            return;
        }
        bg.at(x + 0.5, y + 0.5, B);
        for (int k = 0; k < ch; k++)
            B[k] = srgb_linear(B[k]);
    }
};

/* The coverage of pixel (x, y). */
struct pixel_cover {
    const cv::Mat &lin, &sm, &dist, &lab, &cc, &interior;
    const std::vector<int> &where; /* interior pixel label -> y W + x */
    const linear_background &lbg;
    int W, ch;

    double at(int x, int y) const
    {
        const int l = cc.ptr<int>(y)[x];
        if (interior.ptr<unsigned char>(y)[x])
            return 1;
        if (dist.ptr<float>(y)[x] > BAND)
            return l ? 1 : 0; /* a sliver's pixel, or the background far from any particle */
        const float *I = lin.ptr<float>(y) + (size_t)x * ch;
        double B[3];
        lbg.at(x, y, ch, B);
        /* The particle colour that explains the pixel best, among the nearest interior
         * pixels of the pixel and of the pixels 2 px around it (where particles of two
         * colours overlap, the nearest interior pixel may be the other particle's): the one
         * whose mixture with the background, c P + (1 - c) B for c in [0, 1], lies nearest
         * to the pixel's colour. */
        static const int OFF[9][2] = {{0, 0},   {-2, 0}, {2, 0},  {0, -2}, {0, 2},
                                      {-2, -2}, {2, -2}, {-2, 2}, {2, 2}};
        const float *sm0 = sm.ptr<float>(0); /* continuous: pixel p at sm0 + p ch */
        double best = INFINITY, c = 0;
        /* a colour met before gives the same residual, which does not replace the best */
        int seen[9], ns = 0;
        for (const auto &d : OFF) {
            const int xx = std::min(W - 1, std::max(0, x + d[0]));
            const int yy = std::min(lab.rows - 1, std::max(0, y + d[1]));
            const int p = where[(size_t)lab.ptr<int>(yy)[xx]];
            if (std::find(seen, seen + ns, p) != seen + ns)
                continue;
            seen[ns++] = p;
            const float *P = sm0 + (size_t)p * ch;
            double num = 0, den = 0;
            for (int k = 0; k < ch; k++) {
                num += (I[k] - B[k]) * (P[k] - B[k]);
                den += (P[k] - B[k]) * (P[k] - B[k]);
            }
            if (!(den > 1e-8))
                continue;
            const double ck = num / den, cc01 = std::min(1.0, std::max(0.0, ck));
            double r = 0;
            for (int k = 0; k < ch; k++) {
                const double e = I[k] - B[k] - cc01 * (P[k] - B[k]);
                r += e * e;
            }
            if (r < best) {
                best = r;
                c = ck;
            }
        }
        if (!std::isfinite(best))
            return l ? 1 : 0;
        /* In the mask, a pixel whose projection exceeds 1.5 shows another particle's colour
         * and is covered (1); below that the projection is kept whole, so that the noise and
         * texture of a covered pixel about 1 average out (clipping at 1 would drop their upper
         * half); outside the mask, where only the background's noise and this particle's
         * edge are, noise about 0 is kept likewise. */
        return l ? (c > 1.5 ? 1.0 : std::max(0.0, c)) : std::min(1.0, std::max(-1.0, c));
    }
};

/* Keeps the components of mask > 0 that hold a pixel the pipeline keeps (MASK_WEAK_SURE
 * or over): their labels in cc (others 0), their union in bin; returns the label count. */
int kept_components(const cv::Mat &mask, cv::Mat &cc, cv::Mat &bin)
{
    const int W = mask.cols, H = mask.rows;
    bin = mask > 0;
    const int n = cv::connectedComponents(bin, cc, 8, CV_32S);
    std::vector<unsigned char> keep((size_t)n, 0);
    for (int y = 0; y < H; y++) {
        const int *l = cc.ptr<int>(y);
        const unsigned char *m = mask.ptr<unsigned char>(y);
        for (int x = 0; x < W; x++)
            if (m[x] >= MASK_WEAK_SURE)
                keep[(size_t)l[x]] = 1;
    }
    keep[0] = 0;
    for (int y = 0; y < H; y++) {
        int *l = cc.ptr<int>(y);
        unsigned char *b = bin.ptr<unsigned char>(y);
        for (int x = 0; x < W; x++)
            if (!keep[(size_t)l[x]])
                l[x] = b[x] = 0;
    }
    return n;
}

/* The distance transforms' outputs (distances and labels), kept from one transform of the
 * frame to the next, so that each does not map and fault in new images. */
struct dt_buffers {
    cv::Mat dist, lab;
};

/* Every pixel's coverage (pixel_cover) into cov (CV_32F, the image's size). */
/* One pass of coverage_map: every pixel's coverage against the interior given. */
void coverage_pass(const cv::Mat &lin, const cv::Mat &sm, const background &bg, const cv::Mat &cc,
                   const cv::Mat &bin, const cv::Mat &interior, cv::Mat &cov, dt_buffers &dt)
{
    const int W = lin.cols, H = lin.rows, ch = lin.channels();
    cov.create(H, W, CV_32F);
    if (cv::countNonZero(interior) == 0) {
        /* no interior anywhere: every mask pixel counts 1 */
        bin.convertTo(cov, CV_32F, 1.0 / 255);
        return;
    }
    cv::Mat &dist = dt.dist, &lab = dt.lab;
    cv::distanceTransform(interior == 0, dist, lab, cv::DIST_L2, cv::DIST_MASK_5,
                          cv::DIST_LABEL_PIXEL);
    double lmax = 0;
    cv::minMaxLoc(lab, nullptr, &lmax);
    std::vector<int> where((size_t)lmax + 1, 0); /* interior pixel label -> y W + x */
    for (int y = 0; y < H; y++) {
        const unsigned char *in = interior.ptr<unsigned char>(y);
        const int *lb = lab.ptr<int>(y);
        for (int x = 0; x < W; x++)
            if (in[x])
                where[(size_t)lb[x]] = y * W + x;
    }
    CV_Assert(sm.isContinuous());
    const linear_background lbg(bg);
    const pixel_cover pc{lin, sm, dist, lab, cc, interior, where, lbg, W, ch};
    parallel_ranges(cv::Range(0, H), [&](const cv::Range &r) {
        for (int y = r.start; y < r.end; y++) {
            float *cr = cov.ptr<float>(y);
            for (int x = 0; x < W; x++)
                cr[x] = (float)pc.at(x, y);
        }
    });
}

/* Every pixel's coverage (pixel_cover) into cov (CV_32F, the image's size), in two passes:
 * the interior first the mask eroded by INTERIOR px, then the pixels at least half covered
 * (in the mask) eroded by INTERIOR px: the 0.5 level lies at the edge whatever the threshold
 * and the particle's contrast, where the mask's boundary lies farther out the lower the
 * threshold is against the contrast (a low-contrast particle's mask, a high-contrast one's
 * blurred tail), so that the second interior lies INTERIOR px inside the edges. */
void coverage_map(const cv::Mat &img, const background &bg, const cv::Mat &mask, cv::Mat &cov,
                  dt_buffers &dt)
{
    cv::Mat bin, cc;
    kept_components(mask, cc, bin);
    const cv::Mat se =
        cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * INTERIOR + 1, 2 * INTERIOR + 1));
    cv::Mat interior;
    cv::erode(bin, interior, se, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
    cv::Mat lin = linear_image(img), sm;
    cv::blur(lin, sm, cv::Size(3, 3), cv::Point(-1, -1), cv::BORDER_REPLICATE);
    coverage_pass(lin, sm, bg, cc, bin, interior, cov, dt);
    cv::Mat half = (cov >= 0.5f) & bin;
    cv::erode(half, interior, se, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
    coverage_pass(lin, sm, bg, cc, bin, interior, cov, dt);
}

/* The frame's components: the connected sets (8-neighbours) of the pixels at least half
 * covered, the 0.5 level of the coverage where the edges are (the threshold's mask, lower
 * on a blurred edge, would join particles a few pixels apart); each pixel less covered goes
 * to the nearest component within BAND px. Per component: area (its pixels' coverage
 * summed), coverage centroid, bounding box of its half-covered pixels, their convex hull's
 * lattice-point count and the digital solidity N / (A + B / 2 + 1) (Pick's theorem: A the
 * area of the hull of the N pixel centres, B the lattice points on its boundary, the sum of
 * gcd(|dx|, |dy|) over its edges), 1 exactly for a digitally convex component of any size
 * (area over the hull of the pixel centres exceeds 1 by about half the perimeter over the
 * area, the pixel squares' hull falls short of it by as much). Components with fewer than
 * min_px half-covered pixels are left out (their coverage stays in the frame's). A
 * component whose pixels, widened by 1 px, leave the frame is cut by it (border 1, weight 0);
 * the others carry the Miles-Lantuejoul weight W H / ((W - w) (H - h)), w and h the widened
 * box's size. Returns the sum of every pixel's coverage. */
double frame_components(const cv::Mat &cov, double min_px, std::vector<fc_particle> &out,
                        dt_buffers &dt)
{
    const int W = cov.cols, H = cov.rows;
    cv::Mat half = cov >= 0.5f, cc;
    const int n = cv::connectedComponents(half, cc, 8, CV_32S);
    cv::Mat &dist = dt.dist, &lab = dt.lab;
    cv::distanceTransform(half == 0, dist, lab, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
    double lmax = 0;
    cv::minMaxLoc(lab, nullptr, &lmax);
    std::vector<int> owner((size_t)lmax + 1, 0); /* nearest half-covered pixel -> component */
    for (int y = 0; y < H; y++) {
        const unsigned char *h = half.ptr<unsigned char>(y);
        const int *lb = lab.ptr<int>(y), *l = cc.ptr<int>(y);
        for (int x = 0; x < W; x++)
            if (h[x])
                owner[(size_t)lb[x]] = l[x];
    }
    std::vector<double> area((size_t)n, 0.0), sx((size_t)n, 0.0), sy((size_t)n, 0.0),
        npx((size_t)n, 0.0);
    double total = 0;
    for (int y = 0; y < H; y++) {
        const float *c = cov.ptr<float>(y), *d = dist.ptr<float>(y);
        const int *lb = lab.ptr<int>(y), *l = cc.ptr<int>(y);
        for (int x = 0; x < W; x++) {
            total += c[x];
            const size_t k =
                l[x] ? (size_t)l[x] : (d[x] <= BAND ? (size_t)owner[(size_t)lb[x]] : 0);
            area[k] += c[x];
            sx[k] += c[x] * (x + 0.5);
            sy[k] += c[x] * (y + 0.5);
            npx[k] += l[x] != 0;
        }
    }
    std::vector<std::vector<cv::Point>> cs;
    cv::findContours(half, cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    std::vector<cv::Point> h;
    out.clear();
    for (const std::vector<cv::Point> &c : cs) {
        const size_t k = (size_t)cc.at<int>(c[0]);
        if (k == 0 || npx[k] < min_px || !(area[k] > 0))
            continue;
        fc_particle p;
        std::memset(&p, 0, sizeof p);
        const cv::Rect b = cv::boundingRect(c);
        cv::convexHull(c, h);
        double B = 0;
        for (size_t i = 0; i < h.size(); i++) {
            const cv::Point e = h[(i + 1) % h.size()] - h[i];
            B += std::gcd(std::abs(e.x), std::abs(e.y));
        }
        const double A = h.size() >= 3 ? cv::contourArea(h) : 0.0;
        p.area_px = area[k];
        p.cx_px = sx[k] / area[k];
        p.cy_px = sy[k] / area[k];
        p.hull_area_px = A + B / 2 + 1;
        p.solidity = std::min(1.0, npx[k] / p.hull_area_px);
        p.eq_diameter_px = std::sqrt(4 * area[k] / PI);
        p.bbox_x = b.x;
        p.bbox_y = b.y;
        p.bbox_w = b.width;
        p.bbox_h = b.height;
        const int w = b.width + 2, hh = b.height + 2;
        p.border = b.x < 1 || b.y < 1 || b.x + b.width > W - 1 || b.y + b.height > H - 1 ||
                   w >= W || hh >= H;
        p.weight = p.border ? 0.0 : (double)W * H / ((double)(W - w) * (H - hh));
        out.push_back(p);
    }
    /* in raster order of their first pixel, as findContours lists them reversed */
    std::sort(out.begin(), out.end(), [](const fc_particle &a, const fc_particle &b) {
        return a.bbox_y != b.bbox_y ? a.bbox_y < b.bbox_y : a.bbox_x < b.bbox_x;
    });
    return total;
}

} // namespace

fc_image_frame *new_frame()
{
    fc_image_frame *f = new fc_image_frame();
    std::memset(&f->rep, 0, sizeof f->rep);
    return f;
}

/* The frame: background, threshold and mask by the measurement's stages, every pixel's
 * coverage, the covered fraction and the components. */
void measure_frame(const cv::Mat &img_in, const fc_image_options &o, chroma_sampling chroma,
                   fc_image_frame &f)
{
    (void)chroma;
    int64 t0 = cv::getTickCount();
    cv::Mat img = img_in;
    if (img.channels() == 4)
        cv::cvtColor(img_in, img, cv::COLOR_BGRA2BGR);
    const double scale = img.depth() == CV_16U ? 1.0 / 65535.0 : 1.0 / 255.0;
    fc_image_frame_report &r = f.rep;
    r.width = img.cols;
    r.height = img.rows;
    background bg;
    cv::Mat mask = frame_mask(img, o, scale, bg, r.threshold);
    r.foreground_fraction = (double)cv::countNonZero(mask) / ((double)img.cols * img.rows);
    r.covered = r.foreground_fraction;
    r.verdict = FC_IMAGE_MEASURED;
    if (r.foreground_fraction > 0.9) {
        r.verdict = FC_IMAGE_NO_BACKGROUND;
        std::snprintf(r.verdict_reason, sizeof r.verdict_reason,
                      "the foreground covers %.1f%% of the image: no background to measure against",
                      100 * r.foreground_fraction);
    } else {
        cv::Mat cov;
        dt_buffers dt;
        coverage_map(img, bg, mask, cov, dt);
        r.covered =
            frame_components(cov, o.min_area_px, f.comps, dt) / ((double)img.cols * img.rows);
        if (f.comps.empty()) {
            r.verdict = FC_IMAGE_NO_PARTICLES;
            std::snprintf(r.verdict_reason, sizeof r.verdict_reason,
                          "no particle of %g px or more stands out from the background",
                          o.min_area_px);
        }
    }
    r.components = f.comps.size();
    r.seconds_measure = seconds_since(t0);
}

} // namespace fc_img

namespace
{

using fc_img::failure;

fc_status frame_fail(fc_error *err, const char *name, fc_status st, const char *msg)
{
    return fc_error_set(err, st, "%s%s%s", name, *name ? ": " : "", msg);
}

/* Runs body, turning every exception into a status and one message naming name. */
template <class F> fc_status guarded(const char *name, fc_error *err, F &&body)
{
    try {
        body();
        return FC_OK;
    } catch (const failure &f) {
        return fc_error_set(err, f.status, "%s", f.msg.c_str());
    } catch (const std::bad_alloc &) {
        return frame_fail(err, name, FC_ENOMEM, "out of memory");
    } catch (const cv::Exception &e) {
        return fc_error_set(err, FC_EINTERNAL, "%s: OpenCV error: %s", name, e.what());
    } catch (...) {
        return frame_fail(err, name, FC_EINTERNAL, "unexpected error");
    }
}

} // namespace

extern "C" {

fc_status fc_image_frame_measure_file(const char *path, const fc_image_options *opt,
                                      fc_image_frame **out, fc_error *err)
{
    if (!path || !out)
        return fc_error_set(err, FC_EINVAL, "fc_image_frame_measure_file: NULL argument");
    *out = nullptr;
    fc_image_frame *f = nullptr;
    fc_status st = guarded(path, err, [&]() {
        fc_image_options o;
        fc_img::take_image_options(opt, o);
        fc_img::thread_budget budget(fc_img::threads_for(o));
        int64 t0 = cv::getTickCount();
        cv::Mat m;
        fc_img::chroma_sampling chroma;
        {
            fc_img::file_bytes fb(path);
            m = fc_img::decode(fb.view(), path, o.max_pixels, o.threads, &chroma);
        }
        const double dec = fc_img::seconds_since(t0);
        f = fc_img::new_frame();
        fc_img::measure_frame(m, o, chroma, *f);
        f->rep.seconds_decode = dec;
    });
    if (st != FC_OK) {
        delete f;
        return st;
    }
    *out = f;
    return FC_OK;
}

fc_status fc_image_frame_measure_view(const fc_image_view *v, const fc_image_options *opt,
                                      fc_image_frame **out, fc_error *err)
{
    if (!v || !out || !v->data)
        return fc_error_set(err, FC_EINVAL, "fc_image_frame_measure_view: NULL argument");
    *out = nullptr;
    if (v->width <= 0 || v->height <= 0 ||
        (v->channels != 1 && v->channels != 3 && v->channels != 4) ||
        (v->depth_bits != 8 && v->depth_bits != 16) ||
        v->stride < (size_t)v->width * v->channels * (v->depth_bits / 8) ||
        v->stride % (size_t)(v->depth_bits / 8))
        return fc_error_set(err, FC_EINVAL,
                            "image view: %d x %d, %d channels, %d bits, stride %zu is not an "
                            "image (1, 3 or 4 channels of 8 or 16 bits, stride >= row size)",
                            v->width, v->height, v->channels, v->depth_bits, v->stride);
    fc_image_frame *f = nullptr;
    fc_status st = guarded("image view", err, [&]() {
        fc_image_options o;
        fc_img::take_image_options(opt, o);
        fc_img::thread_budget budget(fc_img::threads_for(o));
        if ((unsigned long long)v->width * (unsigned long long)v->height > o.max_pixels)
            throw failure{FC_ELIMIT, "image view: " + std::to_string(v->width) + " x " +
                                         std::to_string(v->height) +
                                         " pixels exceeds the limit of " +
                                         std::to_string(o.max_pixels)};
        const int type = CV_MAKETYPE(v->depth_bits == 16 ? CV_16U : CV_8U, v->channels);
        cv::Mat m(v->height, v->width, type, const_cast<void *>(v->data), v->stride);
        f = fc_img::new_frame();
        fc_img::measure_frame(m, o, fc_img::chroma_sampling{}, *f);
    });
    if (st != FC_OK) {
        delete f;
        return st;
    }
    *out = f;
    return FC_OK;
}

const fc_image_frame_report *fc_image_frame_get_report(const fc_image_frame *f)
{
    return f ? &f->rep : nullptr;
}

const fc_particle *fc_image_frame_components(const fc_image_frame *f)
{
    return f && !f->comps.empty() ? f->comps.data() : nullptr;
}

void fc_image_frame_free(fc_image_frame *f)
{
    delete f;
}

} /* extern "C" */

/* feedcov image front end: the pipeline, the stages in order for one image.
 * GPL-3.0-or-later. */
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <opencv2/calib3d.hpp>

#include "calib/calib.hpp"
#include "kernel/parallel.hpp"
#include "kernel/stats.hpp"
#include "measure/measure.hpp"
#include "result.hpp"
#include "segment/segment.hpp"

namespace fc_img
{

namespace
{

double seconds_since(int64 t0)
{
    return (double)(cv::getTickCount() - t0) / cv::getTickFrequency();
}

/* Measures parts[i] into particles[i], hulls[i], flags[i] (and outlines[i]) in parallel
 * (parallel_ranges): every part (stride 0), those whose index is a multiple of stride
 * (sample), or the others. Each part is measured alone, so the results do not depend on
 * the number of threads. */
void measure_parts(const measure_ctx &ctx, const std::vector<part> &parts, size_t stride,
                   bool sample, std::vector<fc_particle> &particles,
                   std::vector<std::vector<cv::Point2f>> &hulls, std::vector<part_flags> &flags,
                   std::vector<std::vector<double>> *outlines)
{
    std::atomic<int> failed{0};
    parallel_ranges(cv::Range(0, (int)parts.size()), [&](const cv::Range &rg) {
        for (int i = rg.start; i < rg.end; i++) {
            if (stride > 0 && ((size_t)i % stride == 0) != sample)
                continue;
            try {
                measure_part(ctx, parts[(size_t)i], particles[(size_t)i], hulls[(size_t)i],
                             flags[(size_t)i], outlines ? &(*outlines)[(size_t)i] : nullptr);
            } catch (...) {
                failed++;
            }
        }
    });
    if (failed)
        throw failure{FC_EINTERNAL, "measurement of a particle failed (please report)"};
}

/* The report's counts of what the measurement did. */
void count_flags(const std::vector<part_flags> &flags, fc_image_report &rep)
{
    rep.perimeter_raised = rep.hull_area_raised = rep.blurred_edges = rep.noisy_edges =
        rep.curved_outlines = rep.luma_edges = rep.chroma_coverage = rep.field_coverage = 0;
    for (const part_flags &f : flags) {
        rep.perimeter_raised += f.raised;
        rep.hull_area_raised += f.hull_raised;
        rep.blurred_edges += f.blurred;
        rep.noisy_edges += f.noisy;
        rep.curved_outlines += f.curved;
        rep.luma_edges += f.luma;
        rep.chroma_coverage += f.chroma;
        rep.field_coverage += f.field;
    }
}

/* Leaves the degenerate particles out (part_flags.degenerate; counted in
 * rep.rejected_degenerate), keeping the order of the others. */
void drop_degenerate(std::vector<part_flags> &flags, std::vector<fc_particle> &particles,
                     std::vector<std::vector<cv::Point2f>> &hulls,
                     std::vector<std::vector<double>> &outlines, fc_image_report &rep)
{
    size_t k = 0;
    rep.rejected_degenerate = 0;
    for (size_t i = 0; i < particles.size(); i++) {
        if (flags[i].degenerate) {
            rep.rejected_degenerate++;
            continue;
        }
        particles[k] = particles[i];
        flags[k] = flags[i];
        hulls[k].swap(hulls[i]);
        if (!outlines.empty())
            outlines[k].swap(outlines[i]);
        k++;
    }
    particles.resize(k);
    flags.resize(k);
    hulls.resize(k);
    if (!outlines.empty())
        outlines.resize(k);
}

/* The ring the parts are to be measured with, from those measured (every stride-th, or
 * all for stride 0) with rep.ring_px: that ring, or with the automatic ring, where most
 * of them are blurred, ceil(3 sigma - 0.05) of their median blur sigma (2..8). Sets
 * rep.blur_sigma_median. */
int ring_for(const std::vector<part_flags> &flags, size_t stride, fc_image_report &rep)
{
    std::vector<float> sig;
    size_t n = 0;
    for (size_t i = 0; i < flags.size(); i++) {
        if (stride > 0 && i % stride != 0)
            continue;
        n++;
        if (flags[i].blurred && flags[i].sigma > 0)
            sig.push_back((float)flags[i].sigma);
    }
    if (!sig.empty())
        rep.blur_sigma_median = median_of(sig);
    if (rep.ring_auto && 2 * sig.size() > n)
        return std::min(8, std::max(2, (int)std::ceil(3 * rep.blur_sigma_median - 0.05)));
    return rep.ring_px;
}

/* The boards with their corners undistorted by the lens, their own homographies refitted
 * (the painted regions stay those of the photo's boards). */
std::vector<board> undistorted(const std::vector<board> &boards, const lens &ln)
{
    std::vector<board> out = boards;
    for (board &b : out) {
        ln.undistort(b.img);
        cv::Mat h = cv::findHomography(b.local, b.img, 0);
        if (!h.empty())
            b.own = cv::Matx33d(h);
    }
    return out;
}

/* Stage 0, the calibration target: the boards found, the map to the tray fitted and what
 * it is worth (rep.calib), then the boards painted over in img (a copy of img_in) and
 * their region kept. False, with the verdict set, if the target cannot be used. */
bool calibrate(cv::Mat &img, const cv::Mat &img_in, const fc_image_target &t, const lens &ln,
               fc_image_result &res, plane_map &pm, cv::Mat &region)
{
    fc_image_report &rep = res.rep;
    const int64 t0 = cv::getTickCount();
    std::vector<board> boards;
    std::string why = t.kind == FC_IMAGE_TARGET_ARUCO ? find_markers(img, t, boards)
                                                      : find_boards(img, t, boards);
    for (const board &b : boards) { /* for the overlay */
        res.board_regions.push_back(board_quad(b, target_border_mm(t)));
        res.board_corners.emplace_back(b.img.begin(), b.img.end());
    }
    if (why.empty())
        why = fit_plane(ln.on ? undistorted(boards, ln) : boards, t, img.cols, img.rows, pm,
                        rep.calib);
    pm.ln = ln.on ? &ln : nullptr;
    rep.calib.lens_corrected = ln.on;
    rep.calib.camera_rms_px = ln.rms_px;
    rep.calib.kind = t.kind;
    rep.calib.boards = (int)boards.size();
    rep.calib.corners = 0;
    for (const board &b : boards)
        rep.calib.corners += b.img.size();
    if (!why.empty()) {
        rep.verdict = FC_IMAGE_NO_TARGET;
        std::snprintf(rep.verdict_reason, sizeof rep.verdict_reason, "%s", why.c_str());
        rep.calib.seconds = seconds_since(t0);
        return false;
    }
    if (img.data == img_in.data)
        img = img_in.clone();
    paint_boards(img, boards, t, region);
    rep.calib.seconds = seconds_since(t0);
    return true;
}

/* The particles on the tray plane: those that reach a board's region left out (counted in
 * rep.rejected_target), the others measured on the plane (res.plane, and with
 * keep_outlines their outlines in mm). */
void to_plane(const plane_map &pm, const cv::Mat &region, std::vector<part_flags> &flags,
              std::vector<std::vector<cv::Point2f>> &hulls,
              std::vector<std::vector<double>> &outlines, bool keep_outlines, fc_image_result &res)
{
    std::vector<fc_particle> &particles = res.particles;
    size_t k = 0;
    res.rep.rejected_target = 0;
    for (size_t i = 0; i < particles.size(); i++) {
        const fc_particle &q = particles[i];
        if (reaches_region(region, hulls[i], cv::Rect(q.bbox_x, q.bbox_y, q.bbox_w, q.bbox_h),
                           res.rep.ring_px)) {
            res.rep.rejected_target++;
            continue;
        }
        particles[k] = particles[i];
        flags[k] = flags[i];
        hulls[k].swap(hulls[i]);
        if (!outlines.empty())
            outlines[k].swap(outlines[i]);
        k++;
    }
    particles.resize(k);
    flags.resize(k);
    hulls.resize(k);
    if (!outlines.empty())
        outlines.resize(k);
    res.plane.assign(k, fc_plane_particle{});
    res.outlines_mm.assign(keep_outlines ? k : 0, {});
    const std::vector<double> none;
    for (size_t i = 0; i < k; i++)
        plane_measure(pm, particles[i], hulls[i], outlines.empty() ? none : outlines[i],
                      res.plane[i], keep_outlines ? &res.outlines_mm[i] : nullptr);
}

/* Stage 3, the mask (make_mask) with the stages that add to it: textured particles filled
 * whole, faint particles, the blobs grown below the threshold; and the shadow test's
 * tolerance in sc. Sets rep's fields of those stages and the foreground fraction. */
void build_mask(const cv::Mat &img, const fc_image_options &o, const background &bg, double t,
                double scale, fc_image_report &rep, shadow_ctx &sc, cv::Mat &mask)
{
    const int ch = img.channels();
    make_mask(img, bg, t, scale, mask);
    rep.textured_filled = 0;
    rep.texture_threshold = 0;
    if (o.texture != FC_IMAGE_OFF)
        rep.textured_filled = fill_textured(img, bg, scale, t, std::max(o.min_area_px, 16.0), mask,
                                            rep.texture_threshold);
    /* the image smoothed against noise, for shadows (and faint particles, which without
     * shadows smooth it a band at a time) */
    cv::Mat sm;
    if (o.shadows != FC_IMAGE_OFF && ch == 3)
        cv::GaussianBlur(img, sm, cv::Size(0, 0), 1.0, 1.0, cv::BORDER_REPLICATE);
    rep.faint_threshold = 0;
    if (o.faint != FC_IMAGE_OFF)
        add_weak_particles(img, sm, bg, scale, t, mask, rep.faint_threshold);
    if (o.shadows != FC_IMAGE_OFF && ch == 3) {
        sc.eps = shadow_tolerance(sm, bg, scale, std::min(t, 4 * std::sqrt(3.0) * rep.noise));
        /* a blob's pixels are beyond the threshold already: one on the tray's line, as
         * light as 0.97 of the tray, is a shadow's penumbra, not the tray */
        sc.kmax = 0.97;
    }
    rep.shadow_tolerance = sc.eps;
    /* the blobs grown below the threshold (hysteresis, low threshold half the high one,
     * Canny's ratio), where shadows can be told from particles */
    rep.grown_px = 0;
    rep.grow_threshold = 0;
    if (o.grow != FC_IMAGE_OFF && sc.eps > 0)
        rep.grown_px = grow_blobs(sm, bg, t, 0.5 * t, scale, sc, mask, rep.grow_threshold);
    rep.foreground_fraction = (double)cv::countNonZero(mask) / ((double)mask.cols * mask.rows);
}

/* The verdict on the image: no background (the particles are cleared), no particles (and
 * why), or measured. */
void set_verdict(const fc_image_options &o, double dmax, double scale, fc_image_result &res)
{
    fc_image_report &rep = res.rep;
    rep.verdict = FC_IMAGE_MEASURED;
    if (rep.foreground_fraction > 0.9) {
        rep.verdict = FC_IMAGE_NO_BACKGROUND;
        std::snprintf(rep.verdict_reason, sizeof rep.verdict_reason,
                      "the foreground covers %.1f%% of the image: no background to measure against "
                      "(a pile with no tray in view: pile mode, --pile on)",
                      100 * rep.foreground_fraction);
        res.particles.clear();
        res.hulls.clear();
        res.outlines.clear();
        res.plane.clear();
        res.outlines_mm.clear();
        rep.particles = 0;
    } else if (res.particles.empty()) {
        rep.verdict = FC_IMAGE_NO_PARTICLES;
        if (dmax < 4 * scale + 1e-12 || rep.blobs == 0)
            std::snprintf(rep.verdict_reason, sizeof rep.verdict_reason,
                          "nothing stands out from the background (largest colour distance %.4f)",
                          dmax);
        else
            std::snprintf(rep.verdict_reason, sizeof rep.verdict_reason,
                          "all %zu blobs rejected: %zu smaller than %g px, %zu cut by the border",
                          rep.blobs, rep.rejected_small, o.min_area_px, rep.rejected_border);
    }
}

/* Stages 4b and 5: the blobs' parts for a ring and their measurement, and what they give
 * (hulls, flags, outlines) until it goes into the result. */
struct part_stage {
    blob_set &blobs;
    fc_image_result &res;
    bool keep_image, want_outlines;
    measure_ctx ctx; /* its ring set by measure */
    blob_parts bp;
    std::vector<std::vector<cv::Point2f>> hulls;
    std::vector<part_flags> flags;
    std::vector<std::vector<double>> outlines;

    /* The parts of the blobs for a ring of r px (blobs whose border test it changes filled
     * again), the blobs' report fields, the result's rejected blobs. */
    void build(const int r)
    {
        fc_image_report &rep = res.rep;
        int64 t1 = cv::getTickCount();
        blobs.parts_for_ring(r, keep_image, bp);
        rep.ring_px = r;
        rep.rejected_small = bp.rejected_small;
        rep.rejected_border = bp.rejected_border;
        rep.split_blobs = bp.split_blobs;
        rep.split_parts = bp.split_parts;
        rep.shadows_removed = bp.shadows;
        res.small.swap(bp.small);
        res.border.swap(bp.border);
        res.cuts.swap(bp.cuts);
        rep.seconds_blobs += seconds_since(t1);
        res.particles.assign(bp.parts.size(), fc_particle{});
        hulls.assign(bp.parts.size(), {});
        flags.assign(bp.parts.size(), part_flags{});
        outlines.assign(want_outlines ? bp.parts.size() : 0, {});
    }

    /* Measures the parts: every one (stride 0), those whose index is a multiple of stride
     * (sample), or the others. */
    void measure(size_t stride, bool sample)
    {
        int64 t1 = cv::getTickCount();
        measure_ctx c = ctx;
        c.ring = res.rep.ring_px;
        c.blob_cuts = &bp.blob_cuts;
        measure_parts(c, bp.parts, stride, sample, res.particles, hulls, flags,
                      want_outlines ? &outlines : nullptr);
        res.rep.seconds_particles += seconds_since(t1);
        count_flags(flags, res.rep);
    }

    /* The ring: o.ring_px, or automatic (0): 2 px, and where most outlines are blurred,
     * about 3 sigma, rounded up (ceil(3 sigma - 0.05)), their median sigma: the width over
     * which a blurred edge's coverage is summed whole (README: area bias by ring). The
     * choice is made on a sample of AUTO_SAMPLE parts spread over the list (all of them
     * if there are fewer) measured with 2 px; if it stays 2 px the others are measured,
     * else the blobs whose border test the new ring changes are filled again (build) and
     * all parts measured with it. */
    void measure_with_ring(const fc_image_options &o)
    {
        fc_image_report &rep = res.rep;
        const size_t AUTO_SAMPLE = 256;
        rep.ring_auto = o.ring_px == 0;
        rep.blur_sigma_median = 0;
        build(o.ring_px > 0 ? o.ring_px : 2);
        const size_t stride = rep.ring_auto && bp.parts.size() >= 2 * AUTO_SAMPLE
                                  ? bp.parts.size() / AUTO_SAMPLE
                                  : 0; /* 0: all at once */
        measure(stride, true);
        const int r2 = ring_for(flags, stride, rep);
        if (r2 != rep.ring_px) {
            build(r2);
            measure(0, true);
        } else if (stride > 0) {
            measure(stride, false);
        }
    }
};

/* The measurement's settings for the parts of one image. */
measure_ctx part_context(const cv::Mat &img, const cv::Mat &mask, const background &bg,
                         double scale, double t, const fc_image_options &o,
                         const fc_image_report &rep, bool luma)
{
    measure_ctx ctx{};
    ctx.img = &img;
    ctx.mask = &mask;
    ctx.bg = &bg;
    ctx.scale = scale;
    ctx.threshold = t;
    ctx.noise = rep.noise;
    ctx.edge_select = o.edge_select;
    ctx.luma = luma;
    ctx.subpixel = o.subpixel;
    ctx.curvature = o.curvature;
    ctx.shadows = o.shadows != FC_IMAGE_OFF;
    ctx.shadow_eps = rep.shadow_tolerance;
    return ctx;
}

/* The image as the stages take it (BGRA to BGR) and what the report says of it; whether
 * edges are located in the luma. */
cv::Mat describe(const cv::Mat &img_in, const fc_image_options &o, chroma_sampling chroma,
                 fc_image_report &rep, bool &luma)
{
    cv::Mat img = img_in;
    if (img.channels() == 4) {
        cv::Mat t;
        cv::cvtColor(img_in, t, cv::COLOR_BGRA2BGR);
        img = t;
    }
    rep.width = img.cols;
    rep.height = img.rows;
    rep.channels = img_in.channels();
    rep.depth_bits = img.depth() == CV_16U ? 16 : 8;
    rep.chroma_sampling[0] = chroma.h;
    rep.chroma_sampling[1] = chroma.v;
    luma = img.channels() == 3 && (o.luma_edges == FC_IMAGE_ON || (o.luma_edges == FC_IMAGE_AUTO &&
                                                                   (chroma.h > 1 || chroma.v > 1)));
    return img;
}

} // namespace

/* The measured parts made the result: degenerate ones dropped, mapped to the tray plane
 * with a target (pm, board_region; the outlines kept only if asked for), the flags
 * counted, the hulls (keep_image) and outlines moved into res. */
void finish_parts(const fc_image_options &o, bool target, const plane_map &pm,
                  const cv::Mat &board_region, bool keep_image, std::vector<part_flags> &flags,
                  std::vector<std::vector<cv::Point2f>> &hulls,
                  std::vector<std::vector<double>> &outlines, fc_image_result &res)
{
    fc_image_report &rep = res.rep;
    drop_degenerate(flags, res.particles, hulls, outlines, rep);
    if (target) {
        to_plane(pm, board_region, flags, hulls, outlines, o.want_outlines != 0, res);
        if (!o.want_outlines)
            outlines.clear();
    }
    count_flags(flags, rep);
    rep.particles = res.particles.size();
    if (keep_image)
        res.hulls.swap(hulls);
    res.outlines.swap(outlines);
}

/* Pile mode (o.pile): the parts pile.cpp parts the image into, measured by plain pixel
 * counts (no background to refine edges against); board_region (a calibration target's,
 * or empty) and pm as for run. */
void run_pile(const cv::Mat &img, const fc_image_options &o, double scale, bool target,
              const plane_map &pm, const cv::Mat &board_region, fc_image_result &res,
              bool keep_image, int64 t0)
{
    fc_image_report &rep = res.rep;
    const bool want_outlines = o.want_outlines || target;
    int64 t1 = cv::getTickCount();
    std::vector<part> all, parts;
    size_t small = 0;
    rep.pile = 1;
    std::snprintf(rep.background_reason, sizeof rep.background_reason,
                  "none looked for: pile mode, parted along the gaps");
    std::snprintf(rep.lighting_reason, sizeof rep.lighting_reason, "not looked at (pile mode)");
    rep.pile_cores =
        pile_parts(img, scale, std::max(o.min_area_px, 1.0), rep.pile_gap_px, all, small);
    rep.blobs = all.size() + small;
    rep.rejected_small = small;
    rep.rejected_border = 0;
    cv::Mat mask(img.size(), CV_8U, cv::Scalar(0));
    for (auto &p : all) {
        if (p.border && !o.keep_border) {
            rep.rejected_border++;
            continue;
        }
        mask(p.box).setTo(MASK_ON, p.mask);
        parts.push_back(std::move(p));
    }
    rep.seconds_mask = seconds_since(t1);
    t1 = cv::getTickCount();
    background bg;
    bg.ch = img.channels();
    const std::vector<cut_list> no_cuts;
    measure_ctx ctx{};
    ctx.img = &img;
    ctx.mask = &mask;
    ctx.bg = &bg;
    ctx.scale = scale;
    ctx.ring = 2;
    ctx.subpixel = 0;
    ctx.curvature = 0;
    ctx.blob_cuts = &no_cuts;
    std::vector<std::vector<cv::Point2f>> hulls(parts.size());
    std::vector<part_flags> flags(parts.size());
    std::vector<std::vector<double>> outlines(want_outlines ? parts.size() : 0);
    res.particles.assign(parts.size(), fc_particle{});
    measure_parts(ctx, parts, 0, true, res.particles, hulls, flags,
                  want_outlines ? &outlines : nullptr);
    finish_parts(o, target, pm, board_region, keep_image, flags, hulls, outlines, res);
    rep.seconds_particles = seconds_since(t1);
    rep.foreground_fraction = (double)cv::countNonZero(mask) / ((double)mask.cols * mask.rows);
    rep.verdict = FC_IMAGE_MEASURED;
    if (res.particles.empty()) {
        rep.verdict = FC_IMAGE_NO_PARTICLES;
        std::snprintf(rep.verdict_reason, sizeof rep.verdict_reason,
                      "pile mode: all %zu regions rejected: %zu smaller than %g px, %zu cut by "
                      "the border",
                      rep.blobs, rep.rejected_small, o.min_area_px, rep.rejected_border);
    }
    check_convexity(res.particles, rep);
    rep.seconds_measure = seconds_since(t0);
}

void run(const cv::Mat &img_in, const fc_image_options &o, fc_image_result &res, bool keep_image,
         chroma_sampling chroma)
{
    fc_image_report &rep = res.rep;
    bool luma = false;
    cv::Mat img = describe(img_in, o, chroma, rep, luma); /* calibrate paints on it */
    const int W = img.cols, H = img.rows;
    const double scale = img.depth() == CV_16U ? 1.0 / 65535.0 : 1.0 / 255.0;
    int64 t0 = cv::getTickCount();
    /* 0. the calibration target, if any: the map to the tray, the boards painted over */
    const bool target = o.target.kind != FC_IMAGE_TARGET_NONE;
    if (target)
        lens::check_size(o.camera, W, H, "image");
    const lens ln(target ? o.camera : nullptr);
    const bool want_outlines = o.want_outlines || target; /* the plane's areas need them */
    plane_map pmap;
    cv::Mat board_region;
    if (target && !calibrate(img, img_in, o.target, ln, res, pmap, board_region)) {
        rep.seconds_measure = seconds_since(t0);
        return;
    }
    if (o.pile == FC_IMAGE_ON) {
        run_pile(img, o, scale, target, pmap, board_region, res, keep_image, t0);
        return;
    }
    /* 1. background colour, lighting, noise and threshold from a subsample */
    background bg;
    double dmax = 0;
    const double t = estimate_background(img, scale, o, rep, bg, dmax);
    rep.seconds_background = seconds_since(t0);

    /* 3. mask */
    int64 t1 = cv::getTickCount();
    cv::Mat mask(H, W, CV_8U);
    shadow_ctx sc{&img, scale, &bg, 0, 0.2, 1.0, std::max(o.min_area_px, 16.0)};
    build_mask(img, o, bg, t, scale, rep, sc, mask);
    rep.seconds_mask = seconds_since(t1);

    /* 4. blobs */
    t1 = cv::getTickCount();
    blob_set blobs(mask, o, sc.eps > 0 ? &sc : nullptr);
    rep.blobs = blobs.count();
    rep.seconds_blobs = seconds_since(t1);
    rep.seconds_particles = 0;
    /* 4b, 5: the blobs' parts and their measurement, at the ring chosen */
    part_stage ps{blobs,
                  res,
                  keep_image,
                  want_outlines,
                  part_context(img, mask, bg, scale, t, o, rep, luma),
                  {},
                  {},
                  {},
                  {}};
    ps.measure_with_ring(o);
    finish_parts(o, target, pmap, board_region, keep_image, ps.flags, ps.hulls, ps.outlines, res);

    set_verdict(o, dmax, scale, res);
    check_convexity(res.particles, rep);
    rep.seconds_measure = seconds_since(t0);
}

} // namespace fc_img

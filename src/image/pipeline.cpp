/* feedcov image front end: the pipeline, the stages in order for one image.
 * GPL-3.0-or-later. */
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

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

} // namespace

void run(const cv::Mat &img_in, const fc_image_options &o, fc_image_result &res, bool keep_image,
         chroma_sampling chroma)
{
    fc_image_report &rep = res.rep;
    cv::Mat img = img_in;
    if (img.channels() == 4) {
        cv::Mat t;
        cv::cvtColor(img_in, t, cv::COLOR_BGRA2BGR);
        img = t;
    }
    const int W = img.cols, H = img.rows, ch = img.channels();
    const double scale = img.depth() == CV_16U ? 1.0 / 65535.0 : 1.0 / 255.0;
    rep.width = W;
    rep.height = H;
    rep.channels = img_in.channels();
    rep.depth_bits = img.depth() == CV_16U ? 16 : 8;
    rep.chroma_sampling[0] = chroma.h;
    rep.chroma_sampling[1] = chroma.v;
    const bool luma = ch == 3 && (o.luma_edges == FC_IMAGE_ON || (o.luma_edges == FC_IMAGE_AUTO &&
                                                                  (chroma.h > 1 || chroma.v > 1)));
    int64 t0 = cv::getTickCount();
    /* OpenCV's thread count is process-wide: set it for this call only */
    struct thread_guard {
        int prev;
        explicit thread_guard(int n) : prev(cv::getNumThreads())
        {
            if (n > 0)
                cv::setNumThreads(n);
        }
        ~thread_guard()
        {
            cv::setNumThreads(prev);
        }
    } threads_for_this_call(o.threads);

    /* 1. background colour from a subsample */
    big_vector<sample> smp;
    int step = std::max(1, (int)std::sqrt((double)W * H / 2.5e5));
    take_samples(img, step, scale, smp);
    background bg;
    bg.ch = ch;
    for (int k = 0; k < ch; k++)
        bg.c[k] = hist_median(
            smp.size(), [&](size_t i) { return smp[i].v[k]; }, 0.0, 1.0);
    for (int k = 0; k < 3; k++)
        rep.background[k] = bg.c[ch == 1 ? 0 : k];
    double lum = ch == 1 ? bg.c[0] : 0.114 * bg.c[0] + 0.587 * bg.c[1] + 0.299 * bg.c[2];
    rep.background_light = lum > 0.5;

    big_vector<float> d(smp.size());
    double dmax = 0;
    /* the samples' distances in parallel; their maximum is the same in any order */
    auto distances = [&]() {
        std::mutex mx;
        dmax = 0;
        cv::parallel_for_(cv::Range(0, 64), [&](const cv::Range &r) {
            double m = 0;
            for (int part = r.start; part < r.end; part++) {
                size_t a = smp.size() * (size_t)part / 64, e = smp.size() * (size_t)(part + 1) / 64;
                for (size_t i = a; i < e; i++) {
                    d[i] = (float)dist_to(bg, smp[i]);
                    m = std::max(m, (double)d[i]);
                }
            }
            std::lock_guard<std::mutex> lock(mx);
            dmax = std::max(dmax, m);
        });
    };
    distances();
    double t_otsu = otsu(d, dmax);
    auto noise_floor = [&](double t) {
        return 3.5 * hist_median(
                         d.size(), [&](size_t i) { return d[i] <= t ? (double)d[i] : -1.0; }, 0.0,
                         std::max(t, 1e-9)) +
               1.5 * scale;
    };
    double floor0 = noise_floor(t_otsu);
    double t_pre = std::max(t_otsu, floor0);

    /* 2. uneven lighting: tile medians of the background */
    background surf = bg;
    bool have_surface = o.lighting != FC_IMAGE_OFF && tile_surface(smp, d, t_pre, W, H, surf);
    rep.lighting_range = 0;
    if (have_surface) {
        for (int g = 0; g < surf.gw * surf.gh; g++) {
            double q = 0;
            for (int k = 0; k < ch; k++) {
                double v = surf.grid[(size_t)g * ch + k] - bg.c[k];
                q += v * v;
            }
            rep.lighting_range = std::max(rep.lighting_range, std::sqrt(q));
        }
    }
    bool correct = have_surface && (o.lighting == FC_IMAGE_ON || rep.lighting_range > 0.25 * t_pre);
    if (o.lighting == FC_IMAGE_OFF)
        std::snprintf(rep.lighting_reason, sizeof rep.lighting_reason, "switched off");
    else if (!have_surface)
        std::snprintf(rep.lighting_reason, sizeof rep.lighting_reason,
                      "no background tiles to estimate it from");
    else
        std::snprintf(rep.lighting_reason, sizeof rep.lighting_reason,
                      "background varies by %.4f (%.0f%% of the threshold %.4f): %s",
                      rep.lighting_range, 100 * rep.lighting_range / std::max(t_pre, 1e-12), t_pre,
                      correct ? (o.lighting == FC_IMAGE_ON ? "corrected (forced)" : "corrected")
                              : "uniform, not corrected");
    if (correct) {
        surf.surface = true;
        bg = surf;
        distances();
        /* second round: classify with the surface, re-estimate it */
        double t1 = std::max(otsu(d, dmax), noise_floor(otsu(d, dmax)));
        background s2 = bg;
        s2.surface = false;
        if (tile_surface(smp, d, t1, W, H, s2)) {
            s2.surface = true;
            bg = s2;
        }
        distances();
        t_otsu = otsu(d, dmax);
    }
    rep.lighting_corrected = correct;
    rep.threshold_otsu = t_otsu;
    rep.noise_floor = noise_floor(t_otsu);
    /* the noise: per channel, the sd of the background samples' departures from the
     * background model about their median (which takes off the offset the particles'
     * share of the samples gives the model), over those within 3.5 robust sd (1.4826
     * median absolute deviations) of it, leaving out particle edges; the rms over the
     * channels */
    {
        std::vector<float> eall; /* the departures, channel by channel */
        std::vector<size_t> sel; /* the background samples, at most 32768 of them (an sd
                                  * to 0.4 %): every stride-th */
        size_t nbg = 0;
        for (size_t i = 0; i < smp.size(); i++)
            nbg += d[i] <= t_otsu;
        const size_t stride = std::max<size_t>(1, (nbg + 32767) / 32768);
        for (size_t i = 0, j = 0; i < smp.size(); i++)
            if (d[i] <= t_otsu && j++ % stride == 0)
                sel.push_back(i);
        eall.resize(sel.size() * (size_t)ch);
        const size_t ns = sel.size();
        for (size_t j = 0; j < ns; j++) {
            const sample &q = smp[sel[j]];
            double b[3];
            bg.at(q.x + 0.5, q.y + 0.5, b);
            for (int k = 0; k < ch; k++)
                eall[(size_t)k * ns + j] = (float)(q.v[k] - b[k]);
        }
        double var = 0;
        for (int k = 0; k < ch; k++) {
            const float *e = eall.data() + (size_t)k * ns;
            const double lim = std::max(t_otsu, 1e-9);
            const double med = hist_median(
                ns, [&](size_t i) { return (double)e[i]; }, -lim, lim);
            const double mad = hist_median(
                ns, [&](size_t i) { return std::fabs(e[i] - med); }, 0.0, 2 * lim);
            /* then the rms within 3.5 of those sd: the median of quantised values moves
             * in steps of the quantum, the rms does not */
            const double cut = 3.5 * 1.4826 * mad;
            double ss = 0;
            size_t m = 0;
            for (size_t i = 0; i < ns; i++)
                if (std::fabs(e[i] - med) <= cut) {
                    ss += (e[i] - med) * (e[i] - med);
                    m++;
                }
            var += m ? ss / (double)m : 0.0;
        }
        rep.noise = std::sqrt(var / ch);
    }
    rep.threshold_manual = o.threshold >= 0;
    double t = o.threshold >= 0 ? o.threshold : std::max(0.5 * t_otsu, rep.noise_floor);
    rep.threshold = t;

    rep.seconds_background = seconds_since(t0);

    /* 3. mask */
    int64 t1 = cv::getTickCount();
    cv::Mat mask(H, W, CV_8U);
    make_mask(img, bg, t, scale, mask);
    double fgpx = (double)cv::countNonZero(mask);
    rep.foreground_fraction = fgpx / ((double)W * H);

    rep.seconds_mask = seconds_since(t1);

    /* 4. blobs */
    t1 = cv::getTickCount();
    std::vector<std::vector<cv::Point>> cs;
    /* two bands per thread: cv::findContours copies its input, and a thread's second band
     * reuses the memory of its first's copy instead of faulting in fresh pages (24 Mpx
     * bench: the blobs stage 0.066-0.096 s with one band per thread, 0.053-0.061 s with
     * two, 0.070-0.077 s with four, where more rows are traced again round the cuts) */
    outer_contours(mask, cs, std::min(2 * cv::getNumThreads(), 8));
    rep.blobs = cs.size();
    rep.seconds_blobs = seconds_since(t1);
    rep.seconds_particles = 0;
    std::vector<std::vector<cv::Point2f>> hulls;
    std::vector<part_flags> flags;
    std::vector<std::vector<double>> outlines;
    /* 4b, 5: the blobs' parts for a ring, and their measurement */
    /* the parts' masks, in one pool per thread (declared before parts, so destroyed after
     * them); a thread takes its pool from the registry the first time it works for this
     * call */
    std::mutex pools_mx;
    std::vector<std::unique_ptr<block_pool>> pools;
    std::vector<part> parts;
    std::vector<std::vector<std::pair<cv::Point, cv::Point>>> blob_cuts;
    /* per blob of at least min_area_px in its box (candidates, indices into cs): its
     * parts (filled, split), cuts, and whether it was too small or reached the border
     * (with the ring it was filled for) */
    std::vector<int> candidates, tiny;
    std::vector<std::vector<part>> per;
    std::vector<std::vector<std::pair<cv::Point, cv::Point>>> per_cuts;
    std::vector<int> per_small, per_border;
    for (size_t i = 0; i < cs.size(); i++) {
        cv::Rect b = cv::boundingRect(cs[i]);
        if ((double)b.width * b.height < o.min_area_px)
            tiny.push_back((int)i);
        else
            candidates.push_back((int)i);
    }
    per.resize(candidates.size());
    per_cuts.resize(candidates.size());
    per_small.assign(candidates.size(), 0);
    per_border.assign(candidates.size(), 0);
    static std::atomic<unsigned long> calls{0};
    const unsigned long call = ++calls;
    auto pool_of_thread = [&]() -> block_pool & {
        thread_local unsigned long tl_call = 0;
        thread_local block_pool *tl_pool = nullptr;
        if (tl_call != call) {
            std::lock_guard<std::mutex> lock(pools_mx);
            pools.push_back(std::make_unique<block_pool>());
            tl_pool = pools.back().get();
            tl_call = call;
        }
        return *tl_pool;
    };
    const double dmin_abs = o.split == FC_IMAGE_ON ? 1.0 : 2.0,
                 dmin_rel = o.split == FC_IMAGE_ON ? 0.0 : 0.15;
    auto at_border = [&](const cv::Rect &b, int r) {
        return b.x < r || b.y < r || b.x + b.width - 1 + r > W - 1 ||
               b.y + b.height - 1 + r > H - 1;
    };
    /* fills (and splits) candidate ci for a ring of r px */
    auto fill = [&](size_t ci, int r) {
        block_pool &pool = pool_of_thread();
        per[ci].clear();
        per_cuts[ci].clear();
        per_small[ci] = per_border[ci] = 0;
        const std::vector<cv::Point> &c = cs[(size_t)candidates[ci]];
        cv::Rect b = cv::boundingRect(c);
        cv::Mat m = cv::Mat::zeros(b.height, b.width, CV_8U);
        std::vector<std::vector<cv::Point>> one(1, c);
        cv::drawContours(m, one, 0, cv::Scalar(255), cv::FILLED, cv::LINE_8, cv::noArray(), 0,
                         -b.tl());
        int npx = cv::countNonZero(m);
        if (npx < o.min_area_px) {
            per_small[ci] = 1;
            return;
        }
        const bool border = at_border(b, r);
        per_border[ci] = border;
        if (border && !o.keep_border)
            return;
        std::vector<cv::Mat> ms;
        std::vector<cv::Point> offs;
        if (o.split != FC_IMAGE_OFF && !border) {
            split_blob(m, b.tl(), dmin_abs, dmin_rel, o.min_area_px, o.split == FC_IMAGE_AUTO, 0,
                       ms, offs, per_cuts[ci], &c, (double)npx);
        } else {
            ms.push_back(m);
            offs.push_back(b.tl());
        }
        for (size_t k = 0; k < ms.size(); k++) {
            part p;
            cv::Rect pr = cv::boundingRect(ms[k]);
            p.box = cv::Rect(offs[k] + pr.tl(), pr.size());
            /* a blob not split keeps the pixel count taken above */
            const bool tight = pr.size() == ms[k].size();
            p.mask = cv::Mat(pr.height, pr.width, CV_8U,
                             pool.take((size_t)pr.width * (size_t)pr.height));
            ms[k](pr).copyTo(p.mask);
            p.split = ms.size() > 1;
            p.border = border;
            p.npx = tight && ms.size() == 1 ? npx : cv::countNonZero(p.mask);
            per[ci].push_back(std::move(p));
        }
    };
    /* the parts for a ring of r px: every candidate filled the first time; afterwards
     * (another ring) only those whose border test the new ring changes, the rest kept */
    bool filled = false;
    auto build_parts = [&](const int r) {
        t1 = cv::getTickCount();
        if (!filled) {
            cv::parallel_for_(cv::Range(0, (int)candidates.size()), [&](const cv::Range &rg) {
                for (int ci = rg.start; ci < rg.end; ci++)
                    fill((size_t)ci, r);
            });
            filled = true;
        } else {
            for (size_t ci = 0; ci < candidates.size(); ci++)
                if (!per_small[ci] && at_border(cv::boundingRect(cs[(size_t)candidates[ci]]), r) !=
                                          (bool)per_border[ci])
                    fill(ci, r);
        }
        /* collect in order */
        rep.ring_px = r;
        rep.rejected_small = tiny.size();
        rep.rejected_border = rep.split_blobs = rep.split_parts = 0;
        res.small.clear();
        res.border.clear();
        res.cuts.clear();
        parts.clear();
        blob_cuts.clear();
        if (keep_image)
            for (int i : tiny)
                res.small.push_back(cs[(size_t)i]);
        {
            size_t np = 0; /* reserved: grown by doubling, parts were copied and faulted in */
            for (size_t ci = 0; ci < candidates.size(); ci++)
                np += per[ci].size();
            parts.reserve(np);
        }
        for (size_t ci = 0; ci < candidates.size(); ci++) {
            const std::vector<cv::Point> &c = cs[(size_t)candidates[ci]];
            if (per_small[ci]) {
                rep.rejected_small++;
                if (keep_image)
                    res.small.push_back(c);
                continue;
            }
            if (per_border[ci] && !o.keep_border) {
                rep.rejected_border++;
                if (keep_image)
                    res.border.push_back(c);
                continue;
            }
            int bi = -1;
            if (per[ci].size() > 1) {
                rep.split_blobs++;
                rep.split_parts += per[ci].size();
                bi = (int)blob_cuts.size();
                blob_cuts.push_back(per_cuts[ci]);
                if (keep_image)
                    res.cuts.insert(res.cuts.end(), per_cuts[ci].begin(), per_cuts[ci].end());
            } else if (per[ci].size() == 1 && per[ci][0].border && keep_image) {
                res.border.push_back(c);
            }
            for (const part &q : per[ci]) {
                parts.push_back(q); /* a copy: per keeps its parts for another ring */
                parts.back().blob = bi;
            }
        }

        rep.seconds_blobs += seconds_since(t1);
        res.particles.assign(parts.size(), fc_particle{});
        hulls.assign(parts.size(), {});
        flags.assign(parts.size(), part_flags{});
        outlines.assign(o.want_outlines ? parts.size() : 0, {});
    };
    /* 5. measure the parts: every one (stride 0), those whose index is a multiple of
     * stride (sample), or the others */
    auto measure_parts = [&](size_t stride, bool sample) {
        t1 = cv::getTickCount();
        measure_ctx ctx{&img,          &mask, &bg,         scale,      t,           rep.noise,
                        o.edge_select, luma,  rep.ring_px, o.subpixel, o.curvature, &blob_cuts};
        std::atomic<int> failed{0};
        cv::parallel_for_(cv::Range(0, (int)parts.size()), [&](const cv::Range &rg) {
            for (int i = rg.start; i < rg.end; i++) {
                if (stride > 0 && ((size_t)i % stride == 0) != sample)
                    continue;
                try {
                    measure_part(ctx, parts[(size_t)i], res.particles[(size_t)i], hulls[(size_t)i],
                                 flags[(size_t)i],
                                 o.want_outlines ? &outlines[(size_t)i] : nullptr);
                } catch (...) {
                    failed++;
                }
            }
        });
        if (failed)
            throw failure{FC_EINTERNAL, "measurement of a particle failed (please report)"};
        rep.seconds_particles += seconds_since(t1);
        rep.perimeter_raised = rep.blurred_edges = rep.noisy_edges = rep.curved_outlines =
            rep.luma_edges = 0;
        for (const part_flags &f : flags) {
            rep.perimeter_raised += f.raised;
            rep.blurred_edges += f.blurred;
            rep.noisy_edges += f.noisy;
            rep.curved_outlines += f.curved;
            rep.luma_edges += f.luma;
        }
    };
    /* The ring: o.ring_px, or automatic (0): 2 px, and where most outlines are blurred,
     * about 3 sigma, rounded up (ceil(3 sigma - 0.05)), their median sigma: the width over
     * which a blurred edge's coverage is summed whole (README: area bias by ring). The
     * choice is made on a sample of AUTO_SAMPLE parts spread over the list (all of them
     * if there are fewer) measured with 2 px; if it stays 2 px the others are measured,
     * else the blobs whose border test the new ring changes are filled again (build_parts)
     * and all parts measured with it. */
    const size_t AUTO_SAMPLE = 256;
    rep.ring_auto = o.ring_px == 0;
    rep.blur_sigma_median = 0;
    build_parts(o.ring_px > 0 ? o.ring_px : 2);
    const size_t stride = rep.ring_auto && parts.size() >= 2 * AUTO_SAMPLE
                              ? parts.size() / AUTO_SAMPLE
                              : 0; /* 0: all at once */
    measure_parts(stride, true);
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
        int r2 = rep.ring_px;
        if (rep.ring_auto && 2 * sig.size() > n)
            r2 = std::min(8, std::max(2, (int)std::ceil(3 * rep.blur_sigma_median - 0.05)));
        if (r2 != rep.ring_px) {
            build_parts(r2);
            measure_parts(0, true);
        } else if (stride > 0) {
            measure_parts(stride, false);
        }
    }
    rep.particles = res.particles.size();
    if (keep_image)
        res.hulls.swap(hulls);
    res.outlines.swap(outlines);

    rep.verdict = FC_IMAGE_MEASURED;
    if (rep.foreground_fraction > 0.9) {
        rep.verdict = FC_IMAGE_NO_BACKGROUND;
        std::snprintf(rep.verdict_reason, sizeof rep.verdict_reason,
                      "the foreground covers %.1f%% of the image: no background to measure against",
                      100 * rep.foreground_fraction);
        res.particles.clear();
        res.hulls.clear();
        res.outlines.clear();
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
    rep.seconds_measure = seconds_since(t0);
}

} // namespace fc_img

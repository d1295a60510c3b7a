/* feedcov image front end: the background colour, the lighting surface and the
 * threshold. GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <vector>

#include <opencv2/core.hpp>

#include "kernel/parallel.hpp"
#include "kernel/stats.hpp"
#include "segment/segment.hpp"

namespace fc_img
{

double estimate_background(const cv::Mat &img, double scale, const fc_image_options &o,
                           fc_image_report &rep, background &bg, double &dmax)
{
    const int W = img.cols, H = img.rows, ch = img.channels();
    /* 1. background colour from a subsample */
    big_vector<sample> smp;
    int step = std::max(1, (int)std::sqrt((double)W * H / 2.5e5));
    take_samples(img, step, scale, smp);
    bg.ch = ch;
    for (int k = 0; k < ch; k++)
        bg.c[k] = hist_median(
            smp.size(), [&](size_t i) { return smp[i].v[k]; }, 0.0, 1.0);
    /* the median is the background's only where the background covers most of the
     * image: the colour whose complement falls apart into compact islands is taken where
     * it clearly differs (background_class.cpp) */
    rep.background_by_appearance = 0;
    if (o.background != FC_IMAGE_OFF) {
        const int nx = std::max(0, (W - step / 2 + step - 1) / step),
                  ny = std::max(0, (H - step / 2 + step - 1) / step);
        rep.background_by_appearance =
            background_by_appearance(smp, nx, ny, ch, 0.04, o.background == FC_IMAGE_ON, bg.c,
                                     rep.background_reason, sizeof rep.background_reason);
    } else {
        std::snprintf(rep.background_reason, sizeof rep.background_reason,
                      "median colour (switched)");
    }
    for (int k = 0; k < 3; k++)
        rep.background[k] = bg.c[ch == 1 ? 0 : k];
    double lum = ch == 1 ? bg.c[0] : 0.114 * bg.c[0] + 0.587 * bg.c[1] + 0.299 * bg.c[2];
    rep.background_light = lum > 0.5;

    big_vector<float> d(smp.size());
    dmax = 0;
    /* the samples' distances in parallel; their maximum is the same in any order */
    auto distances = [&]() {
        std::mutex mx;
        dmax = 0;
        parallel_ranges(cv::Range(0, 64), [&](const cv::Range &r) {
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
    rep.noise = background_noise(smp, d, t_otsu, bg);
    rep.threshold_manual = o.threshold >= 0;
    const double t = o.threshold >= 0 ? o.threshold : std::max(0.5 * t_otsu, rep.noise_floor);
    rep.threshold = t;
    return t;
}

} // namespace fc_img

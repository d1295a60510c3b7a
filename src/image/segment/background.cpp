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

namespace
{

/* The background colour: the samples' median, or where the background covers less than
 * most of the image the colour whose complement falls apart into compact islands
 * (background_class.cpp); its lightness. */
void background_colour(const big_vector<sample> &smp, int step, int W, int H,
                       const fc_image_options &o, fc_image_report &rep, background &bg)
{
    const int ch = bg.ch;
    for (int k = 0; k < ch; k++)
        bg.c[k] = hist_median(
            smp.size(), [&](size_t i) { return smp[i].v[k]; }, 0.0, 1.0);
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
}

/* The samples' colour distances from bg into d, in parallel; returns their maximum (the
 * same in any order). */
double sample_distances(const big_vector<sample> &smp, const background &bg, big_vector<float> &d)
{
    std::mutex mx;
    double dmax = 0;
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
    return dmax;
}

/* The noise floor below threshold t: 3.5 times the median distance of the samples within
 * it, and 1.5 levels of quantisation. */
double noise_floor(const big_vector<float> &d, double t, double scale)
{
    return 3.5 * hist_median(
                     d.size(), [&](size_t i) { return d[i] <= t ? (double)d[i] : -1.0; }, 0.0,
                     std::max(t, 1e-9)) +
           1.5 * scale;
}

/* Whether the lighting surface is corrected for: forced, or where the background varies
 * by more than a quarter of the threshold t_pre; the range and the reason in rep. */
bool lighting_choice(const fc_image_options &o, bool have_surface, const background &surf,
                     const background &bg, double t_pre, fc_image_report &rep)
{
    rep.lighting_range = 0;
    if (have_surface) {
        for (int g = 0; g < surf.gw * surf.gh; g++) {
            double q = 0;
            for (int k = 0; k < bg.ch; k++) {
                double v = surf.grid[(size_t)g * bg.ch + k] - bg.c[k];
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
    return correct;
}

} // namespace

double estimate_background(const cv::Mat &img, double scale, const fc_image_options &o,
                           fc_image_report &rep, background &bg, double &dmax)
{
    const int W = img.cols, H = img.rows;
    /* 1. background colour from a subsample */
    big_vector<sample> smp;
    int step = std::max(1, (int)std::sqrt((double)W * H / 2.5e5));
    take_samples(img, step, scale, smp);
    bg.ch = img.channels();
    background_colour(smp, step, W, H, o, rep, bg);
    big_vector<float> d(smp.size());
    dmax = sample_distances(smp, bg, d);
    double t_otsu = otsu(d, dmax);
    double t_pre = std::max(t_otsu, noise_floor(d, t_otsu, scale));

    /* 2. uneven lighting: tile medians of the background */
    background surf = bg;
    bool have_surface = o.lighting != FC_IMAGE_OFF && tile_surface(smp, d, t_pre, W, H, surf);
    bool correct = lighting_choice(o, have_surface, surf, bg, t_pre, rep);
    if (correct) {
        surf.surface = true;
        bg = surf;
        dmax = sample_distances(smp, bg, d);
        /* second round: classify with the surface, re-estimate it */
        double t1 = std::max(otsu(d, dmax), noise_floor(d, otsu(d, dmax), scale));
        background s2 = bg;
        s2.surface = false;
        if (tile_surface(smp, d, t1, W, H, s2)) {
            s2.surface = true;
            bg = s2;
        }
        dmax = sample_distances(smp, bg, d);
        t_otsu = otsu(d, dmax);
    }
    rep.lighting_corrected = correct;
    rep.threshold_otsu = t_otsu;
    rep.noise_floor = noise_floor(d, t_otsu, scale);
    rep.noise = background_noise(smp, d, t_otsu, bg);
    rep.threshold_manual = o.threshold >= 0;
    const double t = o.threshold >= 0 ? o.threshold : std::max(0.5 * t_otsu, rep.noise_floor);
    rep.threshold = t;
    return t;
}

} // namespace fc_img

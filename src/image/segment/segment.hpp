/* feedcov image front end: the segmentation stages (src/image/segment/). Internal (C++
 * only). GPL-3.0-or-later.
 *
 * From a decoded image to the parts the measurement takes, each stage one file:
 *   background.cpp  the background colour, lighting and threshold (stage 1), with
 *   samples.cpp   the subsample it is estimated from,
 *   noise.cpp     the background's noise;
 *   lighting.cpp  a background surface over tiles, for uneven lighting;
 *   mask.cpp      the pixels whose colour distance from the background exceeds t;
 *   blobs.cpp     the mask's blobs filled, tested against the border, split by
 *   split.cpp     cuts at pairs of concavities (touching particles).
 * pipeline.cpp runs them in order. Every function is reentrant: it touches only its
 * arguments (the parallel loops inside use OpenCV's thread pool). */
#ifndef FEEDCOV_IMAGE_SEGMENT_HPP
#define FEEDCOV_IMAGE_SEGMENT_HPP

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "feedcov/image.h"
#include "image_impl.hpp"

namespace fc_img
{

/* The background: a constant colour or a bilinear surface over tile centres. */
struct background {
    int ch = 1;
    double c[3] = {0, 0, 0}; /* median colour, fraction of full scale */
    bool surface = false;
    int tile = 1, gw = 1, gh = 1;
    std::vector<float> grid; /* gh x gw x ch */

    void at(double x, double y, double out[3]) const
    {
        if (!surface) {
            for (int k = 0; k < ch; k++)
                out[k] = c[k];
            return;
        }
        double gx = x / tile - 0.5, gy = y / tile - 0.5;
        gx = std::min(std::max(gx, 0.0), (double)(gw - 1));
        gy = std::min(std::max(gy, 0.0), (double)(gh - 1));
        int x0 = std::min((int)gx, gw - 1), y0 = std::min((int)gy, gh - 1);
        int x1 = std::min(x0 + 1, gw - 1), y1 = std::min(y0 + 1, gh - 1);
        double fx = gx - x0, fy = gy - y0;
        for (int k = 0; k < ch; k++) {
            double a = grid[((size_t)y0 * gw + x0) * ch + k],
                   b = grid[((size_t)y0 * gw + x1) * ch + k];
            double cc = grid[((size_t)y1 * gw + x0) * ch + k],
                   d = grid[((size_t)y1 * gw + x1) * ch + k];
            out[k] = (1 - fy) * ((1 - fx) * a + fx * b) + fy * ((1 - fx) * cc + fx * d);
        }
    }
};

struct sample {
    float v[3];
    int x, y;
};

/* A part to measure: one blob, or one piece of a split blob. */
struct part {
    cv::Rect box;  /* of mask, image coordinates */
    cv::Mat mask;  /* box-sized, 255 inside */
    int blob = -1; /* index into blob cuts */
    bool split = false;
    bool border = false;
    int npx = 0;
};

/* Stage 1 (background.cpp): the background's median colour from a subsample, the
 * lighting surface where it varies (o.lighting), the noise and the threshold: fills the
 * report's background, lighting, threshold and noise fields, bg, and dmax, the largest
 * colour distance of a sample; returns the threshold on the colour distance. */
double estimate_background(const cv::Mat &img, double scale, const fc_image_options &o,
                           fc_image_report &rep, background &bg, double &dmax);

/* The background colour judged by appearance (background_class.cpp): among the main
 * colours of the smooth samples (nx x ny of them, on a grid, in raster order), the one
 * whose complement falls apart into compact islands, where it clearly beats the colour in
 * c (the median), or wherever it is best (always); then c is its class's median colour
 * and true is returned; else c is left. why gets a short note either way. */
bool background_by_appearance(const big_vector<sample> &smp, int nx, int ny, int ch, double min_t,
                              bool always, double c[3], char *why, size_t whylen);

/* The share of the complement of the class of colour c (colour distance above max(Otsu,
 * min_t)) in g that lies in compact islands (solidity >= 0.75, below a quarter of the
 * image); the class as a mask in *bgmask if not null. */
double islands_score(const cv::Mat &g, const cv::Vec3d &c, double min_t, cv::Mat *bgmask);

/* The background's noise (noise.cpp): per channel, the sd of the background samples'
 * (d <= t_otsu) departures from the background model about their median (which takes
 * off the offset the particles' share of the samples gives the model), over those within
 * 3.5 robust sd (1.4826 median absolute deviations) of it, leaving out particle edges;
 * the rms over the channels. */
double background_noise(const big_vector<sample> &smp, const big_vector<float> &d, double t_otsu,
                        const background &bg);

/* Every step-th pixel of every step-th row (from step / 2), as fractions of full scale
 * (scale: 1 / 255 or 1 / 65535), in raster order; grey images fill v[0] only. */
void take_samples(const cv::Mat &img, int step, double scale, big_vector<sample> &out);

/* The Euclidean colour distance of a sample from the background at its pixel centre. */
double dist_to(const background &bg, const sample &s);

/* Tile medians of the samples classed as background (distance d <= t from bg): tiles of
 * about 1/24 of the image's larger side, those without enough background filled from
 * their neighbours, then a 3x3 median of the grid. Sets bg's grid, tile and grid size
 * (not bg.surface); false if no tile has enough background. */
bool tile_surface(const big_vector<sample> &smp, const big_vector<float> &d, double t, int W, int H,
                  background &bg);

/* The mask's values: a pixel over the threshold, a faint particle's pixel (weak.cpp),
 * one well above the noise of the smoothed image; 0 elsewhere. */
const unsigned char MASK_ON = 255, MASK_WEAK = 64, MASK_WEAK_SURE = 128;

/* Faint particles (weak.cpp): pixels whose colour distance in sm, the image img smoothed
 * by a Gaussian of 1 px (BORDER_REPLICATE), exceeds t_weak, 4.5 (grey: 4) times the
 * smoothed background's noise, marked MASK_WEAK (MASK_WEAK_SURE beyond twice that) in mask
 * where no pixel of the mask lies within 3 px, with the gaps their closing fills. sm may
 * be empty: then it is computed a band at a time, and never held whole. Nothing is marked
 * (0 returned, t_weak 0) where t_weak would not lie below the threshold t. */
size_t add_weak_particles(const cv::Mat &img, const cv::Mat &sm, const background &bg, double scale,
                          double t, cv::Mat &mask, double &t_weak);

/* The background's noise in the smoothed image sm: per channel, the robust sd of the
 * departures from the model of the pixels below Otsu's threshold, on a grid of about
 * 65 000 (weak.cpp). */
double smoothed_noise(const cv::Mat &sm, const background &bg, double scale);

/* Fills the textured particles that mask holds in pieces: each region of at least
 * min_area pixels of the mask of img smoothed by 2 px (thresholded at 4.5 of its noise's
 * sd, 4 in grey, at most t) that holds three pieces of mask or more and that mask
 * covers by less than 60 % is set whole
 * (texture.cpp). Returns the number of regions filled; t_s, the threshold used. */
size_t fill_textured(const cv::Mat &img, const background &bg, double scale, double t,
                     double min_area, cv::Mat &mask, double &t_s);

/* mask (H x W, CV_8U, allocated by the caller): 255 where the colour distance from the
 * background exceeds t, else 0. img: 8 or 16 bit, 1 or 3 channels. */
void make_mask(const cv::Mat &img, const background &bg, double t, double scale, cv::Mat &mask);

/* Splits a blob mask at pairs of deep concavities, recursively (see split.cpp). */
void split_blob(const cv::Mat &m, cv::Point off, double dmin_abs, double dmin_rel, double min_area,
                bool check_parts, int depth, std::vector<cv::Mat> &masks,
                std::vector<cv::Point> &offs, std::vector<std::pair<cv::Point, cv::Point>> &cuts,
                const std::vector<cv::Point> *outer = nullptr, double area = -1);

/* The brightness ratio k = I . T / T . T of colour I (ch channels) to the tray's T, and
 * the distance r of I from the line through T (0 in grey): a shadow is I = k T. */
inline void shadow_of(const float *v, const double *t, int ch, double &k, double &r)
{
    double tt = 0, vt = 0;
    for (int c = 0; c < ch; c++) {
        tt += t[c] * t[c];
        vt += v[c] * t[c];
    }
    k = tt > 0 ? vt / tt : 1.0;
    double q = 0;
    for (int c = 0; c < ch; c++) {
        const double e = v[c] - k * t[c];
        q += e * e;
    }
    r = std::sqrt(q);
}

/* What remove_shadow reads besides the blob (shadow.cpp). */
struct shadow_ctx {
    const cv::Mat *img; /* 8 or 16 bit, 3 channels (grey images have no shadow test) */
    double scale;
    const background *bg; /* the tray's colour T */
    double eps;           /* the largest distance of a shadow's colour from the line of T */
    double kmin, kmax;    /* the brightness ratios k of I = k T taken for shadow */
    double min_area;      /* pieces smaller are dropped */
};

/* Whether a colour of brightness ratio k and distance r from the tray's line (shadow_of)
 * is shadow-like: the tray's colour, darker, kmin <= k < kmax, within eps of the line. */
inline bool shadow_like(const shadow_ctx &c, double k, double r)
{
    return k >= c.kmin && k < c.kmax && r <= c.eps;
}

/* A filled region's solidity from its outer contour c (pixel centres) and pixel count:
 * npx over the pixels of the contour's hull grown by half a pixel (its area, half its
 * perimeter and one). */
double pixel_solidity(const std::vector<cv::Point> &c, double npx); /* blobs.cpp */

/* eps for shadow_ctx: 1.5 times the 99th percentile of the tray pixels' distance from the
 * line through their background colour, in the smoothed image sm, over a grid of about
 * 65 000 pixels whose colour distance from the background is at most t (a few times the
 * noise: the tray's own pixels); 0 for grey images
 * or too few tray pixels. */
double shadow_tolerance(const cv::Mat &sm, const background &bg, double scale, double t);

/* Parts blob m (at off) where cast shadows join particles (shadow.cpp): its shadow-like
 * pixels (colour k T within eps of the line through the tray's colour T, kmin <= k <
 * kmax), in thin regions where they reach its outline, are taken off; if that leaves two
 * parts or more (outlines filled, at least min_area pixels), true, with the parts, grown
 * back over the shadow-like pixels within 3 px, appended; true and nothing appended if it
 * leaves no part or the blob is thin shadow but for less than 20 % of it; else false (the blob
 * stays whole, as it also does where the rest would be less than 40 % of it). */
bool remove_shadow(const shadow_ctx &c, const cv::Mat &m, cv::Point off,
                   std::vector<cv::Mat> &pieces, std::vector<cv::Point> &offs);

/* Grows the mask's blobs (MASK_ON, from threshold t_high) into the pixels of the smoothed
 * image sm (3 channels) whose colour distance from the background exceeds t_low, or 4.5
 * times the smoothed image's noise where that is more, which are connected to them and
 * not shadow-like (sc) (grow.cpp). Returns the number of pixels added; t_used, the low
 * threshold (0, nothing added, where it is not below t_high). */
size_t grow_blobs(const cv::Mat &sm, const background &bg, double t_high, double t_low,
                  double scale, const shadow_ctx &sc, cv::Mat &mask, double &t_used);

/* Pile mode (pile.cpp): the image parted along the dark gaps and edges between the
 * particles of a pile with no tray in view, by a watershed from the particles' cores;
 * the regions of at least min_area px in parts (small: those left out). Returns the
 * number of cores; gap_px, the radius of the black top-hat that took the gaps. */
size_t pile_parts(const cv::Mat &img, double scale, double min_area, int &gap_px,
                  std::vector<part> &parts, size_t &small);

/* Stage 4 (blobs.cpp): the outer contours of the mask, each filled (holes closed),
 * tested against the border for a ring and split (split.cpp) into parts. */
using cut_list = std::vector<std::pair<cv::Point, cv::Point>>;

/* The parts for one ring, in the contours' order, and what was left out. */
struct blob_parts {
    std::vector<part> parts;         /* their masks belong to the blob_set */
    std::vector<cut_list> blob_cuts; /* per split blob (part.blob indexes it) */
    size_t rejected_small = 0, rejected_border = 0, split_blobs = 0, split_parts = 0;
    size_t shadows = 0; /* blobs whose cast shadow was taken off */
    /* with keep_image, for the overlay: the contours too small, cut by the border, and
     * every cut */
    std::vector<std::vector<cv::Point>> small, border;
    cut_list cuts;
};

/* The blobs of one mask. Their parts can be asked for with one ring, then another: only
 * the blobs whose border test the new ring changes are filled again. Not copyable; one
 * thread calls it (its loops run on OpenCV's threads). */
class blob_set
{
  public:
    /* sc: the shadow test, or null for none */
    blob_set(const cv::Mat &mask, const fc_image_options &o, const shadow_ctx *sc);
    ~blob_set();
    blob_set(const blob_set &) = delete;
    blob_set &operator=(const blob_set &) = delete;
    size_t count() const
    {
        return cs_.size();
    }
    void parts_for_ring(int r, bool keep_image, blob_parts &out);

  private:
    const fc_image_options o_;
    const cv::Mat &mask_;
    const shadow_ctx *sc_;
    const int W_, H_;
    std::vector<std::vector<cv::Point>> cs_;
    /* per blob of at least min_area_px in its box (candidates_, indices into cs_): its
     * parts (filled, split), cuts, and whether it was too small or reached the border
     * (with the ring it was filled for) */
    std::vector<int> candidates_, tiny_;
    std::vector<std::vector<part>> per_;
    std::vector<cut_list> per_cuts_;
    std::vector<int> per_small_, per_border_, per_shadow_;
    bool filled_ = false;
    /* the parts' masks, in one pool per thread */
    std::mutex pools_mx_;
    std::vector<std::unique_ptr<block_pool>> pools_;
    unsigned long call_ = 0;
    block_pool &pool_of_thread();
    bool at_border(const cv::Rect &b, int r) const;
    unsigned char level(const cv::Rect &b, const cv::Mat &m) const;
    void fill(size_t ci, int r);
};

} // namespace fc_img

#endif

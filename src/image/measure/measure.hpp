/* feedcov image front end: the sub-pixel measurement of a particle (src/image/measure/).
 * Internal (C++ only). GPL-3.0-or-later.
 *
 *   part.cpp              one part: coverage, area, moments, boundary points, hull;
 *   edge_model.cpp        the box-filtered straight edge's coverage and its inverse;
 *   edge_select.cpp       boundary points chosen by their neighbours' coverage (noise);
 *   corners.cpp           polygon corners restored on the hull;
 *   curvature.cpp         the hull corrected for curvature (sharp and blurred outlines);
 *   blurred_interior.cpp  the area corrected for a blurred interior colour;
 *   hull.cpp              perimeter, area, Feret diameters of a convex polygon;
 *   outline.cpp           the 0.5-level outline (marching squares), simplified.
 * Every function is reentrant; measure_part keeps its work buffers per thread. */
#ifndef FEEDCOV_IMAGE_MEASURE_HPP
#define FEEDCOV_IMAGE_MEASURE_HPP

#include <cstddef>
#include <type_traits>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "feedcov/image.h"
#include "image_impl.hpp"
#include "segment/segment.hpp"

namespace fc_img
{

/* Perimeter and area of a polygon (closed; area by the shoelace formula, absolute). */
double hull_perimeter(const std::vector<cv::Point2f> &h);
double hull_area(const std::vector<cv::Point2f> &h);

/* The perimeter of the polygon through the points extreme in the 8 directions of the
 * compass, taken in turn: inscribed in their convex hull, so at most its perimeter. */
double inscribed_perimeter(const std::vector<cv::Point2f> &pts);

/* Largest and smallest caliper width of a convex polygon (rotating calipers). */
void feret(const std::vector<cv::Point2f> &h, double &fmax, double &fmin);

/* The box-filtered straight edge (edge_model.cpp): the coverage of a pixel whose centre
 * lies at signed depth z inside a half-plane with unit normal n, a = max(|nx|, |ny|),
 * b = min(|nx|, |ny|); edge_depth inverts it for 0 < c < 1. */
double edge_coverage(double z, double a, double b);
double edge_depth(double c, double a, double b);

/* A particle's coverage image, for testing a model of its outline: pixel (x, y) of the
 * w x h arrays covers [ox + x, ox + x + 1] x [oy + y, oy + y + 1] in the image frame;
 * only pixels of weight > 0 belong to the particle. */
struct cov_view {
    const float *cov, *wgt;
    int w, h;
    double ox, oy;
};

/* Restores polygon corners that the boundary points round off (corners.cpp). h: the
 * hull; pts: the boundary points; blur: the edge's blur sigma (0 sharp); view: the
 * coverage to check each corner against (sharp edges that are not noisy), or null;
 * noise: the coverage noise; restored: whether a corner or cut was put in. */
std::vector<cv::Point2f> sharpen_corners(const std::vector<cv::Point2f> &h,
                                         const std::vector<cv::Point2f> &pts, double blur,
                                         const cov_view *view, double noise, bool &restored);

/* The sharp outlines' curvature correction (curvature.cpp): each vertex between two
 * sides shorter than 3 px moved outward by beta times the curvature there; moved counts
 * them. */
std::vector<cv::Point2f> curvature_correct(const std::vector<cv::Point2f> &h, double beta,
                                           size_t &moved);

/* The integral of the curvature squared of an ellipse of the given aspect ratio (1..3)
 * over a circle's, both times the perimeter (curvature.cpp). */
double ellipse_k2(double aspect);

/* The convex polygon h with every side moved outward by d px (curvature.cpp). */
std::vector<cv::Point2f> offset_hull(const std::vector<cv::Point2f> &h, double d);

/* The factor m by which a blurred particle's interior colour falls short of its own
 * (blurred_interior.cpp). */
double blurred_interior(const std::vector<cv::Point2f> &h, double s, const unsigned char *own,
                        const float *din, float thr, bool all_own, int w, int hh, double ox,
                        double oy);

/* The 0.5 level of g by marching squares, the loop of largest area, in the grid
 * coordinates of pixel centres (outline.cpp). */
std::vector<cv::Point2f> iso_outline(const cv::Mat &g);

/* The outline kept for a particle, simplified to within 0.05 px where it stays simple,
 * in image coordinates (x0 y0 x1 y1 ...); empty if no valid outline (outline.cpp). */
std::vector<double> keep_outline(const std::vector<cv::Point2f> &loop, cv::Point2f origin);

/* One thread's work buffers for measure_part, kept from particle to particle (a
 * particle's ROI is a few thousand pixels, so a dozen allocations for each one would be
 * a noticeable part of measuring it); a buffer grown past 16 MB for one large particle is
 * given back after it. */
struct scratch {
    std::vector<unsigned char> own, others;
    std::vector<float> dOwn, dOth, dIn, wgt, cov, covA, fbuf;
    std::vector<int> temp;
    std::vector<cv::Point2f> pts, half, nrm, kept, traced;
    std::vector<float> cval;
    std::vector<int> pix, at;
    template <typename T> static T *sized(std::vector<T> &v, size_t n)
    {
        if (v.size() < n)
            v.resize(n);
        return v.data();
    }
    void trim()
    {
        const size_t big = (size_t)16 << 20;
        auto drop = [&](auto &v) {
            if (v.capacity() * sizeof(v[0]) > big)
                std::vector<typename std::decay_t<decltype(v)>::value_type>().swap(v);
        };
        drop(own);
        drop(others);
        drop(dOwn);
        drop(dOth);
        drop(dIn);
        drop(wgt);
        drop(cov);
        drop(covA);
        drop(fbuf);
        drop(temp);
        drop(pts);
        drop(traced);
        drop(half);
        drop(nrm);
        drop(kept);
        drop(cval);
        drop(pix);
        drop(at);
    }
};

/* What measure_part reads besides the part: the image, the whole mask, the background
 * model and the settings of the call. */
struct measure_ctx {
    const cv::Mat *img;
    const cv::Mat *mask;
    const background *bg;
    double scale;
    double threshold;
    double noise; /* the background's noise per channel (fc_image_report.noise) */
    fc_image_switch edge_select;
    int luma;    /* locate colour edges in the luma's coverage (fc_image_options.luma_edges) */
    int shadows; /* particles holding a cast shadow measured against it */
    double shadow_eps; /* colour: a shadow's largest distance from the tray's line
                          (shadow_tolerance) */
    int ring;
    int subpixel;
    int curvature;
    const std::vector<std::vector<std::pair<cv::Point, cv::Point>>> *blob_cuts;
};

/* What measure_part did to a part's outline. */
struct part_flags {
    bool raised;      /* the perimeter was raised to the circle's */
    bool hull_raised; /* the hull area was raised to the area */
    bool blurred;     /* the outline came from the 0.5 level */
    bool noisy;       /* the boundary points were chosen by their neighbours (select_points) */
    bool curved;      /* the hull was corrected for curvature (curvature_correct) */
    bool luma;        /* the edges were located in the luma's coverage */
    bool chroma;      /* the coverage came from the colour orthogonal to the tray's (shadows) */
    bool field;       /* the coverage against a local background field */
    bool traced;      /* the outline traced at the edge's steepest step (edge_trace.cpp) */
    bool degenerate;  /* measured as no particle can be: its own colour within half the
                       * threshold of the background, a coverage area below a quarter of its
                       * pixels or above twice its pixels and ring, or a value not finite */
    double sigma;     /* blurred: the blur estimated from the edge width, px */
};

/* The outline of a particle whose edge borders a cast shadow: along rays from the centre
 * of its inner pixels (din >= 1.5), the steepest descent of the coverage cov within a few
 * pixels of the part's mask own, in image coordinates (the grids' origin at origin).
 * False where fewer than 80 % of the rays found a step (edge_trace.cpp). */
bool trace_outline(const cv::Mat &cov, const cv::Mat &own, const cv::Mat &din, cv::Point2d origin,
                   std::vector<cv::Point2f> &outline);

/* Keeps the boundary points whose coverage, predicted from their neighbours' points,
 * lies in (0.1, 0.9) (edge_select.cpp; see there). On entry pts holds the candidates and
 * S.nrm, S.cval, S.pix their normals, coverages and pixels (index y * w + x in the w x h
 * region at origin). */
void select_points(scratch &S, int w, int h, cv::Point origin, std::vector<cv::Point2f> &pts);

/* Measures one part: coverage area, centroid, moments, sub-pixel hull (part.cpp). out
 * gets the particle, hull its hull (image coordinates), fl what was done; outline, if
 * not null, the 0.5-level outline. Uses a per-thread scratch; throws on failure. */
void measure_part(const measure_ctx &c, const part &p, fc_particle &out,
                  std::vector<cv::Point2f> &hull, part_flags &fl, std::vector<double> *outline);

/* The convexity check of the segmentation: rep.convexity_checked, nonconvex,
 * segmentation_warning and segmentation_reason from the kept particles
 * (convexity.cpp; see fc_image_report). */
void check_convexity(const std::vector<fc_particle> &particles, fc_image_report &rep);

} // namespace fc_img

#endif

/* feedcov image front end: a particle's quantities on the tray plane, from its outline and
 * hull mapped through the image-to-tray homography (fc_plane_particle). GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>

#include "calib/calib.hpp"
#include "image_impl.hpp"
#include "measure/measure.hpp"

namespace fc_img
{

namespace
{

/* Signed area and centroid of a closed polygon (shoelace; Green's theorem). */
double polygon_moments(const std::vector<cv::Point2d> &p, cv::Point2d &c)
{
    double a = 0, cx = 0, cy = 0;
    for (size_t i = 0, n = p.size(); i < n; i++) {
        const cv::Point2d &u = p[i], &v = p[(i + 1) % n];
        const double cr = u.x * v.y - v.x * u.y;
        a += cr;
        cx += (u.x + v.x) * cr;
        cy += (u.y + v.y) * cr;
    }
    a *= 0.5;
    c = a != 0 ? cv::Point2d(cx / (6 * a), cy / (6 * a)) : cv::Point2d(0, 0);
    return a;
}

/* The aspect ratio of a closed polygon's inertia ellipse, sqrt(l1 / l2) of the eigenvalues
 * of its central second moments (Green's theorem over its edges); 0 if degenerate. */
double polygon_aspect(const std::vector<cv::Point2d> &p)
{
    if (p.size() < 3)
        return 0;
    const cv::Point2d o = p[0]; /* moments about a vertex: no cancellation far from 0 */
    double a = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    for (size_t i = 0, n = p.size(); i < n; i++) {
        const cv::Point2d u = p[i] - o, v = p[(i + 1) % n] - o;
        const double cr = u.x * v.y - v.x * u.y;
        a += cr / 2;
        sx += (u.x + v.x) * cr / 6;
        sy += (u.y + v.y) * cr / 6;
        sxx += (u.x * u.x + u.x * v.x + v.x * v.x) * cr / 12;
        syy += (u.y * u.y + u.y * v.y + v.y * v.y) * cr / 12;
        sxy += (u.x * v.y + 2 * u.x * u.y + 2 * v.x * v.y + v.x * u.y) * cr / 24;
    }
    if (a == 0)
        return 0;
    const double cx = sx / a, cy = sy / a;
    const double ixx = sxx / a - cx * cx, iyy = syy / a - cy * cy, ixy = sxy / a - cx * cy;
    const double m = 0.5 * (ixx + iyy), d = std::sqrt(0.25 * (ixx - iyy) * (ixx - iyy) + ixy * ixy);
    return m - d > 0 ? std::sqrt((m + d) / (m - d)) : 0;
}

/* Ratio of a mapped quantity to the unmapped one, where both are positive; else 0. */
double ratio(double mapped, double px)
{
    return px > 0 && mapped > 0 ? mapped / px : 0;
}

} // namespace

void plane_measure(const plane_map &m, const fc_particle &p, const std::vector<cv::Point2f> &hull,
                   const std::vector<double> &outline, fc_plane_particle &out,
                   std::vector<double> *outline_mm)
{
    const double J = m.area_scale(p.cx_px, p.cy_px); /* mm^2 per px^2 at the centroid */
    out.mm_per_px = std::sqrt(J);
    const cv::Point2d c = m.to_tray(p.cx_px, p.cy_px);
    /* the outline: the mean area scale over the particle, and the centroid's shift */
    std::vector<cv::Point2d> ol, om;
    for (size_t i = 0; i + 1 < outline.size(); i += 2)
        ol.emplace_back(outline[i], outline[i + 1]);
    om = ol;
    m.to_tray(om);
    if (outline_mm) {
        outline_mm->clear();
        for (const cv::Point2d &q : om) {
            outline_mm->push_back(q.x);
            outline_mm->push_back(q.y);
        }
    }
    /* the hull mapped (convex on the near side of the horizon) */
    std::vector<cv::Point2f> hp(hull.begin(), hull.end()), hm;
    std::vector<cv::Point2d> ht(hull.begin(), hull.end());
    m.to_tray(ht);
    for (const cv::Point2d &t : ht)
        hm.emplace_back((float)t.x, (float)t.y);
    cv::Point2d cl, cm;
    double a_scale = ol.size() >= 3 ? ratio(std::fabs(polygon_moments(om, cm)),
                                            std::fabs(polygon_moments(ol, cl)))
                                    : 0;
    cv::Point2d shift(0, 0);
    if (a_scale > 0) /* the mapped region's centroid against the mapped centroid */
        shift = cm - m.to_tray(cl.x, cl.y);
    if (a_scale == 0 && hull.size() >= 3)
        a_scale = ratio(hull_area(hm), hull_area(hp));
    if (a_scale == 0)
        a_scale = J;
    out.cx_mm = c.x + shift.x;
    out.cy_mm = c.y + shift.y;
    out.area_mm2 = p.area_px * a_scale;
    out.eq_diameter_mm = std::sqrt(4 * out.area_mm2 / PI);
    /* lengths of the mapped hull, with the px values' own corrections (the perimeter raised
     * to the circle's, the hull area to the area) carried over as ratios */
    double hp_per = 0, hm_per = 0, fmax_p = 0, fmin_p = 0, fmax_m = 0, fmin_m = 0;
    if (hull.size() >= 3) {
        hp_per = hull_perimeter(hp);
        hm_per = hull_perimeter(hm);
        feret(hp, fmax_p, fmin_p);
        feret(hm, fmax_m, fmin_m);
    }
    const double l = out.mm_per_px; /* without a hull: the local scale */
    const double rp = ratio(hm_per, hp_per), rmax = ratio(fmax_m, fmax_p),
                 rmin = ratio(fmin_m, fmin_p), ra = ratio(hull_area(hm), hull_area(hp));
    out.hull_perimeter_mm = p.hull_perimeter_px * (rp > 0 ? rp : l);
    out.feret_max_mm = p.feret_max_px * (rmax > 0 ? rmax : l);
    out.feret_min_mm = p.feret_min_px * (rmin > 0 ? rmin : l);
    out.hull_area_mm2 = p.hull_area_px * (hull.size() >= 3 && ra > 0 ? ra : a_scale);
    /* as in the image (fc_particle): the hull's perimeter at least the circle's of the
     * area, its area at least the area (the outline's and the hull's ratios differ by the
     * map's variation between their points) */
    out.hull_perimeter_mm = std::max(out.hull_perimeter_mm, std::sqrt(4 * PI * out.area_mm2));
    out.hull_area_mm2 = std::max(out.hull_area_mm2, out.area_mm2);
    /* the moments' aspect ratio, as the outline's changes from the image to the tray */
    const double rar = ratio(polygon_aspect(om), polygon_aspect(ol));
    out.aspect_ratio = rar > 0 ? std::max(1.0, p.aspect_ratio * rar) : p.aspect_ratio;
}

} // namespace fc_img

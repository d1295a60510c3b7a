/* feedcov image front end: the segmentation checked by the outlines' convexity.
 * GPL-3.0-or-later.
 *
 * The predictor's particles are convex or nearly so, and an outline found whole has a
 * solidity (area over hull area) near 1; pieces of a textured particle, a particle found
 * in fragments where it is close to the tray's colour, or several particles joined into
 * one, have outlines far from convex. On the photo-like scenes of tools/photo_scenes.sh
 * the share of such outlines follows the error of the prediction (docs/accuracy.md), so
 * it warns where the figures built on an image's table are not to be trusted. */
#include <cstdio>

#include "measure/measure.hpp"

namespace fc_img
{

void check_convexity(const std::vector<fc_particle> &particles, fc_image_report &rep)
{
    rep.convexity_checked = rep.nonconvex = 0;
    for (const fc_particle &p : particles) {
        if (!(p.area_px >= FC_IMAGE_CONVEXITY_MIN_AREA))
            continue;
        rep.convexity_checked++;
        rep.nonconvex += p.solidity < FC_IMAGE_CONVEXITY_SOLIDITY;
    }
    rep.segmentation_warning =
        rep.convexity_checked >= (size_t)FC_IMAGE_CONVEXITY_MIN_COUNT &&
        (double)rep.nonconvex > FC_IMAGE_CONVEXITY_SHARE * (double)rep.convexity_checked;
    rep.segmentation_reason[0] = '\0';
    if (rep.segmentation_warning)
        std::snprintf(rep.segmentation_reason, sizeof rep.segmentation_reason,
                      "%zu of %zu particles of %g px^2 or more (%.0f%%) are far from convex "
                      "(solidity below %g): if the particles are convex, the segmentation "
                      "found pieces of them or joined several; check the overlay",
                      rep.nonconvex, rep.convexity_checked, FC_IMAGE_CONVEXITY_MIN_AREA,
                      100.0 * (double)rep.nonconvex / (double)rep.convexity_checked,
                      FC_IMAGE_CONVEXITY_SOLIDITY);
}

} // namespace fc_img

/* feedcov: the capacity model of a feeder (include/feedcov/capacity.h).
 * GPL-3.0-or-later. */
#include "feedcov/capacity.h"

#include <math.h>
#include <stddef.h>

static const char *const KEYS[FC_CAP_COUNT] = {"feed_area_m2_per_s",
                                               "feed_particles_per_s",
                                               "feed_kg_per_h",
                                               "free_area_m2_per_s",
                                               "free_coverage",
                                               "free_particles_per_s",
                                               "free_kg_per_h",
                                               "stick_area_m2_per_s",
                                               "stick_coverage",
                                               "stick_particles_per_s",
                                               "stick_kg_per_h",
                                               "recirculated_share",
                                               "free_share_of_sorter_capacity",
                                               "stick_share_of_sorter_capacity"};

const char *fc_capacity_key(fc_capacity_figure what)
{
    return (int)what >= 0 && what < FC_CAP_COUNT ? KEYS[what] : NULL;
}

int fc_capacity_applies(const fc_capacity_feeder *feeder, fc_capacity_figure what)
{
    switch (what) {
    case FC_CAP_FEED_KG:
    case FC_CAP_FREE_KG:
    case FC_CAP_STICK_KG:
        return feeder->density > 0;
    case FC_CAP_FREE_SORTER:
    case FC_CAP_STICK_SORTER:
        return feeder->sorter > 0;
    default:
        return (int)what >= 0 && what < FC_CAP_COUNT;
    }
}

double fc_capacity_value(const fc_capacity_feeder *feeder, const fc_capacity_point *point,
                         fc_capacity_figure what)
{
    double Q = feeder->plane_rate, w = point->omega;
    double fr = point->rho_free, sr = point->rho_stick;
    double particles = w * Q / (point->mean_area_mm2 * 1e-6); /* fed particles per second */
    switch (what) {
    case FC_CAP_FEED_AREA:
        return w * Q;
    case FC_CAP_FEED_PARTICLES:
        return particles;
    case FC_CAP_FEED_KG:
        return w * Q * feeder->density * 3600.0;
    case FC_CAP_FREE_AREA:
        return fr * Q;
    case FC_CAP_FREE_COVERAGE:
        return fr;
    case FC_CAP_FREE_PARTICLES:
        return point->n_free * particles;
    case FC_CAP_FREE_KG:
        return fr * Q * feeder->density * 3600.0;
    case FC_CAP_STICK_AREA:
        return sr * Q;
    case FC_CAP_STICK_COVERAGE:
        return sr;
    case FC_CAP_STICK_PARTICLES:
        return point->n_stick * particles;
    case FC_CAP_STICK_KG:
        return sr * Q * feeder->density * 3600.0;
    case FC_CAP_RECIRCULATED: /* the share of the fed area (and mass) not in the bottom layer */
        return w > 0 ? 1.0 - sr / w : 0.0;
    case FC_CAP_FREE_SORTER:
        return fr / feeder->sorter;
    case FC_CAP_STICK_SORTER:
        return sr / feeder->sorter;
    default:
        return NAN;
    }
}

fc_status fc_capacity_feeder_check(const fc_capacity_feeder *feeder, fc_error *err)
{
    if (!(feeder->plane_rate > 0) || !isfinite(feeder->plane_rate))
        return fc_error_set(err, FC_EINVAL, "plane rate %g m^2/s is invalid: it must be > 0",
                            feeder->plane_rate);
    if (!(feeder->density >= 0) || !isfinite(feeder->density))
        return fc_error_set(err, FC_EINVAL, "areal density %g kg/m^2 is invalid: it must be >= 0",
                            feeder->density);
    if (!(feeder->sorter >= 0 && feeder->sorter <= 1))
        return fc_error_set(err, FC_EINVAL,
                            "sorter capacity %g is invalid: it is a coverage in [0, 1]",
                            feeder->sorter);
    return FC_OK;
}

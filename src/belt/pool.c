/* feedcov: the belt monitor, frames pooled (include/feedcov/belt.h). GPL-3.0-or-later. */
#include <math.h>
#include <stddef.h>

#include "belt_impl.h"

fc_status fc_belt_pool(size_t n, const fc_belt_frame *frames, const fc_belt_options *opt,
                       fc_belt_frame *out, fc_error *err)
{
    fc_belt_options o;
    fc_belt_options_default(&o);
    if (opt)
        o = *opt;
    if (!out || (n > 0 && !frames))
        return fc_error_set(err, FC_EINVAL, "fc_belt_pool: NULL argument");
    if (n == 0)
        return fc_error_set(err, FC_EINVAL, "belt: no frames to pool");
    if (!(o.level > 0 && o.level < 1))
        return fc_error_set(err, FC_EINVAL, "belt: level %g is outside (0, 1)", o.level);
    double F = 0, cov = 0, var_v = 0, rho = 0, var_rho = 0, nfree = 0, sa = 0;
    fc_belt_frame p = {0};
    for (size_t i = 0; i < n; i++) {
        const fc_belt_frame *f = &frames[i];
        if (!(f->frame_area > 0) || !isfinite(f->frame_area))
            return fc_error_set(err, FC_EINVAL, "belt: frame %zu: area %g is not > 0", i,
                                f->frame_area);
        const double A = f->frame_area, q = 1 - f->covered;
        F += A;
        cov += A * f->covered;
        /* the vacant fraction's variance, q^2 omega_se^2, with weight A^2 */
        var_v += A * A * q * q * f->omega_se * f->omega_se;
        rho += A * f->rho_free;
        var_rho += A * A * f->rho_free_se * f->rho_free_se;
        nfree += f->n_free;
        sa += f->n_free * f->mean_area;
        p.components += f->components;
        p.free_components += f->free_components;
        p.border_components += f->border_components;
    }
    p.frame_area = F;
    p.covered = cov / F;
    if (!(p.covered < 1))
        return fc_error_set(err, FC_EINVAL,
                            "belt: the frames are covered whole: omega cannot be read");
    const double q = 1 - p.covered;
    p.omega = -log1p(-p.covered);
    p.omega_se = sqrt(var_v) / F / q;
    p.rho_free = rho / F;
    p.rho_free_se = sqrt(var_rho) / F;
    p.n_free = nfree;
    p.n_free_per_area = nfree / F;
    p.mean_area = nfree > 0 ? sa / nfree : 0;
    fc_belt_interval(&p, o.level);
    *out = p;
    return FC_OK;
}

/* feedcov: the belt monitor. What a running feeder's belt carries, read from camera frames,
 * against what the feed could give (Wen, Lohlefink, Rem 2021).
 *
 * Copyright (C) 2026 the feedcov authors. GPL-3.0-or-later.
 *
 * For particles dropped independently at random (the paper's model), the belt is a Boolean
 * model (Chiu, Stoyan, Kendall, Mecke, Stochastic Geometry and its Applications, 3rd ed.,
 * Wiley 2013, ch. 3): the fraction of the plane covered by at least one particle is
 * p = 1 - exp(-omega) whatever the particles' shapes, so a frame's covered fraction gives its
 * fed coverage omega = -ln(1 - p) without separating overlapping particles. Free particles
 * (overlapping no other) are the frame's connected components that are one particle: for
 * convex particles, the components that are convex. A frame's components come from the image
 * front end (fc_image_frame_measure_file in feedcov/image.h) or from anywhere else, as plain
 * numbers (fc_belt_blob). The formulas are in docs/methods.md (Belt monitor).
 *
 * Memory: nothing here allocates; every argument is owned by the caller and only read.
 * Threads: every function is pure (no global state) and may be called concurrently.
 */
#ifndef FEEDCOV_BELT_H
#define FEEDCOV_BELT_H

#include <stddef.h>

#include "feedcov/capacity.h"
#include "feedcov/feed.h"
#include "feedcov/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One connected component of a frame, in the frame's units (px or mm, consistently). */
typedef struct fc_belt_blob {
    double area;      /* > 0 */
    double perimeter; /* of its convex hull; 0: unknown (taken as a disc's) */
    double solidity;  /* convexity in (0, 1]: area over the convex hull's (image.h: digital) */
    double weight;    /* Miles-Lantuejoul edge-correction weight >= 1; 0: cut by the frame */
} fc_belt_blob;

typedef struct fc_belt_options {
    /* A component not cut by the frame whose solidity is at least this is one free
     * particle. Default 0.97 (docs/methods.md: a digitized convex particle is digitally
     * convex but for a noisy edge pixel or two; two equal discs overlapping fall below it
     * once their centres are more than 1.1 radii apart). */
    double solidity_min;
    /* Coverage probability of the intervals. Default 0.95. */
    double level;
} fc_belt_options;

/* Fills *opt with the defaults above. */
void fc_belt_options_default(fc_belt_options *opt);

/* What one frame (or a pool of frames) shows. Areas in the frame's unit squared. */
typedef struct fc_belt_frame {
    double frame_area;
    double covered;            /* fraction of the frame covered by particles */
    double omega;              /* -ln(1 - covered) */
    double omega_se;           /* its standard error (below) */
    double omega_lo, omega_hi; /* its interval at opt->level */
    double rho_free;           /* free particles' area over the frame area (edge-corrected) */
    double rho_free_se;        /* its standard error, the free particles taken as Poisson */
    double n_free;             /* free particles in the frame (edge-corrected count) */
    double n_free_per_area;    /* n_free / frame_area */
    double mean_area;          /* a fed particle's mean area, from the free ones (below); 0:
                                * none free */
    size_t components, free_components, border_components;
} fc_belt_frame;

/* One frame: frame_area > 0, covered in [0, 1), n components (blobs may be NULL if n = 0).
 *   omega = -ln(1 - covered) (the Boolean model's covered fraction 1 - exp(-omega)).
 *   omega_se: the sampling error of a frame of this size, given the particles it holds
 *     (their sizes fixed, their places random): Var(1 - covered) = (q^2 / F) int (exp(g(h)) -
 *     1 - g(h)) dh, q = 1 - covered, g(h) = lambda E[gamma_K(h)] the particles' intensity
 *     times their mean set covariance (the Boolean model's covariance, Chiu et al.
 *     section 3.1: both points of h apart uncovered with probability q^2 exp(g(h))), with the
 * count's first-order term, which the frame's own omega does not have, taken off), the particles
 * taken as discs of the free components' areas, each weighted by exp(omega c_i) to undo the free
 * particles' selection (eq. 15: a particle is free with probability exp(-omega c_i)); then omega_se
 * = sqrt(Var) / q (delta method). With no free component the components not cut by the frame stand
 * in for the particles. omega_lo, omega_hi: -ln(1 - (covered -+ z q omega_se)), z the normal
 * quantile. rho_free = sum over free components (not cut, solidity >= solidity_min) of weight x
 *     area / frame_area; n_free the sum of their weights.
 *   mean_area: sum k_i A_i / sum k_i with k_i = weight_i exp(omega c_i) (eq. 13).
 * Errors: FC_EINVAL (frame_area not > 0, covered outside [0, 1) with a message saying
 * whether the frame is covered whole, a blob's area not > 0 or weight negative, bad
 * options). opt may be NULL (defaults). */
fc_status fc_belt_frame_compute(double frame_area, double covered, size_t n,
                                const fc_belt_blob *blobs, const fc_belt_options *opt,
                                fc_belt_frame *out, fc_error *err);

/* Frames pooled into one: the covered fraction and rho_free as area-weighted means, their
 * variances summed with the squared area weights (frames independent), omega from the pooled
 * covered fraction; counts summed; mean_area the free-count-weighted mean. Errors:
 * FC_EINVAL (n = 0, a frame with frame_area not > 0). */
fc_status fc_belt_pool(size_t n, const fc_belt_frame *frames, const fc_belt_options *opt,
                       fc_belt_frame *out, fc_error *err);

/* The belt against its feed. */
typedef struct fc_belt_advice {
    double omega;                   /* measured */
    double rho_free_observed;       /* measured */
    double rho_free_predicted;      /* fc_predict_at(feed, omega).rho_free, eq. 21 */
    double n_free_predicted;        /* its free particles per fed particle */
    double omega_opt, rho_free_max; /* fc_predict */
    double feed_change;   /* omega_opt / omega - 1: the relative change of the feed rate (at
                           * the belt's speed omega is proportional to it) */
    double rho_free_gain; /* rho_free_max / rho_free_predicted - 1 */
    /* With a feeder (plane_rate > 0) and a feed with sizes in mm^2 (not identical): free
     * particles per second now (predicted at omega) and at omega_opt (FC_CAP_FREE_PARTICLES
     * of feedcov/capacity.h); else NaN. */
    double free_per_s_now, free_per_s_opt;
} fc_belt_advice;

/* The advice at a measured omega > 0 (finite) and observed rho_free >= 0. feeder may be NULL.
 * Errors: FC_EINVAL (omega, rho_free, feed, a bad feeder), FC_ENUMERIC (the predictor's). */
fc_status fc_belt_advise(const fc_feed *feed, double omega, double rho_free_observed,
                         const fc_capacity_feeder *feeder, fc_belt_advice *out, fc_error *err);

#ifdef __cplusplus
}
#endif

#endif

/* feedcov: free and sticking coverage of a random feed (Wen, Lohlefink, Rem 2021).
 *
 * Copyright (C) 2026 the feedcov authors. GPL-3.0-or-later.
 *
 * Particles of a feed (feed.h) are dropped uniformly at random, positions and
 * orientations, on a plane. omega is the deposition ratio: the total area of the
 * dropped particles over the plane area (eq. 19). With, for type i,
 *
 *   c_i = 1 + A_i / Abar + P_i Pbar / (2 pi Abar)          (eq. 20)
 *
 * (Abar, Pbar the number means of eq. 13) the predictor computes
 *
 *   rho_free(omega)  = sum_i k_i A_i / Abar * omega * exp(-omega c_i)        (eq. 21)
 *   rho_stick(omega) = sum_i k_i A_i / Abar * (1 - exp(-omega c_i)) / c_i    (eq. 28)
 *
 * the coverage by free particles (touched by no other) and by sticking particles
 * (the bottom layer: touched by no particle dropped before them), and the same
 * counted per fed particle rather than per plane area:
 *
 *   n_free(omega)  = sum_i k_i exp(-omega c_i)                                (eq. 16 / M)
 *   n_stick(omega) = sum_i k_i (1 - exp(-omega c_i)) / (omega c_i)            (eq. 26 / M)
 *
 * For a lognormal feed the sums are integrals over the distribution. None of these
 * functions allocate, print or keep state: they may run in parallel on one feed.
 * Ownership: the feed stays the caller's (feed.h); every result is written into memory
 * the caller provides (an fc_prediction, fc_point arrays of the length given).
 */
#ifndef FEEDCOV_PREDICT_H
#define FEEDCOV_PREDICT_H

#include <stddef.h>

#include "feedcov/feed.h"
#include "feedcov/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The feed's state at one deposition ratio. All fractions are in [0, 1]. */
typedef struct fc_point {
    double omega;     /* deposition ratio, total particle area / plane area */
    double rho_free;  /* plane fraction covered by free particles, eq. 21 */
    double rho_stick; /* plane fraction covered by sticking particles, eq. 28 */
    double n_free;    /* free particles per fed particle */
    double n_stick;   /* sticking particles per fed particle */
} fc_point;

/* The optimum of a feed. */
typedef struct fc_prediction {
    double omega_opt;     /* argmax of rho_free(omega) */
    double rho_free_max;  /* rho_free(omega_opt), eq. 23 for identical particles */
    double rho_stick_max; /* limit of rho_stick as omega -> infinity, eq. 30 */
    fc_point at_opt;      /* every output at omega_opt (at_opt.rho_stick is rho_stick_at_opt) */
    int n_local_maxima;   /* local maxima of rho_free found (1 unless the feed is bimodal) */
} fc_prediction;

typedef struct fc_predict_options {
    /* sizeof(fc_predict_options) as the caller was compiled with, set by
     * fc_predict_options_default: options added to later versions go at the end, and a
     * caller built against an earlier header gets their defaults; a size this library
     * does not know is refused (FC_EINVAL). Fill the struct with fc_predict_options_default,
     * then change what you need. The caller owns the struct; the library reads it during
     * the call only. */
    size_t size;
    /* omega_opt is located to this relative tolerance. Default 1e-13. */
    double omega_rtol;
    /* Sum over every type exactly, ignoring the feed's compressed form. Default 0. */
    int exact;
} fc_predict_options;

/* Fills *opt with the defaults above. */
void fc_predict_options_default(fc_predict_options *opt);

/* The optimum: omega_opt, rho_free_max, rho_stick_max and every output at omega_opt.
 * omega_opt is found by a scan of the derivative's sign on a grid in log(omega) over
 * [1 / mean_W(c), 1 / min(c)] (outside it rho_free is monotone) and Brent's bracketed
 * root finder (GSL) on d rho_free / d omega in each sign change; the best local
 * maximum wins. opt may be NULL. Errors: FC_EINVAL (NULL feed or out), FC_ENUMERIC. */
fc_status fc_predict(const fc_feed *feed, const fc_predict_options *opt, fc_prediction *out,
                     fc_error *err);

/* Every output at one deposition ratio omega >= 0 (finite), on an infinite plane
 * (eqs. 21, 28 and their counts). Small omega is computed without cancellation.
 * Errors: FC_EINVAL. */
fc_status fc_predict_at(const fc_feed *feed, double omega, fc_point *out, fc_error *err);

/* The same on a finite plane of area plane_area (the feed's area unit) onto which
 * count particles are dropped, with the exact form (1 - p_i)^(count-1) of eq. 15 and
 * the exact geometric sum of eq. 26 instead of their exponential limits. The pair
 * overlap probability p_i = omega c_i / count is capped at 1. out->omega is
 * count * Abar / plane_area (eq. 19). An identical feed has no size: its particles
 * are taken to have area 1. Errors: FC_EINVAL (count < 1, plane_area <= 0). */
fc_status fc_predict_finite(const fc_feed *feed, double plane_area, double count, fc_point *out,
                            fc_error *err);

/* Per-type outputs at omega on an infinite plane (eqs. 20, 27): arrays of
 * fc_feed_ntypes(feed) elements owned by the caller; any may be NULL. Type i's
 * rho_free_i and rho_stick_i sum to the totals; n_free_i = k_i exp(-omega c_i) is the
 * free count of type i per fed particle. Not available for lognormal feeds
 * (FC_EUNSUPPORTED). */
fc_status fc_predict_types_at(const fc_feed *feed, double omega, double *rho_free_i,
                              double *rho_stick_i, double *n_free_i, fc_error *err);

/* rho_free, rho_stick at n omegas (arrays owned by the caller, out[i].omega = omega[i]).
 * Errors: as fc_predict_at, naming the index of a bad omega. */
fc_status fc_predict_curve(const fc_feed *feed, size_t n, const double *omega, fc_point *out,
                           fc_error *err);

#ifdef __cplusplus
}
#endif

#endif

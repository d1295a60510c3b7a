/* feedcov: Monte Carlo random deposition (the check of section 2.5 of Wen, Lohlefink,
 * Rem 2021, on a periodic plane with exact overlap tests).
 *
 * Copyright (C) 2026 the feedcov authors. GPL-3.0-or-later.
 *
 * Particles are dropped one after another at uniformly random positions and
 * orientations on a periodic plane (a torus of plane_width x plane_height: no edge
 * effects). Two particles overlap when their interiors intersect; the test is exact
 * on polygons (separating axes for convex pairs, segment crossing plus containment
 * for non-convex outlines) and on discs. A particle is
 *
 *   sticking   if it overlaps none of the particles dropped before it (sect. 2.3)
 *   free       at a deposition ratio omega if, in addition, none of the particles
 *              dropped up to omega overlaps it (sect. 2.2)
 *
 * One deposition sequence of M particles gives the whole curves rho_free(omega) and
 * rho_stick(omega) at the grid counts m_g = round(M g / G), g = 1..G: each particle
 * records the index of the first later particle that overlaps it. omega is number
 * based as in eq. 19: omega_g = m_g Abar / A_plane, Abar = sum k_i A_i. Standard
 * errors come from independent replicas.
 *
 * On a torus at least 6 circumradii wide the pair overlap probability is exactly
 * p_ij = (A_i + A_j + P_i P_j / 2 pi) / A_plane (eq. 11) for convex particles, so the
 * expected curves are exactly fc_predict_finite() (eqs. 15, 26 with their finite
 * forms); fc_predict_at() (the infinite-plane limit) differs by O(1/M).
 *
 * Randomness: replica r of seed s draws from its own xoshiro256** stream seeded by
 * splitmix64 from (s, r). Directions are drawn by rejection from the unit disc (no
 * trigonometric functions), so the numbers depend only on IEEE double arithmetic
 * (compiled without contraction of a * b + c): the same seed gives the same results on
 * any machine and for any thread count. The vertices of regular polygons and ellipses,
 * and lognormal samples, also use the C library's sin, cos and log, which are not
 * required to round alike everywhere; rectangles, discs and outlines do not.
 *
 * Nothing here prints, exits or keeps global state; shapes are immutable and may be
 * shared by threads.
 */
#ifndef FEEDCOV_SIMULATE_H
#define FEEDCOV_SIMULATE_H

#include <stddef.h>
#include <stdint.h>

#include "feedcov/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- particle shapes ---------------------------------------------------------------
 * A shape is a particle outline in its body frame, centred on its reference point
 * (the area centroid), which is the point placed uniformly on the plane. Lengths are in
 * any unit, the same for every shape of one simulation. Every constructor allocates a
 * new shape into *out, which the caller releases with fc_shape_free(); on error *out is
 * NULL and err names the bad value. */
typedef struct fc_shape fc_shape;

/* A w x h rectangle (w, h > 0, finite). Errors: FC_EINVAL, FC_ENOMEM. */
fc_status fc_shape_rect(double w, double h, fc_shape **out, fc_error *err);

/* A disc of diameter d > 0, tested exactly (not as a polygon). */
fc_status fc_shape_disc(double d, fc_shape **out, fc_error *err);

/* An ellipse with full axes a and b (> 0). If a == b it is the exact disc of
 * fc_shape_disc(). Otherwise it is the inscribed polygon with nvert >= 8 vertices at
 * equal parametric angles, (a/2 cos t, b/2 sin t): its area falls short of the
 * ellipse's by the factor sin(2 pi/nvert) nvert / (2 pi) (1.6e-3 relative at 64
 * vertices, 4.0e-4 at 128), and the polygon's own area and perimeter (fc_shape_area,
 * fc_shape_perimeter) are what the predictor must be given. */
fc_status fc_shape_ellipse(double a, double b, size_t nvert, fc_shape **out, fc_error *err);

/* A regular polygon of n >= 3 sides and circumradius r > 0, one vertex on the x axis. */
fc_status fc_shape_regular(size_t n, double r, fc_shape **out, fc_error *err);

/* A polygon from an outline of n vertices xy[2i], xy[2i+1] (either orientation;
 * repeated and collinear vertices are removed; the closing edge is implied). The
 * outline must be simple (no two edges cross) with a positive area. If hull is
 * non-zero the shape is the outline's convex hull. The outline is moved so that its
 * area centroid is the reference point. Errors: FC_EINVAL (fewer than 3 distinct
 * vertices, zero area, self-intersection, non-finite value), FC_ENOMEM. */
fc_status fc_shape_outline(size_t n, const double *xy, int hull, fc_shape **out, fc_error *err);

/* A particle of the given area > 0 and shape factor s = P / sqrt(4 pi A) in [1, 1e4]: the
 * ellipse polygon of nvert >= 8 vertices (as fc_shape_ellipse) whose own area and shape
 * factor are these (aspect ratio by bisection, to 1e-12 relative), or the exact disc of
 * that area where s is below the shape factor of the regular nvert-gon (1 + 4e-4 at 64
 * vertices, 1 + 1e-4 at 128). Errors: FC_EINVAL, FC_ENOMEM. */
fc_status fc_shape_matched(double area, double s, size_t nvert, fc_shape **out, fc_error *err);

/* n particles sampled from a lognormal feed (section 2.4; fc_feed_lognormal):
 * ln A ~ N(mu_a, sigma_a^2) and ln(s - 1) ~ N(mu_s, sigma_s^2), independent. Each is an
 * ellipse polygon of nvert >= 8 vertices (as fc_shape_ellipse) whose own area is A and
 * whose own shape factor P / sqrt(4 pi A) is s (aspect ratio found by bisection, to
 * 1e-12 relative), or the exact disc of area A where s is below the shape factor of the
 * regular nvert-gon. The normal variates come from a xoshiro256** stream seeded by seed
 * (Marsaglia's polar method). On success out[0..n-1] are new shapes that the caller
 * frees with fc_shape_free(). Errors: FC_EINVAL (non-finite value, sigma < 0, n = 0),
 * FC_ENOMEM (nothing is returned). */
fc_status fc_shapes_lognormal(double mu_a, double sigma_a, double mu_s, double sigma_s, size_t n,
                              size_t nvert, uint64_t seed, fc_shape **out, fc_error *err);

/* Releases a shape; NULL is harmless. */
void fc_shape_free(fc_shape *shape);

/* Area, perimeter, and perimeter of the convex hull (the P of the theory). */
double fc_shape_area(const fc_shape *shape);
double fc_shape_perimeter(const fc_shape *shape);
double fc_shape_hull_perimeter(const fc_shape *shape);
/* Largest distance from the reference point to the outline (circumradius). */
double fc_shape_radius(const fc_shape *shape);
/* 1 if the shape is convex (discs, rectangles, regular polygons, ellipses, hulls). */
int fc_shape_is_convex(const fc_shape *shape);
/* Discs: 1 and the radius in *radius; polygons: 0. */
int fc_shape_is_disc(const fc_shape *shape, double *radius);
/* The polygon's vertices (counter-clockwise, body frame) in (*xy)[2i], (*xy)[2i+1];
 * returns their number, 0 for a disc. The array belongs to the shape. */
size_t fc_shape_vertices(const fc_shape *shape, const double **xy);

/* 1 if shape a placed at (ax, ay) rotated by the angle with cosine ca and sine sa,
 * and shape b placed at (bx, by) rotated by (cb, sb), overlap with positive area;
 * 0 if they are disjoint or only touch (on the plain plane, no periodic images);
 * -1 if memory for shapes of more than 64 vertices in all could not be allocated. */
int fc_shape_overlap(const fc_shape *a, double ax, double ay, double ca, double sa,
                     const fc_shape *b, double bx, double by, double cb, double sb);

/* ---- the simulation ------------------------------------------------------------------ */

/* Per-type statistics are kept for at most this many types (more: only totals). */
#define FC_SIM_MAX_TYPE_STATS 64

typedef struct fc_simulate_options {
    /* sizeof(fc_simulate_options) as the caller was compiled with, set by
     * fc_simulate_options_default: options added to later versions go at the end, and a
     * caller built against an earlier header gets their defaults; a size this library
     * does not know is refused (FC_EINVAL). Fill the struct with fc_simulate_options_default,
     * then change what you need. The caller owns the struct; the library reads it during
     * the call only. */
    size_t size;
    double omega_max; /* last grid point (> 0). Default 1. */
    size_t npoints;   /* grid points G >= 1, omega_g = omega_max g / G. Default 20. */
    size_t drops;     /* particles dropped per replica, M >= 1; the plane area is
                         M Abar / omega_max. Default 100000. */
    double aspect;    /* plane_width / plane_height (> 0). Default 1. */
    size_t replicas;  /* independent replicas R >= 1 (standard errors need 2). Default 8. */
    unsigned threads; /* worker threads >= 1 (results do not depend on it). Default 1. */
    uint64_t seed;    /* Default 1. */
} fc_simulate_options;

/* Fills *opt with the defaults above. */
void fc_simulate_options_default(fc_simulate_options *opt);

/* What a simulation found. Arrays are indexed [g] (g = 0..npoints-1), per type
 * [t * npoints + g] and per replica [r * npoints + g]. Means are over replicas; a
 * standard error is the replicas' sample standard deviation over sqrt(R), NaN when
 * R = 1. All fractions are of the plane area. */
typedef struct fc_sim_result {
    size_t npoints, ntypes, replicas;
    size_t drops;                     /* M, particles per replica */
    double plane_width, plane_height; /* the torus */
    double mean_area;                 /* Abar = sum k_i A_i, eq. 13 */
    size_t *count;                    /* particles dropped at grid point g */
    double *omega;                    /* count[g] Abar / A_plane, eq. 19 */
    double *rho_free, *rho_free_se;   /* total free coverage */
    double *rho_stick, *rho_stick_se; /* total sticking coverage */
    /* Per type (NULL if ntypes > FC_SIM_MAX_TYPE_STATS). */
    double *type_rho_free, *type_rho_free_se, *type_rho_stick, *type_rho_stick_se;
    /* Per replica totals. */
    double *rep_rho_free, *rep_rho_stick;
    unsigned long long pair_tests; /* exact overlap tests run (after the circle filter) */
} fc_sim_result;

/* Releases a result; NULL is harmless. */
void fc_sim_result_free(fc_sim_result *res);

/* Runs opt->replicas independent depositions of opt->drops particles each. Type t
 * (shapes[t]) is drawn with probability k[t] / sum(k) (k[t] >= 0, not all 0; k may be
 * NULL for equal fractions). opt may be NULL for the defaults. On success *out is a
 * new result that the caller frees with fc_sim_result_free().
 * Errors: FC_EINVAL (no shapes, bad k, bad option, or a plane less than 6 largest
 * circumradii wide: "plane too small"), FC_ELIMIT (drops > 1e9), FC_ENOMEM,
 * FC_EINTERNAL (a thread could not be started). */
fc_status fc_simulate(size_t ntypes, const fc_shape *const *shapes, const double *k,
                      const fc_simulate_options *opt, fc_sim_result **out, fc_error *err);

/* ---- one deposited patch, for pictures (Fig. 3) and checks --------------------------- */

typedef enum fc_sim_state {
    FC_SIM_FREE = 0,     /* overlaps no other particle dropped so far */
    FC_SIM_STICKING = 1, /* overlaps no earlier particle, but a later one lies on it */
    FC_SIM_COVERED = 2   /* lies on an earlier particle */
} fc_sim_state;

typedef struct fc_sim_particle {
    double x, y; /* reference point on the torus, [0, width) x [0, height) */
    double c, s; /* cosine and sine of the orientation */
    uint32_t type;
    uint32_t state; /* an fc_sim_state */
} fc_sim_particle;

/* Replica 0 of opt's seed, stopped after count <= opt->drops particles (its state then is
 * that of grid counts in fc_simulate() with the same options): on success *out is a
 * malloc'd array of count particles in drop order (free() it), and *width, *height the
 * torus. Only opt->drops, omega_max, aspect and seed are used. Errors as fc_simulate. */
fc_status fc_simulate_patch(size_t ntypes, const fc_shape *const *shapes, const double *k,
                            const fc_simulate_options *opt, size_t count, fc_sim_particle **out,
                            double *width, double *height, fc_error *err);

#ifdef __cplusplus
}
#endif

#endif

/* feedcov: the capacity model of a feeder.
 *
 * Copyright (C) 2026 the feedcov authors. GPL-3.0-or-later.
 *
 * From the coverage figures of a feed at a fed coverage omega (fc_predict, or the
 * empirical feed of a sample) and a feeder (the plane area passing the sorter per second,
 * the areal density of the particles, the sorter's nominal capacity), the rates that
 * reach the sorter: area, particles and mass per unit time, fed, free and sticking.
 *
 * Memory: nothing here allocates; every argument is owned by the caller and only read.
 * Threads: every function is pure (no global state) and may be called concurrently.
 */
#ifndef FEEDCOV_CAPACITY_H
#define FEEDCOV_CAPACITY_H

#include "feedcov/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The figures, in the order the report lists them. */
typedef enum fc_capacity_figure {
    FC_CAP_FEED_AREA,       /* fed plane area, m^2/s: omega Q */
    FC_CAP_FEED_PARTICLES,  /* fed particles per second: omega Q / mean area */
    FC_CAP_FEED_KG,         /* fed mass, kg/h: omega Q density 3600 (needs a density) */
    FC_CAP_FREE_AREA,       /* area of free particles, m^2/s: rho_free Q */
    FC_CAP_FREE_COVERAGE,   /* rho_free */
    FC_CAP_FREE_PARTICLES,  /* free particles per second: n_free x fed particles */
    FC_CAP_FREE_KG,         /* free mass, kg/h (needs a density) */
    FC_CAP_STICK_AREA,      /* area of the bottom layer, m^2/s: rho_stick Q */
    FC_CAP_STICK_COVERAGE,  /* rho_stick */
    FC_CAP_STICK_PARTICLES, /* bottom-layer particles per second */
    FC_CAP_STICK_KG,        /* bottom-layer mass, kg/h (needs a density) */
    FC_CAP_RECIRCULATED, /* share of the fed area not in the bottom layer: 1 - rho_stick / omega */
    FC_CAP_FREE_SORTER,  /* rho_free / sorter capacity (needs a sorter capacity) */
    FC_CAP_STICK_SORTER, /* rho_stick / sorter capacity (needs a sorter capacity) */
    FC_CAP_COUNT
} fc_capacity_figure;

/* The feeder. */
typedef struct fc_capacity_feeder {
    double plane_rate; /* Q: plane area passing the sorter per second, m^2/s, > 0 */
    double density;    /* kg per m^2 of particle area; 0: unknown (no mass figures) */
    double sorter;     /* the sorter's capacity as monolayer coverage; 0: not given */
} fc_capacity_feeder;

/* The feed at one fed coverage. */
typedef struct fc_capacity_point {
    double omega;         /* fed coverage */
    double rho_free;      /* free coverage at omega */
    double rho_stick;     /* sticking (bottom-layer) coverage at omega */
    double n_free;        /* share of the particles that are free */
    double n_stick;       /* share of the particles in the bottom layer */
    double mean_area_mm2; /* mean particle area, mm^2 */
} fc_capacity_point;

/* The report's key of a figure ("feed_area_m2_per_s", ...), a static string; NULL for a
 * value outside [0, FC_CAP_COUNT). */
const char *fc_capacity_key(fc_capacity_figure what);

/* 1 if the feeder gives the figure (mass figures need a density > 0, the sorter shares
 * a sorter capacity > 0), else 0. */
int fc_capacity_applies(const fc_capacity_feeder *feeder, fc_capacity_figure what);

/* The figure's value (not checked: a figure that does not apply gives a meaningless
 * number; check with fc_capacity_applies). */
double fc_capacity_value(const fc_capacity_feeder *feeder, const fc_capacity_point *point,
                         fc_capacity_figure what);

/* Checks a feeder: FC_EINVAL (with a message) if plane_rate is not finite and > 0 or
 * density or sorter is negative or not finite, or sorter is above 1. */
fc_status fc_capacity_feeder_check(const fc_capacity_feeder *feeder, fc_error *err);

#ifdef __cplusplus
}
#endif

#endif

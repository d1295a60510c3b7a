/* feedcov: private layout of a particle shape, shared by geometry.c and simulate.c.
 * GPL-3.0-or-later. */
#ifndef FEEDCOV_SHAPE_IMPL_H
#define FEEDCOV_SHAPE_IMPL_H

#include <stddef.h>

#include "feedcov/simulate.h"

struct fc_shape {
    int disc;        /* 1: a disc of radius rmax */
    int convex;      /* 1: convex (discs included) */
    int box;         /* 1: a rectangle of half sides hx, hy centred on the origin */
    double hx, hy;   /* half sides of the bounding box in the body frame (polygons) */
    double bcx, bcy; /* centre of that box */
    size_t n;        /* polygon vertices (0 for a disc) */
    double *v;       /* n vertices, counter-clockwise, centroid at the origin: x = v[2i] */
    double *nrm;     /* n outward unit normals of edge i = (v_i, v_i+1) */
    double *off;     /* n offsets nrm_i . v_i (distance of edge i's line from the origin) */
    double area;
    double perimeter;
    double hull_perimeter;
    double rmax; /* circumradius about the origin */
    double rin;  /* radius of a disc about the origin inside the shape (0 if none) */
};

/* Overlap of a (at the origin, unrotated) and b placed at (tx, ty) in a's frame and
 * rotated by (c, s) relative to a. scratch holds at least 2 (a->n + b->n) doubles. */
int fc_geo_overlap_local(const fc_shape *a, const fc_shape *b, double tx, double ty, double c,
                         double s, double *scratch);

#endif

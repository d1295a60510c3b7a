/* feedcov image front end: the box-filtered straight edge's coverage and its inverse.
 * GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>
#include <vector>
#include "measure/measure.hpp"

namespace fc_img
{

/* The box-filtered straight edge: a pixel (a unit square) whose centre lies at signed
 * depth z inside a half-plane with unit normal n is covered by edge_coverage(z, a, b),
 * a = max(|nx|, |ny|), b = min(|nx|, |ny|): linear (0.5 + z / a) while the edge crosses
 * two opposite sides of the square, quadratic in the corner triangles (|z| > (a - b) / 2),
 * 0 or 1 beyond |z| = (a + b) / 2. edge_depth inverts it for 0 < c < 1. */
double edge_coverage(double z, double a, double b)
{
    const double u = std::fabs(z), half = (a + b) / 2;
    double cm; /* the smaller of the two parts */
    if (u >= half)
        cm = 0;
    else if (b > 1e-6 && u >= (a - b) / 2)
        cm = (half - u) * (half - u) / (2 * a * b);
    else
        cm = 0.5 - u / a;
    return z >= 0 ? 1 - cm : cm;
}

double edge_depth(double c, double a, double b)
{
    const double cm = std::min(c, 1.0 - c);
    const double sd =
        b > 1e-6 && cm <= b / (2 * a) ? -(a + b) / 2 + std::sqrt(2 * a * b * cm) : a * (cm - 0.5);
    return c <= 0.5 ? sd : -sd;
}

} // namespace fc_img

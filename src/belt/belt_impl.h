/* feedcov: what the belt monitor's files share (not installed). GPL-3.0-or-later. */
#ifndef FEEDCOV_BELT_IMPL_H
#define FEEDCOV_BELT_IMPL_H

#include "feedcov/belt.h"

/* omega's interval at level from the covered fraction's normal interval:
 * f->omega_lo, omega_hi = -ln(1 - (covered -+ z q omega_se)), q = 1 - covered (the upper end
 * infinite where covered + z q se reaches 1). */
void fc_belt_interval(fc_belt_frame *f, double level);

#endif

/* feedcov: lognormal integrals with relative accuracy at any omega (private).
 * GPL-3.0-or-later. */
#ifndef FEEDCOV_TILTED_H
#define FEEDCOV_TILTED_H

struct fc_feed;

/* ln E[a exp(-omega c)] (area_weighted) or ln E[exp(-omega c)] over a lognormal feed's
 * area and shape distribution, to a relative accuracy of about the feed's quad_eps. */
double fc_tilted_log_integral(const struct fc_feed *f, double omega, int area_weighted);

#endif

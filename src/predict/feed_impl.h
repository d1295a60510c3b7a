/* feedcov: private layout of a feed, shared by feed.c and predict.c. GPL-3.0-or-later. */
#ifndef FEEDCOV_FEED_IMPL_H
#define FEEDCOV_FEED_IMPL_H

#include <stddef.h>

#include "feedcov/feed.h"
#include "laplace.h"

/* Every feed is reduced to n "nodes" j (types, quadrature nodes or particles) with
 *   c[j]  = 1 + A_j / Abar + P_j Pbar / (2 pi Abar)     (eq. 20)
 *   w[j]  = k_j A_j / Abar   (area weights, sum 1)
 *   v[j]  = k_j              (number weights, sum 1; v == NULL: all equal to v_uniform)
 * and the outputs are sums over the nodes (eqs. 21, 28). */
struct fc_feed {
    fc_feed_kind kind;
    size_t n;
    double *c, *w, *v;
    double v_uniform;      /* the number weight of every node when v is NULL */
    double mean_area;      /* Abar, eq. 13 */
    double mean_perimeter; /* Pbar, eq. 13 */
    double mean_s;         /* area-weighted mean shape factor */
    double rho_stick_max;  /* sum w/c, eq. 30 generalised */
    double c_min, c_max;   /* extremes of c over nodes with w > 0 */
    double c_wmean;        /* sum w c */
    double s;              /* identical feeds: the shape factor */
    /* lognormal feeds: sigma_A, mu_s, sigma_s, kappa of c = 1 + a + kappa s sqrt(a), and
     * the quadrature target */
    double ln_sa, ln_ms, ln_ss, ln_kappa, ln_eps;
    fc_laplace *lt; /* compressed form of sum w exp(-omega c), or NULL */
};

/* Number weight of node j. */
static inline double fc_feed_v(const struct fc_feed *f, size_t j)
{
    return f->v ? f->v[j] : f->v_uniform;
}

#endif

/* feedcov: size distributions Q_r, their quantiles and sieve passing (ISO 9276-1;
 * include/feedcov/sizes.h). GPL-3.0-or-later. */
#include "feedcov/sizes.h"

#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_sort.h>

#include "sizes_impl.h"
#include "sum.h"

void fc_size_sorted_free(fc_size_sorted *s)
{
    free(s->x);
    free(s->v);
    free(s->idx);
}

fc_status fc_size_sort(size_t n, const double *x, const double *w, int r, fc_size_sorted *s,
                       fc_error *err)
{
    s->x = s->v = NULL;
    s->idx = NULL;
    s->n = n;
    if (n == 0)
        return fc_error_set(err, FC_EINVAL, "no particles: a size distribution needs at least 1");
    if (!x)
        return fc_error_set(err, FC_EINVAL, "no sizes given");
    if (r < 0 || r > 3)
        return fc_error_set(err, FC_EINVAL, "Q_%d: the quantity type r must be 0..3", r);
    double xmax = 0;
    for (size_t i = 0; i < n; i++) {
        if (!(x[i] > 0) || !isfinite(x[i]))
            return fc_error_set(err, FC_EINVAL, "size %zu is %g: sizes must be > 0 and finite",
                                i + 1, x[i]);
        if (w && (!(w[i] >= 0) || !isfinite(w[i])))
            return fc_error_set(err, FC_EINVAL, "weight %zu is %g: weights must be >= 0 and finite",
                                i + 1, w[i]);
        if (x[i] > xmax)
            xmax = x[i];
    }
    size_t *idx = malloc(n * sizeof *idx);
    s->x = malloc(n * sizeof *s->x);
    s->v = malloc(n * sizeof *s->v);
    s->idx = idx;
    if (!idx || !s->x || !s->v) {
        fc_size_sorted_free(s);
        return fc_error_set(err, FC_ENOMEM, "out of memory for %zu sizes", n);
    }
    gsl_sort_index(idx, x, 1, n);
    fc_ksum total = {0, 0};
    for (size_t k = 0; k < n; k++) {
        const size_t i = idx[k];
        s->x[k] = x[i];
        s->v[k] = (w ? w[i] : 1.0) * pow(x[i] / xmax, r);
        fc_ksum_add(&total, s->v[k]);
    }
    s->total = fc_ksum_value(&total);
    if (!(s->total > 0)) {
        fc_size_sorted_free(s);
        return fc_error_set(err, FC_EINVAL, "every particle's weight is 0");
    }
    return FC_OK;
}

/* The midpoints P_k of the steps of Q_r (Hazen's plotting positions, weighted), each
 * weight times mult[k] (mult NULL: 1) of the total tot. */
static void midpoints(const fc_size_sorted *s, const double *mult, double tot, double *q)
{
    fc_ksum below = {0, 0};
    for (size_t k = 0; k < s->n; k++) {
        const double v = mult ? s->v[k] * mult[k] : s->v[k];
        q[k] = (fc_ksum_value(&below) + 0.5 * v) / tot;
        fc_ksum_add(&below, v);
    }
}

/* x at Q_r = p: between the midpoints of the particles of positive weight, linearly;
 * the smallest (largest) such size below (above) them. */
static double quantile(const fc_size_sorted *s, const double *mult, const double *q, double p)
{
    size_t lo = s->n, hi = s->n;
    for (size_t k = 0; k < s->n; k++) {
        if (!(s->v[k] > 0) || (mult && !(mult[k] > 0)))
            continue;
        if (q[k] <= p)
            lo = k;
        else {
            hi = k;
            break;
        }
    }
    if (lo == s->n)
        return s->x[hi];
    if (hi == s->n || q[hi] <= q[lo])
        return s->x[lo];
    const double t = (p - q[lo]) / (q[hi] - q[lo]);
    return s->x[lo] + t * (s->x[hi] - s->x[lo]);
}

void fc_size_sorted_quantiles(const fc_size_sorted *s, const double *mult, double *q, size_t np,
                              const double *p, double *out)
{
    double tot = s->total;
    if (mult) {
        fc_ksum t = {0, 0};
        for (size_t k = 0; k < s->n; k++)
            fc_ksum_add(&t, s->v[k] * mult[k]);
        tot = fc_ksum_value(&t);
    }
    midpoints(s, mult, tot, q);
    for (size_t j = 0; j < np; j++)
        out[j] = quantile(s, mult, q, p[j]);
}

fc_status fc_size_quantiles(size_t n, const double *x, const double *w, int r, size_t nq,
                            const double *p, double *out, fc_error *err)
{
    for (size_t j = 0; j < nq; j++)
        if (!(p[j] >= 0 && p[j] <= 1))
            return fc_error_set(err, FC_EINVAL, "probability %zu is %g: it must be in [0, 1]",
                                j + 1, p[j]);
    fc_size_sorted s;
    fc_status st = fc_size_sort(n, x, w, r, &s, err);
    if (st != FC_OK)
        return st;
    double *q = malloc(n * sizeof *q);
    if (!q) {
        fc_size_sorted_free(&s);
        return fc_error_set(err, FC_ENOMEM, "out of memory for %zu sizes", n);
    }
    fc_size_sorted_quantiles(&s, NULL, q, nq, p, out);
    free(q);
    fc_size_sorted_free(&s);
    return FC_OK;
}

fc_status fc_size_passing(size_t n, const double *x, const double *w, int r, size_t na,
                          const double *a, double *out, fc_error *err)
{
    for (size_t j = 0; j < na; j++)
        if (!(a[j] > 0) || !isfinite(a[j]))
            return fc_error_set(err, FC_EINVAL, "sieve %zu is %g: apertures must be > 0", j + 1,
                                a[j]);
    fc_size_sorted s;
    fc_status st = fc_size_sort(n, x, w, r, &s, err);
    if (st != FC_OK)
        return st;
    for (size_t j = 0; j < na; j++) {
        fc_ksum below = {0, 0};
        for (size_t k = 0; k < s.n && s.x[k] < a[j]; k++)
            fc_ksum_add(&below, s.v[k]);
        out[j] = fc_ksum_value(&below) / s.total;
    }
    fc_size_sorted_free(&s);
    return FC_OK;
}

fc_status fc_size_curve(size_t n, const double *x, const double *w, int r, double *xs, double *q,
                        fc_error *err)
{
    fc_size_sorted s;
    fc_status st = fc_size_sort(n, x, w, r, &s, err);
    if (st != FC_OK)
        return st;
    midpoints(&s, NULL, s.total, q);
    for (size_t k = 0; k < n; k++)
        xs[k] = s.x[k];
    fc_size_sorted_free(&s);
    return FC_OK;
}

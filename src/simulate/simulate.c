/* feedcov: Monte Carlo random deposition on a torus (section 2.5 of Wen, Lohlefink, Rem
 * 2021, with exact overlap tests instead of a pixel canvas). GPL-3.0-or-later.
 *
 * One replica: draw M particles (type, position, direction) from the replica's own
 * stream; sort them into a grid of cells at least 2 R_max wide (counting sort, stable,
 * so each cell lists its particles in drop order); sweep the cells in memory order and
 * test every pair (q earlier than p) of particles in neighbouring cells exactly once.
 * An overlapping pair marks p as not sticking (it lies on an earlier particle) and
 * lowers q's first_later, the index of the first later particle on q. Both are
 * order-independent (a logical or and a minimum), so the sweep order does not change
 * any result. Then particle i of type t sticks from count i+1 on (sect. 2.3), and is
 * free for counts i+1 .. first_later (sect. 2.2); these integer events are summed per
 * type on the omega grid. */
#include "feedcov/simulate.h"

#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "alloc.h"
#include "options.h"
#include "shape_impl.h"
#include "sum.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

void fc_simulate_options_default(fc_simulate_options *opt)
{
    opt->size = sizeof *opt;
    opt->omega_max = 1.0;
    opt->npoints = 20;
    opt->drops = 100000;
    opt->aspect = 1.0;
    opt->replicas = 8;
    opt->threads = 1;
    opt->seed = 1;
}

/* ---- random numbers: splitmix64 seeding a xoshiro256** stream per replica ----------- */

typedef struct rng {
    uint64_t s[4];
} rng;

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static void rng_seed(rng *r, uint64_t seed, uint64_t replica)
{
    uint64_t x = seed;
    uint64_t h = splitmix64(&x);
    x = h ^ (replica * 0xD1B54A32D192ED03ull + 0x2545F4914F6CDD1Dull);
    for (int i = 0; i < 4; i++)
        r->s[i] = splitmix64(&x);
}

static uint64_t rotl(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

static uint64_t rng_next(rng *r)
{
    uint64_t *s = r->s;
    uint64_t result = rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

/* Uniform on [0, 1) with 53 random bits. */
static double rng_u01(rng *r)
{
    return (double)(rng_next(r) >> 11) * 0x1.0p-53;
}

/* ---- lognormal feeds: sampled ellipse polygons ---------------------------------------- */

/* A standard normal variate (Marsaglia's polar method). */
static double rng_normal(rng *r)
{
    double u, v, q;
    do {
        u = 2.0 * rng_u01(r) - 1.0;
        v = 2.0 * rng_u01(r) - 1.0;
        q = u * u + v * v;
    } while (q >= 1.0 || q == 0.0);
    return u * sqrt(-2.0 * log(q) / q);
}

/* Shape factor P / sqrt(4 pi A) of the nvert-gon inscribed in the ellipse of semi-axes
 * sqrt(q), 1/sqrt(q) (vertices at equal parametric angles, as fc_shape_ellipse). */
static double ellipse_polygon_s(double q, size_t nvert)
{
    double a = sqrt(q), b = 1.0 / a, p = 0.0;
    double x0 = a, y0 = 0.0;
    for (size_t i = 1; i <= nvert; i++) {
        double t = 2.0 * M_PI * (double)i / (double)nvert;
        double x = a * cos(t), y = b * sin(t);
        p += hypot(x - x0, y - y0);
        x0 = x;
        y0 = y;
    }
    double area = 0.5 * (double)nvert * a * b * sin(2.0 * M_PI / (double)nvert);
    return p / sqrt(4.0 * M_PI * area);
}

fc_status fc_shape_matched(double area, double s, size_t nvert, fc_shape **out, fc_error *err)
{
    if (!out)
        return fc_error_set(err, FC_EINVAL, "fc_shape_matched: out is NULL");
    *out = NULL;
    if (!isfinite(area) || !(area > 0.0))
        return fc_error_set(err, FC_EINVAL, "area %g is invalid: it must be finite and > 0", area);
    if (!isfinite(s) || s < 1.0 - 1e-9 || s > 1e4)
        return fc_error_set(err, FC_EINVAL,
                            "shape factor %g is invalid: it must be in [1, 1e4] (1 is a disc)", s);
    if (nvert < 8 || nvert > 100000)
        return fc_error_set(err, FC_EINVAL,
                            "ellipse polygon of %zu vertices is invalid: give 8 to 100000", nvert);
    if (s <= ellipse_polygon_s(1.0, nvert))
        return fc_shape_disc(2.0 * sqrt(area / M_PI), out, err);
    double lo = 1.0, hi = 2.0; /* aspect q: s grows with q */
    while (ellipse_polygon_s(hi, nvert) < s && hi < 1e12)
        hi *= 2.0;
    for (int it = 0; it < 200 && hi - lo > 1e-13 * hi; it++) {
        double mid = 0.5 * (lo + hi);
        if (ellipse_polygon_s(mid, nvert) < s)
            lo = mid;
        else
            hi = mid;
    }
    double q = 0.5 * (lo + hi);
    /* scale to area: polygon area = nvert/2 a b sin(2 pi / nvert), a b = rho^2 */
    double rho2 = area / (0.5 * (double)nvert * sin(2.0 * M_PI / (double)nvert));
    double a = sqrt(rho2 * q), b = sqrt(rho2 / q);
    return fc_shape_ellipse(2.0 * a, 2.0 * b, nvert, out, err);
}

fc_status fc_shapes_lognormal(double mu_a, double sigma_a, double mu_s, double sigma_s, size_t n,
                              size_t nvert, uint64_t seed, fc_shape **out, fc_error *err)
{
    if (!out)
        return fc_error_set(err, FC_EINVAL, "fc_shapes_lognormal: out is NULL");
    if (!isfinite(mu_a) || !isfinite(sigma_a) || !isfinite(mu_s) || !isfinite(sigma_s) ||
        sigma_a < 0.0 || sigma_s < 0.0)
        return fc_error_set(err, FC_EINVAL,
                            "lognormal feed (%g, %g, %g, %g) is invalid: values must be finite "
                            "and the sigmas >= 0",
                            mu_a, sigma_a, mu_s, sigma_s);
    if (n == 0)
        return fc_error_set(err, FC_EINVAL, "lognormal feed: 0 particles to sample");
    if (nvert < 8 || nvert > 100000)
        return fc_error_set(err, FC_EINVAL,
                            "ellipse polygon of %zu vertices is invalid: give 8 to 100000", nvert);
    rng g;
    rng_seed(&g, seed, UINT64_C(0x6C6F676E6F726D61)); /* a stream apart from the replicas' */
    for (size_t i = 0; i < n; i++) {
        double area = exp(mu_a + sigma_a * rng_normal(&g));
        double s = 1.0 + exp(mu_s + sigma_s * rng_normal(&g));
        fc_status st = fc_shape_matched(area, s, nvert, &out[i], err);
        if (st != FC_OK) {
            for (size_t j = 0; j < i; j++) {
                fc_shape_free(out[j]);
                out[j] = NULL;
            }
            if (!err)
                return st;
            char why[FC_ERROR_MAX];
            memcpy(why, err->msg, sizeof why);
            why[sizeof why - 1] = '\0';
            return fc_error_set(err, st, "lognormal feed, sample %zu: %s", i, why);
        }
    }
    return FC_OK;
}

/* ---- the engine --------------------------------------------------------------------- */

typedef struct rec {
    double x, y, c, s;
    uint32_t idx, type;
} rec;

#define FC_NONE UINT32_MAX

typedef struct engine {
    size_t ntypes;
    const fc_shape *const *shapes;
    double *cum;    /* cumulative number fractions, cum[ntypes-1] = 1 */
    double *radius; /* circumradius per type */
    double *area;   /* area per type */
    double lx, ly;  /* the torus */
    size_t ncx, ncy;
    double cw, ch;     /* cell size */
    double icw, ich;   /* their reciprocals (cell_of) */
    size_t nbands;     /* row bands of the two-pass sort */
    uint32_t *band_of; /* band of each cell row */
    size_t *band_row;  /* first cell row of each band, nbands + 1 */
    size_t drops;
    size_t npoints;
    size_t *count; /* grid counts */
    uint64_t seed;
    size_t max_vertices;
} engine;

typedef struct workspace {
    rec *sorted; /* the particles, sorted by cell */
    rec *tmp;    /* one band's particles during the sort */
    size_t tmp_cap;
    size_t *start;  /* ncells + 1 */
    size_t *bstart; /* nbands + 1 */
    uint8_t *nonstick;
    uint32_t *first_later;
    double *scratch;
    int64_t *dfree, *dstick; /* ntypes x (npoints + 1) */
    unsigned long long tests;
} workspace;

static void workspace_free(workspace *w)
{
    free(w->tmp);
    free(w->sorted);
    free(w->start);
    free(w->bstart);
    free(w->nonstick);
    free(w->first_later);
    free(w->scratch);
    free(w->dfree);
    free(w->dstick);
    memset(w, 0, sizeof *w);
}

static int workspace_alloc(workspace *w, const engine *e, size_t count, int tally)
{
    memset(w, 0, sizeof *w);
    size_t ncells = e->ncx * e->ncy;
    w->sorted = fc_alloc_big(count * sizeof *w->sorted);
    w->start = fc_alloc_big((ncells + 1) * sizeof *w->start);
    w->bstart = malloc((e->nbands + 1) * sizeof *w->bstart);
    w->nonstick = fc_alloc_big(count);
    w->first_later = fc_alloc_big(count * sizeof *w->first_later);
    w->scratch = malloc((4 * e->max_vertices + 8) * sizeof *w->scratch);
    if (tally) {
        w->dfree = malloc(e->ntypes * (e->npoints + 1) * sizeof *w->dfree);
        w->dstick = malloc(e->ntypes * (e->npoints + 1) * sizeof *w->dstick);
    }
    if (!w->sorted || !w->start || !w->bstart || !w->nonstick || !w->first_later || !w->scratch ||
        (tally && (!w->dfree || !w->dstick))) {
        workspace_free(w);
        return 0;
    }
    return 1;
}

static uint32_t pick_type(const engine *e, double u)
{
    size_t lo = 0, hi = e->ntypes - 1;
    while (lo < hi) { /* first t with u < cum[t] */
        size_t mid = lo + (hi - lo) / 2;
        if (u < e->cum[mid])
            hi = mid;
        else
            lo = mid + 1;
    }
    return (uint32_t)lo;
}

static size_t cell_row(const engine *e, double y)
{
    size_t cy = (size_t)(y * e->ich);
    return cy >= e->ncy ? e->ncy - 1 : cy;
}

static size_t cell_col(const engine *e, double x)
{
    size_t cx = (size_t)(x * e->icw);
    return cx >= e->ncx ? e->ncx - 1 : cx;
}

/* Draws particle i of the stream g (the caller keeps the draws in sequence). */
static void draw(const engine *e, rng *g, size_t i, rec *p)
{
    p->type = e->ntypes > 1 ? pick_type(e, rng_u01(g)) : 0;
    p->x = rng_u01(g) * e->lx;
    p->y = rng_u01(g) * e->ly;
    /* A uniform direction: a uniform point of the unit disc, normalised. */
    double u, v, q;
    do {
        u = 2.0 * rng_u01(g) - 1.0;
        v = 2.0 * rng_u01(g) - 1.0;
        q = u * u + v * v;
    } while (q > 1.0 || q < 0x1.0p-40);
    q = sqrt(q);
    p->c = u / q;
    p->s = v / q;
    p->idx = (uint32_t)i;
}

/* Draws the first count particles of replica r and sorts them into cells, stably (each
 * cell lists its particles in drop order). The stream is drawn twice: once to count the
 * particles of each row band, once to write each particle straight into its band; then
 * each band (small enough for the cache) is sorted by cell. Returns 0 if out of memory. */
static int generate(const engine *e, uint64_t r, size_t count, workspace *w)
{
    rng g;
    rec p;
    size_t ncx = e->ncx, nb = e->nbands;
    memset(w->bstart, 0, (nb + 1) * sizeof *w->bstart);
    rng_seed(&g, e->seed, r);
    for (size_t i = 0; i < count; i++) {
        draw(e, &g, i, &p);
        w->bstart[e->band_of[cell_row(e, p.y)] + 1]++;
    }
    size_t biggest = 0;
    for (size_t b = 0; b < nb; b++) {
        if (w->bstart[b + 1] > biggest)
            biggest = w->bstart[b + 1];
        w->bstart[b + 1] += w->bstart[b];
    }
    if (biggest > w->tmp_cap) {
        rec *t = realloc(w->tmp, biggest * sizeof *t);
        if (!t)
            return 0;
        w->tmp = t;
        w->tmp_cap = biggest;
    }
    /* the same draws again, each into its band (bstart[b] as the cursor, restored after) */
    rng_seed(&g, e->seed, r);
    for (size_t i = 0; i < count; i++) {
        draw(e, &g, i, &p);
        w->sorted[w->bstart[e->band_of[cell_row(e, p.y)]]++] = p;
    }
    for (size_t b = nb; b > 0; b--)
        w->bstart[b] = w->bstart[b - 1];
    w->bstart[0] = 0;
    /* within each band: by cell */
    for (size_t b = 0; b < nb; b++) {
        size_t c0 = e->band_row[b] * ncx, c1 = e->band_row[b + 1] * ncx;
        size_t i0 = w->bstart[b], i1 = w->bstart[b + 1];
        memcpy(w->tmp, w->sorted + i0, (i1 - i0) * sizeof *w->tmp);
        memset(w->start + c0, 0, (c1 - c0) * sizeof *w->start);
        for (size_t i = 0; i < i1 - i0; i++) {
            const rec *q = &w->tmp[i];
            w->start[cell_row(e, q->y) * ncx + cell_col(e, q->x)]++;
        }
        size_t acc = i0;
        for (size_t c = c0; c < c1; c++) {
            size_t k = w->start[c];
            w->start[c] = acc;
            acc += k;
        }
        for (size_t i = 0; i < i1 - i0; i++) {
            const rec *q = &w->tmp[i];
            w->sorted[w->start[cell_row(e, q->y) * ncx + cell_col(e, q->x)]++] = *q;
        }
        /* start[c] is now the end of cell c; shift back to starts */
        for (size_t c = c1; c-- > c0;)
            w->start[c] = c > c0 ? w->start[c - 1] : i0;
    }
    w->start[e->ncx * e->ncy] = count;
    return 1;
}

/* Every overlapping pair once: sets nonstick and first_later per sorted slot. */
static void sweep(const engine *e, size_t count, workspace *w)
{
    memset(w->nonstick, 0, count);
    for (size_t i = 0; i < count; i++)
        w->first_later[i] = FC_NONE;
    const rec *R = w->sorted;
    size_t ncx = e->ncx, ncy = e->ncy;
    unsigned long long tests = 0;
    /* Column strips keep the three rows of cells in use within the cache. */
    const size_t strip = 32;
    for (size_t s0 = 0; s0 < ncx; s0 += strip) {
        size_t s1 = s0 + strip < ncx ? s0 + strip : ncx;
        for (size_t cy = 0; cy < ncy; cy++) {
            for (size_t cx = s0; cx < s1; cx++) {
                size_t c = cy * ncx + cx;
                for (size_t i = w->start[c]; i < w->start[c + 1]; i++) {
                    const rec *p = &R[i];
                    const fc_shape *sp = e->shapes[p->type];
                    double rp = e->radius[p->type];
                    for (int dy = -1; dy <= 1; dy++) {
                        size_t ny;
                        double sy = 0.0;
                        if (dy < 0 && cy == 0) {
                            ny = ncy - 1;
                            sy = -e->ly;
                        } else if (dy > 0 && cy == ncy - 1) {
                            ny = 0;
                            sy = e->ly;
                        } else {
                            ny = (size_t)((ptrdiff_t)cy + dy);
                        }
                        for (int dx = -1; dx <= 1; dx++) {
                            size_t nx;
                            double sx = 0.0;
                            if (dx < 0 && cx == 0) {
                                nx = ncx - 1;
                                sx = -e->lx;
                            } else if (dx > 0 && cx == ncx - 1) {
                                nx = 0;
                                sx = e->lx;
                            } else {
                                nx = (size_t)((ptrdiff_t)cx + dx);
                            }
                            size_t nc = ny * ncx + nx;
                            for (size_t j = w->start[nc]; j < w->start[nc + 1]; j++) {
                                const rec *q = &R[j];
                                if (q->idx >= p->idx)
                                    break; /* each cell lists its particles in drop order */
                                double ddx = q->x + sx - p->x, ddy = q->y + sy - p->y;
                                double rs = rp + e->radius[q->type];
                                if (ddx * ddx + ddy * ddy >= rs * rs)
                                    continue;
                                /* Nothing to learn: p already lies on something, and q is
                                 * covered or already has an earlier particle on it. */
                                if (w->nonstick[i] &&
                                    (w->nonstick[j] || w->first_later[j] < p->idx))
                                    continue;
                                /* q in p's frame */
                                double tx = p->c * ddx + p->s * ddy, ty = -p->s * ddx + p->c * ddy;
                                double rc = p->c * q->c + p->s * q->s,
                                       rsn = p->c * q->s - p->s * q->c;
                                tests++;
                                if (fc_geo_overlap_local(sp, e->shapes[q->type], tx, ty, rc, rsn,
                                                         w->scratch)) {
                                    w->nonstick[i] = 1;
                                    if (w->first_later[j] > p->idx)
                                        w->first_later[j] = p->idx;
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    w->tests += tests;
}

/* First grid index g with count[g] > x (npoints if none). */
static size_t grid_after(const engine *e, size_t x)
{
    size_t lo = 0, hi = e->npoints;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (e->count[mid] > x)
            hi = mid;
        else
            lo = mid + 1;
    }
    return lo;
}

/* Per-type free and sticking counts on the grid, into w->dfree, w->dstick
 * (ntypes x npoints after the prefix sums). */
static void tally(const engine *e, workspace *w)
{
    size_t G = e->npoints, stride = G + 1;
    memset(w->dfree, 0, e->ntypes * stride * sizeof *w->dfree);
    memset(w->dstick, 0, e->ntypes * stride * sizeof *w->dstick);
    for (size_t i = 0; i < e->drops; i++) {
        if (w->nonstick[i])
            continue;
        const rec *p = &w->sorted[i];
        size_t g0 = grid_after(e, p->idx); /* dropped from count idx + 1 on */
        size_t g1 = w->first_later[i] == FC_NONE ? G : grid_after(e, w->first_later[i]);
        int64_t *df = w->dfree + p->type * stride, *ds = w->dstick + p->type * stride;
        ds[g0]++;
        if (g1 > g0) {
            df[g0]++;
            df[g1]--;
        }
    }
    for (size_t t = 0; t < e->ntypes; t++) {
        int64_t *df = w->dfree + t * stride, *ds = w->dstick + t * stride;
        for (size_t g = 1; g < G; g++) {
            df[g] += df[g - 1];
            ds[g] += ds[g - 1];
        }
    }
}

/* ---- setting up --------------------------------------------------------------------- */

static void engine_free(engine *e)
{
    free(e->cum);
    free(e->radius);
    free(e->area);
    free(e->count);
    free(e->band_of);
    free(e->band_row);
}

/* The simulation's options and shapes, checked. */
static fc_status check_input(size_t ntypes, const fc_shape *const *shapes,
                             const fc_simulate_options *o, fc_error *err)
{
    if (ntypes == 0 || !shapes)
        return fc_error_set(err, FC_EINVAL, "simulate: no particle shapes given");
    if (ntypes > UINT32_MAX)
        return fc_error_set(err, FC_ELIMIT, "simulate: %zu types: at most %lu", ntypes,
                            (unsigned long)UINT32_MAX);
    for (size_t t = 0; t < ntypes; t++)
        if (!shapes[t])
            return fc_error_set(err, FC_EINVAL, "simulate: shape %zu is NULL", t);
    if (!isfinite(o->omega_max) || !(o->omega_max > 0.0))
        return fc_error_set(err, FC_EINVAL,
                            "omega_max = %g is invalid: the omega grid must end at a finite "
                            "deposition ratio > 0",
                            o->omega_max);
    if (o->drops < 1)
        return fc_error_set(err, FC_EINVAL, "drops = 0: at least one particle must be dropped");
    if (o->drops > 1000000000)
        return fc_error_set(err, FC_ELIMIT, "drops = %zu exceeds the limit of 1e9 per replica",
                            o->drops);
    if (o->npoints < 1 || o->npoints > o->drops)
        return fc_error_set(err, FC_EINVAL,
                            "npoints = %zu is invalid: the omega grid needs 1 to drops (%zu) "
                            "points",
                            o->npoints, o->drops);
    if (!isfinite(o->aspect) || !(o->aspect > 0.0))
        return fc_error_set(err, FC_EINVAL, "aspect = %g is invalid: it must be finite and > 0",
                            o->aspect);
    if (o->replicas < 1 || o->replicas > 10000000)
        return fc_error_set(err, FC_EINVAL, "replicas = %zu is invalid: give 1 to 1e7",
                            o->replicas);
    if (o->threads < 1 || o->threads > 1024)
        return fc_error_set(err, FC_EINVAL, "threads = %u is invalid: give 1 to 1024", o->threads);
    return FC_OK;
}

/* The types' cumulative number fractions (k normalised; NULL: equal), radii and areas;
 * the mean area Abar (eq. 13) and the largest circumradius of a type that occurs. */
static fc_status type_tables(engine *e, const double *k, double *abar, double *rmax, fc_error *err)
{
    fc_ksum ks = {0, 0};
    for (size_t t = 0; t < e->ntypes; t++) {
        double kt = k ? k[t] : 1.0;
        if (!isfinite(kt) || kt < 0.0)
            return fc_error_set(err, FC_EINVAL,
                                "type %zu: number fraction k = %g is invalid: it must be finite "
                                "and >= 0",
                                t, kt);
        fc_ksum_add(&ks, kt);
    }
    double ksum = fc_ksum_value(&ks);
    if (!(ksum > 0.0) || !isfinite(ksum))
        return fc_error_set(err, FC_EINVAL, "number fractions k are all 0");
    fc_ksum cs = {0, 0}, as = {0, 0};
    *rmax = 0.0;
    for (size_t t = 0; t < e->ntypes; t++) {
        const fc_shape *sh = e->shapes[t];
        double kt = (k ? k[t] : 1.0) / ksum;
        fc_ksum_add(&cs, kt);
        e->cum[t] = fc_ksum_value(&cs);
        e->radius[t] = sh->rmax;
        e->area[t] = sh->area;
        fc_ksum_add(&as, kt * sh->area); /* Abar, eq. 13 */
        if (kt > 0.0)
            *rmax = fmax(*rmax, sh->rmax);
        if (sh->n > e->max_vertices)
            e->max_vertices = sh->n;
    }
    e->cum[e->ntypes - 1] = 1.0;
    *abar = fc_ksum_value(&as);
    return FC_OK;
}

/* The plane (eq. 19: omega_max = M Abar / A_plane, at the given aspect) and its cell grid:
 * cells at least two largest circumradii wide, at least 3 x 3, no more than about two per
 * particle (bigger cells are still correct). */
static fc_status plane_grid(engine *e, const fc_simulate_options *o, double abar, double rmax,
                            fc_error *err)
{
    double aplane = (double)o->drops * abar / o->omega_max;
    e->ly = sqrt(aplane / o->aspect);
    e->lx = o->aspect * e->ly;
    if (!isfinite(e->lx) || !isfinite(e->ly) || !(e->lx > 0.0) || !(e->ly > 0.0))
        return fc_error_set(err, FC_EINVAL, "the plane size overflows");
    double cmin = 2.0 * rmax;
    double fx = floor(e->lx / cmin), fy = floor(e->ly / cmin);
    if (fx < 3.0 || fy < 3.0)
        return fc_error_set(err, FC_EINVAL,
                            "plane too small for its particles: %.6g x %.6g is less than 6 "
                            "largest circumradii (6 x %.6g) wide; drop more particles per "
                            "replica or lower omega_max",
                            e->lx, e->ly, rmax);
    double cap = 2.0 * (double)o->drops + 16.0;
    while (fx * fy > cap && (fx > 3.0 || fy > 3.0)) {
        fx = fmax(3.0, floor(fx / 1.5));
        fy = fmax(3.0, floor(fy / 1.5));
    }
    e->ncx = (size_t)fx;
    e->ncy = (size_t)fy;
    e->cw = e->lx / fx;
    e->ch = e->ly / fy;
    e->icw = fx / e->lx;
    e->ich = fy / e->ly;
    return FC_OK;
}

/* Bands of cell rows of about 16384 particles (640 KiB of records), at most 512 of them;
 * and the omega grid's particle counts. */
static fc_status bands_and_counts(engine *e, const fc_simulate_options *o, fc_error *err)
{
    size_t nb = o->drops / 16384 + 1;
    if (nb > 512)
        nb = 512;
    if (nb > e->ncy)
        nb = e->ncy;
    e->nbands = nb;
    e->band_of = malloc(e->ncy * sizeof *e->band_of);
    e->band_row = malloc((nb + 1) * sizeof *e->band_row);
    if (!e->band_of || !e->band_row)
        return fc_error_set(err, FC_ENOMEM, "simulate: out of memory");
    for (size_t b = 0; b <= nb; b++)
        e->band_row[b] = b * e->ncy / nb;
    for (size_t b = 0; b < nb; b++)
        for (size_t y = e->band_row[b]; y < e->band_row[b + 1]; y++)
            e->band_of[y] = (uint32_t)b;
    for (size_t g = 0; g < o->npoints; g++) {
        size_t m = (size_t)llround((double)o->drops * (double)(g + 1) / (double)o->npoints);
        e->count[g] = m < 1 ? 1 : (m > o->drops ? o->drops : m);
    }
    return FC_OK;
}

static fc_status engine_init(engine *e, size_t ntypes, const fc_shape *const *shapes,
                             const double *k, const fc_simulate_options *o, double *abar_out,
                             fc_error *err)
{
    memset(e, 0, sizeof *e);
    fc_status st = check_input(ntypes, shapes, o, err);
    if (st != FC_OK)
        return st;
    e->ntypes = ntypes;
    e->shapes = shapes;
    e->drops = o->drops;
    e->npoints = o->npoints;
    e->seed = o->seed;
    e->cum = malloc(ntypes * sizeof *e->cum);
    e->radius = malloc(ntypes * sizeof *e->radius);
    e->area = malloc(ntypes * sizeof *e->area);
    e->count = malloc(o->npoints * sizeof *e->count);
    if (!e->cum || !e->radius || !e->area || !e->count)
        st = fc_error_set(err, FC_ENOMEM, "simulate: out of memory");
    double abar = 0, rmax = 0;
    if (st == FC_OK)
        st = type_tables(e, k, &abar, &rmax, err);
    if (st == FC_OK)
        st = plane_grid(e, o, abar, rmax, err);
    if (st == FC_OK)
        st = bands_and_counts(e, o, err);
    if (st != FC_OK) {
        engine_free(e);
        return st;
    }
    *abar_out = abar;
    return FC_OK;
}

/* ---- replicas over threads ---------------------------------------------------------- */

typedef struct job {
    const engine *e;
    fc_sim_result *res;
    double *rep_type_free, *rep_type_stick; /* replicas x ntypes x npoints, or NULL */
    unsigned tid, nthreads;
    fc_status st;
    unsigned long long tests;
} job;

static void *run_job(void *arg)
{
    job *jb = arg;
    const engine *e = jb->e;
    fc_sim_result *res = jb->res;
    workspace w;
    jb->st = FC_OK;
    if (!workspace_alloc(&w, e, e->drops, 1)) {
        jb->st = FC_ENOMEM;
        return NULL;
    }
    double aplane = e->lx * e->ly;
    size_t G = e->npoints, stride = G + 1;
    for (size_t r = jb->tid; r < res->replicas; r += jb->nthreads) {
        if (!generate(e, r, e->drops, &w)) {
            jb->st = FC_ENOMEM;
            break;
        }
        sweep(e, e->drops, &w);
        tally(e, &w);
        for (size_t g = 0; g < G; g++) {
            fc_ksum f = {0, 0}, s = {0, 0};
            for (size_t t = 0; t < e->ntypes; t++) {
                double rf = (double)w.dfree[t * stride + g] * e->area[t] / aplane;
                double rs = (double)w.dstick[t * stride + g] * e->area[t] / aplane;
                fc_ksum_add(&f, rf);
                fc_ksum_add(&s, rs);
                if (jb->rep_type_free) {
                    jb->rep_type_free[(r * e->ntypes + t) * G + g] = rf;
                    jb->rep_type_stick[(r * e->ntypes + t) * G + g] = rs;
                }
            }
            res->rep_rho_free[r * G + g] = fc_ksum_value(&f);
            res->rep_rho_stick[r * G + g] = fc_ksum_value(&s);
        }
    }
    jb->tests = w.tests;
    workspace_free(&w);
    return NULL;
}

/* Mean and standard error of x[r * stride] over r = 0..n-1, in replica order. */
static void mean_se(size_t n, const double *x, size_t stride, double *mean, double *se)
{
    fc_ksum s = {0, 0};
    for (size_t r = 0; r < n; r++)
        fc_ksum_add(&s, x[r * stride]);
    double m = fc_ksum_value(&s) / (double)n;
    fc_ksum v = {0, 0};
    for (size_t r = 0; r < n; r++) {
        double d = x[r * stride] - m;
        fc_ksum_add(&v, d * d);
    }
    *mean = m;
    *se = n > 1 ? sqrt(fc_ksum_value(&v) / (double)(n - 1) / (double)n) : NAN;
}

void fc_sim_result_free(fc_sim_result *res)
{
    if (!res)
        return;
    free(res->count);
    free(res->omega);
    free(res->rho_free);
    free(res->rho_free_se);
    free(res->rho_stick);
    free(res->rho_stick_se);
    free(res->type_rho_free);
    free(res->type_rho_free_se);
    free(res->type_rho_stick);
    free(res->type_rho_stick_se);
    free(res->rep_rho_free);
    free(res->rep_rho_stick);
    free(res);
}

/* The caller's options (NULL: the defaults) into *o. */
static fc_status take_options(const fc_simulate_options *opt, fc_simulate_options *o, fc_error *err)
{
    fc_simulate_options_default(o);
    if (!opt)
        return FC_OK;
    return fc_options_take(o, sizeof *o, opt, FC_OPTIONS_LEAST(fc_simulate_options, seed),
                           "fc_simulate_options", err);
}

/* The result's arrays for G grid points and R replicas (per type, with the replicas' per
 * type values in *rtf, *rts, when per_type); NULL when out of memory. */
static fc_sim_result *result_alloc(size_t ntypes, size_t G, size_t R, int per_type, double **rtf,
                                   double **rts)
{
    fc_sim_result *res = calloc(1, sizeof *res);
    *rtf = *rts = NULL;
    if (!res)
        return NULL;
    res->count = malloc(G * sizeof *res->count);
    res->omega = malloc(G * sizeof(double));
    res->rho_free = malloc(G * sizeof(double));
    res->rho_free_se = malloc(G * sizeof(double));
    res->rho_stick = malloc(G * sizeof(double));
    res->rho_stick_se = malloc(G * sizeof(double));
    res->rep_rho_free = malloc(R * G * sizeof(double));
    res->rep_rho_stick = malloc(R * G * sizeof(double));
    if (per_type) {
        res->type_rho_free = malloc(ntypes * G * sizeof(double));
        res->type_rho_free_se = malloc(ntypes * G * sizeof(double));
        res->type_rho_stick = malloc(ntypes * G * sizeof(double));
        res->type_rho_stick_se = malloc(ntypes * G * sizeof(double));
        *rtf = malloc(R * ntypes * G * sizeof(double));
        *rts = malloc(R * ntypes * G * sizeof(double));
    }
    if (!res->count || !res->omega || !res->rho_free || !res->rho_free_se || !res->rho_stick ||
        !res->rho_stick_se || !res->rep_rho_free || !res->rep_rho_stick ||
        (per_type && (!res->type_rho_free || !res->type_rho_free_se || !res->type_rho_stick ||
                      !res->type_rho_stick_se || !*rtf || !*rts))) {
        fc_sim_result_free(res);
        free(*rtf);
        free(*rts);
        *rtf = *rts = NULL;
        return NULL;
    }
    return res;
}

/* The replicas on nt threads (replica r on thread r mod nt, so the results do not depend
 * on nt), their pair tests counted into res. */
static fc_status run_replicas(const engine *e, fc_sim_result *res, double *rtf, double *rts,
                              unsigned nt, fc_error *err)
{
    job *jobs = calloc(nt, sizeof *jobs);
    pthread_t *tids = calloc(nt, sizeof *tids);
    if (!jobs || !tids) {
        free(jobs);
        free(tids);
        return fc_error_set(err, FC_ENOMEM, "simulate: out of memory");
    }
    unsigned started = 0;
    fc_status st = FC_OK;
    for (unsigned t = 0; t < nt; t++) {
        jobs[t] = (job){e, res, rtf, rts, t, nt, FC_OK, 0};
        if (nt == 1) {
            run_job(&jobs[t]);
            started = 1;
        } else if (pthread_create(&tids[t], NULL, run_job, &jobs[t]) != 0) {
            st = FC_EINTERNAL;
            break;
        } else {
            started++;
        }
    }
    if (nt > 1)
        for (unsigned t = 0; t < started; t++)
            pthread_join(tids[t], NULL);
    if (st == FC_EINTERNAL)
        fc_error_set(err, st, "simulate: could not start worker thread %u", started);
    for (unsigned t = 0; t < started && st == FC_OK; t++)
        if (jobs[t].st != FC_OK)
            st = fc_error_set(err, jobs[t].st,
                              "simulate: out of memory for %zu particles per replica", e->drops);
    unsigned long long tests = 0;
    for (unsigned t = 0; t < started; t++)
        tests += jobs[t].tests;
    res->pair_tests = tests;
    free(jobs);
    free(tids);
    return st;
}

/* The means over the replicas and their standard errors, in all and per type. */
static void summarize(fc_sim_result *res, const double *rtf, const double *rts, int per_type)
{
    size_t G = res->npoints, R = res->replicas, ntypes = res->ntypes;
    for (size_t g = 0; g < G; g++) {
        mean_se(R, res->rep_rho_free + g, G, &res->rho_free[g], &res->rho_free_se[g]);
        mean_se(R, res->rep_rho_stick + g, G, &res->rho_stick[g], &res->rho_stick_se[g]);
        for (size_t t = 0; per_type && t < ntypes; t++) {
            mean_se(R, rtf + t * G + g, ntypes * G, &res->type_rho_free[t * G + g],
                    &res->type_rho_free_se[t * G + g]);
            mean_se(R, rts + t * G + g, ntypes * G, &res->type_rho_stick[t * G + g],
                    &res->type_rho_stick_se[t * G + g]);
        }
    }
}

fc_status fc_simulate(size_t ntypes, const fc_shape *const *shapes, const double *k,
                      const fc_simulate_options *opt, fc_sim_result **out, fc_error *err)
{
    if (!out)
        return fc_error_set(err, FC_EINVAL, "fc_simulate: out is NULL");
    *out = NULL;
    fc_simulate_options def;
    fc_status st = take_options(opt, &def, err);
    if (st != FC_OK)
        return st;
    opt = &def;
    engine e;
    double abar;
    st = engine_init(&e, ntypes, shapes, k, opt, &abar, err);
    if (st != FC_OK)
        return st;
    size_t G = opt->npoints, R = opt->replicas;
    int per_type = ntypes <= FC_SIM_MAX_TYPE_STATS;
    double *rtf, *rts;
    fc_sim_result *res = result_alloc(ntypes, G, R, per_type, &rtf, &rts);
    if (!res) {
        engine_free(&e);
        return fc_error_set(err, FC_ENOMEM, "simulate: out of memory for the results");
    }
    res->npoints = G;
    res->ntypes = ntypes;
    res->replicas = R;
    res->drops = opt->drops;
    res->plane_width = e.lx;
    res->plane_height = e.ly;
    res->mean_area = abar;
    double aplane = e.lx * e.ly;
    for (size_t g = 0; g < G; g++) {
        res->count[g] = e.count[g];
        res->omega[g] = (double)e.count[g] * abar / aplane; /* eq. 19 */
    }
    st = run_replicas(&e, res, rtf, rts, opt->threads < R ? opt->threads : (unsigned)R, err);
    if (st == FC_OK)
        summarize(res, rtf, rts, per_type);
    free(rtf);
    free(rts);
    engine_free(&e);
    if (st != FC_OK) {
        fc_sim_result_free(res);
        return st;
    }
    *out = res;
    return FC_OK;
}

fc_status fc_simulate_patch(size_t ntypes, const fc_shape *const *shapes, const double *k,
                            const fc_simulate_options *opt, size_t count, fc_sim_particle **out,
                            double *width, double *height, fc_error *err)
{
    if (!out)
        return fc_error_set(err, FC_EINVAL, "fc_simulate_patch: out is NULL");
    *out = NULL;
    fc_simulate_options o, given;
    fc_simulate_options_default(&o);
    if (opt) {
        fc_status st = take_options(opt, &given, err);
        if (st != FC_OK)
            return st;
        o.omega_max = given.omega_max;
        o.drops = given.drops;
        o.aspect = given.aspect;
        o.seed = given.seed;
    }
    o.npoints = 1;
    engine e;
    double abar;
    fc_status st = engine_init(&e, ntypes, shapes, k, &o, &abar, err);
    if (st != FC_OK)
        return st;
    if (count < 1 || count > o.drops) {
        engine_free(&e);
        return fc_error_set(err, FC_EINVAL, "patch count %zu is invalid: give 1 to drops (%zu)",
                            count, o.drops);
    }
    workspace w;
    fc_sim_particle *p = malloc(count * sizeof *p);
    if (!p || !workspace_alloc(&w, &e, count, 0)) {
        free(p);
        engine_free(&e);
        return fc_error_set(err, FC_ENOMEM, "simulate: out of memory for %zu particles", count);
    }
    if (!generate(&e, 0, count, &w)) {
        workspace_free(&w);
        free(p);
        engine_free(&e);
        return fc_error_set(err, FC_ENOMEM, "simulate: out of memory for %zu particles", count);
    }
    sweep(&e, count, &w);
    for (size_t i = 0; i < count; i++) {
        const rec *r = &w.sorted[i];
        fc_sim_particle *q = &p[r->idx];
        q->x = r->x;
        q->y = r->y;
        q->c = r->c;
        q->s = r->s;
        q->type = r->type;
        q->state = w.nonstick[i]                 ? FC_SIM_COVERED
                   : w.first_later[i] == FC_NONE ? FC_SIM_FREE
                                                 : FC_SIM_STICKING;
    }
    if (width)
        *width = e.lx;
    if (height)
        *height = e.ly;
    workspace_free(&w);
    engine_free(&e);
    *out = p;
    return FC_OK;
}

/* feedcov image front end: corner restoration on the sub-pixel hull. GPL-3.0-or-later. */
#include <algorithm>
#include <cmath>
#include <vector>
#include <opencv2/imgproc.hpp>

#include "measure/measure.hpp"

namespace fc_img
{

namespace
{

/* The shortest straight run of the hull that sharpen_corners tries when it can check
 * corners against the pixels, in px. */
const double RUN_MIN = 2.5;

/* A half-plane a x + b y + c >= 0. */
struct half_plane {
    double a, b, c;
};

/* The half-plane bounded by the line through p along d that holds the point g. */
half_plane side_of(cv::Point2d p, cv::Point2d d, cv::Point2d g)
{
    half_plane hp{-d.y, d.x, d.y * p.x - d.x * p.y};
    if (hp.a * g.x + hp.b * g.y + hp.c < 0)
        hp = {-hp.a, -hp.b, -hp.c};
    return hp;
}

/* A unit square clipped by half-planes in turn (Sutherland-Hodgman): a plane that leaves
 * the square whole is skipped, one that holds none of it empties it, only the planes
 * that cut the square clip it. fit_corner clips each pixel by the two edge lines once and
 * each model's further planes from there (clipping by ha, hb, then others is the same
 * arithmetic whether or not it stops in between). Plain doubles, not cv::Point2d, whose
 * constructor would zero the whole array of points on every call. */
struct clipped_square {
    struct xy {
        double x, y;
    };
    double x, y; /* the square [x, x + 1] x [y, y + 1] */
    int n;       /* vertices left; 0: nothing */
    double a;    /* their area (area_of, kept: the sums of squares ask for it often) */
    xy p[16];

    clipped_square(double x0, double y0) : x(x0), y(y0), n(4)
    {
        p[0] = {x0, y0};
        p[1] = {x0 + 1, y0};
        p[2] = {x0 + 1, y0 + 1};
        p[3] = {x0, y0 + 1};
        a = area_of(p, 4);
    }

    /* Clips by hps[0..nh), from src (this square's vertices, n of them) into out;
     * returns the vertices left. */
    int clip(const xy *src, int n0, const half_plane *hps, size_t nh, xy *out) const
    {
        xy buf[2][16];
        const xy *in = src;
        int m0 = n0;
        bool copied = false;
        for (size_t k = 0; k < nh; k++) {
            const half_plane &hp = hps[k];
            const double s0 = hp.a * x + hp.b * y + hp.c;
            const double mn = s0 + std::min(hp.a, 0.0) + std::min(hp.b, 0.0),
                         mx = s0 + std::max(hp.a, 0.0) + std::max(hp.b, 0.0);
            if (mn >= 0)
                continue;
            if (mx <= 0)
                return 0;
            xy *o = buf[in == buf[0] ? 1 : 0];
            int m = 0;
            for (int i = 0; i < m0 && m < 15; i++) {
                const xy &u = in[i], &v = in[i + 1 < m0 ? i + 1 : 0];
                double su = hp.a * u.x + hp.b * u.y + hp.c, sv = hp.a * v.x + hp.b * v.y + hp.c;
                if (su >= 0)
                    o[m++] = u;
                if ((su >= 0) != (sv >= 0)) {
                    const double t = su / (su - sv);
                    o[m++] = {u.x + (v.x - u.x) * t, u.y + (v.y - u.y) * t};
                }
            }
            if (m < 3)
                return 0;
            in = o;
            m0 = m;
            copied = true;
        }
        if (!copied)
            return -m0; /* unchanged: the caller keeps src */
        std::copy(in, in + m0, out);
        return m0;
    }

    /* Clips this square itself by hps[0..nh). */
    void clip_by(const half_plane *hps, size_t nh)
    {
        if (n == 0)
            return;
        xy out[16];
        const int m = clip(p, n, hps, nh, out);
        if (m > 0) {
            std::copy(out, out + m, p);
            n = m;
            a = area_of(p, n);
        } else if (m == 0) {
            n = 0;
            a = 0;
        }
    }

    static double area_of(const xy *q, int m)
    {
        double s = 0; /* the shoelace sum, the closing side last */
        for (int i = 0; i + 1 < m; i++)
            s += q[i].x * q[i + 1].y - q[i + 1].x * q[i].y;
        if (m > 0)
            s += q[m - 1].x * q[0].y - q[0].x * q[m - 1].y;
        return std::fabs(s) / 2;
    }

    double area() const
    {
        return n >= 3 ? a : 0.0;
    }

    /* The area left after clipping by hps[0..nh) too (this square is not changed). */
    double area_with(const half_plane *hps, size_t nh) const
    {
        if (n == 0)
            return 0;
        xy out[16];
        const int m = clip(p, n, hps, nh, out);
        return m > 0 ? area_of(out, m) : m == 0 ? 0.0 : a;
    }
};

/* Which outline the pixels round a candidate corner fit best, in squared coverage
 * residuals over the pixels of the box of the corner and its chain (grown by 1 px):
 * ROUND, the rounded outline the hull has there (the two edge lines and the chain of
 * hull vertices between them); SHARP, the two lines meeting at X; or TRUNCATED, the two
 * lines and a third, fitted to the pixels, cutting the corner (a short edge of the
 * particle, which the pixels round off at both of its ends as they do a corner), fitted
 * by parabolic steps in its offset and angle from the chain's chord through its
 * outermost vertex; tried only where the rounding fits worse than noise explains. The
 * fitted line's two parameters cost 2 noise^2 each. On TRUNCATED, xa and xb are its
 * ends. g: a point inside the particle. */
enum corner_fit { ROUND, SHARP, TRUNCATED };

/* The pixels of a corner's box (the corner X and its chain, grown by 1 px, within the
 * view), each clipped by the two edge lines once, with their coverage; the squared
 * residuals of a model: the two edge lines and more half planes. */
struct corner_box {
    int xa0, xb0, ya0, yb0;
    const std::vector<clipped_square> &base;
    const std::vector<double> &cov;

    double sse(const half_plane *hps, size_t nh) const
    {
        double e = 0;
        for (size_t k = 0; k < base.size(); k++) {
            const double m = (nh ? base[k].area_with(hps, nh) : base[k].area()) - cov[k];
            e += m * m;
        }
        return e;
    }

    /* with the truncation: outward normal at angle f, offset r (n . q <= r inside) */
    double sse_cut(double f, double r) const
    {
        const half_plane t = {-std::cos(f), -std::sin(f), r};
        return sse(&t, 1);
    }

    /* Where the cut (normal nc, offset rho) meets the line through p along d, if within
     * the box (view v). */
    bool meet(const cov_view &v, cv::Point2d nc, double rho, cv::Point2d p, cv::Point2d d,
              cv::Point2d &out) const
    {
        const double den = nc.dot(d);
        if (std::fabs(den) < 1e-6)
            return false;
        out = p + d * ((rho - nc.dot(p)) / den);
        return out.x >= v.ox + xa0 && out.x <= v.ox + xb0 + 1 && out.y >= v.oy + ya0 &&
               out.y <= v.oy + yb0 + 1;
    }
};

corner_box box_of(const cov_view &v, const half_plane sharp[2],
                  const std::vector<cv::Point2d> &chain, cv::Point2d X)
{
    double x0 = X.x, x1 = X.x, y0 = X.y, y1 = X.y;
    for (const cv::Point2d &q : chain) {
        x0 = std::min(x0, q.x);
        x1 = std::max(x1, q.x);
        y0 = std::min(y0, q.y);
        y1 = std::max(y1, q.y);
    }
    const int xa0 = std::max(0, (int)std::floor(x0 - v.ox) - 1),
              xb0 = std::min(v.w - 1, (int)std::floor(x1 - v.ox) + 1),
              ya0 = std::max(0, (int)std::floor(y0 - v.oy) - 1),
              yb0 = std::min(v.h - 1, (int)std::floor(y1 - v.oy) + 1);
    thread_local std::vector<clipped_square> base;
    thread_local std::vector<double> cov;
    base.clear();
    cov.clear();
    for (int y = ya0; y <= yb0; y++)
        for (int x = xa0; x <= xb0; x++) {
            const size_t i = (size_t)y * v.w + x;
            if (!(v.wgt[i] > 0))
                continue;
            base.emplace_back(v.ox + x, v.oy + y);
            base.back().clip_by(sharp, 2);
            cov.push_back(v.cov[i]);
        }
    return corner_box{xa0, xb0, ya0, yb0, base, cov};
}

/* The truncation fitted from (phi, rho) by a parabola through three values of one
 * parameter, the other held, in turn: rho, phi, rho (the sum of squares is smooth in
 * both). Returns its sum of squares. */
double fit_cut(const corner_box &b, double &phi, double &rho)
{
    double e_cut = b.sse_cut(phi, rho);
    for (int k = 0; k < 3; k++) {
        const bool f = k == 1;
        const double h = f ? 0.15 : 0.3, xs = f ? phi : rho;
        const double em = f ? b.sse_cut(xs - h, rho) : b.sse_cut(phi, xs - h),
                     ep = f ? b.sse_cut(xs + h, rho) : b.sse_cut(phi, xs + h);
        double best = xs, eb = e_cut;
        if (em < eb) {
            best = xs - h;
            eb = em;
        }
        if (ep < eb) {
            best = xs + h;
            eb = ep;
        }
        const double den = em - 2 * e_cut + ep;
        if (den > 1e-12) {
            const double xv = xs + 0.5 * h * (em - ep) / den;
            if (std::fabs(xv - xs) <= 2 * h) {
                const double ev = f ? b.sse_cut(xv, rho) : b.sse_cut(phi, xv);
                if (ev < eb) {
                    best = xv;
                    eb = ev;
                }
            }
        }
        (f ? phi : rho) = best;
        e_cut = eb;
    }
    return e_cut;
}

corner_fit fit_corner(const cov_view &v, cv::Point2d pa, cv::Point2d da, cv::Point2d pb,
                      cv::Point2d db, const std::vector<cv::Point2d> &chain, cv::Point2d X,
                      cv::Point2d g, double noise, cv::Point2d &xa, cv::Point2d &xb)
{
    /* a chain of one vertex has no sides: its rounding is the sharp model itself, which
     * then does not fit better than it, and there is nothing to cut (the common case) */
    if (chain.size() < 2)
        return ROUND;
    const half_plane ha = side_of(pa, da, g), hb = side_of(pb, db, g);
    const half_plane sharp[2] = {ha, hb};
    std::vector<half_plane> round; /* the chain's sides; with ha and hb, the rounding */
    for (size_t i = 0; i + 1 < chain.size(); i++) {
        cv::Point2d d = chain[i + 1] - chain[i];
        if (d.dot(d) > 1e-12)
            round.push_back(side_of(chain[i], d, g));
    }
    const corner_box box = box_of(v, sharp, chain, X);
    const double e_round = box.sse(round.data(), round.size()), e_sharp = box.sse(nullptr, 0);
    if (e_sharp < e_round)
        return SHARP;
    /* the rounding already fits the pixels as well as noise lets any outline: the sum of
     * squares expected of the true one is the number of pixels times noise^2 */
    const size_t npx = box.base.size(); /* the box's pixels of the particle */
    if (e_round < (npx + 4) * noise * noise)
        return ROUND;
    /* the truncation, started on the chord of the chain through its outermost vertex */
    cv::Point2d ch = chain.back() - chain.front();
    if (ch.dot(ch) < 1e-12)
        return ROUND;
    cv::Point2d n0(ch.y, -ch.x);
    n0 *= 1.0 / std::sqrt(n0.dot(n0));
    if (n0.dot(chain.front() - g) < 0)
        n0 = -n0;
    double phi = std::atan2(n0.y, n0.x), rho = -INFINITY;
    for (const cv::Point2d &q : chain)
        rho = std::max(rho, n0.dot(q));
    const double e_cut = fit_cut(box, phi, rho);
    if (!(e_cut + 4 * noise * noise < e_round))
        return ROUND;
    /* the cut's ends on the two lines, each within the box */
    const cv::Point2d nc(std::cos(phi), std::sin(phi));
    if (!box.meet(v, nc, rho, pa, da, xa) || !box.meet(v, nc, rho, pb, db, xb))
        return ROUND;
    return TRUNCATED;
}

} // namespace

/* Restores polygon corners that the boundary points round off (a pixel that holds a
 * corner does not see a straight edge). The hull is cut into runs: maximal chains of
 * hull vertices within 0.1 px of the chord joining the run's ends, starting at the
 * sharpest vertex. A run of at least LMIN px whose boundary points (those within 0.3 px
 * of it) fit a line with an rms residual below 0.1 px is a straight edge; its line is
 * that total-least-squares fit. Where two straight edges are joined by a chain of
 * other runs of at most CMAX px in all, the chain is replaced by the intersection of
 * the two lines, if that point lies within DMAX px of the chain's chord. A smooth
 * outline (an ellipse) has no straight runs, hence no corner to restore.
 * With the particle's coverage (view, given for sharp edges that are not noisy), runs
 * from RUN_MIN (2.5 px) whose line is fitted to 3 points or more (else 4) and chains up
 * to 8 px are tried, and fit_corner checks every candidate
 * against the pixels: the intersection where they fit a sharp corner better than the
 * hull's rounding, the two ends of a fitted cut where they fit a short edge better,
 * else nothing. Without it a short edge was taken for a rounded corner (squares with a
 * corner cut by a 2.5-3.4 px edge read +0.65 to +0.88 %, test_image) and a slightly
 * curved one for a corner.
 * noise: the coverage noise, for fit_corner's cost of a fitted line. restored: whether a
 * corner or cut was put in (else the hull is returned as it was). */
namespace
{

/* A run of hull vertices on one line (within TOL), and, once fitted to the boundary points
 * near it, its line (p, d). */
struct run {
    size_t s, e; /* vertex indices (e may exceed n: take mod n) */
    double len;
    bool straight;
    bool bent; /* straight but the end of a long side bent by the rounding (mark_bent) */
    cv::Point2d p, d;
};

/* The hull h cut into runs of vertices on one line (within tol px), from the vertex with
 * the largest turn. */
std::vector<run> hull_runs(const std::vector<cv::Point2f> &h, double tol)
{
    const size_t n = h.size();
    auto P = [&](size_t i) { return cv::Point2d(h[i % n]); };
    size_t start = 0;
    double best = -1;
    for (size_t i = 0; i < n; i++) {
        cv::Point2d u = P(i) - P(i + n - 1), v = P(i + 1) - P(i);
        double t = std::fabs(std::atan2(u.x * v.y - u.y * v.x, u.dot(v)));
        if (t > best) {
            best = t;
            start = i;
        }
    }
    std::vector<run> runs;
    size_t s0 = start;
    while (s0 < start + n) {
        size_t e = s0 + 1;
        while (e + 1 <= start + n) {
            cv::Point2d A = P(s0), B = P(e + 1), ab = B - A;
            double L = std::sqrt(ab.dot(ab));
            bool ok = L > 0;
            for (size_t k = s0 + 1; ok && k <= e; k++) {
                cv::Point2d v = P(k) - A;
                ok = std::fabs(v.x * ab.y - v.y * ab.x) / L <= tol;
            }
            if (!ok)
                break;
            e++;
        }
        run r{s0, e, cv::norm(P(e) - P(s0)), false, false, {}, {}};
        runs.push_back(r);
        s0 = e;
    }
    return runs;
}

/* Fits each run of at least lmin px to the boundary points pts within 0.3 px of it (at
 * least nmin of them): a run whose points lie on a line (rms at most rms px, within 6
 * degrees of the run) is straight, with that line. Returns the number of straight runs. */
size_t fit_runs(const std::vector<cv::Point2f> &h, const std::vector<cv::Point2f> &pts, double lmin,
                size_t nmin, double rms, std::vector<run> &runs)
{
    const size_t n = h.size();
    auto P = [&](size_t i) { return cv::Point2d(h[i % n]); };
    /* The points come in about raster order. The running maximum of their y from the
     * front and the running minimum from the back bound the stretch of them that can lie
     * in a run's rows: before it every y is below the rows, after it every y above. Only
     * that stretch is scanned, in the same order as the whole. */
    thread_local std::vector<float> ymax_front, ymin_back;
    thread_local std::vector<cv::Point2d> sel;
    const size_t np = pts.size();
    ymax_front.resize(np);
    ymin_back.resize(np);
    {
        float m = -FLT_MAX;
        for (size_t i = 0; i < np; i++)
            ymax_front[i] = m = std::max(m, pts[i].y);
        m = FLT_MAX;
        for (size_t i = np; i-- > 0;)
            ymin_back[i] = m = std::min(m, pts[i].y);
    }
    size_t nstraight = 0;
    for (run &r : runs) {
        if (r.len < lmin)
            continue;
        cv::Point2d a = P(r.s), d = (P(r.e) - a) * (1.0 / r.len), nrm(-d.y, d.x);
        sel.clear();
        cv::Point2d m(0, 0);
        /* the points within 0.3 px of the run lie in its box grown by 0.3 (0.31: a margin
         * for rounding): a cheap test first */
        const cv::Point2d b = a + r.len * d;
        const double x0 = std::min(a.x, b.x) - 0.31, x1 = std::max(a.x, b.x) + 0.31,
                     y0 = std::min(a.y, b.y) - 0.31, y1 = std::max(a.y, b.y) + 0.31;
        const size_t i0 = (size_t)(std::lower_bound(ymax_front.begin(), ymax_front.end(), y0,
                                                    [](float v, double y) { return v < y; }) -
                                   ymax_front.begin()),
                     i1 = (size_t)(std::upper_bound(ymin_back.begin(), ymin_back.end(), y1,
                                                    [](double y, float v) { return y < v; }) -
                                   ymin_back.begin());
        for (size_t i = i0; i < i1; i++) {
            const cv::Point2f &q = pts[i];
            if (q.x < x0 || q.x > x1 || q.y < y0 || q.y > y1)
                continue;
            cv::Point2d v = cv::Point2d(q) - a;
            double t = v.dot(d);
            if (t >= 0 && t <= r.len && std::fabs(v.dot(nrm)) <= 0.3) {
                sel.push_back(q);
                m += cv::Point2d(q);
            }
        }
        if (sel.size() < nmin)
            continue;
        m *= 1.0 / (double)sel.size();
        double cxx = 0, cyy = 0, cxy = 0;
        for (const cv::Point2d &q : sel) {
            cxx += (q.x - m.x) * (q.x - m.x);
            cyy += (q.y - m.y) * (q.y - m.y);
            cxy += (q.x - m.x) * (q.y - m.y);
        }
        double th = 0.5 * std::atan2(2 * cxy, cxx - cyy);
        cv::Point2d fd(std::cos(th), std::sin(th));
        if (fd.dot(d) < 0)
            fd = -fd;
        double ss = 0;
        for (const cv::Point2d &q : sel) {
            cv::Point2d v = q - m;
            double e = v.x * fd.y - v.y * fd.x;
            ss += e * e;
        }
        if (std::sqrt(ss / (double)sel.size()) > rms || fd.dot(d) < 0.995)
            continue;
        r.straight = true;
        r.p = m;
        r.d = fd;
        nstraight++;
    }
    return nstraight;
}

/* A short straight run next to a long one (3 times as long) and within 10 degrees of
 * it may be the long side's end bent by the corner's rounding rather than a side of
 * its own: a run of a few px that takes in the rounding, about 0.5 px deep, turns by
 * 6-10 degrees. As a side it put the corner on its tilted line, or left no chain to
 * check (test_image's square 4 on 5 of 12 draws of its noise: a side split into runs
 * of 5.2 and 29.0 px, 5 degrees apart, the corner lost). Such a run (at most cmax px) is
 * marked bent: the corner beyond it is tried across it first, then, if the pixels keep
 * the rounding there, with it as a side (restore_corners). Returns the straight runs
 * left. */
size_t mark_bent(std::vector<run> &runs, double cmax, size_t nstraight)
{
    const double COS_BENT = std::cos(10.0 * PI / 180);
    const size_t nr0 = runs.size();
    std::vector<char> bent(nr0, 0);
    for (size_t i = 0; i < nr0; i++) {
        const run &r = runs[i];
        if (!r.straight || r.len > cmax)
            continue;
        for (size_t nb : {(i + nr0 - 1) % nr0, (i + 1) % nr0}) {
            const run &q = runs[nb];
            if (q.straight && q.len >= 3 * r.len && r.d.dot(q.d) > COS_BENT)
                bent[i] = 1;
        }
    }
    for (size_t i = 0; i < nr0; i++)
        if (bent[i]) {
            runs[i].straight = false;
            runs[i].bent = true;
            nstraight--;
        }
    return nstraight;
}

/* The corners to restore between the straight runs of hull h: the vertices to drop and
 * the points to insert (before vertex index), each corner checked against the pixels
 * (view, fit_corner) where view is not null. */
struct corner_edit {
    const std::vector<cv::Point2f> &h;
    const cov_view *view;
    double noise;
    cv::Point2d g; /* a point inside: the centroid */
    std::vector<char> drop;
    std::vector<std::pair<size_t, cv::Point2f>> insert;
    std::vector<cv::Point2d> verts; /* a candidate's chain */

    corner_edit(const std::vector<cv::Point2f> &hull, const cov_view *v, double nz)
        : h(hull), view(v), noise(nz), g(0, 0), drop(hull.size(), 0)
    {
        for (size_t i = 0; i < h.size(); i++)
            g += cv::Point2d(h[i]);
        g *= 1.0 / (double)h.size();
    }

    cv::Point2d P(size_t i) const
    {
        return cv::Point2d(h[i % h.size()]);
    }

    /* The candidate corner between straight runs ra and rb, the hull vertices from the
     * end of ra to the start of rb its chain: returns whether it changed the outline. */
    bool try_corner(const run &ra, const run &rb, double dmax)
    {
        const size_t n = h.size();
        double den = ra.d.x * rb.d.y - ra.d.y * rb.d.x;
        if (std::fabs(den) < 1e-6)
            return false;
        double t = ((rb.p.x - ra.p.x) * rb.d.y - (rb.p.y - ra.p.y) * rb.d.x) / den;
        cv::Point2d X = ra.p + t * ra.d, A = P(ra.e), B = P(rb.s), ab = B - A;
        double L2 = ab.dot(ab),
               sp = L2 > 0 ? std::min(1.0, std::max(0.0, (X - A).dot(ab) / L2)) : 0;
        if (cv::norm(X - (A + sp * ab)) > dmax)
            return false;
        if ((X - A).dot(ra.d) < -0.5 || (X - B).dot(rb.d) > 0.5)
            return false;
        corner_fit fit = SHARP;
        cv::Point2d xa, xb;
        if (view) {
            verts.clear();
            for (size_t v = ra.e; v <= rb.s + (rb.s < ra.e ? n : 0); v++)
                verts.push_back(P(v));
            fit = fit_corner(*view, ra.p, ra.d, rb.p, rb.d, verts, X, g, noise, xa, xb);
        }
        if (fit == ROUND)
            return false;
        for (size_t v = ra.e; v <= rb.s + (rb.s < ra.e ? n : 0); v++)
            drop[v % n] = 1;
        if (fit == SHARP) {
            insert.push_back({ra.e % n, cv::Point2f((float)X.x, (float)X.y)});
        } else {
            insert.push_back({ra.e % n, cv::Point2f((float)xa.x, (float)xa.y)});
            insert.push_back({ra.e % n, cv::Point2f((float)xb.x, (float)xb.y)});
        }
        return true;
    }

    /* Every straight run and the next: the corner between them, where the chain between
     * is at most cmax px, its tip at most dmax from the chain's chord. */
    void restore_corners(const std::vector<run> &runs, double cmax, double dmax)
    {
        const size_t nr = runs.size();
        std::vector<size_t> seq; /* a straight run, the bent ends after it, the next straight */
        std::vector<double> gap; /* the chain between seq[q] and seq[q + 1] */
        for (size_t k = 0; k < nr; k++) {
            if (!runs[k].straight)
                continue;
            seq.assign(1, k);
            gap.assign(1, 0.0);
            size_t j = (k + 1) % nr;
            double chain = 0;
            while (!runs[j].straight && j != k) {
                chain += runs[j].len;
                if (runs[j].bent) {
                    seq.push_back(j);
                    gap.push_back(0.0);
                } else {
                    gap.back() += runs[j].len;
                }
                j = (j + 1) % nr;
            }
            if (j == k)
                continue;
            if (seq.size() == 1) {
                if (chain <= cmax)
                    try_corner(runs[k], runs[j], dmax);
                continue;
            }
            /* across the bent ends first: the chain's chord is longer then, and a sharp
             * corner's tip lies farther from it (0.8 times the chord at 63 degrees), so up
             * to the chord's length, the pixels to judge */
            if (chain <= cmax &&
                try_corner(runs[k], runs[j], std::max(dmax, cv::norm(P(runs[j].s) - P(runs[k].e)))))
                continue;
            /* where the pixels keep the rounding, the bent ends may be short sides after
             * all: the corners with them as sides, as without this rule */
            seq.push_back(j);
            for (size_t q = 0; q + 1 < seq.size(); q++)
                if (gap[q] <= cmax)
                    try_corner(runs[seq[q]], runs[seq[q + 1]], dmax);
        }
    }
};

} // namespace

std::vector<cv::Point2f> sharpen_corners(const std::vector<cv::Point2f> &h,
                                         const std::vector<cv::Point2f> &pts, double blur,
                                         const cov_view *view, double noise, bool &restored)
{
    restored = false;
    /* with the pixels to check each corner against, shorter runs and longer chains are
     * tried: what is not a corner is told apart by fit_corner */
    const bool verify = view != nullptr;
    const double LMIN = verify ? RUN_MIN : 5.0, TOL = 0.1, RMS = 0.1;
    const size_t NMIN = verify ? 3 : 4; /* boundary points to fit a run's line to */
    const double CMAX = (verify ? 8.0 : 6.0) + 4.0 * blur, DMAX = 2.0 + 1.5 * blur;
    const size_t n = h.size();
    if (n < 4)
        return h;
    std::vector<run> runs = hull_runs(h, TOL);
    size_t nstraight = fit_runs(h, pts, LMIN, NMIN, RMS, runs);
    if (verify && runs.size() >= 3)
        nstraight = mark_bent(runs, CMAX, nstraight);
    if (nstraight < 2)
        return h;
    corner_edit ed(h, view, noise);
    ed.restore_corners(runs, CMAX, DMAX);
    if (ed.insert.empty())
        return h;
    std::vector<cv::Point2f> out;
    for (size_t v = 0; v < n; v++) {
        for (const auto &q : ed.insert)
            if (q.first == v)
                out.push_back(q.second);
        if (!ed.drop[v])
            out.push_back(h[v]);
    }
    std::vector<cv::Point2f> hh;
    cv::convexHull(out, hh, false, true);
    restored = true;
    return hh;
}

} // namespace fc_img

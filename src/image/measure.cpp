/* feedcov image front end: segmentation and sub-pixel measurement. GPL-3.0-or-later. */
#include <algorithm>
#include <atomic>
#include <cfloat>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <memory>
#include <new>
#include <string>
#include <type_traits>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgproc.hpp>

#include "feedcov/simulate.h"
#include "image_impl.hpp"

using fc_img::failure;

struct fc_image_result {
    std::vector<fc_particle> particles;
    fc_image_report rep;
    /* overlay data (want_overlay) */
    cv::Mat image;
    std::vector<std::vector<cv::Point2f>> hulls;
    std::vector<std::vector<cv::Point>> small, border;
    std::vector<std::pair<cv::Point, cv::Point>> cuts;
    /* want_outlines: per particle, x0 y0 x1 y1 ... in image pixel coordinates */
    std::vector<std::vector<double>> outlines;
};

namespace
{

const double PI = 3.14159265358979323846;

double seconds_since(int64 t0)
{
    return (double)(cv::getTickCount() - t0) / cv::getTickFrequency();
}

/* ---- background: a constant colour or a bilinear surface over tile centres ---- */
struct background {
    int ch = 1;
    double c[3] = {0, 0, 0}; /* median colour, fraction of full scale */
    bool surface = false;
    int tile = 1, gw = 1, gh = 1;
    std::vector<float> grid; /* gh x gw x ch */

    void at(double x, double y, double out[3]) const
    {
        if (!surface) {
            for (int k = 0; k < ch; k++)
                out[k] = c[k];
            return;
        }
        double gx = x / tile - 0.5, gy = y / tile - 0.5;
        gx = std::min(std::max(gx, 0.0), (double)(gw - 1));
        gy = std::min(std::max(gy, 0.0), (double)(gh - 1));
        int x0 = std::min((int)gx, gw - 1), y0 = std::min((int)gy, gh - 1);
        int x1 = std::min(x0 + 1, gw - 1), y1 = std::min(y0 + 1, gh - 1);
        double fx = gx - x0, fy = gy - y0;
        for (int k = 0; k < ch; k++) {
            double a = grid[((size_t)y0 * gw + x0) * ch + k],
                   b = grid[((size_t)y0 * gw + x1) * ch + k];
            double cc = grid[((size_t)y1 * gw + x0) * ch + k],
                   d = grid[((size_t)y1 * gw + x1) * ch + k];
            out[k] = (1 - fy) * ((1 - fx) * a + fx * b) + fy * ((1 - fx) * cc + fx * d);
        }
    }
};

struct sample {
    float v[3];
    int x, y;
};

double median_of(float *b, float *e)
{
    if (b == e)
        return 0.0;
    float *m = b + (e - b) / 2;
    std::nth_element(b, m, e);
    return *m;
}

double median_of(std::vector<float> &v)
{
    return median_of(v.data(), v.data() + v.size());
}

/* Median of the values get(0..n-1) that lie in [lo, hi], from a 4096-bin histogram with
 * linear interpolation inside the bin (others are ignored); lo if there are none. */
template <typename F> double hist_median(size_t n, F get, double lo, double hi)
{
    const int NB = 4096;
    std::vector<double> h(NB, 0.0);
    double cnt = 0;
    for (size_t i = 0; i < n; i++) {
        double x = get(i);
        if (x < lo || x > hi)
            continue;
        int b = std::min(NB - 1, (int)((x - lo) / (hi - lo) * NB));
        h[(size_t)b] += 1;
        cnt++;
    }
    if (cnt == 0)
        return lo;
    double acc = 0;
    for (int b = 0; b < NB; b++) {
        if (acc + h[(size_t)b] >= cnt / 2) {
            double f = h[(size_t)b] > 0 ? (cnt / 2 - acc) / h[(size_t)b] : 0.5;
            return lo + (b + f) * (hi - lo) / NB;
        }
        acc += h[(size_t)b];
    }
    return hi;
}

/* Otsu's threshold of values in [0, vmax]. */
double otsu(const fc_img::big_vector<float> &d, double vmax)
{
    const int NB = 1024;
    if (d.empty() || !(vmax > 0))
        return 0.0;
    std::vector<double> h(NB, 0.0);
    for (float x : d) {
        int b = (int)(x / vmax * (NB - 1) + 0.5);
        h[std::min(std::max(b, 0), NB - 1)] += 1;
    }
    double total = (double)d.size(), sum = 0;
    for (int i = 0; i < NB; i++)
        sum += i * h[i];
    double wb = 0, sb = 0, best = -1;
    int bi = 0;
    for (int i = 0; i < NB; i++) {
        wb += h[i];
        if (wb == 0)
            continue;
        double wf = total - wb;
        if (wf == 0)
            break;
        sb += i * h[i];
        double mb = sb / wb, mf = (sum - sb) / wf;
        double between = wb * wf * (mb - mf) * (mb - mf);
        if (between > best) {
            best = between;
            bi = i;
        }
    }
    return (bi + 0.5) / (NB - 1) * vmax;
}

double dist_to(const background &bg, const sample &s)
{
    double b[3];
    bg.at(s.x + 0.5, s.y + 0.5, b);
    double q = 0;
    for (int k = 0; k < bg.ch; k++)
        q += (s.v[k] - b[k]) * (s.v[k] - b[k]);
    return std::sqrt(q);
}

template <typename T>
void take_samples(const cv::Mat &img, int step, double scale, fc_img::big_vector<sample> &out)
{
    const int ch = img.channels();
    const int nx = std::max(0, (img.cols - step / 2 + step - 1) / step),
              ny = std::max(0, (img.rows - step / 2 + step - 1) / step);
    out.resize((size_t)nx * ny);
    /* rows of samples in parallel, each into its place: the order of a serial scan */
    cv::parallel_for_(cv::Range(0, ny), [&](const cv::Range &r) {
        for (int j = r.start; j < r.end; j++) {
            const int y = step / 2 + j * step;
            const T *row = img.ptr<T>(y);
            sample *o = out.data() + (size_t)j * nx;
            for (int i = 0; i < nx; i++) {
                const int x = step / 2 + i * step;
                for (int k = 0; k < 3; k++)
                    o[i].v[k] = k < ch ? (float)(row[(size_t)x * ch + k] * scale) : 0.f;
                o[i].x = x;
                o[i].y = y;
            }
        }
    });
}

/* Tile medians of the samples classed as background (distance <= t from bg). */
bool tile_surface(const fc_img::big_vector<sample> &smp, const fc_img::big_vector<float> &d,
                  double t, int W, int H, background &bg)
{
    int tile = std::max(32, (int)std::lround(std::max(W, H) / 24.0));
    int gw = (W + tile - 1) / tile, gh = (H + tile - 1) / tile;
    int ch = bg.ch;
    /* the background samples' values by tile and channel, in one array: tile g's
     * channel k are vals[(at[g] * ch + k * nbg[g]) ...][nbg[g]] */
    const size_t ng = (size_t)gw * gh;
    std::vector<int> all(ng, 0);
    std::vector<size_t> nbg(ng, 0), at(ng + 1, 0);
    for (size_t i = 0; i < smp.size(); i++) {
        size_t g = (size_t)(smp[i].y / tile) * gw + smp[i].x / tile;
        all[g]++;
        if (d[i] <= t)
            nbg[g]++;
    }
    for (size_t g = 0; g < ng; g++)
        at[g + 1] = at[g] + nbg[g];
    fc_img::big_vector<float> vals(at[ng] * ch);
    std::vector<size_t> fill(ng, 0);
    for (size_t i = 0; i < smp.size(); i++) {
        if (!(d[i] <= t))
            continue;
        size_t g = (size_t)(smp[i].y / tile) * gw + smp[i].x / tile;
        for (int k = 0; k < ch; k++)
            vals[at[g] * ch + k * nbg[g] + fill[g]] = smp[i].v[k];
        fill[g]++;
    }
    std::vector<float> grid(ng * ch, 0.f);
    std::vector<char> valid(ng, 0);
    /* the tiles' medians in parallel (each tile its own slice of vals) */
    cv::parallel_for_(cv::Range(0, (int)ng), [&](const cv::Range &r) {
        for (int gi = r.start; gi < r.end; gi++) {
            const size_t g = (size_t)gi, n = nbg[g];
            if (n >= 8 && n >= (size_t)(0.3 * all[g])) {
                for (int k = 0; k < ch; k++) {
                    float *b = vals.data() + at[g] * ch + k * n;
                    grid[g * ch + k] = (float)median_of(b, b + n);
                }
                valid[g] = 1;
            }
        }
    });
    int nvalid = 0;
    for (size_t g = 0; g < ng; g++)
        nvalid += valid[g];
    if (nvalid == 0)
        return false;
    /* fill tiles without enough background from their neighbours */
    for (int pass = 0; pass < gw + gh && nvalid < gw * gh; pass++) {
        std::vector<char> nv = valid;
        for (int gy = 0; gy < gh; gy++)
            for (int gx = 0; gx < gw; gx++) {
                size_t g = (size_t)gy * gw + gx;
                if (valid[g])
                    continue;
                double acc[3] = {0, 0, 0};
                int n = 0;
                for (int dy = -1; dy <= 1; dy++)
                    for (int dx = -1; dx <= 1; dx++) {
                        int ax = gx + dx, ay = gy + dy;
                        if (ax < 0 || ay < 0 || ax >= gw || ay >= gh)
                            continue;
                        size_t a = (size_t)ay * gw + ax;
                        if (!valid[a])
                            continue;
                        for (int k = 0; k < ch; k++)
                            acc[k] += grid[a * ch + k];
                        n++;
                    }
                if (n) {
                    for (int k = 0; k < ch; k++)
                        grid[g * ch + k] = (float)(acc[k] / n);
                    nv[g] = 1;
                    nvalid++;
                }
            }
        valid.swap(nv);
    }
    /* 3x3 median of the grid, per channel, against outlier tiles */
    std::vector<float> sm = grid;
    for (int gy = 0; gy < gh; gy++)
        for (int gx = 0; gx < gw; gx++)
            for (int k = 0; k < ch; k++) {
                std::vector<float> nb;
                for (int dy = -1; dy <= 1; dy++)
                    for (int dx = -1; dx <= 1; dx++) {
                        int ax = gx + dx, ay = gy + dy;
                        if (ax >= 0 && ay >= 0 && ax < gw && ay < gh)
                            nb.push_back(grid[((size_t)ay * gw + ax) * ch + k]);
                    }
                sm[((size_t)gy * gw + gx) * ch + k] = (float)median_of(nb);
            }
    bg.tile = tile;
    bg.gw = gw;
    bg.gh = gh;
    bg.grid.swap(sm);
    return true;
}

/* The thresholded mask: distance from the background > t (full resolution). */
template <typename T>
void make_mask(const cv::Mat &img, const background &bg, double t, double scale, cv::Mat &mask)
{
    const int ch = img.channels();
    const double t2 = t * t;
    std::vector<float> lut, lut01;
    if (!bg.surface && sizeof(T) == 1) {
        lut.resize(256 * 3);
        for (int k = 0; k < ch; k++)
            for (int v = 0; v < 256; v++) {
                double d = v * scale - bg.c[k];
                lut[(size_t)k * 256 + v] = (float)(d * d);
            }
        if (ch == 3) {
            lut01.resize(256 * 256);
            for (int a = 0; a < 256; a++)
                for (int b = 0; b < 256; b++)
                    lut01[(size_t)a << 8 | (size_t)b] = lut[(size_t)a] + lut[256 + (size_t)b];
        }
    }
    cv::parallel_for_(cv::Range(0, img.rows), [&](const cv::Range &r) {
        std::vector<double> brow((size_t)img.cols * ch);
        for (int y = r.start; y < r.end; y++) {
            const T *row = img.ptr<T>(y);
            unsigned char *m = mask.ptr<unsigned char>(y);
            if (bg.surface) {
                for (int x = 0; x < img.cols; x++) {
                    double b[3];
                    bg.at(x + 0.5, y + 0.5, b);
                    for (int k = 0; k < ch; k++)
                        brow[(size_t)x * ch + k] = b[k];
                }
            }
            if (!lut.empty()) {
                /* constant background, 8 bit: squared differences from a table, the first
                 * two channels' sum from a table of pairs (the same float additions) */
                const float *L = lut.data(), *L01 = lut01.data();
                const float t2f = (float)t2;
                if (ch == 1)
                    for (int x = 0; x < img.cols; x++)
                        m[x] = L[row[x]] > t2f ? 255 : 0;
                else
                    for (int x = 0; x < img.cols; x++) {
                        const T *v = row + (size_t)x * 3;
                        m[x] = L01[(size_t)v[0] << 8 | v[1]] + L[512 + v[2]] > t2f ? 255 : 0;
                    }
                continue;
            }
            for (int x = 0; x < img.cols; x++) {
                double q = 0;
                for (int k = 0; k < ch; k++) {
                    double b = bg.surface ? brow[(size_t)x * ch + k] : bg.c[k];
                    double v = row[(size_t)x * ch + k] * scale - b;
                    q += v * v;
                }
                m[x] = q > t2 ? 255 : 0;
            }
        }
    });
}

/* ---- geometry ---- */
double hull_perimeter(const std::vector<cv::Point2f> &h)
{
    double p = 0;
    for (size_t i = 0; i < h.size(); i++) {
        const cv::Point2f &a = h[i], &b = h[(i + 1) % h.size()];
        p += std::hypot((double)b.x - a.x, (double)b.y - a.y);
    }
    return p;
}

double hull_area(const std::vector<cv::Point2f> &h)
{
    double s = 0;
    for (size_t i = 0; i < h.size(); i++) {
        const cv::Point2f &a = h[i], &b = h[(i + 1) % h.size()];
        s += (double)a.x * b.y - (double)b.x * a.y;
    }
    return std::fabs(s) / 2;
}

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

/* The perimeter of the polygon through the points extreme in the 8 directions of the
 * compass (each maximises x, x + y, y, ...), taken in turn: they lie on the points' convex
 * hull in this order, so the polygon is convex, inside the hull, and its perimeter at most
 * the hull's. */
double inscribed_perimeter(const std::vector<cv::Point2f> &pts)
{
    /* the directions (1, 0), (1, 1), (0, 1), (-1, 1) and their opposites: the
     * projections on an opposite are the negatives, exactly */
    size_t best[8] = {0};
    double bv[8];
    for (int k = 0; k < 8; k++)
        bv[k] = -INFINITY;
    for (size_t i = 0; i < pts.size(); i++) {
        const double x = pts[i].x, y = pts[i].y;
        const double v[4] = {x, x + y, y, -x + y};
        for (int k = 0; k < 4; k++) {
            if (v[k] > bv[k]) {
                bv[k] = v[k];
                best[k] = i;
            }
            if (-v[k] > bv[k + 4]) {
                bv[k + 4] = -v[k];
                best[k + 4] = i;
            }
        }
    }
    double p = 0;
    for (int k = 0; k < 8; k++) {
        const cv::Point2f &a = pts[best[k]], &b = pts[best[(k + 1) % 8]];
        p += std::hypot((double)b.x - a.x, (double)b.y - a.y);
    }
    return p;
}

/* A particle's coverage image, for testing a model of its outline: pixel (x, y) of the
 * w x h arrays covers [ox + x, ox + x + 1] x [oy + y, oy + y + 1] in the image frame;
 * only pixels of weight > 0 belong to the particle. */
struct cov_view {
    const float *cov, *wgt;
    int w, h;
    double ox, oy;
};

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
 * constructor zeroed 512 bytes per call (2 % of the run time, perf by source line). */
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

corner_fit fit_corner(const cov_view &v, cv::Point2d pa, cv::Point2d da, cv::Point2d pb,
                      cv::Point2d db, const std::vector<cv::Point2d> &chain, cv::Point2d X,
                      cv::Point2d g, double noise, cv::Point2d &xa, cv::Point2d &xb)
{
    /* a chain of one vertex has no sides: its rounding is the sharp model itself, which
     * then does not fit better than it, and there is nothing to cut (two thirds of the
     * candidates of the 24 Mpx bench) */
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
    /* the box's pixels, each clipped by the two edge lines once */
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
    /* squared residuals of the model: the two edge lines and hps[0..nh) */
    auto sse_n = [&](const half_plane *hps, size_t nh) {
        double e = 0;
        for (size_t k = 0; k < base.size(); k++) {
            const double m = (nh ? base[k].area_with(hps, nh) : base[k].area()) - cov[k];
            e += m * m;
        }
        return e;
    };
    const double e_round = sse_n(round.data(), round.size()), e_sharp = sse_n(nullptr, 0);
    if (e_sharp < e_round)
        return SHARP;
    /* the truncation: outward normal at angle phi, offset rho (n . q <= rho inside);
     * started on the chord of the chain through its outermost vertex */
    /* the rounding already fits the pixels as well as noise lets any outline: the sum of
     * squares expected of the true one is the number of pixels times noise^2 */
    const size_t npx = base.size(); /* the box's pixels of the particle */
    if (e_round < (npx + 4) * noise * noise)
        return ROUND;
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
    auto with_cut = [&](double f, double r) {
        const half_plane t = {-std::cos(f), -std::sin(f), r};
        return sse_n(&t, 1);
    };
    double e_cut = with_cut(phi, rho);
    /* a parabola through three values of one parameter, the other held, in turn: rho,
     * phi, rho (the sum of squares is smooth in both) */
    for (int k = 0; k < 3; k++) {
        const bool f = k == 1;
        const double h = f ? 0.15 : 0.3, xs = f ? phi : rho;
        const double em = f ? with_cut(xs - h, rho) : with_cut(phi, xs - h),
                     ep = f ? with_cut(xs + h, rho) : with_cut(phi, xs + h);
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
                const double ev = f ? with_cut(xv, rho) : with_cut(phi, xv);
                if (ev < eb) {
                    best = xv;
                    eb = ev;
                }
            }
        }
        (f ? phi : rho) = best;
        e_cut = eb;
    }
    if (!(e_cut + 4 * noise * noise < e_round))
        return ROUND;
    /* the cut's ends on the two lines, each within the box */
    const cv::Point2d nc(std::cos(phi), std::sin(phi));
    auto meet = [&](cv::Point2d p, cv::Point2d d, cv::Point2d &out) {
        const double den = nc.dot(d);
        if (std::fabs(den) < 1e-6)
            return false;
        out = p + d * ((rho - nc.dot(p)) / den);
        return out.x >= v.ox + xa0 && out.x <= v.ox + xb0 + 1 && out.y >= v.oy + ya0 &&
               out.y <= v.oy + yb0 + 1;
    };
    if (!meet(pa, da, xa) || !meet(pb, db, xb))
        return ROUND;
    return TRUNCATED;
}

/* The shortest straight run of the hull that sharpen_corners tries when it can check
 * corners against the pixels, in px. */
const double RUN_MIN = 2.5;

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
    auto P = [&](size_t i) { return cv::Point2d(h[i % n]); };
    /* start at the vertex with the largest turn */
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
    struct run {
        size_t s, e; /* vertex indices (e may exceed n: take mod n) */
        double len;
        bool straight;
        bool bent; /* straight but the end of a long side bent by the rounding (below) */
        cv::Point2d p, d;
    };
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
                ok = std::fabs(v.x * ab.y - v.y * ab.x) / L <= TOL;
            }
            if (!ok)
                break;
            e++;
        }
        run r{s0, e, cv::norm(P(e) - P(s0)), false, false, {}, {}};
        runs.push_back(r);
        s0 = e;
    }
    /* The points come in about raster order. The running maximum of their y from the
     * front and the running minimum from the back bound the stretch of them that can lie
     * in a run's rows: before it every y is below the rows, after it every y above. Only
     * that stretch is scanned, in the same order as the whole (the 24 Mpx bench: the
     * scans were a third of this function's time). */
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
        if (r.len < LMIN)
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
        if (sel.size() < NMIN)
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
        if (std::sqrt(ss / (double)sel.size()) > RMS || fd.dot(d) < 0.995)
            continue;
        r.straight = true;
        r.p = m;
        r.d = fd;
        nstraight++;
    }
    /* A short straight run next to a long one (3 times as long) and within 10 degrees of
     * it may be the long side's end bent by the corner's rounding rather than a side of
     * its own: a run of a few px that takes in the rounding, about 0.5 px deep, turns by
     * 6-10 degrees. As a side it put the corner on its tilted line, or left no chain to
     * check (test_image's square 4 on 5 of 12 draws of its noise: a side split into runs
     * of 5.2 and 29.0 px, 5 degrees apart, the corner lost). Such a run is marked bent:
     * the corner beyond it is tried across it first, then, if the pixels keep the
     * rounding there, with it as a side (below). */
    if (verify && runs.size() >= 3) {
        const double COS_BENT = std::cos(10.0 * PI / 180);
        const size_t nr0 = runs.size();
        std::vector<char> bent(nr0, 0);
        for (size_t i = 0; i < nr0; i++) {
            const run &r = runs[i];
            if (!r.straight || r.len > CMAX)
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
    }
    if (nstraight < 2)
        return h;
    std::vector<char> drop(n, 0);
    std::vector<std::pair<size_t, cv::Point2f>> insert; /* (before vertex index, point) */
    std::vector<cv::Point2d> verts;                     /* a candidate's chain */
    cv::Point2d g(0, 0);                                /* a point inside: the centroid */
    for (size_t v = 0; v < n; v++)
        g += P(v);
    g *= 1.0 / (double)n;
    const size_t nr = runs.size();
    /* The candidate corner between straight runs ra and rb, the hull vertices from the end
     * of ra to the start of rb its chain: returns whether it changed the outline. */
    auto try_corner = [&](const run &ra, const run &rb, double dmax) {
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
        if (verify) {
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
    };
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
            if (chain <= CMAX)
                try_corner(runs[k], runs[j], DMAX);
            continue;
        }
        /* across the bent ends first: the chain's chord is longer then, and a sharp
         * corner's tip lies farther from it (0.8 times the chord at 63 degrees), so up to
         * the chord's length, the pixels to judge */
        if (chain <= CMAX &&
            try_corner(runs[k], runs[j], std::max(DMAX, cv::norm(P(runs[j].s) - P(runs[k].e)))))
            continue;
        /* where the pixels keep the rounding, the bent ends may be short sides after all:
         * the corners with them as sides, as without this rule */
        seq.push_back(j);
        for (size_t q = 0; q + 1 < seq.size(); q++)
            if (gap[q] <= CMAX)
                try_corner(runs[seq[q]], runs[seq[q + 1]], DMAX);
    }
    if (insert.empty())
        return h;
    std::vector<cv::Point2f> out;
    for (size_t v = 0; v < n; v++) {
        for (const auto &q : insert)
            if (q.first == v)
                out.push_back(q.second);
        if (!drop[v])
            out.push_back(h[v]);
    }
    std::vector<cv::Point2f> hh;
    cv::convexHull(out, hh, false, true);
    restored = true;
    return hh;
}

/* The boundary points of a curved edge lie inside it, by about beta times its curvature
 * k: a pixel's coverage is inverted as if the edge were straight, and the arc inside the
 * pixel covers less than its tangent line would (by the sliver between them, second
 * order in the distance along the edge); and the hull's sides are chords across the
 * points. Both scale with k, so the hull's perimeter falls short by beta times the
 * integral of k^2 over the outline: smooth outlines under-read by 0.5-0.7 px^2 over
 * their area (ellipses: -1.3 % below 50 px^2, -0.07 % at 500-2000 px^2;
 * tools/curvature_fit.sh). Each vertex whose two sides are both shorter than 3 px is
 * moved outward along its bisector by beta k, k its turning angle over the mean of its
 * two sides: that adds about beta k^2 ds, the integral's share of the vertex, to the
 * perimeter. A curved outline's hull has sides of 1-2 px; a restored corner lies between
 * two straight sides, of RUN_MIN (sharpen_corners) and more, and is left as it is when
 * one of them reaches 3 px (with 2.5 px here, ellipses below 100 px^2 read 0.02-0.07 %
 * lower, polygons of 100-200 px^2 0.06 % lower: tools/curvature_fit.sh). Offsets are
 * taken from the hull as given; the result is made convex again. moved: the vertices
 * moved. */
std::vector<cv::Point2f> curvature_correct(const std::vector<cv::Point2f> &h, double beta,
                                           size_t &moved)
{
    const size_t n = h.size();
    moved = 0;
    if (n < 3)
        return h;
    const double LS = 3.0;
    std::vector<cv::Point2f> out(h);
    for (size_t i = 0; i < n; i++) {
        const cv::Point2d a = h[(i + n - 1) % n], b = h[i], c = h[(i + 1) % n];
        const cv::Point2d u = b - a, v = c - b;
        const double lu = std::sqrt(u.dot(u)), lv = std::sqrt(v.dot(v));
        if (!(lu > 1e-6 && lv > 1e-6) || std::max(lu, lv) >= LS)
            continue;
        const cv::Point2d uh = u * (1 / lu), vh = v * (1 / lv), o = uh - vh; /* outward */
        const double lo = std::sqrt(o.dot(o));
        if (!(lo > 1e-9))
            continue; /* no turn */
        const double phi = std::fabs(std::atan2(uh.x * vh.y - uh.y * vh.x, uh.dot(vh)));
        /* a mean side below 0.5 px counts as 0.5 px: between near-coincident vertices the
         * turning angle is ill-defined, and two vertices 1e-6 px apart would move a vertex
         * by 1e5 px (the 24 Mpx bench has one such vertex in its 5000 hulls, the scenes of
         * tools/accuracy.sh none) */
        const double k = phi / std::max(0.5 * (lu + lv), 0.5);
        const cv::Point2d q = b + o * (beta * k / lo);
        out[i] = cv::Point2f((float)q.x, (float)q.y);
        moved++;
    }
    if (!moved)
        return out;
    std::vector<cv::Point2f> hh;
    cv::convexHull(out, hh, false, true);
    return hh;
}

/* For an ellipse of the given aspect ratio (>= 1), the integral of its curvature squared
 * over its outline times its perimeter over 4 pi^2: 1 for a circle, 1.63 at 2, 2.97 at 3
 * (the hull's shortfall on a blurred edge goes with the integral, which a circle's
 * 4 pi^2 / P understates for elongated outlines). Midpoint rule on the smooth periodic
 * integrands, 96 points (it converges geometrically on them: 1024 points agreed to about
 * 1e-12 at aspect ratios 1 to 3, a one-off check); aspect ratios above 3 are taken as 3,
 * the most the correction was fitted on (an irregular elongated blob is not an ellipse). */
double ellipse_k2(double aspect)
{
    const double a = std::min(std::max(aspect, 1.0), 3.0);
    const int n = 96;
    double I = 0, P = 0;
    for (int i = 0; i < n; i++) {
        const double t = 2 * PI * (i + 0.5) / n, st = std::sin(t), ct = std::cos(t);
        const double q = a * a * st * st + ct * ct; /* semi-axes a and 1 */
        I += a * a / (q * q * std::sqrt(q));
        P += std::sqrt(q);
    }
    const double dt = 2 * PI / n;
    return I * dt * P * dt / (4 * PI * PI);
}

/* The convex polygon h with every side moved outward by d px (each vertex to where its two
 * sides' offset lines meet: d (n1 + n2) / (1 + n1 . n2), n1 and n2 their unit outward
 * normals); the perimeter grows by d times the sum over the vertices of 2 tan(turn / 2),
 * 2 pi d to second order in the turns. A vertex with a side shorter than 1e-9 px stays. */
std::vector<cv::Point2f> offset_hull(const std::vector<cv::Point2f> &h, double d)
{
    const size_t n = h.size();
    if (n < 3)
        return h;
    const double sgn = [&] { /* +1 for a counter-clockwise polygon in the y-down frame */
                             double a = 0;
                             for (size_t i = 0; i < n; i++)
                                 a += (double)h[i].x * h[(i + 1) % n].y -
                                      (double)h[(i + 1) % n].x * h[i].y;
                             return a >= 0 ? 1.0 : -1.0;
    }();
    std::vector<cv::Point2f> o(n);
    for (size_t i = 0; i < n; i++) {
        const cv::Point2d a = h[(i + n - 1) % n], b = h[i], c = h[(i + 1) % n];
        cv::Point2d e1 = b - a, e2 = c - b;
        const double l1 = std::sqrt(e1.dot(e1)), l2 = std::sqrt(e2.dot(e2));
        o[i] = h[i];
        if (!(l1 > 1e-9 && l2 > 1e-9))
            continue;
        e1 *= 1 / l1;
        e2 *= 1 / l2;
        /* outward: to the right of the direction of travel for sgn > 0 */
        const cv::Point2d n1(sgn * e1.y, -sgn * e1.x), n2(sgn * e2.y, -sgn * e2.x);
        const double den = 1 + n1.dot(n2);
        if (!(den > 1e-6))
            continue;
        const cv::Point2d m = (n1 + n2) * (d / den);
        o[i] = cv::Point2f((float)(b.x + m.x), (float)(b.y + m.y));
    }
    return o;
}

/* On a blurred outline the pixels the particle's own colour is taken from (those at
 * least thr inside the mask) are themselves blurred: a pixel at depth z inside the edge
 * holds the fraction Phi(z / s) of that colour, s^2 = sigma^2 + 1/12 (the blur and the
 * pixel's box), so the measured colour lies short of it by the mean of Phi over those
 * pixels, m, the contrast D with it, and every coverage (I - B) . u / D reads 1 / m too
 * high. Returns m, the depth z of each pixel centre taken in the convex hull h: the least
 * of its signed distances to the sides' lines (inward positive), which inside a convex
 * polygon is the distance to its boundary, every line lying at least that far. The
 * pixels are those of the w x h frame at (ox, oy) with din[i] >= thr (own[i] != 0 where
 * all_own), as measure_part takes the colour from, din the chamfer distance inside the
 * mask, own the mask. Where 0.94 din - 1 - 2.5 s exceeds ZMAX s, Phi is 1 to within 3e-7
 * and the sides are not scanned (the chamfer distance is within 5 % of the Euclidean, the
 * mask's edge within 1 px of its pixels' centres, and the 0.5 level within 2.5 s inside
 * it); for the others, only the sides whose rows come within ZMAX s of the pixel's: a
 * nearer side's segment, hence its rows, would lie within that distance. */
double blurred_interior(const std::vector<cv::Point2f> &h, double s, const unsigned char *own,
                        const float *din, float thr, bool all_own, int w, int hh, double ox,
                        double oy)
{
    const double ZMAX = 5.0;
    const size_t n = h.size();
    if (n < 3 || !(s > 0))
        return 1.0;
    double a2 = 0;
    for (size_t i = 0; i < n; i++)
        a2 += (double)h[i].x * h[(i + 1) % n].y - (double)h[(i + 1) % n].x * h[i].y;
    const double sg = a2 >= 0 ? 1.0 : -1.0;
    struct side {
        double ax, ay, ex, ey, y0, y1;
    };
    thread_local std::vector<side> sides;
    sides.clear();
    for (size_t i = 0; i < n; i++) {
        const cv::Point2d a = h[i], b = h[(i + 1) % n];
        const double ex = b.x - a.x, ey = b.y - a.y, L = std::sqrt(ex * ex + ey * ey);
        if (L > 1e-9)
            sides.push_back({a.x, a.y, ex / L, ey / L, std::min(a.y, b.y), std::max(a.y, b.y)});
    }
    const double R = ZMAX * s, is = 1 / s, slack = 1 + 2.5 * s;
    thread_local std::vector<const side *> near;
    double sum = 0;
    size_t cnt = 0;
    for (int y = 0; y < hh; y++) {
        const double py = oy + y + 0.5;
        near.clear();
        for (const side &q : sides)
            if (q.y0 - R <= py && py <= q.y1 + R)
                near.push_back(&q);
        for (int x = 0; x < w; x++) {
            const size_t i = (size_t)y * w + x;
            if (!(all_own ? own[i] != 0 : din[i] >= thr))
                continue;
            cnt++;
            if (0.94 * din[i] - slack > R) {
                sum += 1;
                continue;
            }
            const double px = ox + x + 0.5;
            double z = R;
            for (const side *q : near)
                z = std::min(z, sg * (q->ex * (py - q->ay) - q->ey * (px - q->ax)));
            sum += z < R ? fc_img::phi_table(z * is) : 1.0; /* as above: 1 within 3e-7 */
        }
    }
    return cnt ? sum / (double)cnt : 1.0;
}

/* Largest and smallest caliper width of a convex polygon (rotating calipers). */
void feret(const std::vector<cv::Point2f> &h, double &fmax, double &fmin)
{
    size_t n = h.size();
    fmax = 0;
    fmin = 0;
    if (n < 2)
        return;
    if (n == 2) {
        fmax = std::hypot(h[1].x - h[0].x, h[1].y - h[0].y);
        return;
    }
    auto cr = [&](size_t i, size_t j) {
        const cv::Point2f &a = h[i % n], &b = h[(i + 1) % n], &c = h[j % n];
        return std::fabs(((double)b.x - a.x) * ((double)c.y - a.y) -
                         ((double)b.y - a.y) * ((double)c.x - a.x));
    };
    fmin = INFINITY;
    size_t j = 1;
    for (size_t i = 0; i < n; i++) {
        size_t guard = 0;
        while (cr(i, j + 1) > cr(i, j) && guard++ < n)
            j++;
        const cv::Point2f &a = h[i], &b = h[(i + 1) % n], &c = h[j % n];
        double e = std::hypot((double)b.x - a.x, (double)b.y - a.y);
        if (e > 0)
            fmin = std::min(fmin, cr(i, j) / e);
        fmax = std::max(fmax, std::hypot((double)c.x - a.x, (double)c.y - a.y));
        fmax = std::max(fmax, std::hypot((double)c.x - b.x, (double)c.y - b.y));
    }
    if (!std::isfinite(fmin))
        fmin = 0;
}

/* ---- outlines ---- */

/* The 0.5 level of g (h x w values at pixel centres, 0 beyond the grid) by marching
 * squares over the cells between pixel centres: on each cell edge whose ends lie on
 * either side of 0.5 the crossing is interpolated linearly; a cell with four crossings
 * (a saddle) joins its inside corners when the mean of its four values is >= 0.5. Every
 * segment runs from the crossing where a clockwise walk round its cell leaves the inside
 * to the one where it re-enters, so each crossing starts one segment and ends one, and
 * the segments link into closed, simple loops. Returns the loop of largest area (the
 * outer boundary of the largest part), in grid coordinates of pixel centres. */
std::vector<cv::Point2f> iso_outline(const cv::Mat &g)
{
    const int w = g.cols, h = g.rows, stride = w + 2;
    auto val = [&](int x, int y) -> float {
        return x < 0 || y < 0 || x >= w || y >= h ? 0.f : g.at<float>(y, x);
    };
    /* edge ids: 2 (corner index) for the edge to the right of a corner, + 1 below it */
    auto corner = [&](int x, int y) { return 2 * ((size_t)(y + 1) * stride + (size_t)(x + 1)); };
    const size_t nedges = 2 * (size_t)stride * (size_t)(h + 2);
    std::vector<long> next(nedges, -1);
    std::vector<cv::Point2f> at(nedges);
    for (int y = -1; y < h; y++)
        for (int x = -1; x < w; x++) {
            const int cx[4] = {x, x + 1, x + 1, x}, cy[4] = {y, y, y + 1, y + 1};
            float v[4];
            bool in[4];
            int nin = 0;
            for (int k = 0; k < 4; k++) {
                v[k] = val(cx[k], cy[k]);
                in[k] = v[k] >= 0.5f;
                nin += in[k];
            }
            if (nin == 0 || nin == 4)
                continue;
            /* cell edge k joins corner k to corner k + 1 (clockwise on the screen) */
            const size_t id[4] = {corner(x, y), corner(x + 1, y) + 1, corner(x, y + 1),
                                  corner(x, y) + 1};
            int ce[4], nc = 0, first_out = -1;
            for (int k = 0; k < 4; k++)
                if (in[k] != in[(k + 1) % 4]) {
                    if (in[k] && first_out < 0)
                        first_out = nc;
                    ce[nc++] = k;
                }
            auto cross = [&](int k) {
                int k2 = (k + 1) % 4;
                /* kept off the corners, so that no two crossings coincide */
                double t = (0.5 - v[k]) / ((double)v[k2] - v[k]);
                t = std::min(std::max(t, 1e-4), 1 - 1e-4);
                return cv::Point2f((float)(cx[k] + t * (cx[k2] - cx[k])),
                                   (float)(cy[k] + t * (cy[k2] - cy[k])));
            };
            auto link = [&](int a, int b) {
                next[id[ce[a]]] = (long)id[ce[b]];
                at[id[ce[a]]] = cross(ce[a]);
            };
            int a = first_out;
            if (nc == 2) {
                link(a, (a + 1) % 2);
            } else { /* nc == 4: crossings alternate leaving / entering */
                bool joined = (v[0] + v[1] + v[2] + v[3]) / 4 >= 0.5f;
                if (joined) {
                    link(a, (a + 1) % 4);
                    link((a + 2) % 4, (a + 3) % 4);
                } else {
                    link(a, (a + 3) % 4);
                    link((a + 2) % 4, (a + 1) % 4);
                }
            }
        }
    std::vector<char> seen(nedges, 0);
    std::vector<cv::Point2f> best, loop;
    double best_area = 0;
    for (size_t e = 0; e < nedges; e++) {
        if (next[e] < 0 || seen[e])
            continue;
        loop.clear();
        size_t f = e;
        bool closed = false;
        while (!seen[f]) {
            seen[f] = 1;
            loop.push_back(at[f]);
            if (next[f] < 0)
                break;
            f = (size_t)next[f];
            if (f == e) {
                closed = true;
                break;
            }
        }
        if (!closed || loop.size() < 3)
            continue;
        double area = hull_area(loop); /* the shoelace formula, for any simple polygon */
        if (area > best_area) {
            best_area = area;
            best.swap(loop);
        }
    }
    return best;
}

/* The outline kept for a particle: the loop simplified by Douglas-Peucker to within
 * 0.05 px where the result stays simple (checked as the simulator checks outlines),
 * else the loop itself; in image coordinates (x0 y0 x1 y1 ...); empty if neither is a
 * valid outline. */
std::vector<double> keep_outline(const std::vector<cv::Point2f> &loop, cv::Point2f origin)
{
    std::vector<double> xy;
    if (loop.size() < 3)
        return xy;
    std::vector<cv::Point2f> simple;
    cv::approxPolyDP(loop, simple, 0.05, true);
    for (int attempt = 0; attempt < 2; attempt++) {
        const std::vector<cv::Point2f> &q = attempt == 0 ? simple : loop;
        if (q.size() < 3)
            continue;
        xy.resize(2 * q.size());
        for (size_t i = 0; i < q.size(); i++) {
            xy[2 * i] = (double)q[i].x + origin.x;
            xy[2 * i + 1] = (double)q[i].y + origin.y;
        }
        fc_shape *s = nullptr;
        fc_error e;
        if (fc_shape_outline(q.size(), xy.data(), 0, &s, &e) == FC_OK) {
            fc_shape_free(s);
            return xy;
        }
    }
    xy.clear();
    return xy;
}

/* ---- blobs ---- */
struct part {
    cv::Rect box;  /* of mask, image coordinates */
    cv::Mat mask;  /* box-sized, 255 inside */
    int blob = -1; /* index into blob cuts */
    bool split = false;
    bool border = false;
    int npx = 0;
};

/* Solidity of a mask's largest blob: its outline's area over its hull's (pixel-centre
 * polygons). */
double mask_solidity(const cv::Mat &m)
{
    std::vector<std::vector<cv::Point>> cs;
    cv::findContours(m, cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    double best = 0, sol = 1;
    for (const auto &c : cs) {
        const double a = cv::contourArea(c);
        if (a <= best)
            continue;
        std::vector<cv::Point> h;
        cv::convexHull(c, h);
        const double ah = cv::contourArea(h);
        best = a;
        sol = ah > 0 ? a / ah : 1;
    }
    return sol;
}

/* Splits a blob mask at pairs of deep concavities, recursively. outer, if not null, is the
 * mask's outer contour in the frame where the mask's origin is off (the caller's contour
 * of the whole image: what findContours would trace on the mask, shifted by off, checked
 * identical on every blob of the test scenes), saving its tracing at the top level; it
 * is used as it is, not copied (the hull and the defects' depths, from differences of
 * integer points, do not depend on the shift). area, if not negative, is the mask's
 * pixel count.
 * With check_parts (--split auto), where only one concavity is deep, a cut is also tried
 * from it to a shallow one (at least 1 px), if the cut is short (at most twice their
 * summed depth: a touching pair whose second neck is shallow), and kept only if every
 * part it leaves is nearly convex (solidity 0.9 and more), so that a crescent, one
 * non-convex particle with one deep concavity, is not cut into horns. */
void split_blob(const cv::Mat &m, cv::Point off, double dmin_abs, double dmin_rel, double min_area,
                bool check_parts, int depth, std::vector<cv::Mat> &masks,
                std::vector<cv::Point> &offs, std::vector<std::pair<cv::Point, cv::Point>> &cuts,
                const std::vector<cv::Point> *outer = nullptr, double area = -1)
{
    auto keep_whole = [&]() { /* the blob, not cut */
                              masks.push_back(m);
                              offs.push_back(off);
    };
    std::vector<std::vector<cv::Point>> cs;
    const std::vector<cv::Point> *cb = outer; /* the largest outer contour */
    cv::Point shift = off;
    if (!outer) {
        cv::findContours(m, cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
        size_t best = 0;
        for (size_t i = 1; i < cs.size(); i++)
            if (cs[i].size() > cs[best].size())
                best = i;
        cb = cs.empty() ? nullptr : &cs[best];
        shift = cv::Point(0, 0);
    }
    bool done = depth >= 5 || !cb || cb->size() < 12;
    std::vector<cv::Vec4i> defects;
    if (!done) {
        std::vector<int> hull;
        cv::convexHull(*cb, hull, false, false);
        if (hull.size() >= 3) {
            try {
                cv::convexityDefects(*cb, hull, defects);
            } catch (const cv::Exception &) {
                defects.clear();
            }
        }
    }
    if (area < 0)
        area = (double)cv::countNonZero(m);
    double dmin = std::max(dmin_abs, dmin_rel * std::sqrt(area / PI));
    std::vector<std::pair<double, cv::Point>> deep, shallow;
    for (const cv::Vec4i &d : defects) {
        if (d[3] / 256.0 >= dmin)
            deep.push_back({d[3] / 256.0, (*cb)[(size_t)d[2]] - shift});
        else if (check_parts && d[3] / 256.0 >= 1.0)
            shallow.push_back({d[3] / 256.0, (*cb)[(size_t)d[2]] - shift});
    }
    const bool one_deep = check_parts && deep.size() == 1 && !shallow.empty();
    if (done || (deep.size() < 2 && !one_deep)) {
        return keep_whole();
    }
    std::sort(deep.begin(), deep.end(),
              [](const auto &a, const auto &b) { return a.first > b.first; });
    if (deep.size() > 6)
        deep.resize(6);
    double bestq = INFINITY;
    cv::Point pa, pb;
    for (size_t i = 0; i < deep.size(); i++)
        for (size_t j = i + 1; j < deep.size(); j++) {
            double len = cv::norm(deep[i].second - deep[j].second);
            double q = len / (deep[i].first + deep[j].first);
            if (q < bestq) {
                bestq = q;
                pa = deep[i].second;
                pb = deep[j].second;
            }
        }
    if (one_deep) { /* the deep concavity and the shallow one with the shortest cut per depth */
        for (const auto &sh : shallow) {
            double len = cv::norm(deep[0].second - sh.second);
            double q = len / (deep[0].first + sh.first);
            if (q < bestq) {
                bestq = q;
                pa = deep[0].second;
                pb = sh.second;
            }
        }
        if (!(bestq <= 2.0)) {
            return keep_whole();
        }
    }
    cv::Mat cut = m.clone();
    cv::line(cut, pa, pb, cv::Scalar(0), 1, cv::LINE_4);
    cv::Mat lab, stats, cent;
    int n = cv::connectedComponentsWithStats(cut, lab, stats, cent, 8, CV_32S);
    std::vector<int> big;
    for (int l = 1; l < n; l++)
        if (stats.at<int>(l, cv::CC_STAT_AREA) >= min_area)
            big.push_back(l);
    if (big.size() < 2) {
        return keep_whole();
    }
    std::vector<cv::Mat> pms;
    std::vector<cv::Rect> prs;
    for (int l : big) {
        cv::Rect r(stats.at<int>(l, cv::CC_STAT_LEFT), stats.at<int>(l, cv::CC_STAT_TOP),
                   stats.at<int>(l, cv::CC_STAT_WIDTH), stats.at<int>(l, cv::CC_STAT_HEIGHT));
        pms.push_back(lab(r) == l);
        prs.push_back(r);
        if (one_deep && mask_solidity(pms.back()) < 0.9) {
            return keep_whole();
        }
    }
    cuts.push_back({pa + off, pb + off});
    for (size_t k = 0; k < pms.size(); k++)
        split_blob(pms[k], off + prs[k].tl(), dmin_abs, dmin_rel, min_area, check_parts, depth + 1,
                   masks, offs, cuts);
}

} // namespace

namespace fc_img
{

namespace
{

/* The three masks' planes side by side in one loop, each pass in two steps: the minimum
 * over the row already done (above in the forward pass, below in the backward one), a
 * loop without dependencies that the compiler vectorises, then the scan along the row,
 * whose chain of dependent minima is one addition and one minimum per pixel. The minima
 * are those of OpenCV's loops (it skips the backward minimum where a value is already at
 * most HV, where the minimum cannot lower it): the same integers. */
inline void rowmin(const int *up, int *t, int w, int HV, int DG)
{
    for (int x = 0; x < w; x++) {
        int m = up[x - 1] + DG, u = up[x] + HV, v = up[x + 1] + DG;
        m = m < u ? m : u;
        t[x] = m < v ? m : v;
    }
}

template <bool OTHER>
void chamfer3_run(const unsigned char *own, const unsigned char *other, size_t step, int w, int h,
                  float *out[3], int *temp)
{
    const int HV = cvRound(0.955f * (1 << 16)), DG = cvRound(1.3693f * (1 << 16));
    const int INF = INT_MAX >> 2;
    const float scale = 1.f / (1 << 16);
    const int tw = w + 2, th = h + 2;
    const size_t plane = (size_t)tw * th;
    int *T[3] = {temp, temp + plane, temp + 2 * plane};
    const int nk = 3;
    for (int k = 0; k < nk; k++) {
        if (!OTHER && k == 1)
            continue;
        for (int x = 0; x < tw; x++)
            T[k][x] = T[k][(size_t)(th - 1) * tw + x] = INF;
    }
    for (int y = 0; y < h; y++) {
        const unsigned char *o = own + (size_t)y * step;
        const unsigned char *q = OTHER ? other + (size_t)y * step : o;
        const size_t r = (size_t)(y + 1) * tw + 1;
        int *a = T[0] + r, *b = T[1] + r, *c = T[2] + r;
        for (int k = 0; k < nk; k++) {
            if (!OTHER && k == 1)
                continue;
            int *t = T[k] + r;
            t[-1] = t[w] = INF;
            rowmin(t - tw, t, w, HV, DG);
        }
        /* the left neighbours' values; OpenCV caps a forward value at INF (INT_MAX / 4),
         * which a mask without feature pixels shows */
        int la = INF, lb = INF, lc = INF;
        for (int x = 0; x < w; x++) {
            int u = la + HV;
            u = a[x] < u ? a[x] : u;
            la = o[x] ? 0 : (u < INF ? u : INF);
            a[x] = la;
            if (OTHER) {
                u = lb + HV;
                u = b[x] < u ? b[x] : u;
                lb = q[x] ? 0 : (u < INF ? u : INF);
                b[x] = lb;
            }
            u = lc + HV;
            u = c[x] < u ? c[x] : u;
            lc = o[x] ? (u < INF ? u : INF) : 0;
            c[x] = lc;
        }
    }
    int *B[3] = {temp + 3 * plane, temp + 3 * plane + w, temp + 3 * plane + 2 * (size_t)w};
    for (int y = h - 1; y >= 0; y--) {
        const size_t r = (size_t)(y + 1) * tw + 1;
        for (int k = 0; k < nk; k++)
            if (OTHER || k != 1)
                rowmin(T[k] + r + tw, B[k], w, HV, DG);
        int *a = T[0] + r, *b = T[1] + r, *c = T[2] + r;
        int ra = INF, rb = INF, rc = INF; /* the right neighbours' values */
        for (int x = w - 1; x >= 0; x--) {
            int m = a[x] < B[0][x] ? a[x] : B[0][x], u = ra + HV;
            ra = a[x] = m < u ? m : u;
            if (OTHER) {
                m = b[x] < B[1][x] ? b[x] : B[1][x];
                u = rb + HV;
                rb = b[x] = m < u ? m : u;
            }
            m = c[x] < B[2][x] ? c[x] : B[2][x];
            u = rc + HV;
            rc = c[x] = m < u ? m : u;
        }
        for (int k = 0; k < nk; k++) {
            if (!OTHER && k == 1)
                continue;
            const int *t = T[k] + r;
            float *d = out[k] + (size_t)y * w;
            for (int x = 0; x < w; x++)
                d[x] = (float)(t[x] * scale);
        }
    }
}

} // namespace

/* The standard normal distribution function Phi(t) for |t| < 5 from a table of Phi and
 * its derivative at steps of h = 1/64, by cubic Hermite interpolation, whose error is at
 * most h^4 / 384 times the largest fourth derivative of Phi (0.55, near t = 0.74): 8.6e-11
 * (test_kernels measures 8.5e-11 at t = 0.742 against 0.5 erfc(-t / sqrt 2) and checks
 * 2e-10). erfc and its exp took 6 % of the samples of `perf record build/feedcov measure
 * /tmp/fb/bigblur.jpg -o m.csv -q --threads 1` (tools/bench_measure.sh's blurred scene),
 * the table 0.9 %. */
double phi_table(double t)
{
    const int N = 64 * 10;
    struct table {
        double p[N + 1], d[N + 1];
        table()
        {
            for (int i = 0; i <= N; i++) {
                const double x = -5.0 + i / 64.0;
                p[i] = 0.5 * std::erfc(-x / std::sqrt(2.0));
                /* the derivative per step: exp(-x^2 / 2) / sqrt(2 pi) / 64 */
                d[i] = std::exp(-0.5 * x * x) * 0.3989422804014327 / 64.0;
            }
        }
    };
    static const table T;
    if (!(t > -5.0))
        return 0.5 * std::erfc(-t / std::sqrt(2.0));
    if (!(t < 5.0))
        return 0.5 * std::erfc(-t / std::sqrt(2.0));
    const double u = (t + 5.0) * 64.0;
    int i = (int)u;
    if (i >= N)
        i = N - 1;
    const double f = u - i, f2 = f * f, f3 = f2 * f;
    return (2 * f3 - 3 * f2 + 1) * T.p[i] + (f3 - 2 * f2 + f) * T.d[i] +
           (-2 * f3 + 3 * f2) * T.p[i + 1] + (f3 - f2) * T.d[i + 1];
}

/* OpenCV's 3x3 chamfer distance transform (distanceTransform(DIST_L2, DIST_MASK_3): the
 * weights 0.955 and 1.3693 in 16.16 fixed point, two passes, forward values capped at
 * INT_MAX / 4, the same arithmetic, so the same floats; tested against it in test_kernels
 * and fuzz_kernels) of up to three masks of one size at once, in the caller's buffers:
 * out[k][y * w + x] is the distance from pixel (x, y) to the nearest pixel of class k.
 * Class 0: own != 0; class 1: other != 0 (skipped if other is null); class 2: own == 0.
 * own and other are w x h bytes, rows `step` bytes apart; temp holds
 * 3 (w + 2) (h + 2) + 3 w ints. Fusing the three saves two thirds of the passes' overhead
 * and the allocations of cv::distanceTransform, which took a third of the per-particle
 * time. */
void chamfer3(const unsigned char *own, const unsigned char *other, size_t step, int w, int h,
              float *out[3], int *temp)
{
    if (other)
        chamfer3_run<true>(own, other, step, w, h, out, temp);
    else
        chamfer3_run<false>(own, other, step, w, h, out, temp);
}

namespace
{

struct span {
    int top, bottom; /* first and last row */
};

span rows_of(const std::vector<cv::Point> &c)
{
    span s{INT_MAX, INT_MIN};
    for (const cv::Point &q : c) {
        s.top = std::min(s.top, q.y);
        s.bottom = std::max(s.bottom, q.y);
    }
    return s;
}

/* findContours' order: by the first point (the blob's top-left pixel, where the raster
 * scan meets it), last found first. */
bool traced_before(const std::vector<cv::Point> &a, const std::vector<cv::Point> &b)
{
    return a[0].y > b[0].y || (a[0].y == b[0].y && a[0].x > b[0].x);
}

} // namespace

void outer_contours(const cv::Mat &mask, std::vector<std::vector<cv::Point>> &cs, int bands,
                    double min_pixels, int band_rows)
{
    const int H = mask.rows;
    const int nb = std::max(1, std::min(bands, H / std::max(band_rows, 1)));
    cs.clear();
    if (nb < 2 || (double)mask.total() < min_pixels) {
        cv::findContours(mask, cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
        return;
    }
    std::vector<int> cut((size_t)nb + 1);
    for (int b = 0; b <= nb; b++)
        cut[(size_t)b] = (int)((long long)H * b / nb);
    std::vector<std::vector<std::vector<cv::Point>>> band((size_t)nb);
    cv::parallel_for_(cv::Range(0, nb), [&](const cv::Range &r) {
        for (int b = r.start; b < r.end; b++)
            cv::findContours(mask.rowRange(cut[(size_t)b], cut[(size_t)b + 1]), band[(size_t)b],
                             cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE,
                             cv::Point(0, cut[(size_t)b]));
    });
    /* the pieces that touch a cut, and for each cut k (between bands k - 1 and k) the rows
     * they span: the core, where blobs are traced again across the cut */
    std::vector<span> core((size_t)nb + 1, span{INT_MAX, INT_MIN});
    std::vector<std::vector<char>> touches((size_t)nb);
    bool simple = true;
    for (int b = 0; b < nb; b++) {
        touches[(size_t)b].assign(band[(size_t)b].size(), 0);
        for (size_t i = 0; i < band[(size_t)b].size(); i++) {
            span s = rows_of(band[(size_t)b][i]);
            bool up = b > 0 && s.top == cut[(size_t)b],
                 down = b + 1 < nb && s.bottom == cut[(size_t)b + 1] - 1;
            if (up && down)
                simple = false; /* a blob taller than a band: not handled here */
            for (int k : {up ? b : -1, down ? b + 1 : -1})
                if (k > 0) {
                    core[(size_t)k].top = std::min(core[(size_t)k].top, s.top);
                    core[(size_t)k].bottom = std::max(core[(size_t)k].bottom, s.bottom);
                }
            touches[(size_t)b][i] = up || down;
        }
    }
    for (int k = 1; k + 1 < nb; k++)
        if (core[(size_t)k].top <= core[(size_t)k].bottom &&
            core[(size_t)k + 1].top <= core[(size_t)k + 1].bottom &&
            core[(size_t)k].bottom + 1 >= core[(size_t)k + 1].top)
            simple = false; /* two cores meet */
    if (!simple) {
        cv::findContours(mask, cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
        return;
    }
    /* each core traced again, one row more on either side, the whole width: its blobs
     * that lie in the core are whole there, and nested as in the whole image (a blob cut
     * by the core's edge can only open holes, never close one) */
    std::vector<std::vector<std::vector<cv::Point>>> again((size_t)nb + 1);
    cv::parallel_for_(cv::Range(1, nb), [&](const cv::Range &rk) {
        for (int k = rk.start; k < rk.end; k++) {
            const span &c = core[(size_t)k];
            if (c.top > c.bottom)
                continue;
            int a = std::max(0, c.top - 1), e = std::min(H, c.bottom + 2);
            cv::findContours(mask.rowRange(a, e), again[(size_t)k], cv::RETR_EXTERNAL,
                             cv::CHAIN_APPROX_NONE, cv::Point(0, a));
        }
    });
    auto in_core = [&](const span &s) {
        for (int k = 1; k < nb; k++)
            if (s.top >= core[(size_t)k].top && s.bottom <= core[(size_t)k].bottom)
                return k;
        return 0;
    };
    /* the blobs on the two rows at a cut (across it or only touching it), from the
     * cores' tracing */
    for (int k = 1; k < nb; k++)
        for (auto &c : again[(size_t)k]) {
            span s = rows_of(c);
            if (s.top <= cut[(size_t)k] && s.bottom >= cut[(size_t)k] - 1 && in_core(s) == k)
                cs.push_back(std::move(c));
        }
    /* the bands' other blobs; one that lies in a core is kept only if the core's tracing
     * found it too (else it sits in a hole of a blob across the cut) */
    for (int b = 0; b < nb; b++)
        for (size_t i = 0; i < band[(size_t)b].size(); i++) {
            if (touches[(size_t)b][i])
                continue;
            auto &c = band[(size_t)b][i];
            int k = in_core(rows_of(c));
            if (k) {
                bool seen = false;
                for (const auto &d : again[(size_t)k])
                    if (!d.empty() && d[0] == c[0]) {
                        seen = true;
                        break;
                    }
                if (!seen)
                    continue;
            }
            cs.push_back(std::move(c));
        }
    std::sort(cs.begin(), cs.end(), traced_before);
}

} // namespace fc_img

namespace
{

/* One thread's work buffers for measure_part, kept from particle to particle (a
 * particle's ROI is a few thousand pixels: allocating a dozen of them each time was a
 * tenth of the per-particle time); a buffer grown past 16 MB for one large particle is
 * given back after it. */
struct scratch {
    std::vector<unsigned char> own, others;
    std::vector<float> dOwn, dOth, dIn, wgt, cov, covA, fbuf;
    std::vector<int> temp;
    std::vector<cv::Point2f> pts, half, nrm, kept;
    std::vector<float> cval;
    std::vector<int> pix, at;
    template <typename T> static T *sized(std::vector<T> &v, size_t n)
    {
        if (v.size() < n)
            v.resize(n);
        return v.data();
    }
    void trim()
    {
        const size_t big = (size_t)16 << 20;
        auto drop = [&](auto &v) {
            if (v.capacity() * sizeof(v[0]) > big)
                std::vector<typename std::decay_t<decltype(v)>::value_type>().swap(v);
        };
        drop(own);
        drop(others);
        drop(dOwn);
        drop(dOth);
        drop(dIn);
        drop(wgt);
        drop(cov);
        drop(covA);
        drop(fbuf);
        drop(temp);
        drop(pts);
        drop(half);
        drop(nrm);
        drop(kept);
        drop(cval);
        drop(pix);
        drop(at);
    }
};

struct measure_ctx {
    const cv::Mat *img;
    const cv::Mat *mask;
    const background *bg;
    double scale;
    double threshold;
    double noise; /* the background's noise per channel (fc_image_report.noise) */
    fc_image_switch edge_select;
    int luma; /* locate colour edges in the luma's coverage (fc_image_options.luma_edges) */
    int ring;
    int subpixel;
    int curvature;
    const std::vector<std::vector<std::pair<cv::Point, cv::Point>>> *blob_cuts;
};

/* Keeps the boundary points of the pixels that an edge crosses well inside: those whose
 * coverage lies in (0.1, 0.9). Choosing them by their own coverage would bias them: noise
 * that lifts a pixel just outside the edge above 0.1 also moves its point outward, and
 * the hull takes the outermost points (the hull perimeter of tools/accuracy.sh's 3 %
 * noise scene read +0.115 % so, -0.033 % with this choice; ellipses alone +0.30 %).
 * So the coverage a pixel is tested by is predicted from its neighbours instead, which
 * its own noise does not move: the mean depth of the edge
 * below its centre, from the points of the pixels within 2 px (coverage in (0.1, 0.9),
 * normals within 37 degrees), put through edge_coverage. A pixel with fewer than two
 * such neighbours is tested by its own coverage. On entry pts holds the candidates and
 * S.nrm, S.cval, S.pix their normals, coverages and pixels (index y * w + x in the
 * w x h region at origin). */
void select_points(scratch &S, int w, int h, cv::Point origin, std::vector<cv::Point2f> &pts)
{
    const size_t n = pts.size();
    int *idx = scratch::sized(S.at, (size_t)w * h);
    std::fill(idx, idx + (size_t)w * h, -1);
    for (size_t i = 0; i < n; i++)
        idx[S.pix[i]] = (int)i;
    S.kept.clear();
    for (size_t i = 0; i < n; i++) {
        const int xi = S.pix[i] % w, yi = S.pix[i] / w;
        const cv::Point2f nv = S.nrm[i];
        const double cx = origin.x + xi + 0.5, cy = origin.y + yi + 0.5; /* image frame */
        double sum = 0;
        int cnt = 0;
        for (int yy = std::max(yi - 2, 0); yy <= std::min(yi + 2, h - 1); yy++)
            for (int xx = std::max(xi - 2, 0); xx <= std::min(xi + 2, w - 1); xx++) {
                const int j = idx[yy * w + xx];
                if (j < 0 || (size_t)j == i || !(S.cval[j] > 0.1f && S.cval[j] < 0.9f))
                    continue;
                const cv::Point2f nj = S.nrm[j];
                const double dot = (double)nv.x * nj.x + (double)nv.y * nj.y;
                if (dot < 0.8)
                    continue;
                /* along the bisector m of the two normals, the point's offset from the
                 * centre is the edge's depth below the centre times cos(angle / 2) = m.n,
                 * on a circular arc to second order (the offset along n alone falls short
                 * by t^2 / 2R at a tangential distance t) */
                const double mx = nv.x + nj.x, my = nv.y + nj.y; /* 2 cos(angle / 2) m */
                sum += 2 * (mx * (pts[j].x - cx) + my * (pts[j].y - cy)) / (mx * mx + my * my);
                cnt++;
            }
        double c = S.cval[i];
        if (cnt >= 2) {
            const double a = std::max(std::fabs(nv.x), std::fabs(nv.y)),
                         b = std::min(std::fabs(nv.x), std::fabs(nv.y));
            c = edge_coverage(sum / cnt, a, b);
        }
        if (c > 0.1 && c < 0.9)
            S.kept.push_back(pts[i]);
    }
    pts.swap(S.kept);
}

/* What measure_part did to a part's outline. */
struct part_flags {
    bool raised;  /* the perimeter was raised to the circle's */
    bool blurred; /* the outline came from the 0.5 level */
    bool noisy;   /* the boundary points were chosen by their neighbours (select_points) */
    bool curved;  /* the hull was corrected for curvature (curvature_correct) */
    bool luma;    /* the edges were located in the luma's coverage */
    double sigma; /* blurred: the blur estimated from the edge width, px */
};

/* Measures one part: coverage area, centroid, moments, sub-pixel hull. */
void measure_part(const measure_ctx &c, const part &p, fc_particle &out,
                  std::vector<cv::Point2f> &hull, part_flags &fl, std::vector<double> *outline)
{
    bool &raised = fl.raised, &blurred = fl.blurred, &noisy = fl.noisy;
    fl = part_flags{false, false, false, false, false, 0.0};
    const cv::Mat &img = *c.img;
    const int W = img.cols, H = img.rows, ch = img.channels();
    const int r = c.ring;
    const int margin = r + 4; /* the ring, then a band for the local background */
    cv::Rect roi(p.box.x - margin, p.box.y - margin, p.box.width + 2 * margin,
                 p.box.height + 2 * margin);
    roi &= cv::Rect(0, 0, W, H);
    const int w = roi.width, h = roi.height;
    thread_local scratch S;
    struct trim_at_exit {
        ~trim_at_exit()
        {
            S.trim();
        }
    } trim_after;
    const size_t npx = (size_t)w * h;
    cv::Mat own(h, w, CV_8U, scratch::sized(S.own, npx));
    own.setTo(0);
    p.mask.copyTo(own(cv::Rect(p.box.x - roi.x, p.box.y - roi.y, p.box.width, p.box.height)));

    std::memset(&out, 0, sizeof out);
    blurred = false;
    noisy = false;
    double noise_c = 0;    /* the coverage noise: background noise / contrast (sub-pixel) */
    double blur_sigma = 0; /* estimated from the edge width where the edge is blurred */
    out.bbox_x = p.box.x;
    out.bbox_y = p.box.y;
    out.bbox_w = p.box.width;
    out.bbox_h = p.box.height;
    out.split = p.split;
    out.border = p.border;

    std::vector<cv::Point2f> &pts = S.pts; /* boundary points */
    pts.clear();
    float fg_thr = 0;        /* the own colour's pixels: at least fg_thr inside the mask, */
    bool fg_all_own = false; /* or all of it */
    double area = 0, sx = 0, sy = 0, mxx = 0, myy = 0, mxy = 0, m0 = 0;
    if (!c.subpixel) {
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++)
                if (own.at<unsigned char>(y, x)) {
                    double px = roi.x + x + 0.5, py = roi.y + y + 0.5;
                    area += 1;
                    sx += px;
                    sy += py;
                    mxx += px * px;
                    myy += py * py;
                    mxy += px * py;
                    pts.push_back(cv::Point2f((float)px, (float)py));
                }
        m0 = area;
        if (outline) {
            cv::Mat g;
            own.convertTo(g, CV_32F, 1.0 / 255);
            *outline = keep_outline(iso_outline(g), cv::Point2f(roi.x + 0.5f, roi.y + 0.5f));
        }
    } else {
        /* the other blobs' pixels (the mask's, not this particle's), cut where this blob
         * was split */
        cv::Mat others(h, w, CV_8U, scratch::sized(S.others, npx));
        unsigned char seen = 0; /* masks hold 0 and 255: m & ~o, vectorised */
        for (int y = 0; y < h; y++) {
            const unsigned char *m = c.mask->ptr<unsigned char>(roi.y + y) + roi.x;
            const unsigned char *o = own.ptr<unsigned char>(y);
            unsigned char *t = others.ptr<unsigned char>(y);
            for (int x = 0; x < w; x++) {
                t[x] = (unsigned char)(m[x] & ~o[x]);
                seen |= t[x];
            }
        }
        bool anyOther = seen != 0;
        if (p.blob >= 0) {
            for (const auto &cut : (*c.blob_cuts)[(size_t)p.blob])
                cv::line(others, cut.first - roi.tl(), cut.second - roi.tl(), cv::Scalar(0), 1,
                         cv::LINE_4);
            anyOther = cv::countNonZero(others) > 0;
        }
        /* distances to this particle, to the other blobs, and inside this particle */
        cv::Mat dOwn(h, w, CV_32F, scratch::sized(S.dOwn, npx)),
            dOth(h, w, CV_32F, scratch::sized(S.dOth, npx)),
            dIn(h, w, CV_32F, scratch::sized(S.dIn, npx));
        {
            float *outs[3] = {dOwn.ptr<float>(), dOth.ptr<float>(), dIn.ptr<float>()};
            fc_img::chamfer3(own.ptr<unsigned char>(),
                             anyOther ? others.ptr<unsigned char>() : nullptr, own.step, w, h, outs,
                             scratch::sized(S.temp, (size_t)3 * (w + 2) * (h + 2) + 3 * (size_t)w));
        }
        /* per-pixel weight in this particle: 1 own, ring pixels nearer to it than to any
         * other blob, 0.5 on ties */
        cv::Mat wgt(h, w, CV_32F, scratch::sized(S.wgt, npx)),
            cov(h, w, CV_32F, scratch::sized(S.cov, npx));
        /* in the scratch buffer: a cv::Mat of another size would be allocated afresh for
         * every particle, and from 128 kB on by mmap, page by page */
        cv::Mat f(h, w, CV_32FC(ch), scratch::sized(S.fbuf, npx * (size_t)ch));
        img(roi).convertTo(f, CV_32F, c.scale);
        /* the particle's own colour: mean over pixels at least 2.5 px inside the mask
         * (1.5 px, or all of it, for small particles) */
        const float *din = dIn.ptr<float>();
        float maxIn = 0;
        for (size_t i = 0; i < npx; i++)
            maxIn = std::max(maxIn, din[i]);
        float thr = (float)std::max(2.5, std::min(0.5 * (double)maxIn, 4.0));
        size_t n_thr = 0, n_15 = 0; /* pixels at least thr and 1.5 inside, in one pass */
        for (size_t i = 0; i < npx; i++) {
            n_thr += din[i] >= thr;
            n_15 += din[i] >= 1.5f;
        }
        if (n_thr < 5) {
            thr = 1.5f;
            n_thr = n_15;
        }
        const bool all_own = n_thr == 0;
        fg_thr = thr;
        fg_all_own = all_own;
        double fg[3] = {0, 0, 0}, bgc[3];
        int nin = 0;
        for (int y = 0; y < h; y++) {
            const float *di = dIn.ptr<float>(y);
            const unsigned char *o = own.ptr<unsigned char>(y);
            for (int x = 0; x < w; x++)
                if (all_own ? o[x] != 0 : di[x] >= thr) {
                    const float *v = f.ptr<float>(y) + (size_t)x * ch;
                    for (int k = 0; k < ch; k++)
                        fg[k] += v[k];
                    nin++;
                }
        }
        for (int k = 0; k < ch; k++)
            fg[k] /= std::max(nin, 1);
        /* local background: the mean departure from the background model over a band
         * beyond the ring (r+1 < distance <= r+3.5 px, away from other blobs), so that the
         * quantised median, shading and lighting residues do not bias the coverage */
        double off[3] = {0, 0, 0};
        int nband = 0;
        for (int y = 0; y < h; y++) {
            const float *v = f.ptr<float>(y);
            const float *dO = dOwn.ptr<float>(y);
            const float *dT = anyOther ? dOth.ptr<float>(y) : nullptr;
            for (int x = 0; x < w; x++) {
                if (!(dO[x] > r + 1.0f && dO[x] <= r + 3.5f) || (dT && dT[x] <= 2.5f))
                    continue;
                if (c.bg->surface) {
                    double b[3];
                    c.bg->at(roi.x + x + 0.5, roi.y + y + 0.5, b);
                    for (int k = 0; k < ch; k++)
                        off[k] += v[(size_t)x * ch + k] - b[k];
                } else { /* the constant is taken off once, below */
                    for (int k = 0; k < ch; k++)
                        off[k] += v[(size_t)x * ch + k];
                }
                nband++;
            }
        }
        if (nband >= 8)
            for (int k = 0; k < ch; k++)
                off[k] = off[k] / nband - (c.bg->surface ? 0.0 : c.bg->c[k]);
        else
            off[0] = off[1] = off[2] = 0;
        c.bg->at(p.box.x + p.box.width / 2.0, p.box.y + p.box.height / 2.0, bgc);
        for (int k = 0; k < ch; k++)
            bgc[k] += off[k];
        double u[3] = {0, 0, 0}, D = 0;
        for (int k = 0; k < ch; k++)
            D += (fg[k] - bgc[k]) * (fg[k] - bgc[k]);
        D = std::sqrt(D);
        if (!(D > 1e-9))
            D = std::max(c.threshold, 1e-6);
        for (int k = 0; k < ch; k++)
            u[k] = (fg[k] - bgc[k]) / D;
        /* the coverage (I - B) . u / D, with one division per particle, not per pixel */
        double uD[3] = {u[0] / D, u[1] / D, u[2] / D}, base = 0;
        /* A JPEG with subsampled chroma (4:2:0) blurs the colour edges: its chroma is
         * upsampled from half resolution, while the luma keeps the full one. The edges
         * are then located in the luma's coverage (I - B) . w / (F - B) . w, w the luma
         * weights; area and moments still come from the colour coverage, whose sum a blur
         * does not change and whose noise is lower (uA, baseA). Only where the luma
         * contrast is at least a quarter of the colour distance (a flake that differs
         * from the background in hue alone has none): 0.1 to 0.3 gave the same figures
         * on colour JPEG scenes (feedcov_synth --colour, 4:2:0; trial builds). The 24 Mpx bench's
         * ellipses read +0.21 % in hull perimeter from the colour coverage, +0.04 % so. */
        double uA[3] = {uD[0], uD[1], uD[2]}, baseA = 0; /* the colour coverage */
        bool luma = false;
        if (c.luma && ch == 3) {
            const double lw[3] = {0.114, 0.587, 0.299}; /* B, G, R (JPEG's YCbCr) */
            double dY = 0;
            for (int k = 0; k < 3; k++)
                dY += lw[k] * (fg[k] - bgc[k]);
            if (std::fabs(dY) >= 0.25 * D) {
                luma = true;
                for (int k = 0; k < 3; k++)
                    uD[k] = lw[k] / dY;
                D = std::fabs(dY); /* the contrast the coverage noise is relative to */
            }
        }
        fl.luma = luma;
        if (!c.bg->surface)
            for (int k = 0; k < ch; k++) {
                base += (c.bg->c[k] + off[k]) * uD[k];
                baseA += (c.bg->c[k] + off[k]) * uA[k];
            }
        /* the colour coverage: its own array only where the edges come from the luma */
        cv::Mat covA = luma ? cv::Mat(h, w, CV_32F, scratch::sized(S.covA, npx)) : cov;
        for (int y = 0; y < h; y++) {
            float *wr = wgt.ptr<float>(y), *cr = cov.ptr<float>(y), *ca = covA.ptr<float>(y);
            const float *v = f.ptr<float>(y);
            const unsigned char *o = own.ptr<unsigned char>(y), *ot = others.ptr<unsigned char>(y);
            const float *dO = dOwn.ptr<float>(y);
            const float *dT = anyOther ? dOth.ptr<float>(y) : nullptr;
            if (!c.bg->surface) { /* a uniform background: (I - B) . u / D = I . u / D - B . u / D
                                   */
                if (ch == 3) {
                    for (int x = 0; x < w; x++)
                        cr[x] = (float)(v[3 * x] * uD[0] + v[3 * x + 1] * uD[1] +
                                        v[3 * x + 2] * uD[2] - base);
                    if (luma)
                        for (int x = 0; x < w; x++)
                            ca[x] = (float)(v[3 * x] * uA[0] + v[3 * x + 1] * uA[1] +
                                            v[3 * x + 2] * uA[2] - baseA);
                } else
                    for (int x = 0; x < w; x++)
                        cr[x] = (float)(v[x] * uD[0] - base);
            } else {
                for (int x = 0; x < w; x++) {
                    double b[3];
                    c.bg->at(roi.x + x + 0.5, roi.y + y + 0.5, b);
                    double s = 0, sa = 0; /* sa: the colour coverage, needed with luma only */
                    for (int k = 0; k < ch; k++) {
                        const double dv = v[(size_t)x * ch + k] - b[k] - off[k];
                        s += dv * uD[k];
                        if (luma)
                            sa += dv * uA[k];
                    }
                    cr[x] = (float)s;
                    if (luma)
                        ca[x] = (float)sa;
                }
            }
            for (int x = 0; x < w; x++) {
                float ww = 0;
                if (o[x])
                    ww = 1;
                else if (!ot[x] && dO[x] <= r + 0.01f) {
                    float dt = dT ? dT[x] : 1e9f;
                    ww = dO[x] < dt - 0.01f ? 1.f : (dO[x] <= dt + 0.01f ? 0.5f : 0.f);
                }
                wr[x] = ww;
            }
        }
        if (outline) { /* the 0.5 level of this particle's own coverage */
            cv::Mat g = cv::Mat::zeros(h, w, CV_32F);
            cov.copyTo(g, wgt > 0);
            *outline = keep_outline(iso_outline(g), cv::Point2f(roi.x + 0.5f, roi.y + 0.5f));
        }
        std::vector<cv::Point2f> &half = S.half; /* 0.5 crossings */
        half.clear();
        S.nrm.clear();
        S.cval.clear();
        S.pix.clear();
        /* the coverage noise: the background's noise over this particle's contrast D.
         * Above NOISY the boundary points are chosen by their neighbours (select_points)
         * from the candidates with coverage in (0.02, 0.98); below, by their own coverage
         * in (0.1, 0.9) (the 1 % noise scenes of tools/accuracy.sh have a coverage noise
         * of about 0.02 and no measurable bias from it; the 3 % one 0.06) */
        const double NOISY = 0.03;
        noise_c = c.noise / D;
        noisy = c.edge_select == FC_IMAGE_ON || (c.edge_select == FC_IMAGE_AUTO && noise_c > NOISY);
        const double CLO = noisy ? 0.02 : 0.1;
        double nedge_sloped = 0; /* edge pixels (coverage in (0.1, 0.9)) on a slope */
        /* coverage gradient (Sobel: 8 x the derivative) */
        auto cv_at = [&](int yy,
                         int xx) { /* replicated border */
                                   return (double)cov.at<float>(std::min(std::max(yy, 0), h - 1),
                                                                std::min(std::max(xx, 0), w - 1));
        };
        for (int y = 0; y < h; y++) {
            const float *wr = wgt.ptr<float>(y), *cr = cov.ptr<float>(y), *ca = covA.ptr<float>(y);
            for (int x = 0; x < w; x++) {
                if (wr[x] == 0)
                    continue;
                double px = roi.x + x + 0.5, py = roi.y + y + 0.5;
                area += wr[x] * ca[x];
                double cc = std::min(std::max((double)ca[x], 0.0), 1.0) * wr[x];
                m0 += cc;
                sx += cc * px;
                sy += cc * py;
                mxx += cc * px * px;
                myy += cc * py * py;
                mxy += cc * px * py;
                /* a boundary point from every edge pixel: for a straight edge with unit
                 * outward normal n (from the coverage gradient), a pixel's coverage c is a
                 * known function of the signed distance of its centre from the edge,
                 * inverted here (exact for the box-filtered half-plane) */
                double cv_ = cr[x];
                if (x + 1 < w && wr[x + 1] > 0) {
                    double a = cv_, bb = cr[x + 1];
                    if ((a - 0.5) * (bb - 0.5) < 0)
                        half.push_back(cv::Point2f((float)(px + (0.5 - a) / (bb - a)), (float)py));
                }
                if (y + 1 < h && wgt.at<float>(y + 1, x) > 0) {
                    double a = cv_, bb = cov.at<float>(y + 1, x);
                    if ((a - 0.5) * (bb - 0.5) < 0)
                        half.push_back(cv::Point2f((float)px, (float)(py + (0.5 - a) / (bb - a))));
                }
                if (cv_ > CLO && cv_ < 1 - CLO) {
                    /* 3x3 Sobel, only where it is needed (edge pixels) */
                    double gx = (cv_at(y - 1, x + 1) + 2 * cv_at(y, x + 1) + cv_at(y + 1, x + 1) -
                                 cv_at(y - 1, x - 1) - 2 * cv_at(y, x - 1) - cv_at(y + 1, x - 1)) /
                                8,
                           gy = (cv_at(y + 1, x - 1) + 2 * cv_at(y + 1, x) + cv_at(y + 1, x + 1) -
                                 cv_at(y - 1, x - 1) - 2 * cv_at(y - 1, x) - cv_at(y - 1, x + 1)) /
                                8;
                    /* sqrt, not hypot (3 % of the run): coverages are small numbers, no overflow */
                    double gn = std::sqrt(gx * gx + gy * gy);
                    /* edge pixels for the edge width: not those that noise alone takes
                     * out of (0.1, 0.9) where the coverage is flat */
                    if (cv_ > 0.1 && cv_ < 0.9 && gn > 0.05)
                        nedge_sloped += wr[x];
                    if (gn > 0.2) {
                        double nx = -gx / gn, ny = -gy / gn;
                        double a = std::max(std::fabs(nx), std::fabs(ny));
                        double b = std::min(std::fabs(nx), std::fabs(ny));
                        double depth = edge_depth(cv_, a, b); /* centre's depth inside */
                        pts.push_back(
                            cv::Point2f((float)(px + depth * nx), (float)(py + depth * ny)));
                        if (noisy) {
                            S.nrm.push_back(cv::Point2f((float)nx, (float)ny));
                            S.cval.push_back((float)cv_);
                            S.pix.push_back(y * w + x);
                        }
                    }
                }
            }
        }
        /* A box-filtered (sharp) edge has about one pixel with 0.1 < c < 0.9 per pixel of
         * outline; a blurred one more. Only pixels on a slope are counted: noise alone
         * puts flat pixels into (0.1, 0.9) (at 3 % noise, a fifth of the particles of
         * tools/accuracy.sh's noise scene counted as blurred). Where the edge is
         * blurred the box model does not hold, and the 0.5
         * level (interpolated between pixel centres) is used instead: a symmetric blur
         * leaves it on a straight edge. */
        /* the hull of the crossings is needed only if the edge can be blurred: its
         * perimeter is at least that of the polygon of the crossings extreme in 8
         * directions (inscribed in it), so a count of edge pixels up to 1.6 times that
         * polygon's perimeter says "sharp" without the hull (the same verdict: most
         * particles; the hull was a ninth of the per-particle time) */
        if (half.size() >= 3 && nedge_sloped > 1.6 * (1 - 1e-9) * inscribed_perimeter(half)) {
            std::vector<cv::Point2f> hh;
            cv::convexHull(half, hh, false, true);
            double p0 = hull_perimeter(hh);
            if (p0 > 0 && nedge_sloped / p0 > 1.6) {
                /* edge pixels per pixel of outline = the width of the band 0.1 < c < 0.9,
                 * 2.563 sigma for a Gaussian-blurred box-filtered edge (variance
                 * sigma^2 + 1/12) */
                double se = nedge_sloped / p0 / 2.563;
                blur_sigma = std::sqrt(std::max(se * se - 1.0 / 12, 0.0));
                pts.swap(half);
                blurred = true;
                fl.sigma = blur_sigma;
            }
        }
        noisy = noisy && !blurred; /* the 0.5 level replaced the points */
        if (noisy)
            select_points(S, w, h, roi.tl(), pts);
        if (pts.size() < 3) {
            pts.clear();
            for (int y = 0; y < h; y++)
                for (int x = 0; x < w; x++)
                    if (own.at<unsigned char>(y, x))
                        for (int k = 0; k < 4; k++)
                            pts.push_back(cv::Point2f((float)(roi.x + x + (k & 1)),
                                                      (float)(roi.y + y + (k >> 1))));
        }
    }
    if (!(m0 > 0))
        m0 = 1e-12;
    double cx = sx / m0, cy = sy / m0;
    out.cx_px = cx;
    out.cy_px = cy;
    if (!(area > 0))
        area = m0;
    out.area_px = area;
    double vxx = mxx / m0 - cx * cx, vyy = myy / m0 - cy * cy, vxy = mxy / m0 - cx * cy;
    double tr = vxx + vyy,
           det = std::sqrt(std::max(0.0, (vxx - vyy) * (vxx - vyy) / 4 + vxy * vxy));
    double l1 = tr / 2 + det, l2 = tr / 2 - det;
    out.aspect_ratio = l2 > 1e-12 ? std::sqrt(l1 / l2) : 1.0;
    cv::convexHull(pts, hull, false, true);
    if (c.subpixel) {
        /* the corners are checked against the pixels on sharp edges that are not noisy (a
         * trial build that checked noisy ones too rejected true corners there: -0.34 %
         * against -0.20 % on the polygons of tools/accuracy.sh's 3 % noise scene) */
        const cov_view view{S.cov.data(), S.wgt.data(), w, h, (double)roi.x, (double)roi.y};
        bool restored = false;
        hull = sharpen_corners(hull, pts, blur_sigma, noisy || blurred ? nullptr : &view, noise_c,
                               restored);
        /* the own colour of a blurred particle, taken from pixels the blur reaches, lies
         * short of the true one by the factor m (blurred_interior), and the coverage sum
         * reads 1 / m too high: +0.51 % at 100-500 px^2 and +3.3 % below 100 px^2 at 1 px
         * (ring 3), +0.78 % at 500-2000 px^2 at 1.7 px (ring 6) before this correction.
         * The area is multiplied by m; the outline, located at the coverage's 0.5 level with
         * the same colour, keeps the law its blurred-curvature factor was fitted with. */
        if (blurred && blur_sigma > 0 && hull.size() >= 3) {
            const double m =
                blurred_interior(hull, std::sqrt(blur_sigma * blur_sigma + 1.0 / 12), S.own.data(),
                                 S.dIn.data(), fg_thr, fg_all_own, w, h, roi.x, roi.y);
            area *= m;
            out.area_px = area;
        }
        /* not on blurred outlines (the 0.5 level moves inward by another law, below) nor on
         * noisy ones (noise adds turning to the hull) */
        if (c.curvature && !noisy && !blurred) {
            size_t moved = 0;
            hull = curvature_correct(hull, FC_IMAGE_CURVATURE_BETA, moved);
            fl.curved = moved > 0;
        }
        /* A blur of sigma moves the 0.5 level of a curved edge inward by about sigma^2 k / 2
         * (k its curvature), and the hull's perimeter by sigma^2 / 2 times the integral of
         * k^2 over the outline, which is 4 pi^2 / P for a circle and not much more for a
         * smooth convex outline. Curvature estimated vertex by vertex is too noisy on the
         * 0.5 level's hull (a trial of that over-corrected 500-2000 px^2 ellipses by
         * +0.27 %); so a smooth outline (no corner restored) is offset outward as a whole,
         * by F J pi sigma^2 / P, which adds 2 F J pi^2 sigma^2 / P to its perimeter, J the
         * integral of k^2 of the ellipse of the particle's moments relative to a circle's
         * (ellipse_k2: 1 to 3 for aspect ratios 1 to 3). The factor
         * F = K - C sigma (FC_IMAGE_BLUR_CURVATURE_K, _C) is fitted on blurred ellipses of
         * 0.7 to 1.5 px and at least 3 sigma in equivalent radius, as the sharp
         * correction's beta is (tools/curvature_fit.sh); it takes in the hull's chords
         * across the crossings too (F is 1 for the 0.5 level alone), and is applied where
         * it was fitted. An outline with restored corners is left as it is: its curvature
         * lies in the corners, which the restoration made sharp. */
        if (c.curvature && blurred && !restored && hull.size() >= 3 && blur_sigma > 0 && area > 0) {
            const double P0 = hull_perimeter(hull), s2 = blur_sigma * blur_sigma,
                         factor =
                             FC_IMAGE_BLUR_CURVATURE_K - FC_IMAGE_BLUR_CURVATURE_C * blur_sigma;
            if (P0 > 0 && factor > 0 && area >= PI * 9 * s2) { /* R >= 3 sigma: as fitted */
                hull = offset_hull(hull, factor * ellipse_k2(out.aspect_ratio) * PI * s2 / P0);
                fl.curved = true;
            }
        }
    }
    double P = hull.size() >= 2 ? hull_perimeter(hull) : 0;
    double Ph = std::sqrt(4 * PI * area);
    raised = false;
    if (!(P >= Ph)) {
        P = Ph;
        raised = true;
    }
    out.hull_perimeter_px = P;
    out.hull_area_px = hull.size() >= 3 ? hull_area(hull) : 0;
    out.solidity = out.hull_area_px > 0 ? area / out.hull_area_px : 1.0;
    feret(hull, out.feret_max_px, out.feret_min_px);
    out.eq_diameter_px = std::sqrt(4 * area / PI);
    out.shape_factor = P / Ph;
    /* Miles-Lantuejoul: the kept zone is the box grown by the ring on every side */
    double zw = p.box.width + 2.0 * r - 1, zh = p.box.height + 2.0 * r - 1;
    out.weight = p.border ? 0.0 : ((double)W * H) / ((W - zw) * (H - zh));
}

template <typename T>
void dispatch_samples(const cv::Mat &img, int step, double scale, fc_img::big_vector<sample> &s)
{
    take_samples<T>(img, step, scale, s);
}

void run(const cv::Mat &img_in, const fc_image_options &o, fc_image_result &res, bool keep_image,
         fc_img::chroma_sampling chroma)
{
    fc_image_report &rep = res.rep;
    cv::Mat img = img_in;
    if (img.channels() == 4) {
        cv::Mat t;
        cv::cvtColor(img_in, t, cv::COLOR_BGRA2BGR);
        img = t;
    }
    const int W = img.cols, H = img.rows, ch = img.channels();
    const double scale = img.depth() == CV_16U ? 1.0 / 65535.0 : 1.0 / 255.0;
    rep.width = W;
    rep.height = H;
    rep.channels = img_in.channels();
    rep.depth_bits = img.depth() == CV_16U ? 16 : 8;
    rep.chroma_sampling[0] = chroma.h;
    rep.chroma_sampling[1] = chroma.v;
    const bool luma = ch == 3 && (o.luma_edges == FC_IMAGE_ON || (o.luma_edges == FC_IMAGE_AUTO &&
                                                                  (chroma.h > 1 || chroma.v > 1)));
    int64 t0 = cv::getTickCount();
    /* OpenCV's thread count is process-wide: set it for this call only */
    struct thread_guard {
        int prev;
        explicit thread_guard(int n) : prev(cv::getNumThreads())
        {
            if (n > 0)
                cv::setNumThreads(n);
        }
        ~thread_guard()
        {
            cv::setNumThreads(prev);
        }
    } threads_for_this_call(o.threads);

    /* 1. background colour from a subsample */
    fc_img::big_vector<sample> smp;
    int step = std::max(1, (int)std::sqrt((double)W * H / 2.5e5));
    if (img.depth() == CV_16U)
        dispatch_samples<uint16_t>(img, step, scale, smp);
    else
        dispatch_samples<uint8_t>(img, step, scale, smp);
    background bg;
    bg.ch = ch;
    for (int k = 0; k < ch; k++)
        bg.c[k] = hist_median(
            smp.size(), [&](size_t i) { return smp[i].v[k]; }, 0.0, 1.0);
    for (int k = 0; k < 3; k++)
        rep.background[k] = bg.c[ch == 1 ? 0 : k];
    double lum = ch == 1 ? bg.c[0] : 0.114 * bg.c[0] + 0.587 * bg.c[1] + 0.299 * bg.c[2];
    rep.background_light = lum > 0.5;

    fc_img::big_vector<float> d(smp.size());
    double dmax = 0;
    /* the samples' distances in parallel; their maximum is the same in any order */
    auto distances = [&]() {
        std::mutex mx;
        dmax = 0;
        cv::parallel_for_(cv::Range(0, 64), [&](const cv::Range &r) {
            double m = 0;
            for (int part = r.start; part < r.end; part++) {
                size_t a = smp.size() * (size_t)part / 64, e = smp.size() * (size_t)(part + 1) / 64;
                for (size_t i = a; i < e; i++) {
                    d[i] = (float)dist_to(bg, smp[i]);
                    m = std::max(m, (double)d[i]);
                }
            }
            std::lock_guard<std::mutex> lock(mx);
            dmax = std::max(dmax, m);
        });
    };
    distances();
    double t_otsu = otsu(d, dmax);
    auto noise_floor = [&](double t) {
        return 3.5 * hist_median(
                         d.size(), [&](size_t i) { return d[i] <= t ? (double)d[i] : -1.0; }, 0.0,
                         std::max(t, 1e-9)) +
               1.5 * scale;
    };
    double floor0 = noise_floor(t_otsu);
    double t_pre = std::max(t_otsu, floor0);

    /* 2. uneven lighting: tile medians of the background */
    background surf = bg;
    bool have_surface = o.lighting != FC_IMAGE_OFF && tile_surface(smp, d, t_pre, W, H, surf);
    rep.lighting_range = 0;
    if (have_surface) {
        for (int g = 0; g < surf.gw * surf.gh; g++) {
            double q = 0;
            for (int k = 0; k < ch; k++) {
                double v = surf.grid[(size_t)g * ch + k] - bg.c[k];
                q += v * v;
            }
            rep.lighting_range = std::max(rep.lighting_range, std::sqrt(q));
        }
    }
    bool correct = have_surface && (o.lighting == FC_IMAGE_ON || rep.lighting_range > 0.25 * t_pre);
    if (o.lighting == FC_IMAGE_OFF)
        std::snprintf(rep.lighting_reason, sizeof rep.lighting_reason, "switched off");
    else if (!have_surface)
        std::snprintf(rep.lighting_reason, sizeof rep.lighting_reason,
                      "no background tiles to estimate it from");
    else
        std::snprintf(rep.lighting_reason, sizeof rep.lighting_reason,
                      "background varies by %.4f (%.0f%% of the threshold %.4f): %s",
                      rep.lighting_range, 100 * rep.lighting_range / std::max(t_pre, 1e-12), t_pre,
                      correct ? (o.lighting == FC_IMAGE_ON ? "corrected (forced)" : "corrected")
                              : "uniform, not corrected");
    if (correct) {
        surf.surface = true;
        bg = surf;
        distances();
        /* second round: classify with the surface, re-estimate it */
        double t1 = std::max(otsu(d, dmax), noise_floor(otsu(d, dmax)));
        background s2 = bg;
        s2.surface = false;
        if (tile_surface(smp, d, t1, W, H, s2)) {
            s2.surface = true;
            bg = s2;
        }
        distances();
        t_otsu = otsu(d, dmax);
    }
    rep.lighting_corrected = correct;
    rep.threshold_otsu = t_otsu;
    rep.noise_floor = noise_floor(t_otsu);
    /* the noise: per channel, the sd of the background samples' departures from the
     * background model about their median (which takes off the offset the particles'
     * share of the samples gives the model), over those within 3.5 robust sd (1.4826
     * median absolute deviations) of it, leaving out particle edges; the rms over the
     * channels */
    {
        std::vector<float> eall; /* the departures, channel by channel */
        std::vector<size_t> sel; /* the background samples, at most 32768 of them (an sd
                                  * to 0.4 %): every stride-th */
        size_t nbg = 0;
        for (size_t i = 0; i < smp.size(); i++)
            nbg += d[i] <= t_otsu;
        const size_t stride = std::max<size_t>(1, (nbg + 32767) / 32768);
        for (size_t i = 0, j = 0; i < smp.size(); i++)
            if (d[i] <= t_otsu && j++ % stride == 0)
                sel.push_back(i);
        eall.resize(sel.size() * (size_t)ch);
        const size_t ns = sel.size();
        for (size_t j = 0; j < ns; j++) {
            const sample &q = smp[sel[j]];
            double b[3];
            bg.at(q.x + 0.5, q.y + 0.5, b);
            for (int k = 0; k < ch; k++)
                eall[(size_t)k * ns + j] = (float)(q.v[k] - b[k]);
        }
        double var = 0;
        for (int k = 0; k < ch; k++) {
            const float *e = eall.data() + (size_t)k * ns;
            const double lim = std::max(t_otsu, 1e-9);
            const double med = hist_median(
                ns, [&](size_t i) { return (double)e[i]; }, -lim, lim);
            const double mad = hist_median(
                ns, [&](size_t i) { return std::fabs(e[i] - med); }, 0.0, 2 * lim);
            /* then the rms within 3.5 of those sd: the median of quantised values moves
             * in steps of the quantum, the rms does not */
            const double cut = 3.5 * 1.4826 * mad;
            double ss = 0;
            size_t m = 0;
            for (size_t i = 0; i < ns; i++)
                if (std::fabs(e[i] - med) <= cut) {
                    ss += (e[i] - med) * (e[i] - med);
                    m++;
                }
            var += m ? ss / (double)m : 0.0;
        }
        rep.noise = std::sqrt(var / ch);
    }
    rep.threshold_manual = o.threshold >= 0;
    double t = o.threshold >= 0 ? o.threshold : std::max(0.5 * t_otsu, rep.noise_floor);
    rep.threshold = t;

    rep.seconds_background = seconds_since(t0);

    /* 3. mask */
    int64 t1 = cv::getTickCount();
    cv::Mat mask(H, W, CV_8U);
    if (img.depth() == CV_16U)
        make_mask<uint16_t>(img, bg, t, scale, mask);
    else
        make_mask<uint8_t>(img, bg, t, scale, mask);
    double fgpx = (double)cv::countNonZero(mask);
    rep.foreground_fraction = fgpx / ((double)W * H);

    rep.seconds_mask = seconds_since(t1);

    /* 4. blobs */
    t1 = cv::getTickCount();
    std::vector<std::vector<cv::Point>> cs;
    /* two bands per thread: cv::findContours copies its input, and a thread's second band
     * reuses the memory of its first's copy instead of faulting in fresh pages (24 Mpx
     * bench: the blobs stage 0.066-0.096 s with one band per thread, 0.053-0.061 s with
     * two, 0.070-0.077 s with four, where more rows are traced again round the cuts) */
    fc_img::outer_contours(mask, cs, std::min(2 * cv::getNumThreads(), 8));
    rep.blobs = cs.size();
    rep.seconds_blobs = seconds_since(t1);
    rep.seconds_particles = 0;
    std::vector<std::vector<cv::Point2f>> hulls;
    std::vector<part_flags> flags;
    std::vector<std::vector<double>> outlines;
    /* 4b, 5: the blobs' parts for a ring, and their measurement */
    /* the parts' masks, in one pool per thread (declared before parts, so destroyed after
     * them); a thread takes its pool from the registry the first time it works for this
     * call */
    std::mutex pools_mx;
    std::vector<std::unique_ptr<fc_img::block_pool>> pools;
    std::vector<part> parts;
    std::vector<std::vector<std::pair<cv::Point, cv::Point>>> blob_cuts;
    /* per blob of at least min_area_px in its box (candidates, indices into cs): its
     * parts (filled, split), cuts, and whether it was too small or reached the border
     * (with the ring it was filled for) */
    std::vector<int> candidates, tiny;
    std::vector<std::vector<part>> per;
    std::vector<std::vector<std::pair<cv::Point, cv::Point>>> per_cuts;
    std::vector<int> per_small, per_border;
    for (size_t i = 0; i < cs.size(); i++) {
        cv::Rect b = cv::boundingRect(cs[i]);
        if ((double)b.width * b.height < o.min_area_px)
            tiny.push_back((int)i);
        else
            candidates.push_back((int)i);
    }
    per.resize(candidates.size());
    per_cuts.resize(candidates.size());
    per_small.assign(candidates.size(), 0);
    per_border.assign(candidates.size(), 0);
    static std::atomic<unsigned long> calls{0};
    const unsigned long call = ++calls;
    auto pool_of_thread = [&]() -> fc_img::block_pool & {
        thread_local unsigned long tl_call = 0;
        thread_local fc_img::block_pool *tl_pool = nullptr;
        if (tl_call != call) {
            std::lock_guard<std::mutex> lock(pools_mx);
            pools.push_back(std::make_unique<fc_img::block_pool>());
            tl_pool = pools.back().get();
            tl_call = call;
        }
        return *tl_pool;
    };
    const double dmin_abs = o.split == FC_IMAGE_ON ? 1.0 : 2.0,
                 dmin_rel = o.split == FC_IMAGE_ON ? 0.0 : 0.15;
    auto at_border = [&](const cv::Rect &b, int r) {
        return b.x < r || b.y < r || b.x + b.width - 1 + r > W - 1 ||
               b.y + b.height - 1 + r > H - 1;
    };
    /* fills (and splits) candidate ci for a ring of r px */
    auto fill = [&](size_t ci, int r) {
        fc_img::block_pool &pool = pool_of_thread();
        per[ci].clear();
        per_cuts[ci].clear();
        per_small[ci] = per_border[ci] = 0;
        const std::vector<cv::Point> &c = cs[(size_t)candidates[ci]];
        cv::Rect b = cv::boundingRect(c);
        cv::Mat m = cv::Mat::zeros(b.height, b.width, CV_8U);
        std::vector<std::vector<cv::Point>> one(1, c);
        cv::drawContours(m, one, 0, cv::Scalar(255), cv::FILLED, cv::LINE_8, cv::noArray(), 0,
                         -b.tl());
        int npx = cv::countNonZero(m);
        if (npx < o.min_area_px) {
            per_small[ci] = 1;
            return;
        }
        const bool border = at_border(b, r);
        per_border[ci] = border;
        if (border && !o.keep_border)
            return;
        std::vector<cv::Mat> ms;
        std::vector<cv::Point> offs;
        if (o.split != FC_IMAGE_OFF && !border) {
            split_blob(m, b.tl(), dmin_abs, dmin_rel, o.min_area_px, o.split == FC_IMAGE_AUTO, 0,
                       ms, offs, per_cuts[ci], &c, (double)npx);
        } else {
            ms.push_back(m);
            offs.push_back(b.tl());
        }
        for (size_t k = 0; k < ms.size(); k++) {
            part p;
            cv::Rect pr = cv::boundingRect(ms[k]);
            p.box = cv::Rect(offs[k] + pr.tl(), pr.size());
            /* a blob not split keeps the pixel count taken above */
            const bool tight = pr.size() == ms[k].size();
            p.mask = cv::Mat(pr.height, pr.width, CV_8U,
                             pool.take((size_t)pr.width * (size_t)pr.height));
            ms[k](pr).copyTo(p.mask);
            p.split = ms.size() > 1;
            p.border = border;
            p.npx = tight && ms.size() == 1 ? npx : cv::countNonZero(p.mask);
            per[ci].push_back(std::move(p));
        }
    };
    /* the parts for a ring of r px: every candidate filled the first time; afterwards
     * (another ring) only those whose border test the new ring changes, the rest kept */
    bool filled = false;
    auto build_parts = [&](const int r) {
        t1 = cv::getTickCount();
        if (!filled) {
            cv::parallel_for_(cv::Range(0, (int)candidates.size()), [&](const cv::Range &rg) {
                for (int ci = rg.start; ci < rg.end; ci++)
                    fill((size_t)ci, r);
            });
            filled = true;
        } else {
            for (size_t ci = 0; ci < candidates.size(); ci++)
                if (!per_small[ci] && at_border(cv::boundingRect(cs[(size_t)candidates[ci]]), r) !=
                                          (bool)per_border[ci])
                    fill(ci, r);
        }
        /* collect in order */
        rep.ring_px = r;
        rep.rejected_small = tiny.size();
        rep.rejected_border = rep.split_blobs = rep.split_parts = 0;
        res.small.clear();
        res.border.clear();
        res.cuts.clear();
        parts.clear();
        blob_cuts.clear();
        if (keep_image)
            for (int i : tiny)
                res.small.push_back(cs[(size_t)i]);
        {
            size_t np = 0; /* reserved: grown by doubling, parts were copied and faulted in */
            for (size_t ci = 0; ci < candidates.size(); ci++)
                np += per[ci].size();
            parts.reserve(np);
        }
        for (size_t ci = 0; ci < candidates.size(); ci++) {
            const std::vector<cv::Point> &c = cs[(size_t)candidates[ci]];
            if (per_small[ci]) {
                rep.rejected_small++;
                if (keep_image)
                    res.small.push_back(c);
                continue;
            }
            if (per_border[ci] && !o.keep_border) {
                rep.rejected_border++;
                if (keep_image)
                    res.border.push_back(c);
                continue;
            }
            int bi = -1;
            if (per[ci].size() > 1) {
                rep.split_blobs++;
                rep.split_parts += per[ci].size();
                bi = (int)blob_cuts.size();
                blob_cuts.push_back(per_cuts[ci]);
                if (keep_image)
                    res.cuts.insert(res.cuts.end(), per_cuts[ci].begin(), per_cuts[ci].end());
            } else if (per[ci].size() == 1 && per[ci][0].border && keep_image) {
                res.border.push_back(c);
            }
            for (const part &q : per[ci]) {
                parts.push_back(q); /* a copy: per keeps its parts for another ring */
                parts.back().blob = bi;
            }
        }

        rep.seconds_blobs += seconds_since(t1);
        res.particles.assign(parts.size(), fc_particle{});
        hulls.assign(parts.size(), {});
        flags.assign(parts.size(), part_flags{});
        outlines.assign(o.want_outlines ? parts.size() : 0, {});
    };
    /* 5. measure the parts: every one (stride 0), those whose index is a multiple of
     * stride (sample), or the others */
    auto measure_parts = [&](size_t stride, bool sample) {
        t1 = cv::getTickCount();
        measure_ctx ctx{&img,          &mask, &bg,         scale,      t,           rep.noise,
                        o.edge_select, luma,  rep.ring_px, o.subpixel, o.curvature, &blob_cuts};
        std::atomic<int> failed{0};
        cv::parallel_for_(cv::Range(0, (int)parts.size()), [&](const cv::Range &rg) {
            for (int i = rg.start; i < rg.end; i++) {
                if (stride > 0 && ((size_t)i % stride == 0) != sample)
                    continue;
                try {
                    measure_part(ctx, parts[(size_t)i], res.particles[(size_t)i], hulls[(size_t)i],
                                 flags[(size_t)i],
                                 o.want_outlines ? &outlines[(size_t)i] : nullptr);
                } catch (...) {
                    failed++;
                }
            }
        });
        if (failed)
            throw failure{FC_EINTERNAL, "measurement of a particle failed (please report)"};
        rep.seconds_particles += seconds_since(t1);
        rep.perimeter_raised = rep.blurred_edges = rep.noisy_edges = rep.curved_outlines =
            rep.luma_edges = 0;
        for (const part_flags &f : flags) {
            rep.perimeter_raised += f.raised;
            rep.blurred_edges += f.blurred;
            rep.noisy_edges += f.noisy;
            rep.curved_outlines += f.curved;
            rep.luma_edges += f.luma;
        }
    };
    /* The ring: o.ring_px, or automatic (0): 2 px, and where most outlines are blurred,
     * about 3 sigma, rounded up (ceil(3 sigma - 0.05)), their median sigma: the width over
     * which a blurred edge's coverage is summed whole (README: area bias by ring). The
     * choice is made on a sample of AUTO_SAMPLE parts spread over the list (all of them
     * if there are fewer) measured with 2 px; if it stays 2 px the others are measured,
     * else the blobs whose border test the new ring changes are filled again (build_parts)
     * and all parts measured with it. */
    const size_t AUTO_SAMPLE = 256;
    rep.ring_auto = o.ring_px == 0;
    rep.blur_sigma_median = 0;
    build_parts(o.ring_px > 0 ? o.ring_px : 2);
    const size_t stride = rep.ring_auto && parts.size() >= 2 * AUTO_SAMPLE
                              ? parts.size() / AUTO_SAMPLE
                              : 0; /* 0: all at once */
    measure_parts(stride, true);
    {
        std::vector<float> sig;
        size_t n = 0;
        for (size_t i = 0; i < flags.size(); i++) {
            if (stride > 0 && i % stride != 0)
                continue;
            n++;
            if (flags[i].blurred && flags[i].sigma > 0)
                sig.push_back((float)flags[i].sigma);
        }
        if (!sig.empty())
            rep.blur_sigma_median = median_of(sig);
        int r2 = rep.ring_px;
        if (rep.ring_auto && 2 * sig.size() > n)
            r2 = std::min(8, std::max(2, (int)std::ceil(3 * rep.blur_sigma_median - 0.05)));
        if (r2 != rep.ring_px) {
            build_parts(r2);
            measure_parts(0, true);
        } else if (stride > 0) {
            measure_parts(stride, false);
        }
    }
    rep.particles = res.particles.size();
    if (keep_image)
        res.hulls.swap(hulls);
    res.outlines.swap(outlines);

    rep.verdict = FC_IMAGE_MEASURED;
    if (rep.foreground_fraction > 0.9) {
        rep.verdict = FC_IMAGE_NO_BACKGROUND;
        std::snprintf(rep.verdict_reason, sizeof rep.verdict_reason,
                      "the foreground covers %.1f%% of the image: no background to measure against",
                      100 * rep.foreground_fraction);
        res.particles.clear();
        res.hulls.clear();
        res.outlines.clear();
        rep.particles = 0;
    } else if (res.particles.empty()) {
        rep.verdict = FC_IMAGE_NO_PARTICLES;
        if (dmax < 4 * scale + 1e-12 || rep.blobs == 0)
            std::snprintf(rep.verdict_reason, sizeof rep.verdict_reason,
                          "nothing stands out from the background (largest colour distance %.4f)",
                          dmax);
        else
            std::snprintf(rep.verdict_reason, sizeof rep.verdict_reason,
                          "all %zu blobs rejected: %zu smaller than %g px, %zu cut by the border",
                          rep.blobs, rep.rejected_small, o.min_area_px, rep.rejected_border);
    }
    rep.seconds_measure = seconds_since(t0);
}

void check_options(const fc_image_options &o)
{
    if (o.max_pixels == 0)
        throw failure{FC_EINVAL, "max_pixels is 0"};
    if (!(o.threshold < 1.8) || std::isnan(o.threshold) || o.threshold == 0)
        throw failure{FC_EINVAL,
                      "threshold " + std::to_string(o.threshold) +
                          " is outside (0, 1.8) (a fraction of full scale; negative: automatic)"};
    if (!(o.min_area_px >= 1) || !std::isfinite(o.min_area_px))
        throw failure{FC_EINVAL,
                      "minimum area " + std::to_string(o.min_area_px) + " px must be >= 1"};
    if (o.ring_px < 0 || o.ring_px > 8)
        throw failure{FC_EINVAL, "ring width " + std::to_string(o.ring_px) +
                                     " px is outside 1..8 (0: automatic)"};
    if (o.threads < 0 || o.threads > 1024)
        throw failure{FC_EINVAL, "threads " + std::to_string(o.threads) + " is outside 0..1024"};
    if ((unsigned)o.lighting > 2u || (unsigned)o.split > 2u || (unsigned)o.edge_select > 2u ||
        (unsigned)o.luma_edges > 2u)
        throw failure{FC_EINVAL, "unknown stage switch value"};
}

void quiet_opencv()
{
    static std::once_flag once;
    std::call_once(once,
                   [] { cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT); });
    fc_img::use_huge_pages();
}

fc_status fail(fc_error *err, fc_status st, const std::string &msg)
{
    return fc_error_set(err, st, "%s", msg.c_str());
}

fc_status measure_mat(const cv::Mat &m, const fc_image_options *opt, fc_image_result **out,
                      fc_error *err, double decode_s, bool owned,
                      fc_img::chroma_sampling chroma = {})
{
    fc_image_options o;
    if (opt)
        o = *opt;
    else
        fc_image_options_default(&o);
    check_options(o);
    fc_image_result *res = new fc_image_result();
    std::memset(&res->rep, 0, sizeof res->rep);
    try {
        run(m, o, *res, o.want_overlay != 0, chroma);
        res->rep.seconds_decode = decode_s;
        if (o.want_overlay)
            res->image = owned ? m : m.clone();
    } catch (...) {
        delete res;
        throw;
    }
    *out = res;
    (void)err;
    return FC_OK;
}

} // namespace

extern "C" {

void fc_image_options_default(fc_image_options *opt)
{
    if (!opt)
        return;
    std::memset(opt, 0, sizeof *opt);
    opt->max_pixels = 250000000ull;
    opt->threshold = -1;
    opt->min_area_px = 20;
    opt->lighting = FC_IMAGE_AUTO;
    opt->split = FC_IMAGE_AUTO;
    opt->edge_select = FC_IMAGE_AUTO;
    opt->luma_edges = FC_IMAGE_AUTO;
    opt->keep_border = 0;
    opt->subpixel = 1;
    opt->curvature = 1;
    opt->ring_px = 0;
    opt->threads = 0;
    opt->want_overlay = 0;
    opt->want_outlines = 0;
}

fc_status fc_image_measure_file(const char *path, const fc_image_options *opt,
                                fc_image_result **out, fc_error *err)
{
    if (!path || !out)
        return fc_error_set(err, FC_EINVAL, "fc_image_measure_file: NULL argument");
    *out = nullptr;
    try {
        quiet_opencv();
        fc_image_options o;
        if (opt)
            o = *opt;
        else
            fc_image_options_default(&o);
        check_options(o);
        int64 t0 = cv::getTickCount();
        cv::Mat m;
        fc_img::chroma_sampling chroma;
        {
            fc_img::file_bytes f(path);
            m = fc_img::decode(f.view(), path, o.max_pixels, o.threads, &chroma);
        }
        double dec = seconds_since(t0);
        return measure_mat(m, &o, out, err, dec, true, chroma);
    } catch (const failure &f) {
        return fail(err, f.status, f.msg);
    } catch (const std::bad_alloc &) {
        return fc_error_set(err, FC_ENOMEM, "%s: out of memory", path);
    } catch (const cv::Exception &e) {
        return fc_error_set(err, FC_EINTERNAL, "%s: OpenCV error: %s", path, e.what());
    } catch (...) {
        return fc_error_set(err, FC_EINTERNAL, "%s: unexpected error", path);
    }
}

fc_status fc_image_measure_view(const fc_image_view *v, const fc_image_options *opt,
                                fc_image_result **out, fc_error *err)
{
    if (!v || !out || !v->data)
        return fc_error_set(err, FC_EINVAL, "fc_image_measure_view: NULL argument");
    *out = nullptr;
    if (v->width <= 0 || v->height <= 0)
        return fc_error_set(err, FC_EINVAL, "image view: size %d x %d is not positive", v->width,
                            v->height);
    if (v->channels != 1 && v->channels != 3 && v->channels != 4)
        return fc_error_set(err, FC_EINVAL, "image view: %d channels (give 1, 3 or 4)",
                            v->channels);
    if (v->depth_bits != 8 && v->depth_bits != 16)
        return fc_error_set(err, FC_EINVAL, "image view: %d bits per sample (give 8 or 16)",
                            v->depth_bits);
    size_t rowb = (size_t)v->width * v->channels * (v->depth_bits / 8);
    if (v->stride < rowb)
        return fc_error_set(err, FC_EINVAL, "image view: stride %zu is below the row size %zu",
                            v->stride, rowb);
    if (v->stride % (size_t)(v->depth_bits / 8))
        return fc_error_set(err, FC_EINVAL,
                            "image view: stride %zu is not a multiple of the %d-byte sample",
                            v->stride, v->depth_bits / 8);
    try {
        quiet_opencv();
        unsigned long long maxpx = opt ? opt->max_pixels : 250000000ull;
        if ((unsigned long long)v->width * (unsigned long long)v->height > maxpx)
            return fc_error_set(err, FC_ELIMIT,
                                "image view: %d x %d pixels exceeds the limit of %llu", v->width,
                                v->height, maxpx);
        int type = CV_MAKETYPE(v->depth_bits == 16 ? CV_16U : CV_8U, v->channels);
        cv::Mat m(v->height, v->width, type, const_cast<void *>(v->data), v->stride);
        return measure_mat(m, opt, out, err, 0.0, false);
    } catch (const failure &f) {
        return fail(err, f.status, f.msg);
    } catch (const std::bad_alloc &) {
        return fc_error_set(err, FC_ENOMEM, "image view: out of memory");
    } catch (const cv::Exception &e) {
        return fc_error_set(err, FC_EINTERNAL, "image view: OpenCV error: %s", e.what());
    } catch (...) {
        return fc_error_set(err, FC_EINTERNAL, "image view: unexpected error");
    }
}

size_t fc_image_result_count(const fc_image_result *res)
{
    return res ? res->particles.size() : 0;
}

const fc_particle *fc_image_result_particles(const fc_image_result *res)
{
    return res && !res->particles.empty() ? res->particles.data() : nullptr;
}

size_t fc_image_result_outline(const fc_image_result *res, size_t i, const double **xy)
{
    if (xy)
        *xy = nullptr;
    if (!res || i >= res->outlines.size() || res->outlines[i].empty())
        return 0;
    if (xy)
        *xy = res->outlines[i].data();
    return res->outlines[i].size() / 2;
}

const fc_image_report *fc_image_result_report(const fc_image_result *res)
{
    return res ? &res->rep : nullptr;
}

fc_status fc_image_overlay_png(const fc_image_result *res, unsigned char **png, size_t *len,
                               fc_error *err)
{
    if (!res || !png || !len)
        return fc_error_set(err, FC_EINVAL, "fc_image_overlay_png: NULL argument");
    *png = nullptr;
    *len = 0;
    if (res->image.empty())
        return fc_error_set(err, FC_EINVAL, "overlay: the image was measured without want_overlay");
    try {
        cv::Mat o;
        const cv::Mat &im = res->image;
        if (im.depth() == CV_16U)
            im.convertTo(o, CV_8U, 1.0 / 257.0);
        else
            o = im.clone();
        if (o.channels() == 1)
            cv::cvtColor(o, o, cv::COLOR_GRAY2BGR);
        else if (o.channels() == 4)
            cv::cvtColor(o, o, cv::COLOR_BGRA2BGR);
        int th = std::max(1, o.cols / 2000);
        cv::drawContours(o, res->small, -1, cv::Scalar(0, 0, 255), th);
        cv::drawContours(o, res->border, -1, cv::Scalar(0, 165, 255), th);
        for (const auto &c : res->cuts)
            cv::line(o, c.first, c.second, cv::Scalar(255, 0, 255), th);
        double fs = std::max(0.3, o.cols / 3000.0);
        for (size_t i = 0; i < res->hulls.size(); i++) {
            std::vector<cv::Point> h;
            for (const cv::Point2f &q : res->hulls[i])
                h.push_back(cv::Point((int)std::lround((q.x - 0.5) * 16),
                                      (int)std::lround((q.y - 0.5) * 16)));
            if (h.size() >= 2)
                cv::polylines(o, std::vector<std::vector<cv::Point>>(1, h), true,
                              cv::Scalar(0, 200, 0), th, cv::LINE_AA, 4);
            const fc_particle &p = res->particles[i];
            cv::putText(o, std::to_string(i + 1), cv::Point((int)p.cx_px - 4, (int)p.cy_px + 4),
                        cv::FONT_HERSHEY_SIMPLEX, fs, cv::Scalar(255, 255, 0), th, cv::LINE_AA);
        }
        std::vector<unsigned char> buf = fc_img::encode_png(o);
        unsigned char *b = (unsigned char *)std::malloc(buf.size());
        if (!b)
            return fc_error_set(err, FC_ENOMEM, "overlay: out of memory");
        std::memcpy(b, buf.data(), buf.size());
        *png = b;
        *len = buf.size();
        return FC_OK;
    } catch (const std::bad_alloc &) {
        return fc_error_set(err, FC_ENOMEM, "overlay: out of memory");
    } catch (const failure &f) {
        return fc_error_set(err, f.status, "overlay: %s", f.msg.c_str());
    } catch (const cv::Exception &e) {
        return fc_error_set(err, FC_EINTERNAL, "overlay: OpenCV error: %s", e.what());
    } catch (...) {
        return fc_error_set(err, FC_EINTERNAL, "overlay: unexpected error");
    }
}

void fc_image_result_free(fc_image_result *res)
{
    delete res;
}

} /* extern "C" */

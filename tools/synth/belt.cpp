/* feedcov_belt_synth: a camera frame of a belt fed at random, with the exact truth.
 * GPL-3.0-or-later.
 *
 * The particles are deposited by the simulator (fc_simulate_patch, include/feedcov/simulate.h):
 * M convex particles (ellipses and discs of lognormal area and shape factor, rectangles,
 * regular polygons) dropped at random on a torus of the frame's size, each with its exact
 * free / sticking / covered state. The frame is the torus, each particle drawn with its
 * periodic images, so it is a window of a stationary random deposit: particles cut by the
 * frame's edges reappear at the opposite edge. Each pixel is rendered in linear light from
 * the exact area of each particle inside it (polygon clipping, a box filter), later particles
 * over earlier ones; particles of many colours, a share of them dark, on a dark belt with a
 * fine texture; then the camera: Gaussian defocus blur, Poisson-Gaussian sensor noise, the
 * sRGB tone curve, 8 bits, JPEG (or PNG).
 *
 * Usage: feedcov_belt_synth -o frame.jpg --omega W --particles M [--seed S] [--width PX]
 *        [--height PX] [--blur SIGMA] [--noise F] [--quality Q] [--dark F] [--truth FILE.csv]
 * (--truth: one row per particle, in drop order: state (0 free, 1 sticking, 2 covered),
 * area, centroid and bounding box in px, unwrapped: the frame holds it modulo W, H)
 * Prints one JSON line of truth: omega (total particle area / frame area), covered (the
 * rendered union's share of the frame, before the camera), rho_free (free
 * particles' area / frame area), n_free, and rho_free_inner / n_free_inner (the free
 * particles not cut by the frame edges with Miles-Lantuejoul weights of their bounding
 * boxes: what a frame can see of them, measured perfectly). */
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "feedcov/simulate.h"
#include "geometry.hpp"

namespace
{

using namespace fc_geom;

[[noreturn]] void die(const std::string &m)
{
    std::fprintf(stderr, "feedcov_belt_synth: %s\n", m.c_str());
    std::exit(2);
}

double srgb_to_lin(double v)
{
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}
double lin_to_srgb(double v)
{
    v = std::min(1.0, std::max(0.0, v));
    return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
}
void hsv_rgb(double h, double s, double v, double *rgb)
{
    h = std::fmod(h, 360.0) / 60;
    int i = (int)h;
    double f = h - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
    double r[6] = {v, q, p, p, t, v}, g[6] = {t, v, v, q, p, p}, b[6] = {p, p, t, v, v, q};
    rgb[0] = r[i % 6];
    rgb[1] = g[i % 6];
    rgb[2] = b[i % 6];
}

struct args {
    std::string out, truth;
    double omega = 0.3, blur = 1.0, noise = 1.0, dark = 0.3;
    size_t particles = 1000;
    int width = 1600, height = 1200, quality = 90;
    unsigned long long seed = 1;
};

args parse(int argc, char **argv)
{
    args a;
    for (int i = 1; i < argc; i++) {
        std::string k = argv[i];
        if (i + 1 >= argc)
            die("option " + k + " needs a value");
        const char *v = argv[++i];
        if (k == "-o")
            a.out = v;
        else if (k == "--omega")
            a.omega = std::atof(v);
        else if (k == "--particles")
            a.particles = (size_t)std::atoll(v);
        else if (k == "--seed")
            a.seed = std::strtoull(v, nullptr, 10);
        else if (k == "--width")
            a.width = std::atoi(v);
        else if (k == "--height")
            a.height = std::atoi(v);
        else if (k == "--blur")
            a.blur = std::atof(v);
        else if (k == "--noise")
            a.noise = std::atof(v);
        else if (k == "--quality")
            a.quality = std::atoi(v);
        else if (k == "--truth")
            a.truth = v;
        else if (k == "--dark")
            a.dark = std::atof(v);
        else
            die("unknown option " + k);
    }
    if (a.out.empty() || !(a.omega > 0) || a.particles < 1 || a.width < 64 || a.height < 64)
        die("usage: -o FILE --omega W --particles M [--seed S] [--width PX] [--height PX] "
            "[--blur S] [--noise F] [--quality Q] [--dark F]");
    return a;
}

/* The particle types: ellipses and discs (lognormal area and shape factor), rectangles and
 * regular polygons, areas in units of the mean area of the ellipses (e^(mu + sigma^2/2)). */
std::vector<fc_shape *> make_types(unsigned long long seed)
{
    const size_t NE = 120, NR = 40, NP = 40;
    std::vector<fc_shape *> t(NE, nullptr);
    fc_error err;
    const double sa = 0.5;
    if (fc_shapes_lognormal(-sa * sa / 2, sa, std::log(0.08), 0.6, NE, 64, seed, t.data(), &err) !=
        FC_OK)
        die(err.msg);
    std::mt19937_64 g(seed ^ 0x9e3779b97f4a7c15ull);
    std::lognormal_distribution<double> area(-sa * sa / 2, sa);
    std::uniform_real_distribution<double> U(0, 1);
    for (size_t i = 0; i < NR; i++) {
        const double A = area(g), asp = 1 + 1.5 * U(g);
        fc_shape *s = nullptr;
        if (fc_shape_rect(std::sqrt(A * asp), std::sqrt(A / asp), &s, &err) != FC_OK)
            die(err.msg);
        t.push_back(s);
    }
    for (size_t i = 0; i < NP; i++) {
        const double A = area(g);
        const size_t n = 5 + (size_t)(U(g) * 4);
        /* area of the regular n-gon of circumradius r: n r^2 sin(2 pi / n) / 2 */
        const double r = std::sqrt(2 * A / (n * std::sin(2 * PI / n)));
        fc_shape *s = nullptr;
        if (fc_shape_regular(n, r, &s, &err) != FC_OK)
            die(err.msg);
        t.push_back(s);
    }
    return t;
}

/* A type's outline in its body frame (a disc as a 128-gon). */
poly body(const fc_shape *s)
{
    poly p;
    double r = 0;
    if (fc_shape_is_disc(s, &r)) {
        for (int i = 0; i < 128; i++)
            p.push_back({r * std::cos(2 * PI * i / 128), r * std::sin(2 * PI * i / 128)});
        return p;
    }
    const double *xy = nullptr;
    const size_t n = fc_shape_vertices(s, &xy);
    for (size_t i = 0; i < n; i++)
        p.push_back({xy[2 * i], xy[2 * i + 1]});
    return p;
}

} // namespace

int main(int argc, char **argv)
{
    const args a = parse(argc, argv);
    std::vector<fc_shape *> types = make_types(a.seed);
    fc_simulate_options so;
    fc_simulate_options_default(&so);
    so.drops = a.particles;
    so.omega_max = a.omega;
    so.aspect = (double)a.width / a.height;
    so.seed = a.seed;
    fc_sim_particle *pp = nullptr;
    double pw = 0, ph = 0;
    fc_error err;
    if (fc_simulate_patch(types.size(), types.data(), nullptr, &so, a.particles, &pp, &pw, &ph,
                          &err) != FC_OK)
        die(err.msg);
    const int W = a.width, H = a.height;
    const double k = W / pw; /* px per shape unit */
    std::vector<poly> bodies;
    for (fc_shape *s : types)
        bodies.push_back(body(s));

    std::mt19937_64 g(a.seed * 7919 + 17);
    std::uniform_real_distribution<double> U(0, 1);
    std::normal_distribution<double> N(0, 1);
    /* the belt: dark grey-blue with a fine grain (linear light) */
    const double belt[3] = {srgb_to_lin(34 / 255.0), srgb_to_lin(32 / 255.0),
                            srgb_to_lin(30 / 255.0)}; /* B, G, R */
    cv::Mat img(H, W, CV_32FC3), uni(H, W, CV_32F, cv::Scalar(0));
    for (int y = 0; y < H; y++) {
        float *r = img.ptr<float>(y);
        for (int x = 0; x < W; x++) {
            const double f = 1 + 0.04 * N(g);
            for (int c = 0; c < 3; c++)
                r[3 * x + c] = (float)(belt[c] * f);
        }
    }
    double area_sum = 0, free_sum = 0, inner_area = 0, inner_n = 0;
    size_t n_free = 0;
    FILE *tf = a.truth.empty() ? nullptr : std::fopen(a.truth.c_str(), "w");
    if (!a.truth.empty() && !tf)
        die("cannot write " + a.truth);
    if (tf)
        std::fprintf(tf, "state,area,cx,cy,x0,y0,x1,y1\n");
    for (size_t i = 0; i < a.particles; i++) {
        const fc_sim_particle &q = pp[i];
        poly p = bodies[q.type];
        for (pt &v : p) {
            const double x = v.x * q.c - v.y * q.s, y = v.x * q.s + v.y * q.c;
            v = {k * (x + q.x), k * (y + q.y)};
        }
        const double A = std::fabs(shoelace(p));
        area_sum += A;
        double x0, y0, x1, y1;
        bbox(p, x0, y0, x1, y1);
        if (q.state == FC_SIM_FREE) {
            free_sum += A;
            n_free++;
            if (x0 >= 0 && y0 >= 0 && x1 <= W && y1 <= H) {
                const double bw = x1 - x0, bh = y1 - y0;
                const double wgt = (double)W * H / ((W - bw) * (H - bh));
                inner_area += wgt * A;
                inner_n += wgt;
            }
        }
        if (tf) {
            const pt c = centroid(p);
            std::fprintf(tf, "%u,%.4f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n", q.state, A, c.x, c.y, x0,
                         y0, x1, y1);
        }
        /* the colour: any hue; a share dark, the rest bright */
        double rgb[3];
        const bool dark = U(g) < a.dark;
        hsv_rgb(360 * U(g), 0.15 + 0.7 * U(g), dark ? 0.28 + 0.15 * U(g) : 0.55 + 0.4 * U(g), rgb);
        const double col[3] = {srgb_to_lin(rgb[2]), srgb_to_lin(rgb[1]), srgb_to_lin(rgb[0])};
        for (int dy = -1; dy <= 1; dy++)
            for (int dx = -1; dx <= 1; dx++) {
                if (x1 + dx * W < 0 || x0 + dx * W > W || y1 + dy * H < 0 || y0 + dy * H > H)
                    continue;
                poly s = p;
                translate(s, dx * W, dy * H);
                coverage(s, W, 0, H, true, [&](int x, int y, double c) {
                    if (c <= 0 || x < 0)
                        return;
                    float *v = img.ptr<float>(y) + 3 * x, *u = uni.ptr<float>(y) + x;
                    *u = (float)(*u + c * (1 - *u));
                    const double f = 1 + 0.03 * N(g);
                    for (int ch = 0; ch < 3; ch++)
                        v[ch] = (float)((1 - c) * v[ch] + c * col[ch] * f);
                });
            }
    }
    free(pp);
    if (tf && std::fclose(tf) != 0)
        die("cannot write " + a.truth);
    for (fc_shape *s : types)
        fc_shape_free(s);
    /* the camera */
    if (a.blur > 0)
        cv::GaussianBlur(img, img, cv::Size(0, 0), a.blur, a.blur, cv::BORDER_REFLECT);
    cv::Mat out(H, W, CV_8UC3);
    for (int y = 0; y < H; y++) {
        const float *r = img.ptr<float>(y);
        unsigned char *o = out.ptr<unsigned char>(y);
        for (int x = 0; x < 3 * W; x++) {
            const double v = r[x], sd = a.noise * std::sqrt(2e-6 + 2e-4 * std::max(v, 0.0));
            o[x] = (unsigned char)std::lround(255 * lin_to_srgb(v + sd * N(g)));
        }
    }
    std::vector<int> prm;
    if (a.out.size() > 4 && (a.out.substr(a.out.size() - 4) == ".jpg"))
        prm = {cv::IMWRITE_JPEG_QUALITY, a.quality};
    if (!cv::imwrite(a.out, out, prm))
        die("cannot write " + a.out);
    const double F = (double)W * H;
    const double covered = cv::sum(uni)[0] / ((double)W * H);
    std::printf("{\"omega\": %.9g, \"covered\": %.9g, \"rho_free\": %.9g, \"n_free\": %zu, "
                "\"rho_free_inner\": %.9g, "
                "\"n_free_inner\": %.9g, \"particles\": %zu, \"mean_area_px\": %.6g}\n",
                area_sum / F, covered, free_sum / F, n_free, inner_area / F, inner_n, a.particles,
                area_sum / a.particles);
    return 0;
}

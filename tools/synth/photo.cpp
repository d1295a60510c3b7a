/* feedcov_photo: photo-like particle scenes with exact ground truth. GPL-3.0-or-later.
 *
 * Convex particles (random polygons, ellipses, rounded stones, elongated chips, irregular
 * flakes) are packed on a tray without overlap, a requested fraction of them in contact,
 * up to a requested plane coverage. Each pixel is rendered in linear light from the exact
 * area of every particle inside it (polygon clipping, a perfect box filter):
 *     pixel = (1 - sum a_i) T(x) + sum a_i P_i(x),
 * T the tray (colour, texture at two scales and a mottle, cast shadows) and P_i particle
 * i's colour at the pixel centre (base colour, grain and blotch texture, dome shading,
 * specular spots, rim, translucency), then illumination (vignetting, a gradient), defocus
 * blur, Poisson-Gaussian sensor noise, the sRGB tone curve, 8 bits and JPEG or PNG. So the
 * truth (shoelace area, centroid, hull perimeter) is exact for what is drawn, and nothing
 * but the particles' outlines (not the shadows) changes it.
 *
 * Usage: feedcov_photo -o scene.jpg -t truth.csv [-l labels.png] [options], see --help. */
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "geometry.hpp"

namespace
{

using namespace fc_geom;

[[noreturn]] __attribute__((format(printf, 1, 2))) void die(const char *fmt, ...)
{
    std::va_list ap;
    va_start(ap, fmt);
    std::fputs("feedcov_photo: ", stderr);
    std::vfprintf(stderr, fmt, ap);
    va_end(ap);
    std::fputc('\n', stderr);
    std::exit(2);
}

/* ---- random numbers: std::mt19937_64 (fully specified) and our own distributions ---- */

uint64_t mix64(uint64_t z)
{
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}
uint64_t key(uint64_t a, uint64_t b)
{
    return mix64(a * 0x2545f4914f6cdd1dull + mix64(b));
}

struct rng_t {
    std::mt19937_64 g;
    bool has = false;
    double spare = 0;
    explicit rng_t(uint64_t s) : g(s) {}
    double U() /* [0, 1) */
    {
        return (double)(g() >> 11) * 0x1.0p-53;
    }
    double N() /* standard normal, Box-Muller */
    {
        if (has) {
            has = false;
            return spare;
        }
        double u1 = ((double)(g() >> 11) + 1) * 0x1.0p-53, u2 = U();
        double r = std::sqrt(-2 * std::log(u1));
        spare = r * std::sin(2 * PI * u2);
        has = true;
        return r * std::cos(2 * PI * u2);
    }
    int I(int n) /* 0 .. n-1 */
    {
        return std::min(n - 1, (int)(U() * n));
    }
    double range(double a, double b)
    {
        return a + (b - a) * U();
    }
};

/* Two standard normals from a counter (noise fields, computed in parallel). */
void normal2(uint64_t k, double &a, double &b)
{
    uint64_t h1 = mix64(k), h2 = mix64(k ^ 0x5851f42d4c957f2dull);
    double u1 = ((double)(h1 >> 11) + 1) * 0x1.0p-53, u2 = (double)(h2 >> 11) * 0x1.0p-53;
    double r = std::sqrt(-2 * std::log(u1));
    a = r * std::cos(2 * PI * u2);
    b = r * std::sin(2 * PI * u2);
}

/* ---- colour ---- */

double srgb_to_lin(double v) /* v in 0..1 */
{
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}
double lin_to_srgb(double v)
{
    v = std::min(1.0, std::max(0.0, v));
    return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
}
/* HSV (h in degrees, s, v in 0..1) to sRGB 0..1 */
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

/* ---- shapes ---- */

enum { SH_POLYGON, SH_ELLIPSE, SH_STONE, SH_CHIP, SH_FLAKE, SH_N };
const char *const shape_names[SH_N] = {"polygon", "ellipse", "stone", "chip", "flake"};

/* A shape of the kind given with the area given, its centroid at the origin. */
poly photo_shape(rng_t &r, int shape, double area)
{
    auto U = [&]() { return r.U(); };
    poly p;
    if (shape == SH_POLYGON)
        p = make_shape(U, 0, area);
    else if (shape == SH_ELLIPSE) {
        /* as many vertices as keep the 256-gon's sagitta below 0.01 px */
        double rmax = std::sqrt(area * 3 / PI);
        int n = (int)std::ceil(PI * std::sqrt(50 * rmax) / 8) * 8;
        p = make_shape(U, 1, area, std::min(256, std::max(64, n)));
    } else if (shape == SH_STONE) {
        /* a random convex polygon with rounded corners (Minkowski sum with a disc) */
        poly b = random_convex(U, 1 + 0.7 * r.U());
        double a0 = std::fabs(shoelace(b)), r0 = std::sqrt(a0 / PI);
        double rr = (0.2 + 0.45 * r.U()) * r0;
        double s = std::sqrt(area / (a0 + perimeter(b) * rr + PI * rr * rr));
        p = round_corners(b, rr, 0.01 / s);
        place_shape(p, 2 * PI * r.U(), area);
    } else if (shape == SH_CHIP) {
        /* elongated, aspect 2-4: an irregular quadrilateral or hexagon */
        double A = 2 + 2 * r.U(), sk = 0.5 * (r.U() - 0.5);
        for (;;) {
            poly q;
            if (r.U() < 0.5) {
                double c[4][2] = {{A, 1}, {-A, 1}, {-A, -1}, {A, -1}};
                for (auto &v : c)
                    q.push_back({v[0] + 0.3 * (r.U() - 0.5) * A, v[1] + 0.3 * (r.U() - 0.5)});
            } else {
                double k = 0.55 + 0.3 * r.U();
                double c[6][2] = {{A, 0},  {A * k, 1},   {-A * k, 1},
                                  {-A, 0}, {-A * k, -1}, {A * k, -1}};
                for (auto &v : c)
                    q.push_back({v[0] + 0.25 * (r.U() - 0.5) * A, v[1] + 0.35 * (r.U() - 0.5)});
            }
            for (pt &v : q)
                v.x += sk * v.y * A * 0.3;
            q = hull(q);
            if (q.size() >= 4) {
                p = q;
                break;
            }
        }
        place_shape(p, 2 * PI * r.U(), area);
    } else {
        /* flake: an irregular convex polygon, 6-12 points at random radii */
        int n = 6 + r.I(7);
        double asp = 1 + 0.8 * r.U();
        for (;;) {
            std::vector<double> ang;
            for (int i = 0; i < n; i++)
                ang.push_back(2 * PI * r.U());
            std::sort(ang.begin(), ang.end());
            double maxgap = 0;
            for (int i = 0; i < n; i++)
                maxgap = std::max(maxgap, (i + 1 < n ? ang[i + 1] : ang[0] + 2 * PI) - ang[i]);
            poly q;
            for (double a : ang) {
                double rad = 1 - 0.4 * r.U();
                q.push_back({rad * std::cos(a) * asp, rad * std::sin(a)});
            }
            if (maxgap > 0.6 * PI)
                continue;
            q = hull(q);
            if (q.size() >= 4) {
                p = q;
                break;
            }
        }
        place_shape(p, 2 * PI * r.U(), area);
    }
    pt c = centroid(p);
    translate(p, -c.x, -c.y);
    return p;
}

/* ---- materials and kinds ---- */

struct material {
    const char *name = "";
    double weight = 1;
    double rgb[3] = {128, 128, 128}; /* sRGB 0..255 */
    bool hsv = false;                /* colour drawn in HSV from the ranges below */
    double h0 = 0, h1 = 360, s0 = 0, s1 = 1, v0 = 0, v1 = 1;
    bool tray_like = false; /* colour = the tray's times bright */
    double bright = 1, bright_sd = 0.15, chroma_sd = 0.03;
    double shapes[SH_N] = {1, 0, 0, 0, 0};
    double height = 0.3;      /* height / sqrt(area) */
    double pk = 2, pm = 2;    /* dome profile h = H (1 - rho^pk)^(1/pm) */
    double top = 0.85;        /* outline at the top, relative (for the shadow) */
    double shading = 0.8;     /* amplitude of the shading */
    double tilt = 0.03;       /* sd of a planar tilt (slope) */
    double grain = 0.05;      /* fine texture, relative sd */
    double blotch = 0.08;     /* coarse texture */
    double streak = 0;        /* texture stretched along the long axis (wood) */
    double chroma = 0.02;     /* colour texture */
    bool shiny = false;       /* may get a specular spot (--specular of them) */
    double glare = 0;         /* probability that the spot is a broad glare (flat) */
    double spec_amp = 1;      /* strength of the spot */
    bool translucent = false; /* may be translucent (--translucent of them) */
    double rim = 0;           /* probability of a darker rim */
};

struct kind_preset {
    const char *name = "", *desc = "";
    double coverage = 0.3, touching = 0.5, approach = 0.2;
    double tray[3] = {200, 200, 200}; /* sRGB 0..255 */
    double tray_texture = 0.03;
    bool belt = false; /* tray texture streaked along x */
    double vignette = 0.15, lighting = 0.06;
    double shadow = 0.5, azimuth = 135, elevation = 45;
    double specular = 0.2, translucent = 0;
    std::vector<material> mats;
};

kind_preset preset(const char *name, const char *desc, double coverage, double r, double g,
                   double b)
{
    kind_preset k;
    k.name = name;
    k.desc = desc;
    k.coverage = coverage;
    k.tray[0] = r;
    k.tray[1] = g;
    k.tray[2] = b;
    return k;
}

material mat(const char *name, double w, double r, double g, double b)
{
    material m;
    m.name = name;
    m.weight = w;
    m.rgb[0] = r;
    m.rgb[1] = g;
    m.rgb[2] = b;
    return m;
}
void shapes(material &m, double poly, double ell, double stone, double chip, double flake)
{
    double s[SH_N] = {poly, ell, stone, chip, flake};
    std::copy(s, s + SH_N, m.shapes);
}

material stone(const char *name, double w, double r, double g, double b)
{
    material m = mat(name, w, r, g, b);
    shapes(m, 0.3, 0.05, 0.65, 0, 0);
    m.bright_sd = 0.18;
    m.height = 0.32;
    m.pk = 2.2;
    m.pm = 2.2;
    m.shading = 0.85;
    m.grain = 0.07;
    m.blotch = 0.10;
    m.chroma = 0.012;
    m.rim = 0;
    m.spec_amp = 0.6;
    return m;
}
material wood(const char *name, double w, double r, double g, double b)
{
    material m = mat(name, w, r, g, b);
    shapes(m, 0.1, 0, 0, 0.75, 0.15);
    m.bright_sd = 0.15;
    m.chroma_sd = 0.05;
    m.height = 0.12;
    m.pk = 3;
    m.pm = 1.5;
    m.top = 1;
    m.shading = 0.6;
    m.tilt = 0.06;
    m.grain = 0.05;
    m.blotch = 0.06;
    m.streak = 0.14;
    m.chroma = 0.03;
    m.rim = 0.6;
    return m;
}
material plastic(const char *name, double w, double r, double g, double b)
{
    material m = mat(name, w, r, g, b);
    shapes(m, 0.15, 0.05, 0, 0.1, 0.7);
    m.bright_sd = 0.08;
    m.chroma_sd = 0.02;
    m.height = 0.035;
    m.pk = 4;
    m.pm = 1;
    m.top = 1;
    m.shading = 0.5;
    m.tilt = 0.12;
    m.grain = 0.02;
    m.blotch = 0.04;
    m.chroma = 0.01;
    m.shiny = true;
    m.glare = 0.5;
    m.rim = 0.3;
    return m;
}
material hsv_plastic(const char *name, double w, double s0, double s1, double v0, double v1)
{
    material m = plastic(name, w, 0, 0, 0);
    m.hsv = true;
    m.s0 = s0;
    m.s1 = s1;
    m.v0 = v0;
    m.v1 = v1;
    return m;
}

std::vector<kind_preset> kind_presets()
{
    std::vector<kind_preset> K;
    {
        kind_preset k = preset("dense", "stone and wood chips, browns and greys, on a light tray",
                               0.50, 206, 204, 199);
        k.approach = 0.5;
        k.vignette = 0.2;
        k.lighting = 0.08;
        k.shadow = 0.65;
        k.elevation = 42;
        k.specular = 0.1;
        k.mats.push_back(stone("grey stone", 0.24, 132, 130, 126));
        k.mats.push_back(stone("dark stone", 0.10, 84, 82, 80));
        k.mats.push_back(stone("brown stone", 0.10, 150, 118, 92));
        k.mats.push_back(wood("wood chip", 0.22, 156, 116, 74));
        k.mats.push_back(wood("dark wood chip", 0.09, 104, 74, 50));
        material pale = stone("pale stone", 0.15, 0, 0, 0);
        pale.tray_like = true;
        pale.bright = 0.94;
        pale.bright_sd = 0.04;
        pale.chroma_sd = 0.01;
        k.mats.push_back(pale);
        material bark = wood("bark", 0.10, 92, 70, 56);
        bark.streak = 0.2;
        bark.grain = 0.09;
        k.mats.push_back(bark);
        for (material &m : k.mats)
            m.shiny = m.streak == 0; /* stones (wet or polished), not wood */
        K.push_back(k);
    }
    {
        kind_preset k = preset("flakes", "plastic flakes of every colour, on a dark belt, flat",
                               0.40, 46, 46, 50);
        k.approach = 0.3;
        k.tray_texture = 0.05;
        k.belt = true;
        k.shadow = 0.25;
        k.specular = 0.4;
        k.translucent = 0.05;
        k.mats.push_back(hsv_plastic("coloured plastic", 0.55, 0.35, 0.85, 0.3, 0.85));
        k.mats.push_back(plastic("white plastic", 0.10, 226, 226, 220));
        k.mats.push_back(plastic("light grey plastic", 0.08, 158, 158, 156));
        k.mats.push_back(plastic("dark grey plastic", 0.18, 64, 64, 68));
        k.mats.push_back(plastic("black plastic", 0.09, 27, 27, 29));
        for (material &m : k.mats)
            m.translucent = true;
        K.push_back(k);
    }
    {
        kind_preset k = preset("pale", "pale, white and translucent flakes, on a light grey tray",
                               0.30, 190, 190, 187);
        k.shadow = 0.45;
        k.specular = 0.15;
        k.translucent = 0.8;
        material w = plastic("white flake", 0.3, 238, 238, 234);
        material c = plastic("cream flake", 0.2, 232, 226, 206);
        material p = hsv_plastic("pastel flake", 0.2, 0.05, 0.22, 0.80, 0.95);
        material t = plastic("milky flake", 0.3, 246, 246, 244);
        t.translucent = true;
        for (material *m : {&w, &c, &p, &t}) {
            shapes(*m, 0.2, 0.1, 0, 0, 0.7);
            m->height = 0.05;
            m->glare = 0.7;
            k.mats.push_back(*m);
        }
        K.push_back(k);
    }
    {
        kind_preset k = preset("lowcontrast", "textured particles in and near the tray's colour",
                               0.30, 178, 170, 156);
        k.tray_texture = 0.04;
        k.shadow = 0.4;
        k.elevation = 50;
        k.specular = 0.05;
        material s = stone("stone", 0.55, 0, 0, 0);
        shapes(s, 0.3, 0.15, 0.4, 0, 0.15);
        s.tray_like = true;
        s.bright = 1.0;
        s.bright_sd = 0.07;
        s.chroma_sd = 0.02;
        s.height = 0.25;
        s.grain = 0.08;
        s.blotch = 0.12;
        s.shiny = true;
        material d = s;
        d.name = "darker stone";
        d.weight = 0.25;
        d.bright = 0.88;
        material l = s;
        l.name = "lighter stone";
        l.weight = 0.2;
        l.bright = 1.1;
        k.mats = {s, d, l};
        K.push_back(k);
    }
    {
        kind_preset k = preset("darkdark",
                               "dark grey, dark brown and black particles, on a dark "
                               "belt",
                               0.35, 40, 40, 43);
        k.approach = 0.3;
        k.tray_texture = 0.05;
        k.belt = true;
        k.azimuth = 120;
        k.elevation = 40;
        k.specular = 0.15;
        k.mats.push_back(stone("dark grey stone", 0.30, 66, 66, 68));
        k.mats.push_back(stone("dark brown stone", 0.25, 74, 55, 43));
        k.mats.push_back(stone("black stone", 0.20, 24, 24, 26));
        k.mats.push_back(stone("charcoal", 0.25, 46, 45, 48));
        for (material &m : k.mats) {
            shapes(m, 0.25, 0.2, 0.4, 0.15, 0);
            m.shiny = true;
        }
        K.push_back(k);
    }
    {
        kind_preset k =
            preset("sparse", "mixed colours and shapes, few, on a light tray", 0.10, 218, 218, 212);
        k.touching = 0.1;
        k.approach = 0;
        k.specular = 0.3;
        k.translucent = 0.3;
        k.elevation = 50;
        k.mats.push_back(stone("grey stone", 0.2, 128, 126, 122));
        k.mats.push_back(stone("brown stone", 0.15, 150, 112, 84));
        k.mats.push_back(wood("wood chip", 0.15, 156, 116, 74));
        material bean = stone("red bean", 0.15, 112, 34, 40);
        shapes(bean, 0, 1, 0, 0, 0);
        bean.height = 0.45;
        bean.pk = 2;
        bean.pm = 2;
        bean.grain = 0.03;
        bean.blotch = 0.05;
        bean.shiny = true;
        bean.spec_amp = 1;
        k.mats.push_back(bean);
        k.mats.push_back(hsv_plastic("coloured plastic", 0.2, 0.4, 0.9, 0.4, 0.9));
        k.mats.push_back(plastic("white plastic", 0.15, 236, 236, 232));
        k.mats.back().translucent = true;
        K.push_back(k);
    }
    return K;
}

/* ---- options ---- */

const double UNSET = -1e300;

struct options {
    const char *out = nullptr, *truth = nullptr, *labels = nullptr, *kind = "dense";
    double seed = 1, width = 1800, height = 1350;
    double coverage = UNSET, touching = UNSET, approach = UNSET, min_gap = 1.0;
    double area_median = 900, area_sigma = 0.8, min_area = 80, max_area = 20000;
    std::string shapes;
    double tray[3] = {UNSET, UNSET, UNSET};
    double tray_texture = UNSET, vignette = UNSET, lighting = UNSET;
    double shadow = UNSET, azimuth = UNSET, elevation = UNSET;
    double height_scale = 1, texture = 1, shading = 1, specular = UNSET, translucent = UNSET;
    double blur = 0.9, noise = 0.01, sharpen = 0, quality = 88, threads = 0;
    bool grey = false, self_check = false, quiet = false;
};

void usage(const std::vector<kind_preset> &K)
{
    std::puts(
        "Usage: feedcov_photo -o scene.jpg|png -t truth.csv [-l labels.png] [options]\n"
        "Photo-like scenes of convex particles on a tray with exact truth.\n"
        "  -o FILE                 the image: JPEG (.jpg, .jpeg) or PNG (.png), by name\n"
        "  -t FILE                 the truth CSV: id,cx,cy,area,hull_perimeter,kind,\n"
        "                          vertices,partner,border,touching\n"
        "  -l FILE                 16-bit PNG of particle ids (largest coverage >= 0.5)\n"
        "  --kind K                scene preset (default dense), see below\n"
        "  --seed S                random seed (default 1)\n"
        "  --width W --height H    image size (default 1800 x 1350; up to 24 Mpx and more)\n"
        "  --coverage F            plane coverage to reach, 0.01 .. 0.75 (kind)\n"
        "  --touching F            fraction of particles touching another (kind)\n"
        "  --approach F            fraction of separate particles moved close to a\n"
        "                          neighbour, denser packing (kind)\n"
        "  --min-gap G             least gap between separate particles, px (default 1)\n"
        "  --area-median A         lognormal area median, px^2 (default 900)\n"
        "  --area-sigma S          sigma of ln(area) (default 0.8)\n"
        "  --min-area A --max-area A  areas outside are drawn again (default 80, 20000)\n"
        "  --shapes LIST           shape weights for all particles, e.g. stone=2,chip=1\n"
        "                          (polygon, ellipse, stone, chip, flake; default: the\n"
        "                          kind's materials')\n"
        "  --tray-colour R,G,B     tray colour, sRGB 0..255 (kind)\n"
        "  --tray-texture A        tray texture, relative sd (kind)\n"
        "  --vignette F            corners darker by F (kind)\n"
        "  --lighting F            linear lighting gradient: darker by F away from the\n"
        "                          light (kind)\n"
        "  --shadow S              cast shadow strength, 0 none .. 1 black (kind)\n"
        "  --light-azimuth DEG     where the light comes from, degrees anticlockwise\n"
        "                          from the right, 90 = from the top (kind)\n"
        "  --light-elevation DEG   light elevation above the tray, 5 .. 90 (kind)\n"
        "  --particle-height F     particle heights (shadow length, shading) times F (1)\n"
        "  --texture A             particle texture amplitudes times A (default 1)\n"
        "  --shading A             3-D shading amplitudes times A (default 1)\n"
        "  --specular F            fraction of shiny particles with a highlight (kind)\n"
        "  --translucent F         fraction of translucent-capable particles that are\n"
        "                          translucent, alpha 0.3-0.7 (kind)\n"
        "  --blur S                defocus blur, Gaussian sigma px (default 0.9)\n"
        "  --noise S               sensor noise sd at mid-grey, fraction of full scale,\n"
        "                          Poisson-Gaussian (default 0.01)\n"
        "  --sharpen A             in-camera unsharp mask amount (default 0)\n"
        "  --quality Q             JPEG quality (default 88; 4:2:0 colour)\n"
        "  --grey                  8-bit grey image (industrial camera)\n"
        "  --threads N             threads (default 0: all cores; any N gives the same bytes)\n"
        "  --self-check            verify the scene (areas, overlaps, gaps, labels)\n"
        "  -q, --quiet             no summary on standard error\n"
        "  -h, --help              this help\n"
        "Kinds (coverage touching approach | tray sRGB texture | vignette lighting |\n"
        "       shadow azimuth elevation | specular translucent):");
    for (const kind_preset &k : K)
        std::printf("  %-12s %.2f %.2f %.2f | %g,%g,%g %.2f%s | %.2f %.2f | %.2f %g %g | %.2f "
                    "%.2f\n               %s\n",
                    k.name, k.coverage, k.touching, k.approach, k.tray[0], k.tray[1], k.tray[2],
                    k.tray_texture, k.belt ? " belt" : "", k.vignette, k.lighting, k.shadow,
                    k.azimuth, k.elevation, k.specular, k.translucent, k.desc);
}

double number(const char *opt, const char *s)
{
    char *end;
    double v = std::strtod(s, &end);
    if (end == s || *end || !std::isfinite(v))
        die("%s: '%s' is not a number", opt, s);
    return v;
}

/* ---- the particles ---- */

struct particle {
    poly p;          /* absolute, positive orientation */
    poly local;      /* about the centroid */
    pt c{0, 0};      /* reference point: the centroid */
    double r = 0;    /* largest distance from c to a vertex */
    double area = 0; /* of the whole polygon */
    double area_in = 0;
    int shape = 0, mat = 0, serial = 0;
    int partner = -1, touching = 0;
    bool border = false;
    /* look */
    double col[3] = {0, 0, 0}; /* linear BGR */
    double alpha = 1, H = 0, pk = 2, pm = 2, shading = 0, tiltx = 0, tilty = 0, top = 0.6;
    double grain = 0, grain_s = 1, blotch = 0, blotch_s = 1, streak = 0, streak_s = 1;
    double chroma = 0, chroma_s = 1, cr = 1, sr = 0, off[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    double spec = 0, spx = 0, spy = 0, spa = 1, spb = 1, spc = 1, sps = 0;
    double rim = 0, rim_w = 1;
    /* gauge function rho(x) = max_j g_j . (x - c): per edge, outward normal / distance */
    std::vector<double> gx, gy, ang;
    int a0 = 0;
    bool fine = false;
};

/* Grid of particle ids over the image: each is listed in the cells its box touches. */
struct grid_t {
    double cell = 64;
    int gw = 0, gh = 0;
    std::vector<std::vector<int>> cells;
    std::vector<int> stamp;
    int stampv = 0;
    void init(int W, int H)
    {
        gw = (int)(W / cell) + 3;
        gh = (int)(H / cell) + 3;
        cells.assign((size_t)gw * gh, {});
    }
    int cx(double v) const
    {
        return std::min(gw - 1, std::max(0, (int)std::floor(v / cell) + 1));
    }
    int cy(double v) const
    {
        return std::min(gh - 1, std::max(0, (int)std::floor(v / cell) + 1));
    }
    void add(int id, const poly &p)
    {
        double x0, y0, x1, y1;
        bbox(p, x0, y0, x1, y1);
        for (int y = cy(y0); y <= cy(y1); y++)
            for (int x = cx(x0); x <= cx(x1); x++)
                cells[(size_t)y * gw + x].push_back(id);
        if (stamp.size() <= (size_t)id)
            stamp.resize((size_t)id + 1, 0);
    }
    void query(double x0, double y0, double x1, double y1, std::vector<int> &out)
    {
        out.clear();
        stampv++;
        for (int y = cy(y0); y <= cy(y1); y++)
            for (int x = cx(x0); x <= cx(x1); x++)
                for (int id : cells[(size_t)y * gw + x])
                    if (stamp[(size_t)id] != stampv) {
                        stamp[(size_t)id] = stampv;
                        out.push_back(id);
                    }
        std::sort(out.begin(), out.end());
    }
};

/* Particles touch when their gap is below CONTACT px. A placement leaves every gap either
 * below 0.8 CONTACT (a contact) or at least --min-gap, so the count is unambiguous. */
const double CONTACT = 0.02;

struct placer {
    int W, H;
    double min_gap;
    std::vector<particle> &ps;
    grid_t grid;
    rng_t &rng;
    std::vector<int> ids;
    std::vector<poly> Ms; /* Minkowski differences with the candidates */
    std::vector<int> mid;

    placer(int w, int h, double g, std::vector<particle> &p, rng_t &r)
        : W(w), H(h), min_gap(g), ps(p), rng(r)
    {
        grid.init(w, h);
    }

    /* the particles within reach of B (radius rb) anywhere on the segment a-b */
    void candidates(const poly &negB, double rb, pt a, pt b)
    {
        double m = rb + min_gap + 1;
        grid.query(std::min(a.x, b.x) - m, std::min(a.y, b.y) - m, std::max(a.x, b.x) + m,
                   std::max(a.y, b.y) + m, ids);
        Ms.clear();
        mid.clear();
        for (int k : ids) {
            const particle &q = ps[(size_t)k];
            if (seg_pt(a, b, q.c) > q.r + rb + min_gap + 1e-6)
                continue;
            Ms.push_back(minkowski(q.p, negB));
            mid.push_back(k);
        }
    }
    double gap(pt v) const
    {
        double g = INFINITY;
        for (const poly &M : Ms)
            g = std::min(g, point_poly_dist(M, v));
        return g;
    }
    bool in_frame(pt v) const
    {
        return v.x >= 0 && v.x <= W && v.y >= 0 && v.y <= H;
    }
    /* checks the final position: no gap in [CONTACT, min_gap); the contacts */
    bool final_check(pt v, std::vector<int> &contacts) const
    {
        contacts.clear();
        for (size_t i = 0; i < Ms.size(); i++) {
            double g = point_poly_dist(Ms[i], v);
            if (g <= 0)
                return false;
            if (g < 0.8 * CONTACT)
                contacts.push_back(mid[i]);
            else if (g < min_gap)
                return false;
        }
        return true;
    }

    /* B (about its centroid, radius rb) moved from outside particle j straight towards it
     * until the gap is below CONTACT. */
    bool touch(const poly &negB, double rb, pt &v, std::vector<int> &contacts, int &partner)
    {
        int j = rng.I((int)ps.size());
        const particle &q = ps[(size_t)j];
        double th = 2 * PI * rng.U();
        pt dir{std::cos(th), std::sin(th)};
        double D = q.r + rb + min_gap + 1;
        pt v0{q.c.x + D * dir.x, q.c.y + D * dir.y}, u{-dir.x, -dir.y};
        candidates(negB, rb, v0, q.c);
        double ts = INFINITY;
        for (const poly &M : Ms) {
            if (point_poly_dist(M, v0) <= 0)
                return false;
            ts = std::min(ts, ray_entry(M, v0, u));
        }
        if (!(ts < INFINITY) || ts < 0)
            return false;
        auto at = [&](double d) { return pt{v0.x + (ts - d) * u.x, v0.y + (ts - d) * u.y}; };
        /* back off by d from the first contact: gap(d) grows with d; bisection to a gap in
         * [0.25, 0.6) CONTACT */
        const double glo = 0.25 * CONTACT, ghi = 0.6 * CONTACT;
        double lo = 0, hi = ghi;
        while (gap(at(hi)) < ghi && hi < ts)
            hi *= 2;
        double d = hi, g = gap(at(hi));
        for (int it = 0; it < 80 && !(g >= glo && g < ghi); it++) {
            d = (lo + hi) / 2;
            g = gap(at(d));
            if (g < glo)
                lo = d;
            else
                hi = d;
        }
        if (!(g >= glo && g < ghi))
            return false;
        v = at(d);
        if (!in_frame(v) || !final_check(v, contacts) || contacts.empty())
            return false;
        partner =
            std::find(contacts.begin(), contacts.end(), j) != contacts.end() ? j : contacts[0];
        return true;
    }

    /* B at a random free position, at least min_gap from every particle; with approach,
     * then moved towards its nearest neighbour until the gap is about target. */
    bool free_place(const poly &negB, double rb, bool approach, double target, pt &v)
    {
        v = {W * rng.U(), H * rng.U()};
        candidates(negB, rb, v, v);
        for (const poly &M : Ms)
            if (point_poly_dist(M, v) < min_gap)
                return false;
        if (!approach || ps.empty())
            return true;
        /* the nearest neighbour by bounding circles, within 2 rb + 60 px */
        double R = 2 * rb + 60;
        grid.query(v.x - R, v.y - R, v.x + R, v.y + R, ids);
        int j = -1;
        double best = INFINITY;
        for (int k : ids) {
            const particle &q = ps[(size_t)k];
            double e = std::hypot(q.c.x - v.x, q.c.y - v.y) - q.r;
            if (e < best) {
                best = e;
                j = k;
            }
        }
        if (j < 0)
            return true;
        pt cj = ps[(size_t)j].c;
        double L = std::hypot(cj.x - v.x, cj.y - v.y);
        if (L <= 0)
            return true;
        pt u{(cj.x - v.x) / L, (cj.y - v.y) / L}, v0 = v;
        candidates(negB, rb, v0, cj);
        double ts = INFINITY;
        for (const poly &M : Ms)
            ts = std::min(ts, ray_entry(M, v0, u));
        if (!(ts < INFINITY))
            return true; /* stays where it is (at least min_gap from all) */
        auto at = [&](double t) { return pt{v0.x + t * u.x, v0.y + t * u.y}; };
        if (gap(v0) < target)
            return true;
        double lo = 0, hi = ts;
        for (int it = 0; it < 40; it++) {
            double m = (lo + hi) / 2;
            (gap(at(m)) >= target ? lo : hi) = m;
        }
        pt w = at(lo);
        if (in_frame(w) && gap(w) >= min_gap)
            v = w; /* else it stays where it was */
        return true;
    }
};

/* ---- tileable noise textures ---- */

struct texture {
    static const int N = 512;
    std::vector<float> v;
    void make(uint64_t seed, double sigma)
    {
        cv::Mat w(N, N, CV_32F);
        for (int i = 0; i < N * N; i += 2) {
            double a, b;
            normal2(key(seed, (uint64_t)i), a, b);
            w.at<float>(i / N, i % N) = (float)a;
            w.at<float>((i + 1) / N, (i + 1) % N) = (float)b;
        }
        int pad = (int)std::ceil(4 * sigma) + 2;
        cv::Mat big, bl;
        cv::copyMakeBorder(w, big, pad, pad, pad, pad, cv::BORDER_WRAP);
        cv::GaussianBlur(big, bl, cv::Size(0, 0), sigma, sigma, cv::BORDER_REFLECT);
        double s = 0, s2 = 0;
        v.resize((size_t)N * N);
        for (int y = 0; y < N; y++)
            for (int x = 0; x < N; x++) {
                double q = bl.at<float>(y + pad, x + pad);
                v[(size_t)y * N + x] = (float)q;
                s += q;
                s2 += q * q;
            }
        double m = s / (N * N), sd = std::sqrt(std::max(1e-30, s2 / (N * N) - m * m));
        for (float &q : v)
            q = (float)((q - m) / sd);
    }
    double at(double x, double y) const
    {
        double fx = std::floor(x), fy = std::floor(y);
        long long ix = (long long)fx, iy = (long long)fy;
        double tx = x - fx, ty = y - fy;
        int x0 = (int)(ix & (N - 1)), y0 = (int)(iy & (N - 1));
        int x1 = (x0 + 1) & (N - 1), y1 = (y0 + 1) & (N - 1);
        const float *r0 = &v[(size_t)y0 * N], *r1 = &v[(size_t)y1 * N];
        return (1 - ty) * ((1 - tx) * r0[x0] + tx * r0[x1]) +
               ty * ((1 - tx) * r1[x0] + tx * r1[x1]);
    }
};

/* A band-limited noise field of the image size, unit sd: white noise at 1/down of the
 * resolution, Gaussian-filtered (sigma sx, sy in its pixels), resized up (bicubic). */
cv::Mat noise_field(uint64_t seed, int W, int H, int down, double sx, double sy)
{
    int w = (W + down - 1) / down + 4, h = (H + down - 1) / down + 4;
    cv::Mat n(h, w, CV_32F);
    cv::parallel_for_(cv::Range(0, h), [&](const cv::Range &r) {
        for (int y = r.start; y < r.end; y++) {
            float *row = n.ptr<float>(y);
            for (int x = 0; x < w; x += 2) {
                double a, b;
                normal2(key(seed, (uint64_t)y * (uint64_t)(w + 1) + (uint64_t)x), a, b);
                row[x] = (float)a;
                if (x + 1 < w)
                    row[x + 1] = (float)b;
            }
        }
    });
    cv::Mat b;
    cv::GaussianBlur(n, b, cv::Size(0, 0), sx, sy, cv::BORDER_REFLECT);
    /* the sd of Gaussian-filtered unit white noise, from the kernels GaussianBlur uses */
    auto ksq = [](double s) {
        int k = std::max(3, (int)std::lround(s * 4 * 2 + 1) | 1);
        cv::Mat g = cv::getGaussianKernel(k, s, CV_64F);
        return g.dot(g);
    };
    b *= 1.0 / std::sqrt(ksq(sx) * ksq(sy));
    if (down == 1)
        return b(cv::Rect(0, 0, W, H)).clone();
    cv::Mat up;
    cv::resize(b, up, cv::Size(w * down, h * down), 0, 0, cv::INTER_CUBIC);
    return up(cv::Rect(down, down, W, H)).clone();
}

/* ---- per-pixel particle colour ---- */

struct scene_light {
    double Lx, Ly, Lz; /* towards the light, image axes (y down), z up */
    double amb = 0.35, flat;
};

struct textures {
    texture fine, med, coarse;
};

/* rho (the gauge: 0 at the centroid, 1 on the outline) and its gradient */
inline double gauge(const particle &q, double dx, double dy, double &gxr, double &gyr)
{
    size_t n = q.gx.size();
    if (q.fine) {
        double th = std::atan2(dy, dx);
        size_t k = (size_t)(std::upper_bound(q.ang.begin(), q.ang.end(), th) - q.ang.begin());
        size_t e = ((k == 0 ? n - 1 : k - 1) + (size_t)q.a0) % n;
        gxr = q.gx[e];
        gyr = q.gy[e];
        return gxr * dx + gyr * dy;
    }
    /* soft maximum: the 8-norm of the positive parts */
    double s = 0, sx = 0, sy = 0;
    for (size_t j = 0; j < n; j++) {
        double u = q.gx[j] * dx + q.gy[j] * dy;
        if (u <= 0)
            continue;
        double u2 = u * u, u4 = u2 * u2, u7 = u4 * u2 * u;
        s += u7 * u;
        sx += u7 * q.gx[j];
        sy += u7 * q.gy[j];
    }
    if (s <= 0) {
        gxr = gyr = 0;
        return 0;
    }
    double rho = std::pow(s, 0.125), k = 1 / (s / rho); /* rho^-7 */
    gxr = sx * k;
    gyr = sy * k;
    return rho;
}

inline void particle_colour(const particle &q, const textures &tx, const scene_light &L, double x,
                            double y, const float *tray, double *out)
{
    double dx = x - q.c.x, dy = y - q.c.y, gxr, gyr;
    double rho = gauge(q, dx, dy, gxr, gyr);
    double rc = std::min(0.995, std::max(0.0, rho));
    /* dome h = H (1 - rho^pk)^(1/pm) */
    double shade = 1, rim = 1;
    if (q.H > 0 || q.tiltx != 0 || q.tilty != 0) {
        double rk = std::pow(rc, q.pk);
        double dh = rc > 0 ? -q.H * (q.pk / q.pm) * rk / rc * std::pow(1 - rk, 1 / q.pm - 1) : 0;
        double hx = dh * gxr + q.tiltx, hy = dh * gyr + q.tilty, s = std::hypot(hx, hy);
        const double smax = 3.5;
        if (s > smax) {
            hx *= smax / s;
            hy *= smax / s;
        }
        double nd = std::sqrt(hx * hx + hy * hy + 1);
        double ndl = (-hx * L.Lx - hy * L.Ly + L.Lz) / nd;
        double lam = (L.amb + (1 - L.amb) * std::max(0.0, ndl)) / L.flat;
        shade = std::max(0.05, 1 + q.shading * (lam - 1));
    }
    if (q.rim > 0) {
        double gn = std::hypot(gxr, gyr);
        double d = gn > 0 ? std::max(0.0, 1 - rho) / gn : 1e9;
        rim = 1 - q.rim * std::exp(-d / q.rim_w);
    }
    double lx = dx * q.cr + dy * q.sr, ly = -dx * q.sr + dy * q.cr;
    double lum = 1;
    if (q.grain > 0)
        lum += q.grain * tx.fine.at(lx * q.grain_s + q.off[0], ly * q.grain_s + q.off[1]);
    if (q.blotch > 0)
        lum += q.blotch * tx.coarse.at(lx * q.blotch_s + q.off[2], ly * q.blotch_s + q.off[3]);
    if (q.streak > 0)
        lum += q.streak * tx.med.at(lx * q.streak_s * 0.07 + q.off[4], ly * q.streak_s + q.off[5]);
    lum = std::max(0.15, lum) * shade * rim;
    double sp = 0;
    if (q.spec > 0) {
        double ex = x - q.spx, ey = y - q.spy;
        double a = ex * q.spc + ey * q.sps, b = -ex * q.sps + ey * q.spc;
        sp = q.spec * std::exp(-0.5 * (a * a * q.spa + b * b * q.spb));
    }
    for (int k = 0; k < 3; k++) {
        double ch = 1;
        if (q.chroma > 0)
            ch += q.chroma * tx.med.at(lx * q.chroma_s + q.off[6] + 131 * k,
                                       ly * q.chroma_s + q.off[7] + 71 * k);
        double v = q.col[k] * lum * std::max(0.2, ch);
        v += (1.15 - v) * sp;
        out[k] = q.alpha * v + (1 - q.alpha) * tray[k];
    }
}

/* ---- output ---- */

bool ends_with(const char *s, const char *suf)
{
    size_t a = std::strlen(s), b = std::strlen(suf);
    if (a < b)
        return false;
    for (size_t i = 0; i < b; i++)
        if (std::tolower((unsigned char)s[a - b + i]) != suf[i])
            return false;
    return true;
}

double seconds_since(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

int main(int argc, char **argv)
{
    auto t_start = std::chrono::steady_clock::now();
    std::vector<kind_preset> K = kind_presets();
    options o;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        auto val = [&]() -> const char * {
            if (i + 1 >= argc)
                die("%s needs a value", a);
            return argv[++i];
        };
        auto num = [&](double &v) { v = number(a, val()); };
        if (!std::strcmp(a, "-h") || !std::strcmp(a, "--help")) {
            usage(K);
            return 0;
        } else if (!std::strcmp(a, "-o"))
            o.out = val();
        else if (!std::strcmp(a, "-t"))
            o.truth = val();
        else if (!std::strcmp(a, "-l"))
            o.labels = val();
        else if (!std::strcmp(a, "--kind"))
            o.kind = val();
        else if (!std::strcmp(a, "--seed"))
            num(o.seed);
        else if (!std::strcmp(a, "--width"))
            num(o.width);
        else if (!std::strcmp(a, "--height"))
            num(o.height);
        else if (!std::strcmp(a, "--coverage"))
            num(o.coverage);
        else if (!std::strcmp(a, "--touching"))
            num(o.touching);
        else if (!std::strcmp(a, "--approach"))
            num(o.approach);
        else if (!std::strcmp(a, "--min-gap"))
            num(o.min_gap);
        else if (!std::strcmp(a, "--area-median"))
            num(o.area_median);
        else if (!std::strcmp(a, "--area-sigma"))
            num(o.area_sigma);
        else if (!std::strcmp(a, "--min-area"))
            num(o.min_area);
        else if (!std::strcmp(a, "--max-area"))
            num(o.max_area);
        else if (!std::strcmp(a, "--shapes"))
            o.shapes = val();
        else if (!std::strcmp(a, "--tray-colour") || !std::strcmp(a, "--tray-color")) {
            const char *s = val();
            if (std::sscanf(s, "%lf,%lf,%lf", &o.tray[0], &o.tray[1], &o.tray[2]) != 3)
                die("%s: '%s' is not R,G,B", a, s);
            for (double c : o.tray)
                if (!(c >= 0 && c <= 255))
                    die("%s: '%s': each of R,G,B must be 0 .. 255", a, s);
        } else if (!std::strcmp(a, "--tray-texture"))
            num(o.tray_texture);
        else if (!std::strcmp(a, "--vignette"))
            num(o.vignette);
        else if (!std::strcmp(a, "--lighting"))
            num(o.lighting);
        else if (!std::strcmp(a, "--shadow"))
            num(o.shadow);
        else if (!std::strcmp(a, "--light-azimuth"))
            num(o.azimuth);
        else if (!std::strcmp(a, "--light-elevation"))
            num(o.elevation);
        else if (!std::strcmp(a, "--particle-height"))
            num(o.height_scale);
        else if (!std::strcmp(a, "--texture"))
            num(o.texture);
        else if (!std::strcmp(a, "--shading"))
            num(o.shading);
        else if (!std::strcmp(a, "--specular"))
            num(o.specular);
        else if (!std::strcmp(a, "--translucent"))
            num(o.translucent);
        else if (!std::strcmp(a, "--blur"))
            num(o.blur);
        else if (!std::strcmp(a, "--noise"))
            num(o.noise);
        else if (!std::strcmp(a, "--sharpen"))
            num(o.sharpen);
        else if (!std::strcmp(a, "--quality"))
            num(o.quality);
        else if (!std::strcmp(a, "--threads"))
            num(o.threads);
        else if (!std::strcmp(a, "--grey") || !std::strcmp(a, "--gray"))
            o.grey = true;
        else if (!std::strcmp(a, "--self-check"))
            o.self_check = true;
        else if (!std::strcmp(a, "-q") || !std::strcmp(a, "--quiet"))
            o.quiet = true;
        else
            die("unknown argument '%s' (see --help)", a);
    }
    /* the kind's defaults */
    const kind_preset *kp = nullptr;
    for (const kind_preset &k : K)
        if (!std::strcmp(k.name, o.kind))
            kp = &k;
    if (!kp)
        die("--kind: unknown kind '%s' (dense, flakes, pale, lowcontrast, darkdark, sparse)",
            o.kind);
    auto dflt = [](double &v, double d) {
        if (v == UNSET)
            v = d;
    };
    dflt(o.coverage, kp->coverage);
    dflt(o.touching, kp->touching);
    dflt(o.approach, kp->approach);
    for (int k = 0; k < 3; k++)
        dflt(o.tray[k], kp->tray[k]);
    dflt(o.tray_texture, kp->tray_texture);
    dflt(o.vignette, kp->vignette);
    dflt(o.lighting, kp->lighting);
    dflt(o.shadow, kp->shadow);
    dflt(o.azimuth, kp->azimuth);
    dflt(o.elevation, kp->elevation);
    dflt(o.specular, kp->specular);
    dflt(o.translucent, kp->translucent);
    /* checks */
    if (!o.out || !o.truth)
        die("-o scene.jpg|png and -t truth.csv are required (see --help)");
    if (!ends_with(o.out, ".jpg") && !ends_with(o.out, ".jpeg") && !ends_with(o.out, ".png"))
        die("-o: '%s' is neither .jpg, .jpeg nor .png", o.out);
    if (o.labels && !ends_with(o.labels, ".png"))
        die("-l: '%s' is not a .png", o.labels);
    auto need = [](const char *name, double v, double lo, double hi) {
        if (!(v >= lo && v <= hi)) {
            char b[160];
            std::snprintf(b, sizeof b, "%g is out of range (%g .. %g)", v, lo, hi);
            die("%s: %s", name, b);
        }
    };
    need("--width", o.width, 64, 20000);
    need("--height", o.height, 64, 20000);
    need("--seed", o.seed, 0, 1.8e19);
    need("--coverage", o.coverage, 0.01, 0.75);
    need("--touching", o.touching, 0, 1);
    need("--approach", o.approach, 0, 1);
    need("--min-gap", o.min_gap, 0.1, 50);
    need("--area-median", o.area_median, 4, 1e6);
    need("--area-sigma", o.area_sigma, 0, 3);
    need("--min-area", o.min_area, 4, 1e6);
    need("--max-area", o.max_area, o.min_area, 1e7);
    need("--tray-texture", o.tray_texture, 0, 0.5);
    need("--vignette", o.vignette, 0, 0.9);
    need("--lighting", o.lighting, 0, 0.9);
    need("--shadow", o.shadow, 0, 1);
    need("--light-azimuth", o.azimuth, -360, 360);
    need("--light-elevation", o.elevation, 5, 90);
    need("--particle-height", o.height_scale, 0, 10);
    need("--texture", o.texture, 0, 10);
    need("--shading", o.shading, 0, 10);
    need("--specular", o.specular, 0, 1);
    need("--translucent", o.translucent, 0, 1);
    need("--blur", o.blur, 0, 20);
    need("--noise", o.noise, 0, 0.5);
    need("--sharpen", o.sharpen, 0, 5);
    need("--quality", o.quality, 1, 100);
    need("--threads", o.threads, 0, 1024);
    if (o.max_area < o.area_median * std::exp(-3 * o.area_sigma) ||
        o.min_area > o.area_median * std::exp(3 * o.area_sigma))
        die("--min-area .. --max-area leave almost nothing of the lognormal distribution");
    double shape_w[SH_N] = {0, 0, 0, 0, 0};
    bool shape_override = false;
    if (!o.shapes.empty()) {
        shape_override = true;
        std::string s = o.shapes;
        size_t pos = 0;
        while (pos < s.size()) {
            size_t e = s.find(',', pos);
            std::string item = s.substr(pos, e == std::string::npos ? std::string::npos : e - pos);
            pos = e == std::string::npos ? s.size() : e + 1;
            size_t eq = item.find('=');
            std::string nm = item.substr(0, eq);
            double w = 1;
            if (eq != std::string::npos)
                w = number("--shapes", item.substr(eq + 1).c_str());
            int k = -1;
            for (int j = 0; j < SH_N; j++)
                if (nm == shape_names[j])
                    k = j;
            if (k < 0 || w < 0)
                die("--shapes: '%s' is not SHAPE=WEIGHT with SHAPE one of polygon, ellipse, "
                    "stone, chip, flake",
                    item.c_str());
            shape_w[k] = w;
        }
        double t = 0;
        for (double w : shape_w)
            t += w;
        if (t <= 0)
            die("--shapes: '%s' gives no shape a weight", o.shapes.c_str());
    }
    if (o.threads > 0)
        cv::setNumThreads((int)o.threads);
    const int W = (int)o.width, H = (int)o.height;
    const uint64_t seed = (uint64_t)o.seed;
    const double img_area = (double)W * H, target = o.coverage * img_area;
    const std::vector<material> &mats = kp->mats;

    /* ---- the particles: drawn (shape stream), then placed (placement stream) ---- */
    rng_t srng(key(seed, 1)), prng(key(seed, 2));
    struct item {
        int serial, mat, shape;
        double area;
        poly local;
    };
    int serial = 0;
    double mat_total = 0;
    for (const material &m : mats)
        mat_total += m.weight;
    auto draw_item = [&]() {
        item it;
        it.serial = serial++;
        double u = srng.U() * mat_total;
        it.mat = (int)mats.size() - 1;
        for (size_t k = 0; k < mats.size(); k++) {
            if (u < mats[k].weight) {
                it.mat = (int)k;
                break;
            }
            u -= mats[k].weight;
        }
        const double *sw = shape_override ? shape_w : mats[(size_t)it.mat].shapes;
        double st = 0;
        for (int k = 0; k < SH_N; k++)
            st += sw[k];
        u = srng.U() * st;
        it.shape = SH_N - 1;
        for (int k = 0; k < SH_N; k++) {
            if (u < sw[k]) {
                it.shape = k;
                break;
            }
            u -= sw[k];
        }
        for (;;) {
            it.area = o.area_median * std::exp(o.area_sigma * srng.N());
            if (it.area >= o.min_area && it.area <= o.max_area)
                break;
        }
        it.local = photo_shape(srng, it.shape, it.area);
        return it;
    };
    std::vector<item> list;
    double drawn = 0;
    while (drawn < target * 1.02) {
        list.push_back(draw_item());
        drawn += list.back().area;
    }
    std::stable_sort(list.begin(), list.end(),
                     [](const item &a, const item &b) { return a.area > b.area; });

    std::vector<particle> ps;
    placer pl(W, H, o.min_gap, ps, prng);
    double covered = 0;
    int ntouch = 0;
    auto try_place = [&](const item &it) {
        poly negB = it.local;
        for (pt &q : negB)
            q = {-q.x, -q.y};
        double rb = 0;
        for (const pt &q : it.local)
            rb = std::max(rb, std::hypot(q.x, q.y));
        bool want_touch =
            !ps.empty() && o.touching > 0 && ntouch < o.touching * (double)(ps.size() + 1);
        pt v{0, 0};
        std::vector<int> contacts;
        int partner = -1;
        bool ok = false, touched = false;
        if (want_touch)
            for (int a = 0; a < 24 && !ok; a++)
                ok = touched = pl.touch(negB, rb, v, contacts, partner);
        for (int a = 0; a < (want_touch ? 8 : 30) && !ok; a++) {
            bool app = prng.U() < o.approach;
            double tg = o.min_gap + std::min(6.0, -2.0 * std::log(1 - prng.U()));
            ok = pl.free_place(negB, rb, app, tg, v);
        }
        if (!ok)
            return false;
        particle q;
        q.local = it.local;
        q.p = it.local;
        translate(q.p, v.x, v.y);
        q.c = v;
        q.r = rb;
        q.area = std::fabs(shoelace(q.p));
        q.area_in = std::fabs(shoelace(clip_box(q.p, 0, 0, W, H)));
        double x0, y0, x1, y1;
        bbox(q.p, x0, y0, x1, y1);
        q.border = x0 < 0 || y0 < 0 || x1 > W || y1 > H;
        q.shape = it.shape;
        q.mat = it.mat;
        q.serial = it.serial;
        int id = (int)ps.size();
        if (touched) {
            q.partner = partner;
            q.touching = (int)contacts.size();
            ntouch++;
            for (int k : contacts) {
                particle &n = ps[(size_t)k];
                if (n.touching++ == 0) {
                    ntouch++;
                    n.partner = id;
                }
            }
        }
        ps.push_back(q);
        pl.grid.add(id, ps.back().p);
        covered += q.area_in;
        return true;
    };
    size_t fails = 0;
    for (const item &it : list) {
        if (covered + 0.5 * it.area > target)
            continue;
        if (!try_place(it))
            fails++;
    }
    /* fill up with more particles from the distribution */
    for (size_t extra = 0, consecutive = 0; covered < target - 0.5 * o.min_area &&
                                            consecutive < 400 && extra < 40 * list.size() + 1000;
         extra++) {
        item it = draw_item();
        if (covered + 0.5 * it.area > target)
            continue;
        if (try_place(it))
            consecutive = 0;
        else {
            consecutive++;
            fails++;
        }
    }
    if (ps.size() > 65535)
        die("%s particles: more than a 16-bit label image holds (raise --area-median)",
            std::to_string(ps.size()).c_str());
    const double cov_reached = covered / img_area;
    int nborder = 0;
    for (const particle &q : ps)
        nborder += q.border;
    double touch_reached = ps.empty() ? 0 : (double)ntouch / (double)ps.size();
    if (std::fabs(cov_reached - o.coverage) > 0.01 * o.coverage)
        std::fprintf(stderr,
                     "feedcov_photo: coverage %.2f cannot be reached (%.4f reached with %zu "
                     "particles)\n",
                     o.coverage, cov_reached, ps.size());
    double t_place = seconds_since(t_start);

    /* ---- the particles' looks (one stream per particle) ---- */
    scene_light L;
    {
        double az = o.azimuth * PI / 180, el = o.elevation * PI / 180;
        L.Lx = std::cos(el) * std::cos(az);
        L.Ly = -std::cos(el) * std::sin(az);
        L.Lz = std::sin(el);
        L.flat = L.amb + (1 - L.amb) * L.Lz;
    }
    double tray_lin[3]; /* BGR */
    for (int k = 0; k < 3; k++)
        tray_lin[k] = srgb_to_lin(o.tray[2 - k] / 255);
    for (particle &q : ps) {
        const material &m = mats[(size_t)q.mat];
        rng_t r(key(key(seed, 3), (uint64_t)q.serial));
        double rgb[3];
        if (m.hsv)
            hsv_rgb(r.range(m.h0, m.h1), r.range(m.s0, m.s1), r.range(m.v0, m.v1), rgb);
        else
            for (int k = 0; k < 3; k++)
                rgb[k] = m.rgb[k] / 255;
        double b = m.bright * std::exp(m.bright_sd * r.N());
        for (int k = 0; k < 3; k++) {
            double lin = m.tray_like ? tray_lin[2 - k] : srgb_to_lin(rgb[k]);
            q.col[2 - k] = std::min(1.0, lin * b * std::exp(m.chroma_sd * r.N()));
        }
        double reff = std::sqrt(q.area / PI);
        q.H = m.height * o.height_scale * std::sqrt(q.area) * std::exp(0.25 * r.N());
        q.pk = m.pk;
        q.pm = m.pm;
        q.top = m.top;
        q.shading = std::min(1.0, m.shading * o.shading);
        q.tiltx = m.tilt * r.N();
        q.tilty = m.tilt * r.N();
        double tex = o.texture * std::exp(0.3 * r.N());
        q.grain = m.grain * tex;
        q.grain_s = r.range(0.5, 1.0);
        q.blotch = m.blotch * tex;
        q.blotch_s = 6 / (reff * r.range(0.25, 0.6)); /* coarse texture sigma 6 texels */
        q.streak = m.streak * tex;
        q.streak_s = 2 / r.range(1.0, 2.5);
        q.chroma = m.chroma * tex;
        q.chroma_s = 2 / (reff * r.range(0.2, 0.5));
        for (double &f : q.off)
            f = 512 * r.U();
        /* principal axis (second moments of the polygon) */
        {
            double sxx = 0, syy = 0, sxy = 0;
            const poly &p = q.local;
            for (size_t i = 0; i < p.size(); i++) {
                const pt &u = p[i], &w = p[(i + 1) % p.size()];
                double c = u.x * w.y - w.x * u.y;
                sxx += c * (u.x * u.x + u.x * w.x + w.x * w.x);
                syy += c * (u.y * u.y + u.y * w.y + w.y * w.y);
                sxy += c * (2 * u.x * u.y + u.x * w.y + w.x * u.y + 2 * w.x * w.y);
            }
            double th = 0.5 * std::atan2(sxy, sxx - syy); /* (2 sxy / 24) / ((sxx - syy) / 12) */
            q.cr = std::cos(th);
            q.sr = std::sin(th);
        }
        /* specular spot */
        double u_spec = r.U(), u_glare = r.U();
        double sa = r.U(), sb = r.U(), sc = r.U(), sd = r.N(), se = r.N();
        if (m.shiny && u_spec < o.specular) {
            double lx = std::cos(o.azimuth * PI / 180), ly = -std::sin(o.azimuth * PI / 180);
            double sig, off;
            if (u_glare < m.glare) { /* a flat particle's broad glare */
                sig = (0.3 + 0.3 * sa) * reff;
                off = 0.3 * sb * reff;
                q.spec = (0.25 + 0.35 * sc) * m.spec_amp;
            } else { /* a dome's small highlight, towards the light */
                sig = std::max(0.8, (0.06 + 0.08 * sa) * reff);
                off = (0.25 + 0.25 * sb) * reff;
                q.spec = (0.75 + 0.25 * sc) * m.spec_amp;
            }
            q.spx = q.c.x + off * lx + 0.08 * reff * sd;
            q.spy = q.c.y + off * ly + 0.08 * reff * se;
            q.spc = lx;
            q.sps = ly;
            double sig_across = sig * (1.2 + 0.8 * sa);
            q.spa = 1 / (sig * sig);
            q.spb = 1 / (sig_across * sig_across);
        }
        double u_tr = r.U(), alpha = r.range(0.3, 0.7);
        if (m.translucent && u_tr < o.translucent)
            q.alpha = alpha;
        double u_rim = r.U(), rim_a = r.range(0.15, 0.4), rim_w = r.range(0.7, 1.8);
        if (u_rim < m.rim) {
            q.rim = rim_a;
            q.rim_w = rim_w;
        }
        /* the gauge function */
        const poly &p = q.local;
        size_t n = p.size();
        q.gx.resize(n);
        q.gy.resize(n);
        for (size_t i = 0; i < n; i++) {
            const pt &a = p[i], &c = p[(i + 1) % n];
            double nx = c.y - a.y, ny = -(c.x - a.x), len = std::hypot(nx, ny);
            nx /= len;
            ny /= len;
            double dist = nx * a.x + ny * a.y;
            q.gx[i] = nx / dist;
            q.gy[i] = ny / dist;
        }
        q.fine = n > 24;
        if (q.fine) {
            std::vector<double> an(n);
            size_t a0 = 0;
            for (size_t i = 0; i < n; i++) {
                an[i] = std::atan2(p[i].y, p[i].x);
                if (an[i] < an[a0])
                    a0 = i;
            }
            q.a0 = (int)a0;
            q.ang.resize(n);
            for (size_t i = 0; i < n; i++)
                q.ang[i] = an[(i + a0) % n];
        }
    }

    /* ---- textures and the tray ---- */
    textures tx;
    tx.fine.make(key(seed, 10), 0.8);
    tx.med.make(key(seed, 11), 2.0);
    tx.coarse.make(key(seed, 12), 6.0);
    cv::Mat tray(H, W, CV_32FC3);
    {
        cv::Mat nf = kp->belt ? noise_field(key(seed, 20), W, H, 1, 7.0, 0.7)
                              : noise_field(key(seed, 20), W, H, 1, 0.9, 0.9);
        cv::Mat nc = noise_field(key(seed, 21), W, H, 4, 1.5, 1.5);
        cv::Mat nm = noise_field(key(seed, 22), W, H, 32, 1.5, 1.5);
        const double A = o.tray_texture;
        cv::parallel_for_(cv::Range(0, H), [&](const cv::Range &r) {
            for (int y = r.start; y < r.end; y++) {
                const float *f = nf.ptr<float>(y), *c = nc.ptr<float>(y), *m = nm.ptr<float>(y);
                float *t = tray.ptr<float>(y);
                for (int x = 0; x < W; x++) {
                    double l = std::max(0.2, 1 + A * (0.55 * f[x] + 0.6 * c[x] + 0.58 * m[x]));
                    for (int k = 0; k < 3; k++)
                        t[3 * x + k] = (float)(tray_lin[k] * l);
                }
            }
        });
    }
    double t_tray = seconds_since(t_start);

    /* ---- cast shadows: per particle a patch, applied in id order ---- */
    if (o.shadow > 0) {
        cv::Mat trans(H, W, CV_32F, cv::Scalar(1));
        double az = o.azimuth * PI / 180, cot = 1 / std::tan(o.elevation * PI / 180);
        pt sdir{-std::cos(az), std::sin(az)}; /* away from the light */
        struct patch {
            int x0 = 0, y0 = 0;
            cv::Mat s;
            double S = 0;
        };
        const size_t CH = 256;
        std::vector<patch> pa(CH);
        for (size_t base = 0; base < ps.size(); base += CH) {
            size_t nch = std::min(CH, ps.size() - base);
            cv::parallel_for_(cv::Range(0, (int)nch), [&](const cv::Range &rr) {
                for (int ii = rr.start; ii < rr.end; ii++) {
                    const particle &q = ps[base + (size_t)ii];
                    patch &P = pa[(size_t)ii];
                    double len = q.H * cot;
                    poly pts = q.p;
                    for (const pt &v : q.p)
                        pts.push_back({q.c.x + q.top * (v.x - q.c.x) + len * sdir.x,
                                       q.c.y + q.top * (v.y - q.c.y) + len * sdir.y});
                    poly sh = hull(pts);
                    double sn = 0.35 + 0.08 * len, sf = 0.6 + 0.3 * len;
                    int m = (int)std::ceil(3 * sf) + 2;
                    double x0, y0, x1, y1;
                    bbox(sh, x0, y0, x1, y1);
                    P.x0 = (int)std::floor(x0) - m;
                    P.y0 = (int)std::floor(y0) - m;
                    int pw = (int)std::floor(x1) + m + 1 - P.x0,
                        ph = (int)std::floor(y1) + m + 1 - P.y0;
                    cv::Mat cov(ph, pw, CV_32F, cv::Scalar(0));
                    translate(sh, -P.x0, -P.y0);
                    coverage(sh, pw, 0, ph, true,
                             [&](int x, int y, double a) { cov.at<float>(y, x) = (float)a; });
                    cv::Mat bn, bf;
                    cv::GaussianBlur(cov, bn, cv::Size(0, 0), sn, sn, cv::BORDER_CONSTANT);
                    cv::GaussianBlur(cov, bf, cv::Size(0, 0), sf, sf, cv::BORDER_CONSTANT);
                    /* the penumbra widens away from the particle */
                    double elit = 0, efar = 0;
                    for (const pt &v : q.p) {
                        double s = (v.x - q.c.x) * sdir.x + (v.y - q.c.y) * sdir.y;
                        elit = std::max(elit, -s);
                        efar = std::max(efar, s);
                    }
                    double span = elit + efar + len;
                    P.s = bn;
                    for (int y = 0; y < ph; y++) {
                        float *o1 = P.s.ptr<float>(y);
                        const float *o2 = bf.ptr<float>(y);
                        for (int x = 0; x < pw; x++) {
                            double s = (x + P.x0 + 0.5 - q.c.x) * sdir.x +
                                       (y + P.y0 + 0.5 - q.c.y) * sdir.y;
                            double w = std::min(1.0, std::max(0.0, (s + elit) / span));
                            o1[x] = (float)((1 - w) * o1[x] + w * o2[x]);
                        }
                    }
                    P.S = o.shadow * q.alpha;
                }
            });
            for (size_t ii = 0; ii < nch; ii++) {
                const patch &P = pa[ii];
                for (int y = std::max(0, P.y0); y < std::min(H, P.y0 + P.s.rows); y++) {
                    const float *s = P.s.ptr<float>(y - P.y0);
                    float *t = trans.ptr<float>(y);
                    for (int x = std::max(0, P.x0); x < std::min(W, P.x0 + P.s.cols); x++)
                        t[x] *= (float)(1 - P.S * s[x - P.x0]);
                }
            }
        }
        cv::parallel_for_(cv::Range(0, H), [&](const cv::Range &r) {
            for (int y = r.start; y < r.end; y++) {
                float *t = tray.ptr<float>(y);
                const float *s = trans.ptr<float>(y);
                for (int x = 0; x < W; x++)
                    for (int k = 0; k < 3; k++)
                        t[3 * x + k] *= s[x];
            }
        });
    }
    double t_shadow = seconds_since(t_start);

    /* ---- the particles: exact coverage, in bands of rows ---- */
    const int BH = 32, nb = (H + BH - 1) / BH;
    std::vector<std::vector<int>> bands((size_t)nb);
    for (size_t i = 0; i < ps.size(); i++) {
        double x0, y0, x1, y1;
        bbox(ps[i].p, x0, y0, x1, y1);
        int b0 = std::max(0, (int)std::floor(y0) / BH),
            b1 = std::min(nb - 1, std::max(0, (int)std::floor(y1)) / BH);
        for (int b = b0; b <= b1; b++)
            bands[(size_t)b].push_back((int)i);
    }
    cv::Mat img = tray.clone();
    cv::Mat labels(H, W, CV_16U, cv::Scalar(0)), maxcov(H, W, CV_32F, cv::Scalar(0));
    cv::Mat sumcov;
    if (o.self_check)
        sumcov = cv::Mat(H, W, CV_64F, cv::Scalar(0));
    std::vector<std::vector<double>> band_area((size_t)nb);
    cv::parallel_for_(cv::Range(0, nb), [&](const cv::Range &r) {
        for (int b = r.start; b < r.end; b++) {
            int y0 = b * BH, y1 = std::min(H, y0 + BH);
            std::vector<double> &ba = band_area[(size_t)b];
            ba.assign(bands[(size_t)b].size(), 0.0);
            for (size_t bi = 0; bi < bands[(size_t)b].size(); bi++) {
                int i = bands[(size_t)b][bi];
                const particle &q = ps[(size_t)i];
                double acc = 0;
                coverage(q.p, W, y0, y1, true, [&](int x, int y, double a) {
                    if (a <= 0)
                        return;
                    acc += a;
                    const float *t = tray.ptr<float>(y) + 3 * x;
                    float *px = img.ptr<float>(y) + 3 * x;
                    double P[3];
                    particle_colour(q, tx, L, x + 0.5, y + 0.5, t, P);
                    for (int k = 0; k < 3; k++)
                        px[k] += (float)(a * (P[k] - t[k]));
                    float &mc = maxcov.at<float>(y, x);
                    if (a >= 0.5 && a > mc) {
                        mc = (float)a;
                        labels.at<uint16_t>(y, x) = (uint16_t)(i + 1);
                    }
                    if (!sumcov.empty())
                        sumcov.at<double>(y, x) += a;
                });
                ba[bi] = acc;
            }
        }
    });
    double t_render = seconds_since(t_start);

    /* ---- illumination, camera ---- */
    {
        double az = o.azimuth * PI / 180, lx = std::cos(az), ly = -std::sin(az);
        /* the gradient runs from the image corner nearest the light (1) to the far one */
        double pmin = INFINITY, pmax = -INFINITY;
        for (int k = 0; k < 4; k++) {
            double cx = (k & 1) ? W : 0, cy = (k & 2) ? H : 0;
            pmin = std::min(pmin, cx * lx + cy * ly);
            pmax = std::max(pmax, cx * lx + cy * ly);
        }
        double rc2 = 0.25 * ((double)W * W + (double)H * H);
        cv::parallel_for_(cv::Range(0, H), [&](const cv::Range &r) {
            for (int y = r.start; y < r.end; y++) {
                float *px = img.ptr<float>(y);
                for (int x = 0; x < W; x++) {
                    double fx = x + 0.5 - W / 2.0, fy = y + 0.5 - H / 2.0;
                    double vig = 1 - o.vignette * (fx * fx + fy * fy) / rc2;
                    double p = ((x + 0.5) * lx + (y + 0.5) * ly - pmin) / (pmax - pmin);
                    double g = 1 - o.lighting * (1 - p);
                    for (int k = 0; k < 3; k++)
                        px[3 * x + k] *= (float)(vig * g);
                }
            }
        });
    }
    if (o.blur > 0)
        cv::GaussianBlur(img, img, cv::Size(0, 0), o.blur, o.blur, cv::BORDER_REPLICATE);
    if (o.grey) {
        cv::Mat g(H, W, CV_32F);
        cv::parallel_for_(cv::Range(0, H), [&](const cv::Range &r) {
            for (int y = r.start; y < r.end; y++) {
                const float *px = img.ptr<float>(y);
                float *gr = g.ptr<float>(y);
                for (int x = 0; x < W; x++) /* linear luminance, BGR */
                    gr[x] = 0.0722f * px[3 * x] + 0.7152f * px[3 * x + 1] + 0.2126f * px[3 * x + 2];
            }
        });
        img = g;
    }
    const int nch = img.channels();
    /* Poisson-Gaussian noise in linear light: sd = sqrt(a v + b), --noise the sd after the
     * tone curve at mid-grey (linear 0.2158) */
    if (o.noise > 0) {
        const double vm = 0.2158, slope = 1.055 / 2.4 * std::pow(vm, 1 / 2.4 - 1);
        const double sdl = o.noise / slope, b = 0.04 * sdl * sdl, a = (sdl * sdl - b) / vm;
        const uint64_t ns = key(seed, 30);
        cv::parallel_for_(cv::Range(0, H), [&](const cv::Range &r) {
            for (int y = r.start; y < r.end; y++) {
                float *px = img.ptr<float>(y);
                for (int x = 0; x < W * nch; x += 2) {
                    double n0, n1;
                    normal2(key(ns, (uint64_t)y * (uint64_t)(W * nch + 1) + (uint64_t)x), n0, n1);
                    px[x] += (float)(std::sqrt(a * std::max(0.0f, px[x]) + b) * n0);
                    if (x + 1 < W * nch)
                        px[x + 1] += (float)(std::sqrt(a * std::max(0.0f, px[x + 1]) + b) * n1);
                }
            }
        });
    }
    /* tone curve (sRGB) */
    {
        const int NL = 1 << 16;
        std::vector<float> lut(NL + 2);
        for (int i = 0; i <= NL + 1; i++)
            lut[(size_t)i] = (float)lin_to_srgb((double)i / NL);
        cv::parallel_for_(cv::Range(0, H), [&](const cv::Range &r) {
            for (int y = r.start; y < r.end; y++) {
                float *px = img.ptr<float>(y);
                for (int x = 0; x < W * nch; x++) {
                    double v = std::min(1.0, std::max(0.0, (double)px[x])) * NL;
                    int i = (int)v;
                    double f = v - i;
                    px[x] = (float)((1 - f) * lut[(size_t)i] + f * lut[(size_t)i + 1]);
                }
            }
        });
    }
    if (o.sharpen > 0) {
        cv::Mat bl;
        cv::GaussianBlur(img, bl, cv::Size(0, 0), 1.0, 1.0, cv::BORDER_REPLICATE);
        cv::addWeighted(img, 1 + o.sharpen, bl, -o.sharpen, 0, img);
    }
    cv::Mat out;
    img.convertTo(out, nch == 3 ? CV_8UC3 : CV_8U, 255.0);
    std::vector<int> wp;
    if (!ends_with(o.out, ".png"))
        wp = {cv::IMWRITE_JPEG_QUALITY, (int)o.quality};
    if (!cv::imwrite(o.out, out, wp))
        die("cannot write %s", o.out);
    if (o.labels && !cv::imwrite(o.labels, labels))
        die("cannot write %s", o.labels);
    double t_camera = seconds_since(t_start);

    /* ---- truth ---- */
    FILE *fp = std::fopen(o.truth, "w");
    if (!fp)
        die("cannot write %s", o.truth);
    std::fprintf(fp,
                 "# feedcov_photo kind %s seed %llu size %dx%d coverage %g coverage_reached %.6f "
                 "touching %g touching_reached %.6f particles %zu border %d approach %g "
                 "min_gap %g area_median %g area_sigma %g min_area %g max_area %g shapes %s "
                 "tray %g,%g,%g tray_texture %g vignette %g lighting %g shadow %g "
                 "light_azimuth %g light_elevation %g particle_height %g texture %g shading %g "
                 "specular %g translucent %g blur %g noise %g sharpen %g quality %g grey %d\n",
                 kp->name, (unsigned long long)seed, W, H, o.coverage, cov_reached, o.touching,
                 touch_reached, ps.size(), nborder, o.approach, o.min_gap, o.area_median,
                 o.area_sigma, o.min_area, o.max_area, o.shapes.empty() ? "kind" : o.shapes.c_str(),
                 o.tray[0], o.tray[1], o.tray[2], o.tray_texture, o.vignette, o.lighting, o.shadow,
                 o.azimuth, o.elevation, o.height_scale, o.texture, o.shading, o.specular,
                 o.translucent, o.blur, o.noise, o.sharpen, o.quality, o.grey ? 1 : 0);
    std::fputs("id,cx,cy,area,hull_perimeter,kind,vertices,partner,border,touching\n", fp);
    for (size_t i = 0; i < ps.size(); i++) {
        const particle &q = ps[i];
        pt c = centroid(q.p);
        std::fprintf(fp, "%zu,%.6f,%.6f,%.6f,%.6f,%s,%zu,%d,%d,%d\n", i + 1, c.x, c.y, q.area,
                     perimeter(q.p), shape_names[q.shape], q.p.size(),
                     q.partner >= 0 ? q.partner + 1 : 0, q.border ? 1 : 0, q.touching);
    }
    if (std::fclose(fp) != 0)
        die("cannot write %s", o.truth);
    if (!o.quiet)
        std::fprintf(stderr,
                     "feedcov_photo: %s seed %llu %dx%d: %zu particles (%d cut by the border), "
                     "coverage %.4f (asked %.2f), touching %.3f (asked %.2f), %zu placements "
                     "failed; %.2f s (placement %.2f, tray %.2f, shadows %.2f, particles %.2f, "
                     "camera %.2f)\n",
                     kp->name, (unsigned long long)seed, W, H, ps.size(), nborder, cov_reached,
                     o.coverage, touch_reached, o.touching, fails, t_camera, t_place,
                     t_tray - t_place, t_shadow - t_tray, t_render - t_shadow, t_camera - t_render);

    /* ---- self-check ---- */
    if (o.self_check) {
        int bad = 0;
        auto fail = [&](const char *what, size_t i, double v, double lim) {
            if (bad++ < 20)
                std::fprintf(stderr, "feedcov_photo: self-check: particle %zu: %s %g (limit %g)\n",
                             i + 1, what, v, lim);
        };
        /* 1. rendered coverage sums to each particle's area in the frame */
        std::vector<double> rendered(ps.size(), 0.0);
        for (int b = 0; b < nb; b++)
            for (size_t bi = 0; bi < bands[(size_t)b].size(); bi++)
                rendered[(size_t)bands[(size_t)b][bi]] += band_area[(size_t)b][bi];
        double worst_area = 0;
        for (size_t i = 0; i < ps.size(); i++) {
            double e = std::fabs(rendered[i] - ps[i].area_in) / std::max(1.0, ps[i].area_in);
            worst_area = std::max(worst_area, e);
            if (e > 1e-9)
                fail("rendered area relative error", i, e, 1e-9);
        }
        /* 2. no pixel covered more than once */
        double worst_sum = 0;
        for (int y = 0; y < H; y++) {
            const double *s = sumcov.ptr<double>(y);
            for (int x = 0; x < W; x++)
                worst_sum = std::max(worst_sum, s[x]);
        }
        if (worst_sum > 1 + 1e-9)
            fail("pixel coverage sum", 0, worst_sum, 1);
        /* 3. label pixels per particle within a perimeter of its area in the frame */
        std::vector<double> count(ps.size(), 0.0);
        for (int y = 0; y < H; y++) {
            const uint16_t *l = labels.ptr<uint16_t>(y);
            for (int x = 0; x < W; x++)
                if (l[x])
                    count[l[x] - 1u] += 1;
        }
        double worst_label = 0;
        for (size_t i = 0; i < ps.size(); i++) {
            double per = perimeter(ps[i].p), e = std::fabs(count[i] - ps[i].area_in);
            worst_label = std::max(worst_label, e / per);
            if (e > per)
                fail("label pixels minus area", i, e, per);
        }
        /* 4. no overlaps (SAT), gaps either below the contact distance or at least
         * --min-gap (brute-force distance), and the contact counts */
        std::vector<int> contacts(ps.size(), 0), ids;
        double worst_sep = INFINITY;
        size_t npairs = 0;
        for (size_t i = 0; i < ps.size(); i++) {
            double x0, y0, x1, y1, m = o.min_gap + 1;
            bbox(ps[i].p, x0, y0, x1, y1);
            pl.grid.query(x0 - m, y0 - m, x1 + m, y1 + m, ids);
            for (int j : ids) {
                if ((size_t)j <= i)
                    continue;
                double sep = sat_separation(ps[i].p, ps[(size_t)j].p);
                if (sep > o.min_gap)
                    continue;
                npairs++;
                worst_sep = std::min(worst_sep, sep);
                if (sep < -1e-9) {
                    fail("overlaps another particle by (SAT)", i, -sep, 0);
                    continue;
                }
                double d = poly_dist(ps[i].p, ps[(size_t)j].p);
                if (d < CONTACT) {
                    if (d <= 0)
                        fail("touches with gap", i, d, 0);
                    contacts[i]++;
                    contacts[(size_t)j]++;
                } else if (d < o.min_gap - 1e-9)
                    fail("gap to a separate particle", i, d, o.min_gap);
            }
        }
        for (size_t i = 0; i < ps.size(); i++)
            if (contacts[i] != ps[i].touching)
                fail("contacts found, recorded", i, contacts[i], ps[i].touching);
        /* 5. coverage reached */
        double total = 0;
        for (double v : rendered)
            total += v;
        double cov_err = std::fabs(total / img_area - o.coverage) / o.coverage;
        if (cov_err > 0.01)
            std::fprintf(stderr,
                         "feedcov_photo: self-check: coverage %.4f is %.2f %% off the %.2f "
                         "asked\n",
                         total / img_area, 100 * cov_err, o.coverage);
        std::fprintf(stderr,
                     "feedcov_photo: self-check: %s: %zu particles, rendered area error <= "
                     "%.2g, pixel coverage sum <= %.12f, label count error <= %.3f perimeters, "
                     "%zu close pairs, least SAT separation %.4f, coverage %.6f (%.3f %% off)\n",
                     bad ? "FAILED" : "ok", ps.size(), worst_area, worst_sum, worst_label, npairs,
                     npairs ? worst_sep : 0.0, total / img_area, 100 * cov_err);
        if (bad || cov_err > 0.01)
            return 1;
    }
    return 0;
}

/* feedcov_synth: synthetic particle scenes with exact ground truth. GPL-3.0-or-later.
 *
 * Every particle is a convex polygon: a random convex polygon (5-10 vertices) or an
 * ellipse drawn as a 256-gon (within 1e-4 px of the ellipse). Each pixel gets the exact
 * area of the polygon inside it (polygon clipping, no supersampling), so the rendering
 * is a perfect box-filter anti-aliasing and the truth (shoelace area, perimeter,
 * centroid) is exact for what is drawn. Then optional blur, uneven lighting, noise and
 * quantisation to 8 or 16 bits.
 *
 * Usage: feedcov_synth -o scene.png -t truth.csv [options], see --help. */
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

#include "geometry.hpp"

namespace
{

using namespace fc_geom;

struct particle {
    poly p;
    int kind; /* 0 polygon, 1 ellipse */
    double colour[3];
    int partner = -1;
    bool border = false;
};

struct options {
    int width = 2000, height = 1500, count = 300;
    unsigned seed = 1;
    double area_median = 2000, area_sigma = 0.6, min_area = 500, max_area = 1e9;
    double ellipse_fraction = 0.5, touching = 0.0;
    double noise = 0.01, blur = 0, lighting = 0;
    int colour = 0, depth = 8, dark_bg = 0, border_cut = 0;
    int restart_rows = 0; /* JPEG: a restart marker every this many MCU rows */
    double gap = 8;
    const char *out = nullptr, *truth = nullptr;
};

void usage()
{
    std::puts("Usage: feedcov_synth -o scene.png -t truth.csv [options]\n"
              "  --width W --height H      image size (default 2000 x 1500)\n"
              "  --count N                 particles (default 300; fewer if they do not fit)\n"
              "  --seed S                  random seed (default 1)\n"
              "  --area-median A           lognormal area median, px^2 (default 2000)\n"
              "  --area-sigma S            lognormal sigma of ln(area) (default 0.6)\n"
              "  --min-area A --max-area A areas drawn outside are drawn again (default 500)\n"
              "  --ellipses F              fraction of ellipses (default 0.5)\n"
              "  --touching F              fraction of particles in touching pairs (default 0)\n"
              "  --noise S                 Gaussian noise, fraction of full scale (default 0.01)\n"
              "  --blur S                  Gaussian blur sigma in px (default 0)\n"
              "  --lighting F              uneven lighting: background falls by F across (0)\n"
              "  --colour                  colour particles of random hue, also pale ones\n"
              "  --dark                    dark background, light particles\n"
              "  --depth 8|16              bits per sample (default 8)\n"
              "  --border-cut N            also N particles cut by the image border\n"
              "  --gap G                   least gap between separate particles, px (8)\n"
              "  --restart-rows R          JPEG: a restart marker every R MCU rows, as camera\n"
              "                            encoders write them (default 0: none)\n"
              "truth.csv: id,cx,cy,area,hull_perimeter,kind,vertices,partner,border");
}

bool arg(int argc, char **argv, int &i, const char *name, double &v)
{
    if (std::strcmp(argv[i], name) != 0)
        return false;
    if (i + 1 >= argc) {
        std::fprintf(stderr, "feedcov_synth: %s needs a value\n", name);
        std::exit(2);
    }
    v = std::atof(argv[++i]);
    return true;
}

/* Adds the exact coverage of p times colour - bg into img (CV_32FC3). */
void render(const poly &p, const double *col, const double *bg, cv::Mat &img)
{
    coverage(p, img.cols, 0, img.rows, false, [&](int x, int y, double a) {
        cv::Vec3f &px = img.ptr<cv::Vec3f>(y)[x];
        for (int k = 0; k < 3; k++)
            px[k] += (float)(a * (col[k] - bg[k]));
    });
}

} // namespace

int main(int argc, char **argv)
{
    options o;
    for (int i = 1; i < argc; i++) {
        double v;
        if (!std::strcmp(argv[i], "-h") || !std::strcmp(argv[i], "--help")) {
            usage();
            return 0;
        } else if (!std::strcmp(argv[i], "-o") && i + 1 < argc)
            o.out = argv[++i];
        else if (!std::strcmp(argv[i], "-t") && i + 1 < argc)
            o.truth = argv[++i];
        else if (arg(argc, argv, i, "--width", v))
            o.width = (int)v;
        else if (arg(argc, argv, i, "--height", v))
            o.height = (int)v;
        else if (arg(argc, argv, i, "--count", v))
            o.count = (int)v;
        else if (arg(argc, argv, i, "--seed", v))
            o.seed = (unsigned)v;
        else if (arg(argc, argv, i, "--area-median", v))
            o.area_median = v;
        else if (arg(argc, argv, i, "--area-sigma", v))
            o.area_sigma = v;
        else if (arg(argc, argv, i, "--min-area", v))
            o.min_area = v;
        else if (arg(argc, argv, i, "--max-area", v))
            o.max_area = v;
        else if (arg(argc, argv, i, "--ellipses", v))
            o.ellipse_fraction = v;
        else if (arg(argc, argv, i, "--touching", v))
            o.touching = v;
        else if (arg(argc, argv, i, "--noise", v))
            o.noise = v;
        else if (arg(argc, argv, i, "--blur", v))
            o.blur = v;
        else if (arg(argc, argv, i, "--lighting", v))
            o.lighting = v;
        else if (arg(argc, argv, i, "--depth", v))
            o.depth = (int)v;
        else if (arg(argc, argv, i, "--border-cut", v))
            o.border_cut = (int)v;
        else if (arg(argc, argv, i, "--gap", v))
            o.gap = v;
        else if (arg(argc, argv, i, "--restart-rows", v))
            o.restart_rows = (int)v;
        else if (!std::strcmp(argv[i], "--colour") || !std::strcmp(argv[i], "--color"))
            o.colour = 1;
        else if (!std::strcmp(argv[i], "--dark"))
            o.dark_bg = 1;
        else {
            std::fprintf(stderr, "feedcov_synth: unknown argument '%s' (see --help)\n", argv[i]);
            return 2;
        }
    }
    if (!o.out || !o.truth || o.width < 16 || o.height < 16 || (o.depth != 8 && o.depth != 16)) {
        usage();
        return 2;
    }
    std::mt19937_64 rng(o.seed);
    std::uniform_real_distribution<double> U(0, 1);
    std::normal_distribution<double> N(0, 1);
    auto uni = [&]() { return U(rng); };
    double bg[3];
    for (int k = 0; k < 3; k++)
        bg[k] = o.dark_bg ? 0.12 : 0.85;
    if (o.colour && !o.dark_bg) {
        bg[0] = 0.88;
        bg[1] = 0.90;
        bg[2] = 0.92; /* near white (BGR) */
    }
    auto draw_area = [&]() {
        for (;;) {
            double a = o.area_median * std::exp(o.area_sigma * N(rng));
            if (a >= o.min_area && a <= o.max_area)
                return a;
        }
    };
    auto draw_colour = [&](double *c) {
        for (;;) {
            if (!o.colour) {
                double g = o.dark_bg ? 0.55 + 0.4 * U(rng) : 0.1 + 0.4 * U(rng);
                c[0] = c[1] = c[2] = g;
            } else {
                for (int k = 0; k < 3; k++)
                    c[k] = U(rng);
            }
            double d = 0;
            for (int k = 0; k < 3; k++)
                d += (c[k] - bg[k]) * (c[k] - bg[k]);
            if (std::sqrt(d) >= 0.3)
                return;
        }
    };
    std::vector<particle> ps;
    /* placement: rejection sampling against every placed particle's circumcircle */
    struct disc {
        double x, y, r;
    };
    std::vector<disc> discs;
    /* a uniform grid of disc indices; a disc is listed in every cell its box touches */
    const double CELL = 64;
    const int gw = (int)(o.width / CELL) + 3, gh = (int)(o.height / CELL) + 3;
    std::vector<std::vector<int>> grid((size_t)gw * gh);
    auto cell = [&](double v, int n) { return std::min(n - 1, std::max(0, (int)(v / CELL) + 1)); };
    auto add_disc = [&](const disc &d) {
        discs.push_back(d);
        for (int gy = cell(d.y - d.r, gh); gy <= cell(d.y + d.r, gh); gy++)
            for (int gx = cell(d.x - d.r, gw); gx <= cell(d.x + d.r, gw); gx++)
                grid[(size_t)gy * gw + gx].push_back((int)discs.size() - 1);
    };
    auto clear_of = [&](double x, double y, double r) {
        for (int gy = cell(y - r, gh); gy <= cell(y + r, gh); gy++)
            for (int gx = cell(x - r, gw); gx <= cell(x + r, gw); gx++)
                for (int i : grid[(size_t)gy * gw + gx])
                    if (std::hypot(discs[(size_t)i].x - x, discs[(size_t)i].y - y) <
                        discs[(size_t)i].r + r)
                        return false;
        return true;
    };
    int tries = 0;
    size_t npaired = 0;
    while ((int)ps.size() < o.count && tries < 200 * o.count) {
        tries++;
        /* keep the fraction of particles in touching pairs at the requested one */
        bool pair = o.touching > 0 && npaired < o.touching * (double)(ps.size() + 2);
        particle a;
        a.kind = U(rng) < o.ellipse_fraction;
        a.p = make_shape(uni, a.kind, draw_area());
        draw_colour(a.colour);
        std::vector<particle> group(1, a);
        if (pair) {
            particle b;
            b.kind = U(rng) < o.ellipse_fraction;
            b.p = make_shape(uni, b.kind, draw_area());
            draw_colour(b.colour);
            /* place b in a random direction, then move it straight towards a until the
             * gap is below 0.01 px */
            double th = 2 * PI * U(rng);
            double ra = 0, rb = 0;
            for (const pt &q : a.p)
                ra = std::max(ra, std::hypot(q.x, q.y));
            for (const pt &q : b.p)
                rb = std::max(rb, std::hypot(q.x, q.y));
            double dist = ra + rb + 1;
            translate(b.p, dist * std::cos(th), dist * std::sin(th));
            for (int it = 0; it < 200; it++) {
                double g = poly_dist(a.p, b.p);
                if (g < 0.01)
                    break;
                translate(b.p, -g * 0.9 * std::cos(th), -g * 0.9 * std::sin(th));
            }
            if (poly_dist(a.p, b.p) <= 0)
                continue;
            group.push_back(b);
        }
        double gx0 = INFINITY, gy0 = INFINITY, gx1 = -INFINITY, gy1 = -INFINITY;
        for (const particle &q : group) {
            double x0, y0, x1, y1;
            bbox(q.p, x0, y0, x1, y1);
            gx0 = std::min(gx0, x0);
            gy0 = std::min(gy0, y0);
            gx1 = std::max(gx1, x1);
            gy1 = std::max(gy1, y1);
        }
        double m = o.gap;
        if (gx1 - gx0 + 2 * m >= o.width || gy1 - gy0 + 2 * m >= o.height)
            continue;
        double px = m - gx0 + U(rng) * (o.width - 2 * m - (gx1 - gx0));
        double py = m - gy0 + U(rng) * (o.height - 2 * m - (gy1 - gy0));
        double cx = px + (gx0 + gx1) / 2, cy = py + (gy0 + gy1) / 2;
        double cr = std::hypot(gx1 - gx0, gy1 - gy0) / 2;
        if (!clear_of(cx, cy, cr + m))
            continue;
        add_disc({cx, cy, cr});
        int base = (int)ps.size();
        for (size_t k = 0; k < group.size(); k++) {
            translate(group[k].p, px, py);
            if (group.size() == 2) {
                group[k].partner = base + 1 - (int)k;
                npaired++;
            }
            ps.push_back(group[k]);
        }
    }
    /* particles cut by the border: centred on an edge, clear of every other particle */
    for (int i = 0, tries2 = 0; i < o.border_cut && tries2 < 1000 * (o.border_cut + 1); tries2++) {
        particle a;
        a.kind = U(rng) < o.ellipse_fraction;
        a.p = make_shape(uni, a.kind, draw_area());
        draw_colour(a.colour);
        a.border = true;
        int side = (int)(U(rng) * 4);
        double t = U(rng);
        double x = side == 0 ? 0 : side == 1 ? o.width : t * o.width;
        double y = side == 2 ? 0 : side == 3 ? o.height : t * o.height;
        double r = 0;
        for (const pt &q : a.p)
            r = std::max(r, std::hypot(q.x, q.y));
        if (!clear_of(x, y, r + o.gap))
            continue;
        add_disc({x, y, r});
        translate(a.p, x, y);
        ps.push_back(a);
        i++;
    }
    cv::Mat img(o.height, o.width, CV_32FC3, cv::Scalar(0, 0, 0));
    for (const particle &q : ps)
        render(q.p, q.colour, bg, img);
    img += cv::Scalar(bg[0], bg[1], bg[2]);
    if (o.blur > 0)
        cv::GaussianBlur(img, img, cv::Size(0, 0), o.blur, o.blur, cv::BORDER_REPLICATE);
    if (o.lighting > 0) {
        for (int y = 0; y < o.height; y++) {
            cv::Vec3f *row = img.ptr<cv::Vec3f>(y);
            for (int x = 0; x < o.width; x++) {
                double fx = (double)x / o.width, fy = (double)y / o.height;
                double L = 1 - o.lighting * (0.6 * fx + 0.4 * fy * fy);
                row[x] *= (float)L;
            }
        }
    }
    if (o.noise > 0) {
        cv::Mat n(img.size(), CV_32FC3);
        cv::theRNG().state = o.seed * 2654435761ull + 1;
        cv::randn(n, cv::Scalar::all(0), cv::Scalar::all(o.noise));
        img += n;
    }
    cv::Mat out;
    if (o.colour)
        img.convertTo(out, o.depth == 16 ? CV_16U : CV_8U, o.depth == 16 ? 65535.0 : 255.0);
    else {
        cv::Mat g;
        cv::extractChannel(img, g, 0);
        g.convertTo(out, o.depth == 16 ? CV_16U : CV_8U, o.depth == 16 ? 65535.0 : 255.0);
    }
    /* 4:2:0 colour has 16-px MCUs, grey 8-px blocks */
    int mcus = (o.width + (o.colour ? 15 : 7)) / (o.colour ? 16 : 8);
    std::vector<int> wp = {cv::IMWRITE_JPEG_RST_INTERVAL, o.restart_rows * mcus};
    if (!cv::imwrite(o.out, out, o.restart_rows > 0 ? wp : std::vector<int>())) {
        std::fprintf(stderr, "feedcov_synth: cannot write %s\n", o.out);
        return 1;
    }
    FILE *fp = std::fopen(o.truth, "w");
    if (!fp) {
        std::fprintf(stderr, "feedcov_synth: cannot write %s\n", o.truth);
        return 1;
    }
    std::fprintf(fp,
                 "# feedcov_synth %dx%d seed %u noise %g blur %g lighting %g colour %d depth %d\n",
                 o.width, o.height, o.seed, o.noise, o.blur, o.lighting, o.colour, o.depth);
    std::fputs("id,cx,cy,area,hull_perimeter,kind,vertices,partner,border\n", fp);
    for (size_t i = 0; i < ps.size(); i++) {
        const particle &q = ps[i];
        pt c = centroid(q.p);
        std::fprintf(fp, "%zu,%.6f,%.6f,%.6f,%.6f,%s,%zu,%d,%d\n", i + 1, c.x, c.y,
                     std::fabs(shoelace(q.p)), perimeter(q.p), q.kind ? "ellipse" : "polygon",
                     q.p.size(), q.partner >= 0 ? q.partner + 1 : 0, q.border ? 1 : 0);
    }
    std::fclose(fp);
    std::fprintf(stderr, "feedcov_synth: %zu particles (%d cut by the border) in %s\n", ps.size(),
                 o.border_cut, o.out);
    return 0;
}

/* feedcov tools and tests: a photo of a tray taken at a tilt, with exact truth in tray
 * millimetres: printed chessboards and elliptic particles on the tray plane, seen by a
 * pinhole camera (principal point at the image centre) through the homography
 * K [r1 r2 t], each pixel's colour the area-weighted mean over 8 x 8 sub-samples mapped
 * onto the tray, then blurred, noised and (optionally) JPEG-compressed. ArUco markers
 * (cv::aruco::Dictionary::drawMarker's cells) may lie on the tray too. Header only (used
 * by tests/test_calib.cpp, tests/test_aruco.cpp and tools/synth/tilt.cpp).
 * GPL-3.0-or-later. */
#ifndef FEEDCOV_TILT_SCENE_HPP
#define FEEDCOV_TILT_SCENE_HPP

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace tilt_scene
{

const double PI = 3.14159265358979323846;

struct camera {
    int W = 1280, H = 960;
    double f = 1500;       /* focal length, px */
    double dist_mm = 190;  /* camera centre to the tray point on the optical axis */
    double tilt_deg = 0;   /* about the image's x axis */
    double yaw_deg = 7;    /* the tray turned about its normal */
    double roll_deg = 0;   /* about the image's y axis (after the tilt) */
    double k1 = 0, k2 = 0; /* radial lens distortion (OpenCV's model, normalised coordinates) */
};

/* The camera matrix in OpenCV's frame (pixel centres at integers). */
inline cv::Matx33d camera_matrix_cv(const camera &c)
{
    return cv::Matx33d(c.f, 0, 0.5 * c.W - 0.5, 0, c.f, 0.5 * c.H - 0.5, 0, 0, 1);
}

/* An ideal pinhole image point (feedcov's frame) as the lens shows it: x (1 + k1 r^2 +
 * k2 r^4) in normalised coordinates about the principal point. */
inline cv::Point2d distort(const camera &c, cv::Point2d p)
{
    const double x = (p.x - 0.5 * c.W) / c.f, y = (p.y - 0.5 * c.H) / c.f, r2 = x * x + y * y;
    const double g = 1 + c.k1 * r2 + c.k2 * r2 * r2;
    return {0.5 * c.W + c.f * x * g, 0.5 * c.H + c.f * y * g};
}

/* Tray (mm, origin under the image centre) to image (px; pixel i covers [i, i+1]). */
inline cv::Matx33d tray_to_image(const camera &c)
{
    const double t = c.tilt_deg * PI / 180, y = c.yaw_deg * PI / 180;
    const cv::Matx33d Rx(1, 0, 0, 0, std::cos(t), -std::sin(t), 0, std::sin(t), std::cos(t));
    const cv::Matx33d Rz(std::cos(y), -std::sin(y), 0, std::sin(y), std::cos(y), 0, 0, 0, 1);
    const double r = c.roll_deg * PI / 180;
    const cv::Matx33d Ry(std::cos(r), 0, std::sin(r), 0, 1, 0, -std::sin(r), 0, std::cos(r));
    const cv::Matx33d R = Ry * Rx * Rz;
    const cv::Matx33d K(c.f, 0, 0.5 * c.W, 0, c.f, 0.5 * c.H, 0, 0, 1);
    const cv::Matx33d P(R(0, 0), R(0, 1), 0, R(1, 0), R(1, 1), 0, R(2, 0), R(2, 1), c.dist_mm);
    return K * P;
}

inline cv::Point2d map(const cv::Matx33d &M, cv::Point2d p)
{
    const cv::Vec3d v = M * cv::Vec3d(p.x, p.y, 1);
    return {v[0] / v[2], v[1] / v[2]};
}

struct ellipse {
    double cx, cy, a, b, ang; /* mm, radians */
    double area() const
    {
        return PI * a * b;
    }
    /* Ramanujan's second approximation (relative error below 1e-5 up to a/b = 3) */
    double perimeter() const
    {
        const double h = (a - b) * (a - b) / ((a + b) * (a + b));
        return PI * (a + b) * (1 + 3 * h / (10 + std::sqrt(4 - 3 * h)));
    }
    bool inside(double x, double y) const
    {
        const double dx = x - cx, dy = y - cy, c = std::cos(ang), s = std::sin(ang);
        const double u = c * dx + s * dy, v = -s * dx + c * dy;
        return u * u / (a * a) + v * v / (b * b) <= 1;
    }
};

struct chessboard {
    double ox, oy, ang; /* its first inner corner on the tray, mm, and its turn */
    int cols = 6, rows = 4;
    double square = 4, border = 3;
    /* tray point of board-local (u, v) */
    cv::Point2d at(double u, double v) const
    {
        return {ox + std::cos(ang) * u - std::sin(ang) * v,
                oy + std::sin(ang) * u + std::cos(ang) * v};
    }
};

/* An ArUco marker on the tray: its black square of side mm centred at (cx, cy), turned
 * by ang, in a white margin; cells (side / (bits + 2) each) black where black is 1. */
struct marker {
    double cx, cy, ang, side = 20, margin = -1; /* margin < 0: one cell */
    cv::Mat black;                              /* CV_8U, (bits + 2) squared, 1 = black */
    double cell() const
    {
        return side / black.rows;
    }
    double margin_mm() const
    {
        return margin < 0 ? cell() : margin;
    }
    /* marker-local (u, v), origin at its black square's top left, to the tray */
    cv::Point2d at(double u, double v) const
    {
        const double x = u - 0.5 * side, y = v - 0.5 * side;
        return {cx + std::cos(ang) * x - std::sin(ang) * y,
                cy + std::sin(ang) * x + std::cos(ang) * y};
    }
    void local(double x, double y, double &u, double &v) const
    {
        const double dx = x - cx, dy = y - cy, c = std::cos(ang), s = std::sin(ang);
        u = c * dx + s * dy + 0.5 * side;
        v = -s * dx + c * dy + 0.5 * side;
    }
};

/* Marker id of OpenCV's predefined dictionary dict, centred at image point (u, v). */
inline marker marker_at(const cv::Matx33d &T, double u, double v, double ang, int dict, int id,
                        double side = 20);

struct scene {
    camera cam;
    std::vector<chessboard> boards;
    std::vector<marker> markers;
    std::vector<ellipse> particles;
    cv::Vec3d tray{0.55, 0.60, 0.66}, dark{0.16, 0.12, 0.10}, white{0.96, 0.96, 0.95},
        ink{0.06, 0.06, 0.07};
};

/* Paints a convex region, given by a tray-plane test and its tray-plane bounding polygon,
 * into img (CV_64FC3), each pixel covered by the fraction of its 8 x 8 sub-samples
 * inside; a pixel whose four corners are all inside is covered whole (the region is
 * convex, and so is the pixel on the tray), one whose corners are all outside not at all
 * (an edge of curvature radius R can cut a pixel's side twice only within 1 / (8 R) px
 * of it). */
template <typename F>
void paint(cv::Mat &img, const cv::Matx33d &T, const std::vector<cv::Point2d> &poly, F inside,
           const cv::Vec3d &col, bool convex = true)
{
    const cv::Matx33d Ti = T.inv();
    double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
    for (const cv::Point2d &p : poly) {
        const cv::Point2d q = map(T, p);
        x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x),
        y1 = std::max(y1, q.y);
    }
    const int i0 = std::max(0, (int)std::floor(x0) - 1), j0 = std::max(0, (int)std::floor(y0) - 1);
    const int i1 = std::min(img.cols - 1, (int)std::ceil(x1) + 1),
              j1 = std::min(img.rows - 1, (int)std::ceil(y1) + 1);
    const int n = 8;
    for (int j = j0; j <= j1; j++)
        for (int i = i0; i <= i1; i++) {
            int in = 0;
            for (int k = 0; k < 4; k++) {
                const cv::Point2d p = map(Ti, {(double)(i + (k & 1)), (double)(j + (k >> 1))});
                in += inside(p.x, p.y);
            }
            if (convex && in == 0)
                continue;
            const bool whole = convex && in == 4;
            int hit = whole ? n * n : 0;
            for (int b = 0; !whole && b < n; b++)
                for (int a = 0; a < n; a++) {
                    const cv::Point2d p = map(Ti, {i + (a + 0.5) / n, j + (b + 0.5) / n});
                    hit += inside(p.x, p.y);
                }
            if (!hit)
                continue;
            const double c = (double)hit / (n * n);
            cv::Vec3d &px = img.at<cv::Vec3d>(j, i);
            px = px * (1 - c) + col * c;
        }
}

inline void paint_board(cv::Mat &img, const cv::Matx33d &T, const chessboard &b, const scene &s)
{
    const double e = b.square + b.border, X1 = (b.cols - 1) * b.square + e,
                 Y1 = (b.rows - 1) * b.square + e;
    const std::vector<cv::Point2d> outer = {b.at(-e, -e), b.at(X1, -e), b.at(X1, Y1), b.at(-e, Y1)};
    const double c = std::cos(b.ang), sn = std::sin(b.ang);
    auto local = [&](double x, double y, double &u, double &v) {
        const double dx = x - b.ox, dy = y - b.oy;
        u = c * dx + sn * dy;
        v = -sn * dx + c * dy;
    };
    paint(
        img, T, outer,
        [&](double x, double y) {
            double u, v;
            local(x, y, u, v);
            return u >= -e && u <= X1 && v >= -e && v <= Y1;
        },
        s.white);
    const double sq = b.square;
    for (int a = 0; a <= b.cols; a++)
        for (int bb = 0; bb <= b.rows; bb++) {
            if ((a + bb) % 2)
                continue;
            const double u0 = (a - 1) * sq, v0 = (bb - 1) * sq;
            paint(
                img, T,
                {b.at(u0, v0), b.at(u0 + sq, v0), b.at(u0 + sq, v0 + sq), b.at(u0, v0 + sq)},
                [&](double x, double y) {
                    double u, v;
                    local(x, y, u, v);
                    return u >= u0 && u < u0 + sq && v >= v0 && v < v0 + sq;
                },
                s.ink);
        }
}

/* A marker: its white margin, then its black cells as one region (not convex: every
 * pixel sub-sampled). */
inline void paint_marker(cv::Mat &img, const cv::Matx33d &T, const marker &m, const scene &s)
{
    const double e = m.margin_mm(), S = m.side;
    paint(
        img, T, {m.at(-e, -e), m.at(S + e, -e), m.at(S + e, S + e), m.at(-e, S + e)},
        [&](double x, double y) {
            double u, v;
            m.local(x, y, u, v);
            return u >= -e && u <= S + e && v >= -e && v <= S + e;
        },
        s.white);
    const double c = m.cell();
    paint(
        img, T, {m.at(0, 0), m.at(S, 0), m.at(S, S), m.at(0, S)},
        [&](double x, double y) {
            double u, v;
            m.local(x, y, u, v);
            if (!(u >= 0 && u < S && v >= 0 && v < S))
                return false;
            const int i = std::min(m.black.cols - 1, (int)(u / c)),
                      j = std::min(m.black.rows - 1, (int)(v / c));
            return m.black.at<unsigned char>(j, i) != 0;
        },
        s.ink, false);
}

inline marker marker_at(const cv::Matx33d &T, double u, double v, double ang, int dict, int id,
                        double side)
{
    marker m;
    const cv::Point2d c = map(T.inv(), {u, v});
    m.cx = c.x;
    m.cy = c.y;
    m.ang = ang;
    m.side = side;
    cv::Ptr<cv::aruco::Dictionary> d = cv::aruco::getPredefinedDictionary(dict);
    cv::Mat img;
    d->drawMarker(id, d->markerSize + 2, img, 1);
    m.black = img < 128;
    m.black /= 255;
    return m;
}

/* The ideal image as the lens shows it: each output pixel's centre undistorted
 * (cv::undistortPoints, the inverse of distort) and the ideal image sampled there
 * (bicubic). */
inline cv::Mat through_lens(const cv::Mat &ideal, const camera &c)
{
    std::vector<cv::Point2f> src, dst;
    src.reserve((size_t)c.W * c.H);
    for (int j = 0; j < c.H; j++)
        for (int i = 0; i < c.W; i++)
            src.emplace_back((float)i, (float)j);
    const cv::Matx33d K = camera_matrix_cv(c);
    const cv::Vec<double, 5> D(c.k1, c.k2, 0, 0, 0);
    cv::undistortPoints(
        src, dst, K, D, cv::noArray(), K,
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-12));
    cv::Mat mx(c.H, c.W, CV_32F), my(c.H, c.W, CV_32F);
    for (int j = 0; j < c.H; j++)
        for (int i = 0; i < c.W; i++) {
            mx.at<float>(j, i) = dst[(size_t)j * c.W + i].x;
            my.at<float>(j, i) = dst[(size_t)j * c.W + i].y;
        }
    cv::Mat f32, out;
    ideal.convertTo(f32, CV_32FC3);
    cv::remap(f32, out, mx, my, cv::INTER_CUBIC, cv::BORDER_REPLICATE);
    out.convertTo(out, CV_64FC3);
    return out;
}

/* The scene as an 8-bit BGR image: blur sigma px, noise sd (fraction of full scale),
 * JPEG quality (0: none). */
inline cv::Mat render(const scene &s, double blur, double noise, int jpeg, unsigned seed)
{
    const cv::Matx33d T = tray_to_image(s.cam);
    cv::Mat img(s.cam.H, s.cam.W, CV_64FC3, cv::Scalar(s.tray[0], s.tray[1], s.tray[2]));
    for (const chessboard &b : s.boards)
        paint_board(img, T, b, s);
    for (const marker &m : s.markers)
        paint_marker(img, T, m, s);
    for (const ellipse &e : s.particles) {
        const double r = std::max(e.a, e.b);
        paint(
            img, T,
            {{e.cx - r, e.cy - r},
             {e.cx + r, e.cy - r},
             {e.cx + r, e.cy + r},
             {e.cx - r, e.cy + r}},
            [&](double x, double y) { return e.inside(x, y); }, s.dark);
    }
    if (s.cam.k1 != 0 || s.cam.k2 != 0)
        img = through_lens(img, s.cam);
    if (blur > 0)
        cv::GaussianBlur(img, img, cv::Size(0, 0), blur, blur, cv::BORDER_REPLICATE);
    std::mt19937 rng(seed);
    std::normal_distribution<double> nd(0, noise);
    cv::Mat out(img.rows, img.cols, CV_8UC3);
    for (int j = 0; j < img.rows; j++)
        for (int i = 0; i < img.cols; i++)
            for (int k = 0; k < 3; k++)
                out.at<cv::Vec3b>(j, i)[k] = cv::saturate_cast<unsigned char>(
                    255 * (img.at<cv::Vec3d>(j, i)[k] + (noise > 0 ? nd(rng) : 0)));
    if (jpeg > 0) {
        std::vector<unsigned char> buf;
        cv::imencode(".jpg", out, buf, {cv::IMWRITE_JPEG_QUALITY, jpeg});
        out = cv::imdecode(buf, cv::IMREAD_COLOR);
    }
    return out;
}

/* A chessboard centred at image point (u, v), turned by ang (rad). */
inline chessboard board_at(const camera &c, double u, double v, double ang, double square = 4)
{
    chessboard b;
    b.square = square;
    b.ang = ang;
    const cv::Point2d centre = map(tray_to_image(c).inv(), {u, v});
    const double hu = 0.5 * (b.cols - 1) * square, hv = 0.5 * (b.rows - 1) * square;
    b.ox = centre.x - (std::cos(ang) * hu - std::sin(ang) * hv);
    b.oy = centre.y - (std::sin(ang) * hu + std::cos(ang) * hv);
    return b;
}

/* n particles at random places of the image, 3 mm clear of each other and of the
 * boards, wholly inside the image 20 px from its edges; semi-axes 1.5-4 mm, aspect up to
 * 1.8. */
inline void add_particles(scene &s, int n, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> U(0, 1);
    const cv::Matx33d T = tray_to_image(s.cam), Ti = T.inv();
    for (int tries = 0; (int)s.particles.size() < n && tries < 100000; tries++) {
        const cv::Point2d c = map(Ti, {20 + U(rng) * (s.cam.W - 40), 20 + U(rng) * (s.cam.H - 40)});
        ellipse e{c.x, c.y, 1.5 + 2.5 * U(rng), 0, PI * U(rng)};
        e.b = e.a / (1 + 0.8 * U(rng));
        bool ok = true;
        for (double t = 0; ok && t < 2 * PI; t += PI / 8) {
            const cv::Point2d q = map(T, {c.x + e.a * std::cos(t), c.y + e.a * std::sin(t)});
            ok = q.x > 20 && q.y > 20 && q.x < s.cam.W - 20 && q.y < s.cam.H - 20;
        }
        for (const ellipse &o : s.particles)
            ok = ok && std::hypot(o.cx - e.cx, o.cy - e.cy) > o.a + e.a + 3;
        for (const chessboard &b : s.boards) {
            const double X1 = (b.cols - 1) * b.square, Y1 = (b.rows - 1) * b.square;
            const cv::Point2d bc = b.at(0.5 * X1, 0.5 * Y1);
            const double m = b.square + b.border + 3;
            const double rb = std::hypot(0.5 * X1 + m, 0.5 * Y1 + m);
            ok = ok && std::hypot(bc.x - e.cx, bc.y - e.cy) > rb + e.a;
        }
        for (const marker &m : s.markers) {
            const double rm = std::sqrt(0.5) * m.side + m.margin_mm() + 3;
            ok = ok && std::hypot(m.cx - e.cx, m.cy - e.cy) > rm + e.a;
        }
        if (ok)
            s.particles.push_back(e);
    }
}

} // namespace tilt_scene

#endif

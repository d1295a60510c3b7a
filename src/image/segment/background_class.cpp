/* feedcov image front end: which colour is the background, judged by what it looks like.
 * GPL-3.0-or-later.
 *
 * The median colour of an image is its background's only where the background covers
 * most of it. On a dense tray, or where large particles fill more than half of the
 * frame, the median is a particle colour, and a threshold from it takes the gaps between
 * the particles for the particles. The background is told apart by its topology instead:
 * it is the class whose complement falls apart into compact islands (the particles),
 * while any particle colour's complement is one sprawling sea (the tray and the other
 * particles). The candidates are the main colours of the smooth parts of the image (the
 * tray is smooth; the modes of a colour histogram of its least textured samples); each is
 * scored on the sample grid by the share of its complement that lies in compact islands. */
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "kernel/stats.hpp"
#include "segment/segment.hpp"

namespace fc_img
{

namespace
{

/* The samples as an image (ny x nx, CV_32FC(ch)), lightly smoothed against noise. */
cv::Mat sample_image(const big_vector<sample> &smp, int nx, int ny, int ch)
{
    cv::Mat g(ny, nx, CV_32FC(ch));
    for (int j = 0; j < ny; j++) {
        float *row = g.ptr<float>(j);
        for (int i = 0; i < nx; i++)
            for (int k = 0; k < ch; k++)
                row[(size_t)i * ch + k] = smp[(size_t)j * nx + i].v[k];
    }
    cv::GaussianBlur(g, g, cv::Size(0, 0), 1.0, 1.0, cv::BORDER_REPLICATE);
    return g;
}

/* The colour gradient's magnitude (Sobel, all channels). */
cv::Mat gradient(const cv::Mat &g)
{
    cv::Mat gx, gy;
    cv::Sobel(g, gx, CV_32F, 1, 0, 3, 1.0 / 8);
    cv::Sobel(g, gy, CV_32F, 0, 1, 3, 1.0 / 8);
    const int ch = g.channels();
    cv::Mat m(g.size(), CV_32F);
    for (int y = 0; y < g.rows; y++) {
        const float *a = gx.ptr<float>(y), *b = gy.ptr<float>(y);
        float *o = m.ptr<float>(y);
        for (int x = 0; x < g.cols; x++) {
            double s = 0;
            for (int k = 0; k < ch; k++)
                s += (double)a[x * ch + k] * a[x * ch + k] + (double)b[x * ch + k] * b[x * ch + k];
            o[x] = (float)std::sqrt(s);
        }
    }
    return m;
}

/* The main colours of the smooth pixels: the local maxima of their colour histogram
 * (NB bins per channel, smoothed over 3 bins each way) holding at least 2 % of them,
 * largest first, at most `most`; each the mean colour of the smooth pixels in the peak's
 * 3-bin neighbourhood, and their share of the smooth pixels. */
struct colour_peak {
    cv::Vec3d c;
    double share; /* of the smooth pixels, in the peak's neighbourhood */
};

std::vector<colour_peak> main_colours(const cv::Mat &g, const cv::Mat &smooth, int most)
{
    const int ch = g.channels(), NB = ch == 1 ? 64 : 16;
    const int n1 = NB, n2 = ch == 1 ? 1 : NB, n3 = ch == 1 ? 1 : NB;
    const size_t nbins = (size_t)n1 * n2 * n3;
    std::vector<double> h(nbins, 0.0);
    std::vector<cv::Vec3d> sum(nbins, cv::Vec3d(0, 0, 0));
    auto bin = [&](const float *v, int k) {
        return std::min(NB - 1, std::max(0, (int)(v[k] * NB)));
    };
    double total = 0;
    for (int y = 0; y < g.rows; y++) {
        const float *row = g.ptr<float>(y);
        const unsigned char *s = smooth.ptr<unsigned char>(y);
        for (int x = 0; x < g.cols; x++) {
            if (!s[x])
                continue;
            const float *v = row + (size_t)x * ch;
            const int b1 = bin(v, 0), b2 = ch == 1 ? 0 : bin(v, 1), b3 = ch == 1 ? 0 : bin(v, 2);
            const size_t i = ((size_t)b1 * n2 + b2) * n3 + b3;
            h[i] += 1;
            for (int k = 0; k < ch; k++)
                sum[i][k] += v[k];
            total++;
        }
    }
    std::vector<double> hs(nbins, 0.0);
    auto idx = [&](int a, int b, int c) { return ((size_t)a * n2 + b) * n3 + c; };
    for (int a = 0; a < n1; a++)
        for (int b = 0; b < n2; b++)
            for (int c = 0; c < n3; c++) {
                double s = 0;
                for (int da = -1; da <= 1; da++)
                    for (int db = -1; db <= 1; db++)
                        for (int dc = -1; dc <= 1; dc++) {
                            const int A = a + da, B = b + db, C = c + dc;
                            if (A < 0 || B < 0 || C < 0 || A >= n1 || B >= n2 || C >= n3)
                                continue;
                            s += h[idx(A, B, C)];
                        }
                hs[idx(a, b, c)] = s;
            }
    struct peak {
        double mass;
        cv::Vec3d c;
    };
    std::vector<peak> peaks;
    for (int a = 0; a < n1; a++)
        for (int b = 0; b < n2; b++)
            for (int c = 0; c < n3; c++) {
                const double v = hs[idx(a, b, c)];
                if (!(v >= 0.02 * total))
                    continue;
                bool top = true;
                cv::Vec3d acc(0, 0, 0);
                double cnt = 0;
                for (int da = -1; da <= 1 && top; da++)
                    for (int db = -1; db <= 1 && top; db++)
                        for (int dc = -1; dc <= 1; dc++) {
                            const int A = a + da, B = b + db, C = c + dc;
                            if (A < 0 || B < 0 || C < 0 || A >= n1 || B >= n2 || C >= n3)
                                continue;
                            const size_t j = idx(A, B, C);
                            /* ties go to the first bin in raster order */
                            if (hs[j] > v || (hs[j] == v && j < idx(a, b, c))) {
                                top = false;
                                break;
                            }
                            acc += sum[j];
                            cnt += h[j];
                        }
                if (top && cnt > 0)
                    peaks.push_back({v, acc * (1.0 / cnt)});
            }
    std::sort(peaks.begin(), peaks.end(),
              [](const peak &p, const peak &q) { return p.mass > q.mass; });
    std::vector<colour_peak> out;
    for (size_t i = 0; i < peaks.size() && (int)out.size() < most; i++)
        out.push_back({peaks[i].c, total > 0 ? peaks[i].mass / total : 0.0});
    return out;
}

/* The share of the smooth samples of g within `half` of c in every channel: a peak's
 * mass measured alike for grey and colour images (main_colours' bins are 1/64 of the
 * range wide in grey, 1/16 in colour). */
double share_near(const cv::Mat &g, const cv::Mat &smooth, const cv::Vec3d &c, double half)
{
    const int ch = g.channels();
    double n = 0, in = 0;
    for (int y = 0; y < g.rows; y++) {
        const float *row = g.ptr<float>(y);
        const unsigned char *s = smooth.ptr<unsigned char>(y);
        for (int x = 0; x < g.cols; x++) {
            if (!s[x])
                continue;
            n++;
            bool near = true;
            for (int k = 0; k < ch; k++)
                near = near && std::fabs(row[(size_t)x * ch + k] - c[k]) <= half;
            in += near;
        }
    }
    return n > 0 ? in / n : 0.0;
}

/* The share of 8 x 8 tiles of g in which at least 3 % of the smooth samples lie within
 * 2 min_t of colour c. */
double ubiquity(const cv::Mat &g, const cv::Mat &smooth, const cv::Vec3d &c, double min_t)
{
    const int ch = g.channels(), T = 8;
    int hit = 0;
    for (int ty = 0; ty < T; ty++)
        for (int tx = 0; tx < T; tx++) {
            const int x0 = g.cols * tx / T, x1 = g.cols * (tx + 1) / T, y0 = g.rows * ty / T,
                      y1 = g.rows * (ty + 1) / T;
            size_t n = 0, near = 0;
            for (int y = y0; y < y1; y++) {
                const float *row = g.ptr<float>(y);
                const unsigned char *s = smooth.ptr<unsigned char>(y);
                for (int x = x0; x < x1; x++) {
                    if (!s[x])
                        continue;
                    n++;
                    double q = 0;
                    for (int k = 0; k < ch; k++)
                        q += (row[(size_t)x * ch + k] - c[k]) * (row[(size_t)x * ch + k] - c[k]);
                    near += q <= 4 * min_t * min_t;
                }
            }
            hit += n > 0 && near >= 0.03 * n;
        }
    return hit / (double)(T * T);
}

/* Otsu's threshold of the values of d in [0, max]. */
double otsu_of(const cv::Mat &d)
{
    double mx = 0;
    cv::minMaxLoc(d, nullptr, &mx);
    big_vector<float> v(d.begin<float>(), d.end<float>());
    return otsu(v, mx);
}

} // namespace

double islands_score(const cv::Mat &g, const cv::Vec3d &c, double min_t, cv::Mat *bgmask)
{
    const int ch = g.channels();
    cv::Mat d(g.size(), CV_32F);
    for (int y = 0; y < g.rows; y++) {
        const float *row = g.ptr<float>(y);
        float *o = d.ptr<float>(y);
        for (int x = 0; x < g.cols; x++) {
            double s = 0;
            for (int k = 0; k < ch; k++) {
                const double e = row[(size_t)x * ch + k] - c[k];
                s += e * e;
            }
            o[x] = (float)std::sqrt(s);
        }
    }
    const double t = std::max(otsu_of(d), min_t);
    cv::Mat fg = d > t;
    /* speckle off: what a 3 x 3 opening removes is noise at this scale */
    cv::morphologyEx(fg, fg, cv::MORPH_OPEN, cv::Mat::ones(3, 3, CV_8U));
    if (bgmask)
        *bgmask = fg == 0;
    /* touching particles meet along short contacts, which an erosion opens: a tray
     * densely covered is still a sea around islands then, a particle colour not */
    cv::erode(fg, fg, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5)));
    const double N = (double)g.total();
    std::vector<std::vector<cv::Point>> cs;
    cv::findContours(fg, cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    double all = 0, compact = 0;
    for (const auto &q : cs) {
        const double a = cv::contourArea(q);
        if (a < 6) /* below the grid's resolution: no shape to judge */
            continue;
        all += a;
        if (a > 0.25 * N)
            continue;
        std::vector<cv::Point> h;
        cv::convexHull(q, h);
        const double ah = cv::contourArea(h);
        if (ah > 0 && a / ah >= 0.75)
            compact += a;
    }
    return all > 0 ? compact / all : 0.0;
}

bool background_by_appearance(const big_vector<sample> &smp, int nx, int ny, int ch, double min_t,
                              bool always, double c[3], char *why, size_t whylen)
{
    if (nx < 16 || ny < 16 || smp.size() != (size_t)nx * ny)
        return false;
    const cv::Mat g = sample_image(smp, nx, ny, ch);
    cv::Vec3d med(c[0], c[1], c[2]);
    const double s_med = islands_score(g, med, min_t, nullptr);
    const cv::Mat grad = gradient(g);
    std::vector<float> gv(grad.begin<float>(), grad.end<float>());
    const double gmed = median_of(gv);
    const cv::Mat smooth = grad <= gmed;
    const std::vector<colour_peak> cand = main_colours(g, smooth, 6);
    /* where the particles are islands in the median colour already, no other colour is
     * looked for by its islands (but the dominant smooth colour still is, below: on a
     * tray covered by particles darker than it, the median is a mixture, and the
     * particles are islands in it too) */
    double best = s_med;
    int bi = -1;
    for (size_t i = 0; i < cand.size() && (always || s_med < 0.9); i++) {
        const double s = islands_score(g, cand[i].c, min_t, nullptr);
        if (s > best) {
            best = s;
            bi = (int)i;
        }
    }
    /* a clear verdict against the median: its complement far less compact */
    if (bi >= 0 && (always || (best >= 0.5 && best > s_med + 0.25))) {
        cv::Mat bgm;
        islands_score(g, cand[(size_t)bi].c, min_t, &bgm);
        /* the chosen class's median colour */
        for (int k = 0; k < ch; k++) {
            std::vector<float> v;
            for (int y = 0; y < g.rows; y++) {
                const float *row = g.ptr<float>(y);
                const unsigned char *m = bgm.ptr<unsigned char>(y);
                for (int x = 0; x < g.cols; x++)
                    if (m[x])
                        v.push_back(row[(size_t)x * ch + k]);
            }
            c[k] = v.empty() ? cand[(size_t)bi].c[k] : median_of(v);
        }
        std::snprintf(why, whylen, "by appearance (islands %.2f; the median colour's %.2f)", best,
                      s_med);
        return true;
    }
    /* Touching particles on a densely covered tray join into a network that no colour's
     * complement breaks into islands. The tray is then the dominant smooth colour: the
     * largest peak of the smooth samples' colours (holding 30 % of them within 1.5 / 16 of
     * the range in every channel), present all over the image, where the
     * median (a mixture of the tray and the particles) lies far from it. */
    const double share = cand.empty() ? 0.0 : share_near(g, smooth, cand[0].c, 1.5 / 16);
    if (share >= 0.3) {
        double dm = 0;
        for (int k = 0; k < ch; k++)
            dm += (cand[0].c[k] - med[k]) * (cand[0].c[k] - med[k]);
        dm = std::sqrt(dm);
        const double u = ubiquity(g, smooth, cand[0].c, min_t);
        if (dm > 2 * min_t && u >= 0.8) {
            for (int k = 0; k < ch; k++)
                c[k] = cand[0].c[k];
            std::snprintf(why, whylen,
                          "by appearance (the dominant smooth colour: %.0f%% of the smooth "
                          "samples, in %.0f%% of the image's tiles; islands %.2f)",
                          100 * share, 100 * u, s_med);
            return true;
        }
    }
    std::snprintf(why, whylen, "median colour (islands %.2f)", s_med);
    return false;
}

} // namespace fc_img

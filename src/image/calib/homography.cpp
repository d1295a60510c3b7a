/* feedcov image front end: one homography from the image to the tray over every corner
 * of every board, and what it is worth. GPL-3.0-or-later.
 *
 * Hartley and Zisserman, Multiple View Geometry in Computer Vision, 2nd ed. (2003):
 * the homography by the normalised DLT refined by minimising the corners' reprojection
 * error in the image (sections 4.1-4.2, 4.4; cv::findHomography, method 0); its
 * covariance from the Jacobian of that error (section 5.2.3), propagated to the area
 * scale of the map (section 5.2.6). */
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "calib/calib.hpp"

namespace fc_img
{

namespace
{

const double PI_ = 3.14159265358979323846;
/* boards whose own pixel sizes differ from the joint fit's by more than this are refused */
const double MAX_DISAGREEMENT = 0.02;

cv::Point2d apply(const cv::Matx33d &M, const cv::Point2d &p)
{
    const cv::Vec3d v = M * cv::Vec3d(p.x, p.y, 1.0);
    return cv::Point2d(v[0] / v[2], v[1] / v[2]);
}

/* The Jacobian of the map M at p: d(M p) / dp. */
cv::Matx22d jacobian(const cv::Matx33d &M, const cv::Point2d &p)
{
    const cv::Vec3d v = M * cv::Vec3d(p.x, p.y, 1.0);
    const double w = v[2], u = v[0] / w, t = v[1] / w;
    return cv::Matx22d((M(0, 0) - u * M(2, 0)) / w, (M(0, 1) - u * M(2, 1)) / w,
                       (M(1, 0) - t * M(2, 0)) / w, (M(1, 1) - t * M(2, 1)) / w);
}

/* |det J| of M at p: det M / w^3 (w the third coordinate of M p). */
double det_scale(const cv::Matx33d &M, const cv::Point2d &p)
{
    const double w = M(2, 0) * p.x + M(2, 1) * p.y + M(2, 2);
    return std::fabs(cv::determinant(M) / (w * w * w));
}

cv::Matx33d normalised(const cv::Matx33d &M)
{
    return M * (1.0 / M(2, 2));
}

/* The rigid motion (rotation, or reflection, and translation) that takes the points a
 * onto b best in least squares (orthogonal Procrustes: R = U V^T from the SVD of the
 * cross-covariance), as a 3 x 3 matrix. */
cv::Matx33d procrustes(const std::vector<cv::Point2d> &a, const std::vector<cv::Point2d> &b)
{
    cv::Point2d ma(0, 0), mb(0, 0);
    for (size_t i = 0; i < a.size(); i++) {
        ma += a[i];
        mb += b[i];
    }
    ma *= 1.0 / (double)a.size();
    mb *= 1.0 / (double)b.size();
    cv::Matx22d C = cv::Matx22d::zeros();
    for (size_t i = 0; i < a.size(); i++) {
        const cv::Point2d p = b[i] - mb, q = a[i] - ma;
        C += cv::Matx22d(p.x * q.x, p.x * q.y, p.y * q.x, p.y * q.y);
    }
    cv::Mat w, u, vt;
    cv::SVD::compute(cv::Mat(C), w, u, vt);
    const cv::Matx22d R = cv::Matx22d(cv::Mat(u * vt));
    const cv::Point2d t =
        mb - cv::Point2d(R(0, 0) * ma.x + R(0, 1) * ma.y, R(1, 0) * ma.x + R(1, 1) * ma.y);
    return cv::Matx33d(R(0, 0), R(0, 1), t.x, R(1, 0), R(1, 1), t.y, 0, 0, 1);
}

/* Hartley's normalisation of points: centroid to the origin, mean distance sqrt 2. */
cv::Matx33d normaliser(const std::vector<cv::Point2d> &p)
{
    cv::Point2d m(0, 0);
    for (const cv::Point2d &q : p)
        m += q;
    m *= 1.0 / (double)p.size();
    double d = 0;
    for (const cv::Point2d &q : p)
        d += std::hypot(q.x - m.x, q.y - m.y);
    const double s = std::sqrt(2.0) * (double)p.size() / std::max(d, 1e-300);
    return cv::Matx33d(s, 0, -s * m.x, 0, s, -s * m.y, 0, 0, 1);
}

/* log |det J| of the inverse of the normalised tray-to-image map Gn (parameters g, g8 = 1)
 * at the normalised image point x. */
double log_area_scale(const double g[8], const cv::Point2d &x)
{
    const cv::Matx33d Gn(g[0], g[1], g[2], g[3], g[4], g[5], g[6], g[7], 1.0);
    return std::log(det_scale(Gn.inv(), x));
}

/* The relative standard uncertainty of the area scale at the image points xs from the
 * fit of G (tray -> image) to the corners W -> I with `placed` extra parameters (the
 * boards' placements): Cov(h) = s^2 (A^T A)^-1, A the Jacobian of the reprojection in
 * normalised coordinates, s^2 the residuals' variance; var = g^T Cov g, g the gradient
 * of log |det J| at each point (central differences). */
std::vector<double> area_uncertainty(const cv::Matx33d &G, const std::vector<cv::Point2d> &W,
                                     const std::vector<cv::Point2d> &I, int placed,
                                     const std::vector<cv::Point2d> &xs)
{
    const cv::Matx33d Tw = normaliser(W), Ti = normaliser(I);
    const cv::Matx33d Gn = normalised(Ti * G * Tw.inv());
    double g[8];
    for (int k = 0; k < 8; k++)
        g[k] = Gn(k / 3, k % 3);
    cv::Mat A((int)(2 * W.size()), 8, CV_64F, cv::Scalar(0));
    double ss = 0;
    for (size_t i = 0; i < W.size(); i++) {
        const cv::Point2d X = apply(Tw, W[i]), y = apply(Ti, I[i]);
        const double w = g[6] * X.x + g[7] * X.y + 1.0;
        const double u = (g[0] * X.x + g[1] * X.y + g[2]) / w,
                     v = (g[3] * X.x + g[4] * X.y + g[5]) / w;
        ss += (y.x - u) * (y.x - u) + (y.y - v) * (y.y - v);
        double *ru = A.ptr<double>((int)(2 * i)), *rv = A.ptr<double>((int)(2 * i + 1));
        ru[0] = X.x / w, ru[1] = X.y / w, ru[2] = 1 / w;
        rv[3] = X.x / w, rv[4] = X.y / w, rv[5] = 1 / w;
        ru[6] = -u * X.x / w, ru[7] = -u * X.y / w;
        rv[6] = -v * X.x / w, rv[7] = -v * X.y / w;
    }
    const int dof = std::max(1, (int)(2 * W.size()) - 8 - 3 * placed);
    cv::Mat cov;
    cv::invert(A.t() * A, cov, cv::DECOMP_SVD);
    cov *= ss / dof;
    std::vector<double> out;
    for (const cv::Point2d &x : xs) {
        const cv::Point2d xn = apply(Ti, x);
        cv::Mat gr(8, 1, CV_64F);
        for (int k = 0; k < 8; k++) {
            double gp[8], gm[8];
            std::copy(g, g + 8, gp);
            std::copy(g, g + 8, gm);
            const double e = 1e-6 * std::max(1.0, std::fabs(g[k]));
            gp[k] += e;
            gm[k] -= e;
            gr.at<double>(k) = (log_area_scale(gp, xn) - log_area_scale(gm, xn)) / (2 * e);
        }
        const cv::Mat var = gr.t() * cov * gr;
        out.push_back(std::sqrt(std::max(0.0, var.at<double>(0))));
    }
    return out;
}

/* The corners of every board in the tray frame (placements applied) and in the image. */
void gather(const std::vector<board> &boards, const std::vector<cv::Matx33d> &place,
            std::vector<cv::Point2d> &W, std::vector<cv::Point2d> &I)
{
    W.clear();
    I.clear();
    for (size_t k = 0; k < boards.size(); k++)
        for (size_t i = 0; i < boards[k].local.size(); i++) {
            W.push_back(apply(place[k], boards[k].local[i]));
            I.push_back(boards[k].img[i]);
        }
}

/* The joint fit refined by Levenberg-Marquardt (cv::LMSolver) over the homography and
 * the placements of the boards after the first together, minimising the corners'
 * reprojection error in the image (the maximum-likelihood estimate for corner noise of
 * one variance: Hartley and Zisserman, section 4.2.2); the refinement in turn converges
 * slowly, since a board's placement and the perspective trade off. In normalised
 * coordinates (Tw for the tray, Ti for the image, fixed from the start), so that every
 * parameter is of order 1; the Jacobian by central differences. Parameters: the 8 of the
 * normalised homography (its last entry 1), then per further board its turn and its
 * shift (normalised tray units); refl: each board's reflection (+1 or -1) kept. */
class joint_fit : public cv::LMSolver::Callback
{
  public:
    joint_fit(const std::vector<board> &b, const cv::Matx33d &tw, const cv::Matx33d &ti,
              const std::vector<double> &refl)
        : boards_(b), Tw_(tw), Ti_(ti), refl_(refl)
    {
    }
    static const int NH = 8;
    /* the normalised homography and the boards' placements (mm) from p */
    void unpack(const double *p, cv::Matx33d &Gn, std::vector<cv::Matx33d> &place) const
    {
        Gn = cv::Matx33d(p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], 1.0);
        place.assign(boards_.size(), cv::Matx33d::eye());
        const double s = Tw_(0, 0);
        for (size_t k = 1; k < boards_.size(); k++) {
            const double *q = p + NH + 3 * (k - 1), c = std::cos(q[0]), sn = std::sin(q[0]);
            place[k] =
                cv::Matx33d(c, -sn * refl_[k], q[1] / s, sn, c * refl_[k], q[2] / s, 0, 0, 1);
        }
    }
    bool compute(cv::InputArray param, cv::OutputArray err, cv::OutputArray J) const override
    {
        const cv::Mat p = param.getMat();
        const int n = (int)p.total();
        int m = 0;
        for (const board &b : boards_)
            m += 2 * (int)b.img.size();
        std::vector<double> x(p.ptr<double>(), p.ptr<double>() + n);
        err.create(m, 1, CV_64F);
        cv::Mat e = err.getMat();
        residuals(x.data(), e.ptr<double>());
        if (J.needed()) {
            J.create(m, n, CV_64F);
            cv::Mat jm = J.getMat();
            std::vector<double> rp((size_t)m), rm((size_t)m);
            for (int j = 0; j < n; j++) {
                const double h = 1e-6, x0 = x[(size_t)j];
                x[(size_t)j] = x0 + h;
                residuals(x.data(), rp.data());
                x[(size_t)j] = x0 - h;
                residuals(x.data(), rm.data());
                x[(size_t)j] = x0;
                for (int i = 0; i < m; i++)
                    jm.at<double>(i, j) = (rp[(size_t)i] - rm[(size_t)i]) / (2 * h);
            }
        }
        return true;
    }

  private:
    const std::vector<board> &boards_;
    cv::Matx33d Tw_, Ti_;
    std::vector<double> refl_;
    void residuals(const double *p, double *r) const
    {
        cv::Matx33d Gn;
        std::vector<cv::Matx33d> place;
        unpack(p, Gn, place);
        size_t i = 0;
        for (size_t k = 0; k < boards_.size(); k++) {
            const cv::Matx33d M = Gn * Tw_ * place[k];
            for (size_t c = 0; c < boards_[k].img.size(); c++) {
                const cv::Point2d u = apply(M, boards_[k].local[c]),
                                  y = apply(Ti_, boards_[k].img[c]);
                r[i++] = u.x - y.x;
                r[i++] = u.y - y.y;
            }
        }
    }
};

/* Refines G (tray -> image) and the placements jointly (joint_fit). */
void refine_jointly(const std::vector<board> &boards, cv::Matx33d &G,
                    std::vector<cv::Matx33d> &place)
{
    std::vector<cv::Point2d> W, I;
    gather(boards, place, W, I);
    const cv::Matx33d Tw = normaliser(W), Ti = normaliser(I);
    const cv::Matx33d Gn = normalised(Ti * G * Tw.inv());
    std::vector<double> refl(boards.size(), 1.0);
    cv::Mat p(joint_fit::NH + 3 * (int)(boards.size() - 1), 1, CV_64F);
    for (int k = 0; k < joint_fit::NH; k++)
        p.at<double>(k) = Gn(k / 3, k % 3);
    for (size_t k = 1; k < boards.size(); k++) {
        const cv::Matx33d &P = place[k];
        refl[k] = P(0, 0) * P(1, 1) - P(0, 1) * P(1, 0) < 0 ? -1.0 : 1.0;
        double *q = p.ptr<double>() + joint_fit::NH + 3 * (k - 1);
        q[0] = std::atan2(P(1, 0), P(0, 0));
        q[1] = P(0, 2) * Tw(0, 0);
        q[2] = P(1, 2) * Tw(0, 0);
    }
    cv::Ptr<joint_fit> cb = cv::makePtr<joint_fit>(boards, Tw, Ti, refl);
    cv::LMSolver::create(cb, 100)->run(p);
    cv::Matx33d Gr;
    cb->unpack(p.ptr<double>(), Gr, place);
    G = normalised(Ti.inv() * Gr * Tw);
}

/* The scale of the similarity (Procrustes with scale) that takes the points a onto b:
 * sqrt of the ratio of their spreads about their centroids. */
double spread_ratio(const std::vector<cv::Point2d> &a, const std::vector<cv::Point2d> &b)
{
    cv::Point2d ma(0, 0), mb(0, 0);
    for (size_t i = 0; i < a.size(); i++) {
        ma += a[i];
        mb += b[i];
    }
    ma *= 1.0 / (double)a.size();
    mb *= 1.0 / (double)b.size();
    double sa = 0, sb = 0;
    for (size_t i = 0; i < a.size(); i++) {
        sa += (a[i] - ma).dot(a[i] - ma);
        sb += (b[i] - mb).dot(b[i] - mb);
    }
    return std::sqrt(sb / sa);
}

/* How much two boards disagree in size: board j seen through board k's own homography
 * (its corners mapped into k's frame) has squares s_kj times the size given, board k
 * through j's s_jk; with both right, s_kj = s_jk = 1, with j printed larger by a factor
 * m, s_kj = m and s_jk = 1 / m. The largest |sqrt(s_kj / s_jk) - 1| over the pairs, and
 * which board of the worst pair (the later one). */
double disagreement(const std::vector<board> &boards, size_t &worst)
{
    double dmax = 0;
    worst = 0;
    auto seen = [&](size_t k, size_t j) {
        const cv::Matx33d inv = boards[k].own.inv();
        std::vector<cv::Point2d> q;
        for (const cv::Point2d &p : boards[j].img)
            q.push_back(apply(inv, p));
        return spread_ratio(boards[j].local, q);
    };
    for (size_t k = 0; k < boards.size(); k++)
        for (size_t j = k + 1; j < boards.size(); j++) {
            const double d = std::fabs(std::sqrt(seen(k, j) / seen(j, k)) - 1);
            if (d > dmax) {
                dmax = d;
                worst = j;
            }
        }
    return dmax;
}

} // namespace

cv::Point2d plane_map::to_tray(double x, double y) const
{
    return apply(H, ln && ln->on ? ln->undistort(x, y) : cv::Point2d(x, y));
}

void plane_map::to_tray(std::vector<cv::Point2d> &p) const
{
    if (ln)
        ln->undistort(p);
    for (cv::Point2d &q : p)
        q = apply(H, q);
}

double plane_map::area_scale(double x, double y) const
{
    if (!ln || !ln->on)
        return det_scale(H, cv::Point2d(x, y));
    /* through the lens: the Jacobian by differences over half a pixel */
    const double h = 0.5;
    std::vector<cv::Point2d> p{{x - h, y}, {x + h, y}, {x, y - h}, {x, y + h}};
    to_tray(p);
    const cv::Point2d dx = (p[1] - p[0]) / (2 * h), dy = (p[3] - p[2]) / (2 * h);
    return std::fabs(dx.x * dy.y - dx.y * dy.x);
}

std::string fit_plane(const std::vector<board> &boards, const fc_image_target &t, int Wd, int Hd,
                      plane_map &map, fc_image_calibration &cal)
{
    char msg[240];
    const char *noun = target_noun(t), *one = t.kind == FC_IMAGE_TARGET_ARUCO ? "marker" : "board";
    const size_t K = boards.size();
    std::vector<cv::Matx33d> place(K, cv::Matx33d::eye());
    cv::Matx33d G = boards[0].own;
    std::vector<cv::Point2d> W, I;
    /* the placements and the homography refined in turn, a start for the joint fit */
    for (int it = 0; it < (K > 1 ? 3 : 1); it++) {
        const cv::Matx33d Gi = G.inv();
        for (size_t k = 1; k < K; k++) {
            std::vector<cv::Point2d> onto;
            for (const cv::Point2d &p : boards[k].img)
                onto.push_back(apply(Gi, p));
            place[k] = procrustes(boards[k].local, onto);
        }
        gather(boards, place, W, I);
        cv::Mat h = cv::findHomography(W, I, 0);
        if (h.empty()) {
            std::snprintf(msg, sizeof msg,
                          "the homography to the tray could not be fitted to the %ss' corners",
                          noun);
            return msg;
        }
        G = normalised(cv::Matx33d(h));
    }
    if (K > 1) {
        refine_jointly(boards, G, place);
        gather(boards, place, W, I);
    }
    map.Hinv = G;
    map.H = normalised(G.inv());
    /* the tray's horizon (w = 0) must not cross the photo */
    const cv::Point2d corner[4] = {
        {0, 0}, {(double)Wd, 0}, {0, (double)Hd}, {(double)Wd, (double)Hd}};
    for (const cv::Point2d &c : corner) {
        const double w = map.H(2, 0) * c.x + map.H(2, 1) * c.y + map.H(2, 2);
        if (!(w > 0)) {
            std::snprintf(msg, sizeof msg,
                          "the plane fitted to the %ss has its horizon inside the photo "
                          "(corner %.0f,%.0f): the %ss are inconsistent",
                          noun, c.x, c.y, noun);
            return msg;
        }
    }
    cal.kind = t.kind;
    cal.boards = (int)K;
    cal.corners = W.size();
    double s2 = 0, s2mm = 0, emax = 0;
    for (size_t i = 0; i < W.size(); i++) {
        const cv::Point2d e = I[i] - apply(G, W[i]), f = apply(map.H, I[i]) - W[i];
        s2 += e.dot(e);
        s2mm += f.dot(f);
        emax = std::max(emax, std::sqrt(e.dot(e)));
    }
    cal.residual_rms_px = std::sqrt(s2 / (double)W.size());
    cal.residual_max_px = emax;
    cal.residual_rms_mm = std::sqrt(s2mm / (double)W.size());
    size_t worst = 0;
    cal.board_disagreement = disagreement(boards, worst);
    for (int k = 0; k < 9; k++)
        cal.homography[k] = map.H(k / 3, k % 3);
    const cv::Point2d centre(0.5 * Wd, 0.5 * Hd);
    /* tilt from the anisotropy of the tray-to-image map at the image centre */
    cv::Mat sv;
    cv::SVD::compute(cv::Mat(jacobian(G, map.to_tray(centre.x, centre.y))), sv);
    const double s1 = sv.at<double>(0), s2v = sv.at<double>(1);
    cal.anisotropy = s1 / s2v;
    cal.tilt_deg = std::acos(std::min(1.0, s2v / s1)) * 180.0 / PI_;
    cal.mm_per_px_centre = std::sqrt(map.area_scale(centre.x, centre.y));
    cal.mm_per_px_min = cal.mm_per_px_max = cal.mm_per_px_centre;
    for (const cv::Point2d &c : corner) {
        const double s = std::sqrt(map.area_scale(c.x, c.y));
        cal.mm_per_px_min = std::min(cal.mm_per_px_min, s);
        cal.mm_per_px_max = std::max(cal.mm_per_px_max, s);
    }
    const std::vector<cv::Point2d> at = {centre, corner[0], corner[1], corner[2], corner[3]};
    const std::vector<double> u = area_uncertainty(G, W, I, (int)K - 1, at);
    cal.area_uncertainty_centre = u[0];
    cal.area_uncertainty_max = *std::max_element(u.begin(), u.end());
    if (cal.board_disagreement > MAX_DISAGREEMENT) {
        std::snprintf(msg, sizeof msg,
                      "the %ss disagree: %s %zu's squares, seen through another "
                      "%s, differ by %.1f%% (over %.0f%%: another size, or not on one plane)",
                      noun, one, worst + 1, one, 100 * cal.board_disagreement,
                      100 * MAX_DISAGREEMENT);
        return msg;
    }
    return "";
}

} // namespace fc_img

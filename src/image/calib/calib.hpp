/* feedcov image front end: calibration targets, the tray plane and the measurement on it
 * (src/image/calib/). Internal (C++ only). GPL-3.0-or-later.
 *
 *   chessboard.cpp      the printed chessboards of a pattern found in the photo;
 *   homography.cpp      one homography from the image to the tray over every corner,
 *                       what it is worth (residuals, tilt, pixel size, uncertainty);
 *   board_mask.cpp      the boards painted over, and particles reaching them found;
 *   plane_measure.cpp   a particle's quantities on the tray plane.
 * Coordinates are feedcov's (image.h): pixel (i, j) covers [i, i+1] x [j, j+1]. Every
 * function is reentrant. */
#ifndef FEEDCOV_IMAGE_CALIB_HPP
#define FEEDCOV_IMAGE_CALIB_HPP

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "feedcov/image.h"

namespace fc_img
{

/* One board (or marker) found: its corners in the image (a chessboard's inner corners
 * in OpenCV's order, row after row of target.cols corners; a marker's 4 corners
 * clockwise from its top left) and in its own frame (mm: a chessboard's corner (i, j) at
 * (i s, j s), a marker's at (0, 0), (s, 0), (s, s), (0, s)), its homography from its own
 * frame to the image (its corners alone), and the printed pattern's extent in its own
 * frame, mm (a chessboard's outer squares, a marker's black square), the margin not
 * included. */
struct board {
    std::vector<cv::Point2d> img, local;
    cv::Matx33d own;
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int id = -1; /* a marker's id in its dictionary; -1 for a chessboard */
};

/* img (8 or 16 bit, 1, 3 or 4 channels) as an 8-bit grey image of its own (chessboard.cpp). */
cv::Mat grey8(const cv::Mat &img);

/* The boards of target t in img (8 or 16 bit, 1 or 3 channels): each found with
 * findChessboardCornersSB (sub-pixel), painted over in a grey copy, and looked for again,
 * up to 8. Returns "" when the boards are usable, else why not (none found, a board cut
 * by the frame, not the number asked for); the boards found are in out either way. */
std::string find_boards(const cv::Mat &img, const fc_image_target &t, std::vector<board> &out);

/* The ArUco markers of target t in img (aruco.cpp): detectMarkers, corners refined to
 * sub-pixel accuracy, sorted by id (then place). Returns "" when they are usable, else
 * why not (none or one found, a marker's white margin cut by the frame, not the number
 * asked for); the markers found are in out either way. */
std::string find_markers(const cv::Mat &img, const fc_image_target &t, std::vector<board> &out);

/* The side of one cell of a marker's grid (its bits and the black frame), mm. */
double marker_cell_mm(const fc_image_target &t);

/* The white margin painted over around each board or marker, mm (t.border_mm, or when it
 * is negative one square or one marker cell). */
double target_border_mm(const fc_image_target &t);

/* What the target is called in messages: "chessboard" or "ArUco marker". */
const char *target_noun(const fc_image_target &t);

/* The region of board b on the tray, in px: its printed pattern and margin_mm beyond,
 * as a quadrilateral (board_mask.cpp). */
std::vector<cv::Point2f> board_quad(const board &b, double margin_mm);

/* A calibrated camera's lens (lens.cpp): off without a camera. Points in feedcov's frame
 * (pixel centres at +0.5) undistorted into the ideal pinhole image, in px. */
struct lens {
    bool on = false;
    cv::Matx33d K;
    cv::Vec<double, 5> dist;
    double rms_px = 0;
    explicit lens(const fc_image_camera *c = nullptr);
    /* throws failure FC_EINVAL, naming the image name, if c (not null) was calibrated at
     * another size than W x H */
    static void check_size(const fc_image_camera *c, int W, int H, const char *name);
    void undistort(std::vector<cv::Point2d> &p) const;
    void undistort(std::vector<cv::Point2f> &p) const;
    void undistort_xy(std::vector<double> &xy) const; /* x0 y0 x1 y1 ... */
    cv::Point2d undistort(double x, double y) const;
};

/* The map from the photo to the tray plane: the lens undone (if ln is on), then H (ideal
 * px -> mm, h22 = 1; Hinv its inverse). */
struct plane_map {
    cv::Matx33d H, Hinv;
    const lens *ln = nullptr;
    cv::Point2d to_tray(double x, double y) const;
    /* every point of p mapped (one call of the lens's undistortion for all) */
    void to_tray(std::vector<cv::Point2d> &p) const;
    /* |det| of the Jacobian of the map at (x, y): mm^2 per px^2 there */
    double area_scale(double x, double y) const;
};

/* Fits the map over every corner of the boards (homography.cpp): the first board's frame
 * is the tray's, each further board placed in it by a rigid motion, the homography and
 * the placements refined in turn. Fills cal (all but seconds). Returns "" or why the
 * boards cannot be used together (they disagree). W x H: the image. */
std::string fit_plane(const std::vector<board> &boards, const fc_image_target &t, int W, int H,
                      plane_map &map, fc_image_calibration &cal);

/* Paints the boards' regions (board_quad with the target's border, 2 px more) in img
 * with the median colour of a band around each, and returns in region the painted pixels
 * (CV_8U, 255) (board_mask.cpp). */
void paint_boards(cv::Mat &img, const std::vector<board> &boards, const fc_image_target &t,
                  cv::Mat &region);

/* Whether a particle whose hull is hull (image px) and thresholded box bbox comes within
 * ring + 2 px of region (board_mask.cpp). */
bool reaches_region(const cv::Mat &region, const std::vector<cv::Point2f> &hull,
                    const cv::Rect &bbox, int ring);

/* The particle p on the tray plane (plane_measure.cpp; see fc_plane_particle): from its
 * hull and outline (x0 y0 x1 y1 ..., may be empty); the outline mapped into outline_mm
 * if not null. */
void plane_measure(const plane_map &m, const fc_particle &p, const std::vector<cv::Point2f> &hull,
                   const std::vector<double> &outline, fc_plane_particle &out,
                   std::vector<double> *outline_mm);

} // namespace fc_img

#endif

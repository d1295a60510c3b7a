/* feedcov: the image front end. Finds particles in a photo or scan of a sample spread
 * on a tray or sheet and measures each one's area and convex-hull perimeter, the two
 * quantities the predictor needs (shape factor s = P / sqrt(4 pi A), section 2.2).
 *
 * Copyright (C) 2026 the feedcov authors. GPL-3.0-or-later.
 *
 * Implemented in C++ over OpenCV (src/image/); this header is plain C11 and no C++
 * exception crosses it: every function catches everything and returns a status.
 *
 * Pipeline (each stage reported in fc_image_report, each can be switched):
 *   0. calibration target (only if asked for): the boards found, the homography to the
 *      tray fitted, the boards painted over (see fc_image_target);
 *   1. background: the median colour of the image (light or dark), and, only where
 *      the background measurably varies, a smooth background surface from tiles;
 *   2. distance from the background: Euclidean colour distance, so that particles of
 *      any colour (also light ones on white) are found;
 *   3. threshold on that distance: Otsu, raised above the background noise, or set;
 *   4. blobs: outer contours of the thresholded mask (holes filled);
 *   5. split: a blob whose outline has two deep concavities is cut between them
 *      (touching convex particles), only where a blob is evidently several;
 *   6. border: particles whose measuring zone reaches the image edge are left out and
 *      the others carry Miles-Lantuejoul edge-correction weights;
 *   7. sub-pixel measurement from the grey levels (see fc_particle), and with a target
 *      on the tray plane (fc_plane_particle).
 *
 * Coordinates: pixel (i, j) covers [i, i+1] x [j, j+1]; its centre is (i+0.5, j+0.5).
 */
#ifndef FEEDCOV_IMAGE_H
#define FEEDCOV_IMAGE_H

#include <stddef.h>
#include <stdint.h>

#include "feedcov/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The functions below are the only symbols libfeedcov_image exports. */
#if defined(FC_IMAGE_BUILDING) && defined(__GNUC__)
#define FC_IMAGE_API __attribute__((visibility("default")))
#else
#define FC_IMAGE_API
#endif

/* A three-way switch for a stage: decide from the image, always, never. */
typedef enum fc_image_switch {
    FC_IMAGE_AUTO = 0,
    FC_IMAGE_ON = 1,
    FC_IMAGE_OFF = 2
} fc_image_switch;

/* The curvature correction's constant, in px: a boundary point on a convex edge of
 * curvature k (1/px) lies about FC_IMAGE_CURVATURE_BETA * k px inside it (the
 * straight-edge inversion of a pixel's coverage, and the hull's chords across the points).
 * Fitted by tools/curvature_fit.sh on synthetic ellipses (see the README). */
#define FC_IMAGE_CURVATURE_BETA 0.147

/* The blurred outlines' curvature correction's constants: the 0.5 level of a curved edge
 * blurred by sigma px lies inside it by about sigma^2 k / 2, so a smooth blurred outline
 * (no corner restored) of hull perimeter P, at least 3 sigma in equivalent radius, is
 * offset outward by (K - C sigma) J pi sigma^2 / P px, sigma estimated from its edge
 * width, J the integral of the curvature squared of the ellipse of its moments over a
 * circle's (1 to 3 for aspect ratios 1 to 3).
 * Fitted by tools/curvature_fit.sh on blurred synthetic ellipses (see the README). */
#define FC_IMAGE_BLUR_CURVATURE_K 1.848
#define FC_IMAGE_BLUR_CURVATURE_C 0.812

/* Calibration targets: a photo's own scale and perspective (fc_image_options.target).
 * With a chessboard, every board of its pattern lying on the tray is found (OpenCV
 * calib3d, findChessboardCornersSB, sub-pixel corners), one homography from the image to
 * the tray plane is fitted over all their corners (least squares in the image, Hartley and
 * Zisserman, Multiple View Geometry, 2nd ed., sections 4.1-4.2), and each particle's
 * physical quantities are computed on the tray plane from its outline and hull mapped
 * through it (fc_plane_particle). The boards and their white border are painted over with
 * the colour around them before segmentation and never counted as particles; a particle
 * reaching a board's region is left out (fc_image_report.rejected_target). ArUco markers
 * (OpenCV's aruco module, detectMarkers with sub-pixel corners) serve the same way: each
 * marker is a board of 4 corners (its black square's), and all of them enter the one fit. */
typedef enum fc_image_target_kind {
    FC_IMAGE_TARGET_NONE = 0,       /* no target: pixel units only */
    FC_IMAGE_TARGET_CHESSBOARD = 1, /* printed chessboards of one pattern */
    FC_IMAGE_TARGET_ARUCO = 2       /* printed ArUco markers of one dictionary and size */
} fc_image_target_kind;

typedef struct fc_image_target {
    fc_image_target_kind kind;
    /* chessboard: inner corners per row and per column, as OpenCV's patternSize (a board
     * of 7 x 5 squares has 6 x 4); each 2..64. ArUco: unused. */
    int cols, rows;
    /* chessboard: side of a square on the tray, mm (> 0); ArUco: side of a marker's black
     * square (its outer edge), mm (> 0) */
    double square_mm;
    /* the margin beyond a board's outer squares or a marker's black square (the white
     * border) that is painted over and kept free of particles, mm; negative: one square
     * (chessboard) or one cell of the marker's grid (ArUco). Default -1. */
    double border_mm;
    /* boards (or markers) expected: 0 any number from 1 to 8, else exactly this many
     * (1..8); a photo with another number is refused (FC_IMAGE_NO_TARGET). Default 0. */
    int boards;
    /* ArUco: the dictionary, OpenCV's number of it (cv::aruco::PREDEFINED_DICTIONARY_NAME,
     * 0..20: DICT_4X4_50 = 0 ... DICT_APRILTAG_36h11 = 20; fc_image_aruco_dictionary
     * gives it from its name). Chessboard: unused. Default 0. */
    int dictionary;
} fc_image_target;

/* The number of OpenCV's predefined ArUco dictionary called name ("4X4_50", "5X5_100",
 * ..., "7X7_1000", "ARUCO_ORIGINAL", "APRILTAG_16h5", "APRILTAG_25h9", "APRILTAG_36h10",
 * "APRILTAG_36h11"; a "DICT_" prefix and the letters' case are ignored), or -1 if there is
 * none of that name. Thread-safe. */
FC_IMAGE_API int fc_image_aruco_dictionary(const char *name);

typedef struct fc_image_options {
    /* sizeof(fc_image_options) as the caller was compiled with, set by
     * fc_image_options_default: options added to later versions go at the end, and a
     * caller built against an earlier header gets their defaults. Fill the struct with
     * fc_image_options_default, then change what you need. */
    size_t size;
    /* Largest accepted image, width x height, checked from the file header before any
     * pixel buffer is allocated. Default 250 million. */
    unsigned long long max_pixels;
    /* Threshold on the colour distance from the background, as a fraction of full scale
     * (0 < t < 1.8); negative: automatic (Otsu, raised above the noise). Default -1. */
    double threshold;
    /* Blobs with fewer thresholded pixels are rejected as too small. Default 20. */
    double min_area_px;
    /* Which colour is the background: AUTO the median colour, unless another main colour
     * of the smooth parts of the image clearly looks like the background (its complement
     * falls apart into compact islands, the particles, where the median's does not: a
     * tray more than half covered); ON the colour that looks most like it; OFF the median.
     * Default AUTO. */
    fc_image_switch background;
    /* Uneven-lighting correction: AUTO corrects only when the background varies by more
     * than a quarter of the threshold. Default AUTO. */
    fc_image_switch lighting;
    /* Faint particles: AUTO and ON look for them in the image smoothed by a Gaussian of
     * 1 px, whose colour distance from the background exceeds 4.5 times the smoothed
     * background's noise (4 for grey), away from the particles over the threshold; OFF
     * only the threshold. Default AUTO. */
    fc_image_switch faint;
    /* Textured particles: AUTO and ON fill whole each region of the image smoothed by 2 px
     * (thresholded at 4.5 times its background noise, 4 for grey) that holds three pieces
     * of the threshold's mask or more and that the mask covers by less than 60 %: a particle whose
     * texture reaches the background's colour, found in pieces; OFF leaves the pieces. Default
     * AUTO. */
    fc_image_switch texture;
    /* Cast shadows: AUTO and ON (1) measure a particle whose blob holds a cast shadow (a
     * plateau of coverage between 0.12 and 0.7 on at least 8 % of its pixels and ring) by
     * its colour orthogonal to the tray's (colour images, where that is a good part of its
     * contrast: a shadow is the tray's colour, darker) or else against a local background
     * field (the mean of the flat background-like pixels within about 2 px), and (2) where
     * shadows join particles into a blob that is not convex, take the blob's shadow-like
     * pixels (colour images) in thin regions reaching its outline off to part them; OFF
     * neither. Default AUTO. */
    fc_image_switch shadows;
    /* Splitting of touching particles: AUTO cuts only blobs with two concavities deeper
     * than max(2 px, 0.15 equivalent radius); ON also cuts shallower ones (>= 1 px);
     * OFF never cuts. Default AUTO. */
    fc_image_switch split;
    /* Choice of the boundary points by their neighbours' coverage instead of their own,
     * which noise biases outward: AUTO where the background's noise exceeds 0.03 of a
     * particle's contrast; ON always; OFF never. Default AUTO. */
    fc_image_switch edge_select;
    /* Which coverage locates the edges of colour particles: AUTO the luma's (brightness,
     * Y = 0.299 R + 0.587 G + 0.114 B) where the file stores the chroma coarser than the
     * luma (JPEG 4:2:0 or 4:2:2: upsampling blurs the colour edges, the luma keeps them
     * sharp), else the colour distance's; ON the luma's for every colour image; OFF never.
     * The luma's only for a particle whose luma contrast is at least a quarter of its
     * colour distance from the background; area and moments always come from the colour
     * coverage, which a blur does not bias. Default AUTO. */
    fc_image_switch luma_edges;
    /* 1: keep particles cut by the image border (border = 1, weight = 0). Default 0. */
    int keep_border;
    /* 1: sub-pixel measurement from grey levels (default); 0: plain pixel counts and the
     * convex hull of pixel centres (for comparison only; under-reads). */
    int subpixel;
    /* 1: correct the hull for curvature (default): on sharp outlines that are not noisy,
     * each hull vertex on a curved part is moved outward by FC_IMAGE_CURVATURE_BETA times
     * the local curvature; blurred smooth outlines are offset outward as a whole
     * (FC_IMAGE_BLUR_CURVATURE_K, _C; see fc_particle); 0: the hull as the boundary points
     * give it. */
    int curvature;
    /* Width in pixels of the ring around a blob over which anti-aliased coverage is
     * summed (1..8), or 0: automatic (default): 2, and where most particles' outlines are
     * blurred, ceil(3 sigma - 0.05) of their median blur sigma (at most 8), judged on a
     * sample of 256 particles spread over the image (all of them below 512) measured with
     * 2 px, the particles then measured with the ring chosen (fc_image_report.ring_px
     * says which). */
    int ring_px;
    /* Threads for the per-particle stage; 0: all cores. Default 0. */
    int threads;
    /* 1: keep what fc_image_overlay_png needs (the decoded image and every outline).
     * Default 0. */
    int want_overlay;
    /* 1: keep every particle's outline for fc_image_result_outline. Default 0. */
    int want_outlines;
    /* Growing the blobs below the threshold (hysteresis): AUTO and ON add to each blob the
     * pixels connected to it whose colour distance from the background, in the image
     * smoothed by 1 px, exceeds half the threshold (or 4.5 times the smoothed
     * background's noise, where that is more), and that are not shadow-like, where the
     * shadow test runs (colour images, shadows not OFF): the parts of a particle near
     * the tray's colour that the threshold leaves out; OFF only the threshold. Default
     * AUTO. */
    fc_image_switch grow;
    /* The calibration target, if any (see fc_image_target). Default none. */
    fc_image_target target;
    /* The camera's lens (fc_image_camera, from fc_image_calibrate_camera or
     * fc_image_camera_read), used with a target: the boards' corners and the particles'
     * outlines and hulls are undistorted (cv::undistortPoints) before they are mapped to
     * the tray; the image itself is not resampled. It must have been calibrated at the
     * image's size (else FC_EINVAL). Read during the call only, owned by the caller.
     * Default NULL (no lens correction). */
    const struct fc_image_camera *camera;
    /* A pile with no tray in view (gravel, pebbles): ON parts the image along the dark
     * gaps and edges between the particles (a watershed from the particles' cores, see
     * fc_image_report.pile) instead of thresholding against a background colour, and
     * measures the regions by plain pixel counts (no background, so no sub-pixel edge,
     * shadow, faint, texture or growing stage); OFF (the default) thresholds. AUTO is
     * OFF. */
    fc_image_switch pile;
} fc_image_options;

/* Fills opt with the defaults above. */
FC_IMAGE_API void fc_image_options_default(fc_image_options *opt);

/* A caller-owned image in memory: 8- or 16-bit samples, 1 (grey), 3 (BGR) or 4 (BGRA,
 * alpha ignored) channels, rows stride bytes apart. */
typedef struct fc_image_view {
    const void *data;
    int width, height;
    int channels;   /* 1, 3 or 4 */
    int depth_bits; /* 8 or 16 */
    size_t stride;  /* bytes from one row to the next */
} fc_image_view;

/* One measured particle. Lengths in pixels, areas in square pixels.
 *   area_px: the anti-aliased coverage summed over the blob and its ring: each pixel
 *     contributes (I - B) . u / D, its colour I projected on the direction u from the
 *     local background B to the particle's own interior colour, D that colour's
 *     distance from B (1 inside, 0 on background, the covered fraction on the edge);
 *   hull_perimeter_px, hull_area_px: of the convex hull of sub-pixel boundary points:
 *     one per edge pixel (0.1 < coverage < 0.9), at the distance from its centre that
 *     gives its coverage for a straight box-filtered edge along the coverage gradient
 *     (the luma's coverage instead where luma_edges says so);
 *     where the edge is blurred (more than 1.6 edge pixels per pixel of outline), the
 *     0.5 level of the coverage interpolated between pixel centres instead; then
 *     straight edges are refitted and corners between them restored; on sharp outlines
 *     that are not noisy, every hull vertex between two sides shorter than 3 px (a
 *     curved part) is moved outward along its bisector by FC_IMAGE_CURVATURE_BETA times
 *     the curvature there (its turning angle over the mean of its two sides); on a
 *     blurred outline where no corner was restored, the hull is offset outward by
 *     (K - C sigma) J pi sigma^2 / P (FC_IMAGE_BLUR_CURVATURE_K, _C); the perimeter is
 *     raised to sqrt(4 pi area) when noise would make it smaller, so shape_factor >= 1,
 *     and the hull area to the area, so solidity <= 1;
 *   feret_max/min_px: largest and smallest caliper width of that hull;
 *   aspect_ratio: major over minor axis of the coverage-moment ellipse (as ImageJ's AR);
 *   weight: Miles-Lantuejoul weight W H / ((W - w) (H - h)), w and h the sizes of the
 *     zone that must lie inside the W x H image for the particle to be kept; 0 for a
 *     border particle kept with keep_border. */
typedef struct fc_particle {
    double cx_px, cy_px; /* coverage-weighted centroid */
    double area_px;
    double hull_perimeter_px;
    double hull_area_px;
    double solidity; /* area_px / hull_area_px, <= 1 */
    double feret_max_px, feret_min_px;
    double eq_diameter_px; /* sqrt(4 area / pi) */
    double aspect_ratio;
    double shape_factor; /* hull_perimeter / sqrt(4 pi area), >= 1 */
    double weight;
    int border;                         /* 1: cut by the image border (only with keep_border) */
    int split;                          /* 1: a part of a blob that was split */
    int bbox_x, bbox_y, bbox_w, bbox_h; /* of the thresholded pixels */
} fc_particle;

/* One particle on the tray plane (a calibration target was given): every quantity of
 * fc_particle that has a unit, in mm, from the particle's outline and hull mapped through
 * the image-to-tray homography (fc_image_calibration.homography):
 *   area_mm2 = area_px * A(H(outline)) / A(outline): the coverage area times the mean of
 *     the map's area scale over the particle (A the shoelace area; exact for the polygon,
 *     so perspective across the particle is accounted for, not only at its centre);
 *     without an outline, the hull's ratio instead;
 *   hull_perimeter_mm, hull_area_mm2, feret_*_mm: of the mapped hull (a homography keeps
 *     a convex polygon on one side of the vanishing line convex), times the px value over
 *     the unmapped hull's (the px value's corrections carried over);
 *   eq_diameter_mm = sqrt(4 area_mm2 / pi);
 *   cx_mm, cy_mm: the centroid on the tray, in the frame of the first board found
 *     (origin at its first inner corner, axes along its rows and columns);
 *   aspect_ratio: the image's (fc_particle.aspect_ratio) times the ratio of the mapped
 *     outline's inertia-ellipse aspect ratio to the unmapped one's (at least 1);
 *   mm_per_px: sqrt of the map's area scale at the centroid (the local pixel size). */
typedef struct fc_plane_particle {
    double cx_mm, cy_mm;
    double area_mm2;
    double hull_perimeter_mm;
    double hull_area_mm2;
    double feret_max_mm, feret_min_mm;
    double eq_diameter_mm;
    double aspect_ratio;
    double mm_per_px;
} fc_plane_particle;

/* Why an image gave no particles (the call still returns FC_OK). */
typedef enum fc_image_verdict {
    FC_IMAGE_MEASURED = 0,      /* at least one particle */
    FC_IMAGE_NO_PARTICLES = 1,  /* nothing stands out from the background, or all rejected */
    FC_IMAGE_NO_BACKGROUND = 2, /* the foreground covers (almost) the whole image */
    FC_IMAGE_NO_TARGET = 3      /* a calibration target was asked for and is missing, cut
                                 * by the frame, not the number expected, or its boards
                                 * disagree: nothing measured (verdict_reason says which) */
} fc_image_verdict;

/* What the calibration target gave (fc_image_report.calib; all 0 without a target).
 * Reprojection residuals: the detected corners against the fitted homography's images
 * of their board positions. tilt_deg: the angle between the tray and the image plane,
 * acos(s2 / s1) of the singular values of the tray-to-image map's Jacobian at the image
 * centre (exact for a pinhole camera whose principal point is the image centre, square
 * pixels; docs/methods.md). mm_per_px: sqrt of the image-to-tray map's area scale
 * |det J|, at the image centre and its least and largest over the image (a homography's
 * |det J| is extreme at the image's corners). area_uncertainty: the relative standard
 * uncertainty of an area from the homography's fit (corner noise estimated from the
 * residuals, propagated through the least-squares covariance), at the image centre and
 * its largest over the image. board_disagreement: the largest relative difference of a
 * board's own pixel size (its homography alone, at its centre) from the joint fit's
 * there; boards that differ by more than 2 % are refused. */
typedef struct fc_image_calibration {
    fc_image_target_kind kind;
    int boards;     /* boards (or markers) found */
    size_t corners; /* corners used in the fit (a marker's are its 4) */
    double residual_rms_px, residual_max_px;
    double residual_rms_mm; /* the same on the tray: detected corners mapped there */
    double tilt_deg;
    double anisotropy; /* s1 / s2 at the image centre (1: square to the camera) */
    double mm_per_px_centre, mm_per_px_min, mm_per_px_max;
    double area_uncertainty_centre, area_uncertainty_max;
    double board_disagreement;
    double homography[9]; /* image px -> tray mm, row-major, h[8] = 1 */
    double seconds;       /* finding the boards and fitting */
    /* 1: the corners and outlines were undistorted with fc_image_options.camera, whose
     * calibration's rms error is camera_rms_px */
    int lens_corrected;
    double camera_rms_px;
} fc_image_calibration;

/* A camera's lens: the pinhole camera matrix and the Brown-Conrady distortion as OpenCV
 * models it (calib3d; docs/methods.md): a point at normalised coordinates (x, y) =
 * ((u - cx) / fx, (v - cy) / fy) of an ideal pinhole image is seen at
 * x (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x y + p2 (r^2 + 2 x^2), and likewise for y, with
 * r^2 = x^2 + y^2. Pixel coordinates here are OpenCV's (pixel centres at integers), not
 * feedcov's. */
typedef struct fc_image_camera {
    int width, height;         /* the image size it was calibrated at, px */
    double fx, fy, cx, cy;     /* focal lengths and principal point, px */
    double k1, k2, p1, p2, k3; /* distortion coefficients (OpenCV's order) */
    double rms_px;             /* rms reprojection error of the calibration over every corner, px */
    int views;                 /* boards (views) the calibration used */
} fc_image_camera;

/* One photo of a camera calibration (fc_image_calibrate_camera). */
typedef struct fc_image_camera_view {
    int boards;       /* boards found and used */
    double rms_px;    /* rms reprojection error of this photo's corners, px (0: none used) */
    char reason[200]; /* why no board of it was used ("" if boards > 0) */
} fc_image_camera_view;

/* The camera matrix and distortion from n photos of the chessboards of target t
 * (cv::calibrateCamera, Zhang, IEEE PAMI 22 (2000) 1330-1334, over every board found in
 * every photo, each board a view; k3 fixed at 0, as advised for lenses that are not
 * fisheye or wide-angle). All photos must have one size. opt gives max_pixels and
 * threads (NULL: defaults). views (n entries, caller-owned, may be NULL) gets each
 * photo's boards and residual. Refused with FC_EINVAL and a message: photos of different
 * sizes, fewer than 3 boards in all, or a fit whose rms error exceeds 1 px (boards bent
 * or corners wrong); FC_EIO etc. for a photo that cannot be read. Reentrant. */
FC_IMAGE_API fc_status fc_image_calibrate_camera(const char *const *paths, size_t n,
                                                 const fc_image_target *t,
                                                 const fc_image_options *opt, fc_image_camera *cam,
                                                 fc_image_camera_view *views, fc_error *err);

/* The camera file (JSON, docs/cli.md): *json a NUL-terminated text, malloc'ed, freed by
 * the caller with free(). Reentrant. */
FC_IMAGE_API fc_status fc_image_camera_to_json(const fc_image_camera *cam, char **json,
                                               fc_error *err);
/* A camera file's text (len bytes, need not be NUL-terminated) into cam; FC_EFORMAT with
 * the reason for text that is not a camera file, or whose values are out of range.
 * name is used in messages. Reentrant. */
FC_IMAGE_API fc_status fc_image_camera_parse(const char *text, size_t len, const char *name,
                                             fc_image_camera *cam, fc_error *err);
/* fc_image_camera_parse on the file at path (FC_EIO if it cannot be read). */
FC_IMAGE_API fc_status fc_image_camera_read(const char *path, fc_image_camera *cam, fc_error *err);

/* What the pipeline found and did. Colours are fractions of full scale, B, G, R order. */
typedef struct fc_image_report {
    int width, height, channels, depth_bits;
    double background[3];         /* the median background colour (grey: all three equal) */
    int background_light;         /* 1: lighter than mid-grey */
    int background_by_appearance; /* 1: not the median colour (fc_image_options.background) */
    char background_reason[160];  /* how it was chosen */
    double lighting_range;        /* largest tile background's distance from the median */
    int lighting_corrected;
    char lighting_reason[160];
    double threshold; /* used, as a fraction of full scale */
    double threshold_otsu, noise_floor;
    double noise;             /* the background's noise: sd per channel (Gaussian estimate) */
    double faint_threshold;   /* on the smoothed colour distance for faint particles; 0:
                               * none looked for */
    size_t textured_filled;   /* regions filled whole as textured particles */
    double texture_threshold; /* on the colour distance of the image smoothed by 2 px; 0:
                               * none looked for */
    int threshold_manual;
    size_t blobs;               /* outer contours of the mask */
    size_t rejected_small;      /* too small */
    size_t rejected_border;     /* cut by the border (left out) */
    size_t split_blobs;         /* blobs that were split */
    size_t split_parts;         /* parts they gave */
    size_t shadows_removed;     /* blobs whose cast shadow was taken off */
    double shadow_tolerance;    /* of the shadow test (0: no shadows looked for) */
    size_t rejected_degenerate; /* measured as no particle can be, left out: a value not
                                 * finite, an area not positive, the own colour (inside the
                                 * blob) within half the threshold of the background, or a
                                 * coverage area below a quarter of the blob's pixels or
                                 * above twice its pixels and ring */
    size_t perimeter_raised;
    size_t hull_area_raised; /* hull areas raised to the area (solidity <= 1) */
    size_t blurred_edges;    /* particles whose outline came from the 0.5 level (blurred) */
    size_t noisy_edges;      /* particles whose boundary points were chosen by their
                              * neighbours' coverage: noise over contrast above 0.03 */
    size_t curved_outlines;  /* particles whose hull was corrected for curvature */
    /* a JPEG's chroma resolution below its luma's, across and down: 2 2 for 4:2:0, 1 1
     * for full resolution, grey images and other formats */
    int chroma_sampling[2];
    size_t luma_edges;        /* particles whose edges were located in the luma (luma_edges) */
    size_t chroma_coverage;   /* particles in a cast shadow measured by the colour orthogonal
                               * to the tray's, which the shadow does not change */
    size_t field_coverage;    /* particles in a cast shadow measured against a local
                               * background field */
    int ring_px;              /* the ring the particles were measured with */
    int ring_auto;            /* 1: chosen automatically (fc_image_options.ring_px 0) */
    double blur_sigma_median; /* of the blurred outlines (0: none), px, with ring 2 or the
                               * ring asked for; with the automatic ring, those of the
                               * sample it was chosen on */
    size_t particles;         /* rows in the result */
    double foreground_fraction;
    fc_image_verdict verdict;
    char verdict_reason[160];
    double seconds_decode, seconds_measure;
    /* seconds_measure by stage: background and threshold from a subsample, the mask,
     * the blobs (contours, fill, split), the particles' measurement */
    double seconds_background, seconds_mask, seconds_blobs, seconds_particles;
    /* A check of the segmentation by the outlines' convexity. Particles that are convex
     * or nearly so (the paper's stones, chips, flakes, grains) are found with outlines of
     * solidity near 1; a segmentation that finds pieces of them, or joins several, gives
     * outlines far from convex. Of the particles of at least FC_IMAGE_CONVEXITY_MIN_AREA
     * px^2, convexity_checked were looked at and nonconvex have solidity below
     * FC_IMAGE_CONVEXITY_SOLIDITY; segmentation_warning is 1 where those are more than
     * FC_IMAGE_CONVEXITY_SHARE of at least FC_IMAGE_CONVEXITY_MIN_COUNT, with the reason
     * in segmentation_reason (empty otherwise). Particles that are not convex by nature
     * raise it too: the reason says so. */
    size_t grown_px;       /* pixels the blobs grew by (fc_image_options.grow) */
    double grow_threshold; /* its low threshold; 0: the blobs were not grown */
    size_t convexity_checked, nonconvex;
    int segmentation_warning;
    char segmentation_reason[240];
    /* the calibration target (fc_image_options.target) */
    fc_image_calibration calib;
    size_t rejected_target; /* particles left out because they reach a board's region */
    /* pile mode (fc_image_options.pile): 1 if it ran, the black top-hat's radius that
     * took the gaps between the particles, and the particles' cores flooded */
    int pile;
    int pile_gap_px;
    size_t pile_cores;
} fc_image_report;

/* The convexity check's constants (fc_image_report.segmentation_warning). */
#define FC_IMAGE_CONVEXITY_MIN_AREA 100.0
#define FC_IMAGE_CONVEXITY_SOLIDITY 0.8
#define FC_IMAGE_CONVEXITY_SHARE 0.2
#define FC_IMAGE_CONVEXITY_MIN_COUNT 20

typedef struct fc_image_result fc_image_result;

/* Threads and process-wide state. Measuring changes nothing that belongs to the process:
 * the per-particle stage and the front end's other parallel loops run on threads of the
 * call's own (opt->threads), never on OpenCV's pool, whose size stays as the program set
 * it; OpenCV's own image kernels (blur, distance transform) follow that setting. Any
 * number of threads may measure at once, each with its own options and result; a result
 * may be read from several threads at once and freed by one. fc_image_setup is the only
 * function that changes process-wide state, and only when a program asks for it. */

/* fc_image_setup's flags. */
#define FC_IMAGE_SETUP_QUIET 1u /* OpenCV's log messages off (its default prints some) */
#define FC_IMAGE_SETUP_HUGE_PAGES                                                                  \
    2u /* cv::Mat memory from a transparent-huge-page arena                                        \
        * (large images: fewer page faults), where OpenCV's                                        \
        * default allocator is still in place */

/* Sets OpenCV's process-wide state for a program built on this library: the flags above,
 * and OpenCV's thread count if opencv_threads > 0 (cv::setNumThreads; 0 leaves it). Not
 * thread-safe: call it once, before any measurement starts, or not at all (the
 * measurements are the same either way). The feedcov program calls it with both flags. */
FC_IMAGE_API fc_status fc_image_setup(unsigned flags, int opencv_threads, fc_error *err);

/* Reads the image file at path (PNG, JPEG or TIFF; 8 or 16 bit; grey or colour) and
 * measures it. The file is checked first: a zero-size or truncated file and content
 * that cannot be decoded are FC_EFORMAT, a format other than PNG/JPEG/TIFF is
 * FC_EUNSUPPORTED, an image over opt->max_pixels is FC_ELIMIT (found from the header,
 * before decoding), an unreadable file FC_EIO. opt may be NULL (defaults). On success
 * the caller frees *out with fc_image_result_free(). */
FC_IMAGE_API fc_status fc_image_measure_file(const char *path, const fc_image_options *opt,
                                             fc_image_result **out, fc_error *err);

/* The same for an image in memory (not copied; not kept after the call unless
 * opt->want_overlay, in which case a copy is kept). */
FC_IMAGE_API fc_status fc_image_measure_view(const fc_image_view *view, const fc_image_options *opt,
                                             fc_image_result **out, fc_error *err);

/* The particles, in order of id (id = index + 1), and their count. The array belongs
 * to the result. */
FC_IMAGE_API size_t fc_image_result_count(const fc_image_result *res);
FC_IMAGE_API const fc_particle *fc_image_result_particles(const fc_image_result *res);
FC_IMAGE_API const fc_image_report *fc_image_result_report(const fc_image_result *res);

/* The outline of particle i (0-based, as in fc_image_result_particles): the number of
 * vertices n, and in *xy (if xy is not NULL) n pairs x, y in image pixel coordinates.
 * It is the true, generally non-convex outline: the 0.5 level of the particle's own
 * anti-aliased coverage (the same coverage that gives area_px, or with luma_edges the
 * luma's, which locates the edges), traced by marching
 * squares between pixel centres and simplified by Douglas-Peucker to within 0.05 px; a
 * simple polygon (fc_shape_outline in feedcov/simulate.h accepts it). Without sub-pixel
 * measurement it runs through the midpoints of the boundary pixels' outer edges. 0 and
 * *xy = NULL if the image was measured without opt->want_outlines, i is out of range,
 * or no valid outline was found. The array belongs to the result. */
FC_IMAGE_API size_t fc_image_result_outline(const fc_image_result *res, size_t i,
                                            const double **xy);

/* The particles on the tray plane, in the order of fc_image_result_particles, or NULL if
 * the image was measured without a calibration target (or gave no particles). The array
 * belongs to the result. */
FC_IMAGE_API const fc_plane_particle *fc_image_result_plane(const fc_image_result *res);

/* The outline of particle i mapped onto the tray plane, in mm (as fc_image_result_outline
 * in px); 0 and *xy = NULL without a target or without opt->want_outlines. */
FC_IMAGE_API size_t fc_image_result_outline_mm(const fc_image_result *res, size_t i,
                                               const double **xy);

/* Encodes the overlay as PNG: the photo with every kept particle's hull outline in
 * green and its id, blobs rejected as too small in red, those cut by the border in
 * orange, split cuts in magenta, and with a calibration target each board found (its
 * painted region and inner corners) in blue. Needs opt->want_overlay. On success *png is a
 * malloc'd buffer of *len bytes that the caller frees with free(). */
FC_IMAGE_API fc_status fc_image_overlay_png(const fc_image_result *res, unsigned char **png,
                                            size_t *len, fc_error *err);

/* Frees a result; NULL is harmless. */
FC_IMAGE_API void fc_image_result_free(fc_image_result *res);

/* ---- belt frames (feedcov belt) ----------------------------------------------------
 * A frame of a belt (or any plane) where particles lie at random, overlapping: how much of
 * it is covered, and its connected components (never split: a component is one particle
 * or several overlapping), for the Boolean-model estimates of include/feedcov/belt.h. The
 * background, threshold and mask are the measurement's stages 1-3 (with the options'
 * background, lighting, threshold, faint and texture settings); each component is then
 * measured as a particle is (area_px, hull_area_px, solidity, hull_perimeter_px, weight),
 * whatever opt says of split (never), shadows (off) and keep_border (on: a component cut
 * by the image border has border = 1 and weight 0, the others Miles-Lantuejoul weights).
 * The memory and thread rules are those of fc_image_result. */
typedef struct fc_image_frame_report {
    int width, height;
    /* The covered fraction of the frame: every pixel's coverage summed over the frame
     * area. A pixel of the mask more than 3 px inside it counts 1, one outside the mask
     * farther than 4 px from the nearest such interior pixel 0, and the pixels between
     * (the edges) (I - B) . (P - B) / |P - B|^2 clipped to [0, 1], I its colour, B the
     * background's there and P the colour of the nearest interior pixel (its 3 x 3 mean):
     * the covered share of a pixel for an edge between a particle of colour P and the
     * background, so that particles of any colour and contrast are measured at their own
     * edges rather than where the threshold cuts them. Mask pixels with no interior pixel
     * within 4 px (slivers) count 1. */
    double covered;
    double foreground_fraction; /* the mask's share of the frame (for comparison) */
    double threshold;           /* on the colour distance, as fc_image_report's */
    size_t components;          /* rows in fc_image_frame_components */
    fc_image_verdict verdict;   /* NO_BACKGROUND above 90 % foreground, NO_PARTICLES */
    char verdict_reason[160];
    double seconds_decode, seconds_measure;
} fc_image_frame_report;

typedef struct fc_image_frame fc_image_frame;

/* Reads the image at path (as fc_image_measure_file, with its errors) and measures it as
 * a belt frame. opt may be NULL. On success the caller frees *out with
 * fc_image_frame_free(). */
FC_IMAGE_API fc_status fc_image_frame_measure_file(const char *path, const fc_image_options *opt,
                                                   fc_image_frame **out, fc_error *err);
/* The same for an image in memory (not copied, not kept; errors as fc_image_measure_view). */
FC_IMAGE_API fc_status fc_image_frame_measure_view(const fc_image_view *view,
                                                   const fc_image_options *opt,
                                                   fc_image_frame **out, fc_error *err);
FC_IMAGE_API const fc_image_frame_report *fc_image_frame_get_report(const fc_image_frame *f);
/* The components (fc_image_frame_get_report(f)->components of them); the array belongs to
 * the frame. */
FC_IMAGE_API const fc_particle *fc_image_frame_components(const fc_image_frame *f);
/* Frees a frame; NULL is harmless. */
FC_IMAGE_API void fc_image_frame_free(fc_image_frame *f);

/* Frames of a video file (or an image sequence such as "frame%03d.png"), read in order by
 * OpenCV's videoio in the module libfeedcov_video, which is loaded from beside this library
 * when a video is first opened (so that programs reading no video load none of videoio's
 * libraries). FC_EUNSUPPORTED if the module cannot be loaded (a build without videoio);
 * FC_EIO if the file cannot be opened as a video. The caller frees *out with
 * fc_image_video_close(). One thread at a time may use a video. */
typedef struct fc_image_video fc_image_video;
FC_IMAGE_API fc_status fc_image_video_open(const char *path, fc_image_video **out, fc_error *err);
/* Skips skip frames, then measures the next one as a belt frame into *out (freed by the
 * caller with fc_image_frame_free) and its 0-based index in the file into *index. At the
 * end of the file *out is NULL and FC_OK is returned. */
FC_IMAGE_API fc_status fc_image_video_next(fc_image_video *v, unsigned long skip,
                                           const fc_image_options *opt, fc_image_frame **out,
                                           unsigned long *index, fc_error *err);
/* Closes a video; NULL is harmless. */
FC_IMAGE_API void fc_image_video_close(fc_image_video *v);

#ifdef __cplusplus
}
#endif

#endif

/* feedcov command line: measuring many images in parallel, in a deterministic order.
 * GPL-3.0-or-later. */
#define _GNU_SOURCE /* strdup */
#include "measure_run.h"

#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "cli.h"
#include "fmt.h"
#include "feedcov/outline.h"
#include "feedcov/version.h"

/* A path in a comment line: a newline in it would end the line. */
static void put_comment_path(FILE *fp, const char *path)
{
    for (const char *s = path; *s; s++)
        fputc(*s == '\n' || *s == '\r' ? '?' : *s, fp);
}

const char *fc_run_target_noun(fc_image_target_kind kind)
{
    return kind == FC_IMAGE_TARGET_ARUCO ? "ArUco marker(s)" : "chessboard(s)";
}

void fc_run_csv_calibration(FILE *fp, const char *path, const fc_image_report *r)
{
    const fc_image_calibration *c = &r->calib;
    if (c->kind == FC_IMAGE_TARGET_NONE)
        return;
    fputs("# ", fp);
    put_comment_path(fp, path);
    if (r->verdict == FC_IMAGE_NO_TARGET) {
        fprintf(fp, ": calibration: %s refused (%d found): %s\n",
                c->kind == FC_IMAGE_TARGET_ARUCO ? "ArUco markers" : "chessboard", c->boards,
                r->verdict_reason);
        return;
    }
    fprintf(fp,
            ": calibration: %d %s, %zu corners; reprojection residual %.3f px rms "
            "(max %.3f), %.4f mm rms; tilt %.2f deg (anisotropy %.4f); pixel %.6g mm at the "
            "centre, %.6g to %.6g over the photo; area uncertainty %.3f%% at the centre, "
            "%.3f%% at most; boards disagree by %.2f%%; %zu particles left out at the boards; "
            "%.3f s\n",
            c->boards, fc_run_target_noun(c->kind), c->corners, c->residual_rms_px,
            c->residual_max_px, c->residual_rms_mm, c->tilt_deg, c->anisotropy, c->mm_per_px_centre,
            c->mm_per_px_min, c->mm_per_px_max, 100 * c->area_uncertainty_centre,
            100 * c->area_uncertainty_max, 100 * c->board_disagreement, r->rejected_target,
            c->seconds);
    if (c->lens_corrected) /* the line above ends in "\n": the lens on a line of its own */
        fprintf(fp, "# lens: corners and outlines undistorted (camera rms %.3f px)\n",
                c->camera_rms_px);
}

void fc_run_csv_camera(FILE *csv, const char *path, const fc_image_camera *cam)
{
    fputs("# camera: ", csv);
    put_comment_path(csv, path);
    fprintf(csv,
            ": calibrated on %d x %d photos from %d views, rms %.4f px; fx %.6g fy %.6g cx %.6g "
            "cy %.6g px; k1 %.6g k2 %.6g p1 %.6g p2 %.6g k3 %.6g\n",
            cam->width, cam->height, cam->views, cam->rms_px, cam->fx, cam->fy, cam->cx, cam->cy,
            cam->k1, cam->k2, cam->p1, cam->p2, cam->k3);
}

cJSON *fc_run_json_calibration(const fc_image_report *r)
{
    const fc_image_calibration *c = &r->calib;
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "target", c->kind == FC_IMAGE_TARGET_ARUCO ? "aruco" : "chessboard");
    cJSON_AddBoolToObject(o, "refused", r->verdict == FC_IMAGE_NO_TARGET);
    cJSON_AddNumberToObject(o, "boards", c->boards);
    cJSON_AddNumberToObject(o, "corners", (double)c->corners);
    if (r->verdict == FC_IMAGE_NO_TARGET) {
        cJSON_AddStringToObject(o, "reason", r->verdict_reason);
        return o;
    }
    cJSON_AddNumberToObject(o, "residual_rms_px", c->residual_rms_px);
    cJSON_AddNumberToObject(o, "residual_max_px", c->residual_max_px);
    cJSON_AddNumberToObject(o, "residual_rms_mm", c->residual_rms_mm);
    cJSON_AddNumberToObject(o, "tilt_deg", c->tilt_deg);
    cJSON_AddNumberToObject(o, "anisotropy", c->anisotropy);
    cJSON_AddNumberToObject(o, "mm_per_px_centre", c->mm_per_px_centre);
    cJSON_AddNumberToObject(o, "mm_per_px_min", c->mm_per_px_min);
    cJSON_AddNumberToObject(o, "mm_per_px_max", c->mm_per_px_max);
    cJSON_AddNumberToObject(o, "area_uncertainty_centre", c->area_uncertainty_centre);
    cJSON_AddNumberToObject(o, "area_uncertainty_max", c->area_uncertainty_max);
    cJSON_AddNumberToObject(o, "board_disagreement", c->board_disagreement);
    cJSON_AddNumberToObject(o, "rejected_at_boards", (double)r->rejected_target);
    cJSON_AddBoolToObject(o, "lens_corrected", c->lens_corrected != 0);
    if (c->lens_corrected)
        cJSON_AddNumberToObject(o, "camera_rms_px", c->camera_rms_px);
    cJSON *h = cJSON_AddArrayToObject(o, "homography_px_to_mm");
    for (int k = 0; k < 9; k++)
        cJSON_AddItemToArray(h, cJSON_CreateNumber(c->homography[k]));
    return o;
}

void fc_run_csv_header(FILE *csv, double mm_per_px, const fc_image_target *target, int subpixel)
{
    if (target && target->kind == FC_IMAGE_TARGET_ARUCO) {
        fprintf(csv,
                "# feedcov measure %s; scale from ArUco markers of %.17g mm (dictionary %d; on "
                "the tray plane, per particle: area in mm^2, lengths in mm, centroid cx_mm, "
                "cy_mm in the first marker's frame)",
                fc_version(), target->square_mm, target->dictionary);
        mm_per_px = 0;
    } else if (target && target->kind == FC_IMAGE_TARGET_CHESSBOARD) {
        fprintf(csv,
                "# feedcov measure %s; scale from %dx%d chessboards of %.17g mm squares (on "
                "the tray plane, per particle: area in mm^2, lengths in mm, centroid cx_mm, "
                "cy_mm in the first board's frame)",
                fc_version(), target->cols, target->rows, target->square_mm);
        mm_per_px = 0;
    } else {
        fprintf(csv, "# feedcov measure %s; scale %s", fc_version(),
                mm_per_px > 0 ? "" : "none (area and hull_perimeter in px^2 and px)");
    }
    if (mm_per_px > 0)
        fprintf(csv, "%.17g mm/px (area in mm^2, lengths in mm)", mm_per_px);
    fprintf(csv, "; %s measurement\n",
            subpixel == 2 ? "pixel-count (pile mode)"
            : subpixel    ? "sub-pixel"
                          : "pixel-count (--pixel)");
    fputs("image,id,cx_px,cy_px,area_px,hull_perimeter_px,area_mm2,hull_perimeter_mm,area,hull_"
          "perimeter,shape_factor,hull_area,solidity,feret_max,feret_min,eq_diameter,aspect_"
          "ratio,border,weight,cx_mm,cy_mm\n",
          csv);
}

static void put_field(FILE *fp, const char *s)
{
    if (!strpbrk(s, ",\"\r\n")) {
        fputs(s, fp);
        return;
    }
    fputc('"', fp);
    for (; *s; s++) {
        if (*s == '"')
            fputc('"', fp);
        fputc(*s, fp);
    }
    fputc('"', fp);
}

void fc_run_csv_report(FILE *fp, const char *path, const fc_image_report *r)
{
    /* newlines in a path would break the comment line */
    char chroma[64];
    if (r->channels == 1)
        snprintf(chroma, sizeof chroma, "no chroma (grey)");
    else if (r->chroma_sampling[0] > 1 || r->chroma_sampling[1] > 1)
        snprintf(chroma, sizeof chroma, "chroma subsampled %dx%d (JPEG)", r->chroma_sampling[0],
                 r->chroma_sampling[1]);
    else
        snprintf(chroma, sizeof chroma, "chroma at full resolution");
    char ring[96];
    if (r->blur_sigma_median > 0)
        snprintf(ring, sizeof ring, "ring %d px (%s; blur sigma %.2f px median)", r->ring_px,
                 r->ring_auto ? "automatic" : "given", r->blur_sigma_median);
    else
        snprintf(ring, sizeof ring, "ring %d px (%s)", r->ring_px,
                 r->ring_auto ? "automatic" : "given");
    fputs("# ", fp);
    put_comment_path(fp, path);
    fprintf(
        fp,
        ": %dx%d, %d channel(s), %d bit; background %s (%.4f,%.4f,%.4f BGR; %s); lighting: %s; "
        "threshold %.4f (%s; Otsu %.4f, noise floor %.4f); noise %.4f; faint particles %.4f "
        "(smoothed; 0: none looked for); textured particles %zu filled (threshold %.4f); "
        "blobs grown by %zu px (threshold %.4f; 0: not grown); "
        "blobs %zu: %zu too "
        "small, %zu "
        "cut by the border, %zu split into %zu parts, %zu degenerate; %zu perimeters raised to the "
        "circle's, %zu hull areas to the area; %zu blurred outlines from the 0.5 level; %s; %zu "
        "noisy outlines (points chosen "
        "by their neighbours); %zu hulls corrected for curvature; %s; %zu edges located "
        "in the luma; cast shadows: %zu blobs parted, %zu particles measured by chroma, %zu "
        "against the shadow (tolerance %.4f); convexity: %zu of %zu particles of %g px^2 or "
        "more below solidity %g; particles %zu; "
        "foreground "
        "%.2f%%; "
        "decode %.3f s, measure %.3f s (background %.3f, mask %.3f, blobs %.3f, "
        "particles %.3f)\n",
        r->width, r->height, r->channels, r->depth_bits, r->background_light ? "light" : "dark",
        r->background[0], r->background[1], r->background[2], r->background_reason,
        r->lighting_reason, r->threshold, r->threshold_manual ? "manual" : "automatic",
        r->threshold_otsu, r->noise_floor, r->noise, r->faint_threshold, r->textured_filled,
        r->texture_threshold, r->grown_px, r->grow_threshold, r->blobs, r->rejected_small,
        r->rejected_border, r->split_blobs, r->split_parts, r->rejected_degenerate,
        r->perimeter_raised, r->hull_area_raised, r->blurred_edges, ring, r->noisy_edges,
        r->curved_outlines, chroma, r->luma_edges, r->shadows_removed, r->chroma_coverage,
        r->field_coverage, r->shadow_tolerance, r->nonconvex, r->convexity_checked,
        FC_IMAGE_CONVEXITY_MIN_AREA, FC_IMAGE_CONVEXITY_SOLIDITY, r->particles,
        100.0 * r->foreground_fraction, r->seconds_decode, r->seconds_measure,
        r->seconds_background, r->seconds_mask, r->seconds_blobs, r->seconds_particles);
    if (r->pile) {
        fputs("# ", fp);
        put_comment_path(fp, path);
        fprintf(fp,
                ": pile mode: %zu particle cores flooded between the gaps (black top-hat of "
                "%d px), particles measured by pixel counts\n",
                r->pile_cores, r->pile_gap_px);
    }
    if (r->segmentation_warning) {
        fputs("# ", fp);
        put_comment_path(fp, path);
        fprintf(fp, ": warning: %s\n", r->segmentation_reason);
    }
}

/* One number as the shortest text that reads back exactly, then a comma. */
static char *csv_number(char *e, double v)
{
    e = fc_fmt_r(e, v);
    *e++ = ',';
    return e;
}

/* One row of a particle on the tray plane (a calibration target): the px columns as
 * measured, the others in mm from the plane. */
static char *plane_row(char *e, size_t i, const fc_particle *q, const fc_plane_particle *m)
{
    e += snprintf(e, 24, ",%zu,", i + 1);
    e = csv_number(e, q->cx_px);
    e = csv_number(e, q->cy_px);
    e = csv_number(e, q->area_px);
    e = csv_number(e, q->hull_perimeter_px);
    e = csv_number(e, m->area_mm2);
    e = csv_number(e, m->hull_perimeter_mm);
    e = csv_number(e, m->area_mm2);
    e = csv_number(e, m->hull_perimeter_mm);
    /* hull_perimeter / sqrt(4 pi area) on the plane, >= 1 as the px value */
    double sf = m->hull_perimeter_mm / sqrt(4 * 3.14159265358979323846 * m->area_mm2);
    e = csv_number(e, sf > 1 ? sf : 1.0);
    e = csv_number(e, m->hull_area_mm2);
    e = csv_number(e, m->hull_area_mm2 > 0 ? fmin(1.0, m->area_mm2 / m->hull_area_mm2) : 1.0);
    e = csv_number(e, m->feret_max_mm);
    e = csv_number(e, m->feret_min_mm);
    e = csv_number(e, m->eq_diameter_mm);
    e = csv_number(e, m->aspect_ratio);
    e += snprintf(e, 16, "%d,", q->border);
    e = csv_number(e, q->weight);
    e = csv_number(e, m->cx_mm);
    e = fc_fmt_r(e, m->cy_mm);
    *e++ = '\n';
    return e;
}

void fc_run_csv_rows(FILE *fp, const char *path, const fc_image_result *res, double mm)
{
    fc_run_csv_rows_kept(fp, path, res, mm, NULL);
}

void fc_run_csv_rows_kept(FILE *fp, const char *path, const fc_image_result *res, double mm,
                          const unsigned char *keep)
{
    size_t n = fc_image_result_count(res);
    const fc_particle *p = fc_image_result_particles(res);
    const fc_plane_particle *pl = fc_image_result_plane(res);
    double s = mm > 0 ? mm : 1.0;
    /* a row's numbers (fmt.h: a third of the time with fprintf) */
    char row[22 * (FC_FMT_MAX + 1)];
    for (size_t i = 0; i < n; i++) {
        const fc_particle *q = &p[i];
        char *e = row;
        if (keep && !keep[i])
            continue;
        if (pl) {
            e = plane_row(e, i, q, &pl[i]);
            put_field(fp, path);
            fwrite(row, 1, (size_t)(e - row), fp);
            continue;
        }
        e += snprintf(e, 24, ",%zu,", i + 1);
        e = csv_number(e, q->cx_px);
        e = csv_number(e, q->cy_px);
        e = csv_number(e, q->area_px);
        e = csv_number(e, q->hull_perimeter_px);
        if (mm > 0) {
            e = csv_number(e, q->area_px * mm * mm);
            e = csv_number(e, q->hull_perimeter_px * mm);
        } else {
            *e++ = ',';
            *e++ = ',';
        }
        e = csv_number(e, q->area_px * s * s);
        e = csv_number(e, q->hull_perimeter_px * s);
        e = csv_number(e, q->shape_factor);
        e = csv_number(e, q->hull_area_px * s * s);
        e = csv_number(e, q->solidity);
        e = csv_number(e, q->feret_max_px * s);
        e = csv_number(e, q->feret_min_px * s);
        e = csv_number(e, q->eq_diameter_px * s);
        e = csv_number(e, q->aspect_ratio);
        e += snprintf(e, 16, "%d,", q->border);
        e = fc_fmt_r(e, q->weight);
        *e++ = ',';
        *e++ = ',';
        *e++ = '\n';
        put_field(fp, path);
        fwrite(row, 1, (size_t)(e - row), fp);
    }
}

/* Where image i's overlay goes (spec->overlay_names); malloc'd. */
static char *overlay_path(const fc_run_spec *spec, int i, const char *image)
{
    if (spec->overlay_names == FC_RUN_OVERLAY_FILE)
        return strdup(spec->overlay);
    const char *b = strrchr(image, '/');
    b = b ? b + 1 : image;
    size_t n = strlen(spec->overlay) + strlen(b) + 24;
    char *p = malloc(n);
    if (p && spec->overlay_names == FC_RUN_OVERLAY_NUMBERED)
        snprintf(p, n, "%s/%03d-%s.png", spec->overlay, i + 1, b);
    else if (p)
        snprintf(p, n, "%s/%s.overlay.png", spec->overlay, b);
    return p;
}

/* The overlay PNG of res into path (a file written whole or not at all, or "-"). 0, or
 * the exit code after its message. */
static int write_overlay(const char *cmd, const fc_image_result *res, const char *path)
{
    unsigned char *png = NULL;
    size_t len = 0;
    fc_error err = {{0}};
    fc_status st = fc_image_overlay_png(res, &png, &len, &err);
    if (st != FC_OK)
        return fc_cli_fail(cmd, st, &err);
    fc_cli_out o;
    if (!fc_cli_out_open(&o, cmd, path)) {
        free(png);
        return FC_EXIT_WRITE;
    }
    size_t w = fwrite(png, 1, len, o.fp);
    free(png);
    if (w != len) {
        fc_cli_errorf(cmd, "%s: write error", path);
        fc_cli_out_abort(&o);
        return FC_EXIT_WRITE;
    }
    return fc_cli_out_commit(&o, cmd) ? 0 : FC_EXIT_WRITE;
}

/* The outlines of one image's particles, one per line, in the library's outline format
 * (include/feedcov/outline.h): on the tray plane in mm, else scaled by mm (or in px);
 * those with keep[i] == 0 (rejected by the edits) left out, keep NULL: none. */
static fc_status write_outlines(FILE *fp, const char *image, const fc_image_result *res, double mm,
                                const unsigned char *keep, fc_error *err)
{
    const int plane = fc_image_result_plane(res) != NULL; /* mm on the tray already */
    double f = mm > 0 && !plane ? mm : 1.0;
    size_t n = fc_image_result_count(res);
    const fc_particle *pt = fc_image_result_particles(res);
    for (size_t i = 0; i < n; i++) {
        if (keep && !keep[i])
            continue;
        const double *xy;
        size_t m =
            plane ? fc_image_result_outline_mm(res, i, &xy) : fc_image_result_outline(res, i, &xy);
        /* the Miles-Lantuejoul weight, the CSV's: simulate's number fractions */
        fc_status st = fc_outline_write(fp, m, xy, f, pt[i].weight, image, i + 1, err);
        if (st != FC_OK)
            return st;
    }
    return FC_OK;
}

typedef struct run_ctx {
    const fc_run_spec *spec;
    fc_image_options opt; /* spec->opt on spec->threads cores */
    char *const *images;
    int n;
    fc_run_image *info;
    int done;
    int stop;             /* an image's review failed and spec->stop_at_refusal */
    pthread_mutex_t lock; /* stderr between the measuring thread and the progress line */
} run_ctx;

/* A message about image i (unless quiet); the first one's code and text are kept. */
static void tell(run_ctx *c, fc_run_image *inf, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
static void tell(run_ctx *c, fc_run_image *inf, int code, const char *fmt, ...)
{
    char msg[sizeof inf->message];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (code && !inf->code) {
        inf->code = code;
        memcpy(inf->message, msg, sizeof msg);
    }
    if (!c->spec->quiet) {
        pthread_mutex_lock(&c->lock);
        fc_cli_errorf(c->spec->cmd, "%s", msg);
        pthread_mutex_unlock(&c->lock);
    }
}

/* The line on stderr for an image measured (spec->verbose), and its calibration's. */
static void tell_measured(run_ctx *c, const char *path, const fc_image_report *r)
{
    const char *cmd = c->spec->cmd;
    pthread_mutex_lock(&c->lock);
    fprintf(stderr,
            "feedcov %s: %s: %zu particles (%zu blobs, %zu split, %zu at the border, %zu too "
            "small), threshold %.4f, lighting %s, %.3f s\n",
            cmd, path, r->particles, r->blobs, r->split_blobs, r->rejected_border,
            r->rejected_small, r->threshold, r->lighting_corrected ? "corrected" : "uniform",
            r->seconds_decode + r->seconds_measure);
    pthread_mutex_unlock(&c->lock);
}

static void tell_calibration(run_ctx *c, const char *path, const fc_image_report *r)
{
    pthread_mutex_lock(&c->lock);
    fprintf(stderr,
            "feedcov %s: %s: %d %s, residual %.3f px rms, tilt %.1f deg, pixel %.4g mm at the "
            "centre (%.4g to %.4g), area uncertainty %.2f%% at most\n",
            c->spec->cmd, path, r->calib.boards, fc_run_target_noun(r->calib.kind),
            r->calib.residual_rms_px, r->calib.tilt_deg, r->calib.mm_per_px_centre,
            r->calib.mm_per_px_min, r->calib.mm_per_px_max, 100 * r->calib.area_uncertainty_max);
    pthread_mutex_unlock(&c->lock);
}

/* The image's review (spec->edits, review.h): its particles, the edits applied, the kept
 * ones counted. 0, or the exit code with its message in msg. */
static int review_one(run_ctx *c, int i, const fc_image_result *res, char *msg, size_t len)
{
    fc_run_image *inf = &c->info[i];
    int rc = fc_review_image(c->images[i], res, c->spec->mm_per_px, c->spec->edits->edits,
                             &inf->review, msg, len);
    if (!rc)
        inf->particles -= inf->review.rejected;
    return rc;
}

/* An image measured whose verdict let it through: its review (if asked for), then unless
 * that failed its edits' comment, rows and outlines. 0 to go on, 1 to stop (the review
 * failed and spec->stop_at_refusal: nothing more said of the image). */
static int take_measured(run_ctx *c, int i, const fc_image_result *res)
{
    const fc_run_spec *spec = c->spec;
    const char *path = c->images[i];
    fc_run_image *inf = &c->info[i];
    const fc_image_report *r = fc_image_result_report(res);
    char msg[sizeof inf->message];
    inf->particles = fc_image_result_count(res);
    const int rrc = spec->edits ? review_one(c, i, res, msg, sizeof msg) : 0;
    inf->review_failed = rrc != 0;
    if (rrc && spec->stop_at_refusal) {
        tell(c, inf, rrc, "%s", msg);
        c->stop = 1;
        return 1;
    }
    if (!rrc) {
        const unsigned char *keep = inf->review.have ? inf->review.keep : NULL;
        inf->measured = 1;
        fc_review_csv_comment(spec->csv, path, &inf->review,
                              spec->edits ? spec->edits->path : NULL);
        fc_run_csv_rows_kept(spec->csv, path, res, spec->mm_per_px, keep);
        fc_error err = {{0}};
        fc_status st = spec->outlines
                           ? write_outlines(spec->outlines, path, res, spec->mm_per_px, keep, &err)
                           : FC_OK;
        if (st != FC_OK)
            tell(c, inf, fc_cli_exit_code(st), "%s: outlines: %s", path, err.msg);
        if (spec->verbose)
            tell_measured(c, path, r);
    }
    if (r->segmentation_warning)
        tell(c, inf, 0, "warning: %s: %s", path, r->segmentation_reason);
    if (rrc)
        tell(c, inf, rrc, "%s", msg);
    else if (spec->verbose && r->calib.kind != FC_IMAGE_TARGET_NONE)
        tell_calibration(c, path, r);
    return 0;
}

/* What an image that was decoded gave: its comment lines, and its rows and outlines unless
 * its verdict or its review refused it; its overlay. */
static void take_result(run_ctx *c, int i, const fc_image_result *res)
{
    const fc_run_spec *spec = c->spec;
    const char *path = c->images[i];
    fc_run_image *inf = &c->info[i];
    const fc_image_report *r = fc_image_result_report(res);
    inf->report = *r;
    inf->decoded = 1;
    fc_run_csv_report(spec->csv, path, r);
    fc_run_csv_calibration(spec->csv, path, r);
    if (r->verdict == FC_IMAGE_NO_TARGET) {
        tell(c, inf, FC_EXIT_NO_TARGET, "%s: calibration target refused: %s", path,
             r->verdict_reason);
    } else if (r->verdict == FC_IMAGE_NO_PARTICLES) {
        tell(c, inf, FC_EXIT_NO_PARTICLES, "%s: no particles found: %s", path, r->verdict_reason);
    } else if (r->verdict == FC_IMAGE_NO_BACKGROUND) {
        tell(c, inf, FC_EXIT_NO_BACKGROUND, "%s: %s", path, r->verdict_reason);
    } else if (take_measured(c, i, res)) {
        return;
    }
    if (spec->overlay) {
        inf->overlay = overlay_path(spec, i, path);
        int orc = inf->overlay ? write_overlay(spec->cmd, res, inf->overlay) : FC_EXIT_INTERNAL;
        if (orc) {
            if (!inf->code) {
                inf->code = orc;
                snprintf(inf->message, sizeof inf->message, "%s: overlay not written",
                         inf->overlay ? inf->overlay : path);
            }
            free(inf->overlay);
            inf->overlay = NULL;
        }
    }
}

static void measure_one(run_ctx *c, int i)
{
    fc_error err = {{0}};
    fc_image_result *res = NULL;
    fc_status st = fc_image_measure_file(c->images[i], &c->opt, &res, &err);
    if (st != FC_OK)
        tell(c, &c->info[i], fc_cli_exit_code(st), "%s", err.msg[0] ? err.msg : fc_strerror(st));
    else
        take_result(c, i, res);
    fc_image_result_free(res);
}

static void *worker(void *arg)
{
    run_ctx *c = arg;
    for (int i = 0; i < c->n; i++) {
        measure_one(c, i);
        pthread_mutex_lock(&c->lock);
        c->done = c->stop ? c->n : c->done + 1; /* stopped: the progress line ends */
        pthread_mutex_unlock(&c->lock);
        if (c->stop)
            break;
    }
    return NULL;
}

/* The progress line, redrawn every 0.1 s until every image is measured. */
static void progress(run_ctx *c)
{
    for (;;) {
        pthread_mutex_lock(&c->lock);
        int d = c->done;
        fprintf(stderr, "\rfeedcov %s: measured %d of %d images", c->spec->cmd, d, c->n);
        pthread_mutex_unlock(&c->lock);
        if (d >= c->n)
            break;
        struct timespec ts = {0, 100000000};
        nanosleep(&ts, NULL);
    }
    fputc('\n', stderr);
}

int fc_run_measure(const fc_run_spec *spec, char *const *images, int n, fc_run_image *info)
{
    run_ctx c = {spec, *spec->opt, images, n, info, 0, 0, PTHREAD_MUTEX_INITIALIZER};
    c.opt.threads = spec->threads;
    memset(info, 0, (size_t)n * sizeof *info);
    for (int i = 0; i < n; i++)
        info[i].path = images[i];
    /* One image at a time, each measured on spec->threads cores (0: all), which keeps the
     * memory to one decoded image; with a progress line, on a thread of its own while
     * this one draws the line. */
    pthread_t tid;
    if (spec->progress && pthread_create(&tid, NULL, worker, &c) == 0) {
        progress(&c);
        pthread_join(tid, NULL);
    } else {
        worker(&c);
    }
    int measured = 0;
    for (int i = 0; i < n; i++)
        measured += info[i].measured;
    return measured;
}

void fc_run_images_free(fc_run_image *info, int n)
{
    for (int i = 0; info && i < n; i++) {
        free(info[i].overlay);
        info[i].overlay = NULL;
        fc_review_free(&info[i].review);
    }
}

/* feedcov: the outline file format, read and written in one place.
 *
 * Copyright (C) 2026 the feedcov authors. GPL-3.0-or-later.
 *
 * One particle per line: the x y pairs of its vertices (at least 3; blanks or commas
 * between numbers), optionally ":W" (a weight >= 0, on every line or on none) after the
 * last vertex, optionally "# comment" to the end of the line. Blank lines and lines
 * starting with '#' are skipped. feedcov measure --outlines writes it (image frame, mm or
 * px, W the Miles-Lantuejoul weight, the comment "IMAGE ID" as in the particle table);
 * feedcov simulate --particles reads it.
 *
 * Memory: fc_outline_reader_open allocates the reader, fc_outline_reader_close frees it
 * (and closes the file unless it is standard input). The vertices returned by
 * fc_outline_reader_next belong to the reader and stay valid until the next call.
 * Threads: a reader is used by one thread at a time; the writers touch only the FILE
 * they are given. No global state.
 */
#ifndef FEEDCOV_OUTLINE_H
#define FEEDCOV_OUTLINE_H

#include <stddef.h>
#include <stdio.h>

#include "feedcov/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct fc_outline_reader fc_outline_reader;

/* Opens the outline file at path ("-": standard input). Errors: FC_EIO ("cannot open:
 * REASON"), FC_ENOMEM. */
fc_status fc_outline_reader_open(const char *path, fc_outline_reader **out, fc_error *err);

/* The next outline: *n vertices at (*xy)[2 i], (*xy)[2 i + 1], its weight (-1 when the
 * file gives none) and its line number; *n = 0 at the end of the file. Errors, each with
 * a message starting "line N: " where it concerns a line: FC_EFORMAT (a number that is
 * not finite, a bad weight, weights on some lines only, an odd count or fewer than 3
 * vertices), FC_EIO ("read error"), FC_ENOMEM ("out of memory"). */
fc_status fc_outline_reader_next(fc_outline_reader *r, size_t *n, const double **xy, double *weight,
                                 size_t *lineno, fc_error *err);

/* Closes the file (unless standard input) and frees the reader; r may be NULL. */
void fc_outline_reader_close(fc_outline_reader *r);

/* Writes the header comment of feedcov measure's outline file: the program version and
 * the unit ("mm" or "px"). FC_EIO if the stream reports an error. */
fc_status fc_outline_write_header(FILE *fp, const char *version, const char *unit, fc_error *err);

/* Writes one outline: n vertices xy scaled by scale (%.9g), the weight :W and the comment
 * "# IMAGE ID" (a line end in image is written as '?'). n = 0 writes the comment line
 * "# IMAGE ID: no valid outline" instead. FC_EIO if the stream reports an error. */
fc_status fc_outline_write(FILE *fp, size_t n, const double *xy, double scale, double weight,
                           const char *image, size_t id, fc_error *err);

#ifdef __cplusplus
}
#endif

#endif

/* feedcov: reading particle tables (CSV) and feed descriptions (JSON).
 *
 * Copyright (C) 2026 the feedcov authors. GPL-3.0-or-later.
 *
 * This is the library's file-reading module; the numerical modules do no I/O.
 * Tables are streamed line by line: only the requested columns are kept, so memory
 * grows with rows x requested columns, not with the file's size.
 *
 * Threads: the functions here keep no state between calls and change no global state
 * (random numbers come from generators they create from the seed they are given); any
 * number of threads may call them at once, on inputs shared read-only and outputs of
 * their own.
 */
#ifndef FEEDCOV_IO_H
#define FEEDCOV_IO_H

#include <stddef.h>
#include <stdio.h>

#include "feedcov/feed.h"
#include "feedcov/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One column to read from a CSV table. */
typedef struct fc_csv_column {
    const char *name;  /* header name, matched exactly after trimming blanks and quotes */
    int required;      /* 1: the table must have it; 0: optional */
    double min;        /* values below min are an error (use -INFINITY for none) */
    int min_exclusive; /* 1: the value must be > min; 0: >= min */
} fc_csv_column;

/* Limits for reading tables. */
typedef struct fc_csv_options {
    /* sizeof(fc_csv_options) as the caller was compiled with, set by
     * fc_csv_options_default: options added to later versions go at the end, and a
     * caller built against an earlier header gets their defaults; a size this library
     * does not know is refused (FC_EINVAL). Fill the struct with fc_csv_options_default,
     * then change what you need. The caller owns the struct; the library reads it during
     * the call only. */
    size_t size;
    size_t max_rows; /* more data rows than this is FC_ELIMIT. Default 100 million. */
    size_t max_line; /* a longer line is FC_EFORMAT. Default 1 MiB. */
} fc_csv_options;

void fc_csv_options_default(fc_csv_options *opt);

/* Reads the named columns of the CSV file at path ("-" is standard input). The first
 * non-blank line that is not a comment ('#') is the header; a UTF-8 byte-order mark,
 * CRLF line ends, quoted fields and blank lines are accepted; other columns are
 * ignored. Every requested value must be a finite decimal number satisfying the
 * column's minimum. On success cols[i] is a malloc'd array of *nrows values (NULL for
 * an optional column that is absent) which the caller frees with free(); on error
 * nothing is returned and err names the file, the line and the column.
 * opt may be NULL. Errors: FC_EIO, FC_EFORMAT (no header, missing or duplicated
 * column, bad number, no data rows), FC_EINVAL (value below its minimum), FC_ELIMIT,
 * FC_ENOMEM. */
fc_status fc_csv_read(const char *path, size_t ncols, const fc_csv_column *spec,
                      const fc_csv_options *opt, double **cols, size_t *nrows, fc_error *err);

/* The same from an open stream (read to its end, not closed); name is used in messages. */
fc_status fc_csv_read_stream(FILE *fp, const char *name, size_t ncols, const fc_csv_column *spec,
                             const fc_csv_options *opt, double **cols, size_t *nrows,
                             fc_error *err);

/* Reads a particle table at path ("-" is standard input) as fc_csv_read does: the columns
 * feedcov measure writes and fit, predict --particles, analyze --particles, compare and
 * simulate --sample read, into cols[0] area (> 0), cols[1] hull_perimeter (> 0) and
 * cols[2] weight (>= 0; NULL when the table has no weight column: every weight 1). The
 * caller frees the three arrays with free(). opt may be NULL. Errors as fc_csv_read's. */
fc_status fc_particles_read(const char *path, const fc_csv_options *opt, double *cols[3], size_t *n,
                            fc_error *err);

/* Reads a feed description (JSON) from path and builds the feed. Accepted objects:
 *   {"kind": "identical", "shape_factor": S}
 *   {"kind": "mixture", "types": [{"k": K, "area": A, "perimeter": P}, ...]}
 *   {"kind": "lognormal", "area": {"mu": M, "sigma": S}, "shape": {"mu": M, "sigma": S}}
 * (also the output of `feedcov fit --json`, which has "area" and "shape" objects), with
 * optional "name", "unit" and "source" strings. If name is non-NULL, the feed's "name"
 * (or the file name) is copied into it (name_len bytes, NUL-terminated). feed_opt may
 * be NULL. The caller frees *out with fc_feed_free(). Errors: FC_EIO, FC_EFORMAT naming
 * the key, FC_EINVAL from the feed constructors. */
fc_status fc_feed_read_json(const char *path, const fc_feed_options *feed_opt, fc_feed **out,
                            char *name, size_t name_len, fc_error *err);

/* The same from a NUL-terminated JSON text; name is used in messages. */
fc_status fc_feed_parse_json(const char *text, const char *name, const fc_feed_options *feed_opt,
                             fc_feed **out, char *feed_name, size_t name_len, fc_error *err);

#ifdef __cplusplus
}
#endif

#endif

/* feedcov command line: shared helpers (exit codes, option values, output). GPL-3.0-or-later. */
#ifndef FEEDCOV_CLI_H
#define FEEDCOV_CLI_H

#include <stdio.h>

#include "feedcov/status.h"

/* Exit codes, documented in `feedcov --help` and the README. */
enum {
    FC_EXIT_OK = 0,
    FC_EXIT_INTERNAL = 1,       /* a bug, or out of memory */
    FC_EXIT_USAGE = 2,          /* unknown option, missing or malformed option value */
    FC_EXIT_INVALID = 3,        /* a value outside its domain (negative sigma, s < 1, ...) */
    FC_EXIT_READ = 4,           /* an input file cannot be opened or read */
    FC_EXIT_FORMAT = 5,         /* an input file is malformed (CSV, JSON, image) */
    FC_EXIT_WRITE = 6,          /* an output cannot be written */
    FC_EXIT_NUMERIC = 7,        /* a numerical method failed */
    FC_EXIT_LIMIT = 8,          /* an input exceeds a configured limit */
    FC_EXIT_UNSUPPORTED = 9,    /* not available in this build, or an unsupported image format */
    FC_EXIT_NO_PARTICLES = 10,  /* measure: no particle found in an image */
    FC_EXIT_NO_BACKGROUND = 11, /* measure: the foreground covers the whole image */
    FC_EXIT_NO_TARGET = 12,     /* measure: the calibration target is missing, cut by the
                                 * frame, not the number expected, or inconsistent */
    FC_EXIT_EDITS = 13,         /* --edits: made on another image or segmentation */
    FC_EXIT_INTERRUPTED = 130
};

/* Exit code for a library status. */
int fc_cli_exit_code(fc_status st);

/* Prints "feedcov CMD: MESSAGE" on stderr, one line. */
void fc_cli_errorf(const char *cmd, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Reports an option getopt_long refused (it returned '?'; arg is argv[optind - 1]) in one
 * line: a value given to an option that takes none ("--no-curvature=1"), an abbreviation
 * that fits several options, else an unknown option; each pointing to feedcov CMD --help. */
struct option;
void fc_cli_bad_option(const char *cmd, const struct option *longopts, const char *arg);

/* Reports a library error on stderr and returns its exit code. */
int fc_cli_fail(const char *cmd, fc_status st, const fc_error *err);

/* Whether text is one finite decimal number (no hexadecimal), stored in *out. */
int fc_cli_number(const char *text, double *out);

/* Parses a finite double from an option value; on failure prints a message naming the
 * option and returns 0. */
int fc_cli_parse_double(const char *cmd, const char *opt, const char *text, double *out);

/* Parses exactly n comma-separated finite doubles. */
int fc_cli_parse_doubles(const char *cmd, const char *opt, const char *text, int n, double *out);

/* Checks a pixel size of mm_per_px mm, given as --scale v (dpi 0) or --dpi v (dpi 1):
 * beyond [1e-100, 1e100] a particle's area in mm^2 overflows or underflows (a table would
 * carry inf or 0). On failure prints a message naming the option and returns 0. */
int fc_cli_check_pixel_size(const char *cmd, int dpi, double v, double mm_per_px);

/* Parses a non-negative integer (at most max). */
int fc_cli_parse_size(const char *cmd, const char *opt, const char *text, unsigned long long max,
                      unsigned long long *out);

/* An output that is either standard output or a file written whole or not at all: text
 * goes to a temporary file beside the target, renamed over it on commit; for standard
 * output it is held in memory and written on commit, so that a failed run prints
 * nothing. */
typedef struct fc_cli_out {
    FILE *fp;
    char *path; /* NULL for stdout; a device's path when direct */
    char *tmp;  /* NULL for stdout and devices */
    int direct; /* writing straight to a device or pipe */
    int reg;    /* 1 + the temporary file's slot in the interruption registry; 0: none */
    char *mem;  /* standard output: the text held in memory until the commit */
    size_t memlen;
    char *buf; /* a file's stdio buffer (256 kB), freed after fclose */
} fc_cli_out;

/* Opens path ("-" or NULL for stdout). Returns 0 and prints a message on failure. */
int fc_cli_out_open(fc_cli_out *o, const char *cmd, const char *path);
/* Flushes, checks for write errors and renames into place. Returns 1 on success; on
 * failure prints a message, removes the temporary file and returns 0. */
int fc_cli_out_commit(fc_cli_out *o, const char *cmd);
/* Abandons the output: removes the temporary file. */
void fc_cli_out_abort(fc_cli_out *o);

/* ---- Interruption (SIGINT, SIGTERM, SIGHUP; SIGPIPE) ----
 * main() installs one handler for the whole run. Temporary outputs are registered while
 * they exist (fc_cli_out_open does it for its file; analyze and compare for their
 * temporary report folders); on a signal the handler removes every registered file and
 * folder, prints "feedcov CMD: interrupted by SIGINT; unfinished output removed" and
 * exits with FC_EXIT_INTERRUPTED (130). Moving a finished output into place and changing
 * the registry happen inside a critical section (fc_cli_critical_enter/leave): a signal
 * that arrives there is acted on when the section ends, so an output is either whole in
 * place or removed, never half of each. A signal that was ignored when the program started
 * (a background job without job control, nohup) stays ignored. SIGPIPE is cleaned up
 * after the same way, then ends the program by SIGPIPE, without a message. */
void fc_cli_signals_install(const char *cmd);
/* Registers path (a file, or with is_dir a folder and what is in it) for removal on a
 * signal. Returns its slot, or -1 (and prints a message) if the registry is full or the
 * path too long. Register before creating the file or folder. */
int fc_cli_tmp_register(const char *path, int is_dir);
/* Forgets a slot (after the file was renamed into place or removed); -1 is ignored. */
void fc_cli_tmp_forget(int slot);
/* Critical sections may nest and may be entered from any thread. Entering one after a
 * signal arrived waits for the handler to end the program. */
void fc_cli_critical_enter(void);
void fc_cli_critical_leave(void);
/* Called by main() when the command returned: from here on a signal is ignored (every
 * output is in place or removed) and the program ends with the command's exit code. */
void fc_cli_signals_done(void);

int fc_cmd_predict(int argc, char **argv);
int fc_cmd_simulate(int argc, char **argv);
int fc_cmd_fit(int argc, char **argv);
int fc_cmd_analyze(int argc, char **argv);
int fc_cmd_compare(int argc, char **argv);

struct fc_fit_result;
struct fc_fit_options;
/* The plots of a fit (area and shape histograms with the fitted densities, coverage
 * curves with the optimum's intervals) as PNG and SVG files in dir (created if missing).
 * Returns 0 or an exit code, after a message. Defined in cmd_fit.c. */
int fc_cli_fit_plots(const char *dir, size_t n, const double *area, const double *perim,
                     const double *weight, const struct fc_fit_result *r,
                     const struct fc_fit_options *fo);
/* The threads of a fit's resamples: requested, or every online core when it is 0 (at most
 * 1024). Defined in cmd_fit.c. */
unsigned fc_cli_fit_threads(unsigned long long requested);
#ifdef FC_HAVE_IMAGE
int fc_cmd_measure(int argc, char **argv);
int fc_cmd_belt(int argc, char **argv);
int fc_cmd_calibrate(int argc, char **argv);
#endif

#endif

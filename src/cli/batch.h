/* feedcov command line: what analyze and compare share. GPL-3.0-or-later. */
#ifndef FEEDCOV_BATCH_H
#define FEEDCOV_BATCH_H

#include <stddef.h>

#include <cjson/cJSON.h>

#include "feedcov/fit.h"
#include "feedcov/status.h"

/* "a/b", malloc'd. */
char *fc_batch_join(const char *a, const char *b);

/* Creates the temporary folder tmp for outdir, registered for removal on a signal
 * (fc_cli_tmp_register). Returns its slot, or -1 after a message ("OUTDIR: cannot create
 * the WHAT: ..."). */
int fc_batch_tmpdir(const char *cmd, const char *tmp, const char *outdir, const char *what);

/* Moves the finished folder tmp (registered in slot) to outdir; with force an existing
 * outdir is replaced (moved aside first, put back if the move fails, removed after). A
 * signal waits for the end of the move. Returns 0, or FC_EXIT_WRITE after a message. */
int fc_batch_install(const char *cmd, const char *tmp, int slot, const char *outdir, int force);

/* Removes the temporary folder tmp and forgets its slot. */
void fc_batch_discard(const char *tmp, int slot);

/* Adds key: value and key_ci: [lo, hi] to o. */
void fc_batch_add_ci(cJSON *o, const char *key, double value, const double ci[2]);

/* Removes a folder this program made (a temporary or replaced report folder). */
int fc_batch_remove_tree(const char *path);

/* The figures of a sample that get an interval (fit.h): the optimum, the point at a given
 * omega and the mean particle area (for particle rates). */
enum {
    Q_OMEGA_OPT = FC_FIG_OMEGA_OPT,
    Q_FREE_MAX = FC_FIG_FREE_MAX,
    Q_STICK_MAX = FC_FIG_STICK_MAX,
    Q_STICK_OPT = FC_FIG_STICK_OPT,
    Q_NFREE_OPT = FC_FIG_NFREE_OPT,
    Q_NSTICK_OPT = FC_FIG_NSTICK_OPT,
    Q_FREE_W = FC_FIG_FREE_W,
    Q_STICK_W = FC_FIG_STICK_W,
    Q_NFREE_W = FC_FIG_NFREE_W,
    Q_NSTICK_W = FC_FIG_NSTICK_W,
    Q_MEAN_AREA = FC_FIG_MEAN_AREA,
    Q_COUNT = FC_FIG_COUNT
};

/* The figures of B particle resamples (fc_fit_bootstrap_figures with fo: its seed, threads,
 * feed and predict options): (*out)[b * Q_COUNT + k], malloc'd. */
fc_status fc_batch_bootstrap(size_t n, const double *area, const double *perim,
                             const double *weight, double omega, size_t B, const fc_fit_options *fo,
                             double **out, fc_error *err);

/* A figure computed from the quantities q of one sample (or resample). */
typedef double (*derive_fn)(const double *q, const void *ctx);

typedef struct boot {
    const double *qs; /* B x Q_COUNT */
    size_t B;
    double level;
    double *work; /* B doubles of scratch */
} boot;

/* Percentile interval (level) of f over the resamples. */
void fc_boot_ci(const boot *bt, derive_fn f, const void *ctx, double ci[2]);

/* derive_fn returning q[*(const int *)ctx]. */
double fc_boot_q_index(const double *q, const void *ctx);

#endif

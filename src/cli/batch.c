/* feedcov command line: what analyze and compare share: the report folder, the figures of a
 * particle sample and their bootstrap. GPL-3.0-or-later. */
#define _GNU_SOURCE
#include "batch.h"

#include <errno.h>
#include <ftw.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include "cli.h"

/* ---- the report folder, written whole or not at all ---- */

static int remove_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb;
    (void)flag;
    (void)ftw;
    return remove(path);
}

/* Removes a folder this command made (its temporary or replaced report folder). */
int fc_batch_remove_tree(const char *path)
{
    return nftw(path, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
}

char *fc_batch_join(const char *a, const char *b)
{
    char *p = NULL;
    return asprintf(&p, "%s/%s", a, b) < 0 ? NULL : p;
}

/* ---- capacity bootstrap ---- */

fc_status fc_batch_bootstrap(size_t n, const double *area, const double *perim,
                             const double *weight, double omega, size_t B, const fc_fit_options *fo,
                             double **out, fc_error *err)
{
    *out = NULL;
    double *qs = malloc(B * Q_COUNT * sizeof *qs);
    if (!qs)
        return fc_error_set(err, FC_ENOMEM, "out of memory for the bootstrap");
    fc_status st = fc_fit_bootstrap_figures(n, area, perim, weight, fo, B, omega, qs, err);
    if (st == FC_OK)
        *out = qs;
    else
        free(qs);
    return st;
}

/* Percentile interval of f over the resamples. */
void fc_boot_ci(const boot *bt, derive_fn f, const void *ctx, double ci[2])
{
    for (size_t b = 0; b < bt->B; b++)
        bt->work[b] = f(bt->qs + b * Q_COUNT, ctx);
    gsl_sort(bt->work, 1, bt->B);
    ci[0] = gsl_stats_quantile_from_sorted_data(bt->work, 1, bt->B, 0.5 * (1 - bt->level));
    ci[1] = gsl_stats_quantile_from_sorted_data(bt->work, 1, bt->B, 0.5 * (1 + bt->level));
}

double fc_boot_q_index(const double *q, const void *ctx)
{
    return q[*(const int *)ctx];
}

int fc_batch_tmpdir(const char *cmd, const char *tmp, const char *outdir, const char *what)
{
    fc_cli_critical_enter();
    int slot = fc_cli_tmp_register(tmp, 1);
    if (slot >= 0 && mkdir(tmp, 0777) != 0) {
        fc_cli_errorf(cmd, "%s: cannot create the %s: %s", outdir, what, strerror(errno));
        fc_cli_tmp_forget(slot);
        slot = -1;
    }
    fc_cli_critical_leave();
    return slot;
}

void fc_batch_discard(const char *tmp, int slot)
{
    fc_cli_critical_enter();
    fc_batch_remove_tree(tmp);
    fc_cli_tmp_forget(slot);
    fc_cli_critical_leave();
}

int fc_batch_install(const char *cmd, const char *tmp, int slot, const char *outdir, int force)
{
    struct stat sb;
    char *old = NULL;
    int rc = 0;
    fc_cli_critical_enter(); /* the old folder is never left aside, the new one never half */
    if (force && stat(outdir, &sb) == 0) {
        if (asprintf(&old, "%s.old.%ld", outdir, (long)getpid()) < 0 || rename(outdir, old) != 0) {
            fc_cli_errorf(cmd, "%s: cannot replace it: %s", outdir, strerror(errno));
            free(old);
            old = NULL;
            rc = FC_EXIT_WRITE;
        }
    }
    if (rc == 0 && rename(tmp, outdir) != 0) {
        fc_cli_errorf(cmd, "%s: cannot move into place: %s", outdir, strerror(errno));
        if (old)
            rename(old, outdir);
        rc = FC_EXIT_WRITE;
    } else if (rc == 0) {
        fc_cli_tmp_forget(slot);
        if (old)
            fc_batch_remove_tree(old);
    }
    free(old);
    fc_cli_critical_leave();
    return rc;
}

void fc_batch_add_ci(cJSON *o, const char *key, double value, const double ci[2])
{
    char k[96];
    double c[2] = {ci[0], ci[1]};
    cJSON_AddNumberToObject(o, key, value);
    snprintf(k, sizeof k, "%s_ci", key);
    cJSON_AddItemToObject(o, k, cJSON_CreateDoubleArray(c, 2));
}

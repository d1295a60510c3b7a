/* feedcov command line: shared helpers. GPL-3.0-or-later. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int fc_cli_exit_code(fc_status st)
{
    switch (st) {
    case FC_OK:
        return FC_EXIT_OK;
    case FC_EINVAL:
        return FC_EXIT_INVALID;
    case FC_EIO:
        return FC_EXIT_READ;
    case FC_EFORMAT:
        return FC_EXIT_FORMAT;
    case FC_ENUMERIC:
        return FC_EXIT_NUMERIC;
    case FC_ELIMIT:
        return FC_EXIT_LIMIT;
    case FC_EUNSUPPORTED:
        return FC_EXIT_UNSUPPORTED;
    case FC_EINTERRUPTED:
        return FC_EXIT_INTERRUPTED;
    case FC_ENOMEM:
    case FC_EINTERNAL:
        return FC_EXIT_INTERNAL;
    }
    return FC_EXIT_INTERNAL;
}

void fc_cli_errorf(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "feedcov %s: ", cmd);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

int fc_cli_fail(const char *cmd, fc_status st, const fc_error *err)
{
    fc_cli_errorf(cmd, "%s", err && err->msg[0] ? err->msg : fc_strerror(st));
    return fc_cli_exit_code(st);
}

static int parse_one(const char *s, const char **end, double *out)
{
    char *e;
    errno = 0;
    double x = strtod(s, &e);
    if (e == s || !isfinite(x) || errno == ERANGE)
        return 0;
    *out = x;
    *end = e;
    return 1;
}

int fc_cli_parse_double(const char *cmd, const char *opt, const char *text, double *out)
{
    const char *end;
    if (!text || !parse_one(text, &end, out) || *end != '\0') {
        fc_cli_errorf(cmd, "%s: '%s' is not a finite number", opt, text ? text : "");
        return 0;
    }
    return 1;
}

int fc_cli_parse_doubles(const char *cmd, const char *opt, const char *text, int n, double *out)
{
    const char *p = text;
    for (int i = 0; i < n; i++) {
        const char *end;
        if (!parse_one(p, &end, &out[i]) || (i < n - 1 ? *end != ',' : *end != '\0')) {
            fc_cli_errorf(cmd, "%s: '%s' is not %d comma-separated finite numbers", opt, text, n);
            return 0;
        }
        p = end + 1;
    }
    return 1;
}

int fc_cli_parse_size(const char *cmd, const char *opt, const char *text, unsigned long long max,
                      unsigned long long *out)
{
    char *e;
    errno = 0;
    if (!text || text[0] == '-' || text[0] == '\0') {
        fc_cli_errorf(cmd, "%s: '%s' is not a non-negative whole number", opt, text ? text : "");
        return 0;
    }
    unsigned long long v = strtoull(text, &e, 10);
    if (*e != '\0' || errno == ERANGE || v > max) {
        fc_cli_errorf(cmd, "%s: '%s' is not a whole number in [0, %llu]", opt, text, max);
        return 0;
    }
    *out = v;
    return 1;
}

int fc_cli_out_open(fc_cli_out *o, const char *cmd, const char *path)
{
    o->fp = NULL;
    o->path = NULL;
    o->tmp = NULL;
    o->direct = 0;
    if (!path || strcmp(path, "-") == 0) {
        o->fp = stdout;
        return 1;
    }
    struct stat sb;
    if (stat(path, &sb) == 0 && !S_ISREG(sb.st_mode)) {
        /* A device or pipe (/dev/stdout, /dev/full, a FIFO): write to it directly; a
         * temporary file beside it could not be renamed over it. */
        o->fp = fopen(path, "wb");
        if (!o->fp) {
            fc_cli_errorf(cmd, "%s: cannot write: %s", path, strerror(errno));
            return 0;
        }
        o->direct = 1;
        o->path = strdup(path); /* for messages only (NULL: named as the device) */
        return 1;
    }
    size_t n = strlen(path);
    o->path = strdup(path);
    o->tmp = malloc(n + 32);
    if (!o->path || !o->tmp) {
        fc_cli_errorf(cmd, "out of memory");
        fc_cli_out_abort(o);
        return 0;
    }
    snprintf(o->tmp, n + 32, "%s.tmp.%ld", path, (long)getpid());
    o->fp = fopen(o->tmp, "wb");
    if (!o->fp) {
        fc_cli_errorf(cmd, "%s: cannot write: %s", path, strerror(errno));
        free(o->path);
        free(o->tmp);
        o->path = o->tmp = NULL;
        return 0;
    }
    return 1;
}

int fc_cli_out_commit(fc_cli_out *o, const char *cmd)
{
    const char *shown = o->path ? o->path : o->direct ? "the output device" : "standard output";
    int ok = fflush(o->fp) == 0 && !ferror(o->fp);
    int saved = errno;
    if (o->direct) {
        if (fclose(o->fp) != 0 && ok) {
            ok = 0;
            saved = errno;
        }
        o->fp = NULL;
    } else if (o->path) {
        if (fclose(o->fp) != 0 && ok) {
            ok = 0;
            saved = errno;
        }
        o->fp = NULL;
        if (ok && rename(o->tmp, o->path) != 0) {
            ok = 0;
            saved = errno;
        }
    }
    if (!ok) {
        fc_cli_errorf(cmd, "%s: write failed: %s", shown, strerror(saved ? saved : EIO));
        fc_cli_out_abort(o);
        return 0;
    }
    free(o->path);
    free(o->tmp);
    o->path = o->tmp = NULL;
    return 1;
}

void fc_cli_out_abort(fc_cli_out *o)
{
    if (o->direct && o->fp) {
        fclose(o->fp);
        o->fp = NULL;
    }
    if (o->path) {
        if (o->fp)
            fclose(o->fp);
        if (o->tmp)
            remove(o->tmp);
    }
    free(o->path);
    free(o->tmp);
    o->fp = NULL;
    o->path = o->tmp = NULL;
}

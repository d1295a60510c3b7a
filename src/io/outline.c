/* feedcov: the outline file format (include/feedcov/outline.h). GPL-3.0-or-later. */
#define _POSIX_C_SOURCE 200809L /* getline */
#include "feedcov/outline.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

struct fc_outline_reader {
    FILE *fp;
    int is_stdin;
    char *line;
    size_t cap, lineno;
    double *xy;
    size_t ncap;
    size_t lines, weighted; /* outlines returned, and those with a weight */
};

fc_status fc_outline_reader_open(const char *path, fc_outline_reader **out, fc_error *err)
{
    *out = NULL;
    fc_outline_reader *r = calloc(1, sizeof *r);
    if (!r)
        return fc_error_set(err, FC_ENOMEM, "out of memory");
    r->is_stdin = strcmp(path, "-") == 0;
    r->fp = r->is_stdin ? stdin : fopen(path, "r");
    if (!r->fp) {
        int e = errno;
        free(r);
        return fc_error_set(err, FC_EIO, "cannot open: %s", strerror(e));
    }
    *out = r;
    return FC_OK;
}

void fc_outline_reader_close(fc_outline_reader *r)
{
    if (!r)
        return;
    if (!r->is_stdin)
        fclose(r->fp);
    free(r->line);
    free(r->xy);
    free(r);
}

fc_status fc_outline_reader_next(fc_outline_reader *r, size_t *n_out, const double **xy_out,
                                 double *weight, size_t *lineno, fc_error *err)
{
    *n_out = 0;
    *xy_out = r->xy;
    *weight = -1.0;
    *lineno = r->lineno;
    while (getline(&r->line, &r->cap, r->fp) != -1) {
        r->lineno++;
        char *p = r->line;
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == '#' || *p == '\n' || *p == '\r' || *p == '\0')
            continue;
        size_t n = 0;
        double wt = -1.0; /* the line's :W, if it has one */
        for (;;) {
            while (*p == ' ' || *p == '\t' || *p == ',')
                p++;
            if (*p == '\n' || *p == '\r' || *p == '\0' || *p == '#')
                break;
            if (*p == ':' && wt < 0) { /* the weight, after the vertices */
                char *e;
                errno = 0;
                double v = strtod(p + 1, &e);
                const char *q = e;
                while (*q == ' ' || *q == '\t')
                    q++;
                if (e == p + 1 || !isfinite(v) || errno == ERANGE || !(v >= 0) ||
                    (*q != '\n' && *q != '\r' && *q != '\0' && *q != '#'))
                    return fc_error_set(err, FC_EFORMAT,
                                        "line %zu: '%.*s': the weight :W must be a finite "
                                        "number >= 0 after the last vertex",
                                        r->lineno, (int)strcspn(p, " \t,\r\n"), p);
                wt = v;
                p = e;
                continue;
            }
            char *e;
            errno = 0;
            double v = strtod(p, &e);
            if (e == p || !isfinite(v) || errno == ERANGE)
                return fc_error_set(err, FC_EFORMAT, "line %zu: '%.*s' is not a finite number",
                                    r->lineno, (int)strcspn(p, " \t,\r\n"), p);
            if (n == r->ncap) {
                size_t ncap = r->ncap ? 2 * r->ncap : 64;
                double *nx = realloc(r->xy, ncap * sizeof *nx);
                if (!nx)
                    return fc_error_set(err, FC_ENOMEM, "out of memory");
                r->xy = nx;
                r->ncap = ncap;
            }
            r->xy[n++] = v;
            p = e;
        }
        if ((wt >= 0) != (r->weighted == r->lines) && r->lines > 0)
            return fc_error_set(err, FC_EFORMAT,
                                "line %zu: give the weight :W on every line or on none", r->lineno);
        if (n % 2 || n < 6)
            return fc_error_set(err, FC_EFORMAT,
                                "line %zu: %zu numbers: give x y pairs of at least 3 vertices",
                                r->lineno, n);
        r->lines++;
        r->weighted += wt >= 0;
        *n_out = n / 2;
        *xy_out = r->xy;
        *weight = wt;
        *lineno = r->lineno;
        return FC_OK;
    }
    if (ferror(r->fp))
        return fc_error_set(err, FC_EIO, "read error");
    return FC_OK;
}

fc_status fc_outline_write_header(FILE *fp, const char *version, const char *unit, fc_error *err)
{
    fprintf(fp,
            "# feedcov measure %s: particle outlines (0.5 level of the coverage), one per "
            "line: x y pairs in %s, image frame, :W the edge-correction weight, then "
            "# IMAGE ID as in the CSV\n",
            version, unit);
    return ferror(fp) ? fc_error_set(err, FC_EIO, "write error") : FC_OK;
}

fc_status fc_outline_write(FILE *fp, size_t n, const double *xy, double scale, double weight,
                           const char *image, size_t id, fc_error *err)
{
    if (n == 0) {
        fprintf(fp, "# %s %zu: no valid outline\n", image, id);
    } else {
        for (size_t k = 0; k < n; k++)
            fprintf(fp, "%s%.9g %.9g", k ? " " : "", scale * xy[2 * k], scale * xy[2 * k + 1]);
        fprintf(fp, " :%.9g # ", weight);
        for (const char *c = image; *c; c++) /* one line whatever the file name */
            fputc(*c == '\n' || *c == '\r' ? '?' : *c, fp);
        fprintf(fp, " %zu\n", id);
    }
    return ferror(fp) ? fc_error_set(err, FC_EIO, "write error") : FC_OK;
}

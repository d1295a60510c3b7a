/* feedcov: streaming CSV reader for particle tables. GPL-3.0-or-later. */
#include "feedcov/io.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "options.h"

void fc_csv_options_default(fc_csv_options *opt)
{
    opt->size = sizeof *opt;
    opt->max_rows = 100000000;
    opt->max_line = 1u << 20;
}

/* Lines from a stream read in blocks: each line is found with memchr and copied into a
 * growable buffer, so that a NUL byte inside a line is seen (fgets would hide it: the
 * text after it, and the line end, would be lost and the line merged with the next). */
enum { BLOCK = 1 << 16 };

typedef struct line_reader {
    FILE *fp;
    char *buf; /* the current line, NUL-terminated */
    size_t cap, len;
    size_t max_line;
    size_t lineno;
    char *blk; /* read-ahead block: blk[bpos..blen) not yet used */
    size_t bpos, blen;
    int eof;
} line_reader;

/* Reads the next line (without its \n or \r\n) into r->buf. Returns 1 on a line, 0 at
 * end of file, -1 on a read error, -2 on an over-long line, -3 out of memory, -4 on a
 * NUL byte in the line. */
static int read_line(line_reader *r)
{
    if (!r->blk && !(r->blk = malloc(BLOCK)))
        return -3;
    r->len = 0;
    int got = 0, newline = 0;
    while (!newline) {
        if (r->bpos == r->blen) {
            if (r->eof)
                break;
            r->blen = fread(r->blk, 1, BLOCK, r->fp);
            r->bpos = 0;
            if (r->blen == 0) {
                if (ferror(r->fp))
                    return -1;
                r->eof = 1;
                break;
            }
        }
        const char *from = r->blk + r->bpos;
        size_t avail = r->blen - r->bpos;
        const char *nl = memchr(from, '\n', avail);
        size_t take = nl ? (size_t)(nl - from) : avail;
        got = 1;
        /* the line with its \n counts against the limit, as before */
        if (r->len + take + (nl != NULL) > r->max_line)
            return -2;
        if (r->cap < r->len + take + 1) {
            size_t ncap = r->cap ? r->cap : 4096;
            while (ncap < r->len + take + 1)
                ncap *= 2;
            char *nb = realloc(r->buf, ncap);
            if (!nb)
                return -3;
            r->buf = nb;
            r->cap = ncap;
        }
        memcpy(r->buf + r->len, from, take);
        r->len += take;
        r->bpos += take + (nl != NULL);
        newline = nl != NULL;
    }
    if (!got)
        return 0;
    r->buf[r->len] = '\0';
    r->lineno++;
    if (memchr(r->buf, '\0', r->len))
        return -4;
    while (r->len > 0 && r->buf[r->len - 1] == '\r')
        r->buf[--r->len] = '\0';
    return 1;
}

/* Splits buf in place into fields on commas, honouring double quotes. Returns the
 * field count, or -1 on an unterminated quote. */
static long split_fields(char *buf, char ***fields, size_t *cap)
{
    long n = 0;
    char *p = buf;
    for (;;) {
        if ((size_t)n >= *cap) {
            size_t nc = *cap ? 2 * *cap : 64;
            char **nf = realloc(*fields, nc * sizeof *nf);
            if (!nf)
                return -2;
            *fields = nf;
            *cap = nc;
        }
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == '"') {
            char *out = ++p, *start = p;
            for (;;) {
                if (*p == '\0')
                    return -1;
                if (*p == '"') {
                    if (p[1] == '"') {
                        *out++ = '"';
                        p += 2;
                        continue;
                    }
                    p++;
                    break;
                }
                *out++ = *p++;
            }
            *out = '\0';
            (*fields)[n++] = start;
            while (*p == ' ' || *p == '\t')
                p++;
            if (*p == ',') {
                p++;
                continue;
            }
            if (*p == '\0')
                return n;
            return -1;
        }
        char *start = p;
        while (*p && *p != ',')
            p++;
        char *end = p;
        while (end > start && (end[-1] == ' ' || end[-1] == '\t'))
            end--;
        int last = *p == '\0';
        *end = '\0';
        (*fields)[n++] = start;
        if (last)
            return n;
        p++;
    }
}

static fc_status line_failure(const line_reader *r, int rc, const char *shown, fc_error *err)
{
    switch (rc) {
    case -1:
        return fc_error_set(err, FC_EIO, "%s: read error: %s", shown, strerror(errno));
    case -2:
        return fc_error_set(err, FC_EFORMAT, "%s:%zu: line longer than %zu bytes", shown,
                            r->lineno + 1, r->max_line);
    case -3:
        return fc_error_set(err, FC_ENOMEM, "%s: out of memory", shown);
    default:
        return fc_error_set(err, FC_EFORMAT, "%s:%zu: NUL byte in the line (not a text table?)",
                            shown, r->lineno);
    }
}

static int blank_or_comment(const char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    return *s == '\0' || *s == '#';
}

fc_status fc_csv_read(const char *path, size_t ncols, const fc_csv_column *spec,
                      const fc_csv_options *opt, double **cols, size_t *nrows, fc_error *err)
{
    if (!path)
        return fc_error_set(err, FC_EINVAL, "fc_csv_read: NULL argument");
    int is_stdin = strcmp(path, "-") == 0;
    FILE *fp = is_stdin ? stdin : fopen(path, "rb");
    if (!fp)
        return fc_error_set(err, FC_EIO, "%s: cannot open: %s", path, strerror(errno));
    fc_status st = fc_csv_read_stream(fp, is_stdin ? "standard input" : path, ncols, spec, opt,
                                      cols, nrows, err);
    if (!is_stdin)
        fclose(fp);
    return st;
}

/* What the reader of one table keeps between its header and its rows. */
typedef struct table {
    line_reader r;
    const char *shown; /* the file's name in messages */
    size_t ncols;
    const fc_csv_column *spec;
    char **fields; /* the current line's fields */
    size_t fcap;
    long *where; /* field index of each requested column, -1: absent */
    long nheader;
    double **data; /* the requested columns' values so far */
    size_t cap, rows;
} table;

/* The header: the first line that is neither blank nor a comment (a UTF-8 byte-order
 * mark before it skipped); each requested column found once, the required ones present. */
static fc_status read_header(table *t, fc_error *err)
{
    char *line;
    for (;;) {
        int rc = read_line(&t->r);
        if (rc == 0)
            return fc_error_set(err, FC_EFORMAT, "%s: empty file: no header line", t->shown);
        if (rc < 0)
            return line_failure(&t->r, rc, t->shown, err);
        line = t->r.buf;
        if (t->r.lineno == 1 && (unsigned char)line[0] == 0xEF && (unsigned char)line[1] == 0xBB &&
            (unsigned char)line[2] == 0xBF)
            line += 3; /* UTF-8 byte-order mark */
        if (!blank_or_comment(line))
            break;
    }
    t->nheader = split_fields(line, &t->fields, &t->fcap);
    if (t->nheader < 0)
        return fc_error_set(err, FC_EFORMAT, "%s:%zu: unterminated quote in the header", t->shown,
                            t->r.lineno);
    for (size_t i = 0; i < t->ncols; i++) {
        const fc_csv_column *c = &t->spec[i];
        t->where[i] = -1;
        for (long k = 0; k < t->nheader; k++) {
            if (strcmp(t->fields[k], c->name) != 0)
                continue;
            if (t->where[i] >= 0)
                return fc_error_set(err, FC_EFORMAT,
                                    "%s:%zu: column '%s' appears twice (fields %ld and %ld)",
                                    t->shown, t->r.lineno, c->name, t->where[i] + 1, k + 1);
            t->where[i] = k;
        }
        if (t->where[i] < 0 && c->required)
            return fc_error_set(err, FC_EFORMAT, "%s:%zu: required column '%s' is missing",
                                t->shown, t->r.lineno, c->name);
    }
    return FC_OK;
}

/* Room for one more row in every requested column (growing by half). */
static fc_status grow(table *t, fc_error *err)
{
    if (t->rows < t->cap)
        return FC_OK;
    size_t ncap = t->cap ? t->cap + t->cap / 2 : 1024;
    for (size_t i = 0; i < t->ncols; i++) {
        if (t->where[i] < 0)
            continue;
        double *nd = realloc(t->data[i], ncap * sizeof(double));
        if (!nd)
            return fc_error_set(err, FC_ENOMEM, "%s: out of memory at %zu rows", t->shown, t->rows);
        t->data[i] = nd;
    }
    t->cap = ncap;
    return FC_OK;
}

/* One field of column c as a finite decimal number within the column's bound. */
static fc_status field_value(const table *t, const fc_csv_column *c, const char *s, double *out,
                             fc_error *err)
{
    char *end;
    errno = 0;
    double x = strtod(s, &end);
    /* decimal only: strtod would read "0x10" as 16 */
    if (end == s || *end != '\0' || strpbrk(s, "xX"))
        return fc_error_set(err, FC_EFORMAT, "%s:%zu: column '%s': '%.40s' is not a number",
                            t->shown, t->r.lineno, c->name, s);
    if (!isfinite(x))
        return fc_error_set(err, FC_EFORMAT, "%s:%zu: column '%s': '%.40s' is not a finite number",
                            t->shown, t->r.lineno, c->name, s);
    if (c->min_exclusive ? !(x > c->min) : !(x >= c->min))
        return fc_error_set(err, FC_EINVAL, "%s:%zu: column '%s': %.17g must be %s %g", t->shown,
                            t->r.lineno, c->name, x, c->min_exclusive ? ">" : ">=", c->min);
    *out = x;
    return FC_OK;
}

/* The data rows up to the end of the file (blank and comment lines skipped), each with the
 * header's number of fields, at most max_rows of them, at least one. */
static fc_status read_rows(table *t, size_t max_rows, fc_error *err)
{
    for (;;) {
        int rc = read_line(&t->r);
        if (rc == 0)
            break;
        if (rc < 0)
            return line_failure(&t->r, rc, t->shown, err);
        if (blank_or_comment(t->r.buf))
            continue;
        long nf = split_fields(t->r.buf, &t->fields, &t->fcap);
        if (nf == -2)
            return fc_error_set(err, FC_ENOMEM, "%s: out of memory", t->shown);
        if (nf < 0)
            return fc_error_set(err, FC_EFORMAT, "%s:%zu: unterminated quote", t->shown,
                                t->r.lineno);
        if (nf != t->nheader)
            return fc_error_set(err, FC_EFORMAT, "%s:%zu: %ld fields, but the header has %ld",
                                t->shown, t->r.lineno, nf, t->nheader);
        if (t->rows >= max_rows)
            return fc_error_set(err, FC_ELIMIT, "%s:%zu: more than %zu data rows", t->shown,
                                t->r.lineno, max_rows);
        fc_status st = grow(t, err);
        for (size_t i = 0; i < t->ncols && st == FC_OK; i++)
            if (t->where[i] >= 0)
                st = field_value(t, &t->spec[i], t->fields[t->where[i]], &t->data[i][t->rows], err);
        if (st != FC_OK)
            return st;
        t->rows++;
    }
    if (t->rows == 0)
        return fc_error_set(err, FC_EFORMAT, "%s: no data rows after the header", t->shown);
    return FC_OK;
}

fc_status fc_csv_read_stream(FILE *fp, const char *shown, size_t ncols, const fc_csv_column *spec,
                             const fc_csv_options *opt, double **cols, size_t *nrows, fc_error *err)
{
    if (!fp || !shown || !spec || !cols || !nrows || ncols == 0)
        return fc_error_set(err, FC_EINVAL, "fc_csv_read_stream: NULL argument");
    fc_csv_options dflt;
    fc_csv_options_default(&dflt);
    if (opt) {
        fc_status st =
            fc_options_take(&dflt, sizeof dflt, opt, FC_OPTIONS_LEAST(fc_csv_options, max_line),
                            "fc_csv_options", err);
        if (st != FC_OK)
            return st;
    }
    opt = &dflt;
    for (size_t i = 0; i < ncols; i++)
        cols[i] = NULL;
    *nrows = 0;

    table t = {{fp, NULL, 0, 0, opt->max_line, 0, NULL, 0, 0, 0},
               shown,
               ncols,
               spec,
               NULL,
               0,
               calloc(ncols, sizeof *t.where),
               0,
               calloc(ncols, sizeof *t.data),
               0,
               0};
    fc_status st;
    if (!t.where || !t.data)
        st = fc_error_set(err, FC_ENOMEM, "%s: out of memory", shown);
    else if ((st = read_header(&t, err)) == FC_OK)
        st = read_rows(&t, opt->max_rows, err);
    free(t.r.buf);
    free(t.r.blk);
    free(t.fields);
    free(t.where);
    if (st == FC_OK) {
        for (size_t i = 0; i < ncols; i++)
            cols[i] = t.data[i];
        *nrows = t.rows;
    } else if (t.data) {
        for (size_t i = 0; i < ncols; i++)
            free(t.data[i]);
    }
    free(t.data);
    return st;
}

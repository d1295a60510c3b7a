/* feedcov: the CSV table reader (fc_csv_read_stream): NUL bytes, line ends, lines across
 * the reader's blocks, the line-length limit, values read back exactly.
 * GPL-3.0-or-later. */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "feedcov/io.h"
#include "testutil.h"

static const fc_csv_column SPEC[2] = {{"area", 1, 0.0, 1}, {"hull_perimeter", 1, 0.0, 1}};

/* Reads the two columns from text[0..len); returns the status, the rows in *n and the
 * columns in col (freed by the caller). */
static fc_status read_text(const char *text, size_t len, const fc_csv_options *opt, double *col[2],
                           size_t *n, fc_error *err)
{
    FILE *fp = fmemopen((void *)text, len, "rb");
    if (!fp)
        return FC_EIO;
    col[0] = col[1] = NULL;
    fc_status st = fc_csv_read_stream(fp, "t.csv", 2, SPEC, opt, col, n, err);
    fclose(fp);
    return st;
}

/* A table with a NUL byte must be refused as such, naming the line, whatever follows
 * the NUL (before the fix, fgets hid it: the line was cut at the NUL and merged with the
 * next, or the last line silently shortened). */
static void test_nul(void)
{
    static const struct {
        const char *what;
        const char *text;
        size_t len;
        const char *line;
    } cases[] = {
#define CASE(what, text, line) {what, text, sizeof(text) - 1, line}
        CASE("NUL then text in a middle line", "area,hull_perimeter\n10,20\0junk\n30,40\n",
             "t.csv:2:"),
        CASE("NUL right before the line end", "area,hull_perimeter\n10,20\0\n5\n", "t.csv:2:"),
        CASE("last line cut by a NUL (10,2 would be read)",
             "area,hull_perimeter\n10,40\n10,2\0"
             "0",
             "t.csv:3:"),
        CASE("zero-filled block between lines", "area,hull_perimeter\n10,20\n\0\0\0\0\0\0\n30,40\n",
             "t.csv:3:"),
        CASE("NUL in the header", "area,hull\0_perimeter\n10,20\n", "t.csv:1:"),
#undef CASE
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        double *col[2];
        size_t n = 0;
        fc_error err = {{0}};
        fc_status st = read_text(cases[i].text, cases[i].len, NULL, col, &n, &err);
        CHECK(st == FC_EFORMAT && strstr(err.msg, "NUL byte") && strstr(err.msg, cases[i].line),
              "%s: status %d, '%s' (want FC_EFORMAT, 'NUL byte' at %s)", cases[i].what, (int)st,
              err.msg, cases[i].line);
        free(col[0]);
        free(col[1]);
    }
}

/* Line ends and the last line without one; values exact. */
static void test_lines(void)
{
    const char *text = "\xef\xbb\xbf# comment\r\narea,hull_perimeter\r\n\r\n1.5,\"5\"\r\n2.25,6.5";
    double *col[2];
    size_t n = 0;
    fc_error err = {{0}};
    fc_status st = read_text(text, strlen(text), NULL, col, &n, &err);
    CHECK(st == FC_OK && n == 2 && col[0][0] == 1.5 && col[1][0] == 5 && col[0][1] == 2.25 &&
              col[1][1] == 6.5,
          "BOM, CRLF, blank line, quotes, no final line end: status %d, %zu rows (%s)", (int)st, n,
          err.msg);
    if (st == FC_OK) {
        free(col[0]);
        free(col[1]);
    }
}

/* 20000 rows (about 300 KB: lines cross the reader's 64 KiB blocks), read back exactly. */
static void test_blocks(void)
{
    size_t cap = 1 << 20, len = 0;
    char *text = malloc(cap);
    len += (size_t)snprintf(text, cap, "area,hull_perimeter\n");
    const size_t rows = 20000;
    for (size_t i = 0; i < rows; i++)
        len += (size_t)snprintf(text + len, cap - len, "%zu.25,%zu.5\n", i + 1, 2 * i + 7);
    double *col[2];
    size_t n = 0;
    fc_error err = {{0}};
    fc_status st = read_text(text, len, NULL, col, &n, &err);
    size_t bad = 0;
    for (size_t i = 0; st == FC_OK && i < n; i++)
        bad += col[0][i] != (double)(i + 1) + 0.25 || col[1][i] != (double)(2 * i + 7) + 0.5;
    CHECK(st == FC_OK && n == rows && bad == 0,
          "%zu rows across blocks: status %d, %zu rows, %zu wrong", rows, (int)st, n, bad);
    if (st == FC_OK) {
        free(col[0]);
        free(col[1]);
    }
    free(text);
}

/* max_line counts the line with its \n: the 20-byte header passes at 20, not at 19; a
 * 21-byte data line does not pass at 20. */
static void test_max_line(void)
{
    fc_csv_options opt;
    fc_csv_options_default(&opt);
    const char *ok = "area,hull_perimeter\n100000,2000000\n";
    const char *bad = "area,hull_perimeter\n100000,2000000000000\n";
    double *col[2];
    size_t n = 0;
    fc_error err = {{0}};
    opt.max_line = 20;
    fc_status st = read_text(ok, strlen(ok), &opt, col, &n, &err);
    CHECK(st == FC_OK && n == 1 && col[1][0] == 2000000,
          "lines of 20 bytes at max_line 20: %d (%s)", (int)st, err.msg);
    if (st == FC_OK) {
        free(col[0]);
        free(col[1]);
    }
    opt.max_line = 19;
    st = read_text(ok, strlen(ok), &opt, col, &n, &err);
    CHECK(st == FC_EFORMAT && strstr(err.msg, "t.csv:1: line longer than 19 bytes"),
          "a 20-byte header at max_line 19: %d '%s'", (int)st, err.msg);
    opt.max_line = 20;
    st = read_text(bad, strlen(bad), &opt, col, &n, &err);
    CHECK(st == FC_EFORMAT && strstr(err.msg, "t.csv:2: line longer than 20 bytes"),
          "a 21-byte line at max_line 20: %d '%s'", (int)st, err.msg);
}

int main(int argc, char **argv)
{
    fc_test_verbose = argc > 1 && strcmp(argv[1], "-v") == 0;
    test_nul();
    test_lines();
    test_blocks();
    test_max_line();
    return fc_test_summary("test_table");
}

/* feedcov command-line program: numbers into text, as printf prints them but faster.
 * GPL-3.0-or-later.
 *
 * fc_fmt_f(p, v, prec) writes what printf("%.{prec}f", v) writes, fc_fmt_g what "%.{prec}g"
 * writes (the C locale; nan, inf and -0 too), at p, without a terminating NUL, and returns
 * the end of what it wrote. They use C++17's std::to_chars (libstdc++: Ryu), which rounds
 * exactly as glibc's printf does, to the nearest and ties to even, at a small fraction of
 * its cost (docs/performance.md). p must have room for FC_FMT_MAX bytes; prec must be 0 to 20
 * (checked: anything else writes "?"). tests/test_fmt.c checks them against snprintf. */
#ifndef FEEDCOV_CLI_FMT_H
#define FEEDCOV_CLI_FMT_H

#ifdef __cplusplus
extern "C" {
#endif

/* the longest text either writes: a sign, 309 digits, the point and 20 decimals */
#define FC_FMT_MAX 340

char *fc_fmt_f(char *p, double v, int prec);
char *fc_fmt_g(char *p, double v, int prec);
/* The shortest text that reads back (strtod) as v exactly: std::to_chars without a
 * precision; nan and inf as fc_fmt_g writes them. */
char *fc_fmt_r(char *p, double v);

#ifdef __cplusplus
}
#endif

#endif

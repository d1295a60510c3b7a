/* libFuzzer harness: the command line of feedcov predict, fit and simulate, run in-process
 * (fc_cmd_predict, fc_cmd_fit, fc_cmd_simulate of src/cli/cli.h).
 *
 * Input: the first line names the command, each further line is one argv word, up to a
 * line "%%"; the bytes after it are written to the file "in", which is also standard
 * input (so "-" reads it). The harness runs in a temporary directory of its own that
 * holds, besides "in", fixed inputs: m.csv (a mixture), p.csv and q.csv (particle tables,
 * q.csv weighted), f.json (a feed) and o.txt (outlines); outputs (-o, --png) go there
 * too and are removed after every run. Standard output goes to /dev/null (run with
 * -close_fd_mask=2 to silence the commands' messages on standard error too).
 *
 * Bounds, so that every run stays fast: inputs that name a path with '/' are skipped;
 * fit gets --bootstrap 20 --gof-resamples 19 and simulate --drops 400 --replicas 2
 * --points 4 --lognormal-types 16 --png-particles 64 --png-size 32 --ellipse-vertices 32
 * before the fuzzed words (which may override them), and an input giving any of these,
 * or --curve or --threads, a value above the caps of CAPS is skipped. Option names are
 * matched as getopt_long matches them (any prefix), so "--dro=9999999" is skipped too.
 *
 * Checks: the commands return an exit code of the documented set other than 1 (internal
 * error), never crash, never
 * leak (LeakSanitizer after each input) and leave no temporary file (NAME.tmp.PID) behind. Give the
 * corpus folders as absolute paths: the harness changes directory on its first input.
 * GPL-3.0-or-later. */
#define _GNU_SOURCE
#include <dirent.h>
#include <getopt.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>

#include "cli.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

enum { MAX_WORDS = 64 };

typedef struct cap {
    const char *cmd, *opt;
    unsigned long long max;
} cap;

static const cap CAPS[] = {
    {"predict", "curve", 64},
    {"fit", "bootstrap", 40},
    {"fit", "gof-resamples", 40},
    {"simulate", "drops", 4000},
    {"simulate", "replicas", 4},
    {"simulate", "points", 50},
    {"simulate", "threads", 2},
    {"simulate", "lognormal-types", 64},
    {"simulate", "png-particles", 300},
    {"simulate", "png-size", 128},
    {"simulate", "ellipse-vertices", 256},
};

static const char *const PRE_FIT[] = {"--bootstrap=20", "--gof-resamples=19"};
static const char *const PRE_SIM[] = {"--drops=400",          "--replicas=2",       "--points=4",
                                      "--lognormal-types=16", "--png-particles=64", "--png-size=32",
                                      "--ellipse-vertices=32"};

static const char *const FIXED[][2] = {
    {"m.csv", "# two rectangles\nk,area,perimeter\n0.8,3200,240\n0.2,7200,360\n"},
    {"f.json", "{\"kind\": \"lognormal\", \"area\": {\"mu\": 3.9, \"sigma\": 0.6}, "
               "\"shape\": {\"mu\": -2.1, \"sigma\": 0.62}, \"name\": \"HDPE\"}\n"},
    {"o.txt", "# a rectangle and an arrow\n0 0 2 0 2 1 0 1\n0 0 3 0 3 3 1 1 0 3\n"},
};

static char dir[64];
static char p_csv[4096], q_csv[4096];

static int write_file(const char *name, const void *data, size_t len)
{
    FILE *fp = fopen(name, "wb");
    if (!fp)
        return 0;
    int ok = fwrite(data, 1, len, fp) == len;
    return fclose(fp) == 0 && ok;
}

/* Empties the directory (the harness is in it) and writes the fixed inputs again. */
static void reset_dir(void)
{
    DIR *d = opendir(".");
    if (!d)
        abort();
    struct dirent *e;
    while ((e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
            unlink(e->d_name);
    closedir(d);
    for (size_t i = 0; i < sizeof FIXED / sizeof FIXED[0]; i++)
        if (!write_file(FIXED[i][0], FIXED[i][1], strlen(FIXED[i][1])))
            abort();
    if (!write_file("p.csv", p_csv, strlen(p_csv)) || !write_file("q.csv", q_csv, strlen(q_csv)))
        abort();
}

/* Whether name is one of the words, or follows '=' in one (an output named so). */
static int named(const char *name, char **words, size_t nw)
{
    for (size_t i = 0; i < nw; i++) {
        const char *eq = strchr(words[i], '=');
        if (strcmp(words[i], name) == 0 || (eq && strcmp(eq + 1, name) == 0))
            return 1;
    }
    return 0;
}

/* Aborts if a temporary output file was left behind (a file NAME.tmp.PID that the
 * command line did not ask for by that name). */
static void check_no_tmp(char **words, size_t nw)
{
    DIR *d = opendir(".");
    if (!d)
        abort();
    char suffix[32];
    snprintf(suffix, sizeof suffix, ".tmp.%ld", (long)getpid()); /* cli.c's temporary names */
    size_t ls = strlen(suffix);
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        size_t l = strlen(e->d_name);
        if (l > ls && strcmp(e->d_name + l - ls, suffix) == 0 && !named(e->d_name, words, nw)) {
            fprintf(stderr, "fuzz_cli: temporary file %s left behind\n", e->d_name);
            abort();
        }
    }
    closedir(d);
}

static void cleanup(void)
{
    if (dir[0] && chdir(dir) == 0) {
        DIR *d = opendir(".");
        struct dirent *e;
        while (d && (e = readdir(d)) != NULL)
            if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
                unlink(e->d_name);
        if (d)
            closedir(d);
        if (chdir("/") == 0)
            rmdir(dir);
    }
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    gsl_set_error_handler_off();
    /* two particle tables of 40 rows with spread in area and shape */
    size_t n = (size_t)snprintf(p_csv, sizeof p_csv, "area,hull_perimeter\n");
    size_t m = (size_t)snprintf(q_csv, sizeof q_csv, "id,area,hull_perimeter,weight\n");
    for (int i = 0; i < 40; i++) {
        double a = 50.0 + 7.0 * i + 3.0 * (i % 7) * (i % 5);
        double p = 3.5449077018110318 * __builtin_sqrt(a) * (1.03 + 0.011 * (i % 13));
        n += (size_t)snprintf(p_csv + n, sizeof p_csv - n, "%.6g,%.6g\n", a, p);
        m += (size_t)snprintf(q_csv + m, sizeof q_csv - m, "%d,%.6g,%.6g,%.3g\n", i + 1, a, p,
                              1.0 + 0.1 * (i % 3));
    }
    /* the commands' data go to /dev/null */
    if (!freopen("/dev/null", "w", stdout))
        abort();
    return 0;
}

/* Whether the word after the option (or after '=') is within the cap. words[i] is an
 * option of the form --NAME[=VALUE]. */
static int within_caps(const char *cmd, char **words, size_t nw, size_t i)
{
    const char *w = words[i] + 2;
    size_t len = strcspn(w, "=");
    if (len == 0)
        return 1;
    for (size_t c = 0; c < sizeof CAPS / sizeof CAPS[0]; c++) {
        if (strcmp(CAPS[c].cmd, cmd) != 0 || strncmp(CAPS[c].opt, w, len) != 0)
            continue;
        const char *val = w[len] == '=' ? w + len + 1 : (i + 1 < nw ? words[i + 1] : NULL);
        if (!val)
            continue;
        char *end;
        unsigned long long v = strtoull(val, &end, 10);
        if (*end == '\0' && v > CAPS[c].max)
            return 0;
    }
    return 1;
}

/* glibc's getopt keeps a pointer into the last argv between calls: optind = 0 makes
 * the next call start afresh, as a new process would. */
static void reset_getopt(void)
{
    static char prog[] = "x";
    char *dummy[] = {prog, NULL};
    optind = 0;
    opterr = 0;
    while (getopt(1, dummy, "") != -1) {
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* split into lines; the part after a line "%%" is the file "in" */
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    char *words[MAX_WORDS + 16];
    size_t nw = 0;
    const char *file = "";
    size_t file_len = 0;
    char *p = text;
    int ok = 1;
    while (p < text + size) {
        char *nl = memchr(p, '\n', (size_t)(text + size - p));
        char *end = nl ? nl : text + size;
        *end = '\0';
        if (strcmp(p, "%%") == 0) {
            file = nl ? nl + 1 : "";
            file_len = nl ? (size_t)(text + size - (nl + 1)) : 0;
            break;
        }
        if (strlen(p) != (size_t)(end - p) || strchr(p, '/') || nw == MAX_WORDS) {
            ok = 0; /* an embedded NUL, a path outside the directory, too many words */
            break;
        }
        words[nw++] = p;
        p = end + 1;
    }
    const char *cmd = nw ? words[0] : "";
    int (*run)(int, char **) = NULL;
    const char *const *pre = NULL;
    size_t npre = 0;
    if (strcmp(cmd, "predict") == 0) {
        run = fc_cmd_predict;
    } else if (strcmp(cmd, "fit") == 0) {
        run = fc_cmd_fit;
        pre = PRE_FIT;
        npre = sizeof PRE_FIT / sizeof PRE_FIT[0];
    } else if (strcmp(cmd, "simulate") == 0) {
        run = fc_cmd_simulate;
        pre = PRE_SIM;
        npre = sizeof PRE_SIM / sizeof PRE_SIM[0];
    }
    for (size_t i = 1; ok && run && i < nw; i++)
        if (words[i][0] == '-' && words[i][1] == '-' && !within_caps(cmd, words, nw, i))
            ok = 0;
    if (!ok || !run) {
        free(text);
        return 0;
    }
    /* argv as main passes it: the command's name first, then the fixed bounds, then the
     * fuzzed words; argv[argc] is NULL */
    char *argv[MAX_WORDS + 16];
    size_t argc = 0;
    argv[argc++] = words[0];
    for (size_t i = 0; i < npre; i++)
        argv[argc++] = (char *)pre[i];
    for (size_t i = 1; i < nw; i++)
        argv[argc++] = words[i];
    argv[argc] = NULL;

    /* The temporary directory is made on the first input, not at start: with -jobs the
     * parent process runs no input and keeps its directory, where fuzz-N.log goes. */
    if (!dir[0]) {
        snprintf(dir, sizeof dir, "/tmp/fuzz_cli.XXXXXX");
        if (!mkdtemp(dir) || chdir(dir) != 0)
            abort();
        atexit(cleanup);
    }
    reset_dir();
    if (!write_file("in", file, file_len) || !freopen("in", "rb", stdin))
        abort();
    reset_getopt();
    int rc = run((int)argc, argv);
    fflush(stdout);
    if (getenv("FUZZ_CLI_VERBOSE"))
        fprintf(stderr, "fuzz_cli: %s: exit code %d\n", cmd, rc);
    /* 1 is an internal error (a bug: the sanitizers' allocator does not fail quietly) */
    int known = (rc >= FC_EXIT_USAGE && rc <= FC_EXIT_LIMIT) || rc == FC_EXIT_OK ||
                rc == FC_EXIT_UNSUPPORTED;
    if (!known) {
        fprintf(stderr, "fuzz_cli: exit code %d\n", rc);
        abort();
    }
    check_no_tmp(words, nw);
    free(text);
    return 0;
}

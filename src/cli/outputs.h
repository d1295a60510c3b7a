/* feedcov command line: outputs that would overwrite each other or an input. GPL-3.0-or-later. */
#ifndef FEEDCOV_OUTPUTS_H
#define FEEDCOV_OUTPUTS_H

#include <stddef.h>

/* The paths one command writes and reads, collected before it starts work. */
typedef struct fc_cli_path {
    const char *opt; /* how the user named it: "-o", "--overlay"; NULL for an operand; for
                      * standard output by default, what goes there ("the CSV") */
    char *path;      /* a copy */
    int tree;        /* a folder written or read whole (a report folder) */
    int input;
} fc_cli_path;

typedef struct fc_cli_paths {
    fc_cli_path *v;
    size_t n, cap;
    int oom;
} fc_cli_paths;

/* Adds an output (input 0) or an input (input 1). A NULL path (not given) is skipped. A
 * file output "-" is standard output; an input "-" is standard input and never compared.
 * tree: a folder written whole (its old content replaced) or read whole. */
void fc_cli_paths_add(fc_cli_paths *p, const char *opt, const char *path, int tree, int input);
/* Adds the output file DIR/NAME (NAME's last component) + SUFFIX; nothing if dir is NULL. */
void fc_cli_paths_add_in(fc_cli_paths *p, const char *opt, const char *dir, const char *name,
                         const char *suffix);

/* Refuses, before any work, two outputs that name the same file (the same device and inode
 * when the file exists; else the same real folder and name, symbolic links followed), an
 * output that is an input, an output folder (tree) that holds an input or another output,
 * an output inside an input folder (tree), and two outputs on standard output. Character
 * devices (/dev/null) may be named any number of times. Returns 0, or prints one line
 * naming both paths and returns FC_EXIT_USAGE (FC_EXIT_INTERNAL when out of memory). Frees
 * what p holds either way. Limit: two files that do not exist yet are compared by name,
 * so on a case-insensitive file system "A" and "a" are caught only once they exist. */
int fc_cli_paths_check(const char *cmd, fc_cli_paths *p);

#endif

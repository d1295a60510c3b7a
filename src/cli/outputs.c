/* feedcov command line: outputs that would overwrite each other or an input. GPL-3.0-or-later. */
#define _GNU_SOURCE
#include "outputs.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"

void fc_cli_paths_add(fc_cli_paths *p, const char *opt, const char *path, int tree, int input)
{
    if (!path || p->oom)
        return;
    if (p->n == p->cap) {
        size_t cap = p->cap ? 2 * p->cap : 8;
        fc_cli_path *v = realloc(p->v, cap * sizeof *v);
        if (!v) {
            p->oom = 1;
            return;
        }
        p->v = v;
        p->cap = cap;
    }
    fc_cli_path *e = &p->v[p->n];
    e->opt = opt;
    e->path = strdup(path);
    e->tree = tree;
    e->input = input;
    if (!e->path)
        p->oom = 1;
    else
        p->n++;
}

void fc_cli_paths_add_in(fc_cli_paths *p, const char *opt, const char *dir, const char *name,
                         const char *suffix)
{
    if (!dir || !name)
        return;
    const char *b = strrchr(name, '/');
    b = b ? b + 1 : name;
    char *q = NULL;
    if (asprintf(&q, "%s/%s%s", dir, b, suffix ? suffix : "") < 0) {
        p->oom = 1;
        return;
    }
    fc_cli_paths_add(p, opt, q, 0, 0);
    free(q);
}

/* What a path names: the absolute path with every symbolic link resolved (of the folder
 * and the name when the file does not exist yet) and, when it exists, its device and
 * inode. */
typedef struct ident {
    char *canon; /* NULL: standard output, or not resolved (empty path) */
    int std;     /* standard output */
    int exists, chr;
    dev_t dev;
    ino_t ino;
} ident;

static char *canon_path(const char *path, int depth)
{
    if (!path[0])
        return NULL;
    char *r = realpath(path, NULL);
    if (r)
        return r;
    char *s = strdup(path);
    if (!s)
        return NULL;
    size_t n = strlen(s);
    while (n > 1 && s[n - 1] == '/') /* "out/" names out */
        s[--n] = '\0';
    char *slash = strrchr(s, '/');
    char *dir, *base;
    if (!slash) {
        dir = ".";
        base = s;
    } else {
        *slash = '\0';
        dir = slash == s ? "/" : s;
        base = slash + 1;
    }
    struct stat ls;
    char target[PATH_MAX];
    ssize_t tl;
    if (depth < 32 && lstat(path, &ls) == 0 && S_ISLNK(ls.st_mode) &&
        (tl = readlink(path, target, sizeof target - 1)) > 0) {
        /* a link to a file that does not exist yet: opening it creates the target */
        target[tl] = '\0';
        char *next = NULL;
        if (target[0] == '/' ? asprintf(&next, "%s", target) < 0
                             : asprintf(&next, "%s/%s", dir, target) < 0)
            next = NULL;
        free(s);
        r = next ? canon_path(next, depth + 1) : NULL;
        free(next);
        return r;
    }
    char *d = depth < 32 ? canon_path(dir, depth + 1) : strdup(dir);
    if (!d) {
        free(s);
        return NULL;
    }
    if (strcmp(base, ".") == 0 || base[0] == '\0') {
        r = d;
        d = NULL;
    } else if (strcmp(base, "..") == 0) {
        char *up = strrchr(d, '/');
        if (up && up != d)
            *up = '\0';
        else if (up)
            up[1] = '\0';
        r = d;
        d = NULL;
    } else if (asprintf(&r, "%s/%s", strcmp(d, "/") == 0 ? "" : d, base) < 0) {
        r = NULL;
    }
    free(d);
    free(s);
    return r;
}

static int identify(const fc_cli_path *e, ident *id)
{
    memset(id, 0, sizeof *id);
    if (!e->tree && !e->input && strcmp(e->path, "-") == 0) {
        id->std = 1;
        return 1;
    }
    struct stat sb;
    if (stat(e->path, &sb) == 0) {
        id->exists = 1;
        id->chr = S_ISCHR(sb.st_mode);
        id->dev = sb.st_dev;
        id->ino = sb.st_ino;
    }
    id->canon = canon_path(e->path, 0);
    return id->canon != NULL || !e->path[0];
}

static int same_file(const ident *a, const ident *b)
{
    if (a->std || b->std)
        return a->std && b->std;
    if (a->exists && b->exists)
        return a->dev == b->dev && a->ino == b->ino && !a->chr;
    if (a->exists || b->exists || !a->canon || !b->canon)
        return 0;
    return strcmp(a->canon, b->canon) == 0;
}

/* Whether x is the folder t or inside it. */
static int inside(const ident *t, const ident *x)
{
    if (t->std || x->std || !t->canon || !x->canon)
        return 0;
    size_t n = strlen(t->canon);
    if (strcmp(t->canon, "/") == 0 ||
        (strncmp(t->canon, x->canon, n) == 0 && (x->canon[n] == '/' || x->canon[n] == '\0')))
        return 1;
    if (!t->exists)
        return 0;
    /* the same folder under another name (a bind mount): compare x's folders' inodes */
    char *c = strdup(x->canon);
    int hit = 0;
    if (!c)
        return 0;
    for (char *s = strrchr(c, '/'); s && !hit; s = strrchr(c, '/')) {
        struct stat sb;
        if (stat(c, &sb) == 0 && sb.st_dev == t->dev && sb.st_ino == t->ino)
            hit = 1;
        *s = '\0';
    }
    free(c);
    return hit;
}

static void label(char *buf, size_t len, const fc_cli_path *e)
{
    if (e->opt)
        snprintf(buf, len, "%s %s", e->opt, e->path);
    else
        snprintf(buf, len, "%s", e->path);
}

static int conflict(const char *cmd, const fc_cli_path *a, const ident *ia, const fc_cli_path *b,
                    const ident *ib)
{
    char la[1100], lb[1100];
    label(la, sizeof la, a);
    label(lb, sizeof lb, b);
    /* b is an output; a an earlier output or an input */
    if (ia->std && ib->std) {
        const char *what = a->opt ? a->opt : "-o";
        fc_cli_errorf(cmd, "%s: standard output already carries %s%s", lb, what,
                      what[0] == '-' ? "'s output" : "");
        return 1;
    }
    if (same_file(ia, ib)) {
        fc_cli_errorf(cmd, "%s: the same %s as the %s %s", lb,
                      a->tree || b->tree ? "folder" : "file", a->input ? "input" : "output", la);
        return 1;
    }
    if (b->tree && inside(ib, ia)) {
        fc_cli_errorf(cmd, "%s: the folder holds the %s %s", lb, a->input ? "input" : "output", la);
        return 1;
    }
    if (a->tree && inside(ia, ib)) {
        fc_cli_errorf(cmd, "%s: inside the %s folder %s", lb, a->input ? "input" : "output", la);
        return 1;
    }
    return 0;
}

int fc_cli_paths_check(const char *cmd, fc_cli_paths *p)
{
    int rc = 0;
    ident *id = p->oom ? NULL : calloc(p->n ? p->n : 1, sizeof *id);
    if (!id) {
        fc_cli_errorf(cmd, "out of memory");
        rc = FC_EXIT_INTERNAL;
    }
    for (size_t i = 0; id && i < p->n && !rc; i++) {
        if (p->v[i].input && strcmp(p->v[i].path, "-") == 0)
            continue; /* standard input */
        if (!identify(&p->v[i], &id[i])) {
            fc_cli_errorf(cmd, "out of memory");
            rc = FC_EXIT_INTERNAL;
        }
    }
    /* every output against every input, then against every earlier output */
    for (size_t j = 0; id && j < p->n && !rc; j++) {
        if (p->v[j].input)
            continue;
        for (size_t i = 0; i < p->n && !rc; i++)
            if (p->v[i].input && strcmp(p->v[i].path, "-") != 0 &&
                conflict(cmd, &p->v[i], &id[i], &p->v[j], &id[j]))
                rc = FC_EXIT_USAGE;
        for (size_t i = 0; i < j && !rc; i++)
            if (!p->v[i].input && conflict(cmd, &p->v[i], &id[i], &p->v[j], &id[j]))
                rc = FC_EXIT_USAGE;
    }
    for (size_t i = 0; id && i < p->n; i++)
        free(id[i].canon);
    free(id);
    for (size_t i = 0; i < p->n; i++)
        free(p->v[i].path);
    free(p->v);
    p->v = NULL;
    p->n = p->cap = 0;
    p->oom = 0;
    return rc;
}

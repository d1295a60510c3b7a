/* feedcov command line: shared helpers. GPL-3.0-or-later. */
#define _GNU_SOURCE /* syscall(SYS_getdents64) in the signal handler */
#include "cli.h"

#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/syscall.h>
#endif

/* ---- Interruption: SIGINT, SIGTERM, SIGHUP, SIGPIPE ----
 *
 * Design. The handler itself removes the temporary outputs and ends the program: the
 * long computations run in the library (fits, bootstraps, simulations, image
 * measurement), which has no place to poll a flag, and the program must stop promptly.
 * So everything the handler does is async-signal-safe: unlink, rename, openat, unlinkat,
 * lseek, close, write and _exit (POSIX), and the raw getdents64 system call to list a
 * folder (no lock, no allocation; opendir/readdir and nftw are not safe there).
 *
 * The registry is a fixed array of paths (no allocation in the handler). Its entries
 * change, and outputs are renamed into place, only inside critical sections. One atomic
 * word holds the critical-section depth (times 4) and a PENDING bit:
 *   - the handler sets PENDING; if a critical section is open it returns, and the thread
 *     that closes the last section does the cleaning (then in normal context), so an
 *     output is never both renamed into place and removed, and the registry is never read
 *     while it changes;
 *   - entering a section once PENDING is set waits for the end of the program, as does
 *     printing an error message (fc_cli_errorf): other threads keep running while the
 *     handler cleans, and a failure the cleaning causes (a folder gone) must not print a
 *     second line;
 *   - a temporary folder is first renamed aside, so that a worker thread still writing
 *     overlays into it cannot add entries while it is emptied.
 * The word is a lock-free atomic_uint, safe to use in a handler (C11 7.14.1.1).
 *
 * SIGPIPE (standard output or error into a pipe whose reader has gone, as in
 * `feedcov measure ... 2>&1 | head -1`) cleans up the same way, silently (there is no one
 * to read a message), and then ends the program by SIGPIPE itself, as a program killed by
 * it would end, so that the shell sees what it expects. */

enum { SIG_PENDING = 1u, SIG_DEPTH = 4u, TMP_SLOTS = 16, TMP_PATH = 4096 };

_Static_assert(ATOMIC_INT_LOCK_FREE == 2, "the signal handler needs lock-free atomic int");
static atomic_uint sig_state;
static atomic_int sig_number; /* the first signal, set before PENDING */
static const char *sig_cmd = "";

typedef struct tmp_slot {
    atomic_int used;
    int is_dir;
    char path[TMP_PATH];
} tmp_slot;
static tmp_slot tmp_slots[TMP_SLOTS];
static char aside[TMP_PATH + 16]; /* a folder's name while it is removed */

#if defined(__linux__) && defined(SYS_getdents64)
/* Removes name (relative to dirfd) and, if it is a folder, what it holds (to a depth of 8:
 * the program's own folders are 2 deep). Async-signal-safe. */
static void sig_remove_at(int dirfd, const char *name, int depth)
{
    if (unlinkat(dirfd, name, 0) == 0 || errno == ENOENT)
        return;
    int fd = depth < 8 ? openat(dirfd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC) : -1;
    if (fd < 0)
        return;
    /* Entries removed while listing may make the listing skip others: list again from the
     * start until a pass finds nothing left to remove (a few passes at most). */
    for (int pass = 0; pass < 8; pass++) {
        int found = 0;
        _Alignas(8) char buf[4096];
        lseek(fd, 0, SEEK_SET);
        for (;;) {
            long got = syscall(SYS_getdents64, fd, buf, sizeof buf);
            if (got <= 0)
                break;
            for (long off = 0; off < got;) {
                /* struct linux_dirent64: u64 ino, s64 off, u16 reclen, u8 type, name */
                unsigned short reclen;
                memcpy(&reclen, buf + off + 16, sizeof reclen);
                const char *d = buf + off + 19;
                off += reclen;
                if (reclen == 0)
                    break;
                if (d[0] == '.' && (d[1] == '\0' || (d[1] == '.' && d[2] == '\0')))
                    continue;
                found = 1;
                sig_remove_at(fd, d, depth + 1);
            }
        }
        if (!found)
            break;
    }
    close(fd);
    unlinkat(dirfd, name, AT_REMOVEDIR);
}
#else
static void sig_remove_at(int dirfd, const char *name, int depth)
{
    (void)depth;
    if (unlinkat(dirfd, name, 0) != 0)
        unlinkat(dirfd, name, AT_REMOVEDIR); /* only an empty folder, without a listing */
}
#endif

static size_t sig_append(char *buf, size_t at, size_t cap, const char *s)
{
    for (; *s && at + 1 < cap; s++)
        buf[at++] = *s;
    return at;
}

/* Removes every registered output, says so and ends the program. Async-signal-safe. */
static _Noreturn void sig_cleanup_and_exit(void)
{
    for (int i = 0; i < TMP_SLOTS; i++) {
        tmp_slot *t = &tmp_slots[i];
        if (atomic_load(&t->used) != 1)
            continue;
        if (!t->is_dir) {
            unlink(t->path);
            continue;
        }
        size_t n = strlen(t->path);
        memcpy(aside, t->path, n);
        memcpy(aside + n, ".removing", 10);
        const char *p = rename(t->path, aside) == 0 ? aside : t->path;
        sig_remove_at(AT_FDCWD, p, 0);
    }
    int sig = atomic_load(&sig_number);
    if (sig == SIGPIPE) {
        struct sigaction dfl;
        memset(&dfl, 0, sizeof dfl);
        dfl.sa_handler = SIG_DFL;
        sigemptyset(&dfl.sa_mask);
        sigaction(SIGPIPE, &dfl, NULL);
        sigset_t pipe_only;
        sigemptyset(&pipe_only);
        sigaddset(&pipe_only, SIGPIPE);
        sigprocmask(SIG_UNBLOCK, &pipe_only, NULL);
        kill(getpid(), SIGPIPE);
        _exit(128 + SIGPIPE); /* if it was not delivered */
    }
    const char *name = sig == SIGINT    ? "SIGINT"
                       : sig == SIGTERM ? "SIGTERM"
                       : sig == SIGHUP  ? "SIGHUP"
                                        : "a signal";
    char msg[256];
    size_t at = sig_append(msg, 0, sizeof msg, "feedcov ");
    at = sig_append(msg, at, sizeof msg, sig_cmd);
    at = sig_append(msg, at, sizeof msg, ": interrupted by ");
    at = sig_append(msg, at, sizeof msg, name);
    at = sig_append(msg, at, sizeof msg, "; unfinished output removed\n");
    ssize_t w = write(STDERR_FILENO, msg, at);
    (void)w;
    _exit(FC_EXIT_INTERRUPTED);
}

/* Waits for the handler, running in another thread, to end the program. */
static _Noreturn void sig_wait_for_exit(void)
{
    for (;;)
        pause();
}

static void on_signal(int sig)
{
    int saved = errno;
    int none = 0;
    atomic_compare_exchange_strong(&sig_number, &none, sig); /* the first one is named */
    unsigned old = atomic_load(&sig_state);
    /* Set PENDING, once. */
    while (!(old & SIG_PENDING) &&
           !atomic_compare_exchange_weak(&sig_state, &old, old | SIG_PENDING))
        ;
    if (old & SIG_PENDING) { /* already being handled */
        errno = saved;
        return;
    }
    if (old >= SIG_DEPTH) { /* inside a critical section: its end cleans */
        errno = saved;
        return;
    }
    sig_cleanup_and_exit();
}

void fc_cli_signals_install(const char *cmd)
{
    sig_cmd = cmd ? cmd : "";
    static const int sigs[4] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    for (int i = 0; i < 4; i++)
        sigaddset(&sa.sa_mask, sigs[i]); /* one handler at a time */
    for (int i = 0; i < 4; i++) {
        struct sigaction old;
        if (sigaction(sigs[i], NULL, &old) == 0 && old.sa_handler == SIG_IGN)
            continue; /* ignored by whoever started us: stays ignored */
        sigaction(sigs[i], &sa, NULL);
    }
}

void fc_cli_critical_enter(void)
{
    unsigned old = atomic_load(&sig_state);
    for (;;) {
        if ((old & SIG_PENDING) && old < SIG_DEPTH)
            sig_wait_for_exit(); /* the handler is cleaning up */
        if (atomic_compare_exchange_weak(&sig_state, &old, old + SIG_DEPTH))
            return;
    }
}

void fc_cli_critical_leave(void)
{
    unsigned old = atomic_fetch_sub(&sig_state, SIG_DEPTH);
    if (old - SIG_DEPTH == SIG_PENDING) /* the last section closed, a signal arrived in it */
        sig_cleanup_and_exit();
}

void fc_cli_signals_done(void)
{
    fc_cli_critical_enter(); /* and never leave: later signals only set PENDING */
}

int fc_cli_tmp_register(const char *path, int is_dir)
{
    size_t n = strlen(path);
    if (n >= TMP_PATH - 16) {
        fc_cli_errorf(sig_cmd, "%.200s...: path too long (%zu bytes, at most %d)", path, n,
                      TMP_PATH - 17);
        return -1;
    }
    fc_cli_critical_enter();
    for (int i = 0; i < TMP_SLOTS; i++) {
        int expect = 0;
        if (atomic_load(&tmp_slots[i].used) ||
            !atomic_compare_exchange_strong(&tmp_slots[i].used, &expect, 2))
            continue;
        memcpy(tmp_slots[i].path, path, n + 1);
        tmp_slots[i].is_dir = is_dir;
        atomic_store(&tmp_slots[i].used, 1);
        fc_cli_critical_leave();
        return i;
    }
    fc_cli_critical_leave();
    fc_cli_errorf(sig_cmd, "%s: more than %d temporary outputs at once", path, TMP_SLOTS);
    return -1;
}

void fc_cli_tmp_forget(int slot)
{
    if (slot < 0 || slot >= TMP_SLOTS)
        return;
    fc_cli_critical_enter();
    atomic_store(&tmp_slots[slot].used, 0);
    fc_cli_critical_leave();
}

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
    unsigned st = atomic_load(&sig_state);
    if ((st & SIG_PENDING) && st < SIG_DEPTH)
        sig_wait_for_exit(); /* interrupted: the handler prints the one line */
    va_list ap;
    fprintf(stderr, "feedcov %s: ", cmd);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

void fc_cli_bad_option(const char *cmd, const struct option *longopts, const char *arg)
{
    if (arg && strncmp(arg, "--", 2) == 0 && arg[2]) {
        const char *name = arg + 2, *eq = strchr(name, '=');
        const size_t n = eq ? (size_t)(eq - name) : strlen(name);
        const struct option *hit = NULL;
        int hits = 0, exact = 0;
        for (const struct option *o = longopts; o && o->name; o++)
            if (strncmp(o->name, name, n) == 0) {
                if (strlen(o->name) == n) { /* an exact name wins over abbreviations */
                    hit = o;
                    hits = 1;
                    exact = 1;
                    break;
                }
                hit = o;
                hits++;
            }
        if (hits > 1 && !exact) { /* the options it abbreviates, in the help's order */
            char names[256] = "";
            size_t len = 0;
            for (const struct option *o = longopts; o->name && len < sizeof names - 1; o++)
                if (strncmp(o->name, name, n) == 0) {
                    int w = snprintf(names + len, sizeof names - len, "%s--%s", len ? ", " : "",
                                     o->name);
                    len = w < 0 ? sizeof names - 1 : len + (size_t)w;
                }
            fc_cli_errorf(cmd, "ambiguous option '%.*s': it abbreviates %s (see feedcov %s --help)",
                          (int)n + 2, arg, names, cmd);
            return;
        }
        if (hits == 1 && eq && hit->has_arg == no_argument) {
            fc_cli_errorf(cmd,
                          "option '--%s' takes no value, '%s' gives one (see feedcov %s --help)",
                          hit->name, arg, cmd);
            return;
        }
    }
    fc_cli_errorf(cmd, "unknown option '%s' (see feedcov %s --help)", arg ? arg : "", cmd);
}

int fc_cli_fail(const char *cmd, fc_status st, const fc_error *err)
{
    fc_cli_errorf(cmd, "%s", err && err->msg[0] ? err->msg : fc_strerror(st));
    return fc_cli_exit_code(st);
}

/* One finite decimal number at s. Hexadecimal (strtod's "0x10", "0x1p3") is refused: an
 * option value is read as decimal, as the CSV tables are. A value below the smallest
 * normal double is kept (1e-320 is a subnormal, 1e-400 is 0): only overflow is refused. */
static int parse_one(const char *s, const char **end, double *out)
{
    char *e;
    double x = strtod(s, &e);
    if (e == s || !isfinite(x))
        return 0;
    for (const char *q = s; q < e; q++)
        if (*q == 'x' || *q == 'X')
            return 0;
    *out = x;
    *end = e;
    return 1;
}

int fc_cli_number(const char *text, double *out)
{
    const char *end;
    return text && parse_one(text, &end, out) && *end == '\0';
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

int fc_cli_check_pixel_size(const char *cmd, int dpi, double v, double mm_per_px)
{
    if (mm_per_px >= 1e-100 && mm_per_px <= 1e100)
        return 1;
    if (dpi)
        fc_cli_errorf(cmd, "--dpi: %g gives %g mm per pixel, outside [1e-100, 1e100]", v,
                      mm_per_px);
    else
        fc_cli_errorf(cmd, "--scale: %g mm per pixel is outside [1e-100, 1e100]", v);
    return 0;
}

int fc_cli_out_open(fc_cli_out *o, const char *cmd, const char *path)
{
    o->fp = NULL;
    o->path = NULL;
    o->tmp = NULL;
    o->direct = 0;
    o->reg = 0;
    o->mem = NULL;
    o->memlen = 0;
    o->buf = NULL;
    if (!path || strcmp(path, "-") == 0) {
        /* held in memory: nothing reaches standard output unless the run succeeds */
        o->fp = open_memstream(&o->mem, &o->memlen);
        if (!o->fp) {
            fc_cli_errorf(cmd, "out of memory for the output");
            return 0;
        }
        return 1;
    }
    struct stat sb;
    if (stat(path, &sb) == 0 && !S_ISREG(sb.st_mode)) {
        /* A device or pipe (/dev/stdout, /dev/full, a FIFO): write to it directly; a
         * temporary file beside it could not be renamed over it. */
        o->path = strdup(path);
        o->fp = o->path ? fopen(path, "wb") : NULL;
        if (!o->fp) {
            fc_cli_errorf(cmd, "%s: cannot write: %s", path,
                          o->path ? strerror(errno) : "out of memory");
            free(o->path);
            o->path = NULL;
            return 0;
        }
        o->direct = 1;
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
    /* Registered before it exists: a signal from here on removes it. */
    fc_cli_critical_enter();
    int slot = fc_cli_tmp_register(o->tmp, 0);
    o->fp = slot >= 0 ? fopen(o->tmp, "wb") : NULL;
    int saved = errno;
    if (!o->fp)
        fc_cli_tmp_forget(slot);
    else
        o->reg = slot + 1;
    fc_cli_critical_leave();
    if (!o->fp) {
        if (slot >= 0)
            fc_cli_errorf(cmd, "%s: cannot write: %s", path, strerror(saved));
        free(o->path);
        free(o->tmp);
        o->path = o->tmp = NULL;
        return 0;
    }
    /* 256 kB writes instead of 4 kB, so that a large table takes few write calls; glibc
     * ignores the size unless given the buffer */
    o->buf = malloc((size_t)1 << 18);
    if (o->buf)
        setvbuf(o->fp, o->buf, _IOFBF, (size_t)1 << 18);
    return 1;
}

int fc_cli_out_commit(fc_cli_out *o, const char *cmd)
{
    const char *shown = o->path ? o->path : "standard output";
    int ok = fflush(o->fp) == 0 && !ferror(o->fp);
    int saved = errno;
    if (!o->path) { /* standard output: the text held in memory, written now */
        if (fclose(o->fp) != 0 && ok) {
            ok = 0;
            saved = errno;
        }
        o->fp = NULL;
        if (ok && o->memlen && fwrite(o->mem, 1, o->memlen, stdout) != o->memlen) {
            ok = 0;
            saved = errno;
        }
        if (ok && (fflush(stdout) != 0 || ferror(stdout))) {
            ok = 0;
            saved = errno;
        }
        free(o->mem);
        o->mem = NULL;
        o->memlen = 0;
    } else {
        fc_cli_critical_enter(); /* renamed into place and forgotten, or neither */
        if (fclose(o->fp) != 0 && ok) {
            ok = 0;
            saved = errno;
        }
        o->fp = NULL;
        free(o->buf);
        o->buf = NULL;
        if (ok && o->tmp && rename(o->tmp, o->path) != 0) {
            ok = 0;
            saved = errno;
        }
        if (ok) {
            fc_cli_tmp_forget(o->reg - 1);
            o->reg = 0;
        }
        fc_cli_critical_leave();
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
    fc_cli_critical_enter();
    if (o->fp)
        fclose(o->fp);
    o->fp = NULL;
    free(o->buf);
    o->buf = NULL;
    free(o->mem); /* standard output's text, never written */
    o->mem = NULL;
    o->memlen = 0;
    if (o->tmp)
        remove(o->tmp);
    fc_cli_tmp_forget(o->reg - 1);
    fc_cli_critical_leave();
    o->reg = 0;
    free(o->path);
    free(o->tmp);
    o->fp = NULL;
    o->path = o->tmp = NULL;
}

/* feedcov: status codes and error messages shared by every module.
 *
 * Copyright (C) 2026 the feedcov authors. GPL-3.0-or-later.
 *
 * Every fallible library function returns an fc_status and, when the caller
 * passes a non-NULL fc_error, writes one human-readable line into it naming
 * what was wrong and where. The caller owns the fc_error (usually on the
 * stack); the library never allocates it, never prints and never exits.
 *
 * Whatever GSL error handler the caller has set (GSL's default aborts), no library call
 * makes GSL invoke it: the library avoids or guards every GSL function that would, and
 * reports those failures as an fc_status instead (tests/test_gsl_handler.c). The caller
 * need not call gsl_set_error_handler_off.
 *
 * Threads: fc_error is written only by the call it is passed to; give each thread its own.
 * The library's modules say in their headers what may run at once; none keeps global
 * state that a call changes.
 */
#ifndef FEEDCOV_STATUS_H
#define FEEDCOV_STATUS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum fc_status {
    FC_OK = 0,
    FC_EINVAL = 1,       /* an argument value is outside its domain */
    FC_ENOMEM = 2,       /* memory allocation failed */
    FC_EIO = 3,          /* a file could not be opened, read or written */
    FC_EFORMAT = 4,      /* malformed input: CSV, JSON or image content */
    FC_ENUMERIC = 5,     /* a numerical method failed or left its domain */
    FC_ELIMIT = 6,       /* input exceeds a configured limit */
    FC_EUNSUPPORTED = 7, /* a valid request this build cannot serve */
    FC_EINTERRUPTED = 8, /* the caller asked to stop */
    FC_EINTERNAL = 9     /* a bug: please report it */
} fc_status;

/* Capacity of an fc_error message, including the terminating NUL. */
#define FC_ERROR_MAX 320

typedef struct fc_error {
    char msg[FC_ERROR_MAX];
} fc_error;

/* Short static description of a status ("invalid argument", ...). Never NULL. */
const char *fc_strerror(fc_status status);

/* Writes a printf-style message into err (if err is non-NULL) and returns status.
 * Used by the library's modules; exported so that programs built on the library
 * can report their own errors the same way. */
fc_status fc_error_set(fc_error *err, fc_status status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Clears a message (err may be NULL). */
void fc_error_clear(fc_error *err);

#ifdef __cplusplus
}
#endif

#endif

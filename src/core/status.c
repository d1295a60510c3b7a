/* feedcov: status codes and error messages. GPL-3.0-or-later. */
#include "feedcov/status.h"

#include <stdarg.h>
#include <stdio.h>

const char *fc_strerror(fc_status status)
{
    switch (status) {
    case FC_OK:
        return "success";
    case FC_EINVAL:
        return "invalid argument";
    case FC_ENOMEM:
        return "out of memory";
    case FC_EIO:
        return "input/output error";
    case FC_EFORMAT:
        return "malformed input";
    case FC_ENUMERIC:
        return "numerical failure";
    case FC_ELIMIT:
        return "limit exceeded";
    case FC_EUNSUPPORTED:
        return "not supported";
    case FC_EINTERRUPTED:
        return "interrupted";
    case FC_EINTERNAL:
        return "internal error";
    }
    return "unknown status";
}

fc_status fc_error_set(fc_error *err, fc_status status, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
    }
    return status;
}

void fc_error_clear(fc_error *err)
{
    if (err)
        err->msg[0] = '\0';
}

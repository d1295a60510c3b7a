/* feedcov command-line program: numbers into text (fmt.h). GPL-3.0-or-later. */
#include "fmt.h"

#include <charconv>
#include <cmath>
#include <cstring>

namespace
{

char *put(char *p, const char *s)
{
    const size_t n = std::strlen(s);
    std::memcpy(p, s, n);
    return p + n;
}

/* nan and inf as glibc's printf writes them (std::to_chars agrees, but this keeps it
 * certain: "-nan" for a negative NaN) */
char *special(char *p, double v)
{
    if (std::signbit(v))
        *p++ = '-';
    return put(p, std::isnan(v) ? "nan" : "inf");
}

char *convert(char *p, double v, int prec, std::chars_format f)
{
    if (prec < 0 || prec > 20)
        return put(p, "?");
    if (!std::isfinite(v))
        return special(p, v);
    const std::to_chars_result r = std::to_chars(p, p + FC_FMT_MAX, v, f, prec);
    if (r.ec != std::errc())
        return put(p, "?"); /* cannot happen within FC_FMT_MAX */
    return r.ptr;
}

} // namespace

extern "C" char *fc_fmt_f(char *p, double v, int prec)
{
    return convert(p, v, prec, std::chars_format::fixed);
}

extern "C" char *fc_fmt_g(char *p, double v, int prec)
{
    return convert(p, v, prec, std::chars_format::general);
}

extern "C" char *fc_fmt_r(char *p, double v)
{
    if (!std::isfinite(v))
        return special(p, v);
    const std::to_chars_result r = std::to_chars(p, p + FC_FMT_MAX, v);
    if (r.ec != std::errc())
        return put(p, "?"); /* cannot happen within FC_FMT_MAX */
    return r.ptr;
}

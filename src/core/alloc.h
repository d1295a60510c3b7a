/* feedcov: the numerical library's one allocator of large arrays (private). The image
 * front end has its own (src/image/kernel/alloc.cpp), freed with the size; why there are
 * two is in docs/architecture.md. GPL-3.0-or-later. */
#ifndef FEEDCOV_ALLOC_H
#define FEEDCOV_ALLOC_H

#include <stddef.h>

/* bytes uninitialised bytes (at least 1), on transparent huge pages when large; NULL when
 * out of memory. Freed with free(). */
void *fc_alloc_big(size_t bytes);

/* n doubles, uninitialised (fc_alloc_big); NULL when out of memory. Freed with free(). */
static inline double *fc_alloc_doubles(size_t n)
{
    return fc_alloc_big(n * sizeof(double));
}

#endif

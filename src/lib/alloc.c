/* feedcov: allocation of large node arrays. GPL-3.0-or-later. */
#define _DEFAULT_SOURCE /* posix_memalign, madvise */
#include "alloc.h"

#include <stdlib.h>

#if defined(__linux__)
#include <sys/mman.h>
#endif

/* Node arrays of millions of particles: on Linux, ask for transparent huge pages, which
 * cuts the page faults of first touch (the largest cost of building a 10^6-particle feed
 * on a virtual machine) by a factor of 512. Freed with free(). */
double *fc_alloc_doubles(size_t n)
{
    size_t bytes = n * sizeof(double);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const size_t huge = (size_t)2 << 20;
    if (bytes >= 2 * huge) {
        void *p = NULL;
        if (posix_memalign(&p, huge, bytes) != 0)
            return NULL;
        madvise(p, bytes, MADV_HUGEPAGE); /* advice only: failure is harmless */
        return p;
    }
#endif
    return malloc(bytes);
}

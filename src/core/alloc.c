/* feedcov: the library's one allocator of large arrays. GPL-3.0-or-later. */
#define _DEFAULT_SOURCE /* posix_memalign, madvise */
#include "alloc.h"

#include <stdlib.h>

#if defined(__linux__)
#include <sys/mman.h>
#endif

/* Arrays of millions of particles or nodes: on Linux, ask for transparent huge pages,
 * which cut the page faults of first touch and the TLB misses of the simulator's sort by
 * the ratio of the page sizes, 512 (docs/performance.md, Page faults). Freed with
 * free(). */
void *fc_alloc_big(size_t bytes)
{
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
    return malloc(bytes ? bytes : 1);
}

/* feedcov_bench_faults: what first touching memory costs on this machine, the figures
 * behind src/image/kernel/alloc.cpp's choices. Maps MB megabytes three times in a row, on 4 kB
 * pages or with MADV_HUGEPAGE, writes one byte per 4 kB, unmaps, and prints each round's
 * time: the first round faults in fresh memory, the later ones memory the kernel has just
 * had back. Usage: feedcov_bench_faults [MB] (default 134, about feedcov measure's peak on
 * the 24 Mpx bench). Not a test. GPL-3.0-or-later. */
#define _DEFAULT_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <time.h>

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    const long mb = argc > 1 ? atol(argv[1]) : 134;
    if (mb <= 0 || mb > 65536) {
        fprintf(stderr, "usage: feedcov_bench_faults [MB] (1 to 65536)\n");
        return 2;
    }
    const size_t n = (size_t)mb << 20;
    for (int huge = 0; huge <= 1; huge++)
        for (int round = 1; round <= 3; round++) {
            double t0 = now();
            char *p = mmap(NULL, n, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
            if (p == MAP_FAILED) {
                perror("feedcov_bench_faults: mmap");
                return 1;
            }
#if defined(MADV_HUGEPAGE)
            if (huge)
                madvise(p, n, MADV_HUGEPAGE);
#endif
            for (size_t i = 0; i < n; i += 4096)
                p[i] = 1;
            double t = now() - t0;
            munmap(p, n);
            printf("%s pages, round %d: %ld MB in %.3f s, %.2f GB/s, %.1f us per 4 kB\n",
                   huge ? "2 MB huge" : "4 kB", round, mb, t, (double)n / t / 1e9,
                   t / ((double)n / 4096) * 1e6);
        }
    return 0;
}

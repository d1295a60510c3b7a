/* feedcov: allocation of large node arrays (private). GPL-3.0-or-later. */
#ifndef FEEDCOV_ALLOC_H
#define FEEDCOV_ALLOC_H

#include <stddef.h>

/* n doubles, uninitialised; NULL when out of memory. Freed with free(). */
double *fc_alloc_doubles(size_t n);

#endif

/* feedcov simulate: PNG picture of a deposited patch. GPL-3.0-or-later. */
#ifndef FEEDCOV_CLI_DRAW_PNG_H
#define FEEDCOV_CLI_DRAW_PNG_H

#include <stddef.h>

#include "feedcov/simulate.h"

/* Draws the n particles p (drop order, later on top) of a width x height torus into a
 * PNG of px pixels across, written whole or not at all to path: free particles (or, if
 * highlight_sticking, all sticking ones) in red, the rest in blue, as in Fig. 3.
 * Returns an exit code (FC_EXIT_UNSUPPORTED in a build without libpng); prints its own
 * message on failure. */
int fc_cli_write_patch_png(const char *cmd, const char *path, size_t ntypes,
                           const fc_shape *const *shapes, const fc_sim_particle *p, size_t n,
                           double width, double height, int highlight_sticking, unsigned px);

#endif

/* feedcov: the particle table's columns, read in one place. GPL-3.0-or-later. */
#include "feedcov/io.h"

/* area (> 0), hull_perimeter (> 0), weight (>= 0, optional): the columns feedcov measure
 * writes and every command that takes a particle table reads. */
static const fc_csv_column particle_columns[3] = {
    {"area", 1, 0.0, 1}, {"hull_perimeter", 1, 0.0, 1}, {"weight", 0, 0.0, 0}};

fc_status fc_particles_read(const char *path, const fc_csv_options *opt, double *cols[3], size_t *n,
                            fc_error *err)
{
    return fc_csv_read(path, 3, particle_columns, opt, cols, n, err);
}

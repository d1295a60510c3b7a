/* feedcov: library version. GPL-3.0-or-later. */
#include "feedcov/version.h"

const char *fc_version(void)
{
    return FC_VERSION_STRING;
}

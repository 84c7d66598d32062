/*
 * Whether a path is a store (written files: atomicfile.h).  Not installed.
 */
#ifndef RAIL_FILES_H
#define RAIL_FILES_H

#include <stddef.h>

/* Is path an HDF5 file (a store: its signature at offset 0)?  "-" and a
 * file that cannot be read are not. */
int rail_is_store(const char *path);

#endif

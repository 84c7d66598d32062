/*
 * Whether a path is a store (written files: atomicfile.h).  Not installed.
 */
#ifndef RAIL_FILES_H
#define RAIL_FILES_H

#include <stddef.h>

/* Is path an HDF5 file (a store: its signature at offset 0)?  "-", a
 * file that cannot be read, and what is not a regular file (a pipe, a
 * FIFO, /dev/stdin: not read, so that its stream stays whole) are not. */
int rail_is_store(const char *path);

#endif
